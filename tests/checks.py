"""The "ok:" / "FAIL:" lines of the tests' check scripts (ctest fails a test on "FAIL:" through
FAIL_REGULAR_EXPRESSION, and the script's exit status says the same): one place for the habit.

    sys.path.insert(0, <path to tests/>); from checks import FAILS, fail, ok
"""
FAILS = []


def fail(msg):
    FAILS.append(msg)
    print("FAIL: " + msg, flush=True)


def ok(msg):
    print("ok: " + msg, flush=True)
