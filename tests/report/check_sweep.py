#!/usr/bin/python3
"""Test of scripts/plot_sweep.py on a synthetic two-key sweep: without --x one panel per swept
key, success in % (y axis and label), units in the x labels (map.voxel_size [m],
sim.goal_tolerance_m [m]), the lines of two planners at the same x dodged apart; a heat map in %.
Usage: check_sweep.py PLOT_SWEEP_PY"""
import json
import os
import random
import runpy
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.figure  # noqa: E402
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_common import finish  # noqa: E402


def make_run(d):
    rng = random.Random(5)
    with open(os.path.join(d, "trials.jsonl"), "w") as f:
        for p in ("rmp-ray", "esdf"):
            for vs in (0.2, 0.4):
                for tol in (0.1, 0.3):
                    for s in range(4):
                        t = {"planner": p, "obstacles": 50, "seed": s, "success": rng.random() < 0.7,
                             "point": {"map.voxel_size": vs, "sim.goal_tolerance_m": tol}}
                        f.write(json.dumps(t) + "\n")
    with open(os.path.join(d, "summary.json"), "w") as f:
        json.dump({"planner_order": ["rmp-ray", "esdf"], "cells": []}, f)


def run(script, argv):
    figs = []
    orig = matplotlib.figure.Figure.savefig
    matplotlib.figure.Figure.savefig = lambda self, *a, **k: figs.append(self)
    old = sys.argv
    sys.argv = [script] + argv
    try:
        runpy.run_path(script, run_name="__main__")
    except SystemExit:
        pass
    finally:
        sys.argv = old
        matplotlib.figure.Figure.savefig = orig
    for fg in figs:
        fg.canvas.draw()
    return figs


def main():
    script = sys.argv[1]
    failures = []
    with tempfile.TemporaryDirectory() as d:
        make_run(d)
        figs = run(script, [d])
        axes = [a for f in figs for a in f.axes if a.axison and a.get_lines()]
        labels = sorted(a.get_xlabel() for a in axes)
        if labels != ["map.voxel_size [m]", "sim.goal_tolerance_m [m]"]:
            failures.append(f"no --x: panels with x labels {labels}, expected one per swept key with units")
        for a in axes:
            lo, hi = a.get_ylim()
            if hi < 90 or "%" not in a.get_ylabel():
                failures.append(f"panel {a.get_xlabel()}: y axis {lo:.2f}..{hi:.2f} '{a.get_ylabel()}', expected %")
            xs = {}
            for c in a.containers:  # errorbar: its label and its data line
                xs[c.get_label()] = list(c.lines[0].get_xdata())
            if len(xs) == 2:
                (p1, x1), (p2, x2) = xs.items()
                if any(abs(u - v) < 1e-12 for u, v in zip(x1, x2)):
                    failures.append(f"panel {a.get_xlabel()}: {p1} and {p2} drawn at the same x (no dodge)")
            else:
                failures.append(f"panel {a.get_xlabel()}: lines {list(xs)}, expected rmp-ray and esdf")
        figs = run(script, [d, "--x", "map.voxel_size", "--y", "sim.goal_tolerance_m"])
        ims = [im for f in figs for a in f.axes for im in a.get_images()]
        if not ims or ims[0].get_clim()[1] != 100:
            failures.append("heat map: colour scale not 0..100 %")
    return finish(failures)


if __name__ == "__main__":
    sys.exit(main())
