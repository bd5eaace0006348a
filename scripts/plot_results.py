#!/usr/bin/python3
"""Figures and a table from the results of `rmpbench run ... -o OUTDIR` (docs/method.md §8.1, §8.2).

  (a) success_rate.png        success rate vs number of obstacles per planner, with the Wilson
                              95 % intervals of summary.json as error bars (paper Fig. 3);
  (b) smoothness_vs_time.png  path smoothness vs per-trial latency of the successful runs: median
                              with 10th/90th-percentile bars on both axes where a point has at
                              least MIN_N_BARS runs, one point per planner pooled over all
                              obstacle counts (paper Fig. 6), plus a panel per obstacle count
                              (a run of one count: its panel only); all panels share both
                              scales; latency ticks that never touch (set_latency_ticks); one
                              legend outside the axes;
      smoothness_vs_time_zoom.png  the same with the y axis fixed to 0.95-1.0 (the paper's > 0.98
                              claim), only when a median or bar below 0.95 stretches (b)'s axis
                              over a series within 0.95-1.0; series off it named in the title;
  (c) throughput.png          batch throughput (trials per second) of the planners that ran as
                              batches (GPU), from the summary's throughput column or the trials'
                              batch stats -- never on the latency axis of (b); only when present;
  (d) summary.md              markdown table of every summary cell (medians, rounded).

Per-trial latency is the trial's latency column where the runner writes one (the first present
of LATENCY_FIELDS), else planning_time_s; a GPU-batch trial whose planning_time_s is the batch
time divided by its trials is no latency and is left out of (b) (it is counted in (c)).

Usage: scripts/plot_results.py OUTDIR [--out DIR]   (DIR defaults to OUTDIR; must be a directory)
Reads OUTDIR/summary.json (required) and OUTDIR/trials.jsonl (for pooled percentiles in (b);
without it (b) uses the per-cell percentiles of summary.json). Needs Debian's python3-numpy and
python3-matplotlib, hence /usr/bin/python3.
"""
import argparse
import gzip
import json
import math
import os
import sys
import textwrap

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402,F401
import numpy as np  # noqa: E402


class UsageError(Exception):
    pass


MIN_N_BARS = 10  # percentile bars only for points of at least this many runs
LATENCY_FIELDS = ("latency_s", "trial_latency_s", "planning_latency_s", "planning_time_s")
SMOOTHNESS_DEF = ("smoothness = mean over consecutive path segments a, b of 1 - angle(a, b)/pi "
                  "(1 = straight line, 0.5 = a right angle at every vertex; docs/method.md §5.4)")


def trial_latency(t):
    """Per-trial latency [s] of a record, or None (no latency column, or a batch share)."""
    for f in LATENCY_FIELDS:
        v = t.get(f)
        if v is None:
            continue
        if f == "planning_time_s" and "batch" in str((t.get("stats") or {}).get("planning_time_attribution", "")):
            return None
        return v
    return None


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
    """Trial records, or None if trials.jsonl (or trials.jsonl.gz, as committed runs keep them)
    is absent; lines cut off by a kill are skipped."""
    path = os.path.join(outdir, "trials.jsonl")
    if not os.path.isfile(path):
        path += ".gz"
        if not os.path.isfile(path):
            return None
    trials = []
    with (gzip.open(path, "rt") if path.endswith(".gz") else open(path)) as f:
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


def point_text(point):
    """A sweep point as docs/formats.md names it in tables: `rmp-ray.eta_rep=44 map.voxel_size=0.2`
    (the keys in the point's order), "-" without a point."""
    if not point:
        return "-"
    return " ".join(f"{k}={v if isinstance(v, str) else json.dumps(v)}" for k, v in point.items())


def series_label(planner, point):
    """Legend name of a planner at a sweep point, as `rmpbench export` names it (docs/formats.md):
    `rmp-ray[eta_rep=44, map.voxel_size=0.2]`, the planner's own keys without their prefix."""
    if not point:
        return planner
    parts = []
    for k, v in point.items():
        k = k[len(planner) + 1:] if k.startswith(planner + ".") else k
        parts.append(f"{k}={v if isinstance(v, str) else json.dumps(v)}")
    return f"{planner}[{', '.join(parts)}]"


def cell_series(c):
    return series_label(c["planner"], c.get("point"))


def series_of(summary, planners):
    """[(label, planner, point)] in planner order, then the cells' (sweep point) order."""
    rank = {p: i for i, p in enumerate(planners)}
    out, seen = [], set()
    for c in sorted(summary["cells"], key=lambda c: rank.get(c["planner"], 1 << 30)):
        lab = cell_series(c)
        if lab not in seen:
            seen.add(lab)
            out.append((lab, c["planner"], c.get("point") or None))
    return out


def planner_types(summary):
    """Planner name -> type (summary.json `planners`); a name not listed: its first word."""
    types = {p.get("name"): p.get("type") for p in summary.get("planners") or [] if isinstance(p, dict)}
    return lambda name: types.get(name) or name.split("-")[0]


# One hue family per planner type (a sequential colour map); the planners of one type get
# distinct shades, markers and line styles of it, so a figure of many planners reads by type.
# One hue per planner type in every figure (docs/formats.md "Figures"): a planner keeps its colour
# whether it is drawn alone, with its run or with every planner of a report.
TYPE_FAMILY = {"rmp-ray": "Blues", "esdf": "Oranges", "chomp": "Greens", "ompl": "Purples"}
SPARE_FAMILIES = ("Reds", "Greys", "YlOrBr", "PuRd")
FAMILIES = tuple(TYPE_FAMILY.values()) + SPARE_FAMILIES
MARKERS = "osD^v<>pPhX*"
OPEN_MARKERS = "x+12348|"  # the second variant of a type (printed metric, banded solve): drawn over a
# filled marker of the first it stays visible where the two coincide
LINESTYLES = ("-", "--", "-.", ":")
# The parameter that orders a type's planners from light to dark, and the one whose values get
# their own line and marker style.
SHADE_PARAMS = ("rays", "max_iterations")
VARIANT_PARAM = {"rmp-ray": "preset", "chomp": "solver"}


def family(typ):
    """The colour map of a planner type: fixed for the known types, else one of the spares chosen
    by the name (stable across figures)."""
    if typ in TYPE_FAMILY:
        return TYPE_FAMILY[typ]
    return SPARE_FAMILIES[sum(str(typ).encode()) % len(SPARE_FAMILIES)]


def style(names, summary=None, planner_of=None):
    """name -> (colour, marker, linestyle). names: planner or series labels; planner_of maps a
    name to its planner (default: itself); the type comes from summary's `planners`.
    Hue: the planner's type (TYPE_FAMILY). Shade: its rank by rays / iteration cap among the
    type's planners of the summary (the same planner gets the same shade in every figure drawn from
    the same planners). Line and marker: the variant (rmp-ray preset, chomp solver): the first
    variant solid with filled markers, the second dashed with open ones. Several series of one
    planner (sweep points) get a shade each instead."""
    planner_of = planner_of or (lambda n: n)
    type_of = planner_types(summary or {})
    listed = [p for p in (summary or {}).get("planners") or [] if isinstance(p, dict)]
    params = {p.get("name"): p.get("params") or {} for p in listed}
    groups = {}
    for n in names:
        groups.setdefault(type_of(planner_of(n)), []).append(n)
    out = {}
    for t, members in groups.items():
        cmap = plt.get_cmap(family(t))
        owners = [planner_of(n) for n in members]
        if len(set(owners)) < len(owners):  # sweep points: a shade per series, as before
            shades = np.linspace(0.95, 0.45, len(members)) if len(members) > 1 else [0.75]
            for j, n in enumerate(members):
                out[n] = (cmap(shades[j]), MARKERS[j % len(MARKERS)], LINESTYLES[(j // 2) % len(LINESTYLES)])
            continue
        pool = [p.get("name") for p in listed if type_of(p.get("name")) == t]
        pool += [o for o in owners if o not in pool]

        def shade_key(p):
            prm = params.get(p, {})
            for k in SHADE_PARAMS:
                if isinstance(prm.get(k), (int, float)) and not isinstance(prm.get(k), bool):
                    return prm[k]
            return None

        keys = [shade_key(p) for p in pool]
        if all(k is not None for k in keys):
            levels = sorted(set(keys))
            rank = {p: levels.index(shade_key(p)) for p in pool}
        else:
            levels = pool
            rank = {p: i for i, p in enumerate(pool)}
        shades = np.linspace(0.45, 0.95, len(levels)) if len(levels) > 1 else [0.75]
        vparam = VARIANT_PARAM.get(t)
        variants = []
        for p in pool:
            v = params.get(p, {}).get(vparam) if vparam else None
            if v not in variants:
                variants.append(v)
        for n, o in zip(members, owners):
            vi = variants.index(params.get(o, {}).get(vparam) if vparam else None)
            r = rank[o]
            marks = MARKERS if vi % 2 == 0 else OPEN_MARKERS
            out[n] = (cmap(shades[r]), marks[r % len(marks)], LINESTYLES[vi % len(LINESTYLES)])
    return out


def type_groups(names, summary, planner_of):
    type_of = planner_types(summary or {})
    groups = {}
    for n in names:
        groups.setdefault(type_of(planner_of(n)), []).append(n)
    return groups


def incomplete_note(summary):
    """"incomplete: N of M trials" (", interrupted") for a run that is not complete; "" else."""
    total = summary.get("trials_total")
    saved = summary.get("trials_saved", summary.get("trials"))
    if saved is None:
        saved = sum(c.get("trials", 0) for c in summary["cells"])
    if summary.get("complete", True) is not False and not summary.get("interrupted") and \
            not (isinstance(total, int) and saved < total):
        return ""
    note = f"incomplete: {saved} of {total if total is not None else '?'} trials"
    return note + (", interrupted" if summary.get("interrupted") else "")


def dodge_offsets(n, step):
    """x offsets of n series around a tick: 8 % of the tick spacing apart, 40 % of it at most."""
    if n <= 1:
        return [0.0]
    width = min(0.4, 0.08 * (n - 1)) * step
    return [width * (k / (n - 1) - 0.5) for k in range(n)]


def tick_step(values):
    """Spacing of sorted numeric ticks; one tick: a nominal spacing (a fifth of it, at least 1)."""
    if len(values) > 1:
        return float(min(np.diff(values)))
    return max(1.0, 0.2 * abs(float(values[0]))) if values else 1.0


def outside_legend(fig, ax_or_handles, ncol=1):
    """One legend right of the axes (never over data)."""
    handles, labels = ax_or_handles
    if handles:
        fig.legend(handles, labels, loc="upper left", bbox_to_anchor=(1.0, 0.9), fontsize=8,
                   ncol=ncol, borderaxespad=0.3, frameon=False)


def save(fig, path):
    tmp = path + ".tmp.png"
    fig.savefig(tmp, dpi=110, bbox_inches="tight")
    plt.close(fig)
    os.replace(tmp, path)  # atomic
    print(f"wrote {path}")


def plot_success(summary, planners, styles, path):
    """Success rate vs obstacle count, one line per planner (per planner and sweep point in
    sweeps). More than 8 lines of several planner types: one panel per type."""
    series = series_of(summary, planners)
    labels = [lab for lab, _, _ in series]
    planner_of = {lab: p for lab, p, _ in series}.get
    if not styles or any(lab not in styles for lab in labels):
        styles = style(labels, summary, planner_of)
    groups = type_groups(labels, summary, planner_of)
    panels = list(groups.items()) if len(labels) > 8 and len(groups) > 1 else [(None, labels)]
    counts = sorted({c["obstacles"] for c in summary["cells"]})
    step = tick_step(counts)
    rows = len(panels)
    fig, axes = plt.subplots(rows, 1, figsize=(7.5, 4.8 if rows == 1 else 2.5 * rows + 0.8),
                             squeeze=False, sharex=True, sharey=True)
    axes = axes[:, 0]
    by_series = {}
    for c in summary["cells"]:
        by_series.setdefault(cell_series(c), []).append(c)
    for ax, (kind, names) in zip(axes, panels):
        offs = dodge_offsets(len(names), step)
        for k, lab in enumerate(names):
            cells = sorted(by_series.get(lab, []), key=lambda c: c["obstacles"])
            if not cells:
                continue
            x = np.array([c["obstacles"] for c in cells], float) + offs[k]
            y = np.array([c["success_rate"] for c in cells])
            lo = np.array([c["ci95"][0] for c in cells])
            hi = np.array([c["ci95"][1] for c in cells])
            color, marker, ls = styles[lab]
            ax.errorbar(x, 100 * y, yerr=[100 * np.clip(y - lo, 0, None), 100 * np.clip(hi - y, 0, None)],
                        color=color, marker=marker, ls=ls, ms=5, capsize=3, lw=1.5, label=lab)
        ax.set_ylim(-3, 103)
        ax.grid(alpha=0.3)
        ax.set_ylabel("success rate [%]")
        ax.xaxis.set_tick_params(labelbottom=True)
        if kind is not None:
            ax.set_title(f"{kind} planners", fontsize=9, loc="left")
        if len(panels) > 1:  # one legend per panel, right of it
            ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7, frameon=False,
                      borderaxespad=0)
    ax = axes[-1]
    ax.set_xlabel("number of obstacles")
    ax.set_xticks(counts)
    if len(counts) > 10:  # keep tick labels apart
        ax.set_xticks(counts[::int(math.ceil(len(counts) / 10))])
    if len(counts) == 1:  # one tick: the dodged markers stay near it, not across the axis
        ax.set_xlim(counts[0] - step, counts[0] + step)
    else:
        ax.set_xlim(counts[0] - 0.5 * step, counts[-1] + 0.5 * step)
    n = sorted({c["trials"] for c in summary["cells"]})
    title = ("Success rate (error bars: Wilson 95 % interval, "
             + (f"{n[0]} trials per point)" if len(n) == 1 else f"{n[0]}-{n[-1]} trials per point)"))
    if any(p for _, _, p in series):
        title += "\none line per planner and sweep point; scripts/plot_sweep.py: success vs the swept parameters"
    note = incomplete_note(summary)
    if note:
        title = note + "\n" + title
    fig.suptitle(title, fontsize=10, color="black")
    fig.tight_layout()
    if len(panels) == 1:
        outside_legend(fig, axes[0].get_legend_handles_labels())
    save(fig, path)


def trial_series(t):
    return series_label(t.get("planner"), t.get("point"))


def smoothness_points(summary, trials, planners):
    """Per series (planner, or planner at a sweep point; `series_label`): (time median, p10, p90,
    smoothness median, p10, p90, n) of successful runs, pooled over obstacle counts. None for
    series without a success. planners: the series labels."""
    out = {}
    if trials is not None:
        for p in planners:
            ok = [t for t in trials if trial_series(t) == p and t.get("success")]
            ok = [t for t in ok if t.get("smoothness") is not None and trial_latency(t) is not None]
            if not ok:
                out[p] = None
                continue
            tm = [trial_latency(t) for t in ok]
            sm = [t["smoothness"] for t in ok]
            out[p] = (percentile(tm, .5), percentile(tm, .1), percentile(tm, .9),
                      percentile(sm, .5), percentile(sm, .1), percentile(sm, .9), len(ok))
    return out


def cell_points(summary, trials, planners, count):
    """Per planner at one obstacle count: the same tuple as smoothness_points."""
    if trials is not None:
        return smoothness_points(summary, [t for t in trials if t.get("obstacles") == count], planners)
    pts = {}
    for c in summary["cells"]:
        if c["obstacles"] != count:
            continue
        sm = c.get("smoothness") or {}
        tm = c.get("planning_time_success_s") or c.get("planning_time_s") or {}
        if not sm.get("n") or sm.get("median") is None or tm.get("median") is None:
            continue
        pts[cell_series(c)] = (tm["median"], tm["p10"], tm["p90"], sm["median"], sm["p10"], sm["p90"], sm["n"])
    return pts


# Labelled latency ticks within a narrow range (at most 30x): the densest of these sequences (per
# decade) that puts 2 to MAX_LATENCY_TICKS ticks in the range; wider ranges (or none fits):
# decades only. No minor tick is labelled (matplotlib labelled the minor ticks of narrow ranges,
# and neighbouring labels touched).
LATENCY_TICK_SEQUENCES = ((1, 1.5, 2, 3, 5, 7), (1, 2, 5))
MAX_LATENCY_TICKS = 5


def latency_ticks(lo, hi):
    """Tick values in [lo, hi] for a log axis, or None for decades only."""
    if hi / lo > 30:
        return None
    decades = range(int(math.floor(math.log10(lo))), int(math.ceil(math.log10(hi))) + 1)
    for seq in LATENCY_TICK_SEQUENCES:
        ticks = [m * 10.0 ** e for e in decades for m in seq if lo <= m * 10.0 ** e <= hi]
        if 2 <= len(ticks) <= MAX_LATENCY_TICKS:
            return ticks
    return None


def set_latency_ticks(ax, xlim):
    """The latency axis' ticks: chosen values with plain labels in a narrow range, decades in a
    wide one; minor ticks unlabelled either way."""
    ticks = latency_ticks(*xlim) if xlim else None
    if ticks:
        ax.xaxis.set_major_locator(matplotlib.ticker.FixedLocator(ticks))
        ax.xaxis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda x, _: f"{x:g}"))
    else:
        ax.xaxis.set_major_locator(matplotlib.ticker.LogLocator(base=10, numticks=6))
    ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())


# The zoomed smoothness figure (smoothness_vs_time_zoom.png): the range of the paper's > 0.98
# claim, where the RMP and CHOMP points otherwise sit on top of each other at 0.99-1.0 under an
# axis stretched to RRTConnect's 0.55.
SMOOTH_ZOOM = (0.95, 1.002)


def smoothness_zoom_wanted(summary, trials, planners):
    """Whether the full smoothness axis hides the claim's range: a median or bar below 0.95
    stretches it while some series' median lies within 0.95-1.0."""
    labels = [lab for lab, _, _ in series_of(summary, planners)]
    pts = [pt for pt in smoothness_points(summary, trials, labels).values() if pt]
    return any(pt[4] < SMOOTH_ZOOM[0] for pt in pts) and any(pt[3] >= SMOOTH_ZOOM[0] for pt in pts)


def plot_smoothness(summary, trials, planners, styles, path, ylim=None):
    """ylim: a fixed smoothness range (a zoom; the series off it are named in the title)."""
    series = series_of(summary, planners)
    planners = [lab for lab, _, _ in series]  # from here on: the series labels
    planner_of = {lab: p for lab, p, _ in series}.get
    if not styles or any(lab not in styles for lab in planners):
        styles = style(planners, summary, planner_of)
    counts = sorted({c["obstacles"] for c in summary["cells"]})
    pooled = smoothness_points(summary, trials, planners)
    if len(counts) == 1:  # one density: its panel is the pooled one (never the same panel twice)
        panels = [(f"{counts[0]} obstacles", pooled or cell_points(summary, trials, planners, counts[0]))]
    else:
        panels = [("all obstacle counts", pooled)] if pooled else []
        panels += [(f"{count} obstacles", cell_points(summary, trials, planners, count)) for count in counts]
    cols = min(len(panels), 3)
    rows = int(math.ceil(len(panels) / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(4.4 * cols, 3.4 * rows), squeeze=False,
                             sharex=True, sharey=True)
    axes = axes.ravel()
    # One scale for every panel: the range of every plotted median and bar.
    xs, ys = [], []
    for _, pts in panels:
        for pt in pts.values():
            if pt is None:
                continue
            tm, t10, t90, sm, s10, s90, n = pt
            xs += [tm] + ([t10, t90] if n >= MIN_N_BARS else [])
            ys += [sm] + ([s10, s90] if n >= MIN_N_BARS else [])
    xs = [x for x in xs if x is not None and x > 0]
    xlim = (min(xs) / 1.6, max(xs) * 1.6) if xs else None
    # Planners with successes but no per-trial latency (GPU batch shares): said once, not plotted.
    batch_only = sorted({trial_series(t) for t in trials or [] if t.get("success") and trial_latency(t) is None},
                        key=lambda p: planners.index(p) if p in planners else 0)
    handles = {}
    for k, (title, pts) in enumerate(panels):
        ax = axes[k]
        for p in planners:
            pt = pts.get(p)
            if pt is None:
                continue
            tm, t10, t90, sm, s10, s90, n = pt
            if tm is None or tm <= 0:
                continue
            color, marker, _ = styles[p]
            bars = n >= MIN_N_BARS
            h = ax.errorbar([tm], [sm], xerr=[[max(0.0, tm - t10)], [max(0.0, t90 - tm)]] if bars else None,
                            yerr=[[max(0.0, sm - s10)], [max(0.0, s90 - sm)]] if bars else None,
                            color=color, marker=marker, ms=6 if bars else 5, capsize=3, lw=1.2,
                            mfc=color if bars else "none", label=p)
            handles.setdefault(p, h)
        ax.set_xscale("log")
        ax.set_title(title, fontsize=9)
        ax.grid(alpha=0.3, which="major")
        set_latency_ticks(ax, xlim)
        ax.tick_params(axis="both", labelsize=8)
        # Shared scales, but every panel labels its x ticks (sharex would keep them only on the
        # bottom row, leaving a panel above an empty slot without any).
        ax.xaxis.set_tick_params(which="both", labelbottom=True)
        if not any(v is not None for v in pts.values()):
            ax.text(0.5, 0.5, "no successful runs", ha="center", va="center", transform=ax.transAxes)
        missing = [p for p in planners if pts.get(p) is None and p not in batch_only]
        if missing and len(missing) < len(planners):  # named above the panel, never over data
            ax.set_title(title + "\n" + textwrap.fill("no success: " + ", ".join(missing), 70),
                         fontsize=7)
    if xlim:
        axes[0].set_xlim(*xlim)
    if ylim:
        axes[0].set_ylim(*ylim)
    elif ys:
        lo, hi = min(ys), max(ys)
        pad = max(0.002, 0.06 * (hi - lo))
        axes[0].set_ylim(lo - pad, min(1.0 + pad, hi + pad))
    for ax in axes[len(panels):]:
        ax.axis("off")
    for ax in axes[:len(panels)]:
        # Three decimals, so ticks 0.001 apart at least: the y range is >= 0.004 (its padding),
        # and at most 5 bins keep every step >= 0.001 (once 0.0005 steps printed each label twice).
        ax.yaxis.set_major_locator(matplotlib.ticker.MaxNLocator(nbins=5, steps=[1, 2, 2.5, 5, 10]))
        ax.yaxis.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%.3f"))
    fig.supylabel("smoothness", fontsize=9)
    inc = incomplete_note(summary)
    if ylim:  # say the zoom and what it leaves off
        off = [p for p in planners if pooled.get(p) and pooled[p][3] < ylim[0]]
        inc = (inc + "\n" if inc else "") + f"y axis zoomed to {ylim[0]:.2f}-{min(ylim[1], 1.0):.2f}" + (
            "; pooled medians below it, off the axis: " + ", ".join(off) if off else "")
    fig.suptitle((inc + "\n" if inc else "")
                 + "Smoothness vs per-trial latency of the successful runs: median; bars 10th-90th "
                 f"percentile where n >= {MIN_N_BARS} (hollow marker: fewer runs, no bars)", fontsize=10)
    fig.tight_layout(rect=(0, 0.07, 1, 1))
    fig.supxlabel("per-trial latency [s] (log; the compute of one whole trial)", fontsize=9, y=0.035)
    note = SMOOTHNESS_DEF
    if batch_only:
        note += ("\nnot shown (ran as GPU batches; no per-trial latency in these records, see "
                 "throughput.png): " + ", ".join(batch_only))
    fig.text(0.5, 0.0, note, ha="center", va="bottom", fontsize=8, color="0.25")
    labels = [p for p in planners if p in handles]
    if trials is not None:
        labels_n = [f"{p} (n={pooled[p][6]})" if pooled.get(p) else p for p in labels]
    else:
        labels_n = labels
    outside_legend(fig, ([handles[p] for p in labels], labels_n))
    save(fig, path)


def throughput_points(summary, trials, planners):
    """Per planner: trials per second of its batches, from a summary throughput column or the
    trials' batch stats (batch_trials / batch_time_s per distinct batch); {} if none. Cells
    with "batched_trials": 0 are left out: their throughput column is one CPU worker's rate."""
    out = {}
    for c in summary["cells"]:
        if not c.get("batched_trials", 1):
            continue  # no batch: the runner's CPU rate (trials per worker-second), not a batch's
        for key, v in c.items():
            if "throughput" in key and isinstance(v, (int, float)) and v > 0:
                out.setdefault(c["planner"], []).append(v)
            elif "throughput" in key and isinstance(v, dict) and isinstance(v.get("median"), (int, float)):
                out.setdefault(c["planner"], []).append(v["median"])
    if out:
        return {p: float(np.median(v)) for p, v in out.items()}
    for p in planners:
        batches = set()
        for t in trials or []:
            st = t.get("stats") or {}
            if t.get("planner") != p:
                continue
            for tk, nk in (("batch_time_s", "batch_trials"), ("gpu_batch_time_s", "gpu_batch_trials")):
                if st.get(tk) and st.get(nk):
                    batches.add((st[tk], st[nk]))
        if batches:
            out[p] = sum(n for _, n in batches) / sum(tm for tm, _ in batches)
    return out


def batches_of(trials, planner):
    """The distinct (batch time, batch trials) pairs of a planner's trials."""
    out = set()
    for t in trials or []:
        if t.get("planner") != planner:
            continue
        st = t.get("stats") or {}
        for tk, nk in (("batch_time_s", "batch_trials"), ("gpu_batch_time_s", "gpu_batch_trials")):
            if st.get(tk) and st.get(nk):
                out.add((st[tk], st[nk]))
    return out


def shared_batch_groups(trials, planners):
    """Planners whose trials carry the same (batch time, batch trials) pairs ran in one batch
    together (older GPU runs launched several planners at once): groups of 2 or more such
    planners, in planner order. Their per-planner rate would be the shared batch's, repeated."""
    sets = {p: batches_of(trials, p) for p in planners}
    group = {p: {p} for p in planners}
    for i, a in enumerate(planners):
        for b in planners[i + 1:]:
            if sets[a] and sets[a] & sets[b] and group[a] is not group[b]:
                merged = group[a] | group[b]
                for p in merged:
                    group[p] = merged
    seen, out = set(), []
    for p in planners:
        g = group[p]
        if len(g) > 1 and id(g) not in seen:
            seen.add(id(g))
            out.append([q for q in planners if q in g])
    return out


def plot_throughput(summary, trials, planners, styles, path):
    pts = throughput_points(summary, trials, planners)
    if not pts:
        return False
    names = [p for p in planners if p in pts]
    # Planners that shared batches: one bar per group (the batches' rate), not one per planner.
    bars, labels, colours = [], [], []
    groups = shared_batch_groups(trials, names)
    grouped = {p: g for g in groups for p in g}
    for p in names:
        g = grouped.get(p)
        if g is None:
            bars.append(pts[p])
            labels.append(p)
            colours.append(styles[p][0])
        elif p == g[0]:
            union = set().union(*(batches_of(trials, q) for q in g))
            bars.append(sum(n for _, n in union) / sum(tm for tm, _ in union))
            labels.append((f"{g[0]} … {g[-1]}" if len(g) > 2 else " + ".join(g)) + f"\n({len(g)} planners, shared)")
            colours.append(styles[p][0])
    fig, ax = plt.subplots(figsize=(max(4.5, 0.6 * len(labels) + 2), 3.8 + (0.4 if groups else 0)))
    ax.bar(range(len(labels)), bars, color=colours)
    ax.set_xticks(range(len(labels)))
    ax.set_xticklabels(labels, rotation=45, ha="right", fontsize=8)
    ax.set_yscale("log")
    ax.set_ylabel("batch throughput [trials/s]")
    note = ""
    if groups:
        note = "\n" + "; ".join(
            f"{len(g)} planners ({', '.join(g) if len(g) <= 4 else g[0] + ' … ' + g[-1]}) ran in shared batches: "
            f"one bar, the rate of their {len(set().union(*(batches_of(trials, q) for q in g)))} batches"
            for g in groups)
    ax.set_title(textwrap.fill("Batch throughput of planners run as device batches (trials per second of batch "
                               "time; not a per-trial latency)", 70) + textwrap.fill(note, 90, replace_whitespace=False),
                 fontsize=9)
    ax.grid(alpha=0.3, axis="y")
    fig.tight_layout()
    save(fig, path)
    return True


def fmt(x, spec):
    return "–" if x is None or (isinstance(x, float) and math.isnan(x)) else format(x, spec)


def write_table(summary, planners, path):
    rank = {p: i for i, p in enumerate(planners)}
    # Sweeps: a `point` column after planner (docs/formats.md), rows in the cells' point order.
    sweep = any(c.get("point") for c in summary["cells"])
    order = {id(c): i for i, c in enumerate(summary["cells"])}
    key = (lambda c: (rank.get(c["planner"], 1 << 30), order[id(c)])) if sweep else \
        (lambda c: (rank.get(c["planner"], 1 << 30), c["obstacles"]))
    cells = sorted(summary["cells"], key=key)
    lines = []
    note = incomplete_note(summary)
    if note:
        lines += [f"**{note}** (the rows count the trials present)", ""]
    lines += ["| planner |" + (" point |" if sweep else "") + " obstacles | trials | success | Wilson 95 % "
              "| smoothness (successful runs): median [p10, p90] "
              "| planning time (all trials): median [p10, p90] (s) "
              "| planning time (successful trials, as the figures): median (s) | outcomes |",
              "|---|" + ("---|" if sweep else "") + "---:|---:|---:|---|---|---|---|---|"]
    for c in cells:
        sm = c.get("smoothness") or {}
        tm = c.get("planning_time_s") or {}
        ts = c.get("planning_time_success_s") or {}
        outcomes = ", ".join(f"{k} {v}" for k, v in sorted((c.get("outcomes") or {}).items()))
        lines.append(
            f"| {c['planner']} | " + (f"{point_text(c.get('point'))} | " if sweep else "") + f"{c['obstacles']} | {c['trials']} | {100 * c['success_rate']:.1f} % "
            f"| [{100 * c['ci95'][0]:.1f}, {100 * c['ci95'][1]:.1f}] % "
            f"| {fmt(sm.get('median'), '.4f')} [{fmt(sm.get('p10'), '.4f')}, {fmt(sm.get('p90'), '.4f')}] "
            f"| {fmt(tm.get('median'), '.3g')} [{fmt(tm.get('p10'), '.3g')}, {fmt(tm.get('p90'), '.3g')}] "
            f"| {fmt(ts.get('median'), '.3g')} "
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
        if os.path.exists(out) and not os.path.isdir(out):
            raise UsageError(f"--out {out}: is a file; give a directory for the figures and the table")
        try:
            os.makedirs(out, exist_ok=True)
        except OSError as e:
            raise UsageError(f"--out {out}: cannot create the directory ({e.strerror})")
        planners = planner_order(summary)
        styles = style(planners, summary)
        plot_success(summary, planners, styles, os.path.join(out, "success_rate.png"))
        plot_smoothness(summary, trials, planners, styles, os.path.join(out, "smoothness_vs_time.png"))
        if smoothness_zoom_wanted(summary, trials, planners):
            plot_smoothness(summary, trials, planners, styles, os.path.join(out, "smoothness_vs_time_zoom.png"),
                            ylim=SMOOTH_ZOOM)
        plot_throughput(summary, trials, planners, styles, os.path.join(out, "throughput.png"))
        write_table(summary, planners, os.path.join(out, "summary.md"))
    except UsageError as e:
        print(f"plot_results.py: error: {e}", file=sys.stderr)
        return 2
    except OSError as e:  # e.g. a figure that cannot be written
        print(f"plot_results.py: error: {e.filename}: {e.strerror}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
