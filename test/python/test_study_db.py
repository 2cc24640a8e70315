#!/usr/bin/python3
"""The study database's write queue (multi_robot_guidance.study_db): the server queues every
sample from its IOLoop, so queueing must not wait for a commit in progress (issue 10: the load
test's tail latency came from poses waiting for the writer thread's commits)."""
import os
import shutil
import sys
import tempfile
import threading
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "src"))
from multi_robot_guidance.study_db import StudyDB  # noqa: E402

SAMPLE = ("INSERT INTO samples (pid, trial, seq, t, client_t, x, y, yaw) VALUES "
          "(?, ?, ?, ?, ?, ?, ?, ?)")


class WriteQueue(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp()
        self.db = StudyDB(os.path.join(self.tmp, "queue.sqlite"), commit_period=1.0)

    def tearDown(self):
        self.db.close()
        shutil.rmtree(self.tmp)

    def put_while_busy(self, params):
        """put() from another thread while the connection is busy (as during the writer
        thread's commit): True if it returned meanwhile."""
        queued = threading.Event()
        with self.db.lock:
            worker = threading.Thread(target=lambda: (self.db.put(SAMPLE, params), queued.set()),
                                      daemon=True)
            worker.start()
            returned = queued.wait(3.0)
        worker.join(5.0)
        return returned

    def test_put_does_not_wait_for_the_connection(self):
        self.assertTrue(self.put_while_busy(("a", 1, 0, 1.0, 1.0, 0, 0, 0)),
                        "put() waited for the connection's lock")

    def test_writes_queued_during_a_flush_are_committed_by_the_next(self):
        self.db.put(SAMPLE, ("a", 1, 0, 1.0, 1.0, 0, 0, 0))
        self.put_while_busy(("a", 1, 1, 1.1, 1.1, 0, 0, 0))
        rows = self.db.query("SELECT seq FROM samples WHERE pid = ? ORDER BY seq", ("a",))
        self.assertEqual([r["seq"] for r in rows], [0, 1])

if __name__ == "__main__":
    unittest.main()
