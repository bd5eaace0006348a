#!/usr/bin/python3
"""Compares two run directories of one experiment (e.g. an unsharded run and `rmpbench merge` of
its shards): summary.json byte-equal once the fields that are measured or describe the machine
are removed, and every trial's computed fields equal (docs/formats.md "Merged runs").

Removed from summary.json: build.host, build.date, build.threads (the machine and the moment),
and every cell field ending in "_s" (wall-clock durations: planning_time_s, time_per_step_s,
timers_s, ...). Compared per trial (key: planner, world, sweep point): outcome, planner_outcome,
success, steps, smoothness, path_length_m, min_clearance_m, final_goal_distance_m, seed.

    compare_runs.py RUN_A RUN_B      exit 0 equal, 1 different"""
import json, sys

TRIAL_FIELDS = ("outcome", "planner_outcome", "success", "steps", "smoothness", "path_length_m",
                "min_clearance_m", "final_goal_distance_m", "seed", "obstacles")


def summary_view(path):
    s = json.load(open(path))
    s["build"] = {"version": s.get("build", {}).get("version")}
    s.pop("timing", None)  # wall times of the run (a merged summary has none)
    for c in s.get("cells", []):
        for k in [k for k in c if k.endswith("_s")]:
            del c[k]
    return json.dumps(s, sort_keys=True, indent=1)


def trials_view(path):
    out = {}
    for line in open(path):
        if not line.strip():
            continue
        t = json.loads(line)
        key = (t["planner"], t["world"], json.dumps(t.get("point"), sort_keys=True))
        out[key] = {k: t.get(k) for k in TRIAL_FIELDS}
    return out


def main(a, b):
    ok = True
    ta, tb = trials_view(a + "/trials.jsonl"), trials_view(b + "/trials.jsonl")
    diff = [k for k in sorted(set(ta) | set(tb)) if ta.get(k) != tb.get(k)]
    print(f"trials: {len(ta)} vs {len(tb)}, {len(diff)} differ")
    for k in diff[:10]:
        print("  ", k, ta.get(k), "->", tb.get(k))
    ok = ok and not diff
    sa, sb = summary_view(a + "/summary.json"), summary_view(b + "/summary.json")
    if sa != sb:
        ok = False
        la, lb = sa.splitlines(), sb.splitlines()
        shown = 0
        for i, (x, y) in enumerate(zip(la, lb)):
            if x != y and shown < 10:
                print(f"  summary line {i}: {x.strip()} -> {y.strip()}")
                shown += 1
        if len(la) != len(lb):
            print(f"  summary: {len(la)} vs {len(lb)} lines")
    print("summary (without build host/date/threads and *_s timings):", "equal" if sa == sb else "DIFFERENT")
    return 0 if ok else 1


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    sys.exit(main(sys.argv[1], sys.argv[2]))
