#!/usr/bin/python3
"""Load test of the browser study's server (docs/study.md#load): N concurrent scripted
participants (websocket clients of test/python/study_harness.py) walk the study's routes on
localhost for a given time; then the server is stopped and the database is read: the samples
lost (sent but not stored inside each walk's recorded range) and the placement latency of the
robot events (latency_ms: from the server receiving the pose the controller answered to the
robot message written to the participant's websocket) as median and 99th percentile, against
the target of issue 10 (p99 under 100 ms with 20 participants).

    bench_study_load.py [--participants 20] [--seconds 120] [--speed 1.5] [--walker shortest|model]

Needs a built workspace (the devel space sourced); starts its own ROS master on a free port.
Prints a Markdown table (scripts/bench.sh puts it into docs/benchmarks.md). Exits 1 when a
sample was lost or nothing was measured (a failure of the check), 0 otherwise: a missed speed
target is printed, not an error.
"""
import argparse
import asyncio
import os
import shutil
import sqlite3
import sys
import tempfile
import threading
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
import study_harness as h  # noqa: E402

TARGET_P99_MS = 100.0
# s: the start-up (the participants' first controllers coming up at once), also reported apart
START_UP = 20.0
# --walker: the scripted participants of study_harness: ModelBot walks by the hand-coded human
# model (the load test), Bot the shortest path
WALKERS = ("model", "shortest")
INSTANCES = [{"start_node": 8, "start_dir": 0, "goal": 40, "robots": 1},
             {"start_node": 6, "start_dir": 4, "goal": 36, "robots": 2},
             {"start_node": 42, "start_dir": 12, "goal": 12, "robots": 3},
             {"start_node": 3, "start_dir": 4, "goal": 47, "robots": 4},
             {"start_node": 21, "start_dir": 0, "goal": 41, "robots": 5}]


def load_average():
    try:
        with open("/proc/loadavg") as f:
            return float(f.read().split()[0])
    except (OSError, ValueError, IndexError):
        return float("nan")


def lost_samples(conn, bots):
    """Seqs a walker sent that are missing from the database up to the last seq stored of the
    walk (poses sent after a walk has ended are not recorded), and the number of walks with
    poses sent but none stored."""
    stored = {}
    for pid, trial, seq in conn.execute("SELECT pid, trial, seq FROM samples"):
        stored.setdefault((pid, trial), set()).add(seq)
    lost, walks_lost = 0, 0
    for b in bots:
        for trial, seqs in b.sent.items():
            have = stored.get((b.pid, trial))
            if not have:
                walks_lost += bool(seqs)
                continue
            last = max(have)
            lost += len({s for s in seqs if s <= last} - have)
    return lost, walks_lost


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--participants", type=int, default=20)
    parser.add_argument("--seconds", type=float, default=120.0)
    parser.add_argument("--speed", type=float, default=1.5, help="m/s of the scripted walkers")
    parser.add_argument("--walker", choices=sorted(WALKERS), default="model",
                        help="how the scripted participants walk (default: %(default)s)")
    parser.add_argument("--header", action="store_true",
                        help="print what is measured and the table's header before the row")
    args = parser.parse_args()
    reason = h.skip_reason_without_ros()
    if reason:
        sys.exit("bench_study_load: %s (run make build and source build/devel/setup.bash)" % reason)
    tmp = tempfile.mkdtemp()
    ros = h.Ros()
    try:
        grid = os.path.join(h.REPO, "maps", "grid.yaml")
        graph = os.path.join(h.REPO, "maps", "graphs", "grid.yaml")
        study = h.write_study(tmp, conditions=["heuristic"], map=grid, graph=graph,
                              time_limit=600, instances=INSTANCES)
        graphs = h.load_graphs(study)
        db = os.path.join(tmp, "load.sqlite")
        server = h.Server(ros, study, db)
        if args.walker == "model":
            models = h.load_models(study)
            bots = [h.ModelBot(server.url, "load-%02d" % i, graphs, models, seed=i,
                               speed=args.speed) for i in range(args.participants)]
        else:
            bots = [h.Bot(server.url, "load-%02d" % i, graphs, speed=args.speed)
                    for i in range(args.participants)]

        async def run():
            tasks = [asyncio.ensure_future(b.run()) for b in bots]
            await asyncio.sleep(args.seconds)
            for b in bots:
                b.ws.close()
            await asyncio.gather(*tasks, return_exceptions=True)
        load_before = load_average()
        t0 = time.time()
        thread = threading.Thread(target=lambda: asyncio.run(run()))
        thread.start()
        thread.join()
        elapsed = time.time() - t0
        load_after = load_average()
        time.sleep(1.5)
        server.stop()
        conn = sqlite3.connect(db)
        sent = sum(len(set(s)) for b in bots for s in b.sent.values())
        stored = conn.execute("SELECT COUNT(*) FROM samples").fetchone()[0]
        lost, walks_lost = lost_samples(conn, bots)
        events = np.array(conn.execute(
            "SELECT t, latency_ms FROM events WHERE kind IN ('placed', 'pointed', 'released') "
            "AND latency_ms IS NOT NULL").fetchall(), dtype=float).reshape(-1, 2)
        latencies = events[:, 1]
        steady = events[events[:, 0] > t0 + START_UP, 1]
        nodes = conn.execute("SELECT COUNT(*) FROM events WHERE kind = 'node'").fetchone()[0]
        walks = conn.execute("SELECT COUNT(*) FROM trials WHERE outcome = 'goal'").fetchone()[0]
        conn.close()
    finally:
        ros.stop()
        shutil.rmtree(tmp)
    if args.header:
        print("%d scripted participants (`--walker %s`, %.1f m/s, poses at 10 Hz over websockets) "
              "on the grid map (heuristic controllers, one per participant and map), the server "
              "and the benchmark on this machine. Samples lost: sent but missing from the "
              "database inside each walk's recorded range (must be 0). Latency: location in "
              "(the server receives the pose the controller answered) -> placement out (the "
              "robot message written to the websocket), over the robot events that answer a pose "
              "(not the episode's first placements, which answer its start); target: p99 under "
              "%.0f ms (issue 10). After start-up: the events after the first %.0f s (all "
              "controllers starting at once). Load: the 1-minute load average before / after."
              % (args.participants, args.walker, args.speed, TARGET_P99_MS, START_UP))
        print()
        print("| participants | walker | seconds | samples sent | stored | lost | robot events "
              "| nodes | walks to the goal | latency median | p99 | target p99 < %.0f ms "
              "| p99 after start-up | load |" % TARGET_P99_MS)
        print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    p50 = np.median(latencies) if latencies.size else float("nan")
    p99 = np.percentile(latencies, 99) if latencies.size else float("nan")
    p99_steady = np.percentile(steady, 99) if steady.size else float("nan")
    print("| %d | %s | %.0f | %d | %d | %d | %d | %d | %d | %.1f ms | %.1f ms | %s | %.1f ms | %.1f / %.1f |" % (
        args.participants, args.walker, elapsed, sent, stored, lost, latencies.size, nodes, walks,
        p50, p99, "met" if p99 < TARGET_P99_MS else "**not met**", p99_steady, load_before,
        load_after))
    sys.stdout.flush()
    failures = []
    if lost or walks_lost:
        failures.append("%d samples lost (sent, not stored inside their walk's range) and %d walks "
                        "with no sample stored" % (lost, walks_lost))
    if latencies.size == 0:
        failures.append("no robot event was recorded (the controllers placed nothing)")
    for failure in failures:
        print("bench_study_load: FAILED: " + failure, file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
