#!/usr/bin/python3
"""Test of scripts/plot_halton.py (paper Fig. 4): every panel labels its x, y and z axes and the
colour has a key (a colour bar naming what the colour is, on the same -1..1 scale in every panel).
Usage: check_halton.py PLOT_HALTON_PY"""
import os
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_common import finish, run_figures  # noqa: E402


def main():
    script = sys.argv[1]
    failures = []
    with tempfile.TemporaryDirectory() as d:
        figs, _ = run_figures(script, ["--out", os.path.join(d, "h.png")], save=True)
    if len(figs) != 1:
        return finish([f"{len(figs)} figures saved, expected 1"])
    fig = figs[0]
    panels = [a for a in fig.axes if a.name == "3d"]
    if len(panels) != 3:
        failures.append(f"{len(panels)} 3-D panels, expected 3 (8², 16², 64² rays)")
    for a in panels:
        labels = (a.get_xlabel(), a.get_ylabel(), a.get_zlabel())
        if not all(labels):
            failures.append(f"panel '{a.get_title()}': axis labels {labels}, expected x, y and z")
        for coll in a.collections:
            if coll.get_array() is not None and tuple(coll.get_clim()) != (-1.0, 1.0):
                failures.append(f"panel '{a.get_title()}': colour scale {coll.get_clim()}, expected -1..1")
    keys = [a for a in fig.axes if a.name != "3d"]
    if len(keys) != 1 or not keys[0].get_ylabel():
        failures.append("no colour key (a labelled colour bar)")
    return finish(failures)


if __name__ == "__main__":
    sys.exit(main())
