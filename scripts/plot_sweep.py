#!/usr/bin/python3
"""Success rate of a sweep (docs/formats.md "Sweeps") against one swept parameter (a line plot,
one line per planner, Wilson 95 % intervals as error bars, taken over the distinct worlds where
a marker pools several trials of one world) or two (a heat map per planner, each
cell annotated with rate and interval).

    plot_sweep.py OUT [--x KEY] [--y KEY] [--fix KEY=VALUE ...] [--by-obstacles] [--out FILE]

OUT is a run (or merged) directory of `rmpbench run`; its trials.jsonl is read. KEY is a swept
dotted name (`rmp-ray.eta_rep`, `map.voxel_size`) or a parameter name alone (`eta_rep`), which
matches `<planner>.eta_rep` of every planner, so planners swept on their own keys share an axis.
Trials are pooled over worlds, obstacle counts (unless --by-obstacles: one line per count) and
over the swept keys not plotted that the planner has (a panel's title names them: another
planner's keys are not pooled over), unless --fix selects one of their values. A planner that no
key sweeps is drawn as a dashed line at its pooled rate, "(not swept)"; one swept on other keys
only (its own panel shows it) is left out of the panel, as of a heat map. Without
--x or --y: one panel per swept key (`<planner>.K` of several planners share the panel K),
written to OUT/sweep.png; with --x: that key, OUT/sweep_<key>.png; with --y (x default: the
alphabetically first key) OUT/sweep_<x>_<y>.png. Success rates in %; axis labels carry the unit
of the key (the unit suffix of its name, `_m`, `_s`, `_deg`, ...; `map.voxel_size` in m); the
lines of planners at the same x are dodged apart by a fraction of the x spacing. A sampled sweep
(`"sample": "random"` or `"latin_hypercube"`, read from OUT/experiment.json) draws a numeric key's
points as a scatter without connecting lines, at their own values, with a few round tick labels
(a log axis for a `log` range), and --x/--y as a scatter coloured by success; a title says
"pooled over" only where a marker pools several configurations of the other keys."""
import argparse, json, math, os, sys
from collections import defaultdict

Z = 1.959964  # 95 %, as stats.cpp


def wilson(k, n):
    if n == 0:
        return 0.0, 1.0
    p = k / n
    d = 1 + Z * Z / n
    c = (p + Z * Z / (2 * n)) / d
    h = Z * math.sqrt(p * (1 - p) / n + Z * Z / (4 * n * n)) / d
    return max(0.0, c - h), min(1.0, c + h)


def world_interval(g):
    """Wilson 95 % interval of the success rate of group g = [ok, n, worlds]. Where the group pools
    several trials of one world (points of the keys not plotted, or obstacle counts, flown in the
    same worlds), its trials are not independent: the interval is taken over the distinct worlds,
    n_eff = len(worlds) with the same rate (the world is the unit that was sampled; conservative
    where the pooled points of a world disagree)."""
    ok, n, worlds = g
    m = len(worlds)
    if 0 < m < n and None not in worlds:  # records without a world id: each trial its own
        return wilson(ok * m / n, m)
    return wilson(ok, n)


def die(msg):
    print(f"plot_sweep.py: error: {msg}", file=sys.stderr)
    sys.exit(2)


def load(out_dir):
    path = os.path.join(out_dir, "trials.jsonl")
    if not os.path.isfile(path):
        die(f"{path}: no such file (expected a run directory of rmpbench run)")
    trials = []
    with open(path) as f:
        for line in f:
            try:
                t = json.loads(line)
            except ValueError:
                continue
            if isinstance(t, dict) and "planner" in t and "success" in t:
                trials.append(t)
    if not any("point" in t for t in trials):
        die(f"{path}: no trial has a sweep point (the experiment has no \"sweep\")")
    order = []
    try:
        with open(os.path.join(out_dir, "summary.json")) as f:
            order = json.load(f).get("planner_order", [])
    except (OSError, ValueError):
        pass
    for t in trials:
        if t["planner"] not in order:
            order.append(t["planner"])
    try:  # the sweep's form: a grid, or a sample (random / latin_hypercube) with its ranges
        with open(os.path.join(out_dir, "experiment.json")) as f:
            sw = (json.load(f).get("resolved") or {}).get("sweep") or {}
        SWEEP["mode"] = sw.get("mode")
        SWEEP["params"] = (sw.get("spec") or {}).get("params") or {}
    except (OSError, ValueError, AttributeError):
        pass
    return trials, order


# The sweep's form (experiment.json `resolved.sweep`, docs/formats.md "Sweeps"): a sampled sweep
# (`random`, `latin_hypercube`) has one configuration per point, so its panels are scatters.
SWEEP = {"mode": None, "params": {}}


def sampled():
    return SWEEP["mode"] in ("random", "latin_hypercube")


def log_range(key, xs):
    """Whether the x axis of KEY is logarithmic: a `log` range of the sample, else values > 0
    spanning 20x or more."""
    specs = [v for k, v in SWEEP["params"].items() if k == key or k.endswith("." + key)]
    if any(isinstance(v, dict) and v.get("log") for v in specs):
        return True
    return bool(xs) and min(xs) > 0 and max(xs) / min(xs) >= 20


def others_of(point, keys):
    """The point's values of every key but `keys` (a plotted key matches as lookup() does)."""
    return json.dumps(sorted((k, v) for k, v in (point or {}).items()
                             if not any(k == x or k.endswith("." + x) for x in keys)))


def round_ticks(ax, axis, logscale):
    """A few round tick labels (a sample's values are no ticks: 12 of them at 6 digits overprint)."""
    import matplotlib.ticker as mt
    ax_ = ax.xaxis if axis == "x" else ax.yaxis
    if logscale:
        ax_.set_major_locator(mt.LogLocator(base=10, subs=(1.0, 2.0, 5.0), numticks=8))
        ax_.set_major_formatter(mt.FuncFormatter(lambda v, _: f"{v:g}"))
        ax_.set_minor_locator(mt.NullLocator())
    else:
        ax_.set_major_locator(mt.MaxNLocator(nbins=6, steps=[1, 2, 2.5, 5, 10]))


def lookup(point, key, planner):
    """The value of KEY in a point: the dotted key itself, or <planner>.KEY, or the one key
    ending in .KEY; None if absent."""
    if not point:
        return None
    if key in point:
        return point[key]
    if f"{planner}.{key}" in point:
        return point[f"{planner}.{key}"]
    hits = [v for k, v in point.items() if k.endswith("." + key)]
    return hits[0] if len(hits) == 1 else None


def sort_values(vals):
    nums = [v for v in vals if isinstance(v, (int, float)) and not isinstance(v, bool)]
    if len(nums) == len(vals):
        return sorted(vals), True
    return sorted(vals, key=lambda v: json.dumps(v)), False


def label(v):
    return v if isinstance(v, str) else json.dumps(v)


# Units of swept keys: a parameter's unit is the suffix of its name where it has one (the
# project's naming rule: `radius_m`, `dt_s`, `vertical_min_deg`, `rate_hz`, `gravity_mps2`,
# `surface_eps_vox`); `map.voxel_size` (docs/formats.md: metres) has none in its name.
SUFFIX_UNITS = (("_mps2", "m/s²"), ("_deg", "°"), ("_hz", "Hz"), ("_vox", "voxels"),
                ("_steps", "steps"), ("_m", "m"), ("_s", "s"))
NAME_UNITS = {"voxel_size": "m"}


def unit_of(key):
    name = key.rsplit(".", 1)[-1]
    if name in NAME_UNITS:
        return NAME_UNITS[name]
    for suffix, unit in SUFFIX_UNITS:
        if name.endswith(suffix):
            return unit
    return None


def axis_label(key):
    u = unit_of(key)
    return f"{key} [{u}]" if u else key


def panel_keys(keys):
    """The swept keys, one panel each; `<planner>.K` of several planners share one (K alone)."""
    by_param = defaultdict(list)
    for k in keys:
        by_param[k.rsplit(".", 1)[-1] if not k.startswith(("map.", "sim.")) else k].append(k)
    return [ks[0] if len(ks) == 1 else p for p, ks in sorted(by_param.items())]


def owns(key, planner):
    """Whether a swept key varies the planner: `<planner>.K`, or a map/sim key (every planner)."""
    return key.startswith(("map.", "sim.")) or key.startswith(planner + ".")


def pooled_keys(keys, planners, plotted):
    """The swept keys the planners' trials are pooled over in a panel of the keys `plotted`:
    those that vary one of these planners (not another planner's own keys)."""
    return [k for k in keys if not any(k == x or k.endswith("." + x) for x in plotted)
            and any(owns(k, p) for p in planners)]


def dodge(n, k):
    """Offset of series k of n, as a fraction of the spacing of the x values (8 % apart, 40 %
    of it at most), so the error bars of planners at the same x stay apart."""
    if n <= 1:
        return 0.0
    return min(0.4, 0.08 * (n - 1)) * (k / (n - 1) - 0.5)


def line_panel(ax, trials, x, keys, by_obstacles, order):
    """Success rate [%] vs swept key x, one line per planner (and obstacle count), pooled over
    the other swept keys."""
    groups = defaultdict(lambda: [0, 0, set()])  # (planner, obstacles|None, x) -> [ok, n, worlds]
    flat = defaultdict(lambda: [0, 0])    # planners without the key
    configs = defaultdict(set)  # (planner, obstacles|None, x) -> the other keys' assignments
    for t in trials:
        obs = t["obstacles"] if by_obstacles else None
        xv = lookup(t.get("point"), x, t["planner"])
        g = flat[(t["planner"], obs)] if xv is None else groups[(t["planner"], obs, json.dumps(xv))]
        g[0] += 1 if t["success"] else 0
        g[1] += 1
        if xv is not None:
            g[2].add(t.get("world"))
            configs[(t["planner"], obs, json.dumps(xv))].add(others_of(t.get("point"), [x]))
    xs, numeric = sort_values([json.loads(s) for s in {k[2] for k in groups}])
    logx = numeric and log_range(x, xs)
    scatter = numeric and sampled()  # a sample: one configuration per marker, no line through them
    if logx:
        ax.set_xscale("log")
    pos = {json.dumps(v): (v if numeric else i) for i, v in enumerate(xs)}
    if numeric and len(xs) > 1:
        gaps = [math.log(b / a) if logx else b - a for a, b in zip(xs, xs[1:])]
        step = min(gaps)
    else:
        step = 1.0 if not numeric else (math.log(2) if logx else max(abs(xs[0]) * 0.2, 1e-9))
    series = sorted({(t["planner"], t["obstacles"] if by_obstacles else None) for t in trials},
                    key=lambda s: (order.index(s[0]) if s[0] in order else len(order), s[1] or 0))
    drawn = [s for s in series if any(k[:2] == s for k in groups)]
    swept = {t["planner"] for t in trials if t.get("point")}  # any key varies it
    for planner, obs in series:
        name = planner + (f" ({obs} obstacles)" if obs is not None else "")
        if (planner, obs) not in drawn:
            if planner in swept:  # swept on keys of its own, shown in their panels
                continue
            ok, n = flat[(planner, obs)]
            rate = 100 * ok / n
            ax.axhline(rate, ls="--", lw=1, color="0.5")
            # Below the line near the top of the frame (100 %), above it elsewhere.
            ax.text(0.99, rate, f" {name} (not swept)", va="top" if rate > 90 else "bottom",
                    ha="right", fontsize=8, color="0.3", transform=ax.get_yaxis_transform())
            continue
        off = 0.0 if scatter else dodge(len(drawn), drawn.index((planner, obs))) * step
        pts = sorted(((pos[k[2]], groups[k]) for k in groups if k[:2] == (planner, obs)), key=lambda p: p[0])
        px = [p * math.exp(off) if logx else p + off for p, _ in pts]
        rate = [100 * g[0] / g[1] for _, g in pts]
        ci = [world_interval(g) for _, g in pts]
        err = [[r - 100 * lo for r, (lo, hi) in zip(rate, ci)], [100 * hi - r for r, (lo, hi) in zip(rate, ci)]]
        ci_ = series.index((planner, obs))  # one colour per planner (and count) in every panel
        ax.errorbar(px, rate, yerr=err, marker="o", ms=5, capsize=3, label=name, color=f"C{ci_ % 10}",
                    ls="none" if scatter else "-")
    if scatter:
        round_ticks(ax, "x", logx)
    elif numeric:
        ax.set_xticks(xs, [label(v) for v in xs])
        ax.xaxis.set_minor_locator(__import__("matplotlib").ticker.NullLocator())
    else:
        ax.set_xticks(range(len(xs)), [label(v) for v in xs])
    if numeric and len(xs) == 1 or not numeric:
        lo, hi = (xs[0], xs[-1]) if numeric else (0, len(xs) - 1)
        ax.set_xlim(lo - step, hi + step) if not logx else None
    ax.set_xlabel(axis_label(x))
    ax.set_ylabel("success rate [%]")
    ax.set_ylim(-3, 103)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0, frameon=False)
    pooled = pooled_keys(keys, [p for p, _ in drawn], [x])
    # "pooled over" only where a marker does pool several configurations (in a sample each x is
    # mostly one point, the other keys differing from point to point).
    pools = any(len(configs[k]) > 1 for k in groups)
    if pooled and pools:
        note = ("\npooled over the sampled values of " if sampled() else "\npooled over ") + ", ".join(pooled)
    elif pooled and sampled():
        note = "\none sampled point per marker (" + ", ".join(pooled) + " differ between points)"
    else:
        note = ""
    ax.set_title(f"vs {x}" + note, fontsize=9)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out_dir")
    ap.add_argument("--x", help="swept key on the x axis (default: the first swept key)")
    ap.add_argument("--y", help="second swept key: a heat map instead of a line plot")
    ap.add_argument("--fix", action="append", default=[], metavar="KEY=VALUE",
                    help="keep only trials whose point has this value (JSON) for KEY")
    ap.add_argument("--by-obstacles", action="store_true", help="one line per obstacle count")
    ap.add_argument("--out", help="image file to write (.png, .pdf, .svg)")
    a = ap.parse_args()

    trials, order = load(a.out_dir)
    keys = sorted({k for t in trials for k in (t.get("point") or {})})
    x = a.x or (a.y and keys[0]) or keys[0]
    if not any(lookup(t.get("point"), x, t["planner"]) is not None for t in trials):
        die(f"--x {x}: not a swept key of this run (swept: {', '.join(keys)})")
    if a.y and not any(lookup(t.get("point"), a.y, t["planner"]) is not None for t in trials):
        die(f"--y {a.y}: not a swept key of this run (swept: {', '.join(keys)})")
    for fx in a.fix:
        if "=" not in fx:
            die(f"--fix {fx}: expected KEY=VALUE")
        k, v = fx.split("=", 1)
        try:
            want = json.loads(v)
        except ValueError:
            want = v
        trials = [t for t in trials
                  if lookup(t.get("point"), k, t["planner"]) in (None, want)]
    if not trials:
        die("no trials left after --fix")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    if a.x or a.y:
        out = a.out or os.path.join(a.out_dir, "sweep_" + "_".join(
            s.replace(".", "-") for s in ([x] + ([a.y] if a.y else []))) + ".png")
    else:  # every swept key, a panel each
        out = a.out or os.path.join(a.out_dir, "sweep.png")

    if not a.y:
        xkeys = [x] if a.x else panel_keys(keys)
        cols = min(len(xkeys), 2)
        rows = int(math.ceil(len(xkeys) / cols))
        fig, axes = plt.subplots(rows, cols, figsize=(6.4 * cols, 4.3 * rows), squeeze=False, sharey=True)
        for ax, key in zip(axes.ravel(), xkeys):
            line_panel(ax, trials, key, keys, a.by_obstacles, order)
        for ax in axes.ravel()[len(xkeys):]:
            ax.axis("off")
        fig.suptitle("Sweep: success rate, error bars Wilson 95 % interval" +
                     (" (one panel per swept key)" if len(xkeys) > 1 else ""), fontsize=10)
        fig.tight_layout()
    if a.y:
        cells = defaultdict(lambda: [0, 0, set()])  # (planner, x, y) -> [ok, n, worlds]
        for t in trials:
            xv = lookup(t.get("point"), x, t["planner"])
            yv = lookup(t.get("point"), a.y, t["planner"])
            if xv is None or yv is None:
                continue
            c = cells[(t["planner"], json.dumps(xv), json.dumps(yv))]
            c[0] += 1 if t["success"] else 0
            c[1] += 1
            c[2].add(t.get("world"))
        planners = [p for p in order if any(k[0] == p for k in cells)]
        if not planners:
            die(f"no planner has both {x} and {a.y} in its points")
        pooled = pooled_keys(keys, planners, [x, a.y])
        configs = defaultdict(set)
        for t in trials:
            xv = lookup(t.get("point"), x, t["planner"])
            yv = lookup(t.get("point"), a.y, t["planner"])
            if xv is not None and yv is not None:
                configs[(t["planner"], json.dumps(xv), json.dumps(yv))].add(others_of(t.get("point"), [x, a.y]))
        pools = any(len(v) > 1 for v in configs.values())
        note = ("pooled over " + ", ".join(pooled)) if pooled and pools else \
            (", ".join(pooled) + " differ between points") if pooled and sampled() else ""
        xs, xnum = sort_values([json.loads(s) for s in {k[1] for k in cells}])
        ys, ynum = sort_values([json.loads(s) for s in {k[2] for k in cells}])
    if a.y and sampled() and xnum and ynum:
        # A sample: a scatter at the points' own values, coloured by success (a grid of every
        # distinct value would be a mostly empty table with equal spacing for a log range).
        fig, axes = plt.subplots(1, len(planners), figsize=(1.5 + 4.6 * len(planners), 4.4), squeeze=False)
        sc = None
        for ax, planner in zip(axes[0], planners):
            pts = [(json.loads(k[1]), json.loads(k[2]), c) for k, c in cells.items() if k[0] == planner]
            sc = ax.scatter([p[0] for p in pts], [p[1] for p in pts], c=[100 * p[2][0] / p[2][1] for p in pts],
                            vmin=0, vmax=100, cmap="viridis", s=70, edgecolors="black", linewidths=0.5)
            lx, ly = log_range(x, xs), log_range(a.y, ys)
            if lx:
                ax.set_xscale("log")
            if ly:
                ax.set_yscale("log")
            round_ticks(ax, "x", lx)
            round_ticks(ax, "y", ly)
            ax.grid(alpha=0.3)
            ax.set_xlabel(axis_label(x))
            ax.set_ylabel(axis_label(a.y))
            n = len(pts)
            ax.set_title(f"{planner}: success rate [%] of each of {n} sampled point{'s' if n != 1 else ''}"
                         + (f"\n{note}" if note else ""), fontsize=9)
        fig.colorbar(sc, ax=list(axes[0]), label="success rate [%]")
    elif a.y:
        fig, axes = plt.subplots(1, len(planners), figsize=(1.2 + 0.9 * len(xs) * len(planners) + 1.5, 1.5 + 0.6 * len(ys)),
                                 squeeze=False)
        im = None
        for ax, planner in zip(axes[0], planners):
            grid = [[float("nan")] * len(xs) for _ in ys]
            for i, yv in enumerate(ys):
                for j, xv in enumerate(xs):
                    c = cells.get((planner, json.dumps(xv), json.dumps(yv)))
                    if not c:
                        continue
                    grid[i][j] = 100 * c[0] / c[1]
                    lo, hi = world_interval(c)
                    ax.text(j, i, f"{100 * c[0] / c[1]:.0f} %\n[{100 * lo:.0f}, {100 * hi:.0f}]", ha="center", va="center",
                            fontsize=7, color="black" if c[0] / c[1] > 0.5 else "white")
            im = ax.imshow(grid, vmin=0, vmax=100, cmap="viridis", origin="lower", aspect="auto")
            ax.set_xticks(range(len(xs)), [label(v) for v in xs])
            ax.set_yticks(range(len(ys)), [label(v) for v in ys])
            ax.set_xlabel(axis_label(x))
            ax.set_ylabel(axis_label(a.y))
            ax.set_title(f"{planner}: success rate [%], [Wilson 95 %]" + (f"\n{note}" if note else ""),
                         fontsize=9)
        fig.colorbar(im, ax=list(axes[0]), label="success rate [%]")
    try:
        fig.savefig(out, dpi=120, bbox_inches="tight")
    except (OSError, ValueError) as e:
        die(f"--out {out}: {e}")
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
