#!/usr/bin/python3
"""DIR/REPORT.md of `rmpbench reproduce -o DIR` (docs/reproduce.md): each claim of the paper beside
our number, its 95 % interval and a verdict, per preset where presets differ; the figures; the
parameter table; the density note; the device, commit and date.

Usage: scripts/report_paper.py DIR
Reads DIR/reproduce.json, DIR/runs/*/summary.json and trials.jsonl, DIR/bench-*.json,
DIR/density.json, the LiDAR stage's DIR/lidar-bench-*.json, DIR/lidar/*.json and
DIR/figures/lidar_scan_*.{png,json}, and the figures under DIR/figures; writes
DIR/figures/eval_rate.png, DIR/figures/lidar_rate.png and DIR/REPORT.md (atomically). A stage
whose output is missing (e.g. a DIR made before the LiDAR stage existed) is reported as "not run". Statistics (stated in the report):
  proportions        Wilson score interval (z = 1.96);
  differences of     Newcombe's hybrid score interval from the two Wilson intervals: the paired
  proportions        form (Newcombe 1998, paired data, method 10) where both planners flew the
                     same worlds, else the form for independent samples (his 1998 method 10);
  medians, ratios    percentile bootstrap, 2000 resamples, fixed seed (numpy default_rng(1)).
Needs Debian's python3-numpy and python3-matplotlib, hence /usr/bin/python3.
"""
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_results  # noqa: E402  (the same figures, for every planner of the protocol at once)

Z = 1.959964
BOOT = 2000
# Verdict bands (our choice, docs/reproduce.md): "about equal" success = within ±10 points;
# "saturated" = 256² within ±5 points of 32²; "much faster" = at least 10× lower latency.
EQUAL_PP = 10.0
SATURATION_PP = 5.0
FASTER = 10.0
class UsageError(Exception):
    pass


def wilson(k, n):
    if n == 0:
        return (0.0, 1.0)
    p = k / n
    d = 1 + Z * Z / n
    c = (p + Z * Z / (2 * n)) / d
    h = Z * math.sqrt(p * (1 - p) / n + Z * Z / (4 * n * n)) / d
    return (max(0.0, c - h), min(1.0, c + h))


def newcombe(k1, n1, k2, n2):
    """95 % interval of p1 - p2 (Newcombe 1998, method 10)."""
    p1, p2 = k1 / n1, k2 / n2
    l1, u1 = wilson(k1, n1)
    l2, u2 = wilson(k2, n2)
    d = p1 - p2
    lo = d - math.sqrt((p1 - l1) ** 2 + (u2 - p2) ** 2)
    hi = d + math.sqrt((u1 - p1) ** 2 + (p2 - l2) ** 2)
    return d, lo, hi


def newcombe_paired(a, b, c, d):
    """95 % interval of p1 - p2 for paired trials (Newcombe 1998, "Improved confidence intervals
    for the difference between binomial proportions based on paired data", method 10): the Wilson
    intervals of the two marginal rates combined with the correlation phi of the pairs. a = both
    succeed, b = only the first, c = only the second, d = neither; n = a + b + c + d. phi is
    (ad - bc) / sqrt of the product of the four margins, with Newcombe's correction (ad - bc
    reduced by n/2 when above n/2, 0 between 0 and n/2) and 0 when a margin is 0."""
    n = a + b + c + d
    p1, p2 = (a + b) / n, (a + c) / n
    l1, u1 = wilson(a + b, n)
    l2, u2 = wilson(a + c, n)
    margins = (a + b) * (c + d) * (a + c) * (b + d)
    num = a * d - b * c
    if margins == 0 or 0 <= num <= n / 2:
        phi = 0.0
    else:
        phi = (num - n / 2 if num > n / 2 else num) / math.sqrt(margins)
    dl1, du1, dl2, du2 = p1 - l1, u1 - p1, p2 - l2, u2 - p2
    diff = p1 - p2
    lo = diff - math.sqrt(max(0.0, dl1 ** 2 - 2 * phi * dl1 * du2 + du2 ** 2))
    hi = diff + math.sqrt(max(0.0, du1 ** 2 - 2 * phi * du1 * dl2 + dl2 ** 2))
    return diff, max(-1.0, lo), min(1.0, hi)


def world_generator(run):
    """The run's world generator settings (experiment.json, resolved), or None: trials of two runs
    pair by world name only where the generators agree."""
    e = read_json(os.path.join(run.dir, "experiment.json")) or {}
    return json.dumps(((e.get("resolved") or {}).get("world") or {}).get("generator"), sort_keys=True)


def paired_table(run1, name1, run2, name2):
    """(a, b, c, d) of two planners' successes paired by world, or None where the trials do not
    pair: another world generator, a world flown by one planner only, or a world flown twice."""
    if run1 is not run2 and (world_generator(run1) != world_generator(run2) or world_generator(run1) == "null"):
        return None
    w1, w2 = {}, {}
    for run, name, w in ((run1, name1, w1), (run2, name2, w2)):
        for t in run.of(name):
            key = t.get("world")
            if key is None or key in w:
                return None
            w[key] = bool(t.get("success"))
    if not w1 or set(w1) != set(w2):
        return None
    a = sum(1 for k in w1 if w1[k] and w2[k])
    b = sum(1 for k in w1 if w1[k] and not w2[k])
    c = sum(1 for k in w1 if not w1[k] and w2[k])
    return a, b, c, len(w1) - a - b - c


def difference(run1, name1, run2, name2):
    """(rate1 - rate2, lo, hi, label) over the trials with obstacles: Newcombe's paired interval
    where the two planners flew the same worlds, else his interval for independent samples."""
    k1, n1 = pooled(run1.of(name1))
    k2, n2 = pooled(run2.of(name2))
    tab = paired_table(run1, name1, run2, name2)
    if tab:
        d, lo, hi = newcombe_paired(*tab)
        return d, lo, hi, f"Newcombe, paired by world: {tab[1]} vs {tab[2]} discordant of {sum(tab)}"
    d, lo, hi = newcombe(k1, n1, k2, n2)
    return d, lo, hi, "Newcombe, independent samples: the trials do not pair by world"


MIN_N_VERDICT = 10
PROTOCOL_SEEDS = 100  # seeds per obstacle count of experiments/paper/*.json (docs/reproduce.md)


def seeds_per_density(runs):
    """The fewest worlds any planner of the runs (renders excepted) flew at an obstacle count, or
    None without trials: below PROTOCOL_SEEDS the report carries the quick-run banner."""
    fewest = None
    for run in runs:
        if run.role == "renders" or not run.summary:
            continue
        worlds = {}
        for t in run.trials:
            if t.get("outcome") != "error":
                worlds.setdefault((t.get("planner"), t.get("obstacles")), set()).add(t.get("world", t.get("seed")))
        for planner in run.planners:
            counts = [len(w) for (p, _), w in worlds.items() if p == planner]
            m = min(counts) if counts else 0
            fewest = m if fewest is None else min(fewest, m)
    return fewest  # a bootstrap interval of fewer runs is no basis for a verdict (inconclusive)


def boot_median(x, rng):
    x = np.asarray(x, float)
    idx = rng.integers(0, len(x), size=(BOOT, len(x)))
    m = np.median(x[idx], axis=1)
    return float(np.median(x)), float(np.percentile(m, 2.5)), float(np.percentile(m, 97.5))


def boot_ratio(a, b, rng):
    a, b = np.asarray(a, float), np.asarray(b, float)
    ma = np.median(a[rng.integers(0, len(a), size=(BOOT, len(a)))], axis=1)
    mb = np.median(b[rng.integers(0, len(b), size=(BOOT, len(b)))], axis=1)
    r = ma / np.maximum(mb, 1e-300)
    return float(np.median(a) / max(np.median(b), 1e-300)), float(np.percentile(r, 2.5)), float(
        np.percentile(r, 97.5))


def read_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except FileNotFoundError:
        return None
    except json.JSONDecodeError as e:
        raise UsageError(f"{path}: not valid JSON ({e})")


class Run:
    def __init__(self, root, rec):
        self.name = rec["name"]
        self.role = rec.get("role", self.name)
        self.dir = os.path.join(root, rec.get("dir", "runs/" + self.name))
        self.skipped = rec.get("skipped")
        self.notes = rec.get("notes", [])
        self.summary = None if self.skipped else read_json(os.path.join(self.dir, "summary.json"))
        names = {p["name"] for p in (self.summary or {}).get("planners", [])}
        self.trials = [t for t in (plot_results.load_trials(self.dir) or [])
                       if t.get("planner") in names] if self.summary else []
        self.planners = {p["name"]: p for p in (self.summary or {}).get("planners", [])}

    def of(self, name, positive_only=True):
        return [t for t in self.trials if t.get("planner") == name and t.get("outcome") != "error"
                and (not positive_only or t.get("obstacles", 0) > 0)]


def pooled(trials):
    k = sum(1 for t in trials if t.get("success"))
    return k, len(trials)


def pct(x):
    return f"{100 * x:.1f} %"


def latency_field(trials):
    """The trial field the latencies come from (plot_results.LATENCY_FIELDS: the runner's latency
    column where it writes one, else planning_time_s), or None."""
    for f in plot_results.LATENCY_FIELDS:
        if any(f in t for t in trials):
            return f
    return None


def verdict_band(lo, hi, band_lo, band_hi):
    """holds: the interval lies in the band; fails: it lies outside; else inconclusive."""
    if lo >= band_lo and hi <= band_hi:
        return "holds"
    if hi < band_lo or lo > band_hi:
        return "fails"
    return "inconclusive"


def rmp_groups(run):
    """preset -> [(rays, planner name)] sorted by rays, for the rmp-ray planners of a run."""
    groups = {}
    for name, p in run.planners.items():
        if p.get("type") != "rmp-ray":
            continue
        prm = p.get("params", {})
        groups.setdefault(prm.get("preset", "?"), []).append((int(prm.get("rays", 0)), name))
    return {k: sorted(v) for k, v in groups.items()}


PRESET_LABEL = {"paper": "as coded (preset paper)", "paper-printed": "as printed (preset paper-printed)"}


def nearest(group, rays):
    return min(group, key=lambda rn: abs(math.log(max(rn[0], 1)) - math.log(rays)))


def claims(runs, rng):
    """Rows: (claim id, claim, variant, paper, ours, interval, verdict)."""
    rows = []
    rmp = next((r for r in runs if r.role == "rmp" and r.summary), None)
    esdf = next((r for r in runs if r.role == "esdf" and r.summary), None)
    chomp = next((r for r in runs if r.role == "chomp" and r.summary), None)
    ompl = next((r for r in runs if r.role == "ompl" and r.summary), None)
    groups = rmp_groups(rmp) if rmp else {}
    chomp_by_solver = {}
    if chomp:
        for name, p in chomp.planners.items():
            prm = p.get("params", {})
            chomp_by_solver.setdefault(prm.get("solver", "?"), []).append(name)

    def best_chomp(names):
        return max(names, key=lambda n: (pooled(chomp.of(n))[0] / max(1, pooled(chomp.of(n))[1]),
                                         n))

    missing = "not run (see the notes)"
    # C1: RMP 32² ≈ best-tuned CHOMP in success.
    for preset, group in groups.items():
        r_rays, r_name = nearest(group, 1024)
        for solver, names in sorted(chomp_by_solver.items()):
            c_name = best_chomp(names)
            k1, n1 = pooled(rmp.of(r_name))
            k2, n2 = pooled(chomp.of(c_name))
            if n1 == 0 or n2 == 0:
                continue
            d, lo, hi, how = difference(rmp, r_name, chomp, c_name)
            rows.append(("C1", "RMP succeeds about as often as a well-tuned CHOMP",
                         f"{r_name} {PRESET_LABEL.get(preset, preset)} vs best cap {c_name} ({solver} solve)",
                         "similar", f"{pct(k1 / n1)} vs {pct(k2 / n2)}: difference {100 * d:+.2f} points",
                         f"[{100 * lo:+.2f}, {100 * hi:+.2f}] points ({how})",
                         verdict_band(100 * lo, 100 * hi, -EQUAL_PP, EQUAL_PP)))
    if not groups or not chomp_by_solver:
        rows.append(("C1", "RMP succeeds about as often as a well-tuned CHOMP", "-", "similar", missing,
                     "-", "not judged"))
    # C2: ESDF is the worst, per ESDF preset.
    others = []
    for run in (rmp, chomp, ompl):
        if run:
            for name in run.planners:
                k, n = pooled(run.of(name))
                if n:
                    others.append((k / n, k, n, name, run))
    if esdf and others:
        for name, p in esdf.planners.items():
            k, n = pooled(esdf.of(name))
            if n == 0:
                continue
            worst = min(others, key=lambda o: (o[0], o[3]))
            d, lo, hi, how = difference(worst[4], worst[3], esdf, name)
            preset = p.get("params", {}).get("preset", name)
            rows.append(("C2", "The ESDF policy is the worst", f"{name} (preset {preset}) vs the worst other planner, {worst[3]}",
                         "worst", f"{pct(k / n)} vs {pct(worst[0])}: margin {100 * d:+.2f} points",
                         f"[{100 * lo:+.2f}, {100 * hi:+.2f}] points ({how})",
                         "holds" if lo > 0 else ("fails" if hi < 0 else "inconclusive")))
    else:
        rows.append(("C2", "The ESDF policy is the worst", "-", "worst", missing, "-", "not judged"))
    # C3: success saturates near 32² (256² within ±5 points of 32²).
    for preset, group in groups.items():
        names = dict((rays, n) for rays, n in group)
        if 1024 not in names or max(names) <= 1024:
            continue
        top = max(names)
        k1, n1 = pooled(rmp.of(names[top]))
        k2, n2 = pooled(rmp.of(names[1024]))
        if n1 == 0 or n2 == 0:
            continue
        d, lo, hi, how = difference(rmp, names[top], rmp, names[1024])
        low = names[min(names)]
        kl, nl = pooled(rmp.of(low))
        rows.append(("C3", "Success saturates at about 32² rays", f"{PRESET_LABEL.get(preset, preset)}: {names[top]} − {names[1024]}",
                     "saturates near 32²",
                     f"{pct(k1 / n1)} vs {pct(k2 / n2)} ({low}: {pct(kl / max(1, nl))}): {100 * d:+.2f} points",
                     f"[{100 * lo:+.2f}, {100 * hi:+.2f}] points ({how})",
                     verdict_band(100 * lo, 100 * hi, -SATURATION_PP, SATURATION_PP)))
    if not any(r[0] == "C3" for r in rows):
        rows.append(("C3", "Success saturates at about 32² rays", "-", "saturates near 32²", missing, "-", "not judged"))
    # C4: smoothness > 0.98 from 8² rays (median of the successful runs, each ray count).
    for preset, group in groups.items():
        cells = []
        for rays, name in group:
            if rays < 64:
                continue
            sm = [t["smoothness"] for t in rmp.of(name) if t.get("success") and t.get("smoothness") is not None]
            if sm:
                cells.append((boot_median(sm, rng), name, len(sm)))
        if not cells:
            continue
        worst = min(cells, key=lambda c: c[0][1])
        (m, lo, hi), name, n = worst
        ok = all(c[0][1] > 0.98 for c in cells)
        bad = any(c[0][2] < 0.98 for c in cells)
        rows.append(("C4", "Smoothness > 0.98 from 8² rays on", f"{PRESET_LABEL.get(preset, preset)}, lowest median over the {len(cells)} ray counts ≥ 8²: {name} (n={n})",
                     "> 0.98", f"median {m:.4f}", f"[{lo:.4f}, {hi:.4f}] (bootstrap)",
                     "inconclusive (n < %d)" % MIN_N_VERDICT if min(c[2] for c in cells) < MIN_N_VERDICT
                     else "holds" if ok else ("fails" if bad else "inconclusive")))
    if not any(r[0] == "C4" for r in rows):
        rows.append(("C4", "Smoothness > 0.98 from 8² rays on", "-", "> 0.98", missing, "-", "not judged"))
    # C5: RMP much faster than CHOMP: per-trial latency ratio of the successful runs.
    for preset, group in groups.items():
        if preset != "paper" and len(groups) > 1:
            continue  # timing does not depend on the metric form; judged once
        r_rays, r_name = nearest(group, 1024)
        rt = [t for t in rmp.of(r_name) if t.get("success")]
        f_r = latency_field(rt)
        for solver, names in sorted(chomp_by_solver.items()):
            c_name = best_chomp(names)
            ct = [t for t in chomp.of(c_name) if t.get("success")]
            f_c = latency_field(ct)
            # Batch shares of GPU trials are no latency (plot_results.trial_latency leaves them out).
            a = [v for v in map(plot_results.trial_latency, rt) if v is not None]
            b = [v for v in map(plot_results.trial_latency, ct) if v is not None]
            if rt and ct and (not a or not b):
                rows.append(("C5", "RMP plans much faster than CHOMP", f"{r_name} vs {c_name} ({solver} solve)",
                             "much faster", "no per-trial latency in these records (GPU batch shares only; "
                             "see the throughput figure)", "-", "not judged"))
                continue
            if not a or not b:
                continue
            q, lo, hi = boot_ratio(b, a, rng)  # CHOMP / RMP: how many times faster RMP is
            dev = rmp.summary.get("build", {}).get("device", "cpu")
            rows.append(("C5", "RMP plans much faster than CHOMP",
                         f"{r_name} ({dev}, field {f_r}) vs {c_name} ({solver} solve, field {f_c}), successful runs",
                         "much faster (we ask ≥ 10×)",
                         f"medians {np.median(a) * 1e3:.3g} ms vs {np.median(b) * 1e3:.3g} ms: "
                         + (f"RMP {q:.3g}× faster" if q >= 1 else f"RMP {1 / q:.3g}× slower"),
                         f"CHOMP/RMP latency ratio [{lo:#.4g}, {hi:#.4g}] (bootstrap)",
                         "inconclusive (n < %d)" % MIN_N_VERDICT if min(len(a), len(b)) < MIN_N_VERDICT
                         else "holds" if lo >= FASTER else ("fails" if hi < FASTER else "inconclusive")))
    if not any(r[0] == "C5" for r in rows):
        rows.append(("C5", "RMP plans much faster than CHOMP", "-", "much faster", missing, "-", "not judged"))
    return rows


def host_load(runs):
    """The header's note on the host of the timed runs: each run's load average (summary.json
    build.load_average, the 1/5/15-minute values at the end of the run, os.getloadavg's) and
    hardware threads (build.hardware_threads), or that the summary does not record them."""
    parts, unknown = [], []
    for run in runs:
        if not run.summary or run.role == "renders":
            continue
        b = run.summary.get("build", {})
        la, hw = b.get("load_average"), b.get("hardware_threads")
        if isinstance(la, list) and la:
            parts.append(f"`{run.name}` load average {' / '.join(f'{v:.2f}' for v in la)} (1/5/15 min, at the "
                         f"end of the run) on {hw if hw else 'unknown'} hardware threads, {b.get('threads', '?')} used")
        else:
            unknown.append(run.name)
    if unknown:
        parts.append(("`" + "`, `".join(unknown) + "`: load average and cores unknown (the run's summary.json "
                      "does not record them; an older build)"))
    return ("Host load (planning time is wall clock: a loaded host inflates every latency and can move C5's "
            "verdict): " + "; ".join(parts) + ".") if parts else ""


def plot_eval_rate(root, path):
    fig, ax = plt.subplots(figsize=(7.5, 4.6))
    drawn = 0
    for dev in ("cpu", "gpu"):
        b = read_json(os.path.join(root, f"bench-{dev}.json"))
        if not b:
            continue
        part = b.get(dev) or {}
        name = part.get("device") if isinstance(part.get("device"), str) else ("1 core" if dev == "cpu" else None)
        rows = part.get("single_query") or []  # latency of one query; batch throughput is not a rate here
        for key in sorted({(r.get("voxel_m"), r.get("mode", "")) for r in rows}):
            pts = sorted((r["rays"], r["rate_hz"]) for r in rows
                         if (r.get("voxel_m"), r.get("mode", "")) == key and "rate_hz" in r)
            if not pts:
                continue
            x, y = zip(*pts)
            mode = f", {key[1]}" if key[1] else ""
            ax.plot(x, y, "-" if dev == "gpu" else "--", marker="o", ms=4,
                    label=f"{dev.upper()}{' ' + name if name else ''}{mode}, {key[0]} m voxels")
            drawn += 1
    ax.axhline(20, color="red", lw=1.2)
    ax.text(0.99, 20, "20 Hz (LiDAR scan rate)", color="red", ha="right", va="bottom", fontsize=8,
            transform=ax.get_yaxis_transform())
    ax.set_xscale("log", base=2)
    ticks = [4 ** k for k in range(2, 10)]  # 4², 8², ... 256², 512²
    ax.set_xticks(ticks)
    ax.set_xticklabels([f"{int(math.sqrt(t))}²" for t in ticks])
    ax.xaxis.set_minor_locator(matplotlib.ticker.NullLocator())
    ax.set_yscale("log")
    ax.set_xlabel("rays per evaluation (N² Halton directions)")
    ax.set_ylabel("evaluations per second [Hz]")
    ax.grid(alpha=0.3, which="both")
    ax.set_title("Policy evaluation rate vs rays (median; one query = trace, reduce, read back)", fontsize=9)
    fig.tight_layout()
    if drawn:  # outside the axes, after the layout (savefig's tight box takes it in)
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0)
    else:
        ax.text(0.5, 0.5, "no benchmark results", ha="center", va="center", transform=ax.transAxes)
    tmp = path + ".tmp.png"
    fig.savefig(tmp, dpi=110, bbox_inches="tight")
    plt.close(fig)
    os.replace(tmp, path)
    return drawn > 0


def eval_table(root):
    lines = []
    for dev in ("cpu", "gpu"):
        b = read_json(os.path.join(root, f"bench-{dev}.json"))
        if not b:
            continue
        for r in (b.get(dev) or {}).get("single_query", []):
            lines.append(f"| {dev}{' ' + r['mode'] if r.get('mode') else ''} | {r.get('voxel_m')} | {r.get('rays')} | {r.get('rate_hz', 0):.4g} | "
                         f"{'yes' if r.get('rate_hz', 0) >= 20 else 'no'} |")
    if not lines:
        return ["(no benchmark results)"]
    return ["| device | voxel [m] | rays | single-query rate [Hz] | ≥ 20 Hz |", "|---|---:|---:|---:|---|"] + lines


def fmt_value(v):
    if isinstance(v, bool) or v is None:  # as experiment files and `rmpbench planners` write them
        return json.dumps(v)
    if isinstance(v, float):
        return f"{v:.6g}"
    if isinstance(v, (dict, list)):
        return json.dumps(v, separators=(",", ":"))
    return str(v)


def param_table(runs):
    """Per planner type: the values every planner of that type shares, then what differs."""
    out = []
    first = next((r for r in runs if r.summary), None)
    if first:
        out.append(f"Map: {fmt_value(first.summary.get('map'))}. Simulation: {fmt_value(first.summary.get('sim'))}.")
        out.append("")
    by_type = {}
    for run in runs:
        if not run.summary or run.role == "renders":
            continue
        for name, p in run.planners.items():
            by_type.setdefault(p.get("type"), []).append((name, p.get("params", {})))
    for typ, planners in by_type.items():
        keys = sorted({k for _, prm in planners for k in prm})
        common = [k for k in keys if all(k in prm and prm[k] == planners[0][1].get(k) for _, prm in planners)]
        varying = [k for k in keys if k not in common]
        out.append(f"**{typ}**: " + ", ".join(f"{k} = {fmt_value(planners[0][1][k])}" for k in common) + ".")
        out.append("")
        if varying:
            out.append("| planner | " + " | ".join(varying) + " |")
            out.append("|---|" + "---|" * len(varying))
            for name, prm in planners:
                out.append(f"| {name} | " + " | ".join(fmt_value(prm.get(k, "–")) for k in varying) + " |")
            out.append("")
    return out


def combined_figures(runs, figdir):
    """success_rate.png, smoothness_vs_time.png (and throughput.png) of every planner of every
    run (renders excepted) in DIR/figures/all."""
    cells, order, trials, planners = [], [], [], []
    for run in runs:
        if not run.summary or run.role == "renders":
            continue
        cells += run.summary.get("cells", [])
        planners += run.summary.get("planners", [])  # their types: one hue family per type
        order += [p for p in run.summary.get("planner_order", list(run.planners)) if p not in order]
        trials += run.trials
    if not cells:
        return []
    summary = {"cells": cells, "planner_order": order, "planners": planners}
    out = os.path.join(figdir, "all")
    os.makedirs(out, exist_ok=True)
    styles = plot_results.style(order, summary)
    made = []
    plot_results.plot_success(summary, order, styles, os.path.join(out, "success_rate.png"))
    made.append(("figures/all/success_rate.png", "success rate vs obstacles, every planner (Wilson 95 % bars)"))
    plot_results.plot_smoothness(summary, trials, order, styles, os.path.join(out, "smoothness_vs_time.png"))
    made.append(("figures/all/smoothness_vs_time.png", "smoothness vs per-trial latency, every planner"))
    if plot_results.smoothness_zoom_wanted(summary, trials, order):  # RRTConnect stretches the axis
        plot_results.plot_smoothness(summary, trials, order, styles, os.path.join(out, "smoothness_vs_time_zoom.png"),
                                     ylim=plot_results.SMOOTH_ZOOM)
        made.append(("figures/all/smoothness_vs_time_zoom.png",
                     "the same, y axis zoomed to 0.95-1.0 (the range of the > 0.98 smoothness claim; "
                     "planners whose median lies below are named in the title)"))
    if plot_results.plot_throughput(summary, trials, order, styles, os.path.join(out, "throughput.png")):
        made.append(("figures/all/throughput.png", "batch throughput of the planners run as device batches"))
    return made


def success_table(runs):
    lines = []
    counts = sorted({t.get("obstacles") for r in runs for t in r.trials if r.role != "renders"})
    lines.append("| planner | " + " | ".join(str(c) for c in counts) + " obstacles |")
    lines.append("|---|" + "---:|" * len(counts))
    for run in runs:
        if run.role == "renders" or not run.summary:
            continue
        for name in run.summary.get("planner_order", list(run.planners)):
            cells = []
            for c in counts:
                ts = [t for t in run.of(name, positive_only=False) if t.get("obstacles") == c]
                k, n = pooled(ts)
                cells.append(f"{round(100 * k / n)} % (n={n})" if n else "–")
            lines.append(f"| {name} | " + " | ".join(cells) + " |")
    return lines


def png_ok(path):
    return os.path.isfile(path) and os.path.getsize(path) > 1000


# ---- LiDAR (docs/reproduce.md, "LiDAR stage"; docs/method.md §7) --------------------------------
LIDAR_SCENARIOS = ["moving-obstacle", "garage", "crossing", "office"]
OS1_BEAMS, OS0_BEAMS = 64 * 512, 128 * 2048
LIDAR_NOT_RUN = ("not run (this reproduction has no LiDAR stage output; "
                 "`rmpbench reproduce -o DIR --lidar-only` with the same settings adds it)")


def lidar_bench(root):
    """[(device kind, device name, rows)] of DIR/lidar-bench-{cpu,gpu}.json that exist."""
    out = []
    for dev in ("cpu", "gpu"):
        b = read_json(os.path.join(root, f"lidar-bench-{dev}.json"))
        if not b or not isinstance(b.get(dev), dict):
            continue
        part = b[dev]
        out.append((dev, part.get("device", dev), part.get("single_query", [])))
    return out


def plot_lidar_rate(root, path):
    """Single-query rate vs beams per device and mode, with the sensors' scan rates."""
    benches = lidar_bench(root)
    fig, ax = plt.subplots(figsize=(7.5, 4.6))
    drawn = 0
    for dev, name, rows in benches:
        modes = []
        for r in rows:
            if r.get("mode") not in modes:
                modes.append(r.get("mode"))
        for mode in modes:
            pts = sorted((r["beams"], r["rate_hz"]) for r in rows if r.get("mode") == mode and "rate_hz" in r)
            if not pts:
                continue
            x, y = zip(*pts)
            ls = "-" if dev == "gpu" else "--"
            ax.plot(x, y, ls if len(pts) > 1 else "none", marker="o" if len(pts) > 1 else "s", ms=5,
                    label=f"{dev.upper()} {name}: {mode}")
            drawn += 1
    # The scan-rate lines are labelled at their left end, the sensors' beam counts above the axes
    # (a top axis with a tick each): no label meets another or the data.
    for hz, lab in ((20, "20 Hz: OS-1 64 scan rate"), (10, "10 Hz: OS-0 128 scan rate")):
        ax.axhline(hz, color="red", lw=1.0, ls="-" if hz == 20 else ":")
        ax.text(0.01, hz, lab, color="red", ha="left", va="bottom" if hz == 20 else "top",
                fontsize=7, transform=ax.get_yaxis_transform())
    for beams in (OS1_BEAMS, OS0_BEAMS):
        ax.axvline(beams, color="0.5", lw=0.8, ls=":")
    ax.set_xscale("log", base=2)
    top = ax.secondary_xaxis("top")
    top.set_xticks([OS1_BEAMS, OS0_BEAMS],
                   [f"OS-1 64\n({OS1_BEAMS:,} beams)", f"OS-0 128\n({OS0_BEAMS:,} beams)"], fontsize=7,
                   color="0.3")
    top.xaxis.set_minor_locator(matplotlib.ticker.NullLocator())
    ax.xaxis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda v, _: f"{int(round(v)):,}"))
    ax.set_yscale("log")
    # Room below the 10 Hz line for its label (once it touched the bottom of the axes): the
    # axis reaches a factor 3 below it at least.
    lo, hi = ax.get_ylim()
    ax.set_ylim(min(lo, 10 / 3), hi)
    ax.set_xlabel("beams (one obstacle RMP per returned beam)")
    ax.set_ylabel("evaluations per second [Hz]")
    ax.grid(alpha=0.3, which="both")
    ax.set_title("LiDAR beam policy: single-query evaluation rate vs beams (median)", fontsize=9, pad=24)
    fig.tight_layout()
    if drawn:
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0)
    else:
        ax.text(0.5, 0.5, "no LiDAR benchmark results (not run)", ha="center", va="center",
                transform=ax.transAxes)
    tmp = path + ".tmp.png"
    fig.savefig(tmp, dpi=110, bbox_inches="tight")
    plt.close(fig)
    os.replace(tmp, path)
    return drawn > 0


def lidar_rate_table(root):
    benches = lidar_bench(root)
    if not benches:
        return ["LiDAR rate benchmark: not run."]
    L = ["| device | mode | beams | single-query rate [Hz] | beam policies/s | ≥ sensor rate |",
         "|---|---|---:|---:|---:|---|"]
    for dev, name, rows in benches:
        for r in rows:
            need = 20 if r["beams"] <= OS1_BEAMS else 10
            L.append(f"| {dev} {name} | {r.get('mode')} | {r['beams']} | {r['rate_hz']:.4g} | "
                     f"{r.get('beam_policies_per_s', 0):.3g} | {'yes' if r['rate_hz'] >= need else 'no'} ({need} Hz) |")
    return L


def lidar_trials(root, meta):
    """(scenario, variant, sensor, set, [trial JSON or None per seed]) in the protocol's order."""
    lid = meta.get("lidar")
    if not lid:
        return None
    groups = {}
    order = []
    for t in lid.get("trials", []):
        key = (t["scenario"], t["variant"])
        if key not in groups:
            groups[key] = {"sensor": t.get("sensor"), "set": t.get("set", []) + t.get("args", []), "runs": []}
            order.append(key)
        groups[key]["runs"].append(read_json(os.path.join(root, t["file"])))
    by_scen = sorted(order, key=lambda k: (LIDAR_SCENARIOS.index(k[0]) if k[0] in LIDAR_SCENARIOS else 99))
    return [(k[0], k[1], groups[k]["sensor"], groups[k]["set"], groups[k]["runs"]) for k in by_scen]


def lidar_table(root, meta):
    rows = lidar_trials(root, meta)
    head = ["| scenario | task | sensor variant | runs | success | outcomes | min clearance [m] | "
            "flight [s] | pushed aside (hold) [m] | policy eval median / p90 [µs] |",
            "|---|---|---|---:|---|---|---:|---:|---:|---|"]
    if rows is None:
        return head + [f"| {s} | {'hold' if s == 'moving-obstacle' else 'reach'} | – | 0 | – | not run (see above) | – | – | – | – |"
                       for s in LIDAR_SCENARIOS]
    out = []
    for scen, variant, sensor, sets, runs in rows:
        done = [r for r in runs if r]
        task = "hold" if scen == "moving-obstacle" else "reach"
        label = variant + (f" ({' '.join(sets)})" if sets else "")
        if not done:
            out.append(f"| {scen} | {task} | {label} | 0/{len(runs)} | – | not run | – | – | – | – |")
            continue
        task = done[0].get("task", task)
        k = sum(1 for r in done if r.get("success", r.get("reached_goal")))
        n = len(done)
        lo, hi = wilson(k, n)
        outcomes = {}
        for r in done:
            outcomes[r.get("outcome", "?")] = outcomes.get(r.get("outcome", "?"), 0) + 1
        oc = ", ".join(f"{o} ×{c}" for o, c in sorted(outcomes.items()))
        clear = min(r.get("min_clearance_m", float("nan")) for r in done)
        dur = float(np.median([r.get("duration_s", 0) for r in done]))
        disp = (f"{max(r.get('max_displacement_m', 0) for r in done):.2f}" if task == "hold" else "–")
        med = float(np.median([r["policy_eval_s"]["median"] for r in done if r.get("policy_eval_s")])) * 1e6
        p90 = float(np.median([r["policy_eval_s"]["p90"] for r in done if r.get("policy_eval_s")])) * 1e6
        out.append(f"| {scen} | {task} | {label} | {n}{'' if n == len(runs) else f'/{len(runs)}'} | "
                   f"{k}/{n} [{100 * lo:.0f}, {100 * hi:.0f}] % | {oc} | {clear:.3f} | {dur:.1f} | {disp} | "
                   f"{med:.0f} / {p90:.0f} |")
    present = {r[0] for r in rows}
    for s in LIDAR_SCENARIOS:
        if s not in present:
            out.append(f"| {s} | – | – | 0 | – | not run (not in this protocol) | – | – | – | – |")
    return head + out


def lidar_figures(root, meta):
    """[(rel png, caption)] of the scan figures that exist."""
    figs = []
    for f in (meta.get("lidar") or {}).get("figures", []):
        if not png_ok(os.path.join(root, f["png"])):
            continue
        j = read_json(os.path.join(root, f["json"])) or {}
        norm = lambda v: math.sqrt(sum(c * c for c in v)) if v else float("nan")  # noqa: E731
        cap = (f"LiDAR scan figure ({j.get('scenario', f['name'])}, {j.get('sensor', '?')}, {j.get('preset', '?')}, "
               f"t = {j.get('time_s', float('nan')):.2f} s): {j.get('weighted_beams', '?')} of {j.get('beams', '?')} beams "
               f"carry metric weight (colour bar; grey = beyond the policy radius); arrows: goal "
               f"{norm(j.get('acc_goal_mps2')):.2f}, obstacle {norm(j.get('acc_obstacle_mps2')):.2f}, combined "
               f"{norm(j.get('acc_combined_mps2')):.2f} m/s²; clearance {j.get('clearance_m', float('nan')):.2f} m")
        figs.append((f["png"], cap))
    return figs


def lidar_section(root, meta, figdir):
    L = ["", "## LiDAR: one obstacle RMP per beam, no map (paper §III-E)", ""]
    lid = meta.get("lidar")
    if lid:
        L.append(f"LiDAR stage: build `{lid.get('version')}` on host `{lid.get('host')}`, finished "
                 f"{lid.get('finished')}, {lid.get('wall_s', 0):.0f} s; preset `{lid.get('preset')}`; "
                 "each trial is `rmpbench lidar --scenario S --sensor … --seed N --json` "
                 "(`lidar/<scenario>__<variant>__s<seed>.json`); docs/method.md §7.5.")
    else:
        L.append("LiDAR stage: " + LIDAR_NOT_RUN + ".")
    L += ["", "### Closed loop per scenario", ""] + lidar_table(root, meta)
    L += ["", "Success: *reach* tasks = at the goal (within the simulation's goal tolerance) without a "
          "collision; the *hold* task (moving-obstacle: hold a point while a 0.7 m sphere is pulled past "
          "it) = no collision for the whole 30 s and back within 0.1 m of the held point at the end "
          "(outcome `held`). Interval: Wilson 95 %. Seeds vary the sensor noise only: an exact sensor "
          "is deterministic (one run)."]
    office = [r for r in (lidar_trials(root, meta) or []) if r[0] == "office" and any(r[4])]
    if office:
        def desc(runs):
            done = [x for x in runs if x]
            return ", ".join(sorted({f"{x.get('outcome', '?')} after {x.get('duration_s', 0):.1f} s, "
                                     f"{x.get('final_goal_distance_m', float('nan')):.3f} m from the goal"
                                     for x in done}))
        L += ["", "**Office (a finding, docs/method.md §7.5).** " + "; ".join(
            f"{v}: {desc(runs)}" for _, v, _, _, runs in office) +
            ". Not a perception gap: the OS-1 64's ±16.6° leave a blind cone below the robot (it flies "
            "0.45 m above the edge of the meeting table, whose top it stops seeing within 1.5 m; no "
            "collision), but that is not what stops it. It stops twice: (i) past the doorway it slides "
            "slowly along the plant stand that stands on the straight line to the goal (scan figure "
            "`office-stall`: the stand's beams nearly cancel the attractor) and gains less than 5 cm on the "
            "goal in 5 s, the stuck test of `rmpbench lidar`; given 30 s (`os1-64-patient`) it gets round; "
            "(ii) it then settles a few centimetres off the goal, outside the 5 cm tolerance: the stand is "
            "1.14 m from the goal, inside the 1.3 m policy radius, so the equilibrium of its repulsion and "
            "the attractor is not the goal. We keep the scenario as built (moving the stand lets one sensor "
            "through and stops another in a new local minimum)."]
    plot_lidar_rate(root, os.path.join(figdir, "lidar_rate.png"))
    L += ["", "### Evaluation rate vs beams", ""]
    if lidar_bench(root):
        cap = "LiDAR beam-policy evaluation rate vs beams per device, with the sensors' scan rates"
        L += [f"**{cap}**", "", f"![{cap}](figures/lidar_rate.png)", ""]
    L += lidar_rate_table(root)
    L += ["", "CPU rows: one core, `simd` = the planner's accumulator (accumulatePairsSimd), `scalar` = the "
          "reference accumulator; GPU rows: pairs uploaded from pageable host memory, the range image from "
          "pinned memory, or the scan simulated and evaluated on the device (docs/method.md §7.4, §7.6)."]
    L += ["", "### Scan figures", ""]
    figs = lidar_figures(root, meta)
    if not figs:
        L.append("Scan figures: not run.")
    for rel, cap in figs:
        L += [f"**{cap}**", "", f"![{cap}]({rel})", ""]
    return L


def main(argv):
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    root = argv[1]
    try:
        meta = read_json(os.path.join(root, "reproduce.json"))
        if meta is None:
            raise UsageError(f"{root}/reproduce.json not found (run `rmpbench reproduce -o {root}` first)")
        runs = [Run(root, rec) for rec in meta.get("experiments", [])]
        rng = np.random.default_rng(1)
        rows = claims(runs, rng)
        figdir = os.path.join(root, "figures")
        os.makedirs(figdir, exist_ok=True)
        plot_eval_rate(root, os.path.join(figdir, "eval_rate.png"))
        density = read_json(os.path.join(root, "density.json"))
        devices = sorted({r.summary.get("build", {}).get("device", "cpu") for r in runs if r.summary})
        gpus = sorted({r.summary["build"]["gpu"].get("name", "?") for r in runs
                       if r.summary and "gpu" in r.summary.get("build", {})})
        mode = meta.get("mode", {})
        L = ["# Reproduction report: raycasting RMPs vs ESDF, CHOMP and RRTConnect", ""]
        L.append(f"Command: `{meta.get('command')}` · build `{meta.get('version')}` · host `{meta.get('host')}` "
                 f"({meta.get('threads')} threads) · trials on: {', '.join(devices) or '–'}"
                 f"{' (' + ', '.join(gpus) + ')' if gpus else ''} · started {meta.get('started')}, finished "
                 f"{meta.get('finished')} · wall {meta.get('wall_s', 0):.0f} s (the last invocation).")
        load = host_load(runs)
        if load:
            L += ["", load]
        L.append("")
        L.append("Runs: " + "; ".join(
            f"`{rec['name']}` " + (f"{rec.get('trials', '?')} trials on {rec.get('device', '?')}"
                                   f"{' in %.0f s' % rec['wall_s'] if 'wall_s' in rec else ''}"
                                   f"{' over %d invocations' % rec['invocations'] if rec.get('invocations', 1) > 1 else ''}"
                                   if not rec.get("skipped") else "not run")
            for rec in meta.get("experiments", [])) + " (`runs/<name>/`: trials.jsonl, summary.json, experiment.json).")
        seeds = seeds_per_density(runs)
        if mode.get("quick") or mode.get("tiny") or (seeds is not None and seeds < PROTOCOL_SEEDS):
            L.append("")
            what = "a `--quick` run" if mode.get("quick") or mode.get("tiny") else "a quick run"
            L.append(f"**This is {what}**: {seeds if seeds is not None else 'no'} seed{'' if seeds == 1 else 's'} "
                     f"per obstacle count (the protocol has {PROTOCOL_SEEDS}"
                     f"{'; fewer densities and planners' if mode.get('quick') or mode.get('tiny') else ''}): "
                     "the intervals are wide and most verdicts are expected to be *inconclusive*; a verdict "
                     "here is no result of the paper's protocol. The shape of the report is that of the full run.")
        L += ["", "How to read it: docs/reproduce.md. Statistics: proportions with Wilson 95 % intervals; "
              "differences of proportions with Newcombe's hybrid score interval, in its paired form (Newcombe "
              "1998, method 10 for paired data) where the two planners flew the same worlds (each interval says "
              "which form, and for the paired one the discordant worlds: only the first planner succeeded vs "
              "only the second), else for independent samples; medians and ratios of medians "
              f"with a percentile bootstrap ({BOOT} resamples, fixed seed). Success is pooled over all obstacle "
              "counts > 0. Verdict *holds* when the whole interval lies inside the claim's band, *fails* when it "
              "lies wholly outside, else *inconclusive* (always when a median rests on fewer than "
              f"{MIN_N_VERDICT} runs). Bands (our choice): \"about as often\" = within "
              f"±{EQUAL_PP:g} points; \"saturates\" = 256² within ±{SATURATION_PP:g} points of 32²; "
              f"\"much faster\" = ≥ {FASTER:g}× lower median latency; \"worst\" = below the worst other planner.",
              "", "## Claims", "",
              "| # | claim of the paper | what we compare | paper | ours | 95 % interval | verdict |",
              "|---|---|---|---|---|---|---|"]
        for r in rows:
            L.append("| " + " | ".join(r) + " |")
        noted = [(r.name, n) for r in runs for n in r.notes]
        if noted:
            L += ["", "Planners this build did not take as written (the lead of each note says what ran instead):"]
            L += [f"- `{name}`: {n}" for name, n in noted]
        skipped = [r for r in runs if r.skipped]
        if skipped:
            L += ["", "Experiments not run (this build rejected them; the claims that need them say \"not judged\"):"]
            L += [f"- `{r.name}`: {r.skipped}" for r in skipped]
        L += ["", "## Success rate per obstacle count", ""] + success_table(runs)
        L += ["", "## Figures", ""]
        figs = combined_figures(runs, figdir)
        for run in runs:
            if run.role == "renders" or not run.summary:
                continue
            for f, cap in (("success_rate.png", "success rate vs obstacles (Wilson 95 % bars)"),
                           ("smoothness_vs_time.png", "smoothness vs per-trial latency"),
                           ("smoothness_vs_time_zoom.png", "the same, y axis zoomed to 0.95-1.0"),
                           ("throughput.png", "batch throughput")):
                p = os.path.join(figdir, run.name, f)
                if png_ok(p) and len([r for r in runs if r.summary and r.role != "renders"]) > 1:
                    figs.append((f"figures/{run.name}/{f}", f"{run.name}: {cap}"))
        for f, cap in (("eval_rate.png", "evaluation rate vs rays per device, 20 Hz LiDAR line"),
                       ("halton.png", "Halton ray directions")):
            if png_ok(os.path.join(figdir, f)):
                figs.append((f"figures/{f}", cap))
        for f in sorted(os.listdir(figdir)):
            if f.startswith("render_") and f.endswith(".png") and png_ok(os.path.join(figdir, f)):
                figs.append((f"figures/{f}", f"render of world {f[7:-4]}: stored paths of every planner "
                             "(start green, goal gold; legend in the image)"))
        for rel, cap in figs:
            L += [f"**{cap}**", "", f"![{cap}]({rel})", ""]
        L += ["Smoothness (paper's definition, docs/method.md §5.4): the mean over consecutive path segments "
              "a, b of 1 − angle(a, b)/π; 1 is a straight line, 0.5 a right angle at every vertex.", ""]
        L += ["## Evaluation rate", ""] + eval_table(root)
        L += lidar_section(root, meta, figdir)
        L += ["", "## Density", ""]
        if density and density.get("rows"):
            L.append(f"Occupied voxels ({density.get('voxel_size_m')} m voxels; mean of the first worlds of each count): "
                     + "; ".join(f"{r['obstacles']} obstacles {100 * r['occupied_fraction_interior']:.1f} % of the interior"
                                 for r in density["rows"]) + ".")
            L.append("The paper describes its densest (200-obstacle) worlds as about 45 % occupied; where ours are "
                     "denser, our success rates at a given obstacle count are for harder worlds (docs/method.md §2.6).")
        else:
            L.append("(no density measurement)")
        L += ["", "## Parameters (resolved values, from each run's summary.json)", ""] + param_table(runs)
        text = "\n".join(L) + "\n"
        out = os.path.join(root, "REPORT.md")
        with open(out + ".tmp", "w") as f:
            f.write(text)
        os.replace(out + ".tmp", out)
        print(f"wrote {out}")
    except UsageError as e:
        print(f"report_paper.py: error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
