#!/usr/bin/python3
"""Test of `rmpbench reproduce --quick` on the tiny protocol (RMPBENCH_REPRODUCE_TINY=1): it exits
0 and writes REPORT.md whose every claim row (C1-C5) has a number and a verdict, and every
figure it links exists and is a non-blank PNG; a second run resumes (runs nothing again).
Usage: check_reproduce.py RMPBENCH_BINARY"""
import os
import re
import signal
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from png_check import png_problem  # noqa: E402

VERDICTS = {"holds", "fails", "inconclusive"}


def main():
    exe = sys.argv[1]
    env = dict(os.environ, RMPBENCH_REPRODUCE_TINY="1")
    failures = []
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "rep")
        cmd = [exe, "reproduce", "--quick", "-o", out, "--device", "cpu", "--threads", "2"]
        # Ctrl-C during the first run: exit 130 and a line saying how to continue.
        p = subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        first = os.path.join(out, "runs", "rmp", "trials.jsonl")
        t0 = time.monotonic()
        while p.poll() is None and not (os.path.exists(first) and os.path.getsize(first) > 0) \
                and time.monotonic() - t0 < 120:
            time.sleep(0.02)
        p.send_signal(signal.SIGINT)
        _, err = p.communicate()
        if p.returncode != 130 or "Continue with: rmpbench reproduce" not in err:
            failures.append(f"Ctrl-C: exit {p.returncode}, stderr tail {err[-400:]!r}")
        r = subprocess.run(cmd, env=env, capture_output=True, text=True)
        if r.returncode != 0:
            print(r.stdout[-3000:], r.stderr[-3000:])
            print(f"FAIL: reproduce exited {r.returncode}")
            return 1
        if "ETA" not in r.stderr:
            failures.append("no ETA in the progress lines")
        report = open(os.path.join(out, "REPORT.md")).read()
        rows = [ln for ln in report.splitlines() if re.match(r"\| C[1-5] \|", ln)]
        seen = set()
        for ln in rows:
            cols = [c.strip() for c in ln.strip("|").split("|")]
            if len(cols) != 7:
                failures.append(f"claim row with {len(cols)} columns: {ln}")
                continue
            cid, _, _, _, ours, interval, verdict = cols
            seen.add(cid)
            if not re.search(r"\d", ours):
                failures.append(f"{cid}: no number in {ours!r}")
            if not re.search(r"\d", interval):
                failures.append(f"{cid}: no interval in {interval!r}")
            if verdict.split(" ")[0] not in VERDICTS:  # e.g. "inconclusive (n < 10)"
                failures.append(f"{cid}: verdict {verdict!r}")
        for c in ("C1", "C2", "C3", "C4", "C5"):
            if c not in seen:
                failures.append(f"{c}: no row")
        links = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", report)
        if len(links) < 5:
            failures.append(f"only {len(links)} figures linked")
        if not any("render_" in ln for ln in links):
            failures.append("no render linked")
        for rel in links:
            why = png_problem(os.path.join(out, rel))
            if why:
                failures.append(f"figure {rel}: {why}")
        for must in ("## Parameters", "## Density", "Wilson", "bootstrap", "build `"):
            if must not in report:
                failures.append(f"REPORT.md lacks {must!r}")
        # Resumable: a second run keeps every trial and finishes.
        r2 = subprocess.run(cmd, env=env, capture_output=True, text=True)
        if r2.returncode != 0:
            failures.append(f"second run exited {r2.returncode}: {r2.stderr[-500:]}")
        elif "kept" not in r2.stderr:
            failures.append("second run did not keep the benchmark")
    for f in failures:
        print("FAIL:", f)
    print("ok" if not failures else f"{len(failures)} failure(s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
