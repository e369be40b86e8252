"""The checks of one test script: each is printed as ok or FAIL (with its detail when it fails) and
counted, and the script's exit status is 1 when any failed."""


class CheckList:
    """Call it with (condition, what is checked, detail shown on failure); `status()` ends the script."""

    def __init__(self, detail_chars=3000):
        self.passed, self.failures = [], []
        self.detail_chars = detail_chars

    def __call__(self, cond, what, detail=""):
        print(("ok   " if cond else "FAIL ") + what + ("" if cond else "\n     " + str(detail)[:self.detail_chars]))
        (self.passed if cond else self.failures).append(what)

    def status(self):
        """Prints the counts and returns the exit status: 0 when every check passed."""
        print("%d passed, %d failed" % (len(self.passed), len(self.failures)))
        return 1 if self.failures else 0
