#!/usr/bin/python3
"""Test of scripts/plot_sweep.py on a synthetic two-key sweep: without --x one panel per swept
key, success in % (y axis and label), units in the x labels (map.voxel_size [m],
sim.goal_tolerance_m [m]), the lines of two planners at the same x dodged apart; a heat map in %;
two planners swept on their own keys: no panel pooled over (or drawing as "not swept") the other
planner, a "(not swept)" label at 100 % inside its frame, "wrote FILE" printed; a sampled (latin_hypercube) sweep as scatters with round ticks, no
"pooled over" claim where nothing pools.
Usage: check_sweep.py PLOT_SWEEP_PY"""
import json
import os
import random
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_common import finish, run_figures  # noqa: E402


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


def make_two_planner_run(d):
    """rmp-16.eta_rep x chomp.w_collision (each planner swept on its own key) and rrt, not swept,
    always successful (its dashed line at 100 %)."""
    rng = random.Random(7)
    with open(os.path.join(d, "trials.jsonl"), "w") as f:
        for s in range(6):
            for eta in (44, 88):
                f.write(json.dumps({"planner": "rmp-16", "obstacles": 50, "seed": s, "success": rng.random() < 0.6,
                                    "point": {"rmp-16.eta_rep": eta}}) + "\n")
            for w in (1, 10):
                f.write(json.dumps({"planner": "chomp", "obstacles": 50, "seed": s, "success": rng.random() < 0.4,
                                    "point": {"chomp.w_collision": w}}) + "\n")
            f.write(json.dumps({"planner": "rrt", "obstacles": 50, "seed": s, "success": True}) + "\n")
    with open(os.path.join(d, "summary.json"), "w") as f:
        json.dump({"planner_order": ["rmp-16", "chomp", "rrt"], "cells": []}, f)


def make_sampled_run(d):
    """A latin_hypercube sample of 12 points: rmp-8.eta_rep (log 10..400), sim.goal_tolerance_m
    (0.05..0.5), rmp-8.preset; every point one configuration."""
    rng = random.Random(11)
    etas = [10 * 40 ** ((i + rng.random()) / 12) for i in range(12)]
    tols = [0.05 + 0.45 * (i + rng.random()) / 12 for i in range(12)]
    rng.shuffle(tols)
    with open(os.path.join(d, "trials.jsonl"), "w") as f:
        for i in range(12):
            pt = {"rmp-8.eta_rep": float(f"{etas[i]:.6g}"), "sim.goal_tolerance_m": float(f"{tols[i]:.6g}"),
                  "rmp-8.preset": ["paper", "reference"][i % 2]}
            for s in range(5):
                f.write(json.dumps({"planner": "rmp-8", "obstacles": 50, "seed": s,
                                    "success": rng.random() < 0.6, "point": pt}) + "\n")
    with open(os.path.join(d, "summary.json"), "w") as f:
        json.dump({"planner_order": ["rmp-8"], "cells": []}, f)
    spec = {"sample": "latin_hypercube", "count": 12, "seed": 3,
            "params": {"rmp-8.eta_rep": {"min": 10, "max": 400, "log": True},
                       "sim.goal_tolerance_m": {"min": 0.05, "max": 0.5},
                       "rmp-8.preset": {"values": ["paper", "reference"]}}}
    with open(os.path.join(d, "experiment.json"), "w") as f:
        json.dump({"resolved": {"sweep": {"mode": "latin_hypercube", "spec": spec}}}, f)


def check_sampled(script, failures):
    """A sample: the numeric panels are scatters (no line joins unrelated points), with at most 8
    round tick labels that do not touch, a log axis for the log range, no "pooled over" where
    nothing pools; --x/--y is a scatter at the points' values, not a grid of 12 x 12 cells."""
    with tempfile.TemporaryDirectory() as d:
        make_sampled_run(d)
        figs = run(script, [d])
        axes = {a.get_xlabel(): a for f in figs for a in f.axes if a.axison and a.get_lines()}
        for key in ("rmp-8.eta_rep", "sim.goal_tolerance_m [m]"):
            a = axes.get(key)
            if a is None:
                failures.append(f"sampled sweep: no panel {key} (panels {list(axes)})")
                continue
            joined = [c.lines[0].get_linestyle() for c in a.containers if c.lines[0] is not None]
            if any(ls not in ("None", "none", " ", "") for ls in joined):
                failures.append(f"sampled sweep, {key}: points joined by a line ({joined})")
            if "pooled" in a.get_title():
                failures.append(f"sampled sweep, {key}: title {a.get_title()!r} claims pooling")
            r = a.figure.canvas.get_renderer()
            lo, hi = a.get_xlim()
            ticks = [t for t in a.get_xticklabels() if t.get_text() and lo <= t.get_position()[0] <= hi]
            if not 2 <= len(ticks) <= 8 or any(len(t.get_text()) > 5 for t in ticks):
                failures.append(f"sampled sweep, {key}: tick labels {[t.get_text() for t in ticks]}")
            boxes = sorted((t.get_window_extent(r) for t in ticks), key=lambda b: b.x0)
            if any(b.x0 < a_.x1 for a_, b in zip(boxes, boxes[1:])):
                failures.append(f"sampled sweep, {key}: tick labels overlap")
        if "rmp-8.eta_rep" in axes and axes["rmp-8.eta_rep"].get_xscale() != "log":
            failures.append("sampled sweep: the log range rmp-8.eta_rep on a linear axis")
        figs = run(script, [d, "--x", "rmp-8.eta_rep", "--y", "sim.goal_tolerance_m"])
        ax = [a for f in figs for a in f.axes if a.get_xlabel() == "rmp-8.eta_rep"]
        if not ax or ax[0].get_images() or not ax[0].collections or ax[0].get_xscale() != "log":
            failures.append("sampled sweep --x --y: not a scatter on a log x axis")
        elif "pooled" in ax[0].get_title() or "pooled" in " ".join(
                f._suptitle.get_text() for f in figs if f._suptitle):
            failures.append(f"sampled sweep --x --y: claims pooling: {ax[0].get_title()!r}")


def run(script, argv, printed=None):
    figs, out = run_figures(script, argv)
    if printed is not None:
        printed.append(out)
    return figs


def check_world_interval(script, failures):
    """Markers pooling several points of the same worlds: the interval is over the distinct worlds
    (8 trials of 4 worlds, 4 successes: Wilson of 2 in 4, wider than of 4 in 8), and where each
    trial is its own world (or has no world id) the plain Wilson interval."""
    import importlib.util
    spec = importlib.util.spec_from_file_location("plot_sweep", script)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    pooled = mod.world_interval([4, 8, {"w0", "w1", "w2", "w3"}])
    if pooled != mod.wilson(2, 4) or not pooled[1] - pooled[0] > (lambda i: i[1] - i[0])(mod.wilson(4, 8)):
        failures.append(f"world_interval of 4/8 trials over 4 worlds: {pooled}, expected Wilson 2/4 {mod.wilson(2, 4)}")
    for g in ([4, 8, {f"w{i}" for i in range(8)}], [4, 8, {None}]):
        if mod.world_interval(g) != mod.wilson(4, 8):
            failures.append(f"world_interval {g}: {mod.world_interval(g)}, expected Wilson 4/8")


def main():
    script = sys.argv[1]
    failures = []
    check_world_interval(script, failures)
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
    # Two planners on their own keys: no panel pooled over the other planner's key, no "(not
    # swept)" line for a planner that is swept, the label of a line at 100 % inside the frame, and
    # "wrote FILE" printed as plot_results.py prints it.
    with tempfile.TemporaryDirectory() as d:
        make_two_planner_run(d)
        printed = []
        figs = run(script, [d], printed)
        if printed != [f"wrote {os.path.join(d, 'sweep.png')}\n"]:
            failures.append(f"printed {printed}, expected 'wrote {d}/sweep.png'")
        axes = [a for f in figs for a in f.axes if a.axison and a.get_lines()]
        if len(axes) != 2:
            failures.append(f"{len(axes)} panels, expected 2 (rmp-16.eta_rep, chomp.w_collision)")
        for a in axes:
            title, x = a.get_title(), a.get_xlabel()
            own = x.split(".")[0]
            if "pooled" in title:
                failures.append(f"panel {x}: title '{title}' pools over another planner's key")
            texts = [t.get_text() for t in a.texts]
            if any("chomp" in t or "rmp-16" in t for t in texts):
                failures.append(f"panel {x}: {texts}: a swept planner drawn as not swept")
            labels = [c.get_label() for c in a.containers]
            if labels != [own]:
                failures.append(f"panel {x}: lines {labels}, expected [{own}]")
            rrt = [t for t in a.texts if "rrt (not swept)" in t.get_text()]
            if len(rrt) != 1:
                failures.append(f"panel {x}: rrt's dashed line label missing: {texts}")
                continue
            r = a.figure.canvas.get_renderer()
            box, frame = rrt[0].get_window_extent(r), a.get_window_extent(r)
            if box.y1 > frame.y1 + 0.5 or box.y0 < frame.y0 - 0.5:
                failures.append(f"panel {x}: 'rrt (not swept)' at 100 % leaves the frame "
                                f"({box.y0:.0f}..{box.y1:.0f} px, frame {frame.y0:.0f}..{frame.y1:.0f})")
    check_sampled(script, failures)
    return finish(failures)


if __name__ == "__main__":
    sys.exit(main())
