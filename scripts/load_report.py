#!/usr/bin/python3
"""Table of scripts/load_benchmark.sh: one row per run (in order) from OUT/RUN/replay.csv,
summary.txt, rss.csv and the server's status before and after, RUN named NN_kK. Writes
OUT/load.csv; prints the markdown table.
Usage: load_report.py OUT DEADLINE_MS QUEUE RUN..."""
import csv
import re
import sys


def percentile(values, p):
    if not values:
        return 0.0
    v = sorted(values)
    rank = p * (len(v) - 1)
    lo = int(rank)
    hi = min(lo + 1, len(v) - 1)
    return v[lo] + (rank - lo) * (v[hi] - v[lo])


def status_counter(path, name):
    text = open(path).read()
    m = re.search(r"(\d+) " + name, text)
    return int(m.group(1)) if m else 0


def main():
    out, deadline_ms, queue = sys.argv[1], float(sys.argv[2]), sys.argv[3]
    runs = sys.argv[4:]
    rows = []
    for run in runs:
        k = run.split("_k")[-1]
        d = f"{out}/{run}"
        reqs = list(csv.DictReader(open(f"{d}/replay.csv")))
        summary = open(f"{d}/summary.txt").read()
        wall_s = float(re.search(r"in ([0-9.]+) s", summary).group(1))
        answered = [r for r in reqs if r["complete"] == "1"]
        planned = [r for r in answered if r["status"] in
                   ("STATUS_OK", "STATUS_INFEASIBLE_BEST_EFFORT", "STATUS_DEADLINE_EXCEEDED")]
        lat = [float(r["latency_ms"]) for r in answered]
        server = [float(r["server_ms"]) for r in planned]
        late = [s for s in server if s > deadline_ms]
        rss = [int(r["vmrss_kb"]) for r in csv.DictReader(open(f"{d}/rss.csv"))]
        busy_answers = sum(int(r["busy_answers"]) for r in reqs)
        busy_before = status_counter(f"{d}/status_before.txt", "busy")
        busy_after = status_counter(f"{d}/status_after.txt", "busy")
        rows.append({
            "run": run.split("_")[0],
            "K": k,
            "requests": len(reqs),
            "answered": len(answered),
            "ok": sum(r["status"] == "STATUS_OK" for r in answered),
            "deadline_exceeded": sum(r["status"] == "STATUS_DEADLINE_EXCEEDED" for r in answered),
            # answered deadline exceeded without a solve: the deadline ran out in the queue
            "expired_in_queue": sum(r["status"] == "STATUS_DEADLINE_EXCEEDED" and
                                    float(r["solve_ms"]) == 0 for r in answered),
            "not_answered": len(reqs) - len(answered),
            "wall_s": wall_s,
            "throughput_per_s": len(answered) / wall_s if wall_s > 0 else 0.0,
            "offered_per_s": len(reqs) / wall_s if wall_s > 0 else 0.0,
            "p50_ms": percentile(lat, 0.5),
            "p90_ms": percentile(lat, 0.9),
            "p99_ms": percentile(lat, 0.99),
            "max_ms": max(lat) if lat else 0.0,
            "busy_answers": busy_answers,
            "server_busy": busy_after - busy_before,
            "queue_p99_ms": percentile([float(r["queue_ms"]) for r in planned], 0.99),
            "server_max_ms": max(server) if server else 0.0,
            "over_deadline": len(late),
            "max_overshoot_ms": max([x - deadline_ms for x in late], default=0.0),
            "solver_busy_pct": 100.0 * sum(float(r["solve_ms"]) for r in planned) / (wall_s * 1000.0)
            if wall_s > 0 else 0.0,
            "rss_first_mb": rss[0] / 1024 if rss else 0.0,
            "rss_max_mb": max(rss) / 1024 if rss else 0.0,
            "rss_last_mb": rss[-1] / 1024 if rss else 0.0,
        })
    fields = list(rows[0].keys())
    with open(f"{out}/load.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        w.writerows(rows)
    print(f"queue {queue}, 1 solver thread, cold solves, deadline {deadline_ms:.0f} ms; "
          "latency = client round trip of the answered requests (busy retries included); "
          "server ms = request arrival (last busy retry) -> response handed to the socket; "
          "solver busy = planner time / wall time\n")
    print("| run | K | requests | answered | ok | deadline exceeded (in queue) | not answered | throughput /s | "
          "p50 ms | p90 ms | p99 ms | max ms | busy answers | solver busy | queue p99 ms | "
          "server max ms | over deadline (max by ms) | RSS first / max MB |")
    print("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for r in rows:
        print(f"| {r['run']} | {r['K']} | {r['requests']} | {r['answered']} | {r['ok']} | "
              f"{r['deadline_exceeded']} ({r['expired_in_queue']}) | {r['not_answered']} | {r['throughput_per_s']:.1f} | "
              f"{r['p50_ms']:.0f} | {r['p90_ms']:.0f} | {r['p99_ms']:.0f} | {r['max_ms']:.0f} | "
              f"{r['busy_answers']} | {r['solver_busy_pct']:.0f} % | {r['queue_p99_ms']:.0f} | "
              f"{r['server_max_ms']:.0f} | {r['over_deadline']} ({r['max_overshoot_ms']:.0f}) | "
              f"{r['rss_first_mb']:.1f} / {r['rss_max_mb']:.1f} |")


if __name__ == "__main__":
    main()
