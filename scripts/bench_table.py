#!/usr/bin/python3
"""Markdown table of Google Benchmark JSON files: per benchmark, the median and the best of the
repetitions (eval_Hz), one column pair per file. Usage: bench_table.py A.json [B.json ...]"""
import json
import sys
from collections import OrderedDict


def load(path):
    with open(path) as f:
        data = json.load(f)
    runs = OrderedDict()
    for b in data["benchmarks"]:
        if b.get("run_type") == "aggregate" or "eval_Hz" not in b or b.get("error_occurred"):
            continue
        runs.setdefault(b["run_name"], []).append(b["eval_Hz"])
    return data["context"], runs


def fmt(hz):
    if hz >= 1e6:
        return f"{hz / 1e6:.2f} M"
    return f"{hz / 1e3:.1f} k" if hz >= 1e3 else f"{hz:.0f}"


def main():
    files = [load(p) for p in sys.argv[1:]]
    if not files:
        sys.exit("usage: bench_table.py A.json [B.json ...]")
    for path, (ctx, _) in zip(sys.argv[1:], files):
        print(f"- {path}: {ctx.get('date')}, {ctx.get('host_name')}, "
              f"{ctx.get('num_cpus')} CPUs at {ctx.get('mhz_per_cpu')} MHz")
    head = "| benchmark | " + " | ".join(f"{p.split('/')[-1]} median | best" for p in sys.argv[1:])
    print("\n" + head + " |")
    print("|---|" + "---|---|" * len(files))
    names = OrderedDict((n, None) for _, runs in files for n in runs)
    for name in names:
        cells = []
        for _, runs in files:
            v = sorted(runs.get(name, []))
            cells += [fmt(v[len(v) // 2]), fmt(v[-1])] if v else ["–", "–"]
        print(f"| {name} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
