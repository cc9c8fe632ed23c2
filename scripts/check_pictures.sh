#!/usr/bin/env bash
# The picture scripts on real plans (ctest pictures): plans a sagittal jump through a window, a
# coronal side-flip and a yaw spin with BIN_DIR/dlc_plan, runs the window jump in the simulator,
# and draws each plan (scripts/plots/plot_plan.py) and the window jump planned against simulated
# (plot_sim_vs_plan.py), and draws the latency CDFs of a small replay CSV (scripts/plot_replay.py,
# as dlc_replay does: both encodings, a refusal, a timeout); fails when a script fails or writes
# no picture. Needs matplotlib.
#   scripts/check_pictures.sh BIN_DIR WORK
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${1:?usage: check_pictures.sh BIN_DIR WORK}"
work="${2:?usage: check_pictures.sh BIN_DIR WORK}"
rm -rf "$work"
mkdir -p "$work"
for motion in window_jump side_flip yaw_spin; do
  "$bin/dlc_plan" --motion "$motion" --out "$work/$motion.json" >/dev/null
  /usr/bin/python3 "$root/scripts/plots/plot_plan.py" "$work/$motion.json" -o "$work/${motion}_plan.png"
  [ -s "$work/${motion}_plan.png" ] || { echo "check_pictures: no ${motion}_plan.png" >&2; exit 1; }
done
if [ -x "$bin/dlc_sim" ]; then
  "$bin/dlc_sim" run "$work/window_jump.json" --frames 0 --out "$work/sim" >/dev/null
  /usr/bin/python3 "$root/scripts/plots/plot_sim_vs_plan.py" "$work/window_jump.json" \
    "$work/sim/result.json" -o "$work/window_jump_sim_vs_plan.png"
  [ -s "$work/window_jump_sim_vs_plan.png" ] || { echo "check_pictures: no sim_vs_plan" >&2; exit 1; }
fi
# dlc_replay's CSV columns; the rows: each encoding twice, a refused request, one not answered.
cat >"$work/replay.csv" <<'CSV'
index,motion,scheduled_ms,sent_ms,latency_ms,status,complete,verified,attempts,ack_requests,chunks_requested,chunks,busy_answers,solve_ms,queue_ms,server_ms,encode_ms,network_ms,first_chunk_ms,to_first_chunk_ms,rest_chunks_ms,decode_ms,verify_ms,overhead_ms,encoding,bytes,robot,reason
0,front_jump,0.000,0.100,9.731,STATUS_OK,1,1,1,0,0,176,0,2.301,0.048,4.469,2.120,5.263,5.541,1.072,4.190,0.355,0.873,7.383,samples,234061,psk,
1,front_jump,0.000,10.000,4.661,STATUS_OK,1,1,1,0,0,23,0,2.249,0.021,4.289,2.019,0.372,4.529,0.240,0.132,2.415,0.727,2.391,compact,30130,psk,
2,backflip,0.000,15.000,310.500,STATUS_OK,1,1,2,0,0,150,0,301.000,0.100,305.000,3.900,5.500,306.000,1.000,4.500,0.400,0.900,9.400,samples,200000,psk,
3,backflip,0.000,330.000,302.800,STATUS_OK,1,1,2,0,0,20,0,298.000,0.050,302.400,4.350,0.400,302.700,0.300,0.100,2.300,0.700,4.750,compact,26000,psk,
4,front_jump,0.000,640.000,0.453,STATUS_BAD_REQUEST,1,0,1,0,0,1,0,0.000,0.000,0.000,0.000,0.453,0.446,0.446,0.008,0.072,0.012,0.453,samples,85,psk,"invalid request for front_jump: x = 3 is outside the range [0.2, 0.8]"
5,front_jump,0.000,650.000,0.000,timeout,0,0,4,0,0,0,0,0.000,0.000,0.000,0.000,0.000,0.000,0.000,0.000,0.000,0.000,0.000,compact,0,psk,no answer
CSV
/usr/bin/python3 "$root/scripts/plot_replay.py" "$work/replay.csv" "$work/latency_cdf.png"
[ -s "$work/latency_cdf.png" ] || { echo "check_pictures: no replay latency plot" >&2; exit 1; }
echo "check_pictures: ok"
