#!/usr/bin/env python3
"""Latency CDFs of a dlc_replay run: plot_replay.py REPLAY.csv OUT.png

dlc_replay runs it on DIR/replay.csv and writes DIR/latency_cdf.png (the name dlc_replay
gives it). Two panels of empirical cumulative distributions, one curve per trajectory encoding
of the CSV's `encoding` column (compact, samples; `dlc_replay --encoding both` sends each
request with both), on a log time axis:
  (a) the round trip (latency_ms) and the server's solve time (solve_ms);
  (b) the time outside the solver: transport + client (network_ms, round trip - server time)
      and the server's encoding (encode_ms, server time - solve - queue).
Only answered plans are drawn; refused requests (STATUS_BAD_REQUEST, no plan, solve time 0) and
requests without an answer are counted in the title (with none answered, the panels say so).
Times below FLOOR_MS are drawn at FLOOR_MS (a log axis has no 0). A missing or malformed CSV, or
one without requests: one line naming it, exit status 2.
"""
import csv
import io
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "plots"))
import plotutil  # noqa: E402  (headless matplotlib, errors naming the file, atomic PNG)
from plotutil import plt  # noqa: E402
from matplotlib import ticker  # noqa: E402

FLOOR_MS = 1e-3
COLUMNS = ("complete", "status", "latency_ms", "solve_ms", "network_ms", "encode_ms")
# Fixed colours, so compact and samples look the same in every picture.
COLOURS = {"compact": "tab:blue", "samples": "tab:orange"}


def read_rows(path):
    text = plotutil.read_text(path, "replay CSV")
    reader = csv.DictReader(io.StringIO(text))
    missing = [c for c in COLUMNS if c not in (reader.fieldnames or [])]
    if missing:
        plotutil.fail(path, "not a dlc_replay CSV: no column %s" % ", ".join(missing))
    rows = list(reader)
    for n, r in enumerate(rows, start=2):
        try:
            for c in COLUMNS[2:]:
                r[c] = float(r[c])
        except (TypeError, ValueError):
            plotutil.fail(path, "line %d: a time that is not a number" % n)
    return rows


def cdf(ax, values, colour, style, label):
    """Draws the curve; returns how many values were below FLOOR_MS."""
    xs = sorted(max(v, FLOOR_MS) for v in values)
    n = len(xs)
    # A step per request: the share of the encoding's plans answered within x, from 0 at the
    # fastest (so that a single request is drawn too).
    ax.step([xs[0]] + xs, [0.0] + [(k + 1) / n for k in range(n)], where="post", color=colour,
            linestyle=style, label=label)
    return sum(1 for v in values if v < FLOOR_MS)


def panel(ax, by_encoding, curves, title):
    floored = 0
    for encoding, rows in by_encoding.items():
        colour = COLOURS.get(encoding, None)
        for column, style, what in curves:
            floored += cdf(ax, [r[column] for r in rows], colour, style,
                           "%s, %s" % (what, encoding))
    for share in (0.5, 0.9, 0.99):  # the medians and the tails the summary quotes
        ax.axhline(share, color="0.8", linewidth=0.8, zorder=0)
    ax.set_xscale("log")
    # Ticks at 1, 2, 5 per decade, written as plain numbers: a plot over one decade has labels.
    ax.xaxis.set_major_locator(ticker.LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
    ax.xaxis.set_major_formatter(ticker.FuncFormatter(lambda x, _: "%g" % x))
    ax.xaxis.set_minor_formatter(ticker.NullFormatter())
    ax.set_ylim(0, 1.02)
    ax.set_xlabel("ms, log scale" + (" (%d times below %g ms drawn at %g)"
                                     % (floored, FLOOR_MS, FLOOR_MS) if floored else ""))
    ax.set_ylabel("share of plans answered within")
    ax.set_title(title)
    ax.grid(True, which="major", axis="x", color="0.9")
    if by_encoding:
        ax.legend(loc="lower right", fontsize="small")
    else:  # every request refused or unanswered: the picture says so rather than being absent
        ax.text(0.5, 0.5, "no answered plan", transform=ax.transAxes, ha="center")


def main():
    if len(sys.argv) == 2 and sys.argv[1] in ("-h", "--help"):
        print(__doc__.strip())
        return 0
    if len(sys.argv) != 3:
        print("usage: plot_replay.py REPLAY.csv OUT.png", file=sys.stderr)
        return 2
    path, out = sys.argv[1], sys.argv[2]
    rows = read_rows(path)
    answered = [r for r in rows if r["complete"] == "1"]
    plans = [r for r in answered if r["status"] != "STATUS_BAD_REQUEST"]
    if not rows:
        plotutil.fail(path, "no requests in the CSV")
    by_encoding = {}
    for r in plans:
        by_encoding.setdefault(r.get("encoding") or "unknown", []).append(r)
    by_encoding = dict(sorted(by_encoding.items()))
    counts = ", ".join("%d %s" % (len(v), k) for k, v in by_encoding.items())
    counts = " (%s)" % counts if counts else ""
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.5))
    panel(ax[0], by_encoding, [("latency_ms", "-", "round trip"), ("solve_ms", "--", "solve")],
          "(a) round trip and server solve time")
    panel(ax[1], by_encoding,
          [("network_ms", "-", "transport + client"), ("encode_ms", "--", "server encoding")],
          "(b) time outside the solver")
    fig.suptitle("%s: %d plans drawn%s; not drawn: %d refused, %d not answered"
                 % (os.path.join(*os.path.normpath(os.path.abspath(path)).split(os.sep)[-2:]),
                    len(plans), counts, len(answered) - len(plans),
                    len(rows) - len(answered)), fontsize="medium")
    fig.tight_layout()
    plotutil.save_figure(fig, out)
    return 0


if __name__ == "__main__":
    plotutil.run_main("plot_replay.py", main)
