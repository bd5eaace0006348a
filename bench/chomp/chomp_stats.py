#!/usr/bin/env python3
"""Per-cell CHOMP iteration statistics of a run: iterations, stop reasons, solver and
per-iteration time, from the `stats` of each CHOMP trial in trials.jsonl.

Usage: chomp_stats.py RUN/trials.jsonl [-o OUT_PREFIX]
Prints a Markdown table; with -o also writes OUT_PREFIX.json and OUT_PREFIX.md.
Percentiles interpolate linearly between order statistics (as the runner's summary does).
"""
import argparse
import json
import math
import sys
from collections import OrderedDict


def percentile(values, q):
    if not values:
        return None
    v = sorted(values)
    pos = q * (len(v) - 1)
    lo = int(math.floor(pos))
    hi = min(lo + 1, len(v) - 1)
    return v[lo] + (v[hi] - v[lo]) * (pos - lo)


def quantiles(values):
    return {"median": percentile(values, 0.5), "p10": percentile(values, 0.1),
            "p90": percentile(values, 0.9), "n": len(values)}


def summarize(trials):
    cells = OrderedDict()
    for t in trials:
        if t.get("type") != "chomp":
            continue
        c = cells.setdefault((t["planner"], t["obstacles"]), {
            "iterations": [], "iteration_time_median_s": [], "iteration_time_total_s": [],
            "planning_time_s": [], "stop_reasons": {}, "solvers": set(), "successes": 0})
        s = t["stats"]
        c["iterations"].append(s["iterations"])
        c["iteration_time_median_s"].append(s["iteration_time_median_s"])
        c["iteration_time_total_s"].append(s["iteration_time_total_s"])
        c["planning_time_s"].append(t["planning_time_s"])
        c["stop_reasons"][s["stop_reason"]] = c["stop_reasons"].get(s["stop_reason"], 0) + 1
        c["solvers"].add(s["solver"])
        c["successes"] += 1 if t["success"] else 0
    order = {}
    for planner, _ in cells:
        order.setdefault(planner, len(order))
    out = []
    for (planner, obstacles), c in sorted(cells.items(), key=lambda kv: (order[kv[0][0]],
                                                                          kv[0][1])):
        out.append({
            "planner": planner, "obstacles": obstacles, "trials": len(c["iterations"]),
            "successes": c["successes"], "solver": "/".join(sorted(c["solvers"])),
            "stop_reasons": c["stop_reasons"],
            "iterations": quantiles(c["iterations"]),
            # median over the trials of each trial's median update time
            "iteration_time_median_s": quantiles(c["iteration_time_median_s"]),
            "iteration_time_total_s": quantiles(c["iteration_time_total_s"]),
            "planning_time_s": quantiles(c["planning_time_s"]),
        })
    return out


def table(cells):
    lines = ["| planner | obstacles | success | solver | iterations, median [p10, p90] | "
             "stop: converged / cap / time | µs per update (median) | "
             "update time per trial, ms (median) | planning time, ms (median) |",
             "|---|---:|---:|---|---:|---:|---:|---:|---:|"]
    for c in cells:
        it = c["iterations"]
        sr = c["stop_reasons"]
        lines.append(
            "| {} | {} | {}/{} | {} | {:.0f} [{:.0f}, {:.0f}] | {} / {} / {} | {:.1f} | {:.3g} | "
            "{:.3g} |".format(
                c["planner"], c["obstacles"], c["successes"], c["trials"], c["solver"],
                it["median"], it["p10"], it["p90"], sr.get("converged", 0),
                sr.get("max_iterations", 0), sr.get("time_limit", 0),
                1e6 * c["iteration_time_median_s"]["median"],
                1e3 * c["iteration_time_total_s"]["median"],
                1e3 * c["planning_time_s"]["median"]))
    return "\n".join(lines) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("trials")
    ap.add_argument("-o", "--out", help="output prefix for .json and .md")
    args = ap.parse_args()
    trials = []
    with open(args.trials) as f:
        for line in f:
            line = line.strip()
            if line:
                trials.append(json.loads(line))
    cells = summarize(trials)
    if not cells:
        sys.exit("chomp_stats: no chomp trials in " + args.trials)
    text = table(cells)
    sys.stdout.write(text)
    if args.out:
        with open(args.out + ".json", "w") as f:
            json.dump({"format_version": 1, "cells": cells}, f, indent=1)
            f.write("\n")
        with open(args.out + ".md", "w") as f:
            f.write(text)


if __name__ == "__main__":
    main()
