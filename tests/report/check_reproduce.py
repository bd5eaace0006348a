#!/usr/bin/python3
"""Test of `rmpbench reproduce --quick` on the tiny protocol (RMPBENCH_REPRODUCE_TINY=1): it exits
0 and writes REPORT.md whose every claim row (C1-C5) has a number and a verdict, and every
figure it links exists and is a non-blank PNG; a second run resumes (runs nothing again). The LiDAR
section: a row per scenario with an outcome (moving-obstacle `held`), the rate figure and the scan
figures linked; the quick-run banner; a report script that exits 0 without writing REPORT.md
is an error (exit 1), not "wrote REPORT.md"; with the LiDAR stage's outputs removed the report still builds and says "not run",
and `--lidar-only` adds them again. A SIGTERM sent to reproduce alone stops a running child too.
`--force` over a stage kept only as trials.jsonl.gz starts it over and leaves no .gz beside the new
trials; a LiDAR trial run alone prints its progress line in the singular.
Usage: check_reproduce.py RMPBENCH_BINARY"""
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_common import finish  # noqa: E402
from png_check import png_problem  # noqa: E402

VERDICTS = {"holds", "fails", "inconclusive"}


def check_lidar(report, out, what):
    """Problems of the LiDAR section of REPORT.md in `out`."""
    bad = []
    a, b = report.find("## LiDAR"), report.find("## Density")
    if a < 0 or b < a:
        return [f"{what}: no LiDAR section"]
    sec = report[a:b]
    for scen in ("moving-obstacle", "garage", "crossing", "office"):
        rows = [ln for ln in sec.splitlines() if ln.startswith(f"| {scen} |")]
        if not rows:
            bad.append(f"{what}: no LiDAR row for {scen}")
        for ln in rows:
            cols = [c.strip() for c in ln.strip("|").split("|")]
            if len(cols) != 10 or "not run" in ln or not re.match(r"\d+/\d+", cols[4]):
                bad.append(f"{what}: LiDAR row {ln!r}")
    if not re.search(r"\| moving-obstacle \| hold \|.*\| held ×", sec):
        bad.append(f"{what}: moving-obstacle is not labelled held")
    links = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", sec)
    if "figures/lidar_rate.png" not in links:
        bad.append(f"{what}: no LiDAR rate figure linked")
    scans = [rel for rel in links if "lidar_scan_" in rel]
    if len(scans) < 2:
        bad.append(f"{what}: {len(scans)} scan figures linked")
    for rel in links:
        why = png_problem(os.path.join(out, rel))
        if why:
            bad.append(f"{what}: LiDAR figure {rel}: {why}")
    if "| cpu " not in sec:
        bad.append(f"{what}: no CPU row in the LiDAR rate table")
    return bad


def check_stop_passed_on(exe, env, out, d):
    """SIGTERM sent to reproduce alone (as `kill PID` or a batch scheduler does) while a stage's
    child runs: the child is stopped too (it would sleep for 10 minutes), reproduce exits 130 with
    the continue line, and no child is left running."""
    marker = os.path.join(d, "plot_started")
    wrapper = os.path.join(d, "python_wrapper.sh")
    with open(wrapper, "w") as f:
        f.write("#!/bin/sh\n"
                "case \"$1\" in *plot_results.py) echo $$ > " + marker + "; exec sleep 600;; esac\n"
                "exec /usr/bin/python3 \"$@\"\n")
    os.chmod(wrapper, 0o755)
    cmd = [exe, "reproduce", "--quick", "-o", out, "--device", "cpu", "--threads", "2",
           "--python", wrapper]
    p = subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    t0 = time.monotonic()
    while p.poll() is None and not os.path.exists(marker) and time.monotonic() - t0 < 300:
        time.sleep(0.05)
    if not os.path.exists(marker):
        p.kill()
        return [f"SIGTERM to reproduce alone: the plot child never started (exit {p.poll()})"]
    time.sleep(0.2)  # the marker is written just before the exec
    child = int(open(marker).read())
    p.send_signal(signal.SIGTERM)
    try:
        _, err = p.communicate(timeout=120)
    except subprocess.TimeoutExpired:
        p.kill()
        os.kill(child, signal.SIGKILL)
        return ["SIGTERM to reproduce alone: still waiting for its child after 120 s"]
    bad = []
    if p.returncode != 130 or "Continue with: RMPBENCH_REPRODUCE_TINY=1 rmpbench reproduce -o " not in err:
        bad.append(f"SIGTERM to reproduce alone: exit {p.returncode}, stderr tail {err[-400:]!r}")
    if os.path.exists(f"/proc/{child}") and "sleep" in open(f"/proc/{child}/cmdline").read():
        os.kill(child, signal.SIGKILL)
        bad.append("SIGTERM to reproduce alone: its child still runs after reproduce exited")
    return bad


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
        if p.returncode != 130 or "Continue with: RMPBENCH_REPRODUCE_TINY=1 rmpbench reproduce -o " not in err:
            failures.append(f"Ctrl-C: exit {p.returncode}, stderr tail {err[-400:]!r}")
        # Ctrl-C again while LiDAR trials run (their *.json.tmp exist), sent as a terminal does, to
        # reproduce's process group (the child trials, in groups of their own, get it passed on
        # once): exit 130, and the trials interrupted with it are no failures (no "warning: ...
        # exited" lines).
        p = subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                             start_new_session=True)
        lidar_dir = os.path.join(out, "lidar")
        t0 = time.monotonic()
        while p.poll() is None and time.monotonic() - t0 < 300 and not (
                os.path.isdir(lidar_dir) and any(f.endswith(".tmp") for f in os.listdir(lidar_dir))):
            time.sleep(0.02)
        os.killpg(p.pid, signal.SIGINT)
        _, err = p.communicate()
        if p.returncode != 130 or "warning" in err:
            failures.append(f"Ctrl-C in the LiDAR trials: exit {p.returncode}, stderr tail {err[-600:]!r}")
        r = subprocess.run(cmd, env=env, capture_output=True, text=True)
        if r.returncode != 0:
            print(r.stdout[-3000:], r.stderr[-3000:])
            print(f"FAIL: reproduce exited {r.returncode}")
            return 1
        # The same DIR with other settings: refused, in the options' own words.
        other = subprocess.run(cmd + ["--seeds", "2"], env=env, capture_output=True, text=True)
        if other.returncode != 2 or "made with --quick" not in other.stderr \
                or "not with --quick --seeds 2" not in other.stderr or len(other.stderr.splitlines()) != 1:
            failures.append(f"other settings: exit {other.returncode}, stderr {other.stderr!r}")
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
        failures += check_lidar(report, out, "first run")
        # Resumable: a second run keeps every trial and finishes.
        first_meta = json.load(open(os.path.join(out, "reproduce.json")))
        # ... and runs a LiDAR trial whose file is gone again, its progress line in the singular
        # (once "1/1 trials").
        lidar_files = sorted(f for f in os.listdir(os.path.join(out, "lidar")) if f.endswith(".json"))
        os.remove(os.path.join(out, "lidar", lidar_files[0]))
        r2 = subprocess.run(cmd, env=env, capture_output=True, text=True)
        if "[reproduce 3/6 lidar] 1/1 trial, ETA" not in r2.stderr or "1/1 trials" in r2.stderr:
            failures.append(f"second run: no singular LiDAR progress line: {r2.stderr[-800:]!r}")
        if r2.returncode != 0:
            failures.append(f"second run exited {r2.returncode}: {r2.stderr[-500:]}")
        elif "kept" not in r2.stderr:
            failures.append("second run did not keep the benchmark")
        # ... and says its runs have nothing left (once "ETA unknown until trials have run").
        runs = [ln for ln in r2.stderr.splitlines() if ln.startswith("[reproduce 1/6 runs]")]
        if not runs or any("ETA unknown" in ln or "nothing left to run" not in ln for ln in runs):
            failures.append(f"second run: the runs' lines do not say nothing is left: {runs[:2]!r}")
        # ... and its runs' wall times are those of the whole runs, over every invocation (once
        # only the second, which ran nothing).
        second = {e["name"]: e for e in json.load(open(os.path.join(out, "reproduce.json")))
                  .get("experiments", [])}
        for e in first_meta.get("experiments", []):
            e2 = second.get(e["name"], {})
            if "wall_s" not in e:
                continue
            if e2.get("invocations") != e.get("invocations", 1) + 1 or e2.get("wall_s", 0) < e["wall_s"]:
                failures.append(f"second run: {e['name']} wall_s {e2.get('wall_s')} over "
                                f"{e2.get('invocations')} invocations, first run {e['wall_s']}")
        if "**This is a `--quick` run**" not in open(os.path.join(out, "REPORT.md")).read():
            failures.append("the --quick report has no quick-run banner")
        # A Python that exits 0 without writing the report: reproduce says so (exit 1) instead of
        # "wrote REPORT.md" (the REPORT.md of the run before stays as it was).
        fake = os.path.join(d, "python_noreport.sh")
        with open(fake, "w") as f:
            f.write("#!/bin/sh\ncase \"$1\" in *report_paper.py) exit 0;; esac\nexec /usr/bin/python3 \"$@\"\n")
        os.chmod(fake, 0o755)
        r5 = subprocess.run(cmd + ["--python", fake], env=env, capture_output=True, text=True)
        if r5.returncode != 1 or "wrote no" not in r5.stderr or "wrote " + out + "/REPORT.md" in r5.stdout:
            failures.append(f"report script writing nothing: exit {r5.returncode}, stdout {r5.stdout[-200:]!r}, "
                            f"stderr {r5.stderr[-300:]!r}")
        # A DIR whose stage runs another build wrote: refused as run --resume refuses it (exit 2,
        # naming the flag), continued with --allow-other-build (once refused with a flag reproduce
        # did not take).
        ob = os.path.join(d, "otherbuild")
        shutil.copytree(out, ob)
        stage = os.path.join(ob, "runs", sorted(os.listdir(os.path.join(ob, "runs")))[0])
        for name in ("summary.json", "experiment.json"):
            path = os.path.join(stage, name)
            doc = json.load(open(path))
            if name == "summary.json":
                doc["build"]["version"] = "0.0.9+deadbeef0000"
            elif "build_version" in doc:
                doc["build_version"] = "0.0.9+deadbeef0000"
            json.dump(doc, open(path, "w"), indent=2)
        cmd_ob = [a if a != out else ob for a in cmd]
        r6 = subprocess.run(cmd_ob, env=env, capture_output=True, text=True)
        if r6.returncode != 2 or "--allow-other-build" not in r6.stderr:
            failures.append(f"another build's stage: exit {r6.returncode}, stderr {r6.stderr[-300:]!r}")
        r7 = subprocess.run(cmd_ob + ["--allow-other-build"], env=env, capture_output=True, text=True)
        builds = json.load(open(os.path.join(stage, "summary.json"))).get("builds", [])
        if r7.returncode != 0 or "0.0.9+deadbeef0000" not in builds:
            failures.append(f"--allow-other-build: exit {r7.returncode}, builds {builds!r}, "
                            f"stderr {r7.stderr[-300:]!r}")
        # --force over a stage kept only gzipped (a committed reproduction): the stage starts over
        # and no trials.jsonl.gz is left beside its new trials.jsonl (once the old one stayed: the
        # folder held two runs' trials).
        os.rename(os.path.join(stage, "trials.jsonl"), os.path.join(stage, "trials.jsonl.gz"))
        # A user's own file beside the stage's plots stays (once the whole figures/NAME folder was
        # removed); the plots are drawn again.
        figs = os.path.join(ob, "figures", os.path.basename(stage))
        os.makedirs(figs, exist_ok=True)
        with open(os.path.join(figs, "my_notes.txt"), "w") as f:
            f.write("mine\n")
        r8 = subprocess.run(cmd_ob + ["--force"], env=env, capture_output=True, text=True)
        if not os.path.exists(os.path.join(figs, "my_notes.txt")):
            failures.append(f"--force over a gzipped stage removed a user's file in {figs}: "
                            f"{sorted(os.listdir(figs)) if os.path.isdir(figs) else 'no folder'}")
        left = sorted(os.listdir(stage))
        if r8.returncode != 0 or "trials.jsonl.gz" in left or "trials.jsonl" not in left \
                or os.path.getsize(os.path.join(stage, "trials.jsonl")) == 0:
            failures.append(f"--force over a gzipped stage: exit {r8.returncode}, {stage} holds {left}, "
                            f"stderr {r8.stderr[-300:]!r}")
        shutil.rmtree(ob)
        # An older DIR without the LiDAR stage: the report says "not run"; --lidar-only adds it.
        old = os.path.join(d, "old")
        shutil.copytree(out, old)
        shutil.rmtree(os.path.join(old, "lidar"))
        for f in os.listdir(old):
            if f.startswith("lidar-bench-"):
                os.remove(os.path.join(old, f))
        for f in os.listdir(os.path.join(old, "figures")):
            if f.startswith("lidar_"):
                os.remove(os.path.join(old, "figures", f))
        meta_path = os.path.join(old, "reproduce.json")
        meta = json.load(open(meta_path))
        meta.pop("lidar", None)
        json.dump(meta, open(meta_path, "w"))
        script = os.path.join(os.environ["RMPBENCH_SOURCE_DIR"], "scripts", "report_paper.py")
        r3 = subprocess.run([sys.executable, script, old], capture_output=True, text=True)
        if r3.returncode != 0:
            failures.append(f"report without LiDAR outputs exited {r3.returncode}: {r3.stderr[-500:]}")
        else:
            rep = open(os.path.join(old, "REPORT.md")).read()
            sec = rep[rep.find("## LiDAR"):rep.find("## Density")]
            for scen in ("moving-obstacle", "garage", "crossing", "office"):
                if not re.search(r"\| " + re.escape(scen) + r" \|.*not run", sec):
                    failures.append(f"report without LiDAR outputs: no 'not run' row for {scen}")
            for rel in re.findall(r"!\[[^\]]*\]\(([^)]+)\)", rep):
                if png_problem(os.path.join(old, rel)):
                    failures.append(f"report without LiDAR outputs links a missing figure {rel}")
        cmd_l = [exe, "reproduce", "--quick", "-o", old, "--device", "cpu", "--threads", "2", "--lidar-only"]
        r4 = subprocess.run(cmd_l, env=env, capture_output=True, text=True)
        if r4.returncode != 0:
            failures.append(f"--lidar-only exited {r4.returncode}: {r4.stderr[-500:]}")
        else:
            if "[reproduce 1/6 runs]" in r4.stderr or "[reproduce 4/6 renders]" in r4.stderr:
                failures.append("--lidar-only ran other stages")
            failures += check_lidar(open(os.path.join(old, "REPORT.md")).read(), old, "--lidar-only")
            if json.load(open(meta_path)).get("command") != meta.get("command"):
                failures.append("--lidar-only rewrote the reproduction's command")
        failures += check_stop_passed_on(exe, env, out, d)
    return finish(failures)


if __name__ == "__main__":
    sys.exit(main())
