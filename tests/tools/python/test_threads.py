"""Threads: an array call releases the GIL for its loop (another Python thread runs meanwhile),
calls on different filters run side by side with the results of sequential calls, and calls on
one shared filter take turns without corrupting its state.
"""
import sys
import threading

import numpy as np

import qsmf


def test_an_array_call_releases_the_gil():
    """With the switch interval at 1000 s the interpreter never takes the GIL from a thread: the
    main thread can run only where the worker blocks or releases it. The main thread waits for
    the worker to be about to call the filter; if the call held the GIL for its loop, the main
    thread could run again only after the worker finished, and would always find `finished`
    set. Whether the main thread is scheduled during one loop is up to the OS, so the test tries
    a few times; held, it fails every time."""
    u = np.random.default_rng(0).normal(size=2_000_000)
    old = sys.getswitchinterval()
    sys.setswitchinterval(1000.0)
    inside = []
    try:
        for attempt in range(10):
            about_to_call, finished, errors = threading.Event(), threading.Event(), []

            def worker():
                try:
                    f = qsmf.Filter(200, 4, 0.001)
                    about_to_call.set()
                    f(u)
                except BaseException as e:  # reported below
                    errors.append(e)
                finished.set()

            t = threading.Thread(target=worker)
            t.start()
            about_to_call.wait()
            inside.append(not finished.is_set())
            t.join()
            assert not errors, errors
            if inside[-1]:
                break
    finally:
        sys.setswitchinterval(old)
    assert any(inside), f"the main thread never ran during the call ({len(inside)} attempts)"


def test_filters_in_parallel_threads_give_the_sequential_results():
    rng = np.random.default_rng(2)
    inputs = [rng.normal(size=200_000) for _ in range(4)]
    makers = [lambda: qsmf.Filter(200, 4, 0.001), lambda: qsmf.Median(9, 0.001),
              lambda: qsmf.Butterworth(10, 0.001, dtype="q16_16"),
              lambda: qsmf.Filter(200, 4, 0.001, dtype="float32")]
    want = [m()(u) for m, u in zip(makers, inputs)]
    got = [None] * 4

    def run(i):
        f = makers[i]()
        for _ in range(5):
            f.reset()
            got[i] = f(inputs[i])

    threads = [threading.Thread(target=run, args=(i,)) for i in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for (w1, w2), (g1, g2) in zip(want, got):
        assert np.array_equal(w1, g1) and np.array_equal(w2, g2)


def test_one_filter_shared_by_threads_takes_turns():
    """Each call runs whole: the state after all calls is the state after the same calls made
    one after another, in some order, and every result is one of those calls' results."""
    u = np.random.default_rng(3).normal(size=300_000)
    f = qsmf.Filter(200, 4, 0.001)
    results = []
    lock = threading.Lock()

    def run():
        r = f(u)
        with lock:
            results.append(r)

    threads = [threading.Thread(target=run) for _ in range(3)]
    for t in threads:
        t.start()
    # Meanwhile the main thread reads the state: it waits for a running call without the GIL.
    values = [f.value for _ in range(100)]
    for t in threads:
        t.join()
    seq = qsmf.Filter(200, 4, 0.001)
    expected = [seq(u) for _ in range(3)]  # the three calls in turn continue one another
    assert f.value == seq.value and f.derivative == seq.derivative and f.state == seq.state
    keys = sorted(e[0].tobytes() for e in expected)
    assert sorted(r[0].tobytes() for r in results) == keys
    assert all(np.isfinite(values))
