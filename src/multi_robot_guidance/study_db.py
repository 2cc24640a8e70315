"""The browser study's database (schema: docs/study.md#the-database): SQLite in WAL mode by
default (one file per study), or PostgreSQL given a URL (postgresql://...; psycopg2).

Writes are queued and committed by a thread of their own every `commit_period` seconds (0.5 by
default), so a killed server loses at most that much; the few writes a participant's flow
depends on (enrolment) are committed at once. `export_study` and `withdraw_participant` are the
command-line entry points (scripts/export_study.py, scripts/withdraw_participant.py).
"""
import argparse
import csv
import io
import os
import sqlite3
import sys
import threading
import time

from multi_robot_guidance.files import write_atomically

SCHEMA = [
    ("meta", "key TEXT PRIMARY KEY, value TEXT"),
    ("participants", "pid TEXT PRIMARY KEY, enrol_index INTEGER NOT NULL, policy TEXT NOT NULL, "
     "instance_order TEXT NOT NULL, step INTEGER NOT NULL, completion_code TEXT NOT NULL, "
     "enrolled DOUBLE PRECISION NOT NULL, consented DOUBLE PRECISION, "
     "finished DOUBLE PRECISION, user_agent TEXT"),
    ("trials", "pid TEXT NOT NULL, trial INTEGER NOT NULL, instance INTEGER NOT NULL, "
     "map TEXT NOT NULL, graph TEXT NOT NULL, policy TEXT NOT NULL, start_node INTEGER NOT NULL, "
     "start_dir INTEGER NOT NULL, goal INTEGER NOT NULL, robots INTEGER NOT NULL, "
     "shortest DOUBLE PRECISION NOT NULL, started DOUBLE PRECISION NOT NULL, "
     "ended DOUBLE PRECISION, outcome TEXT, distance DOUBLE PRECISION, "
     "PRIMARY KEY (pid, trial)"),
    ("samples", "pid TEXT NOT NULL, trial INTEGER NOT NULL, seq INTEGER NOT NULL, "
     "t DOUBLE PRECISION NOT NULL, client_t DOUBLE PRECISION, x DOUBLE PRECISION NOT NULL, "
     "y DOUBLE PRECISION NOT NULL, yaw DOUBLE PRECISION NOT NULL, PRIMARY KEY (pid, trial, seq)"),
    ("events", "pid TEXT NOT NULL, trial INTEGER NOT NULL, t DOUBLE PRECISION NOT NULL, "
     "kind TEXT NOT NULL, episode INTEGER, robot_id INTEGER, node INTEGER, point_to INTEGER, "
     "x DOUBLE PRECISION, y DOUBLE PRECISION, latency_ms DOUBLE PRECISION, detail TEXT"),
    ("decisions", "pid TEXT NOT NULL, trial INTEGER NOT NULL, episode INTEGER NOT NULL, "
     "t DOUBLE PRECISION NOT NULL, node INTEGER NOT NULL, dir INTEGER NOT NULL, "
     "vis_robot INTEGER NOT NULL, point_to INTEGER NOT NULL, robots_left INTEGER NOT NULL, "
     "goal INTEGER NOT NULL, next INTEGER NOT NULL"),
    ("answers", "pid TEXT NOT NULL, trial INTEGER NOT NULL, question TEXT NOT NULL, "
     "value INTEGER NOT NULL, shown DOUBLE PRECISION, answered DOUBLE PRECISION NOT NULL, "
     "PRIMARY KEY (pid, trial, question)"),
]
TABLES = [name for name, _ in SCHEMA]
PARTICIPANT_TABLES = [t for t in TABLES if t != "meta"]


class DatabaseError(RuntimeError):
    pass


def is_postgres_url(target):
    return target.startswith("postgresql://") or target.startswith("postgres://")


class StudyDB:
    """One connection, used under a lock by the writer thread and by the callers' reads. The
    queue of writes has a lock of its own, held only to append or take the queue: put() never
    waits for a commit (the server calls it on its IOLoop, for every sample)."""

    def __init__(self, target, commit_period=0.5):
        self.target = target
        self.postgres = is_postgres_url(target)
        self.commit_period = commit_period
        self.lock = threading.Lock()         # the connection
        self.queue_lock = threading.Lock()   # pending
        self.pending = []
        self.closed = False
        try:
            if self.postgres:
                import psycopg2
                self.errors = (psycopg2.Error,)
                self.conn = psycopg2.connect(target)
            else:
                folder = os.path.dirname(os.path.abspath(target))
                os.makedirs(folder, exist_ok=True)
                self.errors = (sqlite3.Error,)
                self.conn = sqlite3.connect(target, check_same_thread=False, timeout=10.0)
                mode = self.conn.execute("PRAGMA journal_mode=WAL").fetchone()[0]
                if mode.lower() != "wal":
                    raise DatabaseError("%s: SQLite refused WAL mode (%s)" % (target, mode))
                self.conn.execute("PRAGMA synchronous=NORMAL")
            cur = self.conn.cursor()
            for name, columns in SCHEMA:
                cur.execute("CREATE TABLE IF NOT EXISTS %s (%s)" % (name, columns))
            cur.execute("CREATE INDEX IF NOT EXISTS events_by_trial ON events (pid, trial)")
            self.conn.commit()
        except ImportError as e:
            raise DatabaseError("--db %s needs psycopg2 (python3-psycopg2): %s" % (target, e))
        except Exception as e:
            if isinstance(e, DatabaseError):
                raise
            raise DatabaseError("cannot open the study database %s: %s" % (target, e))
        self.writer = threading.Thread(target=self._write_loop, daemon=True)
        self.writer.start()

    def _sql(self, sql):
        return sql.replace("?", "%s") if self.postgres else sql

    # ---- writes ---------------------------------------------------------------------------

    def put(self, sql, params=()):
        """Queues a write; committed within commit_period."""
        with self.queue_lock:
            self.pending.append((sql, tuple(params)))

    def insert(self, table, row):
        columns = sorted(row)
        self.put("INSERT INTO %s (%s) VALUES (%s)" % (table, ", ".join(columns),
                                                      ", ".join("?" * len(columns))),
                 [row[c] for c in columns])

    def _flush_locked(self):
        with self.queue_lock:
            batch, self.pending = self.pending, []
        if not batch:
            return
        cur = self.conn.cursor()
        try:
            for sql, params in batch:
                cur.execute(self._sql(sql), params)
            self.conn.commit()
        except self.errors as e:
            self.conn.rollback()
            sys.stderr.write("study database: a batch of %d writes failed and was dropped: %s\n"
                             % (len(batch), e))

    def flush(self):
        with self.lock:
            self._flush_locked()

    def _write_loop(self):
        while not self.closed:
            time.sleep(self.commit_period)
            self.flush()

    def execute_now(self, sql, params=()):
        """Commits what is queued, then runs and commits this statement."""
        with self.lock:
            self._flush_locked()
            cur = self.conn.cursor()
            try:
                cur.execute(self._sql(sql), tuple(params))
                self.conn.commit()
            except self.errors:
                self.conn.rollback()
                raise
            return cur.rowcount

    # ---- reads ----------------------------------------------------------------------------

    def query(self, sql, params=()):
        with self.lock:
            self._flush_locked()
            cur = self.conn.cursor()
            cur.execute(self._sql(sql), tuple(params))
            names = [d[0] for d in cur.description]
            rows = [dict(zip(names, r)) for r in cur.fetchall()]
            if self.postgres:
                self.conn.commit()  # end the read transaction
            return rows

    def enrol(self, pid, make_row):
        """The participant row of pid, enrolling them (make_row(enrol_index) -> row) if new.
        Committed before it returns."""
        with self.lock:
            self._flush_locked()
            cur = self.conn.cursor()
            try:
                cur.execute(self._sql("SELECT * FROM participants WHERE pid = ?"), (pid,))
                found = cur.fetchone()
                names = [d[0] for d in cur.description]
                if found is not None:
                    self.conn.commit()
                    return dict(zip(names, found)), False
                cur.execute("SELECT COALESCE(MAX(enrol_index), -1) + 1 FROM participants")
                row = make_row(int(cur.fetchone()[0]))
                columns = sorted(row)
                cur.execute(self._sql("INSERT INTO participants (%s) VALUES (%s)"
                                      % (", ".join(columns), ", ".join("?" * len(columns)))),
                            [row[c] for c in columns])
                self.conn.commit()
                return row, True
            except self.errors:
                self.conn.rollback()
                raise

    def withdraw(self, pid):
        """Deletes every row of participant pid; returns the number of rows deleted."""
        with self.lock:
            self._flush_locked()
            cur = self.conn.cursor()
            total = 0
            for table in PARTICIPANT_TABLES:
                cur.execute(self._sql("DELETE FROM %s WHERE pid = ?" % table), (pid,))
                total += max(cur.rowcount, 0)
            self.conn.commit()
            return total

    def close(self):
        self.closed = True
        with self.lock:
            self._flush_locked()
            self.conn.close()


def export_csv(db, out_dir):
    """One CSV per table (TABLE.csv, header row first) in out_dir; returns {table: rows}."""
    os.makedirs(out_dir, exist_ok=True)
    counts = {}
    for table in TABLES:
        rows = db.query("SELECT * FROM %s" % table)
        with db.lock:
            cur = db.conn.cursor()
            cur.execute("SELECT * FROM %s WHERE 1 = 0" % table)
            names = [d[0] for d in cur.description]
            if db.postgres:
                db.conn.commit()
        text = io.StringIO()
        writer = csv.writer(text, lineterminator="\n")
        writer.writerow(names)
        for row in rows:
            writer.writerow([row[n] for n in names])
        write_atomically(os.path.join(out_dir, table + ".csv"), text.getvalue())
        counts[table] = len(rows)
    return counts


def _open(target):
    if not is_postgres_url(target) and not os.path.isfile(target):
        raise DatabaseError("%s: no such study database file" % target)
    return StudyDB(target)


def export_main(argv=None):
    parser = argparse.ArgumentParser(
        prog="export_study",
        description="Writes every table of a study database as CSV (TABLE.csv) into a folder.")
    parser.add_argument("--db", required=True, help="SQLite file or postgresql:// URL")
    parser.add_argument("--out-dir", required=True, help="folder for the CSV files")
    args = parser.parse_args(argv)
    try:
        db = _open(args.db)
        counts = export_csv(db, args.out_dir)
        db.close()
    except (DatabaseError, OSError) as e:
        sys.stderr.write("export_study: %s\n" % e)
        return 1
    for table in TABLES:
        print("%s/%s.csv: %d rows" % (args.out_dir, table, counts[table]))
    return 0


def withdraw_main(argv=None):
    parser = argparse.ArgumentParser(
        prog="withdraw_participant",
        description="Deletes every row of a participant (by the id of ?pid=) from a study database.")
    parser.add_argument("--db", required=True, help="SQLite file or postgresql:// URL")
    parser.add_argument("pid", help="participant id")
    args = parser.parse_args(argv)
    try:
        db = _open(args.db)
        deleted = db.withdraw(args.pid)
        db.close()
    except (DatabaseError, OSError) as e:
        sys.stderr.write("withdraw_participant: %s\n" % e)
        return 1
    if deleted == 0:
        sys.stderr.write("withdraw_participant: no rows of participant %r in %s\n" % (args.pid, args.db))
        return 1
    print("withdrew %s: %d rows deleted" % (args.pid, deleted))
    return 0
