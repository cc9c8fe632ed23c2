#!/usr/bin/env python3
"""Latency histogram of a dlc_replay run: plot_replay.py replay.csv latency_histogram.png"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: plot_replay.py replay.csv out.png")
    rows = [r for r in csv.DictReader(open(sys.argv[1])) if r["complete"] == "1"]
    if not rows:
        sys.exit("no answered requests")
    latency = [float(r["latency_ms"]) for r in rows]
    solve = [float(r["solve_ms"]) for r in rows]
    transport = [float(r["transport_ms"]) for r in rows]
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    bins = 30
    ax[0].hist(latency, bins=bins, alpha=0.7, label="round trip")
    ax[0].hist(solve, bins=bins, alpha=0.7, label="server solve")
    ax[0].set_xlabel("ms")
    ax[0].set_ylabel("requests")
    ax[0].set_title(f"latency of {len(rows)} requests")
    ax[0].legend()
    ax[1].hist(transport, bins=bins, color="tab:green")
    ax[1].set_xlabel("ms")
    ax[1].set_title("transport + service (round trip - solve - queue)")
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=110)


if __name__ == "__main__":
    main()
