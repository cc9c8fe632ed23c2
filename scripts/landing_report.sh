#!/usr/bin/env bash
# Landing precision in MuJoCo on held-out targets, per motion: plans N seeded random targets per
# catalogue motion (dlc_plan --random-target K --seed K for K = FIRST .. FIRST+N-1, uniform over
# each motion's documented range; targets 1-80 were used for tuning, so FIRST defaults to 101),
# runs each in the simulator and writes docs/results/landing.md, stamped with the commit, date,
# machine and command. With BEFORE_BIN (a bin directory of an earlier build) and BEFORE_DATA (its
# library_data) the same targets are run with it too, and the table shows before -> after.
#   scripts/landing_report.sh [N=10] [OUT=docs/results/landing.md]
#   BEFORE_BIN=/path/to/old/bin BEFORE_DATA=/path/to/old/library_data scripts/landing_report.sh 10
# BEFORE_LABEL names the earlier build in the table's header (its commit). One build, a planner
# setting off against on:
#   BEFORE_PLAN_ARGS="--time-scale-steps 0" BEFORE_BIN=build/bin BEFORE_DATA=library_data \
#     scripts/landing_report.sh 15 docs/results/time_scaling.md
# The tuning targets instead of the held-out ones, with a controller option on trial:
#   FIRST=1 SIM_ARGS="--stance-com-kd 30" WORK=build/tuning scripts/landing_report.sh 8 build/tuning.md
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
n="${1:-10}"
out="${2:-docs/results/landing.md}"
first="${FIRST:-101}"
work="${WORK:-build/landing_report}"
mkdir -p "$work" "$(dirname "$out")"
motions="${MOTIONS:-$(build/bin/dlc_plan --list-motions)}"

# run LABEL BIN_DIR DATA_DIR: one line per jump in $work/LABEL.tsv (motion, k, landed, error,
# planned feasible, the simulator's smallest obstacle clearance or nan).
run() {
  local label="$1" bin="$2" data="$3" tsv="$work/$1.tsv"
  : >"$tsv"
  for motion in $motions; do
    for k in $(seq "$first" $((first + n - 1))); do
      local plan="$work/$label/${motion}_$k.json"
      mkdir -p "$work/$label"
      local plan_rc=0
      rm -f "$plan"  # (not --force: an earlier build's dlc_plan may not have it)
      local plan_args=()
      # PLAN_ARGS / BEFORE_PLAN_ARGS: extra dlc_plan options for this build's / the earlier
      # build's runs (a planner setting on trial: the same build twice, one setting each).
      if [ "$label" = after ] && [ -n "${PLAN_ARGS:-}" ]; then read -r -a plan_args <<<"$PLAN_ARGS"; fi
      if [ "$label" = before ] && [ -n "${BEFORE_PLAN_ARGS:-}" ]; then
        read -r -a plan_args <<<"$BEFORE_PLAN_ARGS"
      fi
      DLC_DATA_DIR="$data" "$bin/dlc_plan" --motion "$motion" --random-target "$k" --seed "$k" \
        ${plan_args[@]+"${plan_args[@]}"} --out "$plan" >/dev/null 2>&1 || plan_rc=$?
      if [ ! -s "$plan" ]; then
        printf '%s\t%s\tno-plan\tnan\tno\tnan\n' "$motion" "$k" >>"$tsv"
        printf '%s %-18s %3s no plan file (dlc_plan exit %s)\n' "$label" "$motion" "$k" "$plan_rc"
        continue
      fi
      local feasible=no
      [ "$plan_rc" = 0 ] && feasible=yes
      local result
      local sim_args=()
      # SIM_ARGS: extra dlc_sim run options for this build's runs (a controller setting on trial).
      if [ "$label" = after ] && [ -n "${SIM_ARGS:-}" ]; then read -r -a sim_args <<<"$SIM_ARGS"; fi
      result="$(DLC_DATA_DIR="$data" "$bin/dlc_sim" run "$plan" --frames 0 ${sim_args[@]+"${sim_args[@]}"} 2>&1 || true)"
      local verdict err clear hops
      verdict="$(grep '^landed' <<<"$result" | awk '{print $2}')"
      hops="$(grep '^hops' <<<"$result" | awk '{print $2}' || true)"
      [[ "$hops" =~ ^[0-9]+$ ]] || hops=nan
      err="$(grep '^landing error' <<<"$result" | awk '{print $3}')"
      clear="$(grep '^obstacle clear' <<<"$result" | awk '{print $3}' || true)"
      [[ "$clear" =~ ^-?[0-9.]+$ ]] || clear=nan
      printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$motion" "$k" "${verdict:-error}" "${err:-nan}" \
        "$feasible" "$clear" "$hops" >>"$tsv"
      printf '%s %-18s %3s planned %-3s landed %-4s error %s m  obstacle clearance %s m  hops %s\n' \
        "$label" "$motion" "$k" "$feasible" "${verdict:-?}" "${err:-?}" "$clear" "$hops"
    done
  done
}

# SKIP=after, SKIP=before or SKIP=both reuses those results already in $work (runs can be split,
# the table rewritten).
[ "${SKIP:-}" = after ] || [ "${SKIP:-}" = both ] || run after build/bin "$(pwd)/library_data"
if [ -n "${BEFORE_BIN:-}" ] && [ "${SKIP:-}" != before ] && [ "${SKIP:-}" != both ]; then
  run before "$BEFORE_BIN" "${BEFORE_DATA:?BEFORE_DATA must name the library_data of the earlier build}"
fi

commit="$(git rev-parse --short HEAD)$(git diff --quiet || echo '+uncommitted')"
python3 - "$work" "$out" "$commit" "$n" "$first" "${BEFORE_LABEL:-}" <<'EOF'
import csv, datetime, os, platform, statistics, subprocess, sys
work, out, commit, n, first, before_label = sys.argv[1:7]

def load(label):
    path = os.path.join(work, label + ".tsv")
    if not os.path.exists(path):
        return None
    rows = {}
    with open(path) as f:
        for fields in csv.reader(f, delimiter="\t"):
            # motion, k, landed, error[, planned feasible, obstacle clearance[, hops]] (older
            # runs: 4 or 6)
            motion, k, verdict, err = fields[:4]
            feasible = fields[4] if len(fields) > 4 else "?"
            clear = float(fields[5]) if len(fields) > 5 else float("nan")
            hops = float(fields[6]) if len(fields) > 6 else float("nan")
            rows.setdefault(motion, []).append((verdict, float(err), feasible, clear, hops))
    return rows

def stats(rows):
    landed = sum(1 for r in rows if r[0] == "yes")
    errs = [r[1] for r in rows if r[0] == "yes"]
    med = statistics.median(errs) if errs else float("nan")
    mx = max(errs) if errs else float("nan")
    planned = sum(1 for r in rows if r[2] == "yes")
    known = all(r[2] != "?" for r in rows)
    clears = [r[3] for r in rows if r[3] == r[3]]
    hopped = [r[4] for r in rows if r[4] == r[4]]
    return (landed, len(rows), med, mx, planned if known else None,
            min(clears) if clears else None,
            sum(1 for h in hopped if h > 0) if len(hopped) == len(rows) else None)

after, before = load("after"), load("before")
cpu = "?"
try:
    for line in open("/proc/cpuinfo"):
        if line.startswith("model name"):
            cpu = line.split(":", 1)[1].strip()
            break
except OSError:
    pass
lines = [
    "# Landing precision in MuJoCo (generated)",
    "",
    "Generated by `scripts/landing_report.sh %s` — do not edit by hand." % n,
    "",
    "* commit %s, %s UTC" % (commit, datetime.datetime.utcnow().strftime("%Y-%m-%d %H:%M")),
    "* machine: %s, %d cores, %s" % (platform.platform(), os.cpu_count(), cpu),
    "* targets: `dlc_plan --random-target K --seed K`, K = %s..%d per motion (held out: the "
    "controller and planner were tuned on 1-80), warm-started from the shipped library; each plan "
    "run by `dlc_sim run` with the default controller" % (first, int(first) + int(n) - 1),
    "* landing error: horizontal distance of the trunk from the target at touchdown, over the "
    "jumps that landed",
    "* planned: `dlc_plan` found a feasible plan (exit 0; else its best effort, exit 3, is run)",
    "* obstacle clearance: the smallest distance between the simulated robot's collision geoms and "
    "an obstacle over all of the motion's runs (`dlc_sim run`, \"obstacle clear.\"), — without "
    "obstacles",
]
lines.append("* hopped: jumps whose landing left the ground again for 30 ms or more before it "
             "settled (`dlc_sim run`, \"hops\")")
if os.environ.get("PLAN_ARGS"):
    lines.append("* this build's plans with `dlc_plan %s`" % os.environ["PLAN_ARGS"])
if os.environ.get("BEFORE_PLAN_ARGS"):
    lines.append("* the earlier build's plans with `dlc_plan %s`" % os.environ["BEFORE_PLAN_ARGS"])
if os.environ.get("SIM_ARGS"):
    lines.append("* this build's runs with `dlc_sim run %s`" % os.environ["SIM_ARGS"])
if first != "101":
    lines.append("* K from %s: not the held-out targets" % first)
if before:
    lines.append("* before: %s, with its own catalogue: where a motion's range or terrain changed "
                 "since, the same K draws other targets" % (
                     before_label or "the earlier build given as BEFORE_BIN"))
lines += ["", "| motion | planned | landed | median error m | max error m | obstacle clearance m "
          "| hopped |", "|---|---|---|---|---|---|---|"]
for motion in sorted(after):
    a = stats(after[motion])
    cell = lambda s: ("%d/%d" % (s[4], s[1]) if s[4] is not None else "?",
                      "%d/%d" % (s[0], s[1]), "%.3f" % s[2], "%.3f" % s[3],
                      "%.3f" % s[5] if s[5] is not None else "—",
                      "%d/%d" % (s[6], s[1]) if s[6] is not None else "?")
    ca = cell(a)
    if before and motion in before:
        cb = cell(stats(before[motion]))
        row = ["%s → %s" % (b, x) for b, x in zip(cb, ca)]
    else:
        row = list(ca)
    lines.append("| %s | %s |" % (motion, " | ".join(row)))
open(out + ".tmp", "w").write("\n".join(lines) + "\n")
os.replace(out + ".tmp", out)
print("wrote", out)
EOF
