#!/usr/bin/python3
"""Test of scripts/plot_results.py: 12 planners on a synthetic run, GPU batch trials without a
per-trial latency; the figures exist and are not blank, the table says "median", and a bad --out
is one line with exit 2 (not a traceback); throughput.png shows the batched planners only
and is not written for a run without batches; trials.jsonl.gz is read like trials.jsonl; and the figure checks of
FIGURE_CHECKS (each says what it checks); smoothness_vs_time_zoom.png only where a rough planner
stretches the smoothness axis (smoothness_zoom). Usage: check_plots.py PLOT_RESULTS_PY"""
import json
import os
import random
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_common import finish  # noqa: E402
from png_check import png_problem  # noqa: E402


def wilson(k, n):
    import math
    z = 1.959964
    p = k / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return [max(0, c - h), min(1, c + h)]


def make_run(d, gpu=True):
    """gpu=False: every planner on the CPU workers (no batch stats, "batched_trials": 0)."""
    rng = random.Random(3)
    planners = [f"rmp-{n}" for n in (4, 8, 16, 32, 64, 128, 256)] + ["esdf", "chomp-10", "chomp-100",
                                                                       "chomp-1000", "rrtconnect"]
    trials, cells = [], []
    for p in planners:
        for obst in (25, 50, 100, 200):
            n = 12 if p != "chomp-10" else 5  # a point with n < 10: no percentile bars
            k = 0
            for s in range(n):
                ok = rng.random() < (0.2 if p == "esdf" else 0.8)
                k += ok
                t = {"planner": p, "world": f"o{obst}-s{s}", "obstacles": obst, "seed": s,
                     "success": ok, "outcome": "success" if ok else "collision",
                     "smoothness": 0.95 + 0.05 * rng.random(), "planning_time_s": 10 ** rng.uniform(-4, -1)}
                batched = gpu and p.startswith("rmp-") and p != "rmp-4"
                if batched:  # GPU batch shares, no latency
                    t["stats"] = {"gpu_batch_time_s": 0.25, "gpu_batch_trials": 400,
                                  "planning_time_attribution": "gpu batch time / trials in batch"}
                trials.append(t)
            cells.append({"planner": p, "obstacles": obst, "trials": n, "success_rate": k / n,
                          "ci95": wilson(k, n), "outcomes": {"success": k},
                          "smoothness": {"n": k, "median": 0.97, "p10": 0.95, "p90": 0.99},
                          "planning_time_s": {"median": 0.01, "p10": 0.001, "p90": 0.1},
                          # as the runner writes them: a throughput for every cell (on the CPU,
                          # one worker's trials per second), batched_trials says if it is a batch's
                          "batched_trials": n if batched else 0,
                          "throughput_trials_per_s": 1600.0 if batched else 100.0})
    with open(os.path.join(d, "summary.json"), "w") as f:
        json.dump({"cells": cells, "planner_order": planners}, f)
    with open(os.path.join(d, "trials.jsonl"), "w") as f:
        for t in trials:
            f.write(json.dumps(t) + "\n")


def load_module(script):
    import importlib.util
    spec = importlib.util.spec_from_file_location("plot_results_fig", script)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def captured(script, fn, *args):
    """Run mod.<fn>(*args) with save() replaced: the figures it would have written."""
    mod = load_module(script)
    figs = []
    mod.save = lambda fig, path: figs.append(fig)
    args = list(args)
    if "STYLE" in args:  # styles: the script's own for this summary (planner types, sweep points)
        summary, planners = args[0], args[args.index("STYLE") - 1]
        try:
            args[args.index("STYLE")] = mod.style(planners, summary)
        except TypeError:
            args[args.index("STYLE")] = mod.style(planners)
    getattr(mod, fn)(*args)
    for f in figs:
        f.canvas.draw()
    return mod, figs


def cell(planner, obst, k, n, point=None):
    c = {"planner": planner, "obstacles": obst, "trials": n, "successes": k, "success_rate": k / n,
         "ci95": wilson(k, n), "outcomes": {"success": k},
         "smoothness": {"n": k, "median": 0.97, "p10": 0.95, "p90": 0.99},
         "planning_time_s": {"median": 0.01, "p10": 0.001, "p90": 0.1}}
    if point:
        c["point"] = point
    return c


def sweep_summary():
    """A sweep: 3 x 2 points of rmp-ray, 2 of esdf, one obstacle count."""
    cells = []
    for vs in (0.2, 0.4):
        for eta in (44, 88, 176):
            cells.append(cell("rmp-ray", 50, 2, 3, {"map.voxel_size": vs, "rmp-ray.eta_rep": eta}))
        cells.append(cell("esdf", 50, 3, 3, {"map.voxel_size": vs}))
    return {"cells": cells, "planner_order": ["rmp-ray", "esdf"], "complete": True,
            "planners": [{"name": "rmp-ray", "type": "rmp-ray"}, {"name": "esdf", "type": "esdf"}]}


def titles(fig):
    """The figure's title and its axes' titles, one string."""
    return "\n".join(([fig._suptitle.get_text()] if fig._suptitle else []) + [a.get_title() for a in fig.axes])


def check_sweep_points(script, failures):
    """A sweep's table has a point column and its rows differ; success_rate.png one legend
    entry per planner and sweep point."""
    summary = sweep_summary()
    with tempfile.TemporaryDirectory() as d:
        load_module(script).write_table(summary, ["rmp-ray", "esdf"], os.path.join(d, "t.md"))
        rows = [ln for ln in open(os.path.join(d, "t.md")).read().splitlines() if ln.startswith("| rmp-ray")]
        header = open(os.path.join(d, "t.md")).read().splitlines()[0]
    if "| point |" not in header:
        failures.append(f"sweep table: no point column: {header}")
    if len(set(rows)) != 6 or not any("rmp-ray.eta_rep=176" in r and "map.voxel_size=0.4" in r for r in rows):
        failures.append(f"sweep table: rows not told apart by their point: {rows}")
    _, figs = captured(script, "plot_success", summary, ["rmp-ray", "esdf"], "STYLE", "x.png")
    ax = figs[0].axes[0]
    leg = [t.get_text() for lg in figs[0].legends + ([ax.get_legend()] if ax.get_legend() else [])
           for t in lg.get_texts()]
    if len(set(leg)) != 8 or "rmp-ray[map.voxel_size=0.4, eta_rep=176]" not in leg:
        failures.append(f"sweep success_rate.png: legend {leg}, expected one entry per sweep point")


def check_one_count(script, failures):
    """One obstacle count: the dodged markers stay near the tick (within a quarter of the axis)."""
    cells = [cell(p, 50, k, 12) for p, k in (("a", 3), ("b", 6), ("c", 9), ("d", 12))]
    _, figs = captured(script, "plot_success", {"cells": cells, "planner_order": list("abcd")},
                       list("abcd"), "STYLE", "x.png")
    ax = figs[0].axes[0]
    lo, hi = ax.get_xlim()
    xs = [x for ln in ax.get_lines() for x in ln.get_xdata()]
    far = max(abs(x - 50) for x in xs) / (hi - lo)
    if far > 0.25:
        failures.append(f"one obstacle count: markers up to {far:.0%} of the axis width from the tick")
    if len({round(x, 9) for x in xs}) < 4:
        failures.append("one obstacle count: the planners' markers are not dodged apart")


def check_incomplete(script, failures):
    """An incomplete run says so in the figures' titles and the table."""
    inc = dict(sweep_summary(), complete=False, interrupted=True, trials_total=120, trials_saved=24)
    _, figs = captured(script, "plot_success", inc, ["rmp-ray", "esdf"], "STYLE", "x.png")
    if "incomplete: 24 of 120 trials" not in titles(figs[0]):
        failures.append("incomplete run: success_rate.png title does not say 'incomplete: 24 of 120 trials'")
    _, figs = captured(script, "plot_smoothness", inc, None, ["rmp-ray", "esdf"], "STYLE", "x.png")
    if "incomplete: 24 of 120 trials" not in titles(figs[0]):
        failures.append("incomplete run: smoothness_vs_time.png title does not say it")
    with tempfile.TemporaryDirectory() as d:
        load_module(script).write_table(inc, ["rmp-ray", "esdf"], os.path.join(d, "t.md"))
        if "incomplete: 24 of 120 trials" not in open(os.path.join(d, "t.md")).read():
            failures.append("incomplete run: summary.md does not say 'incomplete: 24 of 120 trials'")


def check_panel_ticks(script, failures):
    """Five smoothness panels (pooled + 4 counts) in a 2 x 3 grid: each labels its x ticks."""
    cells = [cell(p, o, 5, 10) for p in ("a", "b") for o in (25, 50, 100, 200)]
    _, figs = captured(script, "plot_smoothness", {"cells": cells, "planner_order": ["a", "b"]}, None,
                       ["a", "b"], "STYLE", "x.png")
    for ax in figs[0].axes:
        if not ax.axison:
            continue
        shown = [t.get_text() for t in ax.get_xticklabels(which="both") if t.get_visible() and t.get_text()]
        if not shown:
            failures.append(f"smoothness panel '{ax.get_title()}': no x tick labels")


def check_one_density(script, failures):
    """A run of one obstacle count: one smoothness panel, titled by the count (once the pooled
    panel and the count's panel, the same points twice)."""
    cells = [cell(p, 50, 5, 10) for p in ("a", "b")]
    trials = [{"planner": p, "world": f"w{s}", "obstacles": 50, "success": True, "smoothness": 0.97,
               "planning_time_s": 0.01 * (1 + s)} for p in ("a", "b") for s in range(10)]
    for source, tr in (("summary cells", None), ("trials", trials)):
        _, figs = captured(script, "plot_smoothness", {"cells": cells, "planner_order": ["a", "b"]}, tr,
                           ["a", "b"], "STYLE", "x.png")
        shown = [a.get_title() for a in figs[0].axes if a.axison]
        if len(shown) != 1 or not shown[0].startswith("50 obstacles"):
            failures.append(f"one obstacle count ({source}): smoothness panels {shown}, expected one '50 obstacles'")


def tick_label_clashes(fig, gap_px=2):
    """Per panel: pairs of visible x tick labels (major or minor, inside the axis range) closer
    than gap_px; and the panels without any label."""
    r = fig.canvas.get_renderer()
    clashes, bare = [], []
    for ax in fig.axes:
        if not ax.axison:
            continue
        lo, hi = sorted(ax.get_xlim())
        boxes = sorted(((t.get_window_extent(r), t.get_text()) for t in ax.get_xticklabels(which="both")
                        if t.get_visible() and t.get_text().strip() and lo <= t.get_position()[0] <= hi),
                       key=lambda b: b[0].x0)
        if not boxes:
            bare.append(ax.get_title())
        for (a, ta), (b, tb) in zip(boxes, boxes[1:]):
            if a.x1 + gap_px > b.x0:
                clashes.append(f"'{ax.get_title()}': {ta} / {tb}")
    return clashes, bare


def check_latency_ticks_apart(script, failures):
    """Smoothness panels over latency ranges from 2.5x to 1000x (among them ranges where
    matplotlib's minor labels touched: 1-2.5 ms, 4.5-68 ms, 7-49 ms): no two x tick labels of a
    panel touch, and every panel has one; no y tick label is repeated (smoothness 0.95-0.99: once
    0.0005 steps at three decimals)."""
    import matplotlib.pyplot as plt
    for lo, span in ((1e-3, 2.5), (4.5e-3, 15), (7e-3, 7), (2.2e-3, 4), (1e-3, 29), (3e-5, 20),
                     (1e-4, 1000), (0.5, 3)):
        cells = []
        for p in ("a", "b"):
            for o in (25, 50):
                c = cell(p, o, 5, 10)
                c["planning_time_s"] = {"median": lo * span ** 0.5, "p10": lo, "p90": lo * span}
                cells.append(c)
        _, figs = captured(script, "plot_smoothness", {"cells": cells, "planner_order": ["a", "b"]}, None,
                           ["a", "b"], "STYLE", "x.png")
        clashes, bare = tick_label_clashes(figs[0])
        for ax in figs[0].axes:
            ys = [t.get_text() for t in ax.get_yticklabels() if t.get_visible() and t.get_text()
                  and ax.get_ylim()[0] <= t.get_position()[1] <= ax.get_ylim()[1]]
            if ax.axison and len(set(ys)) != len(ys):
                failures.append(f"latency {lo:g} s x {span:g}: repeated y tick labels {ys}")
                break
        for c in clashes[:2]:
            failures.append(f"latency {lo:g} s x {span:g}: tick labels touch in panel {c}")
        for t in bare:
            failures.append(f"latency {lo:g} s x {span:g}: panel '{t}' has no x tick label")
        plt.close("all")


def check_many_planners(script, failures):
    """18 planners of 4 types: one panel per type, legends outside every axes, the planners of a
    type share a hue (family), any two planners differ in colour, marker or line style."""
    import matplotlib.colors as mcolors
    names = ([(f"rmp-{n}", "rmp-ray") for n in (4, 8, 16, 32, 64, 128, 256, "p8", "p32", "p256")]
             + [(f"esdf-{v}", "esdf") for v in ("reference", "paper", "metres")]
             + [(f"chomp-{v}", "chomp") for v in ("d10", "d100", "b10", "b100")] + [("rrtconnect", "ompl")])
    cells = [cell(n, o, 5, 10) for n, _ in names for o in (0, 50, 100)]
    summ = {"cells": cells, "planner_order": [n for n, _ in names],
            "planners": [{"name": n, "type": t} for n, t in names]}
    mod, figs = captured(script, "plot_success", summ, summ["planner_order"], "STYLE", "x.png")
    fig = figs[0]
    axes = [a for a in fig.axes if a.axison]
    if len(axes) != 4:
        failures.append(f"18 planners of 4 types: {len(axes)} panels, expected one per type")
    r = fig.canvas.get_renderer()
    legends = list(fig.legends) + [a.get_legend() for a in axes if a.get_legend()]
    for lg in legends:
        lb = lg.get_window_extent(r)
        for a in axes:
            if lb.overlaps(a.get_window_extent(r)):
                failures.append("18 planners: a legend overlaps an axes")
    try:
        st = mod.style([n for n, _ in names], summ)
    except TypeError:
        st = mod.style([n for n, _ in names])
    hue = {n: mcolors.rgb_to_hsv(mcolors.to_rgb(st[n][0]))[0] for n, _ in names}
    for t in ("rmp-ray", "esdf", "chomp"):
        hs = [hue[n] for n, tt in names if tt == t]
        if max(hs) - min(hs) > 0.08:
            failures.append(f"planners of type {t}: hues {['%.2f' % h for h in hs]} not one family")
    keys = [(tuple(round(v, 2) for v in mcolors.to_rgb(st[n][0])),) + tuple(st[n][1:]) for n, _ in names]
    if len(set(keys)) != len(keys):
        failures.append("18 planners: two planners with the same colour, marker and line style")


def check_fixed_styles(script, failures):
    """One hue per planner type in every figure: CHOMP drawn alone and with the RMP planners gets
    the same colour (it once took the first family, blue, when alone); a planner's shade follows its
    rays / cap, so rmp-32 is the same in a run of its preset and in one with both presets; the
    variants (preset, solver) differ in line style and marker."""
    mod = load_module(script)

    def planner(name, typ, **params):
        return {"name": name, "type": typ, "params": params}

    chomp = [planner(f"chomp-{s}-{c}", "chomp", solver=s, max_iterations=c)
             for s in ("dense", "banded") for c in (10, 100, 1000)]
    coded = [planner(f"rmp-{r}", "rmp-ray", preset="paper", rays=r * r) for r in (4, 8, 32, 256)]
    printed = [planner(f"rmp-printed-{r}", "rmp-ray", preset="paper-printed", rays=r * r) for r in (8, 32, 256)]
    esdf = [planner("esdf-reference", "esdf", preset="reference")]
    names = lambda ps: [p["name"] for p in ps]  # noqa: E731
    alone = mod.style(names(chomp), {"planners": chomp})
    every = mod.style(names(coded + printed + esdf + chomp), {"planners": coded + printed + esdf + chomp})
    coded_only = mod.style(names(coded), {"planners": coded})
    for n in names(chomp):
        if alone[n][0] != every[n][0]:
            failures.append(f"fixed styles: {n} is {alone[n][0]} alone, {every[n][0]} with every planner")
    if every["rmp-32"][0] != coded_only["rmp-32"][0]:
        failures.append("fixed styles: rmp-32 changes colour when the printed planners join")
    if every["rmp-32"][0] != every["rmp-printed-32"][0] or every["rmp-32"][2] == every["rmp-printed-32"][2] \
            or every["rmp-32"][1] == every["rmp-printed-32"][1]:
        failures.append(f"fixed styles: rmp-32 {every['rmp-32']} vs rmp-printed-32 {every['rmp-printed-32']}: "
                        "want the same shade, another line style and marker")
    d, b = every["chomp-dense-1000"], every["chomp-banded-1000"]
    if d[0] != b[0] or d[1] == b[1] or d[2] == b[2]:
        failures.append(f"fixed styles: chomp-dense-1000 {d} vs chomp-banded-1000 {b}")
    hues = {t: every[n][0] for t, n in (("rmp", "rmp-256"), ("esdf", "esdf-reference"), ("chomp", "chomp-dense-1000"))}
    if len(set(hues.values())) != 3:
        failures.append(f"fixed styles: types share a colour {hues}")
    shades = [every[n][0] for n in names(coded)]
    if len(set(shades)) != len(shades):
        failures.append("fixed styles: two ray counts share a shade")


def check_summary_md_all_trials(script, failures):
    """summary.md's planning time says it is over all trials, and gives the successful trials'
    median (what the smoothness figure plots) beside it."""
    mod = load_module(script)
    with tempfile.TemporaryDirectory() as d:
        s = sweep_summary()
        for c in s["cells"]:
            c["planning_time_s"] = {"median": 0.001}
            c["planning_time_success_s"] = {"median": 0.004}
        path = os.path.join(d, "t.md")
        import contextlib
        import io
        with contextlib.redirect_stdout(io.StringIO()):
            mod.write_table(s, ["rmp-ray", "esdf"], path)
        text = open(path).read()
        if "planning time (all trials)" not in text or "successful trials" not in text or "0.004" not in text:
            failures.append(f"summary.md header/rows: {text.splitlines()[0]!r}")


def check_shared_batches(script, failures):
    """Older GPU runs launched several planners in one batch: their trials carry the same (batch
    time, batch trials) pairs. throughput.png draws one bar for such a group, labelled shared and
    said in the title, not the batch's rate repeated once per planner."""
    trials = []
    for b in range(3):  # rmp-4, rmp-8, rmp-16 share 3 batches of 30 trials; rmp-32 has its own
        for p in ("rmp-4", "rmp-8", "rmp-16"):
            trials += [{"planner": p, "success": True, "stats": {"gpu_batch_time_s": 0.1 + b, "gpu_batch_trials": 30}}] * 10
        trials += [{"planner": "rmp-32", "success": True, "stats": {"gpu_batch_time_s": 0.5, "gpu_batch_trials": 10}}] * 10
    planners = ["rmp-4", "rmp-8", "rmp-16", "rmp-32"]
    summary = {"cells": [], "planners": [{"name": p, "type": "rmp-ray"} for p in planners]}
    _, figs = captured(script, "plot_throughput", summary, trials, planners, "STYLE", "t.png")
    if len(figs) != 1:
        failures.append(f"shared batches: {len(figs)} figures")
        return
    ax = figs[0].axes[0]
    bars = [pt.get_height() for pt in ax.patches]
    labels = [t.get_text() for t in ax.get_xticklabels()]
    if len(bars) != 2 or "shared" not in labels[0] or labels[1] != "rmp-32":
        failures.append(f"shared batches: bars {bars} labelled {labels}, want one shared bar and rmp-32")
    elif abs(bars[0] - 90 / (0.1 + 1.1 + 2.1)) > 1e-9 or abs(bars[1] - 20.0) > 1e-9:
        failures.append(f"shared batches: rates {bars}, want {90 / 3.3:.4g} and 20")
    if "shared batches" not in ax.get_title():
        failures.append(f"shared batches: title {ax.get_title()!r} does not say so")


FIGURE_CHECKS = (check_shared_batches, check_fixed_styles, check_summary_md_all_trials, check_panel_ticks, check_incomplete, check_one_count, check_sweep_points,
                 check_many_planners, check_one_density, check_latency_ticks_apart)


def figure_checks(script, failures):
    for check in FIGURE_CHECKS:
        check(script, failures)


def main():
    script = sys.argv[1]
    failures = []
    figure_checks(script, failures)
    with tempfile.TemporaryDirectory() as d:
        make_run(d)
        out = os.path.join(d, "figs")
        r = subprocess.run(["/usr/bin/python3", script, d, "--out", out], capture_output=True, text=True)
        if r.returncode != 0:
            failures.append(f"plot_results.py exited {r.returncode}: {r.stderr}")
        for f in ("success_rate.png", "smoothness_vs_time.png", "throughput.png"):
            why = png_problem(os.path.join(out, f))
            if why:
                failures.append(f"{f}: {why}")
        table = open(os.path.join(out, "summary.md")).read() if os.path.exists(os.path.join(out, "summary.md")) else ""
        if "median" not in table:
            failures.append("summary.md does not say median")
        for bad in (os.path.join(out, "success_rate.png"), "/proc/no/such/dir"):
            r = subprocess.run(["/usr/bin/python3", script, d, "--out", bad], capture_output=True, text=True)
            lines = [ln for ln in r.stderr.splitlines() if ln.strip()]
            if r.returncode != 2 or len(lines) != 1 or "Traceback" in r.stderr or "--out" not in r.stderr:
                failures.append(f"--out {bad}: exit {r.returncode}, stderr {r.stderr!r}")
        # The bars are the batched planners only (not every cell with a throughput column).
        import importlib.util
        spec = importlib.util.spec_from_file_location("plot_results", script)
        mod = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(mod)
        summary = json.load(open(os.path.join(d, "summary.json")))
        got = sorted(mod.throughput_points(summary, None, summary["planner_order"]))
        want = sorted(f"rmp-{n}" for n in (8, 16, 32, 64, 128, 256))
        if got != want:
            failures.append(f"throughput bars for {got}, expected the batched planners {want}")
        # A CPU-only run has no batches: no throughput.png (its throughput column is a CPU
        # worker's rate; a bar chart titled "device batches" of it would mislead), the others as usual.
        cpu = os.path.join(d, "cpu")
        os.makedirs(cpu)
        make_run(cpu, gpu=False)
        r = subprocess.run(["/usr/bin/python3", script, cpu], capture_output=True, text=True)
        if r.returncode != 0:
            failures.append(f"CPU-only run: plot_results.py exited {r.returncode}: {r.stderr}")
        if os.path.exists(os.path.join(cpu, "throughput.png")):
            failures.append("CPU-only run: throughput.png written, but no planner ran as a batch")
        for f in ("success_rate.png", "smoothness_vs_time.png"):
            why = png_problem(os.path.join(cpu, f))
            if why:
                failures.append(f"CPU-only run: {f}: {why}")
        # Committed runs keep trials.jsonl gzipped: load_trials reads trials.jsonl.gz alone, the
        # same records as the plain file.
        plain = mod.load_trials(d)
        gz = os.path.join(d, "gz")
        os.makedirs(gz)
        import gzip
        import shutil
        shutil.copy(os.path.join(d, "summary.json"), gz)
        with open(os.path.join(d, "trials.jsonl"), "rb") as src, \
                gzip.open(os.path.join(gz, "trials.jsonl.gz"), "wb") as dst:
            shutil.copyfileobj(src, dst)
        if not plain or mod.load_trials(gz) != plain:
            failures.append("trials.jsonl.gz alone: load_trials does not give the plain file's records")
        smoothness_zoom(script, d, out, failures)
    return finish(failures)


def smoothness_zoom(script, d, out, failures):
    """Every smoothness of the synthetic run lies in 0.95-1.0: no zoomed figure. With RRTConnect's
    paths rougher (0.55-0.9, as in the paper's protocol, which once stretched the axis to 0.55 and
    piled every other point at 0.99-1.0), smoothness_vs_time_zoom.png is written with the y axis
    fixed to 0.95-1.0 and a title naming what is off it."""
    if os.path.exists(os.path.join(out, "smoothness_vs_time_zoom.png")):
        failures.append("smoothness_vs_time_zoom.png written though every point lies in 0.95-1.0")
    rough = os.path.join(d, "rough")
    os.makedirs(rough)
    make_run(rough)
    rng = random.Random(9)
    trials = [json.loads(ln) for ln in open(os.path.join(rough, "trials.jsonl"))]
    for t in trials:
        if t["planner"] == "rrtconnect":
            t["smoothness"] = rng.uniform(0.55, 0.9)
    with open(os.path.join(rough, "trials.jsonl"), "w") as f:
        f.writelines(json.dumps(t) + "\n" for t in trials)
    r = subprocess.run(["/usr/bin/python3", script, rough], capture_output=True, text=True)
    why = png_problem(os.path.join(rough, "smoothness_vs_time_zoom.png"))
    if r.returncode != 0 or why:
        failures.append(f"rough RRTConnect: exit {r.returncode}, smoothness_vs_time_zoom.png: {why} {r.stderr}")
        return
    summary = json.load(open(os.path.join(rough, "summary.json")))
    mod = load_module(script)
    figs = []
    mod.save = lambda fig, path: figs.append(fig)
    mod.plot_smoothness(summary, trials, summary["planner_order"], None, "zoom.png", ylim=mod.SMOOTH_ZOOM)
    fig = figs[0]
    lims = {tuple(round(v, 4) for v in a.get_ylim()) for a in fig.axes if a.get_lines()}
    if lims != {(0.95, 1.002)}:
        failures.append(f"zoomed smoothness figure: y limits {lims}, expected 0.95..1.002")
    title = fig._suptitle.get_text() if fig._suptitle else ""
    if "zoomed to 0.95-1.00" not in title or "off the axis: rrtconnect" not in title:
        failures.append(f"zoomed smoothness figure: title {title!r} does not state the zoom and what is off it")


if __name__ == "__main__":
    sys.exit(main())
