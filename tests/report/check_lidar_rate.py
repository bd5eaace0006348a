#!/usr/bin/python3
"""Test of report_paper.py's lidar_rate.png on synthetic CPU and GPU LiDAR benchmarks: no two
labels of the figure (the scan-rate lines' texts, the sensors' beam-count labels, the title)
overlap, no label covers a data point, and the scan-rate labels stay clear of the frame. Usage: check_lidar_rate.py SCRIPTS_DIR"""
import json
import os
import sys
import tempfile

import matplotlib
import matplotlib.figure

matplotlib.use("Agg")
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_common import finish  # noqa: E402


def main():
    sys.path.insert(0, sys.argv[1])
    import report_paper as rp

    failures = []
    with tempfile.TemporaryDirectory() as d:
        beams = [2 ** k for k in range(10, 19)]
        for dev, scale in (("cpu", 2e8), ("gpu", 5e9)):
            rows = [{"mode": m, "beams": b, "rate_hz": scale * f / b} for m, f in (("simd", 1.0), ("scalar", 0.2))
                    for b in beams]
            with open(os.path.join(d, f"lidar-bench-{dev}.json"), "w") as f:
                json.dump({dev: {"device": f"test {dev}", "single_query": rows}}, f)
        figs = []
        close = rp.plt.close
        rp.plt.close = lambda fig=None: figs.append(fig)
        try:
            rp.plot_lidar_rate(d, os.path.join(d, "lidar_rate.png"))
        finally:
            rp.plt.close = close
        fig = [f for f in figs if isinstance(f, matplotlib.figure.Figure)][0]
        fig.canvas.draw()
        r = fig.canvas.get_renderer()
        texts = []
        for ax in fig.axes:
            texts += [t for t in ax.texts if t.get_text().strip()]
            # Tick labels of ticks in view only (matplotlib keeps labels of ticks beyond the limits).
            y0, y1 = sorted(ax.get_ylim())
            texts += [t for t in ax.get_xticklabels() if t.get_visible() and t.get_text()]
            texts += [t for t in ax.get_yticklabels()
                      if t.get_visible() and t.get_text() and y0 <= t.get_position()[1] <= y1]
            if ax.get_title():
                texts.append(ax.title)
            for child in ax.get_children():  # secondary axes (the sensors' labels)
                if hasattr(child, "get_xticklabels") and child is not ax:
                    texts += [t for t in child.get_xticklabels() if t.get_visible() and t.get_text()]
        boxes = [(t.get_text(), t.get_window_extent(r)) for t in texts]
        for i in range(len(boxes)):
            for j in range(i + 1, len(boxes)):
                if boxes[i][1].overlaps(boxes[j][1]) and boxes[i][0] != boxes[j][0]:
                    failures.append(f"labels overlap: {boxes[i][0]!r} and {boxes[j][0]!r}")
        ax = fig.axes[0]
        for ln in ax.get_lines():
            if ln.get_marker() in (None, "None", "", " "):
                continue
            pts = ax.transData.transform(list(zip(ln.get_xdata(), ln.get_ydata())))
            for name, b in boxes:
                if any(b.contains(x, y) for x, y in pts):
                    failures.append(f"label {name!r} covers a data point of {ln.get_label()}")
        # The scan-rate labels lie inside the axes, clear of the frame (once the 10 Hz one touched
        # the bottom).
        frame = ax.get_window_extent(r)
        for t in ax.texts:
            if "scan rate" in t.get_text():
                b = t.get_window_extent(r)
                if b.y0 < frame.y0 + 6 or b.y1 > frame.y1 - 6:
                    failures.append(f"label {t.get_text()!r} ({b.y0:.0f}..{b.y1:.0f} px) touches the "
                                    f"frame ({frame.y0:.0f}..{frame.y1:.0f} px)")
        if not any("OS-0 128" in n for n, _ in boxes) or not any("OS-1 64" in n for n, _ in boxes):
            failures.append("the sensors' beam counts are not labelled")
    return finish(failures)


if __name__ == "__main__":
    sys.exit(main())
