"""Shared by the report tests: the end of a check script."""


def finish(failures):
    """Prints each failure and a verdict line; returns the exit status (0 when none failed)."""
    for f in failures:
        print("FAIL:", f)
    print("ok" if not failures else f"{len(failures)} failure(s)")
    return 1 if failures else 0
