#!/usr/bin/env bash
# Host side of run 11 for results/paper: the device has neither matplotlib nor OSMesa, so the
# renders, scan figures, plots and REPORT.md of the device's `rmpbench reproduce` directory are
# made here from its stored paths and JSON (no trial is re-planned).
# Usage: bash results/gpu/run11/finish.sh PAPER.tgz [BUILD]   (writes results/paper)
set -eu
TGZ=$1; BUILD=${2:-build}; R=$BUILD/apps/rmpbench; D=results/paper
rm -rf /tmp/paper_dev && mkdir -p /tmp/paper_dev && tar xzf "$TGZ" -C /tmp/paper_dev
rm -rf "$D" && cp -r /tmp/paper_dev/paper "$D" && mkdir -p "$D/figures"
for w in $(/usr/bin/python3 -c "import json;print(' '.join(json.load(open('experiments/paper/protocol.json'))['renders']))"); do
  $R render --run "$D/runs/renders" --trial "$w" -o "$D/figures/render_$w.png"
done
/usr/bin/python3 - "$R" "$D" <<'PY' | while IFS= read -r line; do eval "$line"; done
import json, shlex, sys
R, D = sys.argv[1], sys.argv[2]
L = json.load(open('experiments/paper/protocol.json'))['lidar']
for f in L.get('figures', []):
    a = [R, 'lidar', '--scenario', f['scenario'], '--sensor', f.get('sensor', 'os1-64'),
         '--preset', L['preset'], '--render', f"{D}/figures/lidar_scan_{f['name']}.png"]
    if 'at_s' in f: a += ['--at', str(f['at_s'])]
    print(' '.join(shlex.quote(x) for x in a) + ' >/dev/null')
PY
for run in "$D"/runs/*/; do
  n=$(basename "$run"); [ "$n" = renders ] && continue; [ -f "$run/summary.json" ] || continue
  /usr/bin/python3 scripts/plot_results.py "$run" --out "$D/figures/$n"
done
[ -f "$D/figures/halton.png" ] || /usr/bin/python3 scripts/plot_halton.py --out "$D/figures/halton.png"
/usr/bin/python3 scripts/report_paper.py "$D"
for t in "$D"/runs/*/trials.jsonl; do  # committed runs keep their trials gzipped (README)
  case "$t" in */renders/*) ;; *) gzip -9 "$t" ;; esac
done
du -sh "$D"; find "$D" -size +5M
