#!/usr/bin/python3
"""Reference values for the intervals of scripts/report_paper.py: Wilson (k = 0, and the value
lib/experiment stats.cpp gives), Newcombe's method 10 on his own worked example (56/70 vs 48/80:
0.2000, [0.0524, 0.3339], Newcombe 1998, Stat. Med. 17:873, table II), and a bootstrap interval
of a median that contains the median; Newcombe's paired interval (method 10) against a second
implementation and the report pairing trials by world; parameter values written as in experiment files. Usage: check_stats.py SCRIPTS_DIR"""
import contextlib
import io
import json
import math
import os
import sys
import tempfile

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


# Newcombe's paired interval (1998b, method 10) against a second implementation written
# independently of report_paper.py: Wilson limits found by bisection on the score equation
# |p - P| = z sqrt(P (1 - P) / n), the correlation from the 0/1 vectors of the pairs.
def wilson_bisect(k, n):
    p = k / n

    def out(P):  # > 0 where P lies outside the score interval
        return abs(p - P) - rp.Z * math.sqrt(P * (1 - P) / n)

    def root(a, b):  # out(a) > 0 >= out(b) or the reverse
        fa = out(a)
        for _ in range(200):
            m = (a + b) / 2
            if (out(m) > 0) == (fa > 0):
                a, fa = m, out(m)
            else:
                b = m
        return (a + b) / 2

    lo = 0.0 if k == 0 else root(0.0, p)
    hi = 1.0 if k == n else root(1.0, p)
    return lo, hi


def paired_reference(x, y):
    """x, y: 0/1 outcomes of the same n pairs. Returns (p1 - p2, lo, hi)."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    n = len(x)
    p1, p2 = x.mean(), y.mean()
    l1, u1 = wilson_bisect(int(x.sum()), n)
    l2, u2 = wilson_bisect(int(y.sum()), n)
    cov = n * n * np.mean((x - p1) * (y - p2))  # = ad - bc
    var = n ** 4 * p1 * (1 - p1) * p2 * (1 - p2)  # = product of the four margins
    if var == 0 or 0 <= cov <= n / 2:
        phi = 0.0
    else:
        phi = (cov - n / 2 if cov > n / 2 else cov) / math.sqrt(var)
    lo = (p1 - p2) - math.sqrt((p1 - l1) ** 2 + (u2 - p2) ** 2 - 2 * phi * (p1 - l1) * (u2 - p2))
    hi = (p1 - p2) + math.sqrt((u1 - p1) ** 2 + (p2 - l2) ** 2 - 2 * phi * (u1 - p1) * (p2 - l2))
    return p1 - p2, lo, hi


def pairs(a, b, c, d):
    return [1] * a + [1] * b + [0] * c + [0] * d, [1] * a + [0] * b + [1] * c + [0] * d


# Tables: the committed paper run's C1-C3 pairs (docs/reproduce.md; walkthrough 2026-12-18 item 28
# computed them separately: C3 [-1.64, +0.14], C2 [+0.79, +5.96] points), a negative correlation,
# ad - bc inside (0, n/2] (phi = 0: the independent-samples form with n each), a zero margin.
for tab in ((501, 3, 9, 287), (174, 69, 42, 515), (449, 61, 184, 106), (3, 12, 14, 1), (5, 5, 5, 6),
            (10, 0, 3, 0), (0, 4, 0, 6)):
    got = rp.newcombe_paired(*tab)
    want = paired_reference(*pairs(*tab))
    for what, g, w in zip(("d", "lo", "hi"), got, want):
        near(f"newcombe_paired{tab}.{what}", g, w, 1e-9)
d, lo, hi = rp.newcombe_paired(501, 3, 9, 287)
near("C3 paired lo (points)", 100 * lo, -1.64, 0.005)
near("C3 paired hi (points)", 100 * hi, 0.14, 0.005)
d, lo, hi = rp.newcombe_paired(174, 69, 42, 515)
near("C2 paired lo (points)", 100 * lo, 0.79, 0.005)
near("C2 paired hi (points)", 100 * hi, 5.96, 0.005)
# With phi = 0 the paired form is the independent one with the same margins.
got, want = rp.newcombe_paired(5, 5, 5, 6), rp.newcombe(10, 21, 10, 21)
for g, w in zip(got, want):
    near("phi = 0 reduces to the independent form", g, w, 1e-12)


# The report pairs the trials of planners that flew the same worlds (claims C1-C3) and says so;
# where they do not pair (a world missing), it falls back to the independent form and says that.
def synthetic_dir(root, drop_world=False, seeds=200):
    os.makedirs(os.path.join(root, "runs", "rmp"))
    planners = [{"name": "rmp-4", "type": "rmp-ray", "params": {"preset": "paper", "rays": 16}},
                {"name": "rmp-32", "type": "rmp-ray", "params": {"preset": "paper", "rays": 1024}},
                {"name": "rmp-256", "type": "rmp-ray", "params": {"preset": "paper", "rays": 65536}}]
    with open(os.path.join(root, "reproduce.json"), "w") as f:
        json.dump({"experiments": [{"name": "rmp", "role": "rmp", "dir": "runs/rmp"}]}, f)
    with open(os.path.join(root, "runs", "rmp", "summary.json"), "w") as f:
        json.dump({"planners": planners, "cells": [], "build": {"threads": 2, "hardware_threads": 16, "load_average":
                                                                [1.5, 1.25, 1.0]} if seeds == 100 else {}}, f)
    with open(os.path.join(root, "runs", "rmp", "experiment.json"), "w") as f:
        json.dump({"resolved": {"world": {"generator": {"kind": "reference"}}}}, f)
    with open(os.path.join(root, "runs", "rmp", "trials.jsonl"), "w") as f:
        for s in range(seeds):
            ok32 = s % 5 < 3  # 60 %
            ok256 = ok32 if s not in (0, 5) else not ok32  # two worlds differ
            for name, ok in (("rmp-4", s % 2 == 0), ("rmp-32", ok32), ("rmp-256", ok256)):
                if drop_world and name == "rmp-256" and s == 7:
                    continue
                f.write(json.dumps({"planner": name, "world": f"o50-s{s}", "obstacles": 50, "outcome":
                                    "success" if ok else "collision", "success": ok}) + "\n")


for drop, want_verdict, want_how in ((False, "holds", "paired by world"), (True, "inconclusive", "independent")):
    with tempfile.TemporaryDirectory() as tmp:
        synthetic_dir(tmp, drop)
        meta = rp.read_json(os.path.join(tmp, "reproduce.json"))
        runs = [rp.Run(tmp, rec) for rec in meta["experiments"]]
        rows = [r for r in rp.claims(runs, np.random.default_rng(1)) if r[0] == "C3"]
        if len(rows) != 1:
            fail.append(f"synthetic C3 rows: {rows}")
            continue
        if rows[0][6] != want_verdict or want_how not in rows[0][5]:
            fail.append(f"synthetic C3 (a world dropped: {drop}): {rows[0][5]!r} {rows[0][6]!r}, want "
                        f"{want_how!r} and {want_verdict!r}")

# The quick-run banner whenever a density has fewer than the protocol's 100 seeds (`--seeds 3`
# writes mode.quick false), not only under --quick.
for seeds, want in ((3, True), (100, False)):
    with tempfile.TemporaryDirectory() as tmp:
        synthetic_dir(tmp, seeds=seeds)
        with contextlib.redirect_stdout(io.StringIO()):
            rc = rp.main(["report_paper.py", tmp])
        text = open(os.path.join(tmp, "REPORT.md")).read() if rc == 0 else ""
        if rc != 0 or ("**This is a quick run**: 3 seeds per obstacle count" in text) != want:
            fail.append(f"{seeds} seeds: exit {rc}, banner {'present' if 'This is a' in text else 'absent'}, want "
                        f"{'present' if want else 'absent'}")
        # The host's load beside the timings (docs/reproduce.md), "unknown" where the summary lacks it.
        load = ("`rmp` load average 1.50 / 1.25 / 1.00 (1/5/15 min, at the end of the run) on 16 hardware threads"
                if seeds == 100 else "`rmp`: load average and cores unknown")
        if load not in text:
            fail.append(f"{seeds} seeds: no {load!r} in the report's header")

for f in fail:
    print("FAIL:", f)
print("ok" if not fail else f"{len(fail)} failure(s)")
sys.exit(1 if fail else 0)
