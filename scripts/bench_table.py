#!/usr/bin/python3
"""Markdown table of benchmark JSON files: per benchmark, the median and the best of the
repetitions (eval_Hz), one column pair per file. Usage: bench_table.py A.json [B.json ...]

Reads either Google Benchmark's own JSON (`bench_policy --benchmark_out=A.json`: every repetition,
so median and best) or `rmpbench bench --json A.json` (docs/formats.md: one median rate per case,
`rate_hz`; its best column is "–"). Anything else: one line naming the file, exit 2."""
import json
import signal
import sys
from collections import OrderedDict


class InputError(Exception):
    pass


def load(path):
    """(context, {name: [Hz per repetition]}, whether the values are repetitions)."""
    try:
        with open(path) as f:
            data = json.load(f)
    except OSError as e:
        raise InputError(f"{path}: cannot read ({e.strerror})")
    except json.JSONDecodeError as e:
        raise InputError(f"{path}: not valid JSON ({e})")
    runs = OrderedDict()
    if isinstance(data, dict) and isinstance(data.get("benchmarks"), list):  # Google Benchmark
        for b in data["benchmarks"]:
            if b.get("run_type") == "aggregate" or "eval_Hz" not in b or b.get("error_occurred"):
                continue
            runs.setdefault(b["run_name"], []).append(b["eval_Hz"])
        return data.get("context", {}), runs, True
    if isinstance(data, dict) and isinstance(data.get("devices"), list):  # rmpbench bench --json
        for dev in data["devices"]:
            for row in (data.get(dev) or {}).get("single_query", []):
                if "rate_hz" in row and "name" in row:
                    runs[row["name"]] = [row["rate_hz"]]
        cpu = data.get("host_cpu") or {}
        ctx = {"date": data.get("date"), "host_name": data.get("host"), "num_cpus": cpu.get("threads"),
               "mhz_per_cpu": cpu.get("mhz")}
        return ctx, runs, False
    raise InputError(f"{path}: neither Google Benchmark JSON (a 'benchmarks' list: bench_policy "
                     "--benchmark_out=FILE) nor `rmpbench bench --json` output (a 'devices' list)")


def fmt(hz):
    if hz >= 1e6:
        return f"{hz / 1e6:.2f} M"
    return f"{hz / 1e3:.1f} k" if hz >= 1e3 else f"{hz:.0f}"


def main():
    signal.signal(signal.SIGPIPE, signal.SIG_DFL)  # `| head` ends the table quietly
    if len(sys.argv) < 2:
        print("usage: bench_table.py A.json [B.json ...]", file=sys.stderr)
        return 2
    try:
        files = [load(p) for p in sys.argv[1:]]
    except InputError as e:
        print(f"bench_table.py: error: {e}", file=sys.stderr)
        return 2
    for path, (ctx, _, _) in zip(sys.argv[1:], files):
        print(f"- {path}: {ctx.get('date')}, {ctx.get('host_name')}, "
              f"{ctx.get('num_cpus')} CPUs at {ctx.get('mhz_per_cpu')} MHz")
    head = "| benchmark | " + " | ".join(f"{p.split('/')[-1]} median | best" for p in sys.argv[1:])
    print("\n" + head + " |")
    print("|---|" + "---|---|" * len(files))
    names = OrderedDict((n, None) for _, runs, _ in files for n in runs)
    for name in names:
        cells = []
        for _, runs, reps in files:
            v = sorted(runs.get(name, []))
            cells += [fmt(v[len(v) // 2]), fmt(v[-1]) if reps else "–"] if v else ["–", "–"]
        print(f"| {name} | " + " | ".join(cells) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
