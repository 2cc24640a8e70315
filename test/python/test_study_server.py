#!/usr/bin/python3
"""The browser study's server without a browser: the study file's assignment and order, the
walls of the page, and the server itself (a ROS master of its own, one guidance controller per
participant) driven by scripted websocket participants: a whole visit recorded in SQLite, a
dropped connection that resumes the same instance, a SIGKILL while participants walk (at most a
second of samples lost, the visit resumed by a new server), withdrawal and export, and the same
visit recorded in a throw-away PostgreSQL server."""
import asyncio
import csv
import os
import pwd
import shutil
import signal
import sqlite3
import subprocess
import sys
import tempfile
import threading
import time
import unittest

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import study_harness as h  # noqa: E402

from multi_robot_guidance import human_model as hm  # noqa: E402
from multi_robot_guidance.study_db import StudyDB, export_csv  # noqa: E402
from multi_robot_guidance.study_file import Study, StudyError  # noqa: E402
from multi_robot_guidance.study_server import wall_rectangles  # noqa: E402

PG_BIN = "/usr/lib/postgresql/15/bin"


class StudyFile(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp()

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def study(self, **fields):
        return Study(h.write_study(self.tmp, **fields))

    def test_conditions_balanced_in_every_block_and_seeded(self):
        s = self.study(conditions=["vi", "heuristic", "vi"], seed=5)
        got = [s.condition(i) for i in range(30)]
        for block in range(10):
            self.assertEqual(sorted(got[3 * block:3 * block + 3]), ["heuristic", "vi", "vi"])
        self.assertEqual(got, [self.study(conditions=["vi", "heuristic", "vi"], seed=5).condition(i)
                               for i in range(30)])
        other = self.study(conditions=["vi", "heuristic", "vi"], seed=6)
        self.assertNotEqual(got, [other.condition(i) for i in range(30)])

    def test_instance_order_is_a_balanced_latin_square(self):
        for n in (4, 5):
            s = self.study(instances=[{"start_node": i, "goal": 18, "robots": 1} for i in range(n)])
            rows = [s.instance_order(i) for i in range(n if n % 2 == 0 else 2 * n)]
            positions = np.zeros((n, n), int)
            follows = np.zeros((n, n), int)
            for row in rows:
                self.assertEqual(sorted(row), list(range(n)))
                for k, inst in enumerate(row):
                    positions[inst, k] += 1
                for a, b in zip(row, row[1:]):
                    follows[a, b] += 1
            self.assertEqual(len(set(positions.flat)), 1, positions)   # each place equally often
            off = follows[~np.eye(n, dtype=bool)]
            self.assertEqual(len(set(off)), 1, follows)                # each succession too
            self.assertEqual(s.instance_order(len(rows)), rows[0])

    def test_bad_study_files_are_named(self):
        with self.assertRaisesRegex(StudyError, "instance 0: 'goal' must be an integer in 0..18"):
            self.study(instances=[{"start_node": 0, "goal": 99, "robots": 1}])
        with self.assertRaisesRegex(StudyError, "'conditions' must be"):
            self.study(conditions=["greedy"])
        with self.assertRaisesRegex(StudyError, "unknown key"):
            self.study(robot=2)


class Walls(unittest.TestCase):
    def test_rectangles_cover_the_occupied_cells_exactly(self):
        rng = np.random.RandomState(4)
        occupied = rng.rand(40, 50) < 0.3
        occupied[5:20, 10:30] = True
        cover = np.zeros(occupied.shape, int)
        rects = wall_rectangles(occupied)
        for x0, y0, x1, y1 in rects:
            cover[y0:y1, x0:x1] += 1
        self.assertTrue(np.array_equal(cover, occupied.astype(int)))
        self.assertLess(len(rects), occupied.sum())


def visit(url, pids, graphs, background=False, **kwargs):
    """Scripted participants walking at once; returns them when all are done (or stopped), and
    after the server's commit period; with background, at once, with the thread they run in."""
    bots = [h.Bot(url, pid, graphs, **kwargs) for pid in pids]

    def run():
        async def all_bots():
            await asyncio.wait_for(asyncio.gather(*(b.run() for b in bots), return_exceptions=True), 90)
        try:
            asyncio.run(all_bots())
        except asyncio.TimeoutError:
            pass
    if background:
        thread = threading.Thread(target=run, daemon=True)
        thread.start()
        return bots, thread
    run()
    time.sleep(1.0)  # what the server queued is committed within its commit period (0.5 s)
    return bots


def rows(db_file, sql, *params):
    conn = sqlite3.connect(db_file)
    try:
        return conn.execute(sql, params).fetchall()
    finally:
        conn.close()


class ServerCase(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        reason = h.skip_reason_without_ros()
        if reason:
            raise unittest.SkipTest(reason)
        cls.tmp = tempfile.mkdtemp()
        cls.ros = h.Ros()
        cls.study_file = h.write_study(
            cls.tmp, conditions=["heuristic"],
            instances=[{"start_node": 0, "start_dir": 0, "goal": 5, "robots": 2},
                       {"start_node": 7, "start_dir": 0, "goal": 4, "robots": 1}])
        cls.graphs = h.load_graphs(cls.study_file)

    @classmethod
    def tearDownClass(cls):
        cls.ros.stop()
        shutil.rmtree(cls.tmp)

    def server(self, db, extra=()):
        s = h.Server(self.ros, self.study_file, db, extra)
        self.addCleanup(s.stop)
        return s

    def check_visit(self, bot, query):
        """A finished visit's rows, through query(sql, *params) -> rows."""
        self.assertEqual(bot.steps, ["consent", "walk", "walk", "questions", "walk", "questions", "end"])
        (code, step, policy), = query("SELECT completion_code, step, policy FROM participants "
                                      "WHERE pid = ?", bot.pid)
        self.assertEqual(code, bot.code)
        self.assertEqual((step, policy), (6, "heuristic"))
        trials = query("SELECT trial, outcome, distance, shortest, start_node, goal FROM trials "
                       "WHERE pid = ? ORDER BY trial", bot.pid)
        self.assertEqual([(t[0], t[1]) for t in trials], [(0, "goal"), (1, "goal"), (2, "goal")])
        for trial, _, distance, shortest, start, goal in trials:
            # a decision per node left: the controller's state there and the node reached
            graph = self.graphs["practice" if trial == 0 else "study"]
            path = h.shortest_path(graph, start, goal)
            decided = query("SELECT node, next, dir, goal, robots_left FROM decisions WHERE pid = ? "
                            "AND trial = ? ORDER BY t", bot.pid, trial)
            self.assertEqual([tuple(d[:2]) for d in decided], list(zip(path, path[1:])))
            self.assertEqual({d[3] for d in decided}, {goal})
            self.assertEqual([d[2] for d in decided[1:]],
                             [hm.discretize_angle(graph.node_angle(a, b)) for a, b in zip(path, path[1:-1])])
            # it walked the shortest path (the rest from where the walk ended counted)
            self.assertAlmostEqual(distance, shortest, delta=0.05)
            seqs = [r[0] for r in query("SELECT seq FROM samples WHERE pid = ? AND trial = ? "
                                        "ORDER BY seq", bot.pid, trial)]
            self.assertEqual(seqs, sorted(set(bot.sent[trial]))[:len(seqs)])
            self.assertGreaterEqual(len(seqs), len(set(bot.sent[trial])) - 3)  # the last few may
            # come after the walk ended and are not recorded
            kinds = [r[0] for r in query("SELECT kind FROM events WHERE pid = ? AND trial = ?",
                                         bot.pid, trial)]
            self.assertIn("start", kinds)
            self.assertIn("node", kinds)
            self.assertEqual(kinds[-1], "goal")
        placed = query("SELECT node, x, y FROM events WHERE pid = ? AND kind = 'placed'", bot.pid)
        self.assertTrue(placed, "no robot was placed")
        self.assertEqual(len(placed), len([p for p in bot.placements if p["event"] == "placed"]))
        answers = query("SELECT trial, question, value FROM answers WHERE pid = ? ORDER BY trial, question",
                        bot.pid)
        self.assertEqual(answers, [(1, "helpful", 5), (1, "sure", 5), (2, "helpful", 5), (2, "sure", 5)])


class Server(ServerCase):
    def test_visits_resume_kill_withdraw_export(self):
        db = os.path.join(self.tmp, "visits.sqlite")
        server = self.server(db)
        t0 = time.time()
        bots = visit(server.url, ["alice", "bob"], self.graphs)
        print("two visits in %.1f s" % (time.time() - t0))
        for bot in bots:
            with self.subTest(pid=bot.pid):
                self.check_visit(bot, lambda sql, *p: rows(db, sql, *p))
        self.assertEqual(rows(db, "PRAGMA journal_mode")[0][0], "wal")
        # the same pid again: the end page, nothing new
        again = visit(server.url, ["alice"], self.graphs)[0]
        self.assertEqual((again.steps, again.code), (["end"], bots[0].code))

        # a dropped connection resumes the same walk where it stood
        first = visit(server.url, ["carol"], self.graphs, stop_after=8)[0]
        walked = rows(db, "SELECT MAX(seq) FROM samples WHERE pid = 'carol' AND trial = 0")[0][0]
        self.assertIsNotNone(walked)
        second = visit(server.url, ["carol"], self.graphs)[0]
        self.assertEqual(second.steps[0], "walk")
        self.assertEqual(min(second.sent[0]), max(first.sent[0]) + 1)
        self.assertEqual(rows(db, "SELECT outcome FROM trials WHERE pid = 'carol' AND trial = 0"),
                         [("goal",)])

        # SIGKILL while three walk: at most a second (10 samples) of each lost, a new server
        # resumes each of them in the same instance
        walkers, thread = visit(server.url, ["dan", "eve", "fay"], self.graphs, background=True)
        deadline = time.time() + 60
        while min(b.count() for b in walkers) < 40 and time.time() < deadline:
            time.sleep(0.05)
        server.stop(signal.SIGKILL)
        thread.join(30)
        for bot in walkers:
            trial = max(bot.sent)
            stored = [r[0] for r in rows(db, "SELECT seq FROM samples WHERE pid = ? AND trial = ? "
                                             "ORDER BY seq", bot.pid, trial)]
            sent = bot.sent[trial]
            self.assertEqual(stored, sent[:len(stored)], bot.pid)
            self.assertGreaterEqual(len(stored), len(sent) - 10, bot.pid)
            print("%s: %d of %d samples stored after SIGKILL" % (bot.pid, len(stored), len(sent)))
        restarted = self.server(db)
        resumed = visit(restarted.url, [b.pid for b in walkers], self.graphs)
        for before, after in zip(walkers, resumed):
            self.assertEqual(after.steps[0], "walk")
            self.assertEqual(after.code, before.code if before.code else after.code)
            self.assertEqual(after.steps[-1], "end")
            self.assertEqual(rows(db, "SELECT COUNT(*) FROM events WHERE pid = ? AND kind = 'resume'",
                                  before.pid)[0][0], 1)
        restarted.stop()

        # export and withdrawal
        out = os.path.join(self.tmp, "csv")
        done = subprocess.run([h.PYTHON, os.path.join(h.REPO, "scripts", "export_study.py"),
                               "--db", db, "--out-dir", out], stdout=subprocess.PIPE, text=True)
        self.assertEqual(done.returncode, 0)
        with open(os.path.join(out, "answers.csv")) as f:
            table = list(csv.reader(f))
        self.assertEqual(table[0], ["pid", "trial", "question", "value", "shown", "answered"])
        self.assertEqual(len(table) - 1, rows(db, "SELECT COUNT(*) FROM answers")[0][0])
        with open(os.path.join(out, "decisions.csv")) as f:
            table = list(csv.reader(f))
        self.assertEqual(table[0], ["pid", "trial", "episode", "t", "node", "dir", "vis_robot",
                                    "point_to", "robots_left", "goal", "next"])
        self.assertEqual(len(table) - 1, rows(db, "SELECT COUNT(*) FROM decisions")[0][0])
        self.assertGreater(rows(db, "SELECT COUNT(*) FROM decisions WHERE pid = 'bob'")[0][0], 0)
        withdraw = [h.PYTHON, os.path.join(h.REPO, "scripts", "withdraw_participant.py"), "--db", db]
        done = subprocess.run(withdraw + ["bob"], stdout=subprocess.PIPE, text=True)
        self.assertEqual(done.returncode, 0)
        for table in ("participants", "trials", "samples", "events", "decisions", "answers"):
            self.assertEqual(rows(db, "SELECT COUNT(*) FROM %s WHERE pid = 'bob'" % table)[0][0], 0)
        self.assertGreater(rows(db, "SELECT COUNT(*) FROM samples WHERE pid = 'alice'")[0][0], 0)
        done = subprocess.run(withdraw + ["bob"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        self.assertEqual(done.returncode, 1)
        self.assertIn("no rows of participant 'bob'", done.stderr)


class Postgres(ServerCase):
    """A PostgreSQL server of the test's own (initdb, pg_ctl as an unprivileged user, a Unix
    socket in a temporary folder, no TCP)."""

    def setUp(self):
        if not os.path.isfile(os.path.join(PG_BIN, "initdb")):
            self.skipTest("PostgreSQL 15 is not installed (%s/initdb)" % PG_BIN)
        try:
            import psycopg2  # noqa: F401
        except ImportError:
            self.skipTest("python3-psycopg2 is not installed")
        self.pg = tempfile.mkdtemp()
        os.chmod(self.pg, 0o755)
        run_as = []
        if os.geteuid() == 0:
            try:
                user = pwd.getpwnam("nobody")
            except KeyError:
                self.skipTest("running as root and there is no user 'nobody' to run PostgreSQL as")
            os.chown(self.pg, user.pw_uid, user.pw_gid)
            run_as = ["runuser", "-u", "nobody", "--"]
        data = os.path.join(self.pg, "data")
        port = h.free_port()
        self.pg_ctl = run_as + [os.path.join(PG_BIN, "pg_ctl"), "-D", data]
        done = subprocess.run(run_as + [os.path.join(PG_BIN, "initdb"), "-D", data, "-U", "study",
                                        "--auth=trust", "-E", "UTF8"],
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        if done.returncode != 0:
            self.skipTest("initdb failed, no PostgreSQL server for this test:\n" + done.stdout[-2000:])
        done = subprocess.run(self.pg_ctl + ["-w", "-l", os.path.join(self.pg, "log"), "-o",
                                             "-k %s -p %d -c listen_addresses=''" % (self.pg, port),
                                             "start"],
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        if done.returncode != 0:
            self.skipTest("pg_ctl start failed:\n" + done.stdout[-2000:])
        self.url = "postgresql://study@/postgres?host=%s&port=%d" % (self.pg, port)

    def tearDown(self):
        subprocess.run(self.pg_ctl + ["-w", "-m", "immediate", "stop"], stdout=subprocess.DEVNULL,
                       stderr=subprocess.DEVNULL)
        shutil.rmtree(self.pg, ignore_errors=True)

    def test_a_visit_recorded_in_postgres(self):
        server = self.server(self.url)
        bot = visit(server.url, ["pat"], self.graphs)[0]
        server.stop()
        db = StudyDB(self.url)
        try:
            self.check_visit(bot, lambda sql, *p: [tuple(r.values()) for r in db.query(sql, p)])
            counts = export_csv(db, os.path.join(self.pg, "csv"))
            self.assertEqual(counts["participants"], 1)
            self.assertGreater(counts["samples"], 50)
            self.assertGreater(db.withdraw("pat"), 50)
            self.assertEqual(db.query("SELECT COUNT(*) AS n FROM samples")[0]["n"], 0)
        finally:
            db.close()


if __name__ == "__main__":
    unittest.main()
