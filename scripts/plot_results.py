#!/usr/bin/python3
"""Figures and a table from the results of `rmpbench run ... -o OUTDIR` (docs/method.md §8.1, §8.2).

  (a) success_rate.png        success rate vs number of obstacles per planner, with the Wilson
                              95 % intervals of summary.json as error bars (paper Fig. 3);
  (b) smoothness_vs_time.png  path smoothness vs planning time of the successful runs: median
                              with 10th/90th-percentile bars on both axes, one point per planner
                              pooled over all obstacle counts (paper Fig. 6), plus a panel per
                              obstacle count;
  (c) summary.md              markdown table of every summary cell.

Usage: scripts/plot_results.py OUTDIR [--out DIR]   (DIR defaults to OUTDIR)
Reads OUTDIR/summary.json (required) and OUTDIR/trials.jsonl (for pooled percentiles in (b);
without it (b) uses the per-cell percentiles of summary.json). Needs Debian's python3-numpy and
python3-matplotlib, hence /usr/bin/python3.
"""
import argparse
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


class UsageError(Exception):
    pass


def load_summary(outdir):
    path = os.path.join(outdir, "summary.json")
    if not os.path.isfile(path):
        raise UsageError(f"{path} not found (run `rmpbench run EXPERIMENT -o {outdir}` first)")
    try:
        with open(path) as f:
            summary = json.load(f)
    except json.JSONDecodeError as e:
        raise UsageError(f"{path}: not valid JSON ({e})")
    if not isinstance(summary.get("cells"), list) or not summary["cells"]:
        raise UsageError(f"{path}: no 'cells' (an empty or unfinished run?)")
    for i, c in enumerate(summary["cells"]):
        for key in ("planner", "obstacles", "trials", "success_rate", "ci95"):
            if key not in c:
                raise UsageError(f"{path}: cells[{i}] lacks '{key}'")
    return summary


def load_trials(outdir):
    """Trial records, or None if trials.jsonl is absent; lines cut off by a kill are skipped."""
    path = os.path.join(outdir, "trials.jsonl")
    if not os.path.isfile(path):
        return None
    trials = []
    with open(path) as f:
        for line in f:
            line = line.strip()
            if not line:
                continue
            try:
                trials.append(json.loads(line))
            except json.JSONDecodeError:
                continue
    return trials


def planner_order(summary):
    seen = list(summary.get("planner_order") or [])
    for c in summary["cells"]:
        if c["planner"] not in seen:
            seen.append(c["planner"])
    return seen


def percentile(values, q):
    """Linear-interpolation percentile, as lib/experiment/src/stats.cpp computes it."""
    v = sorted(values)
    pos = q * (len(v) - 1)
    lo = int(math.floor(pos))
    hi = min(lo + 1, len(v) - 1)
    return v[lo] + (v[hi] - v[lo]) * (pos - lo)


def style(planners):
    cmap = plt.get_cmap("tab10" if len(planners) <= 10 else "tab20")
    markers = "osD^v<>pPhX*"
    return {p: (cmap(i % cmap.N), markers[i % len(markers)]) for i, p in enumerate(planners)}


def save(fig, path):
    tmp = path + ".tmp.png"
    fig.savefig(tmp, dpi=110)
    plt.close(fig)
    os.replace(tmp, path)  # atomic
    print(f"wrote {path}")


def plot_success(summary, planners, styles, path):
    fig, ax = plt.subplots(figsize=(7.5, 4.8))
    counts = sorted({c["obstacles"] for c in summary["cells"]})
    step = min(np.diff(counts)) if len(counts) > 1 else 1.0
    spread = 0.25 * step  # small horizontal offsets keep overlapping error bars apart
    for k, p in enumerate(planners):
        cells = sorted((c for c in summary["cells"] if c["planner"] == p), key=lambda c: c["obstacles"])
        if not cells:
            continue
        off = spread * ((k + 0.5) / len(planners) - 0.5)
        x = np.array([c["obstacles"] for c in cells], float) + off
        y = np.array([c["success_rate"] for c in cells])
        lo = np.array([c["ci95"][0] for c in cells])
        hi = np.array([c["ci95"][1] for c in cells])
        color, marker = styles[p]
        ax.errorbar(x, 100 * y, yerr=[100 * np.clip(y - lo, 0, None), 100 * np.clip(hi - y, 0, None)], color=color, marker=marker,
                    ms=5, capsize=3, lw=1.5, label=p)
    n = sorted({c["trials"] for c in summary["cells"]})
    ax.set_xlabel("number of obstacles")
    ax.set_ylabel("success rate [%]")
    ax.set_xticks(counts)
    ax.set_ylim(-3, 103)
    ax.grid(alpha=0.3)
    ax.set_title("Success rate (error bars: Wilson 95 % interval, "
                 + (f"{n[0]} trials per point)" if len(n) == 1 else f"{n[0]}-{n[-1]} trials per point)"))
    ax.legend(fontsize=8, ncol=2 if len(planners) > 6 else 1, loc="best")
    fig.tight_layout()
    save(fig, path)


def smoothness_points(summary, trials, planners):
    """Per planner: (time median, p10, p90, smoothness median, p10, p90, n) of successful runs,
    pooled over obstacle counts. None for planners without a success."""
    out = {}
    if trials is not None:
        for p in planners:
            ok = [t for t in trials if t.get("planner") == p and t.get("success")]
            ok = [t for t in ok if t.get("smoothness") is not None and t.get("planning_time_s") is not None]
            if not ok:
                out[p] = None
                continue
            tm = [t["planning_time_s"] for t in ok]
            sm = [t["smoothness"] for t in ok]
            out[p] = (percentile(tm, .5), percentile(tm, .1), percentile(tm, .9),
                      percentile(sm, .5), percentile(sm, .1), percentile(sm, .9), len(ok))
    return out


def plot_smoothness(summary, trials, planners, styles, path):
    counts = sorted({c["obstacles"] for c in summary["cells"]})
    pooled = smoothness_points(summary, trials, planners)
    panels = (1 if pooled else 0) + len(counts)
    cols = min(panels, 3)
    rows = int(math.ceil(panels / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(4.6 * cols, 3.9 * rows), squeeze=False)
    axes = axes.ravel()

    def draw(ax, points, title):
        any_point = False
        for p in planners:
            pt = points.get(p)
            if pt is None:
                continue
            tm, t10, t90, sm, s10, s90, n = pt
            color, marker = styles[p]
            ax.errorbar([tm], [sm], xerr=[[max(0.0, tm - t10)], [max(0.0, t90 - tm)]],
                        yerr=[[max(0.0, sm - s10)], [max(0.0, s90 - sm)]],
                        color=color, marker=marker, ms=6, capsize=3, lw=1.2, label=f"{p} (n={n})")
            any_point = True
        ax.set_xscale("log")
        ax.set_xlabel("planning time [s] (log)")
        ax.set_ylabel("smoothness")
        ax.set_title(title, fontsize=10)
        ax.grid(alpha=0.3, which="both")
        if not any_point:
            ax.text(0.5, 0.5, "no successful runs", ha="center", va="center", transform=ax.transAxes)
        else:
            ax.legend(fontsize=7, loc="best")
            missing = [p for p in planners if points.get(p) is None]
            if missing:
                ax.text(0.99, 0.02, "no success: " + ", ".join(missing), ha="right", va="bottom",
                        fontsize=7, color="0.4", transform=ax.transAxes)

    k = 0
    if pooled:
        draw(axes[k], pooled, "all obstacle counts (successful runs)")
        k += 1
    for count in counts:
        pts = {}
        for c in summary["cells"]:
            if c["obstacles"] != count:
                continue
            sm = c.get("smoothness") or {}
            tm = c.get("planning_time_success_s") or c.get("planning_time_s") or {}
            if not sm.get("n") or sm.get("median") is None or tm.get("median") is None:
                continue
            pts[c["planner"]] = (tm["median"], tm["p10"], tm["p90"], sm["median"], sm["p10"], sm["p90"], sm["n"])
        draw(axes[k], pts, f"{count} obstacles")
        k += 1
    for ax in axes[k:]:
        ax.axis("off")
    fig.suptitle("Smoothness vs planning time: median, bars 10th-90th percentile (successful runs)")
    fig.tight_layout()
    save(fig, path)


def fmt(x, spec):
    return "–" if x is None or (isinstance(x, float) and math.isnan(x)) else format(x, spec)


def write_table(summary, planners, path):
    rank = {p: i for i, p in enumerate(planners)}
    cells = sorted(summary["cells"], key=lambda c: (rank.get(c["planner"], 1 << 30), c["obstacles"]))
    lines = ["| planner | obstacles | trials | success | Wilson 95 % | smoothness (successful runs) median [p10, p90] "
             "| planning time (all runs) median [p10, p90] (s) | outcomes |",
             "|---|---:|---:|---:|---|---|---|---|"]
    for c in cells:
        sm = c.get("smoothness") or {}
        tm = c.get("planning_time_s") or {}
        outcomes = ", ".join(f"{k} {v}" for k, v in sorted((c.get("outcomes") or {}).items()))
        lines.append(
            f"| {c['planner']} | {c['obstacles']} | {c['trials']} | {100 * c['success_rate']:.1f} % "
            f"| [{100 * c['ci95'][0]:.1f}, {100 * c['ci95'][1]:.1f}] % "
            f"| {fmt(sm.get('median'), '.4f')} [{fmt(sm.get('p10'), '.4f')}, {fmt(sm.get('p90'), '.4f')}] "
            f"| {fmt(tm.get('median'), '.3g')} [{fmt(tm.get('p10'), '.3g')}, {fmt(tm.get('p90'), '.3g')}] "
            f"| {outcomes} |")
    text = "\n".join(lines) + "\n"
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)
    print(f"wrote {path}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("outdir", help="result directory of `rmpbench run -o`")
    ap.add_argument("--out", help="where to write the figures and table (default: OUTDIR)")
    args = ap.parse_args()
    try:
        if not os.path.isdir(args.outdir):
            raise UsageError(f"{args.outdir}: no such directory")
        summary = load_summary(args.outdir)
        trials = load_trials(args.outdir)
        if trials is None:
            print(f"note: {os.path.join(args.outdir, 'trials.jsonl')} not found; "
                  "smoothness plot uses per-cell percentiles only", file=sys.stderr)
        out = args.out or args.outdir
        os.makedirs(out, exist_ok=True)
        planners = planner_order(summary)
        styles = style(planners)
        plot_success(summary, planners, styles, os.path.join(out, "success_rate.png"))
        plot_smoothness(summary, trials, planners, styles, os.path.join(out, "smoothness_vs_time.png"))
        write_table(summary, planners, os.path.join(out, "summary.md"))
    except UsageError as e:
        print(f"plot_results.py: error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
