"""The small runner the report tests share: each test is a function of a fixture; a test may raise
Skip; the last line is 'N passed, M failed' (', K skipped'); exit 1 on a failure, 77 when something
was skipped (ctest's skip code), else 0. The fixture's folder is kept when a test failed."""
import shutil
import tempfile
import traceback


class Skip(Exception):
    """Raised by a test whose tool (Chromium, matplotlib) is not installed."""


def run_tests(tests, make_fixture, prefix, kept_what):
    """Runs `tests` on make_fixture(tmp) and returns the exit status."""
    passed = failed = skipped = 0
    tmp = tempfile.mkdtemp(prefix=prefix)
    try:
        fixture = make_fixture(tmp)
        for test in tests:
            try:
                test(fixture)
            except Skip as why:
                skipped += 1
                print(f"SKIP {test.__name__}: {why}")
            except Exception as err:
                failed += 1
                print(f"FAIL {test.__name__}: {err}")
                if not isinstance(err, AssertionError):
                    traceback.print_exc()
            else:
                passed += 1
                print(f"PASS {test.__name__}")
    finally:
        if failed == 0:
            shutil.rmtree(tmp, ignore_errors=True)
        else:
            print(f"({kept_what} kept in {tmp})")
    print(f"{passed} passed, {failed} failed" + (f", {skipped} skipped" if skipped else ""))
    if failed:
        return 1
    return 77 if skipped else 0
