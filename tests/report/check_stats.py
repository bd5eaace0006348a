#!/usr/bin/python3
"""Reference values for the intervals of scripts/report_paper.py: Wilson (k = 0, and the value
lib/experiment stats.cpp gives), Newcombe's method 10 on his own worked example (56/70 vs 48/80:
0.2000, [0.0524, 0.3339], Newcombe 1998, Stat. Med. 17:873, table II), and a bootstrap interval
of a median that contains the median; parameter values written as in experiment files. Usage: check_stats.py SCRIPTS_DIR"""
import sys

sys.path.insert(0, sys.argv[1])
import numpy as np  # noqa: E402
import report_paper as rp  # noqa: E402

fail = []


def near(name, got, want, tol):
    if abs(got - want) > tol:
        fail.append(f"{name}: {got} != {want} ± {tol}")


# Parameter values in the report's table are written as in experiment files (true, not True).
for v, want in ((True, "true"), (False, "false"), (None, "null"), (0.1, "0.1"), ("dense", "dense")):
    if rp.fmt_value(v) != want:
        fail.append(f"fmt_value({v!r}) = {rp.fmt_value(v)!r}, want {want!r}")

lo, hi = rp.wilson(0, 20)
near("wilson(0,20).lo", lo, 0.0, 1e-12)
near("wilson(0,20).hi", hi, 0.16113, 1e-4)  # 3.84/(20+3.84)
lo, hi = rp.wilson(15, 20)
near("wilson(15,20).lo", lo, 0.53129, 1e-4)
near("wilson(15,20).hi", hi, 0.88814, 1e-4)
d, lo, hi = rp.newcombe(56, 70, 48, 80)
near("newcombe.d", d, 0.2, 1e-12)
near("newcombe.lo", lo, 0.0524, 1e-4)
near("newcombe.hi", hi, 0.3339, 1e-4)
x = np.random.default_rng(5).normal(0.99, 0.003, 200)
m, lo, hi = rp.boot_median(x, np.random.default_rng(1))
if not (lo <= m <= hi and hi - lo < 0.002):
    fail.append(f"bootstrap median {m} [{lo}, {hi}]")
for f in fail:
    print("FAIL:", f)
print("ok" if not fail else f"{len(fail)} failure(s)")
sys.exit(1 if fail else 0)
