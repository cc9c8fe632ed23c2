#!/usr/bin/python3
"""Plot one DLC jump plan (dlc.plan/2 or /1 JSON) like Fig. 7 of the paper.

Panels: (a) the trunk's path in the jump plane (along the jump and up; a side jump's plane is
coronal) with the body drawn every ~0.1 s in the terrain it jumps on (ground, desk or platform,
the wall of a window), and its angle about the plane axis over time (pitch, roll for coronal
motions, yaw for the yaw spin); (b) ground reaction forces of the front (FR) and rear (HR) legs,
left out when the file has none; (c) hip and knee angles of FR and HR; (d) hip and knee torques
of FR and HR with the torque limits.  The contact phases of the plan are shaded in every time
panel.  The plan format is described in docs/plan-format.md.
"""

import argparse
import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import plotutil  # noqa: E402  (Agg backend, errors, atomic save)
from plotutil import fail, plt  # noqa: E402

import numpy as np  # noqa: E402
from matplotlib.gridspec import GridSpec, GridSpecFromSubplotSpec  # noqa: E402
from matplotlib.patches import Patch, Polygon  # noqa: E402

SCHEMAS = ("dlc.plan/1", "dlc.plan/2")  # plan/2 names the trunk base_*, plan/1 com_*
BODY_LENGTH = 0.38  # m, drawn body rectangle
BODY_HEIGHT = 0.10  # m
BODY_EVERY = 0.1  # s between drawn bodies

LEGS = ["FR", "FL", "HR", "HL"]
FR, FL, HR = 0, 1, 2  # leg indices (front right, front left, hind right)
HIP, KNEE = 1, 2  # joint indices inside a leg (abad, hip, knee)

# Shading (light) and outline (dark) colour of each phase name; unknown names get grey.
PHASE_COLORS = {
    "four_contact": ("#cfe3f7", "#2b6cb0"),
    "four_contact_push": ("#fde2c4", "#c05621"),
    "rear_contact": ("#fde2c4", "#c05621"),
    "front_contact": ("#e6d8f5", "#6b46c1"),
    "flight": ("#d5f0d5", "#2f855a"),
}
OTHER_PHASE = ("#e2e2e2", "#555555")
LEG_COLORS = {FR: "#d62728", FL: "#2ca02c", HR: "#1f77b4"}
BODY_WIDTH = 0.20  # m, the body drawn in a coronal plane


def leg_pairs(plan):
    """The two legs standing for the two pairs the motion pushes with, and their names: front
    and rear in the sagittal plane, right and left in the coronal one (a side pair pushes)."""
    if plan["terrain"]["plane"] == "coronal":
        return ((FR, "right (FR)"), (FL, "left (FL)"))
    return ((FR, "front (FR)"), (HR, "rear (HR)"))


# ----------------------------------------------------------------------------- loading

def _array(path, value, shape, what):
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        fail(path, "{} is not an array of numbers".format(what))
    if a.shape != shape:
        fail(path, "{} has shape {}, expected {}".format(what, list(a.shape), list(shape)))
    return a


def _number(path, value, what):
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        fail(path, "{} is not a number".format(what))
    return float(value)


def load_plan(path):
    """Read and check a plan file; return a dict with numpy arrays. InputError on any problem."""
    doc = plotutil.read_json(path, "plan")
    if not isinstance(doc, dict):
        fail(path, "top level is not a JSON object")
    if doc.get("schema") not in SCHEMAS:
        fail(path, "schema is {!r}, expected one of {!r}".format(doc.get("schema"), SCHEMAS))
    pos_key, rpy_key = ("base_pos", "base_rpy") if doc["schema"] == "dlc.plan/2" else ("com_pos", "com_rpy")
    for key in ("motion", "target", "feasible", "phases", "robot", "samples"):
        if key not in doc:
            fail(path, "missing key '{}'".format(key))

    samples = doc["samples"]
    if not isinstance(samples, list) or len(samples) < 2:
        fail(path, "'samples' must be a list of at least 2 samples")
    n = len(samples)
    t = np.empty(n)
    pos = np.empty((n, 3))
    rpy = np.empty((n, 3))
    # Plan files written by dlc_client (received from dlc_server) carry no forces: the wire does
    # not send them. Then panel (b) says so instead of failing.
    has_grf = all(isinstance(s, dict) and "grf" in s for s in samples)
    grf = np.empty((n, 4, 3)) if has_grf else None
    q = np.empty((n, 12))
    tau = np.empty((n, 12))
    for i, s in enumerate(samples):
        where = "samples[{}]".format(i)
        if not isinstance(s, dict):
            fail(path, where + " is not an object")
        for key in ("t", pos_key, rpy_key, "q", "tau"):
            if key not in s:
                fail(path, "{} has no '{}'".format(where, key))
        t[i] = _number(path, s["t"], where + ".t")
        pos[i] = _array(path, s[pos_key], (3,), where + "." + pos_key)
        rpy[i] = _array(path, s[rpy_key], (3,), where + "." + rpy_key)
        if has_grf:
            grf[i] = _array(path, s["grf"], (4, 3), where + ".grf")
        q[i] = _array(path, s["q"], (12,), where + ".q")
        tau[i] = _array(path, s["tau"], (12,), where + ".tau")
    if np.any(np.diff(t) <= 0):
        fail(path, "sample times are not increasing")

    phases = []
    if not isinstance(doc["phases"], list):
        fail(path, "'phases' is not a list")
    for i, ph in enumerate(doc["phases"]):
        where = "phases[{}]".format(i)
        if not isinstance(ph, dict) or not isinstance(ph.get("name"), str):
            fail(path, where + " is not an object with a 'name'")
        start = _number(path, ph.get("start"), where + ".start")
        end = _number(path, ph.get("end"), where + ".end")
        if end < start:
            fail(path, where + " ends before it starts")
        phases.append((ph["name"], start, end))

    robot = doc["robot"]
    if not isinstance(robot, dict) or "torque_limits" not in robot:
        fail(path, "'robot' has no 'torque_limits'")
    tau_lim = _array(path, robot["torque_limits"], (3,), "robot.torque_limits")

    target = doc["target"]
    if not isinstance(target, dict):
        fail(path, "'target' is not an object")
    stats = doc.get("stats") if isinstance(doc.get("stats"), dict) else {}
    terrain = load_terrain(path, doc.get("terrain"))
    return {
        "terrain": terrain,
        "motion": str(doc["motion"]),
        "target": target,
        "feasible": bool(doc["feasible"]),
        "violated": doc.get("violated_group"),
        "fitness": doc.get("fitness"),
        "energy": doc.get("energy"),
        "solve_ms": stats.get("solve_ms"),
        "phases": phases,
        "tau_lim": tau_lim,
        "t": t, "pos": pos, "rpy": rpy, "grf": grf, "q": q, "tau": tau,
    }


def load_terrain(path, t):
    """The plan's terrain (flat ground along +x when absent) with the plane's direction."""
    out = {"plane": "sagittal", "direction": (1.0, 0.0), "ground_start": 0.0, "ground_land": 0.0,
           "edge": None, "land_side": 1, "obstacles": []}
    if t is None:
        return out
    if not isinstance(t, dict):
        fail(path, "'terrain' is not an object")
    out["plane"] = str(t.get("plane", "sagittal"))
    if "direction" in t:
        d = _array(path, t["direction"], (2,), "terrain.direction")
        out["direction"] = (float(d[0]), float(d[1]))
    for key in ("ground_start", "ground_land"):
        if t.get(key) is not None:
            out[key] = _number(path, t[key], "terrain." + key)
    if t.get("edge") is not None:
        out["edge"] = _number(path, t["edge"], "terrain.edge")
    if t.get("land_side") is not None:
        out["land_side"] = 1 if _number(path, t["land_side"], "terrain.land_side") >= 0 else -1
    for i, o in enumerate(t.get("obstacles") or []):
        u = _array(path, o.get("u") if isinstance(o, dict) else None, (2,), "terrain.obstacles[{}].u".format(i))
        z = _array(path, o.get("z") if isinstance(o, dict) else None, (2,), "terrain.obstacles[{}].z".format(i))
        out["obstacles"].append((u, z))
    return out


# ----------------------------------------------------------------------------- drawing

def plane_view(plan):
    """The path along the jump plane: u (m), z (m), the angle drawn in that plane and its name."""
    tr = plan["terrain"]
    dx, dy = tr["direction"]
    u = plan["pos"][:, 0] * dx + plan["pos"][:, 1] * dy
    z = plan["pos"][:, 2]
    if tr["plane"] == "coronal":
        # u is the body's side the robot jumps to: a positive roll lowers the right side, which is
        # +u when the direction is -y.
        sign = -1.0 if dy >= 0 else 1.0
        return u, z, sign * plan["rpy"][:, 0], "roll", sign
    return u, z, plan["rpy"][:, 1], "pitch", 1.0


def attitude_of(plan):
    """The angle the attitude panel shows: about the plane axis, or yaw for a vertical axis."""
    if plan["terrain"]["plane"] == "3d":
        return plan["rpy"][:, 2], "yaw", "yaw"
    if plan["terrain"]["plane"] == "coronal":
        return plan["rpy"][:, 0], "roll", "roll"
    return plan["rpy"][:, 1], "pitch", "pitch"


def target_in_plane(plan):
    tg, tr = plan["target"], plan["terrain"]
    number = lambda v: isinstance(v, (int, float)) and not isinstance(v, bool)  # noqa: E731
    if not all(number(tg.get(k)) for k in ("x", "y", "z")):
        return None
    dx, dy = tr["direction"]
    u = tg["x"] * dx + tg["y"] * dy
    _, _, _, name, sign = plane_view(plan)
    angle = sign * tg["roll"] if name == "roll" else tg.get("pitch", 0.0)
    return u, tg["z"], angle if number(angle) else 0.0


def draw_terrain(ax, terrain, u0, u1):
    """Ground (with a desk or platform step) and obstacles, in the jump plane."""
    soil = "#8a6a3f"
    g0, g1, edge, side = (terrain["ground_start"], terrain["ground_land"], terrain["edge"],
                          terrain["land_side"])
    bottom = min(g0, g1) - 0.5
    if edge is None or g0 == g1:
        ax.fill_between([u0 - 1, u1 + 1], bottom, g0, color=soil, alpha=0.35, lw=0, zorder=1)
        ax.plot([u0 - 1, u1 + 1], [g0, g0], color=soil, lw=2.0, zorder=1)
    else:
        start_span = (u0 - 1, edge) if side > 0 else (edge, u1 + 1)
        land_span = (edge, u1 + 1) if side > 0 else (u0 - 1, edge)
        for (a, b), g in ((start_span, g0), (land_span, g1)):
            ax.fill_between([a, b], bottom, g, color=soil, alpha=0.35, lw=0, zorder=1)
            ax.plot([a, b], [g, g], color=soil, lw=2.0, zorder=1)
        ax.plot([edge, edge], [g0, g1], color=soil, lw=2.0, zorder=1)
    for u, z in terrain["obstacles"]:
        ax.add_patch(Polygon([(u[0], z[0]), (u[1], z[0]), (u[1], z[1]), (u[0], z[1])], closed=True,
                             fc="#9a9a9a", ec="#4a4a4a", lw=1.0, alpha=0.8, zorder=1))


def phase_color(name, dark=False):
    return PHASE_COLORS.get(name, OTHER_PHASE)[1 if dark else 0]


def phase_at(phases, t):
    for name, start, end in phases:
        if start <= t <= end:
            return name
    return None


def shade_phases(ax, phases):
    for name, start, end in phases:
        ax.axvspan(start, end, color=phase_color(name), alpha=0.7, lw=0, zorder=0)


def body_outline(x, z, pitch, length=BODY_LENGTH):
    """Corners of the body rectangle in the plane (angle positive front or right side down)."""
    c, s = math.cos(pitch), math.sin(pitch)
    fwd = np.array([c, -s])  # body x axis seen in the x-z plane
    up = np.array([s, c])  # body z axis
    hl, hh = length / 2, BODY_HEIGHT / 2
    centre = np.array([x, z])
    return np.array([centre + a * hl * fwd + b * hh * up for a, b in ((1, 1), (1, -1), (-1, -1), (-1, 1))])


def body_length(plan):
    return BODY_WIDTH if plan["terrain"]["plane"] == "coronal" else BODY_LENGTH


def fmt_target(target):
    """The target's fields that are set (x and z always; y, angles and apex when not zero)."""
    parts = []
    for key, unit in (("x", "m"), ("y", "m"), ("z", "m"), ("roll", "rad"), ("pitch", "rad"),
                      ("yaw", "rad"), ("apex", "m")):
        v = target.get(key)
        if isinstance(v, (int, float)) and not isinstance(v, bool) and (key in "xz" or v != 0):
            parts.append("{}={:.2f} {}".format(key, v, unit))
    return ", ".join(parts)


def path_limits(plan):
    """u and z limits that hold the path, the drawn bodies, the target body and the ground."""
    u, z, _, _, _ = plane_view(plan)
    tg = target_in_plane(plan)
    us = np.concatenate([u, [tg[0]] if tg else []])
    zs = np.concatenate([z, [tg[1]] if tg else []])
    tr = plan["terrain"]
    m = BODY_LENGTH / 2 + 0.05
    low = min(tr["ground_start"], tr["ground_land"]) - 0.03
    return us.min() - m, us.max() + m, low, zs.max() + m


def plot_path(ax, plan):
    t = plan["t"]
    x, z, pitch, angle_name, _ = plane_view(plan)
    # bodies every BODY_EVERY s, plus the touchdown pose
    times = list(np.arange(0.0, t[-1] - 0.5 * BODY_EVERY, BODY_EVERY)) + [t[-1]]
    idx = sorted({int(np.argmin(np.abs(t - tb))) for tb in times})
    for k in idx:
        name = phase_at(plan["phases"], t[k])
        edge = phase_color(name, dark=True)
        length = body_length(plan)
        if plan["terrain"]["plane"] == "3d":  # seen from the side, a yawing body shortens
            yaw = plan["rpy"][k, 2]
            length = BODY_LENGTH * abs(math.cos(yaw)) + BODY_WIDTH * abs(math.sin(yaw))
        corners = body_outline(x[k], z[k], pitch[k], length)
        ax.add_patch(Polygon(corners, closed=True, fill=True, fc=phase_color(name), ec=edge,
                             lw=1.2, alpha=0.55, zorder=2))
        nose = (corners[0] + corners[1]) / 2  # middle of the front edge
        ax.plot([x[k], nose[0]], [z[k], nose[1]], color=edge, lw=1.0, zorder=3)
        ax.plot(*nose, marker="o", ms=3.5, color=edge, zorder=3)
    ax.plot(x, z, color="black", lw=1.4, zorder=4, label="trunk path")
    ax.plot(x[0], z[0], "ks", ms=5, zorder=5, label="start")
    tg = target_in_plane(plan)
    if tg:
        corners = body_outline(tg[0], tg[1], tg[2], body_length(plan))
        ax.add_patch(Polygon(corners, closed=True, fill=False, ec="black", ls="--", lw=1.0, zorder=5))
        ax.plot(tg[0], tg[1], "kx", ms=7, mew=1.8, zorder=5, label="target (dashed body)")
    # equal scales: widen x (about its centre) or raise the top of z until the limits have the
    # aspect of the axes box, so that nothing is cut off and the box is filled
    x0, x1, z0, z1 = path_limits(plan)
    fig_w, fig_h = ax.figure.get_size_inches()
    box = ax.get_position()
    ratio = (box.width * fig_w) / (box.height * fig_h)
    if (x1 - x0) / (z1 - z0) < ratio:
        half = 0.5 * (z1 - z0) * ratio
        xc = 0.5 * (x0 + x1)
        x0, x1 = xc - half, xc + half
    else:
        z1 = z0 + (x1 - x0) / ratio
    draw_terrain(ax, plan["terrain"], x0, x1)
    ax.set_xlim(x0, x1)
    ax.set_ylim(z0, z1)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel(axis_label(plan["terrain"]))
    ax.set_ylabel("z (m)")
    side = "side" if angle_name == "roll" else "nose"
    ax.set_title("(a) trunk path, body every {:.1f} s (dot = {})".format(BODY_EVERY, side),
                 fontsize=10)
    ax.legend(loc="best", fontsize=7.5, framealpha=0.85)
    ax.grid(alpha=0.3)


def axis_label(terrain):
    dx, dy = terrain["direction"]
    if terrain["plane"] == "coronal":
        return "{}y (m), sideways".format("-" if dy < 0 else "")
    if abs(dy) < 1e-9:
        return "x (m)"
    return "along the jump, heading {:.2f} rad (m)".format(math.atan2(dy, dx))


def plot_pitch(ax, plan):
    shade_phases(ax, plan["phases"])
    angle, name, key = attitude_of(plan)
    ax.plot(plan["t"], angle, color="black", lw=1.3)
    tp = plan["target"].get(key)
    if isinstance(tp, (int, float)):
        ax.axhline(tp, color="black", ls=":", lw=1.0)
    hint = {"pitch": "+ nose-down", "roll": "+ right side down", "yaw": "+ to the left"}[name]
    ax.set_ylabel("{} (rad)\n{}".format(name, hint), fontsize=9)
    ax.set_xlabel("t (s)")
    ax.grid(alpha=0.3)


def plot_grf(ax, plan):
    shade_phases(ax, plan["phases"])
    t, grf = plan["t"], plan["grf"]
    if grf is None:
        ax.text(0.5, 0.5, "no ground reaction forces in this plan file\n"
                "(received from dlc_server: the wire does not carry them)",
                ha="center", va="center", transform=ax.transAxes, fontsize=9, color="#555555")
        ax.set_title("(b) ground reaction force", fontsize=10)
        return
    dx, dy = plan["terrain"]["direction"]
    for leg, pair in leg_pairs(plan):
        along = grf[:, leg, 0] * dx + grf[:, leg, 1] * dy  # the push along the jump plane
        ax.plot(t, grf[:, leg, 2], color=LEG_COLORS[leg], lw=1.5, label=pair + " $f_z$")
        ax.plot(t, along, color=LEG_COLORS[leg], lw=1.2, ls="--", label=pair + " $f_u$ (along)")
    ax.axhline(0.0, color="black", lw=0.6)
    ax.set_ylabel("force per foot (N)")
    ax.set_title("(b) ground reaction force per foot", fontsize=10)
    ax.legend(loc="best", fontsize=7.5, ncol=2, framealpha=0.85)
    ax.grid(alpha=0.3)


def plot_joints(ax, plan, data, title, ylabel, limits=None):
    shade_phases(ax, plan["phases"])
    t = plan["t"]
    styles = {HIP: ("hip", "-"), KNEE: ("knee", "--")}
    for leg, _ in leg_pairs(plan):
        for j, (jname, ls) in styles.items():
            ax.plot(t, data[:, 3 * leg + j], color=LEG_COLORS[leg], ls=ls, lw=1.4,
                    label="{} {}".format(LEGS[leg], jname))
    if limits is not None:
        for j, (jname, _) in styles.items():
            for sign in (1, -1):
                ax.axhline(sign * limits[j], color="#444444", ls=(0, (5, 3)) if j == HIP else (0, (2, 2)),
                           lw=1.0, label="±{} limit {:g} N·m".format(jname, limits[j]) if sign > 0 else None)
        lim = max(limits[HIP], limits[KNEE])
        ax.set_ylim(-1.12 * lim, 1.6 * lim)  # room for the legend above the upper limit
    ax.set_title(title, fontsize=10)
    ax.set_ylabel(ylabel)
    ax.set_xlabel("t (s)")
    ax.legend(loc="upper left" if limits is not None else "best", fontsize=7.5,
              ncol=3 if limits is not None else 2, framealpha=0.85)
    ax.grid(alpha=0.3)


def make_figure(plan):
    fig = plt.figure(figsize=(13, 10))
    gs = GridSpec(2, 2, figure=fig, height_ratios=[1.3, 1], hspace=0.27, wspace=0.2,
                  left=0.06, right=0.985, top=0.905, bottom=0.09)
    x0, x1, z0, z1 = path_limits(plan)
    if (x1 - x0) / (z1 - z0) >= 1.3:  # wide path (front jump): pitch panel below it
        gs_a = GridSpecFromSubplotSpec(2, 1, subplot_spec=gs[0, 0], height_ratios=[3.3, 1], hspace=0.36)
    else:  # tall path (backflip, vertical jump): pitch panel beside it, the path gets the height
        gs_a = GridSpecFromSubplotSpec(1, 2, subplot_spec=gs[0, 0], width_ratios=[1.5, 1], wspace=0.42)
    if plan["grf"] is None:  # no forces in the file (received over the wire): no panel (b)
        gs_a = GridSpecFromSubplotSpec(1, 1, subplot_spec=gs[0, 0])
    ax_path = fig.add_subplot(gs_a[0])
    ax_pitch = fig.add_subplot(gs[0, 1] if plan["grf"] is None else gs_a[1])
    ax_grf = None if plan["grf"] is None else fig.add_subplot(gs[0, 1], sharex=ax_pitch)
    ax_q = fig.add_subplot(gs[1, 0], sharex=ax_pitch)
    ax_tau = fig.add_subplot(gs[1, 1], sharex=ax_pitch)

    plot_path(ax_path, plan)
    plot_pitch(ax_pitch, plan)
    if ax_grf is not None:
        plot_grf(ax_grf, plan)
    plot_joints(ax_q, plan, plan["q"], "(c) joint angles", "angle (rad)")
    plot_joints(ax_tau, plan, plan["tau"], "(d) joint torques, limits dashed", "torque (N·m)",
                limits=plan["tau_lim"])
    ax_pitch.set_xlim(plan["t"][0], plan["t"][-1])

    status = "feasible" if plan["feasible"] else "INFEASIBLE ({})".format(plan["violated"] or "?")
    solve = plan["solve_ms"]
    solve = "{:.0f} ms".format(solve) if isinstance(solve, (int, float)) else "n/a"
    extra = []
    if isinstance(plan["fitness"], (int, float)):
        extra.append("fitness {:.3g}".format(plan["fitness"]))
    if isinstance(plan["energy"], (int, float)):
        extra.append("energy {:.1f} J".format(plan["energy"]))
    fig.suptitle("{}   target {}\n{}, solve {}, {}, touchdown at {:.3f} s".format(
        plan["motion"], fmt_target(plan["target"]), status, solve, ", ".join(extra), plan["t"][-1]),
        fontsize=12, color="black" if plan["feasible"] else "#b00000")

    names = []
    for name, _, _ in plan["phases"]:
        if name not in names:
            names.append(name)
    handles = [Patch(fc=phase_color(n), ec=phase_color(n, dark=True), label=n.replace("_", " ")) for n in names]
    fig.legend(handles=handles, loc="lower center", ncol=len(handles), fontsize=9.5,
               title="contact phase (shaded in time panels; body colour in (a))", title_fontsize=9,
               frameon=False, bbox_to_anchor=(0.5, 0.0))
    return fig


def main():
    ap = argparse.ArgumentParser(
        description="Plot a DLC jump plan (dlc.plan/2 or /1 JSON, see docs/plan-format.md) like Fig. 7 of "
                    "the paper: CoM path and pitch, ground reaction forces, joint angles and joint "
                    "torques, with the contact phases shaded.")
    ap.add_argument("plan", metavar="PLAN.json", help="plan file written by dlc_plan --out or dlc_demo")
    ap.add_argument("-o", "--out", metavar="OUT.png",
                    help="output picture (default: the plan's path with .png instead of .json)")
    ap.add_argument("--dpi", type=int, default=plotutil.DEFAULT_DPI, help="resolution (default %(default)s)")
    args = ap.parse_args()

    plan = load_plan(args.plan)
    out = Path(args.out) if args.out else Path(args.plan).with_suffix(".png")
    if out.resolve() == Path(args.plan).resolve():
        fail(out, "output would overwrite the input")
    plotutil.save_figure(make_figure(plan), out, dpi=args.dpi)
    print("wrote {}".format(out))
    return 0


if __name__ == "__main__":
    plotutil.run_main("plot_plan.py", main)
