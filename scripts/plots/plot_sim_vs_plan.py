#!/usr/bin/python3
"""Planned against simulated: the trunk's path and attitude of one jump over time.

Reads a plan file (dlc.plan/2 or /1) and the result.json that `dlc_sim run PLAN --out DIR` wrote
for it. Panels: (a) the trunk's path in the jump plane, planned and simulated, in the terrain,
with the target, the touchdowns and the landing error written on it; (b) the trunk's height and
(c) its angle about the plane axis (pitch, roll, or yaw for the yaw spin) over time, both
touchdowns marked.
"""

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import plotutil  # noqa: E402  (Agg backend, errors, atomic save)
from plotutil import fail, plt  # noqa: E402

import numpy as np  # noqa: E402

import plot_plan  # noqa: E402  (the plan loader, the plane view and the terrain)

PLAN_COLOR = "#1f4e99"
SIM_COLOR = "#d62728"


def load_result(path):
    """The simulator's result.json: its logged trunk states and the touchdown."""
    doc = plotutil.read_json(path, "simulator result")
    if not isinstance(doc, dict) or not isinstance(doc.get("trajectory"), list):
        fail(path, "no 'trajectory' list (a result.json of dlc_sim run --out)")
    rows = doc["trajectory"]
    if len(rows) < 2:
        fail(path, "'trajectory' has fewer than 2 states")
    t = np.empty(len(rows))
    pos = np.empty((len(rows), 3))
    rpy = np.empty((len(rows), 3))
    for i, r in enumerate(rows):
        where = "trajectory[{}]".format(i)
        if not isinstance(r, dict):
            fail(path, where + " is not an object")
        t[i] = plot_plan._number(path, r.get("t"), where + ".t")
        pos[i] = plot_plan._array(path, r.get("base_pos"), (3,), where + ".base_pos")
        rpy[i] = plot_plan._array(path, r.get("base_rpy"), (3,), where + ".base_rpy")
    touchdown = doc.get("touchdown_time")
    return {"t": t, "pos": pos, "rpy": rpy,
            "touchdown": touchdown if isinstance(touchdown, (int, float)) and touchdown >= 0 else None,
            "landed": bool(doc.get("landed")), "verdict": str(doc.get("verdict", "")),
            "error": doc.get("landing_error"), "error_z": doc.get("landing_error_z")}


def in_plane(plan, pos, rpy):
    """u, z and the plane angle of trunk states, as plot_plan draws the plan's."""
    view = dict(plan, pos=pos, rpy=rpy)
    u, z, angle, _, _ = plot_plan.plane_view(view)
    attitude, name, _ = plot_plan.attitude_of(view)
    return u, z, angle, attitude, name


def make_figure(plan, sim):
    fig = plt.figure(figsize=(13, 8.5))
    gs = fig.add_gridspec(2, 2, width_ratios=[1.35, 1], hspace=0.32, wspace=0.2, left=0.07,
                          right=0.985, top=0.88, bottom=0.08)
    ax_path = fig.add_subplot(gs[:, 0])
    ax_z = fig.add_subplot(gs[0, 1])
    ax_att = fig.add_subplot(gs[1, 1], sharex=ax_z)

    pu, pz, _, patt, name = in_plane(plan, plan["pos"], plan["rpy"])
    su, sz, _, satt, _ = in_plane(plan, sim["pos"], sim["rpy"])
    # The simulator reports angles in (-pi, pi]; the plan's are unwrapped (a flip turns 2 pi).
    satt = np.unwrap(satt)
    satt += 2 * np.pi * np.round((patt[0] - satt[0]) / (2 * np.pi))
    planned_td = plan["t"][-1]
    # The simulated states up to one second after touchdown (the landing, not the standing).
    keep = sim["t"] <= (sim["touchdown"] if sim["touchdown"] is not None else planned_td) + 1.0
    x0, x1, z0, z1 = plot_plan.path_limits(plan)
    x0, x1 = min(x0, su[keep].min() - 0.1), max(x1, su[keep].max() + 0.1)
    z1 = max(z1, sz[keep].max() + 0.1)
    plot_plan.draw_terrain(ax_path, plan["terrain"], x0, x1)
    ax_path.plot(pu, pz, color=PLAN_COLOR, lw=2.0, label="planned")
    ax_path.plot(su[keep], sz[keep], color=SIM_COLOR, lw=1.6, ls="--", label="simulated")
    tg = plot_plan.target_in_plane(plan)
    if tg:
        ax_path.plot(tg[0], tg[1], "kx", ms=9, mew=2, label="target", zorder=5)
    ax_path.plot(pu[-1], pz[-1], "o", color=PLAN_COLOR, ms=7, label="planned touchdown", zorder=5)
    if sim["touchdown"] is not None:
        k = int(np.argmin(np.abs(sim["t"] - sim["touchdown"])))
        ax_path.plot(su[k], sz[k], "o", color=SIM_COLOR, ms=7, mfc="none", mew=2,
                     label="simulated touchdown", zorder=5)
    ax_path.set_xlim(x0, x1)
    ax_path.set_ylim(z0, z1)
    ax_path.set_aspect("equal", adjustable="box")
    ax_path.set_xlabel(plot_plan.axis_label(plan["terrain"]))
    ax_path.set_ylabel("z (m)")
    ax_path.set_title("(a) trunk path", fontsize=10)
    ax_path.grid(alpha=0.3)
    ax_path.legend(loc="upper left", fontsize=8, framealpha=0.9)
    if isinstance(sim["error"], (int, float)):
        ax_path.text(0.98, 0.03, "landing error {:.3f} m horizontal, {:+.3f} m height".format(
                         sim["error"], sim["error_z"] or 0.0),
                     transform=ax_path.transAxes, ha="right", va="bottom", fontsize=10,
                     bbox=dict(fc="white", ec="#888888", alpha=0.9))

    for ax, planned, simulated, label in ((ax_z, pz, sz, "trunk height z (m)"),
                                          (ax_att, patt, satt, "{} (rad)".format(name))):
        plot_plan.shade_phases(ax, plan["phases"])
        ax.plot(plan["t"], planned, color=PLAN_COLOR, lw=2.0, label="planned")
        ax.plot(sim["t"][keep], simulated[keep], color=SIM_COLOR, lw=1.4, ls="--", label="simulated")
        ax.axvline(planned_td, color=PLAN_COLOR, lw=1.0, ls=":", label="planned touchdown")
        if sim["touchdown"] is not None:
            ax.axvline(sim["touchdown"], color=SIM_COLOR, lw=1.0, ls=":", label="simulated touchdown")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    ax_z.set_title("(b) height over time (contact phases shaded)", fontsize=10)
    ax_att.set_title("(c) {} over time".format(name), fontsize=10)
    ax_att.set_xlabel("t (s)")
    ax_z.legend(loc="best", fontsize=7.5, framealpha=0.9)

    verdict = "landed" if sim["landed"] else "DID NOT LAND ({})".format(sim["verdict"] or "?")
    fig.suptitle("{}   target {}\nplanned against simulated: {}".format(
        plan["motion"], plot_plan.fmt_target(plan["target"]), verdict), fontsize=12,
        color="black" if sim["landed"] else "#b00000")
    return fig


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("plan", metavar="PLAN.json", help="plan file (dlc_plan --out, dlc_demo)")
    ap.add_argument("result", metavar="RESULT.json", help="dlc_sim run PLAN --out DIR: DIR/result.json")
    ap.add_argument("-o", "--out", metavar="OUT.png", required=True, help="output picture")
    ap.add_argument("--dpi", type=int, default=plotutil.DEFAULT_DPI, help="resolution (default %(default)s)")
    args = ap.parse_args()
    plan = plot_plan.load_plan(args.plan)
    sim = load_result(args.result)
    out = Path(args.out)
    if out.resolve() in (Path(args.plan).resolve(), Path(args.result).resolve()):
        fail(out, "output would overwrite an input")
    plotutil.save_figure(make_figure(plan, sim), out, dpi=args.dpi)
    print("wrote {}".format(out))
    return 0


if __name__ == "__main__":
    plotutil.run_main("plot_sim_vs_plan.py", main)
