"""Shared by the report tests: a PNG exists, has a valid header and is not one flat colour."""
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import numpy as np  # noqa: E402


def png_problem(path):
    """None if `path` is a readable, non-blank PNG, else what is wrong with it."""
    if not os.path.isfile(path):
        return "missing"
    with open(path, "rb") as f:
        if f.read(8) != b"\x89PNG\r\n\x1a\n":
            return "not a PNG (header)"
    if os.path.getsize(path) < 2000:
        return f"only {os.path.getsize(path)} bytes"
    img = np.asarray(mpimg.imread(path), float)
    if img.ndim < 2 or img.shape[0] < 50 or img.shape[1] < 50:
        return f"too small ({img.shape})"
    rgb = img[..., :3] if img.ndim == 3 else img
    if float(rgb.std()) < 0.01:
        return f"blank (pixel std {rgb.std():.4f})"
    # Not a single colour with a few stray pixels: at least 1 % of pixels differ from the mode.
    flat = rgb.reshape(-1, rgb.shape[-1]) if rgb.ndim == 3 else rgb.reshape(-1, 1)
    mode = np.median(flat, axis=0)
    if float(np.mean(np.any(np.abs(flat - mode) > 0.02, axis=1))) < 0.01:
        return "almost one colour"
    return None
