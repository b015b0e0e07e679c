"""qsmf: the realtime quadratic sliding mode filter (Jin, Kikuuwe and Yamamoto, algorithm (21))
and its comparators, for numpy arrays, computed by qsmf's C++ core: the same bits as qsmf-filter,
the node and the firmware.

    import qsmf
    x1, x2 = qsmf.filter(u, F=200, alpha=4, T=0.001)       # a whole array, one C++ loop
    f = qsmf.Filter(200, 4, 0.001)                        # a stateful filter
    y = f.step(0.5); x1, x2 = f(u)                        # one sample; an array, continuing

Functions (u a 1-D array; they return (x1, x2): the filtered value and its derivative per second):
    filter(u, F, alpha, T)        esds_be(u, F, T)         esds_euler(u, F, T)    esds_rk4(u, F, T)
    butterworth(u, cutoff, T)     median(u, window, T)     one_euro(u, T, min_cutoff, beta, d_cutoff)
    kalman(u, ratio, T)           velocity_stage(u, F, alpha, T, ratio): x1 of filter, x2 of a
                                  kalman on that x1
    gated_stage(u, F, alpha, T, ratio, gate): x1 of filter, x2 of a kalman on the samples
                                  within gate of that x1 (no dt=)
    auto(u, T, F_min=None, F_max=None, ...) or filter(u, "auto", T=T, ...): qsmf choosing its
                                  own F while it runs (AutoFilter); the range, when not given,
                                  is the one tune() searches on u
each with the keywords dtype= ('float64', 'float32', 'q16_16', 'q8_24', 'q24_8', 'q1_15'),
x0=, v0= (the start state; default: start at the first accepted sample, at rest), and for filter,
esds_be, kalman and velocity_stage in float types dt= (one period per sample). Each is its class
(Filter, EsdsBe, EsdsEuler, EsdsRk4, Butterworth, Median, OneEuro, Kalman, VelocityStage,
GatedStage, AutoFilter) called
once on u.

Samples the filter refuses (NaN, Inf, beyond its range) hold the output and are counted (the
classes' .rejected); the functions then warn with RejectedSampleWarning, as qsmf-filter prints
its summary on standard error. Invalid parameters raise ValueError naming the parameter and the
core's reason; input that is not a 1-D array of real numbers raises TypeError.

read_candump(path) reads a candump -l log into a structured array (see frame_dtype);
decode(frames, config, channel) turns one qsmf-node channel's frames into the samples its filter
sees (u, dt) and the filter's outputs (x1, x2); tune(u, T) chooses F and alpha from a recording
(qsmf-tune's result).

__version__ is qsmf's version and __git_revision__ the git revision the module was built from
(None outside a git checkout): what qsmf-filter --version and the other programs print.
The whole API, with examples and the speed table: docs/python.md in the qsmf sources.
"""
import warnings as _warnings

try:
    from . import _qsmf
except ImportError as e:
    raise ImportError(
        f"qsmf: the compiled module _qsmf is not beside {__file__} ({e}); import qsmf from the "
        "build tree (PYTHONPATH=build/default/tools/python) or from an installed copy (cmake "
        "--install), with Debian's /usr/bin/python3") from e
from ._qsmf import (AutoFilter, Butterworth, EsdsBe, EsdsEuler, EsdsRk4, Filter, GatedStage, Kalman, Median, OneEuro,
                    Status, VelocityStage, __git_revision__, __version__, frame_dtype,
                    read_candump)

__all__ = [
    "AutoFilter", "auto", "Butterworth", "EsdsBe", "EsdsEuler", "EsdsRk4", "Filter", "GatedStage", "Kalman", "Median", "OneEuro",
    "Status", "VelocityStage", "RejectedSampleWarning", "butterworth", "decode", "esds_be",
    "esds_euler", "esds_rk4", "filter", "frame_dtype", "gated_stage", "kalman", "median", "one_euro",
    "read_candump", "tune", "validate", "velocity_stage",
]

for _cls in (AutoFilter, Butterworth, EsdsBe, EsdsEuler, EsdsRk4, Filter, GatedStage, Kalman, Median, OneEuro, Status,
             VelocityStage):
    _cls.__module__ = "qsmf"
read_candump.__module__ = "qsmf"

#: validate(F, alpha, T, *, dtype='float64') -> Status: the core's validate() (qsmf::validate,
#: or validate_fixed for the Q formats). Status.reason is qsmf::to_string(status).
validate = Filter.validate


def _restore(*state):
    """Rebuilds a pickled filter (the filters' __reduce__ names this function)."""
    return _qsmf._restore(*state)


class RejectedSampleWarning(UserWarning):
    """Samples were refused by the filter (NaN, Inf or out of its range): the output held its
    last value there. The count is in the message; the classes keep it in .rejected."""


def _run(f, u, dt=None):
    x1, x2 = f(u, dt)
    if f.rejected:
        _warnings.warn(f"{f.rejected} samples rejected (NaN, Inf or out of the filter's range): "
                       "the output held its last value", RejectedSampleWarning, stacklevel=3)
    if f.clamped:
        _warnings.warn(f"{f.clamped} samples clamped to the range of {f.dtype}",
                       RejectedSampleWarning, stacklevel=3)
    return x1, x2


def _dt_of(u, t, T, dt):
    """The periods of time stamps t (s), as qsmf-filter --time-column steps: from the last sample
    the filter took (a NaN or infinite one is refused and holds), T for the first."""
    import numpy as np
    if dt is not None:
        raise ValueError("t and dt: give one of them (t: time stamps; dt: one period per sample)")
    t = np.asarray(t, dtype=np.float64)
    u = np.asarray(u)
    if t.ndim != 1 or t.shape != u.shape:
        raise ValueError(f"t: {t.shape} time stamps for {u.shape} samples (one per sample)")
    bad = ~np.isfinite(t)
    if bad.any():
        raise ValueError(f"t[{int(np.argmax(bad))}] is not a finite number")
    if t.size > 1:
        step = np.diff(t)
        if (step <= 0).any():
            k = int(np.argmax(step <= 0)) + 1
            raise ValueError(f"t[{k}] = {t[k]!r} is not after t[{k - 1}] = {t[k - 1]!r}: the times "
                             "must increase")
    taken = np.isfinite(u.astype(np.float64, copy=False))
    last = np.where(taken, t, -np.inf)
    last = np.maximum.accumulate(last)  # the time of the last sample taken, up to k
    out = np.empty(t.size)
    if t.size:
        out[0] = T
        prev = np.concatenate(([-np.inf], last[:-1]))
        out[1:] = np.where(np.isfinite(prev[1:]), t[1:] - prev[1:], T)
    return out


def filter(u, F, alpha=None, T=None, *, dtype="float64", x0=None, v0=None, dt=None, t=None,
           **auto_options):
    """(x1, x2) of algorithm (21) over the 1-D array u: Filter(F, alpha, T, ...)(u, dt). With
    t= (time stamps in s, increasing), each sample steps over the interval since the last one
    the filter took, as qsmf-filter --time-column does (float types).

    F='auto' is auto(u, T, alpha=..., ...): qsmf choosing its own F (alpha='auto' chooses alpha
    too, adapt_alpha=True), as qsmf-filter --F auto [--alpha auto]; auto_options are auto()'s."""
    if isinstance(F, str) and F == "auto":
        if isinstance(alpha, str) and alpha == "auto":
            auto_options["adapt_alpha"] = True
        elif alpha is not None:
            auto_options["alpha"] = alpha
        return auto(u, T, dtype=dtype, x0=x0, v0=v0, dt=dt, t=t, **auto_options)
    if auto_options:
        raise TypeError(f"filter(): unexpected keyword {next(iter(auto_options))!r} (it is for "
                        "F='auto')")
    if alpha is None or T is None:
        raise TypeError("filter(u, F, alpha, T): alpha and T are needed (or F='auto')")
    if t is not None:
        dt = _dt_of(u, t, T, dt)
    return _run(Filter(F, alpha, T, dtype=dtype, x0=x0, v0=v0), u, dt)


def esds_be(u, F, T, *, dtype="float64", x0=None, v0=None, dt=None, t=None):
    """(x1, x2) of ESDS-BE, algorithm (22) (= filter with alpha = 1); t= as for filter()."""
    if t is not None:
        dt = _dt_of(u, t, T, dt)
    return _run(EsdsBe(F, T, dtype=dtype, x0=x0, v0=v0), u, dt)


def esds_euler(u, F, T, *, dtype="float64", x0=None, v0=None):
    """(x1, x2) of ESDS (1) integrated with forward Euler (float64, float32)."""
    return _run(EsdsEuler(F, T, dtype=dtype, x0=x0, v0=v0), u)


def esds_rk4(u, F, T, *, dtype="float64", x0=None, v0=None):
    """(x1, x2) of ESDS (1) integrated with classical RK4 (float64, float32)."""
    return _run(EsdsRk4(F, T, dtype=dtype, x0=x0, v0=v0), u)


def butterworth(u, cutoff, T, *, dtype="float64", x0=None, v0=None):
    """(x1, x2) of the 2nd-order Butterworth low-pass; x2 = (x1(k) - x1(k-1)) / T."""
    return _run(Butterworth(cutoff, T, dtype=dtype, x0=x0, v0=v0), u)


def median(u, window, T, *, dtype="float64", x0=None, v0=None):
    """(x1, x2) of the causal running median of `window` samples; x2 = (x1(k) - x1(k-1)) / T."""
    return _run(Median(window, T, dtype=dtype, x0=x0, v0=v0), u)


def one_euro(u, T, min_cutoff=1.0, beta=0.0, d_cutoff=1.0, *, dtype="float64", x0=None,
             v0=None):
    """(x1, x2) of the 1-euro filter; x2 = (x1(k) - x1(k-1)) / T."""
    return _run(OneEuro(T, min_cutoff, beta, d_cutoff, dtype=dtype, x0=x0, v0=v0), u)


def kalman(u, ratio, T, *, dtype="float64", x0=None, v0=None, dt=None):
    """(x1, x2) of the constant-velocity Kalman filter in steady state (float64, float32); x2 is
    its velocity state. ratio = sigma_a / sigma_n in 1/s^2 (Kalata's tracking index / T^2)."""
    return _run(Kalman(ratio, T, dtype=dtype, x0=x0, v0=v0), u, dt)


def velocity_stage(u, F, alpha, T, ratio, *, dtype="float64", x0=None, v0=None, dt=None):
    """(x1, x2) of the velocity stage (float64, float32): x1 of algorithm (21), x2 the velocity
    of a constant-velocity Kalman filter with this ratio on that x1 (qsmf-filter --velocity-stage)."""
    return _run(VelocityStage(F, alpha, T, ratio, dtype=dtype, x0=x0, v0=v0), u, dt)


def gated_stage(u, F, alpha, T, ratio, gate, *, dtype="float64", x0=None, v0=None):
    """(x1, x2) of the gated stage (float64, float32): x1 of algorithm (21), x2 the velocity of a
    constant-velocity Kalman filter with this ratio on the samples within gate of that x1, coasting
    through the others (qsmf-filter --gated-stage). No dt=: its period is T."""
    return _run(GatedStage(F, alpha, T, ratio, gate, dtype=dtype, x0=x0, v0=v0), u, None)


def auto(u, T, F_min=None, F_max=None, *, F_start=0.0, alpha=4.0, ladder=4.0, memory_s=10.0,
         margin=0.05, objective="value", adapt_alpha=False, search="auto", dtype="float64",
         x0=None, v0=None, dt=None, t=None):
    """(x1, x2) of qsmf::AutoFilter over u: AutoFilter(T, F_min, F_max, ...)(u, dt), qsmf choosing
    and re-choosing its own F in [F_min, F_max] while it runs (float64, float32). Without F_min
    and F_max the range is the one tune(u, T) searches (qsmf-filter --F auto takes the same).
    objective='derivative' scores x2's error instead of x1's; adapt_alpha=True chooses alpha too,
    from alpha x 2^i within [1, 8]. search='auto' (the default) chooses with two lanes that climb
    towards the better F ('hill') for the objective value at a fixed alpha and on the ladder
    ('ladder') otherwise. For the F it chose over time, run AutoFilter sample by sample
    (f.step(u); f.F, f.alpha, f.switches)."""
    if (F_min is None) != (F_max is None):
        raise ValueError("F_min and F_max: give both, or neither (the range tune() searches on u)")
    if F_min is None:
        F_min, F_max = _qsmf._searched_F_range(u, T)
    if t is not None:
        dt = _dt_of(u, t, T, dt)
    return _run(AutoFilter(T, F_min, F_max, F_start=F_start, alpha=alpha, ladder=ladder,
                           memory_s=memory_s, margin=margin, objective=objective,
                           adapt_alpha=adapt_alpha, search=search, dtype=dtype, x0=x0, v0=v0),
                u, dt)


_KINDS = ("none", "sample", "hold")


def decode(frames, config, channel):
    """decode(frames, config, channel) -> dict of 1-D arrays, one row per frame qsmf-node routes
    to [channel NAME] of the qsmf-node config file `config`, through the HAL's own Channel (the
    decoder, the sensor's codec and the filter qsmf-node runs):

      frame   int64    the row's index in frames        t        float64  its time (s)
      reject  str      why the decoder refused it ('' accepted; 'crc', 'length', ... as
                       qsmf-node --stats names them rejected_<reason>)
      lost    uint32   frames lost just before it (alive-counter gap)
      kind    str      'sample', 'hold' (no sample: the filter holds) or 'none' (nothing yet,
                       e.g. an encoder's first frame)
      u, dt   float64  the sample the filter steps on and its period (s); NaN where none
                       (dt is set for holds)
      x1, x2  float64  the channel's filter after the frame, in the codec's units (deg, rad,
                       cm) and per second
      published bool   the node sent an output frame for it

    and 'params': the channel's F, alpha, T, dtype ('float32', 'float64', 'q16_16' for the
    policies float, double, fixed), start_at_first_sample, from_timestamps. So that
        m = np.isin(d["kind"], ("sample", "hold"))
        qsmf.filter(d["u"][m], p["F"], p["alpha"], p["T"], dtype=p["dtype"], dt=d["dt"][m])
    gives d["x1"][m], d["x2"][m] (dt= only for the float dtypes; a start_at_first_sample channel).
    A channel with F = auto runs its AutoFilter: params then has F_auto True, F_min and F_max (F is
    the first F), and AutoFilter(p["T"], p["F_min"], p["F_max"], F_start=p["F"],
    alpha=p["alpha"], dtype=p["dtype"])(u, dt) gives its outputs (F_auto is False otherwise).
    frames is what read_candump returns. Errors: a config that does not parse, or has no such
    channel, raises ValueError naming the file (and line); frames of another dtype TypeError.
    """
    import numpy as np
    d = _qsmf._decode(frames, config, channel)
    d["reject"] = np.array(_qsmf._reject_names, dtype="<U16")[d["reject"]]
    d["kind"] = np.array(_KINDS, dtype="<U6")[d["kind"]]
    return d


def tune(u, T=None, *, t=None, sentinels=(), range=None, alphas=None, score="sure",
         objective="value"):
    """tune(u, T=None, *, t=None, sentinels=(), range=None, alphas=None, score='sure',
    objective='value') -> dict: qsmf's F and alpha chosen from the recording u (1-D, period T
    seconds, or time stamps t in seconds, one per sample) alone, by the
    tuner qsmf-tune runs (qsmf::tune; the method and its limits: docs/tuning.md). The dict is what
    qsmf-tune --format json prints: 'F', 'alpha', 'T', 'objective', 'expected_rmse' (x1's),
    'expected_rmse_x2' (x2's, per second), 'expected_lag_s', 'diagnostics' (noise, impulses, the
    searched range, ...), 'warnings' (a list of str), 'hold_sentinels' when sentinels are given
    (True: feed them to the filter as NaN, the node's no_echo = no-sample), and with
    objective='both' 'both' (whether one choice serves both outputs, how close it got, and each
    objective's own choice).

    objective: 'value' minimises the error of x1, 'derivative' that of x2 (a velocity from an
    angle or encoder counts), 'both' keeps each close to its own best.
    t: the samples' time stamps (s, increasing; a logger's jittered ones): T is their median
    interval unless given, the readings are put onto that one period as qsmf-tune
    --time-column puts them, and the dict's 'timestamps' says how much the intervals jitter.

    sentinels: values that mean "no reading" (an ultrasonic sensor's 0 cm or its maximum range);
    range=(lo, hi): plausible readings, others are impulses; alphas: the alphas to choose from
    (default 1, 1.5, 2, 3, 4, 6, 8); score: 'sure' (Stein's unbiased risk estimate) or
    'prediction'; objective: 'value', or 'derivative' to choose the velocity too (the dict's
    'velocity': 'estimator' 'stage' or 'x2' and the stage's 'ratio', as qsmf-tune --objective
    derivative; 'qsmf_filter_args' are the qsmf-filter options of the choice, and
    velocity_stage(u, F, alpha, T, ratio) gives its velocity). NaN and Inf samples are skipped and
    counted. Input the tuner cannot work with
    (T not > 0, too few samples, every sample masked, a bad option) raises ValueError saying why;
    u that is not a 1-D array of real numbers TypeError.

        r = qsmf.tune(u, 0.001)
        x1, x2 = qsmf.filter(u, r["F"], r["alpha"], r["T"])
    """
    import json
    if range is not None:
        range = tuple(range)
        if len(range) != 2:
            raise ValueError(f"range: expected (lo, hi), got {range!r}")
    return json.loads(_qsmf._tune(u, T, t, list(sentinels), range,
                                  None if alphas is None else list(alphas), score, objective))
