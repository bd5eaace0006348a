#!/usr/bin/env python3
"""Success-rate deviation of the GPU arithmetic modes (docs/method.md §4.1).

Usage: /usr/bin/python3 scripts/compare_gpu_math.py RUN/trials.jsonl   (or a .jsonl.gz)

Reads a run of experiments/gpu_math.json (planners named rmp-<n>-<mode>, mode = exact | fast |
fast_half, the same worlds for every mode) and prints, per ray count and in total, each fast
mode's success rate next to exact's, the difference, its paired standard error and the trials
whose outcome changed. The paired standard error of a difference of success rates over n paired
trials is sqrt(b + c - (b - c)^2 / n) / n, with b, c the trials that succeed in only one of the
two modes. The difference is "within noise" when |difference| <= 2 standard errors of the
unpaired comparison, sqrt(2 p (1 - p) / n) (what two independent protocol runs would scatter by).
Exit status 1 if a mode is outside that bound overall.
"""
import gzip
import json
import math
import sys
from collections import defaultdict


def main() -> int:
    if len(sys.argv) != 2:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 2
    trials = defaultdict(dict)  # (rays label, world) -> mode -> trial
    path = sys.argv[1]
    with (gzip.open(path, "rt") if path.endswith(".gz") else open(path)) as f:
        for line in f:
            t = json.loads(line)
            name = t["planner"]
            if not name.startswith("rmp-"):
                continue
            label, _, mode = name[len("rmp-"):].partition("-")
            trials[(label, t["world"])][mode] = t
    modes = ["fast", "fast_half"]
    labels = sorted({k[0] for k in trials}, key=int)
    worst_ok = True
    print(f"{'rays':>8} {'mode':>9} {'n':>6} {'exact':>8} {'mode %':>8} {'diff':>7} "
          f"{'paired se':>9} {'2 se unpaired':>13} {'changed':>8}")
    for label in labels + ["all"]:
        for mode in modes:
            n = succ_e = succ_m = only_e = only_m = changed = 0
            for (lab, _), by_mode in trials.items():
                if label != "all" and lab != label:
                    continue
                if "exact" not in by_mode or mode not in by_mode:
                    continue
                e, m = by_mode["exact"], by_mode[mode]
                n += 1
                se, sm = e["outcome"] == "success", m["outcome"] == "success"
                succ_e += se
                succ_m += sm
                only_e += se and not sm
                only_m += sm and not se
                changed += e["outcome"] != m["outcome"]
            if n == 0:
                continue
            pe, pm = succ_e / n, succ_m / n
            diff = pm - pe
            paired = math.sqrt(max(only_e + only_m - (only_e - only_m) ** 2 / n, 0.0)) / n
            unpaired2 = 2 * math.sqrt(2 * pe * (1 - pe) / n) if 0 < pe < 1 else 2 / n
            if label == "all" and abs(diff) > unpaired2:
                worst_ok = False
            rays = f"{int(label) ** 2}" if label != "all" else "all"
            print(f"{rays:>8} {mode:>9} {n:>6} {100 * pe:>7.1f}% {100 * pm:>7.1f}% "
                  f"{100 * diff:>+6.1f}% {100 * paired:>8.2f}% {100 * unpaired2:>12.2f}% "
                  f"{changed:>8}")
    print("overall: " + ("every fast mode within 2 unpaired standard errors of exact" if worst_ok
                         else "a fast mode is OUTSIDE 2 unpaired standard errors of exact"))
    return 0 if worst_ok else 1


if __name__ == "__main__":
    sys.exit(main())
