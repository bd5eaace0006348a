#!/usr/bin/python3
"""Test of scripts/bench_table.py: Google Benchmark JSON (median and best of the repetitions),
`rmpbench bench --json` output (its median rate, no best), and any other JSON or a missing file
as one line naming the file, exit 2, never a traceback. Usage: check_bench_table.py SCRIPTS_DIR"""
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_common import finish  # noqa: E402

script = os.path.join(sys.argv[1], "bench_table.py")
failures = []


def run(*paths):
    return subprocess.run(["/usr/bin/python3", script, *paths], capture_output=True, text=True)


with tempfile.TemporaryDirectory() as d:
    gb = os.path.join(d, "gb.json")
    json.dump({"context": {"date": "today", "host_name": "h", "num_cpus": 2, "mhz_per_cpu": 2600},
               "benchmarks": [{"run_name": "BM_X/rays:64", "run_type": "iteration", "eval_Hz": hz}
                              for hz in (1000.0, 3000.0, 2000.0)]}, open(gb, "w"))
    rb = os.path.join(d, "rb.json")
    json.dump({"format_version": 2, "devices": ["cpu"], "date": "today", "host": "h",
               "host_cpu": {"threads": 2, "mhz": 2600},
               "cpu": {"single_query": [{"name": "cpu/single_query/voxel_m:0.2/rays:64", "rate_hz": 1.5e6}]}},
              open(rb, "w"))
    r = run(gb, rb)
    if r.returncode != 0 or "| BM_X/rays:64 | 2.0 k | 3.0 k | – | – |" not in r.stdout \
            or "| cpu/single_query/voxel_m:0.2/rays:64 | – | – | 1.50 M | – |" not in r.stdout:
        failures.append(f"both formats: exit {r.returncode}, stdout {r.stdout!r}, stderr {r.stderr[-300:]!r}")
    other = os.path.join(d, "other.json")
    json.dump({"cells": []}, open(other, "w"))
    for path, want in ((other, "neither Google Benchmark JSON"), (os.path.join(d, "none.json"), "cannot read")):
        r = run(path)
        lines = [ln for ln in r.stderr.splitlines() if ln.strip()]
        if r.returncode != 2 or len(lines) != 1 or "Traceback" in r.stderr or path not in r.stderr \
                or want not in r.stderr:
            failures.append(f"{os.path.basename(path)}: exit {r.returncode}, stderr {r.stderr!r}")
sys.exit(finish(failures))
