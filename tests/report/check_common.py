"""Shared by the report tests: running a plot script with its figures caught, and the end of a
check script."""
import contextlib
import io
import runpy
import sys


def finish(failures):
    """Prints each failure and a verdict line; returns the exit status (0 when none failed)."""
    for f in failures:
        print("FAIL:", f)
    print("ok" if not failures else f"{len(failures)} failure(s)")
    return 1 if failures else 0


def run_figures(script, argv, save=False):
    """Runs `script` as __main__ with `argv`, catching every figure it saves (saved as well when
    `save`); returns (figures, drawn, its stdout)."""
    import matplotlib.figure
    figs = []
    orig = matplotlib.figure.Figure.savefig

    def catch(self, *a, **k):
        figs.append(self)
        return orig(self, *a, **k) if save else None

    matplotlib.figure.Figure.savefig = catch
    old = sys.argv
    sys.argv = [script] + list(argv)
    out = io.StringIO()
    try:
        with contextlib.redirect_stdout(out):
            runpy.run_path(script, run_name="__main__")
    except SystemExit:
        pass
    finally:
        sys.argv = old
        matplotlib.figure.Figure.savefig = orig
    for fg in figs:
        fg.canvas.draw()
    return figs, out.getvalue()
