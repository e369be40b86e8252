"""The CLIP tests' markdown report: printed, optionally written, and the exit status."""


def finish(lines, failures, path=None):
    """Appends the result line, prints the report, writes it to `path` if given; returns 0 or 1."""
    lines = lines + ["", "Result: " + ("PASS" if not failures else "FAIL: " + "; ".join(failures))]
    text = "\n".join(lines) + "\n"
    print(text)
    if path:
        with open(path, "w", encoding="utf-8") as f:
            f.write(text)
    return 1 if failures else 0
