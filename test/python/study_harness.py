"""What the study server's tests share (test_study_server.py, test_study_browser.py,
test_study_e2e.py): a ROS master of their own on a free port, the graph of the practice map, a
study file, the server started as the study_server node would be, and scripted participants that
talk to it over the websocket the way the page does: Bot walks the graph's shortest path at a
given speed, ModelBot walks by the hand-coded human model, reacting to the robots the page shows.
With STUDY_LOG=FILE the servers' logs are appended to FILE (for debugging a failure)."""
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
        self.enrolled = asyncio.Event()  # set at the first step the server shows

    async def run(self):
        ws = self.ws = await tornado.websocket.websocket_connect(self.url)
        await ws.write_message(json.dumps({"type": "hello", "pid": self.pid}))
        walker = None
        while True:
            text = await ws.read_message()
            if text is None:
                return
            m = json.loads(text)
            self.receive(m)
            if m["type"] != "step":
                continue
            self.steps.append(m["kind"])
            self.enrolled.set()
            if walker is not None and m["kind"] != "walk":
                walker.cancel()  # the walk is over (it stood at the goal until now)
                walker = None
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

    def receive(self, m):
        """Every message from the server, before run() acts on it."""
        if m["type"] == "robot":
            self.placements.append(m)

    async def send_pose(self, ws, trial, x, y, yaw):
        sent = self.sent.setdefault(trial, [])
        await ws.write_message(json.dumps({
            "type": "pose", "trial": trial, "seq": self.seq, "t": time.time(),
            "x": x, "y": y, "yaw": yaw}))
        sent.append(self.seq)
        self.seq += 1

    async def walk_edge(self, ws, trial, a, b):
        """From point a to point b at self.speed, a pose every 0.1 s, the last one at b; poses
        on the straight line, so the server's distance (the sum of pose-to-pose segments) adds
        up to |b - a|. False when stop_after ended it."""
        (ax, ay), (bx, by) = a, b
        yaw = math.atan2(by - ay, bx - ax)
        n = max(1, int(math.ceil(math.hypot(bx - ax, by - ay) / (self.speed * 0.1))))
        for i in range(1, n + 1):
            if self.stop_after is not None and self.count() >= self.stop_after:
                ws.close()
                return False
            f = i / n
            await self.send_pose(ws, trial, ax + f * (bx - ax), ay + f * (by - ay), yaw)
            await asyncio.sleep(0.1)
        return True

    def count(self):
        return sum(len(s) for s in self.sent.values())

    async def walk(self, ws, m):
        try:
            await self.walk_route(ws, m)
        except tornado.websocket.WebSocketClosedError:
            pass

    def route_ends(self, m):
        """(graph key, start node, goal node) of a walk message: the nodes nearest to the pose
        and to the goal marker."""
        key = "practice" if m["practice"] else "study"
        graph = self.graphs[key]

        def nearest(x, y):
            return min(range(graph.num_vertices()),
                       key=lambda v: math.hypot(graph.positions[v][0] - x, graph.positions[v][1] - y))
        return key, nearest(m["pose"]["x"], m["pose"]["y"]), nearest(m["goal"]["x"], m["goal"]["y"])

    async def walk_route(self, ws, m):
        key, start, goal = self.route_ends(m)
        graph = self.graphs[key]
        points = [graph.positions[v] for v in shortest_path(graph, start, goal)]
        self.seq, trial = m["next_seq"], m["trial"]
        for a, b in zip(points, points[1:]):
            if not await self.walk_edge(ws, trial, a, b):
                return
        await self.stand(ws, trial, points[-1], 0.0)

    async def stand(self, ws, trial, point, yaw):
        """Stands at point (a pose every 0.1 s) until the server moves on."""
        while True:
            await self.send_pose(ws, trial, point[0], point[1], yaw)
            await asyncio.sleep(0.1)


class ModelBot(Bot):
    """A scripted participant walking by the hand-coded human model (multi_robot_guidance.
    human_model, `models` {"practice", "study"}: HumanModel) from what the page shows, as
    simulated_human walks from what the controller publishes: at each node it waits until the
    server has said the controller acted on its arrival there (the `node` message, at most
    answer_timeout s, start_timeout s at the start, where the controller may still be starting;
    else (trial, node) is listed in `unanswered`; standing poses meanwhile), perceives the robots
    the page was sent (hm.perceive: the arrow of a robot at this node, the most recently placed
    robot at another node visible from here; an arrow's node is the adjacent node in the arrow's
    direction), draws the next node from the model (random.Random("<seed>:<pid>:<trial>")) and
    walks the edge at `speed` m/s, poses at 10 Hz, to the goal node. So its walk is a walk on
    the graph, and the distance the server records is the graph length of its node sequence.
    The practice walk takes the shortest path (it is not analysed). `decisions` lists
    (trial, node, dir, vis_robot, point_to, goal, next) as it decided."""

    def __init__(self, url, pid, graphs, models, seed=0, speed=20.0, answer_timeout=10.0,
                 start_timeout=60.0, **kwargs):
        super().__init__(url, pid, graphs, speed=speed, **kwargs)
        self.models, self.seed = models, seed
        self.answer_timeout, self.start_timeout = answer_timeout, start_timeout
        self.robots = {}      # robot id -> [node, arrow's node (-1 none), placement order]
        self.order = 0
        self.answered = []    # nodes of the `node` messages of the walk, in order
        self.arrived = asyncio.Event()
        self.decisions = []
        self.unanswered = []
        self.key = "study"

    def receive(self, m):
        super().receive(m)
        if m["type"] == "step" and m["kind"] == "walk":
            self.robots, self.answered = {}, []
            self.key = "practice" if m["practice"] else "study"
        elif m["type"] == "robot":
            if m["event"] == "released":
                self.robots.pop(m["id"], None)
                return
            graph = self.graphs[self.key]
            arrow = -1
            if m["arrow"] is not None:
                arrow = min(graph.adjacent(m["node"]), key=lambda w: hm.abs_angle_diff(
                    graph.node_angle(m["node"], w), m["arrow"]))
            if m["event"] == "placed" or m["id"] not in self.robots:
                self.order += 1
                self.robots[m["id"]] = [m["node"], arrow, self.order]
            else:
                self.robots[m["id"]][1] = arrow
        elif m["type"] == "node":
            self.answered.append(m["node"])
            self.arrived.set()

    async def wait_answer(self, ws, trial, node, since, point, yaw, timeout):
        """Until a `node` message for node has come after the first `since` of the walk."""
        deadline = time.time() + timeout
        while node not in self.answered[since:]:
            if time.time() > deadline:
                self.unanswered.append((trial, node))
                return
            self.arrived.clear()
            try:
                await asyncio.wait_for(self.arrived.wait(), 0.1)
            except asyncio.TimeoutError:
                await self.send_pose(ws, trial, point[0], point[1], yaw)

    async def walk_route(self, ws, m):
        if m["practice"]:
            return await super().walk_route(ws, m)
        key, node, goal = self.route_ends(m)
        graph, model = self.graphs[key], self.models[key]
        self.seq, trial = m["next_seq"], m["trial"]
        rng = hm.make_rng("%s:%s:%d" % (self.seed, self.pid, trial))
        cur_dir, yaw, since = hm.discretize_angle(m["pose"]["yaw"]), m["pose"]["yaw"], 0
        while node != goal:
            await self.wait_answer(ws, trial, node, since, graph.positions[node], yaw,
                                   self.answer_timeout if self.decisions and
                                   self.decisions[-1][0] == trial else self.start_timeout)
            vis_robot, point_to = hm.perceive(model, node, list(self.robots.values()))
            nxt = hm.sample(model.motion(node, cur_dir, vis_robot, point_to, goal), rng)
            self.decisions.append((trial, node, cur_dir, vis_robot, point_to, goal, nxt))
            since = len(self.answered)
            if not await self.walk_edge(ws, trial, graph.positions[node], graph.positions[nxt]):
                return
            yaw = graph.node_angle(node, nxt)
            cur_dir, node = hm.discretize_angle(yaw), nxt
        await self.stand(ws, trial, graph.positions[goal], yaw)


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


def load_models(study_file):
    """{"practice", "study"}: the hand-coded human model (the study file's model preset) on each
    map, for ModelBot."""
    with open(study_file) as f:
        doc = yaml.safe_load(f)
    params = hm.ModelParams.preset(doc.get("model", "exp2"))
    return {"practice": hm.HumanModel.from_files(doc["practice"]["graph"], doc["practice"]["map"], params),
            "study": hm.HumanModel.from_files(doc["graph"], doc["map"], params)}


def skip_reason_without_ros():
    if find_program("guidance_controller") is None:
        return "guidance_controller is not built"
    return None


if __name__ == "__main__":
    sys.exit("a helper module of the study tests, not a test")
