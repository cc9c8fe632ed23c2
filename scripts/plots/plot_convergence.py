#!/usr/bin/python3
"""Plot DE convergence (best fitness per generation) like Fig. 5b of the paper.

Input: the convergence.csv written by dlc_bench (columns motion,config,generation,best_fitness;
other columns are ignored).  One subplot per motion, one line per configuration, log y axis,
the feasibility threshold (fitness < 1 means feasible) as a horizontal line.  Motions and
configurations are taken from the file in order of first appearance; if a (motion, config)
pair holds several runs (its generation counter starts again), each run is drawn.
"""

import argparse
import csv
import io
import math
import sys
from collections import OrderedDict
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import plotutil  # noqa: E402  (Agg backend, errors, atomic save)
from plotutil import fail, plt  # noqa: E402

from matplotlib.lines import Line2D  # noqa: E402

COLUMNS = ("motion", "config", "generation", "best_fitness")
FEASIBLE_BELOW = 1.0


def load_convergence(path):
    """{motion: {config: [[(generation, fitness), ...] per run]}} in order of appearance."""
    text = plotutil.read_text(path, "convergence CSV")
    reader = csv.DictReader(io.StringIO(text))
    if reader.fieldnames is None:
        fail(path, "empty file, expected a header line {}".format(",".join(COLUMNS)))
    header = [h.strip() for h in reader.fieldnames]
    missing = [c for c in COLUMNS if c not in header]
    if missing:
        fail(path, "header lacks column(s) {} (has: {})".format(", ".join(missing), ",".join(header)))
    reader.fieldnames = header
    data = OrderedDict()
    rows = 0
    for row in reader:
        line = reader.line_num
        if all((v is None or not v.strip()) for v in row.values()):
            continue  # blank line
        if None in row or any(row.get(c) is None for c in COLUMNS):
            fail(path, "line {}: expected {} fields".format(line, len(header)))
        motion, config = row["motion"].strip(), row["config"].strip()
        if not motion or not config:
            fail(path, "line {}: empty motion or config".format(line))
        try:
            gen = int(row["generation"])
        except ValueError:
            fail(path, "line {}: generation {!r} is not an integer".format(line, row["generation"]))
        try:
            fit = float(row["best_fitness"])
        except ValueError:
            fail(path, "line {}: best_fitness {!r} is not a number".format(line, row["best_fitness"]))
        if math.isnan(fit):
            fail(path, "line {}: best_fitness is NaN".format(line))
        runs = data.setdefault(motion, OrderedDict()).setdefault(config, [])
        if not runs or gen <= runs[-1][-1][0]:
            runs.append([])  # a generation counter that does not increase starts a new run
        runs[-1].append((gen, fit))
        rows += 1
    if rows == 0:
        fail(path, "no data rows after the header")
    return data


def make_figure(data, ncols, title):
    motions = list(data)
    configs = []
    for per_motion in data.values():
        for c in per_motion:
            if c not in configs:
                configs.append(c)
    cmap = plt.get_cmap("tab10")
    color = {c: cmap(i % 10) for i, c in enumerate(configs)}

    ncols = max(1, min(ncols, len(motions)))
    nrows = int(math.ceil(len(motions) / ncols))
    fig, axes = plt.subplots(nrows, ncols, figsize=(5.6 * ncols, 3.6 * nrows + 0.8), squeeze=False)
    skipped = 0
    for k, motion in enumerate(motions):
        ax = axes[k // ncols][k % ncols]
        for config, runs in data[motion].items():
            for run in runs:
                pts = [(g, f) for g, f in run if f > 0]  # a log axis cannot show f <= 0
                skipped += len(run) - len(pts)
                if not pts:
                    continue
                g, f = zip(*pts)
                ax.step(g, f, where="post", color=color[config], lw=1.6, alpha=1.0 if len(runs) == 1 else 0.5)
                hit = next((i for i, v in enumerate(f) if v < FEASIBLE_BELOW), None)
                if hit is not None:  # first feasible generation
                    ax.plot(g[hit], f[hit], "o", ms=5, color=color[config], mec="black", mew=0.6, zorder=5)
                else:  # never feasible: mark the end of the run
                    ax.plot(g[-1], f[-1], "x", ms=7, mew=1.8, color=color[config], zorder=5)
        positive = [f for runs in data[motion].values() for run in runs for _, f in run if f > 0]
        y0 = min(positive + [FEASIBLE_BELOW]) * 0.5
        y1 = max(positive + [FEASIBLE_BELOW]) * 3.0
        ax.set_yscale("log")
        ax.set_ylim(y0, y1)
        ax.axhline(FEASIBLE_BELOW, color="black", ls="--", lw=1.1)
        ax.axhspan(y0, FEASIBLE_BELOW, color="#2f855a", alpha=0.10, lw=0)
        ax.set_title(motion, fontsize=11)
        ax.set_xlabel("generation")
        ax.set_ylabel("best fitness")
        ax.grid(alpha=0.3, which="major")
        ax.grid(alpha=0.07, which="minor")
        ax.set_xlim(left=0)
    for k in range(len(motions), nrows * ncols):
        axes[k // ncols][k % ncols].set_visible(False)

    handles = [Line2D([], [], color=color[c], lw=2, label=c) for c in configs]
    handles += [
        Line2D([], [], color="black", ls="--", lw=1.1, label="feasibility threshold (fitness < 1)"),
        Line2D([], [], ls="", marker="o", color="grey", mec="black", mew=0.6, label="first feasible generation"),
        Line2D([], [], ls="", marker="x", color="grey", mew=1.8, label="run ended infeasible"),
    ]
    fig.legend(handles=handles, loc="lower center", ncol=min(len(handles), 6), fontsize=9, frameon=False)
    fig.suptitle(title, fontsize=12)
    bottom = 0.45 / fig.get_size_inches()[1]
    fig.tight_layout(rect=(0, bottom, 1, 0.97))
    if skipped:
        print("plot_convergence.py: warning: {} non-positive fitness values not shown on the log axis"
              .format(skipped), file=sys.stderr)
    return fig


def main():
    ap = argparse.ArgumentParser(
        description="Plot DE convergence from dlc_bench's convergence.csv (columns motion,config,"
                    "generation,best_fitness) like Fig. 5b of the paper: best fitness per generation "
                    "on a log axis, one subplot per motion, one line per configuration, with the "
                    "feasibility threshold (fitness < 1).")
    ap.add_argument("csv", metavar="CONVERGENCE.csv", help="e.g. build/bench/convergence.csv")
    ap.add_argument("-o", "--out", metavar="OUT.png",
                    help="output picture (default: the csv's path with .png instead of .csv)")
    ap.add_argument("--cols", type=int, default=2, help="subplots per row (default %(default)s)")
    ap.add_argument("--title", default="DE convergence: best fitness per generation",
                    help="figure title (default: %(default)r)")
    ap.add_argument("--dpi", type=int, default=plotutil.DEFAULT_DPI, help="resolution (default %(default)s)")
    args = ap.parse_args()

    data = load_convergence(args.csv)
    out = Path(args.out) if args.out else Path(args.csv).with_suffix(".png")
    if out.resolve() == Path(args.csv).resolve():
        fail(out, "output would overwrite the input")
    plotutil.save_figure(make_figure(data, args.cols, args.title), out, dpi=args.dpi)
    print("wrote {}".format(out))
    return 0


if __name__ == "__main__":
    plotutil.run_main("plot_convergence.py", main)
