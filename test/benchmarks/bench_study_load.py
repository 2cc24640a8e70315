#!/usr/bin/python3
"""Load test of the browser study's server (docs/study.md#load): N concurrent scripted
participants (websocket clients, test/python/study_harness.py) walk the study's routes on
localhost for a given time; then the server is stopped and the database is read: samples sent
against samples stored, and the placement latency (the events' latency_ms: from the last pose the
server sent to the controller to the robot event's arrival) as median and 99th percentile, and
the samples missing inside each walk's recorded range.

    bench_study_load.py [--participants 20] [--seconds 120] [--speed 1.5]

Needs a built workspace (the devel space sourced); starts its own ROS master on a free port.
Prints one Markdown table row. Not part of make test (a speed figure, not a check).
"""
import argparse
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


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--participants", type=int, default=20)
    parser.add_argument("--seconds", type=float, default=120.0)
    parser.add_argument("--speed", type=float, default=1.5, help="m/s of the scripted walkers")
    args = parser.parse_args()
    tmp = tempfile.mkdtemp()
    ros = h.Ros()
    try:
        grid = os.path.join(h.REPO, "maps", "grid.yaml")
        graph = os.path.join(h.REPO, "maps", "graphs", "grid.yaml")
        study = h.write_study(
            tmp, conditions=["heuristic"], map=grid, graph=graph, time_limit=600,
            instances=[{"start_node": 8, "start_dir": 0, "goal": 40, "robots": 1},
                       {"start_node": 6, "start_dir": 4, "goal": 36, "robots": 2},
                       {"start_node": 42, "start_dir": 12, "goal": 12, "robots": 3},
                       {"start_node": 3, "start_dir": 4, "goal": 47, "robots": 4},
                       {"start_node": 21, "start_dir": 0, "goal": 41, "robots": 5}])
        graphs = h.load_graphs(study)
        db = os.path.join(tmp, "load.sqlite")
        server = h.Server(ros, study, db)
        bots = [h.Bot(server.url, "load-%02d" % i, graphs, speed=args.speed)
                for i in range(args.participants)]

        import asyncio

        async def run():
            tasks = [asyncio.ensure_future(b.run()) for b in bots]
            await asyncio.sleep(args.seconds)
            for b in bots:
                b.ws.close()
            await asyncio.gather(*tasks, return_exceptions=True)
        t0 = time.time()
        thread = threading.Thread(target=lambda: asyncio.run(run()))
        thread.start()
        thread.join()
        elapsed = time.time() - t0
        time.sleep(1.5)
        server.stop()
        conn = sqlite3.connect(db)
        sent = sum(len(set(s)) for b in bots for s in b.sent.values())
        stored = conn.execute("SELECT COUNT(*) FROM samples").fetchone()[0]
        # samples missing inside each walk's recorded range (poses after a walk has ended are
        # not recorded, so sent - stored is not a loss)
        gaps = conn.execute("SELECT COALESCE(SUM(n), 0) FROM (SELECT MAX(seq) + 1 - COUNT(*) AS n "
                            "FROM samples GROUP BY pid, trial)").fetchone()[0]
        # robot events answering a location after the walk's first node event (the episode's
        # first placements and the answer to its first pose come while a new controller connects)
        latencies = np.array([r[0] for r in conn.execute(
            "SELECT e.latency_ms FROM events e JOIN (SELECT pid, trial, MIN(t) AS first FROM events "
            "WHERE kind = 'node' GROUP BY pid, trial) f ON e.pid = f.pid AND e.trial = f.trial "
            "WHERE e.kind IN ('placed', 'pointed', 'released') AND e.latency_ms IS NOT NULL "
            "AND e.t > f.first + 0.05")])
        if os.environ.get("BENCH_VERBOSE"):
            for row in conn.execute(
                    "SELECT e.pid, e.trial, e.kind, e.robot_id, e.latency_ms, e.t - f.first FROM events e "
                    "JOIN (SELECT pid, trial, MIN(t) AS first FROM events WHERE kind = 'node' GROUP BY "
                    "pid, trial) f ON e.pid = f.pid AND e.trial = f.trial WHERE e.latency_ms > 200 "
                    "AND e.t > f.first ORDER BY e.latency_ms DESC LIMIT 15"):
                print(row)
        nodes = conn.execute("SELECT COUNT(*) FROM events WHERE kind = 'node'").fetchone()[0]
        trials = conn.execute("SELECT COUNT(*) FROM trials WHERE outcome = 'goal'").fetchone()[0]
        conn.close()
        print("| participants | seconds | samples sent | stored | missing | robot events | nodes "
              "| walks to the goal | latency median | p99 |")
        print("|---|---|---|---|---|---|---|---|---|---|")
        print("| %d | %.0f | %d | %d | %d | %d | %d | %d | %.1f ms | %.1f ms |" % (
            args.participants, elapsed, sent, stored, gaps, latencies.size, nodes, trials,
            np.median(latencies) if latencies.size else float("nan"),
            np.percentile(latencies, 99) if latencies.size else float("nan")))
    finally:
        ros.stop()
        shutil.rmtree(tmp)


if __name__ == "__main__":
    main()
