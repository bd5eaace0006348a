#!/usr/bin/python3
"""Paper Fig. 4: Halton ray directions for 8², 16² and 64² rays on the unit sphere; axes x, y, z
(the direction's components), colour z = cos(phi) with its key (one colour bar, -1..1).

Directions follow the paper's eq. 7 (and lib/policy/include/rmpbench/policy/halton.h):
phi_i = acos(1 - 2 H(i, 2)), theta_i = 2 pi H(i, 3), r_i = (sin phi cos theta,
sin phi sin theta, cos phi), i = 0 .. N-1, where H(i, b) is the base-b radical inverse.

Usage: scripts/plot_halton.py [--out docs/figures/halton.png] [--dpi 110]
Needs Debian's python3-numpy and python3-matplotlib (hence /usr/bin/python3).
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def radical_inverse(i: np.ndarray, base: int) -> np.ndarray:
    """Van der Corput radical inverse of each integer in `i` in `base`, in [0, 1)."""
    i = np.asarray(i, dtype=np.int64).copy()
    result = np.zeros(i.shape, dtype=np.float64)
    inv = 1.0 / base
    while np.any(i > 0):
        result += (i % base) * inv
        i //= base
        inv /= base
    return result


def halton_directions(n: int) -> np.ndarray:
    """The first n Halton ray directions, shape (n, 3)."""
    i = np.arange(n)
    phi = np.arccos(1.0 - 2.0 * radical_inverse(i, 2))
    theta = 2.0 * np.pi * radical_inverse(i, 3)
    return np.stack([np.sin(phi) * np.cos(theta), np.sin(phi) * np.sin(theta), np.cos(phi)], axis=1)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default=os.path.join(os.path.dirname(__file__), "..", "docs", "figures", "halton.png"))
    ap.add_argument("--dpi", type=int, default=110)
    args = ap.parse_args()

    counts = [8, 16, 64]
    fig = plt.figure(figsize=(13, 4.4))
    axes, sc = [], None
    # Faint reference sphere (wireframe) so the point clouds read as 3-D.
    u, v = np.meshgrid(np.linspace(0, 2 * np.pi, 37), np.linspace(0, np.pi, 19))
    for k, n in enumerate(counts):
        d = halton_directions(n * n)
        ax = fig.add_subplot(1, 3, k + 1, projection="3d")
        ax.plot_wireframe(np.cos(u) * np.sin(v), np.sin(u) * np.sin(v), np.cos(v),
                          color="0.85", linewidth=0.4, rstride=2, cstride=2)
        size = {8: 14, 16: 6, 64: 1.2}[n]
        sc = ax.scatter(d[:, 0], d[:, 1], d[:, 2], s=size, c=d[:, 2], cmap="viridis", vmin=-1, vmax=1,
                        depthshade=True, linewidths=0)
        axes.append(ax)
        ax.set_title(f"${n}^2 = {n * n}$ rays")
        ax.set_box_aspect((1, 1, 1))
        ax.set_xlim(-1, 1), ax.set_ylim(-1, 1), ax.set_zlim(-1, 1)
        ax.set_xticks([-1, 0, 1]), ax.set_yticks([-1, 0, 1]), ax.set_zticks([-1, 0, 1])
        # Axes: the direction's components (unit vector, no unit).
        ax.set_xlabel("$x$", labelpad=-4), ax.set_ylabel("$y$", labelpad=-4), ax.set_zlabel("$z$", labelpad=-4)
        ax.tick_params(pad=-2, labelsize=8)
        ax.view_init(elev=20, azim=-60)
    fig.suptitle("Halton ray directions on the unit sphere "
                 r"($\varphi_i=\cos^{-1}(1-2H(i,2))$, $\theta_i=2\pi H(i,3)$)")
    fig.subplots_adjust(left=0.01, right=0.9, bottom=0.04, top=0.86, wspace=0.05)
    # The colour key: colour is the direction's z component, cos(phi), the same scale in every panel.
    cax = fig.add_axes([0.92, 0.18, 0.012, 0.6])
    fig.colorbar(sc, cax=cax, label=r"colour: $z = \cos\varphi_i$")
    out = os.path.abspath(args.out)
    os.makedirs(os.path.dirname(out), exist_ok=True)
    tmp = out + ".tmp.png"
    fig.savefig(tmp, dpi=args.dpi)
    os.replace(tmp, out)  # atomic: a killed run never leaves half a PNG
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
