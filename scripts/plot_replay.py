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
    network = [float(r["network_ms"]) for r in rows]
    encode = [float(r["encode_ms"]) for r in rows]
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    bins = 30
    ax[0].hist(latency, bins=bins, alpha=0.7, label="round trip")
    ax[0].hist(solve, bins=bins, alpha=0.7, label="server solve")
    ax[0].set_xlabel("ms")
    ax[0].set_ylabel("requests")
    ax[0].set_title(f"latency of {len(rows)} requests")
    ax[0].legend()
    ax[1].hist(network, bins=bins, alpha=0.7, color="tab:green",
               label="transport + client (round trip - server)")
    ax[1].hist(encode, bins=bins, alpha=0.7, color="tab:red",
               label="server encoding (server - solve - queue)")
    ax[1].set_xlabel("ms")
    ax[1].set_title("time outside the solver")
    ax[1].legend()
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=110)


if __name__ == "__main__":
    main()
