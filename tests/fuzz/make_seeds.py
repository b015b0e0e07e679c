#!/usr/bin/python3
"""Writes the seed corpora under tests/fuzz/corpus/<target>/ (committed; rerun after editing).

Seeds are the inputs a fuzzer should start from: valid cases the code under test handles in
full, and the known boundaries. libFuzzer mutates them; the ctest replay runs them as they are.
Each target's layout is documented at the top of its fuzz_<target>.cpp.
"""
import math
import os
import struct
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "integration"))
import qsmf_wire  # noqa: E402  the tests' one CRC-8/AUTOSAR, independent of the C++


def write(target, name, data, where="corpus"):
    d = os.path.join(HERE, where, target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


def filter_seeds():
    t = "filter"
    d = lambda *xs: b"".join(struct.pack("<d", x) for x in xs)
    f = lambda *xs: b"".join(struct.pack("<f", x) for x in xs)
    step = [0.0] * 5 + [1.0] * 40
    impulses = [0.0, 0.0, 5.0, 0.0, -5.0, 0.0, 0.0, 1e6, 0.0]
    noisy = [math.sin(0.01 * k) + (0.3 if k % 7 == 0 else 0.0) for k in range(120)]
    bad = [math.nan, math.inf, -math.inf, 1e308, -1e308, 5e-324, -0.0, 1.0]
    paper = (200.0, 4.0, 0.001)
    # double and float, at rest and with reset
    write(t, "double_step", bytes([0]) + d(*paper) + d(*step))
    write(t, "double_impulses", bytes([0]) + d(*paper) + d(*impulses))
    write(t, "double_noisy", bytes([0]) + d(200.0, 1.0, 0.001) + d(*noisy))
    write(t, "double_bad_samples", bytes([0]) + d(*paper) + d(*bad))
    write(t, "double_reset", bytes([8]) + d(*paper) + d(3.0, -100.0) + d(*step))
    write(t, "double_huge_c", bytes([0]) + d(1e300, 1.0, 1e4) + d(1e300, -4e307, 4e307, 0.0))
    write(t, "double_tiny_T", bytes([0]) + d(1.7e308, 1.0, 1e-154) + d(4e307, -4e307, 4e307))
    write(t, "float_step", bytes([1]) + f(*paper) + f(*step))
    write(t, "float_bad_samples", bytes([1]) + f(*paper) + f(*[x if abs(x) < 3e38 or math.isinf(x) or math.isnan(x) else 3e38 for x in bad]))
    write(t, "float_reset", bytes([9]) + f(*paper) + f(1.0, 50.0) + f(*noisy))
    # fixed point: params as double, samples as raw integers of the type
    q = lambda fmt, frac, xs: b"".join(struct.pack(fmt, max(min(round(x * (1 << frac)), (1 << (8 * struct.calcsize(fmt) - 1)) - 1), -(1 << (8 * struct.calcsize(fmt) - 1)))) for x in xs)
    ext32 = struct.pack("<iiiiii", 2**31 - 1, -2**31, 2**31 - 1, -2**31, 0, 2**31 - 1)
    ext16 = struct.pack("<hhhhhh", 2**15 - 1, -2**15, 2**15 - 1, -2**15, 0, 2**15 - 1)
    for mode, name, fmt, frac in ((2, "q16_16", "<i", 16), (3, "q8_24", "<i", 24), (4, "q24_8", "<i", 8), (5, "q1_15", "<h", 15)):
        ext = ext16 if fmt == "<h" else ext32
        write(t, f"{name}_step", bytes([mode]) + d(*paper) + q(fmt, frac, [0.0] * 5 + [0.5] * 40))
        write(t, f"{name}_noisy", bytes([mode]) + d(*paper) + q(fmt, frac, [0.5 * x for x in noisy]))
        write(t, f"{name}_extremes", bytes([mode]) + d(*paper) + ext * 20)
        write(t, f"{name}_reset_extremes", bytes([mode | 8]) + d(2000.0, 8.0, 0.01) + ext[: 2 * struct.calcsize(fmt)] + ext * 10)
    # explicit guard bits (mode bit 4): guard 0 and a middle value for each format
    for sel, name, fmt, frac in ((0, "q16_16", "<i", 16), (1, "q8_24", "<i", 24), (2, "q24_8", "<i", 8), (3, "q1_15", "<h", 15)):
        ext = ext16 if fmt == "<h" else ext32
        for g in (0, 4):
            write(t, f"{name}_guard{g}_noisy", bytes([0x10 | sel, g]) + d(*paper) + q(fmt, frac, [0.5 * x for x in noisy]))
            write(t, f"{name}_guard{g}_extremes", bytes([0x18 | sel, g]) + d(2000.0, 8.0, 0.01) + ext[: 2 * struct.calcsize(fmt)] + ext * 10)
    # variable period (free step with dt)
    dts = [0.001, 0.001, 0.002, 0.0005, 0.0, -0.001, math.nan, math.inf, 3600.0, 5e-324, 0.001]
    write(t, "double_dt", bytes([6]) + d(*paper) + b"".join(d(1.0, x) for x in dts))
    write(t, "double_dt_equal_T", bytes([6]) + d(*paper) + b"".join(d(u, 0.001) for u in step))
    write(t, "float_dt", bytes([7]) + f(*paper) + b"".join(f(1.0, x) for x in dts))


def filter_regressions():
    """Inputs that broke an invariant of the core (found by the fuzzer, minimised by hand), fixed
    in core e0a5320: kept in the replayed corpus as regressions (names start with regression_)."""
    t = "filter"
    d = lambda *xs: b"".join(struct.pack("<d", x) for x in xs)
    f = lambda *xs: b"".join(struct.pack("<f", x) for x in xs)
    kb = lambda name, data: write(t, "regression_" + name, data)
    # step(u, dt): a denormal dt passes the dt > 0 and F*dt*dt > 0 checks but 1/dt is +Inf.
    kb("dt_denormal_inv_dt_inf", bytes([6]) + d(1e308, 1.0, 1.0) + d(1.0, 4e-309, 2.0, 4e-309))
    # validate() accepts c = F*T^2 = 1e308; x1 + v' then overflows to +-Inf.
    kb("c_near_max_x1_inf", bytes([0]) + d(1e300, 1.0, 1e4) + d(*[4e307, -4e307] * 4))
    # reset(x1, x2) accepts any finite x2; x2*T = -1.5e36 per sample, decelerating by alpha*c =
    # 8e9 per sample, runs x1 past FLT_MAX.
    kb("reset_huge_velocity_x1_inf", bytes([9]) + f(200.0, 4.0, 3156.0) + f(0.0, -4.69e32) + f(*[0.0] * 300))
    # FixedCoeffs: T >= 2^31 s with Guard = 0 (q8_24) reaches T_raw = uint32_t(T * 2^0 + 0.5):
    # float-to-integer overflow, undefined behaviour (UBSan: float-cast-overflow).
    kb("q8_24_huge_T_cast_ub", bytes([3]) + d(4.20928e-318, 4.0, 8.786947356069198e158) + struct.pack("<i", 0))
    # The same with explicit Guard = 0 (FixedFilter<q8_24, 0>), which the default guard bits no
    # longer select since the core moved to 12 guard bits.
    kb("q8_24_guard0_huge_T_cast_ub", bytes([0x11, 0]) + d(4.20928e-318, 4.0, 8.786947356069198e158) + struct.pack("<i", 0))


def sealed(can_id, extended, payload):
    return qsmf_wire.seal(can_id, payload, extended)  # CRC-8/AUTOSAR over data id + payload


def frame(header, data, can_id=None):
    """One frame record of fuzz_decoders: header byte, [4-byte id], length byte, data."""
    rec = bytes([header])
    if can_id is not None:
        rec += struct.pack("<I", can_id)
    return rec + bytes([len(data)]) + bytes(data)


def decoder_seeds():
    t = "decoders"
    OWN = 0x20  # header bit: use the channel's input identifier
    enc = lambda cnt, ts, alive: sealed(0x100, False, struct.pack("<IHB", cnt & 0xFFFFFFFF, ts & 0xFFFF, alive & 0xFF))
    uls = lambda echo, ts, alive: sealed(0x110, False, struct.pack("<HHB", echo, ts & 0xFFFF, alive & 0xFF))
    # a clean stream for every channel type, sane config 0
    for typ in range(4):
        for flags, tag in ((0x00, "velocity"), (0x01, "angle"), (0x25, "angle_sensor_time_start")):
            stream = b"".join(frame(OWN, enc(1000 + 7 * k - (k * k) // 50, 1000 * k, k)) for k in range(60))
            write(t, f"encoder{typ}_{tag}", bytes([typ, flags, 0, 0]) + stream)
    # counter wrap, lost frames, repeats, jumps
    wrap = [0xFFFFFFF0 + 3 * k for k in range(12)]
    stream = b"".join(frame(OWN, enc(c, 1000 * k, k if k != 5 else 4)) for k, c in enumerate(wrap))
    stream += frame(OWN, enc(50, 20000, 20)) + frame(OWN, enc(10**9, 21000, 21)) + frame(OWN, enc(10**9 + 5, 22000, 22))
    write(t, "encoder_wrap_lost_repeat_jump", bytes([0, 0x01, 0, 1]) + stream)
    for typ in (4, 5, 6):
        for flags, tag in ((0x08, "noecho_max"), (0x00, "noecho_zero"), (0x10, "noecho_hold"), (0x2C, "sensor_time")):
            echoes = [2900 + 20 * k if k % 9 else 0xFFFF for k in range(50)] + [60001, 65534]
            stream = b"".join(frame(OWN, uls(e, 10000 * k, k)) for k, e in enumerate(echoes))
            write(t, f"ultrasonic{typ}_{tag}", bytes([typ, flags, 2, 0]) + stream)
    # malformed frames of every kind on a good stream
    bad = b""
    good = enc(100, 0, 0)
    bad += frame(OWN, good)
    for n in range(0, 9):
        bad += frame(OWN, good[:n]) if n != 8 else b""
    bad += frame(OWN | 0x02, b"")                       # RTR
    bad += frame(OWN | 0x04, good)                      # FD
    bad += frame(0x08 | 0x80, bytes(8), 0x20000004)     # error frame
    bad += frame(OWN | 0x01, good)                      # 29-bit on an 11-bit channel
    bad += frame(0x80, good, 0x123)                     # unknown identifier
    flipped = bytearray(enc(101, 1000, 1)); flipped[2] ^= 0x10
    bad += frame(OWN, bytes(flipped))                   # bad CRC
    bad += frame(OWN, enc(101, 1000, 0))                # repeated alive
    bad += frame(OWN, enc(102, 2000, 1))
    write(t, "encoder_malformed", bytes([0, 0x01, 0, 0]) + bad)
    # receive-time source: steps of 1 ms, 0 (same time), backwards, half an hour
    steps = [1000, 1000, 0, 1000, -5000, 1000, 2000 * 10**6, 1000]
    for typ in (0, 1, 4, 5):
        mk = (lambda k: enc(10 * k, 0, k)) if typ < 4 else (lambda k: uls(2900 + k, 0, k))
        write(t, f"receive_time{typ}", bytes([typ, 0x81 if typ < 4 else 0x88, 0, 0]) +
              b"".join(struct.pack("<i", steps[k % len(steps)]) + frame(OWN, mk(k)) for k in range(40)))
    # raw config: paper parameters given as raw bits
    raw = struct.pack("<ddddd", 200.0, 4.0, 0.001, 20.0, 80.0) + struct.pack("<IIH", 4096, 1000, 60000)
    write(t, "encoder_raw_config", bytes([1, 0x41]) + raw + b"".join(frame(OWN, enc(10 * k, 1000 * k, k)) for k in range(30)))
    write(t, "ultrasonic_raw_config", bytes([5, 0x48]) + raw + b"".join(frame(OWN, uls(3000 + k, 10000 * k, k)) for k in range(30)))
    # output and status parsers
    outp = sealed(0x200, False, [1, 2, 3, 4, 5, 6, 0x31])
    stat = sealed(0x700, False, [0, 0xFF, 1, 0, 0, 0, 7])
    stat_bad = sealed(0x700, False, [16, 0xFF, 1, 0, 0, 0, 7])
    write(t, "parsers", bytes([7, 0]) + b"".join(bytes([h]) + struct.pack("<I", i) + bytes([len(d)]) + d
                                              for h, i, d in ((0, 0x200, outp), (0, 0x700, stat), (0, 0x700, stat_bad),
                                                              (0x10, 0x1234567, bytes(8)), (1, 0x1234567, bytes(3)))))


def candump_seeds():
    t = "candump"
    lines = [
        "(1436509053.650713) vcan0 123#DEADBEEF",
        "(0000000001.000002) can0 12345678#1122334455667788",
        "(1436509053.650713) vcan0 123#",
        "(1436509053.650713) vcan0 123#R",
        "(1436509053.650713) vcan0 123#R5",
        "(1436509053.650713) vcan0 123##1DEADBEEF",
        "(1436509053.650713) vcan0 123##3" + "AB" * 64,
        "(1436509053.650713) vcan0 20000004#0004000000000000",
        "(1436509053.650713) vcan0 123#de.ad.be.ef R",
        "(1436509053.650713) vcan0 1FFFFFFF#00 T",
        "(1436509053.650713) vcan0 100#E80300000000002A",
        # refused ones, one per error
        "",
        "1436509053.650713 vcan0 123#00",
        "(14x6509053.650713) vcan0 123#00",
        "(1436509053650713) vcan0 123#00",
        "(1436509053.65071) vcan0 123#00",
        "(1436509053.650713 vcan0 123#00",
        "(1436509053.650713)",
        "(1436509053.650713) averyveryverylongifname 123#00",
        "(1436509053.650713) vcan0",
        "(1436509053.650713) vcan0 1234#00",
        "(1436509053.650713) vcan0 12G#00",
        "(1436509053.650713) vcan0 800#00",
        "(1436509053.650713) vcan0 123##G00",
        "(1436509053.650713) vcan0 123#R9",
        "(1436509053.650713) vcan0 123#ZZ",
        "(1436509053.650713) vcan0 123#ABC",
        "(1436509053.650713) vcan0 123#112233445566778899",
        "(1436509053.650713) vcan0 123##0" + "00" * 9,
        "(1436509053.650713) vcan0 123#00 X",
        "(1436509053.650713) vcan0 123#00 R extra",
        "(1436509053.650713) vcan0 123#\xc3\xa9",
        "(1436509053.650713) vcan0 123#00\x0011",
        "(1436509053.650713) vc\x1ban0 123#00",
    ]
    for i, line in enumerate(lines):
        raw = line.encode("latin-1").decode("unicode_escape").encode("latin-1")
        write(t, f"line{i:02d}", bytes([0]) + raw)
    frames = ["123#DEADBEEF", "12345678#", "123#R", "123##2" + "00" * 12, "20000080#0000000000000000", "7FF#0.1.2"]
    for i, fr in enumerate(frames):
        write(t, f"frame{i:02d}", bytes([1]) + fr.encode())
    log = "\n".join(lines[:11]) + "\n# comment\n\n" + "\r\n".join(lines[:3]) + "\n"
    write(t, "log_good", bytes([2]) + log.encode())
    write(t, "log_error_line5", bytes([2]) + ("\n".join(lines[:4] + ["(1.000000) vcan0 123#ABC"] + lines[:2])).encode())


def cli_seeds():
    t = "cli"
    samples = "0\n0.5\n  1.25  \n\n-3e-5\n1e308\n-1e308\ninf\n-Infinity\nnan\n0x1p-3\n+7\n4.9e-324\n1\n"
    bad = ["1.2.3", "5abc", " 1", "--", "1e", "\t", "\xff\xfe", "1,2",
           # control bytes inside a value (issue 15): refused naming line and character
           "2\x003", "\x00", "1\x01", "\x1b[31m1", "1\x7f", "1\r2", "\x0c1", "1\\\\x00"]
    for i in range(14):
        if i in (12, 13):
            text = ("t,pos,vel\n" if i == 13 else "") + "".join(f"{k * 0.001},{0.1 * k},{k}\n" for k in range(20)) + "1,2\n"
        else:
            text = samples
        write(t, f"opts{i:02d}", bytes([i]) + text.encode())
    for j, b in enumerate(bad):
        write(t, f"bad{j}", bytes([0]) + ("1\n" + b + "\n2\n").encode("latin-1").decode("unicode_escape").encode("latin-1"))
    # CSV (option sets 12: --column 2, 13: --column pos) with a control byte in the read column,
    # in another column and in the header; and a CRLF file, which is fine.
    csv = [(12, b"0,1\n0,2\x003\n0,3\n"), (12, b"0\x00,1\n"), (13, b"t,p\x00os\n0,1\n"),
           (13, b"t,pos\n0,1,\x01\n"), (12, b"0,1\r\n0,2\r\n0,3\r\n"), (0, b"1\r\n2\r\n\r\n3\r\n")]
    for j, (opts, text) in enumerate(csv):
        write(t, f"control{j}", bytes([opts]) + text)
    argvs = [
        ["--F", "200", "--alpha", "4", "--T", "0.001"],
        ["--F", "0", "--alpha", "4", "--T", "0.001"],
        ["--F", "200", "--alpha", "0.5", "--T", "0.001"],
        ["--F", "200", "--alpha", "4", "--T", "-1"],
        ["--F", "nan", "--alpha", "4", "--T", "0.001"],
        ["--F", "1e300", "--alpha", "4", "--T", "1e4", "--type", "q16_16"],
        ["--filter", "median", "--window", "4", "--T", "0.001"],
        ["--filter", "butterworth", "--cutoff", "600", "--T", "0.001"],
        ["--filter", "one-euro", "--min-cutoff", "1", "--beta", "-1", "--T", "0.001"],
        ["--F", "200", "--F", "300", "--alpha", "4", "--T", "0.001"],
        ["--bogus"],
        ["--help"],
        ["--F"],
        ["--v0", "1", "--F", "200", "--alpha", "4", "--T", "0.001"],
        # --range (issue 18): parsed even when the option check then refuses it
        ["--candump", "x.log", "--dbc", "x.dbc", "--signal", "M.S", "--range", "-55:55", "--F", "200",
         "--alpha", "4", "--T", "0.01"],
        ["--candump", "x.log", "--dbc", "x.dbc", "--signal", "M.S", "--range=off", "--F", "200", "--alpha",
         "4", "--T", "0.01"],
        ["--range", "5:1", "--F", "200", "--alpha", "4", "--T", "0.001"],
        ["--range", "nan:1e999", "--F", "200", "--alpha", "4", "--T", "0.001"],
    ]
    for k, a in enumerate(argvs):
        write(t, f"argv{k:02d}", bytes([0x80]) + b"\0".join(x.encode() for x in a))


def config_seeds():
    t = "config"
    root = os.path.dirname(os.path.dirname(HERE))
    for name, path in (("example", "boards/linux/qsmf-node.example.conf"), ("integration", "tests/integration/node_test.conf"),
                       ("reliability", "tests/reliability/reliability_node.conf")):
        with open(os.path.join(root, path), "rb") as f:
            write(t, name, f.read())
    small = [
        "[channel a]\nsensor = encoder\ninput_id = 0x100\nF = 200\nalpha = 4\nT = 0.001\npolicy = fixed\n",
        "[channel u]\nsensor = ultrasonic\ninput_id = 0x00000110\nF = 200\nalpha = 2\nT = from-timestamps\ntimestamps = receive\nno_echo = no-sample\n",
        "[node]\nstatus_period_ms = 0\n[channel a]\nsensor = encoder\nmode = angle\nunit = rad\ninput_id = 7FF\nF = 1e6\nalpha = 1\nT = 0.0005\nstale_timeout_ms = 5\n",
        "[channel a]\nsensor = encoder\ncolour = red\n",
        "[channel a]\nsensor encoder\n",
        "[node\n",
        "key = value\n",
        "[channel a]\n[channel a]\n",
        "",
        # control bytes (issue 15): in a value, a key, a section name, a comment; a CRLF file
        "[channel a]\nsensor = encoder\nF = 2\x003\n",
        "[channel a]\nsen\x01sor = encoder\n",
        "[chan\x00nel a]\n",
        "[channel a]  # \x1b[31m red\n",
        "[channel a]\r\nsensor = encoder\r\ninput_id = 0x100\r\nF = 200\r\nalpha = 4\r\nT = 0.001\r\n",
        # range (issue 18): only for sensor = dbc, and its value's errors
        "[channel a]\nsensor = encoder\ninput_id = 0x100\nF = 200\nalpha = 4\nT = 0.001\nrange = -1:1\n",
        "[channel a]\nsensor = dbc\nsignal = M.S\nrange = 5:1\n",
        "[channel a]\nsensor = dbc\nrange = off\nrange = off\n",
    ]
    for i, text in enumerate(small):
        write(t, f"small{i}", text.encode())


def recording_seeds():
    """fuzz_recording: byte 0 picks the columns (bits 0-1: input "", "u", "pos", "t"; bit 2: truth),
    the rest is the CSV text."""
    t = "recording"
    good = "t,u,truth\n" + "".join(f"{k * 0.001!r},{math.sin(k * 0.1)!r},{math.sin(k * 0.1) * 0.9!r}\n" for k in range(30))
    texts = [
        (1 | 4, good),
        (0, good),
        (2, 't, "pos" ,vel\n0, 1 ,0\n0.001,"2",0\n0.002,nan,0\n0.003,,0\n'),
        (1, "u\r\n1\r\n2\r\n\r\n3\r\n"),
        (1, "u\n1e999\n-1e999\n1e-400\ninf\n-Infinity\n0x1p-3\n+7\n"),
        (1, "u\n1\n2\x003\n4\n"),          # issue 15: a NUL in a cell
        (1 | 4, "u,truth\n1,1\n2,2\x01\n"),  # a control byte in the truth column
        (1, "u,x\n1,2\n1,\x7f\n"),           # in a column nobody reads
        (1, "u\x00,v\n1,2\n"),                # in the header
        (1, "u\n1\n2\r3\n"),                 # a bare CR inside a line
        (1, "u\n1\n\x0c\n2\n"),             # a line of a form feed is not blank
        (1, "u\n1\nabc\n"),
        (2, "u,v\n1,2\n"),
        (1 | 4, "u\n1\n2\n"),
        (3, "t\n1\n2\n"),
        (1, "u\n1\n"),
        (1, ""),
        (1, "u,v\n1\n2,3\n"),
        (0, "p\xc3\xa9,\xff\xfe\n1,2\n3,4\n"),
        (1, "u\n1\\x00\n2\n"),
    ]
    for i, (sel, text) in enumerate(texts):
        write(t, f"csv{i:02d}", bytes([sel]) + text.encode("latin-1"))


def dbc_seeds():
    t = "dbc"
    root = os.path.dirname(os.path.dirname(HERE))
    for name, path in (("vehicle", "tests/hal/dbc/vehicle.dbc"), ("robot", "tests/hal/dbc/robot.dbc"),
                       ("layouts", "tests/hal/dbc/generated/layouts.dbc"), ("qsmf", "hal/qsmf.dbc")):
        with open(os.path.join(root, path), "rb") as f:
            write(t, name, f.read())
    small = [
        # one of each construct the reader acts on
        'BO_ 100 M: 8 A\n SG_ S : 7|16@0- (0.01,-40) [-100|100] "deg" B,C\n SG_ C : 60|4@1+ (1,0) [0|15] "" B\n',
        'BO_ 2147483748 X: 64 A\n SG_ F : 3|32@1- (1,0) [0|0] "" B\n SG_ D : 327|64@0- (2,1) [0|0] "" B\n'
        'BA_DEF_ BO_ "VFrameFormat" ENUM "StandardCAN","ExtendedCAN","reserved","J1939PG","reserved","reserved","reserved",'
        '"reserved","reserved","reserved","reserved","reserved","reserved","reserved","StandardCAN_FD","ExtendedCAN_FD";\n'
        'BA_ "VFrameFormat" BO_ 2147483748 15;\nSIG_VALTYPE_ 2147483748 F : 1;\nSIG_VALTYPE_ 2147483748 D : 2;\n',
        'BO_ 200 MX: 8 A\n SG_ Sel M : 0|8@1+ (1,0) [0|0] "" B\n SG_ A m0 : 8|16@1+ (1,0) [0|0] "" B\n'
        ' SG_ B m1 : 8|32@1- (0.5,0) [0|0] "" B\n SG_ E m2M : 40|8@1+ (1,0) [0|0] "" B\nSG_MUL_VAL_ 200 E Sel 2-2;\n',
        'VERSION ""\nNS_ :\n\tCM_\nBS_: 500 : 1,2\nBU_: A B\nCM_ "multi\nline ; \\" text";\n'
        'BA_DEF_ BO_ "VFrameFormat" STRING ;\nBA_DEF_DEF_ "VFrameFormat" "StandardCAN_FD";\nBO_ 1 M: 12 A\n',
        'BO_ 3221225472 VECTOR__INDEPENDENT_SIG_MSG: 0 Vector__XXX\n SG_ Lone : 0|8@1+ (1,0) [0|0] "" Vector__XXX\n',
        # malformed: each refused with a line
        'BO_ 100 M: 8 A\n SG_ S : 60|8@1+ (1,0) [0|0] "" B\n',
        'CM_ BO_ 100 "no semicolon"\nBO_ 100 M: 8 A\n',
        'BO_ 100 M: 12 A\n',
        '"unterminated\n',
        'BO_ 100 M: 8 A\n SG_ S : 0|8@1+ (1,0) [0|0] "" B\nSIG_VALTYPE_ 100 S : 1;\n',
    ]
    for i, text in enumerate(small):
        write(t, f"small{i}", text.encode())
    # Issue 24, libFuzzer's minimised input: a unit string across a line break, which the writer
    # wrote back as it was (its own reader then refused the file); now refused at line 2.
    write(t, "regression_unit_line_break", b'BO_ 8 X:6 A\nSG_ F:3|2@1-(1,0)[0|0]"\n"')


TARGETS = {"filter": filter_seeds, "filter-regressions": filter_regressions, "decoders": decoder_seeds,
           "candump": candump_seeds, "cli": cli_seeds, "config": config_seeds, "recording": recording_seeds,
           "dbc": dbc_seeds}

if __name__ == "__main__":
    for name in sys.argv[1:] or TARGETS:
        TARGETS[name]()
