#!/usr/bin/python3
"""Plot the configuration-space tables (dlc.cspace/1 YAML) like Fig. 4 of the paper.

One 3-D scatter per contact mode of the feasible cells' centres in (x, z, pitch): x is the CoM
relative to the stand-pose CoM, z the CoM height above the ground, pitch positive nose-down.
Each table is checked (format, box, cell counts, bitset size, FNV-1a checksum, feasible_cells)
before it is drawn; a damaged table is refused with a message naming the file.
"""

import argparse
import base64
import binascii
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import plotutil  # noqa: E402  (Agg backend, errors, atomic save)
from plotutil import fail, plt  # noqa: E402

import numpy as np  # noqa: E402
import yaml  # noqa: E402
from matplotlib.cm import ScalarMappable  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402

FORMAT = "dlc.cspace/1"
MODES = ("four_feet", "rear_pair", "front_pair")
DEFAULT_DIR = plotutil.REPO_ROOT / "library_data" / "cspace" / "mini_cheetah"
AXIS_LABELS = ("x (m)", "z (m)", "pitch (rad)")

# 64-bit FNV-1a, as common/src/file_io.cpp writes it.
FNV_OFFSET = 14695981039346656037
FNV_PRIME = 1099511628211
MASK64 = 0xFFFFFFFFFFFFFFFF


def fnv1a64_hex(data):
    """64-bit FNV-1a of `data` as 16 lower-case hex digits."""
    h = FNV_OFFSET
    for b in data:
        h = ((h ^ b) * FNV_PRIME) & MASK64
    return "{:016x}".format(h)


def _is_number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def load_table(path):
    """Read and check one table; return (doc, box[3][2], cells[3], bool array (nx, nz, npitch))."""
    text = plotutil.read_text(path, "C-space table")
    loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
    try:
        doc = yaml.load(text, Loader=loader)
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        where = "line {}, column {}: ".format(mark.line + 1, mark.column + 1) if mark else ""
        fail(path, "not valid YAML: {}{}".format(where, getattr(e, "problem", None) or e))
    if not isinstance(doc, dict):
        fail(path, "not a YAML mapping")
    if doc.get("format") != FORMAT:
        fail(path, "format is {!r}, expected {!r}".format(doc.get("format"), FORMAT))

    box = doc.get("box")
    if not isinstance(box, list) or len(box) != 3:
        fail(path, "'box' must list 3 intervals (x, z, pitch)")
    for a, iv in enumerate(box):
        if not isinstance(iv, list) or len(iv) != 2 or not all(_is_number(v) for v in iv):
            fail(path, "'box' interval {} is not [min, max]".format(a))
        if not iv[1] > iv[0]:
            fail(path, "'box' interval {} is empty".format(a))
    cells = doc.get("cells")
    if (not isinstance(cells, list) or len(cells) != 3
            or not all(isinstance(c, int) and not isinstance(c, bool) for c in cells)):
        fail(path, "'cells' must list 3 integer counts")
    if not all(1 <= c <= 1000 for c in cells):
        fail(path, "'cells' {} out of range 1..1000".format(cells))

    bits = doc.get("bits_base64")
    if not isinstance(bits, str):
        fail(path, "'bits_base64' missing or not a string")
    try:
        raw = base64.b64decode(bits.strip(), validate=True)
    except (binascii.Error, ValueError):
        fail(path, "'bits_base64' is not valid base64")
    n = cells[0] * cells[1] * cells[2]
    if len(raw) != (n + 7) // 8:
        fail(path, "bitset has {} bytes, expected {} for cells {} (truncated?)".format(
            len(raw), (n + 7) // 8, cells))
    checksum = doc.get("checksum_fnv1a64")
    if not isinstance(checksum, str):
        fail(path, "'checksum_fnv1a64' missing")
    actual = fnv1a64_hex(raw)
    if checksum.lower() != actual:
        fail(path, "checksum mismatch: file says {}, bits give {} (file corrupted or edited)".format(
            checksum, actual))

    flags = np.unpackbits(np.frombuffer(raw, dtype=np.uint8), bitorder="little")[:n].astype(bool)
    if "feasible_cells" in doc and doc["feasible_cells"] != int(flags.sum()):
        fail(path, "feasible_cells {} does not match the bitset ({})".format(doc["feasible_cells"], int(flags.sum())))
    # cell index = (ix * nz + iz) * npitch + ipitch: C order of (nx, nz, npitch)
    return doc, box, cells, flags.reshape(cells)


def cell_centres(box, cells, grid):
    """(N, 3) centres of the true cells: min + (i + 0.5) * step on each axis."""
    idx = np.argwhere(grid)
    lo = np.array([iv[0] for iv in box], dtype=float)
    step = np.array([(iv[1] - iv[0]) / c for iv, c in zip(box, cells)], dtype=float)
    return lo + (idx + 0.5) * step


def make_figure(tables, max_points, seed, elev, azim):
    fig = plt.figure(figsize=(5.0 * len(tables), 5.2))
    rng = np.random.default_rng(seed)
    pitch_lo = min(t["box"][2][0] for t in tables)
    pitch_hi = max(t["box"][2][1] for t in tables)
    scatter = None
    for k, t in enumerate(tables):
        ax = fig.add_subplot(1, len(tables), k + 1, projection="3d")
        pts = cell_centres(t["box"], t["cells"], t["grid"])
        total = int(np.prod(t["cells"]))
        shown = len(pts)
        if max_points and len(pts) > max_points:
            pts = pts[rng.choice(len(pts), size=max_points, replace=False)]
            shown = max_points
        if len(pts):
            scatter = ax.scatter(pts[:, 0], pts[:, 1], pts[:, 2], c=pts[:, 2], cmap="viridis",
                                 vmin=pitch_lo, vmax=pitch_hi, s=3, alpha=0.6, linewidths=0,
                                 depthshade=False)
        box = t["box"]
        ax.set_xlim(*box[0])
        ax.set_ylim(*box[1])
        ax.set_zlim(*box[2])
        ax.set_xlabel(AXIS_LABELS[0])
        ax.set_ylabel(AXIS_LABELS[1])
        ax.set_zlabel(AXIS_LABELS[2])
        for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
            axis.set_major_locator(MaxNLocator(nbins=6, steps=[1, 2, 2.5, 5, 10]))
        ax.tick_params(labelsize=8.5, pad=1)
        ax.view_init(elev=elev, azim=azim)
        ax.set_box_aspect(None, zoom=0.92)  # leave room for the axis labels inside the axes
        ax.patch.set_alpha(0.0)  # so it does not hide the neighbour's labels
        sub = "" if shown == len(cell_centres(t["box"], t["cells"], t["grid"])) else ", {} drawn".format(shown)
        ax.set_title("{}\n{} of {} cells feasible ({:.1f} %){}".format(
            t["mode"].replace("_", " "), int(t["grid"].sum()), total, 100.0 * t["grid"].sum() / total, sub),
            fontsize=10.5, y=0.93)
    fig.suptitle("Feasible configuration space per contact mode: CoM x (relative to the stand pose), "
                 "height z, pitch (+ nose-down)", fontsize=11.5)
    fig.subplots_adjust(left=0.0, right=0.93, bottom=0.0, top=0.95, wspace=0.02)
    if scatter is not None:  # an opaque colour bar for the semi-transparent points
        cax = fig.add_axes([0.945, 0.18, 0.012, 0.58])
        cb = fig.colorbar(ScalarMappable(norm=scatter.norm, cmap=scatter.cmap), cax=cax)
        cb.set_label("pitch (rad)")
    return fig


def main():
    ap = argparse.ArgumentParser(
        description="Plot the feasible cells of the C-space tables (dlc.cspace/1) like Fig. 4 of the "
                    "paper: one 3-D scatter (x, z, pitch) per contact mode. Each table is checked "
                    "(format, sizes, FNV-1a checksum) and a damaged one is refused.")
    ap.add_argument("cspace_dir", metavar="CSPACE_DIR", nargs="?", default=str(DEFAULT_DIR),
                    help="directory holding four_feet.yaml, rear_pair.yaml, front_pair.yaml "
                         "(default: library_data/cspace/mini_cheetah of this repository)")
    ap.add_argument("-o", "--out", metavar="OUT.png", default="cspace.png",
                    help="output picture (default: cspace.png in the current directory)")
    ap.add_argument("--modes", default=",".join(MODES),
                    help="comma-separated contact modes to draw (default %(default)s)")
    ap.add_argument("--max-points", type=int, default=30000,
                    help="random subsample of feasible cells drawn per mode, 0 = all (default %(default)s)")
    ap.add_argument("--seed", type=int, default=0, help="subsampling seed (default %(default)s)")
    ap.add_argument("--elev", type=float, default=22.0, help="view elevation, degrees (default %(default)s)")
    ap.add_argument("--azim", type=float, default=-58.0, help="view azimuth, degrees (default %(default)s)")
    ap.add_argument("--dpi", type=int, default=plotutil.DEFAULT_DPI, help="resolution (default %(default)s)")
    args = ap.parse_args()
    if args.max_points < 0:
        ap.error("--max-points must be >= 0")

    directory = Path(args.cspace_dir)
    if not directory.is_dir():
        fail(directory, "no such C-space directory")
    modes = [m.strip() for m in args.modes.split(",") if m.strip()]
    if not modes:
        ap.error("--modes is empty")
    tables = []
    for mode in modes:
        path = directory / (mode + ".yaml")
        doc, box, cells, grid = load_table(path)
        if "mode" in doc and doc["mode"] != mode:
            fail(path, "mode field {!r} does not match the file name".format(doc["mode"]))
        tables.append({"mode": mode, "box": box, "cells": cells, "grid": grid})

    out = Path(args.out)
    plotutil.save_figure(make_figure(tables, args.max_points, args.seed, args.elev, args.azim), out, dpi=args.dpi,
                          palette=True)
    print("wrote {}".format(out))
    return 0


if __name__ == "__main__":
    plotutil.run_main("plot_cspace.py", main)
