#!/usr/bin/python3
"""Compares two trials.jsonl files (plain or .gz): outcome and steps per trial (planner, world and,
in a sweep, the trial's point); exit 1 on any difference or on trials present in one file only.

Used to check that a change keeps committed results: scripts/compare_trials.py OLD NEW."""
import gzip, json, sys
def load(p):
    out = {}
    for line in (gzip.open(p, "rt") if p.endswith(".gz") else open(p)):
        line = line.strip()
        if not line: continue
        try: t = json.loads(line)
        except Exception: continue
        key = (t["planner"], t["world"])
        if "point" in t:  # a sweep: one trial per planner, world and point
            key += (json.dumps(t["point"], sort_keys=True),)
        if key in out:
            sys.exit(f"{p}: trial {key} appears twice")
        out[key] = (t["outcome"], t["steps"])
    return out
a, b = load(sys.argv[1]), load(sys.argv[2])
common = sorted(set(a) & set(b))
diff = [(k, a[k], b[k]) for k in common if a[k] != b[k]]
print(f"{len(a)} vs {len(b)} trials, {len(common)} common, {len(diff)} differ "
      f"(outcome or steps); only in A: {len(set(a)-set(b))}, only in B: {len(set(b)-set(a))}")
for k, x, y in diff[:20]: print("  ", k, x, "->", y)
sys.exit(1 if diff or len(common) != len(a) or len(common) != len(b) else 0)
