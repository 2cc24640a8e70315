"""study_server: the paper's Experiment 2 as a browser study (docs/study.md).

Serves a web page (tornado) on ~host:~port. Each browser opens a websocket and is one
participant (their id from ?pid=): consent, a practice run, the instances of the study file in
a counterbalanced order with a questionnaire after each, an end page with a completion code.
While a participant walks, the server bridges their browser to a guidance controller of their
own: one `guidance_controller` process per participant, started by this node in the namespace
`<this node>/p<enrolment index>` (so episodes of different participants never meet), with the
policy assigned to the participant (between subjects; the practice run uses its own controller
on the practice map). The avatar's pose (10 Hz) goes to the controller as `person_pose`
(geometry_msgs/PoseStamped in ~frame_id) and as the tf frame ~frame_id -> `p<index>/person`;
the controller's `robot_placements` and `guidance_controller/guidance_state` come back to the
page as robots with arrows, and every sample and event goes to the study database
(multi_robot_guidance.study_db).

Parameters (default) -- command-line flags --study, --db, --host, --port override the first four:
  ~study_file (the package's studies/exp2_grid.yaml)   the study file (multi_robot_guidance.study_file)
  ~db ("": ~/.ros/multi_robot_guidance/studies/<study name>.sqlite)   SQLite file or postgresql:// URL
  ~host ("127.0.0.1")        address to listen on ("0.0.0.0" for an online study)
  ~port (8080)               TCP port (0: any free port, printed)
  ~walking_speed (0.0)       m/s of the avatar; 0 = the study file's walking_speed (default 1.0)
  ~commit_period (0.5)       s between database commits (<= 1)
  ~controller_wait (60.0)    s to wait for a participant's controller to come up
  ~idle_timeout (600.0)      s after a participant's browser went away before their controller stops
  ~frame_id ("map"), ~child_frame_id ("person")   tf frames (the child is prefixed p<index>/)
  ~three_dir ("/usr/share/javascript/three")      three.js of Debian's libjs-three, served at /three/
"""
import argparse
import base64
import bisect
import collections
import concurrent.futures
import ctypes
import json
import math
import os
import re
import signal
import subprocess
import sys
import threading
import time
import uuid

import numpy as np
import tornado.httpserver
import tornado.ioloop
import tornado.netutil
import tornado.web
import tornado.websocket

from multi_robot_guidance import human_model as hm
from multi_robot_guidance.programs import find_program
from multi_robot_guidance.simulated_human import unknown_private_params, yaw_quaternion
from multi_robot_guidance.study_db import DatabaseError, StudyDB
from multi_robot_guidance.study_file import Study, StudyError

WEB_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "study_web")
PACKAGE_DIR = os.path.dirname(os.path.dirname(os.path.dirname(os.path.realpath(__file__))))
WALL_HEIGHT = 2.5
# m from the goal node at which a walk ends (once the controller also has the person there)
GOAL_RADIUS = 1.5
EVENT_NAMES = {0: "placed", 1: "pointed", 2: "released"}
# the receipt times of a walk's last poses kept for the latency of the robot events (30 s at 10 Hz)
POSE_TIMES = 300

KNOWN_PARAMS = frozenset((
    "study_file", "db", "host", "port", "walking_speed", "commit_period", "controller_wait",
    "idle_timeout", "frame_id", "child_frame_id", "three_dir"))


class ServerError(RuntimeError):
    pass


# ---- maps as the page draws them ----------------------------------------------------------------

def wall_rectangles(occupied):
    """Axis-aligned rectangles (x0, y0, x1, y1) in cells, end exclusive, that cover the True
    cells of a 2-D array exactly: runs of each row, merged with the same run of the rows below."""
    rects, open_runs = [], {}
    height = occupied.shape[0]
    for y in range(height + 1):
        runs = {}
        if y < height:
            edges = np.diff(np.concatenate(([0], occupied[y].astype(np.int8), [0])))
            runs = dict.fromkeys(zip(np.flatnonzero(edges == 1).tolist(),
                                     np.flatnonzero(edges == -1).tolist()))
        next_open = {}
        for run in runs:
            next_open[run] = open_runs.pop(run, y)
        for (x0, x1), y0 in open_runs.items():
            rects.append((x0, y0, x1, y))
        open_runs = next_open
    return rects


class MapData:
    """A map and graph as the server and the page use them."""

    def __init__(self, map_file, graph_file):
        self.map_file, self.graph_file = map_file, graph_file
        self.grid = hm.load_map_yaml(map_file)
        self.graph = hm.load_graph_yaml(graph_file)
        g = self.grid
        occupied = g.cells == hm.CELL_OCCUPIED
        blocked = g.cells != hm.CELL_FREE
        r = g.resolution
        walls = [[round(g.origin_x + x0 * r, 4), round(g.origin_y + y0 * r, 4),
                  round(g.origin_x + x1 * r, 4), round(g.origin_y + y1 * r, 4)]
                 for x0, y0, x1, y1 in wall_rectangles(occupied)]
        self.json = json.dumps({
            "width": g.width, "height": g.height, "resolution": r,
            "origin": [g.origin_x, g.origin_y], "wall_height": WALL_HEIGHT,
            # row-major from the bottom row, 1 = the avatar may not enter (occupied or unknown)
            "blocked": base64.b64encode(np.packbits(blocked.reshape(-1)).tobytes()).decode("ascii"),
            "walls": walls})

    def inside(self, x, y):
        return self.grid.in_bounds(*self.grid.world_to_cell(x, y))


# ---- a participant's controller ------------------------------------------------------------------

def _die_with_parent():
    """preexec_fn: the child gets SIGTERM when this server dies (also by SIGKILL)."""
    try:
        ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG
    except OSError:
        pass


class Guide:
    """One guidance_controller process in the namespace `ns`, and its topics. Constructing it
    is cheap (the IOLoop does it); the process and the topics come up in start_episode, which
    runs in a worker thread: forking this process and registering topics with the master take
    tens to hundreds of milliseconds, which on the IOLoop would delay every participant."""

    def __init__(self, server, ns, route, policy, on_state, on_placement):
        self.server, self.ns, self.route, self.policy = server, ns, route, policy
        self.program = find_program("guidance_controller")
        if self.program is None:
            raise ServerError("guidance_controller not found (build the workspace, source devel/setup.bash)")
        self.on_state, self.on_placement = on_state, on_placement
        self.lock = threading.Lock()  # open / stop
        self.process, self.pose_pub, self.subs, self.stopped = None, None, [], False

    def _open(self):
        """Starts the process and the topics (once; blocking); False once stopped."""
        import rospy
        from geometry_msgs.msg import PoseStamped
        from multi_robot_guidance.msg import GuidanceState, RobotPlacement
        with self.lock:
            if self.stopped:
                return False
            if self.process is not None:
                return True
            study = self.server.study
            args = [self.program, "__name:=guidance_controller", "__ns:=" + self.ns,
                    "_policy:=" + self.policy, "_frame_id:=" + self.server.frame_id]
            if self.policy == "vi":
                args.append("_policy_solver_ns:=" + study.policy_solver_ns)
            else:
                args += ["_map_file:=" + self.route.map_file, "_graph_file:=" + self.route.graph_file,
                         "_model:=" + study.model, "_max_robots:=%d" % study.max_robots]
            # PR_SET_PDEATHSIG fires when the *thread* that started the child ends: this runs on
            # a thread of the server's executor, which lives as long as the server
            self.process = subprocess.Popen(args, stdout=subprocess.DEVNULL, preexec_fn=_die_with_parent)
            self.subs = [
                rospy.Subscriber(self.ns + "/guidance_controller/guidance_state", GuidanceState,
                                 self.on_state, queue_size=100, tcp_nodelay=True),
                rospy.Subscriber(self.ns + "/robot_placements", RobotPlacement, self.on_placement,
                                 queue_size=1000, tcp_nodelay=True)]
            self.PoseStamped = PoseStamped
            self.pose_pub = rospy.Publisher(self.ns + "/person_pose", PoseStamped, queue_size=10)
            return True

    def start_episode(self, goal, robots, start_node, start_dir):
        """Blocking (run it in a thread): starts the controller if it is not running, waits for
        it, starts an episode; returns its number and the time of the answer (the episode's
        first placements were published before it)."""
        import rospy
        from multi_robot_guidance.srv import StartEpisode, StartEpisodeRequest
        if not self._open():
            raise ServerError("the guidance_controller of %s was stopped" % self.ns)
        name = self.ns + "/guidance_controller/start_episode"
        deadline = time.time() + self.server.controller_wait
        service_up = False
        while True:
            if self.process.poll() is not None:
                raise ServerError("the guidance_controller of %s exited with status %d"
                                  % (self.ns, self.process.returncode))
            try:
                # (asked once: each wait_for_service is a call to the master and a connection
                # to the service, which 20 participants starting at once made hundreds a second)
                if not service_up:
                    rospy.wait_for_service(name, timeout=1.0)
                    service_up = True
                # The episode's first placement comes at once and robot_placements is not
                # latched: start only when the topics to and from the controller are connected.
                if all(t.get_num_connections() > 0 for t in self.subs + [self.pose_pub]):
                    break
                time.sleep(0.05)
            except rospy.ROSException:
                pass
            if time.time() > deadline:
                raise ServerError("no %s (with its topics connected) within %.0f s"
                                  % (name, self.server.controller_wait))
        response = rospy.ServiceProxy(name, StartEpisode)(StartEpisodeRequest(
            goal=goal, robots=robots, start_node=start_node, start_dir=start_dir))
        if not response.success:
            raise ServerError("%s refused the episode: %s" % (name, response.message))
        return response.episode, time.time()

    def publish_pose(self, x, y, yaw):
        """Publishes the pose once the topics are up (before that no controller listens)."""
        import rospy
        if self.pose_pub is None:
            return
        msg = self.PoseStamped()
        msg.header.stamp = rospy.Time.now()
        msg.header.frame_id = self.server.frame_id
        msg.pose.position.x, msg.pose.position.y = x, y
        (msg.pose.orientation.x, msg.pose.orientation.y, msg.pose.orientation.z,
         msg.pose.orientation.w) = yaw_quaternion(yaw)
        self.pose_pub.publish(msg)
        self.server.broadcast_tf(self.ns.rsplit("/", 1)[-1], msg)

    def stop(self):
        with self.lock:
            self.stopped = True
        for sub in self.subs:
            sub.unregister()
        if self.pose_pub is not None:
            self.pose_pub.unregister()
        if self.process is not None and self.process.poll() is None:
            self.process.terminate()
            try:
                self.process.wait(timeout=5)
            except subprocess.TimeoutExpired:
                self.process.kill()


# ---- a participant's visit -----------------------------------------------------------------------

class Participant:
    """The steps of one visit: consent, practice walk, (walk, questions) per instance, end."""

    def __init__(self, server, row, record=True):
        self.server, self.study, self.row, self.record = server, server.study, row, record
        self.pid = row["pid"]
        self.order = [int(i) for i in row["instance_order"].split(",") if i != ""]
        self.steps = [("consent", None), ("walk", 0)]
        for k in range(1, len(self.order) + 1):
            self.steps += [("walk", k), ("questions", k)]
        self.steps.append(("end", None))
        self.socket = None
        self.guide = None          # (Guide, map key)
        self.walk = None           # the trial being walked: dict
        self.left_at = None

    # where the participant is
    def step(self):
        return self.steps[min(self.row["step"], len(self.steps) - 1)]

    def route(self, trial):
        if trial == 0:
            return self.study.practice, self.study.practice_policy, -1, "practice"
        instance = self.order[trial - 1]
        return self.study.instances[instance], self.row["policy"], instance, "study"

    def put(self, sql, params):
        if self.record:
            self.server.db.put(sql, params)

    def event(self, kind, **fields):
        if not self.record:
            return
        row = {"pid": self.pid, "trial": self.walk["trial"] if self.walk else -1, "t": time.time(),
               "kind": kind}
        row.update(fields)
        self.server.db.insert("events", row)

    def send(self, message):
        if self.socket is not None:
            try:
                self.socket.write_message(json.dumps(message))
            except tornado.websocket.WebSocketClosedError:
                pass

    def advance(self):
        self.row["step"] += 1
        self.put("UPDATE participants SET step = ? WHERE pid = ?", (self.row["step"], self.pid))
        if self.step()[0] == "end":
            self.row["finished"] = time.time()
            self.put("UPDATE participants SET finished = ? WHERE pid = ?", (self.row["finished"], self.pid))
            self.stop_guide()
        self.show()

    # what the page shows
    def show(self):
        kind, trial = self.step()
        if kind == "consent":
            self.send({"type": "step", "kind": "consent", "practice_robots": self.study.practice.robots,
                       "instances": len(self.order)})
        elif kind == "walk":
            self.server.loop.add_callback(self.start_walk, trial)
        elif kind == "questions":
            self.send({"type": "step", "kind": "questions", "trial": trial,
                       "of": len(self.order), "questions": self.study.questions,
                       "scale": self.study.scale})
        else:
            self.send({"type": "step", "kind": "end", "code": self.row["completion_code"]})

    def walk_message(self):
        w = self.walk
        route = w["route"]
        mapdata = self.server.maps[w["map"]]
        goal = mapdata.graph.positions[route.goal]
        return {"type": "step", "kind": "walk", "trial": w["trial"], "of": len(self.order),
                "practice": w["trial"] == 0, "map": "/map/%s.json" % w["map"],
                "pose": {"x": w["x"], "y": w["y"], "yaw": w["yaw"]},
                "goal": {"x": goal[0], "y": goal[1]}, "next_seq": w["seq"],
                "speed": self.server.walking_speed, "visibility": 30.0,
                "time_left": max(0.0, self.study.time_limit - (time.time() - w["started"])),
                "robots": list(w["robots"].values())}

    # walking
    async def start_walk(self, trial):
        if self.walk is not None and self.walk["trial"] == trial:
            self.send(self.walk_message())  # a reload: the same walk goes on
            return
        route, policy, instance, key = self.route(trial)
        mapdata = self.server.maps[key]
        start = mapdata.graph.positions[route.start_node]
        walk = {"trial": trial, "route": route, "policy": policy, "map": key, "episode": None,
                "pending": [], "robots": {}, "x": start[0], "y": start[1],
                "yaw": hm.bin_center_angle(route.start_dir), "seq": 0, "distance": 0.0,
                "started": time.time(), "node": None, "placed": 0, "last_pose_t": None,
                "done": False, "at_goal": False, "episode_t": None,
                "pose_times": collections.deque(maxlen=POSE_TIMES),
                # the latest GuidanceState (the one in force at its node), the RobotPlacement
                # messages of the episode received, a node state not yet announced to the page
                "state": None, "events_seen": 0, "announce": None}
        start_node, robots = route.start_node, route.robots
        resumed = None
        if self.record:  # a database read: not on the IOLoop
            resumed = await self.server.loop.run_in_executor(
                self.server.executor, self.server.resume_point, self.pid, trial)
            if self.walk is not None and self.walk["trial"] == trial:
                self.send(self.walk_message())  # the page came back while we read
                return
        if resumed is not None:
            walk.update(resumed)
            start_node = -1  # the controller takes the node from the next pose
            robots = max(0, route.robots - walk["placed"])
        elif self.record:
            shortest = mapdata.graph.path_distances(route.start_node)[route.goal]
            self.server.db.insert("trials", {
                "pid": self.pid, "trial": trial, "instance": instance, "map": route.map_file,
                "graph": route.graph_file, "policy": policy, "start_node": route.start_node,
                "start_dir": route.start_dir, "goal": route.goal, "robots": route.robots,
                "shortest": shortest, "started": walk["started"]})
        self.walk = walk
        self.event("resume" if resumed is not None else "start", node=route.start_node)
        self.server.loop.call_later(self.study.time_limit - (time.time() - walk["started"]),
                                    self.check_time, walk)
        if robots == 0:
            # nothing left to place (the controller takes 1..max_robots): the walk ends at the
            # goal marker alone
            walk["episode"], walk["at_goal"], walk["pending"] = -1, True, []
            self.send(self.walk_message())
            return
        guide = self.ensure_guide(key, route, policy)
        self.send(self.walk_message())
        try:
            episode, walk["episode_t"] = await self.server.loop.run_in_executor(
                self.server.executor, guide.start_episode, route.goal, robots, start_node,
                route.start_dir)
        except Exception as e:  # the controller did not come up, or refused
            self.server.log("participant %s: %s" % (self.pid, e), error=True)
            self.send({"type": "error", "message": "The guidance system is not available; "
                                                   "please tell the experimenter."})
            return
        if self.walk is not walk:
            return
        walk["episode"] = episode
        self.event("episode", episode=episode, detail=policy)
        for kind, msg in walk.pop("pending"):
            (self.on_state if kind == "state" else self.on_placement)(msg)

    def ensure_guide(self, key, route, policy):
        if self.guide is not None and self.guide[1] == (key, policy):
            return self.guide[0]
        self.stop_guide()
        ns = "%s/p%s%s" % (self.server.ns, self.row["enrol_index"], "_practice" if key == "practice" else "")
        guide = Guide(self.server, ns, route, policy,
                      lambda m: self.server.loop.add_callback(self.on_state, m),
                      lambda m: self.server.loop.add_callback(self.on_placement, m))
        self.guide = (guide, (key, policy))
        return guide

    def stop_guide(self):
        if self.guide is not None:
            guide, self.guide = self.guide[0], None
            threading.Thread(target=guide.stop, daemon=True).start()

    def on_pose(self, m):
        w = self.walk
        if w is None or w["done"] or m.get("trial") != w["trial"]:
            return
        try:
            seq, x, y, yaw = int(m["seq"]), float(m["x"]), float(m["y"]), float(m["yaw"])
            client_t = float(m.get("t", 0.0))
        except (KeyError, TypeError, ValueError):
            self.server.log("participant %s: a pose without seq, x, y, yaw ignored: %r" % (self.pid, m))
            return
        if not all(map(math.isfinite, (x, y, yaw))) or not self.server.maps[w["map"]].inside(x, y):
            self.server.log("participant %s: pose (%r, %r, %r) off the map ignored" % (self.pid, x, y, yaw))
            return
        now = time.time()
        w["distance"] += math.hypot(x - w["x"], y - w["y"])
        w["x"], w["y"], w["yaw"], w["seq"], w["last_pose_t"] = x, y, yaw, max(w["seq"], seq + 1), now
        w["pose_times"].append(now)
        self.put("INSERT INTO samples (pid, trial, seq, t, client_t, x, y, yaw) VALUES "
                 "(?, ?, ?, ?, ?, ?, ?, ?) ON CONFLICT DO NOTHING",
                 (self.pid, w["trial"], seq, now, client_t, x, y, yaw))
        if self.guide is not None:
            self.guide[0].publish_pose(x, y, yaw)
        self.check_goal()

    def on_state(self, msg):
        w = self.walk
        if w is None or w["done"]:
            return
        if w["episode"] is None:
            w["pending"].append(("state", msg))
            return
        if msg.episode != w["episode"]:
            return
        self.record_decision(w, msg)
        if msg.cur_node != w["node"] and msg.locations_processed > 0:
            w["node"] = msg.cur_node
            latency = (time.time() - w["last_pose_t"]) * 1000.0 if w["last_pose_t"] else None
            self.event("node", episode=msg.episode, node=msg.cur_node, latency_ms=latency,
                       x=w["x"], y=w["y"])
        if msg.at_goal:
            w["at_goal"] = True
            self.check_goal()

    def record_decision(self, w, msg):
        """At a node change of the controller's state: the decision taken at the node left (the
        latest state there, after the controller acted: the robots it placed, the arrow it
        showed) and the node reached, into `decisions`; a new node is announced to the page
        (announce_node) once the placements its state follows from have been sent."""
        last = w["state"]
        w["state"] = msg
        if msg.cur_node < 0 or (last is not None and last.cur_node == msg.cur_node):
            return
        if last is not None and last.cur_node >= 0:
            self.put("INSERT INTO decisions (pid, trial, episode, t, node, dir, vis_robot, point_to, "
                     "robots_left, goal, next) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                     (self.pid, w["trial"], msg.episode, time.time(), last.cur_node, last.cur_dir,
                      last.vis_robot, last.point_to, last.robots_left, last.goal, msg.cur_node))
        w["announce"] = msg
        self.announce_node(w)

    def announce_node(self, w):
        """Tells the page {"type": "node", "trial", "node"} once the controller has acted on the
        person's arrival at a node (its state there has come, and every RobotPlacement message
        that state follows from, GuidanceState.events_published, has been sent to the page
        before): a scripted participant decides only then, as simulated_human waits for the
        state's echo; the page itself ignores it."""
        state = w["announce"]
        if state is not None and w["events_seen"] >= state.events_published:
            w["announce"] = None
            self.send({"type": "node", "trial": w["trial"], "node": state.cur_node})

    def check_goal(self):
        """The walk ends once the controller has the person at the goal node and the avatar is
        within GOAL_RADIUS of the goal marker."""
        w = self.walk
        if w is not None and not w["done"] and w["at_goal"]:
            gx, gy = self.server.maps[w["map"]].graph.positions[w["route"].goal]
            if math.hypot(w["x"] - gx, w["y"] - gy) <= GOAL_RADIUS:
                self.finish("goal")

    def on_placement(self, msg):
        w = self.walk
        if w is None or w["done"]:
            return
        if w["episode"] is None:
            w["pending"].append(("placement", msg))
            return
        if msg.episode != w["episode"]:
            return
        w["events_seen"] += 1
        try:
            self.show_placement(w, msg)
        finally:
            self.announce_node(w)

    def show_placement(self, w, msg):
        graph = self.server.maps[w["map"]].graph
        if not 0 <= msg.node < graph.num_vertices():
            self.server.log("participant %s: placement at unknown node %d ignored" % (self.pid, msg.node))
            return
        kind = EVENT_NAMES.get(msg.event)
        if kind is None:
            self.server.log("participant %s: unknown placement event %d ignored" % (self.pid, msg.event))
            return
        x, y = graph.positions[msg.node]
        arrow = None
        if 0 <= msg.point_to < graph.num_vertices():
            arrow = graph.node_angle(msg.node, msg.point_to)
        robot = {"id": msg.robot_id, "node": msg.node, "x": x, "y": y, "arrow": arrow,
                 "stop": msg.node == w["route"].goal}
        if kind == "released":
            w["robots"].pop(msg.robot_id, None)
        else:
            w["robots"][msg.robot_id] = robot
            w["placed"] += kind == "placed"
        self.send(dict(robot, type="robot", event=kind))
        self.event(kind, episode=msg.episode, robot_id=msg.robot_id, node=msg.node,
                   point_to=msg.point_to, x=x, y=y, latency_ms=self.answer_latency(w, msg.header.stamp))

    @staticmethod
    def answer_latency(w, stamp):
        """Location in -> placement out: ms from the server's receipt of the pose that a
        controller message stamped `stamp` answered (the last pose received before that time on
        the same clock) to now, once the message has been written to the websocket. None for
        the episode's first placements (they answer start_episode, not a pose)."""
        t = stamp.to_sec()
        if w["episode_t"] is None or t < w["episode_t"]:
            return None
        i = bisect.bisect_right(w["pose_times"], t)
        return (time.time() - w["pose_times"][i - 1]) * 1000.0 if i > 0 else None

    def check_time(self, walk):
        if self.walk is walk and not walk["done"]:
            self.finish("timeout")

    def finish(self, outcome):
        w = self.walk
        w["done"] = True
        if outcome == "goal":
            # the walk ends up to GOAL_RADIUS before the goal node: the distance counts the
            # straight rest of the way, so a shortest walk has normalised distance 1
            gx, gy = self.server.maps[w["map"]].graph.positions[w["route"].goal]
            w["distance"] += math.hypot(gx - w["x"], gy - w["y"])
        self.event(outcome, node=w["node"], x=w["x"], y=w["y"])
        self.put("UPDATE trials SET ended = ?, outcome = ?, distance = ? WHERE pid = ? AND trial = ?",
                 (time.time(), outcome, w["distance"], self.pid, w["trial"]))
        self.send({"type": "reached" if outcome == "goal" else "timeout", "trial": w["trial"]})
        self.walk = None
        if not self.record:  # the preview walks the practice route again and again
            self.server.loop.call_later(2.0, self.show)
            return
        self.advance()

    # answers
    def on_answers(self, m):
        kind, trial = self.step()
        if kind != "questions" or m.get("trial") != trial:
            return
        answers = m.get("answers")
        ids = [q["id"] for q in self.study.questions]
        if (not isinstance(answers, dict) or sorted(answers) != sorted(ids) or
                any(not isinstance(answers[i], int) or not 1 <= answers[i] <= self.study.scale
                    for i in ids)):
            self.send({"type": "error", "message": "Please answer every question (1-%d)." % self.study.scale})
            return
        now = time.time()
        shown = m.get("shown")
        shown = float(shown) / 1000.0 if isinstance(shown, (int, float)) else None
        for q in ids:
            self.put("INSERT INTO answers (pid, trial, question, value, shown, answered) VALUES "
                     "(?, ?, ?, ?, ?, ?) ON CONFLICT DO NOTHING",
                     (self.pid, trial, q, answers[q], shown, now))
        self.advance()

    def on_consent(self):
        if self.step()[0] == "consent":
            self.put("UPDATE participants SET consented = ? WHERE pid = ?", (time.time(), self.pid))
            self.advance()


# ---- the web side --------------------------------------------------------------------------------

class PageHandler(tornado.web.RequestHandler):
    def get(self):
        with open(os.path.join(WEB_DIR, "study.html"), "rb") as f:
            self.set_header("Content-Type", "text/html; charset=utf-8")
            self.set_header("Cache-Control", "no-store")
            self.write(f.read())


class MapHandler(tornado.web.RequestHandler):
    def initialize(self, server):
        self.server = server

    def get(self, key):
        if key not in self.server.maps:
            raise tornado.web.HTTPError(404)
        self.set_header("Content-Type", "application/json")
        self.write(self.server.maps[key].json)


class Socket(tornado.websocket.WebSocketHandler):
    def initialize(self, server):
        self.server = server
        self.participant = None

    def on_message(self, text):
        try:
            m = json.loads(text)
            kind = m["type"]
        except (ValueError, KeyError, TypeError):
            self.server.log("a websocket message that is not JSON with a 'type' ignored: %.80r" % text)
            return
        if kind == "hello":
            self.participant = self.server.attach(self, m)
            return
        p = self.participant
        if p is None:
            return
        if kind == "pose":
            p.on_pose(m)
        elif kind == "answers":
            p.on_answers(m)
        elif kind == "consent":
            p.on_consent()
        else:
            self.server.log("participant %s: unknown message type %r ignored" % (p.pid, kind))

    def on_close(self):
        if self.participant is not None and self.participant.socket is self:
            self.participant.socket = None
            self.participant.left_at = time.time()


class StudyServer:
    def __init__(self, study, db, host, port, ns, walking_speed=0.0, controller_wait=60.0,
                 idle_timeout=600.0, frame_id="map", child_frame_id="person",
                 three_dir="/usr/share/javascript/three"):
        import tf2_ros
        self.study, self.db, self.ns = study, db, ns.rstrip("/")
        self.walking_speed = walking_speed if walking_speed > 0 else study.walking_speed
        self.controller_wait, self.idle_timeout = controller_wait, idle_timeout
        self.frame_id, self.child_frame_id = frame_id, child_frame_id
        self.tf = tf2_ros.TransformBroadcaster()
        self.maps = {"practice": MapData(study.practice.map_file, study.practice.graph_file),
                     "study": MapData(study.map_file, study.graph_file)}
        if not os.path.isfile(os.path.join(three_dir, "build", "three.module.js")):
            raise ServerError("~three_dir %s has no build/three.module.js (apt-get install libjs-three)"
                              % three_dir)
        self.participants = {}
        self.app = tornado.web.Application([
            (r"/", PageHandler),
            (r"/study", PageHandler),
            (r"/preview", PageHandler),
            (r"/map/(practice|study)\.json", MapHandler, {"server": self}),
            (r"/socket", Socket, {"server": self}),
            (r"/static/(.*)", tornado.web.StaticFileHandler, {"path": WEB_DIR}),
            (r"/three/(.*)", tornado.web.StaticFileHandler, {"path": three_dir}),
        ], websocket_ping_interval=10)
        self.loop = tornado.ioloop.IOLoop.current()
        # the blocking work off the IOLoop: database reads, a controller's start and its
        # start_episode (which waits seconds for the controller); one each per participant at a
        # time, and the threads are made only as needed
        self.executor = concurrent.futures.ThreadPoolExecutor(max_workers=64,
                                                              thread_name_prefix="study_server")
        sockets = tornado.netutil.bind_sockets(port, host)
        self.http = tornado.httpserver.HTTPServer(self.app)
        self.http.add_sockets(sockets)
        self.host, self.port = host, sockets[0].getsockname()[1]
        tornado.ioloop.PeriodicCallback(self.stop_idle, 10000).start()

    def log(self, text, error=False):
        import rospy
        (rospy.logerr if error else rospy.logwarn)("study_server: %s", text)

    def broadcast_tf(self, slot, pose):
        from geometry_msgs.msg import TransformStamped
        t = TransformStamped()
        t.header = pose.header
        t.child_frame_id = slot + "/" + self.child_frame_id
        t.transform.translation.x = pose.pose.position.x
        t.transform.translation.y = pose.pose.position.y
        t.transform.rotation = pose.pose.orientation
        self.tf.sendTransform(t)

    def attach(self, socket, m):
        pid = m.get("pid")
        if m.get("preview"):
            row = {"pid": "preview-" + uuid.uuid4().hex[:8], "enrol_index": "preview" + uuid.uuid4().hex[:6],
                   "policy": self.study.practice_policy, "instance_order": "", "step": 1,
                   "completion_code": ""}
            p = Participant(self, row, record=False)
        else:
            if not isinstance(pid, str) or not pid or len(pid) > 128:
                socket.write_message(json.dumps({"type": "error", "message":
                                                 "No participant id: open the link you were given (…?pid=YOUR_ID)."}))
                return None
            p = self.participants.get(pid)
            if p is None:
                def make_row(index):
                    return {"pid": pid, "enrol_index": index, "policy": self.study.condition(index),
                            "instance_order": ",".join(map(str, self.study.instance_order(index))),
                            "step": 0, "completion_code": self.study.completion_code(pid),
                            "enrolled": time.time(), "user_agent": str(m.get("user_agent", ""))[:300]}
                row, _ = self.db.enrol(pid, make_row)
                p = Participant(self, row)
                self.participants[pid] = p
        if p.socket is not None and p.socket is not socket:
            p.socket.close(4000, "opened in another window")
        p.socket, p.left_at = socket, None
        p.show()
        return p

    def resume_point(self, pid, trial):
        """Where a walk begun before this server started stands: None if it was not begun."""
        rows = self.db.query("SELECT started FROM trials WHERE pid = ? AND trial = ?", (pid, trial))
        if not rows:
            return None
        last = self.db.query("SELECT seq, x, y, yaw FROM samples WHERE pid = ? AND trial = ? "
                             "ORDER BY seq DESC LIMIT 1", (pid, trial))
        placed = self.db.query("SELECT COUNT(*) AS n FROM events WHERE pid = ? AND trial = ? AND "
                               "kind = 'placed'", (pid, trial))
        point = {"started": rows[0]["started"], "placed": int(placed[0]["n"])}
        if last:
            point.update(x=last[0]["x"], y=last[0]["y"], yaw=last[0]["yaw"], seq=last[0]["seq"] + 1)
        return point

    def stop_idle(self):
        now = time.time()
        for p in self.participants.values():
            if p.socket is None and p.left_at is not None and now - p.left_at > self.idle_timeout:
                p.stop_guide()
                p.walk = None
                p.left_at = None

    def shutdown(self):
        for p in self.participants.values():
            if p.guide is not None:
                p.guide[0].stop()
                p.guide = None
        self.executor.shutdown(wait=False, cancel_futures=True)
        self.db.close()


def default_db(study):
    home = os.environ.get("ROS_HOME", os.path.join(os.path.expanduser("~"), ".ros"))
    return os.path.join(home, "multi_robot_guidance", "studies", study.name + ".sqlite")


def main():
    import rospy
    argv = rospy.myargv()[1:]
    parser = argparse.ArgumentParser(
        prog="rosrun multi_robot_guidance study_server",
        usage="rosrun multi_robot_guidance study_server [--study FILE] [--db FILE|URL] [--host H] "
              "[--port P] [_PARAM:=VALUE ...]",
        description="The paper's Experiment 2 as a browser study: serves the page and bridges each "
                    "participant to a guidance controller of their own. Topics, parameters and "
                    "the database: docs/study.md (node reference: docs/nodes.md#study_server).")
    parser.add_argument("--study", help="study file (overrides ~study_file)")
    parser.add_argument("--db", help="SQLite file or postgresql:// URL (overrides ~db)")
    parser.add_argument("--host", help="address to listen on (overrides ~host)")
    parser.add_argument("--port", type=int, help="TCP port (overrides ~port)")
    args = parser.parse_args(argv)
    rospy.init_node("study_server", disable_signals=True)
    for name in unknown_private_params(rospy.get_param_names(), rospy.get_name(), KNOWN_PARAMS):
        # the participants' controllers live below this node's name
        if not re.match(r"p\w+/guidance_controller/", name):
            rospy.logwarn("%s/%s is not a parameter of this node and is ignored (misspelt?); it knows: %s",
                          rospy.get_name(), name, ", ".join(sorted(KNOWN_PARAMS)))
    study_file = args.study or rospy.get_param("~study_file",
                                               os.path.join(PACKAGE_DIR, "studies", "exp2_grid.yaml"))
    try:
        study = Study(study_file)
        target = args.db or rospy.get_param("~db", "") or default_db(study)
        commit_period = float(rospy.get_param("~commit_period", 0.5))
        if not 0 < commit_period <= 1.0:
            raise ServerError("~commit_period must be in (0, 1] s, got %r" % commit_period)
        db = StudyDB(target, commit_period)
        server = StudyServer(
            study, db, args.host or rospy.get_param("~host", "127.0.0.1"),
            args.port if args.port is not None else int(rospy.get_param("~port", 8080)),
            rospy.get_name(), float(rospy.get_param("~walking_speed", 0.0)),
            float(rospy.get_param("~controller_wait", 60.0)),
            float(rospy.get_param("~idle_timeout", 600.0)),
            rospy.get_param("~frame_id", "map"), rospy.get_param("~child_frame_id", "person"),
            rospy.get_param("~three_dir", "/usr/share/javascript/three"))
    except (StudyError, DatabaseError, ServerError, hm.ModelError, OSError) as e:
        rospy.logfatal("study_server: %s", e)
        sys.exit(1)
    url = "http://%s:%d" % ("localhost" if server.host in ("127.0.0.1", "0.0.0.0", "") else server.host,
                            server.port)
    rospy.loginfo("study_server: study %s (%d instances, conditions %s), database %s",
                  study.name, len(study.instances), ", ".join(study.conditions),
                  target if not db.postgres else "PostgreSQL")
    print("study_server: participant URL %s/?pid=PARTICIPANT_ID" % url, flush=True)
    print("study_server: preview URL %s/preview" % url, flush=True)

    def stop(*_):
        server.loop.add_callback_from_signal(server.loop.stop)

    signal.signal(signal.SIGINT, stop)
    signal.signal(signal.SIGTERM, stop)
    try:
        server.loop.start()
    finally:
        server.shutdown()
        rospy.signal_shutdown("study_server stopped")
