"""qsmf.read_candump against the frames a log was written from (lines formatted here, in every
form candump and canplayer know) and against python-can's own reader of the same file; bad
lines raise ValueError naming the path, line and column and the HAL reader's reason, as
qsmf-node --replay does.
"""
import pathlib
import random

import can
import numpy as np
import pytest

import qsmf

FD_LENGTHS = [0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64]


def random_frames(n, seed):
    rng = random.Random(seed)
    frames = []
    t_us = 1436509053 * 1_000_000 + 650713
    for _ in range(n):
        t_us += rng.randint(1, 3_000_000)
        kind = rng.choice(["std", "ext", "rtr", "fd", "err"])
        extended = kind == "ext" or (kind in ("rtr", "fd") and rng.random() < 0.3)
        fid = rng.randint(0, 0x1FFFFFFF if extended else 0x7FF)
        if kind == "err":
            fid, extended = rng.randint(1, 0x1FF), False
        length = rng.choice(FD_LENGTHS) if kind == "fd" else rng.randint(0, 8)
        frames.append({
            "seconds": t_us // 1_000_000, "micros": t_us % 1_000_000,
            "interface": rng.choice(["vcan0", "can1", "slcan12"]), "id": fid,
            "extended": extended, "rtr": kind == "rtr", "error": kind == "err", "fd": kind == "fd",
            "fd_flags": rng.randint(0, 3) if kind == "fd" else 0,
            "len": 0 if kind == "rtr" else length,
            "data": bytes(rng.randrange(256) for _ in range(0 if kind == "rtr" else length)),
            "direction": rng.choice(["", "R", "T"]) if kind != "err" else "",
            "lower": rng.random() < 0.2, "dots": rng.random() < 0.1,
        })
    return frames


def line_of(f):
    """One candump -l line for frame f (upper-case hex unless f['lower'])."""
    if f["error"]:
        ident = "%08X" % (0x20000000 | f["id"])
    else:
        ident = ("%08X" if f["extended"] else "%03X") % f["id"]
    if f["rtr"]:
        body = "R"
    else:
        sep = "." if f["dots"] else ""
        body = "".join(sep + "%02X" % b for b in f["data"])
    frame = ident + ("##%X" % f["fd_flags"] if f["fd"] else "#") + body
    if f["lower"]:
        frame = frame.lower()
    line = "(%010d.%06d) %s %s" % (f["seconds"], f["micros"], f["interface"], frame)
    return line + (" " + f["direction"] if f["direction"] else "")


def test_frames_come_back_as_written(tmp_path):
    frames = random_frames(600, seed=5)
    lines = ["# a comment", ""]
    for i, f in enumerate(frames):
        lines.append(line_of(f))
        if i % 50 == 7:
            lines += ["", "# comment"]
    path = tmp_path / "log.txt"
    path.write_text("\n".join(lines) + "\n")
    a = qsmf.read_candump(path)
    assert a.dtype == qsmf.frame_dtype and a.shape == (len(frames),)
    for row, f in zip(a, frames):
        for key in ("seconds", "micros", "interface", "id", "extended", "rtr", "error", "fd",
                    "fd_flags", "len", "direction"):
            assert row[key] == f[key], (key, line_of(f))
        assert bytes(row["data"][:row["len"]]) == f["data"] and not row["data"][row["len"]:].any()
        assert row["t"] == f["seconds"] + f["micros"] * 1e-6


def test_agrees_with_python_can(tmp_path):
    """python-can's CanutilsLogReader (written by others) reads the same file the same way."""
    frames = [f for f in random_frames(400, seed=9)
              if not (f["error"] or f["lower"] or f["dots"])]  # forms python-can does not read
    path = tmp_path / "log.txt"
    path.write_text("".join(line_of(f) + "\n" for f in frames))
    ours = qsmf.read_candump(str(path))
    theirs = list(can.io.CanutilsLogReader(str(path)))
    assert len(ours) == len(theirs) == len(frames)
    for row, m in zip(ours, theirs):
        assert row["id"] == m.arbitration_id and row["extended"] == m.is_extended_id
        assert row["rtr"] == m.is_remote_frame and row["fd"] == m.is_fd
        if m.is_fd:
            assert bool(row["fd_flags"] & 1) == m.bitrate_switch
            assert bool(row["fd_flags"] & 2) == m.error_state_indicator
        assert bytes(row["data"][:row["len"]]) == bytes(m.data)
        assert row["interface"] == m.channel
        assert abs(row["t"] - m.timestamp) < 1e-6


@pytest.mark.parametrize("bad,column,reason", [
    ("1436509053.650713) vcan0 123#00", 1, "line does not start with '(' (timestamp expected)"),
    ("(1436509053.650713) vcan0 12#00", 27, None),
    ("(1436509053.650713) vcan0 123#0", None, "odd number of hex digits in the data"),
    ("(1436509053.650713) vcan0 123#000102030405060708", None,
     "more data bytes than the frame type allows (8 classical, 64 FD)"),
    ("(1436509053.65071) vcan0 123#00", None, "timestamp fraction must be exactly 6 decimal digits"),
    ("(1436509053.650713) vcan0 800#00", None,
     "identifier out of range (11-bit > 0x7FF or 29-bit > 0x1FFFFFFF)"),
    ("(1436509053.650713) vcan0 123#00 X", None, "direction field must be R or T"),
    ("(1436509053.650713) vcan0 123#00\x01", 33, "non-ASCII or control character \\x01"),
])
def test_a_bad_line_names_path_line_column_and_reason(tmp_path, bad, column, reason):
    path = tmp_path / "bad.log"
    path.write_text("# header\n(1436509053.650713) vcan0 123#00\n\n" + bad + "\n"
                    "(1436509053.650714) vcan0 123#01\n")
    with pytest.raises(ValueError) as e:
        qsmf.read_candump(path)
    msg = str(e.value)
    assert msg.startswith(f"{path}: line 4, column "), msg
    if column is not None:
        assert msg.startswith(f"{path}: line 4, column {column}: "), msg
    if reason is not None:
        assert msg.endswith(": " + reason), msg


def test_files_that_cannot_be_read(tmp_path):
    with pytest.raises(FileNotFoundError) as e:
        qsmf.read_candump(tmp_path / "missing.log")
    assert e.value.filename == str(tmp_path / "missing.log")
    with pytest.raises(IsADirectoryError):
        qsmf.read_candump(tmp_path)
    with pytest.raises(TypeError):
        qsmf.read_candump(12)
    empty = tmp_path / "empty.log"
    empty.write_text("")
    a = qsmf.read_candump(empty)
    assert a.shape == (0,) and a.dtype == qsmf.frame_dtype


def test_python_cans_own_log_writer(tmp_path):
    """A log written by python-can's CanutilsLogWriter (the frames as can.Message objects)."""
    msgs = [can.Message(arbitration_id=0x123, data=[0xDE, 0xAD], is_extended_id=False),
            can.Message(arbitration_id=0x1234567, data=list(range(8)), is_extended_id=True),
            can.Message(arbitration_id=0x12, is_fd=True, bitrate_switch=True, data=list(range(12)),
                        is_extended_id=False)]
    path = pathlib.Path(tmp_path / "pc.log")
    w = can.io.CanutilsLogWriter(str(path), channel="vcan0")
    for m in msgs:
        w.on_message_received(m)
    w.stop()
    a = qsmf.read_candump(path)
    assert list(a["id"]) == [0x123, 0x1234567, 0x12]
    assert list(a["extended"]) == [False, True, False] and list(a["fd"]) == [False, False, True]
    assert list(a["len"]) == [2, 8, 12] and a["fd_flags"][2] == 1
    assert bytes(a["data"][2, :12]) == bytes(range(12))
    assert np.all(a["interface"] == "vcan0")
