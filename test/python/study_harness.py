"""What the study server's tests share (test_study_server.py, test_study_browser.py): a ROS
master of their own on a free port, the graph of the practice map, a study file, the server
started as the study_server node would be, and scripted participants that talk to it over the
websocket the way the page does and walk the graph's shortest path at a given speed. With
STUDY_LOG=FILE the servers' logs are appended to FILE (for debugging a failure)."""
import asyncio
import json
import math
import os
import re
import socket
import subprocess
import sys
import tempfile
import time

import tornado.websocket
import yaml

from multi_robot_guidance import human_model as hm
from multi_robot_guidance.programs import find_program

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
PYTHON = "/usr/bin/python3"
NODE = os.path.join(REPO, "nodes", "study_server")


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Ros:
    """rosmaster on a free port; env() is the environment that talks to it."""

    def __init__(self):
        self.port = free_port()
        self.uri = "http://localhost:%d" % self.port
        self.process = subprocess.Popen(["rosmaster", "--core", "-p", str(self.port)],
                                        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        deadline = time.time() + 20
        while True:
            with socket.socket() as s:
                if s.connect_ex(("127.0.0.1", self.port)) == 0:
                    break
            if time.time() > deadline:
                raise AssertionError("rosmaster did not come up on port %d" % self.port)
            time.sleep(0.1)

    def env(self):
        return dict(os.environ, ROS_MASTER_URI=self.uri, ROS_HOSTNAME="localhost",
                    PATH="/usr/bin:" + os.environ.get("PATH", ""))

    def stop(self):
        self.process.terminate()
        self.process.wait(timeout=10)


def build_graph(map_file, out_dir):
    """The graph build_graph makes of a map (the practice map has none committed)."""
    program = find_program("build_graph")
    if program is None:
        raise AssertionError("build_graph not found (build the workspace first)")
    out = os.path.join(out_dir, os.path.splitext(os.path.basename(map_file))[0] + "_graph.yaml")
    subprocess.run([program, "--map", map_file, "--out", out], check=True,
                   stdout=subprocess.DEVNULL)
    return out


def write_study(folder, **fields):
    """A study file in folder: fig1 practice and study map unless told otherwise."""
    fig1 = os.path.join(REPO, "maps", "fig1.yaml")
    doc = {"name": "test_study", "seed": 3, "model": "exp2", "max_robots": 5,
           "walking_speed": 3.0, "time_limit": 120, "conditions": ["heuristic"],
           "map": fig1, "graph": os.path.join(REPO, "maps", "graphs", "fig1.yaml"),
           "practice": {"map": fig1, "graph": os.path.join(REPO, "maps", "graphs", "fig1.yaml"),
                        "start_node": 0, "start_dir": 0, "goal": 2, "robots": 1},
           "instances": [{"start_node": 0, "start_dir": 0, "goal": 5, "robots": 2}]}
    doc.update(fields)
    path = os.path.join(folder, "study.yaml")
    with open(path, "w") as f:
        yaml.safe_dump(doc, f)
    return path


class Server:
    """The study_server node as a process; url once it listens."""

    def __init__(self, ros, study_file, db, extra=()):
        self.log = open(os.environ["STUDY_LOG"], "a+") if os.environ.get("STUDY_LOG") else tempfile.TemporaryFile(mode="w+")
        self.process = subprocess.Popen(
            [PYTHON, NODE, "--study", study_file, "--db", db, "--port", "0",
             "__name:=study_server"] + list(extra),
            stdout=subprocess.PIPE, stderr=self.log, text=True, env=ros.env())
        deadline = time.time() + 60
        self.url = None
        while self.url is None:
            line = self.process.stdout.readline()
            if not line:
                raise AssertionError("study_server exited before listening:\n" + self.output())
            match = re.search(r"participant URL (http://\S+)/\?pid=", line)
            if match:
                self.url = match.group(1)
            if time.time() > deadline:
                raise AssertionError("study_server printed no URL within 60 s")

    def output(self):
        self.log.seek(0)
        return self.log.read()[-6000:]

    def stop(self, sig=None):
        if self.process.poll() is None:
            if sig is None:
                self.process.terminate()
            else:
                self.process.send_signal(sig)
            self.process.wait(timeout=20)


class Bot:
    """A scripted participant: consents, walks each route's shortest path at `speed` m/s
    sending poses at 10 Hz, answers every question with `answer`; records what it saw. With
    stop_after it drops the connection once it has sent that many poses."""

    def __init__(self, url, pid, graphs, speed=5.0, answer=5, stop_after=None):
        self.url = url.replace("http://", "ws://") + "/socket"
        self.pid, self.graphs, self.speed, self.answer = pid, graphs, speed, answer
        self.stop_after = stop_after
        self.sent = {}        # trial -> seqs sent
        self.placements = []  # robot messages
        self.code = None
        self.steps = []

    async def run(self):
        ws = self.ws = await tornado.websocket.websocket_connect(self.url)
        await ws.write_message(json.dumps({"type": "hello", "pid": self.pid}))
        walker = None
        while True:
            text = await ws.read_message()
            if text is None:
                return
            m = json.loads(text)
            if m["type"] == "robot":
                self.placements.append(m)
            if m["type"] != "step":
                continue
            self.steps.append(m["kind"])
            if m["kind"] == "consent":
                await ws.write_message(json.dumps({"type": "consent"}))
            elif m["kind"] == "walk":
                if walker is not None:
                    walker.cancel()
                walker = asyncio.ensure_future(self.walk(ws, m))
            elif m["kind"] == "questions":
                answers = {q["id"]: self.answer for q in m["questions"]}
                await ws.write_message(json.dumps({"type": "answers", "trial": m["trial"],
                                                   "answers": answers, "shown": time.time() * 1000}))
            elif m["kind"] == "end":
                self.code = m["code"]
                ws.close()
                return

    def count(self):
        return sum(len(s) for s in self.sent.values())

    async def walk(self, ws, m):
        try:
            await self.walk_route(ws, m)
        except tornado.websocket.WebSocketClosedError:
            pass

    async def walk_route(self, ws, m):
        graph = self.graphs["practice" if m["practice"] else "study"]
        x, y = m["pose"]["x"], m["pose"]["y"]
        start = min(range(graph.num_vertices()),
                    key=lambda v: math.hypot(graph.positions[v][0] - x, graph.positions[v][1] - y))
        goal = min(range(graph.num_vertices()),
                   key=lambda v: math.hypot(graph.positions[v][0] - m["goal"]["x"],
                                            graph.positions[v][1] - m["goal"]["y"]))
        path = shortest_path(graph, start, goal)
        points = [graph.positions[v] for v in path]
        seq, trial = m["next_seq"], m["trial"]
        sent = self.sent.setdefault(trial, [])
        step = self.speed * 0.1
        for (ax, ay), (bx, by) in zip(points, points[1:]):
            yaw = math.atan2(by - ay, bx - ax)
            n = max(1, int(math.ceil(math.hypot(bx - ax, by - ay) / step)))
            for i in range(1, n + 1):
                if self.stop_after is not None and self.count() >= self.stop_after:
                    ws.close()
                    return
                f = i / n
                await ws.write_message(json.dumps({
                    "type": "pose", "trial": trial, "seq": seq, "t": time.time(),
                    "x": ax + f * (bx - ax), "y": ay + f * (by - ay), "yaw": yaw}))
                sent.append(seq)
                seq += 1
                await asyncio.sleep(0.1)
        while True:  # stand at the goal until the server moves on
            await ws.write_message(json.dumps({
                "type": "pose", "trial": trial, "seq": seq, "t": time.time(),
                "x": points[-1][0], "y": points[-1][1], "yaw": 0.0}))
            sent.append(seq)
            seq += 1
            await asyncio.sleep(0.1)


def shortest_path(graph, start, goal):
    dist = graph.path_distances(goal)
    path = [start]
    while path[-1] != goal:
        here = path[-1]
        path.append(min(graph.adjacent(here),
                        key=lambda w: dist[w] + graph.euclid_dist(here, w)))
    return path


def load_graphs(study_file):
    with open(study_file) as f:
        doc = yaml.safe_load(f)
    return {"practice": hm.load_graph_yaml(doc["practice"]["graph"]),
            "study": hm.load_graph_yaml(doc["graph"])}


def skip_reason_without_ros():
    if find_program("guidance_controller") is None:
        return "guidance_controller is not built"
    return None


if __name__ == "__main__":
    sys.exit("a helper module of the study tests, not a test")
