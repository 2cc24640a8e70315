"""simulated_human: a person who walks the topological graph following the paper's hand-coded
human motion model (multi_robot_guidance.human_model, a Python implementation independent of the C++
core), reacting to the robots the guidance controller places.

Episode: the service ~start_episode (StartSimulatedEpisode) puts the person at the start node
and direction, calls the controller's `guidance_controller/start_episode` (StartEpisode) and
returns; the person then walks in a thread of its own:
  1. publish `person_location` (PersonLocation, seq_in_episode 0, 1, ...) at the current node;
  2. wait for the controller's latched `guidance_controller/guidance_state` (GuidanceState)
     whose location_seq echoes that seq (the location is re-sent every ~resend_period while
     waiting, so a restarted controller picks the episode up), and until the RobotPlacement
     messages that state follows from (its events_published) have arrived on
     `robot_placements`, at most ~perception_timeout (topics are not ordered among each other);
  3. at the goal, or once ~distance_cap metres are walked, end: publish ~walked_distance and
     ~episode_result (EpisodeResult);
  4. otherwise perceive: the arrow of a robot at the current node (pointToDir), the most recently
     placed robot at another node visible from here (visRobotLoc); draw the next node from the
     motion model; walk there (at ~speed m/s, tf `map` -> `person` interpolated along the edge;
     speed 0 = at once) and go to 1.

Topics: publishes person_location (PersonLocation), ~walked_distance (std_msgs/Float64, latched,
after every step), ~episode_result (EpisodeResult, latched), ~controller_episode (std_msgs/UInt32,
latched: the controller episode the person walks in now, new after a re-attach, so a watcher
follows it); subscribes robot_placements (RobotPlacement; a placement whose pose is not its node
of ~graph_file is warned about: the controller guides on another graph),
guidance_controller/guidance_state (GuidanceState). Services: ~start_episode
(StartSimulatedEpisode). Client: guidance_controller/start_episode (StartEpisode). tf: map ->
person. Remap the controller's names if it runs under another name.

Parameters (default):
  ~graph_file (required)     graph YAML ({id, x, y, edges} list)
  ~map_file (required)       map_server YAML of the map (for visibility)
  ~seed (0)                  the k-th episode of this node draws from random.Random("seed:k")
  ~speed (0.0)               m/s of simulated walking; 0 = as fast as possible
  ~distance_cap (300.0)      m; the crossing step is counted
  ~model ("exp1")            the model: a preset (exp1 or exp2) or a model parameter file
                             (preset: NAME and fields, e.g. fit_human_model's fitted_model.yaml)
  ~visibility_cone (pi/3), ~robot_follow_probability (0.99), ~gaussian_variance (0.1),
  ~gaussian_share (0.9), ~goal_attracts (false), ~unknown_blocks_sight (true): the model,
      overriding the preset where given
  ~visibility_range (0 = unlimited; exp2 preset: 30)  m, strict <
  ~frame_id ("map"), ~child_frame_id ("person")
  ~tf_rate (20.0)            Hz of tf while walking with speed > 0 (and while idle)
  ~echo_timeout (30.0)       s without an echo of a location before the episode is abandoned
  ~resend_period (1.0)       s between re-sends of an unanswered location (the first re-sends
                             come sooner: 0.1 s, doubling up to this)
  ~perception_timeout (2.0)  s to wait for the placements a state reports
  ~controller_wait (10.0)    s to wait for the controller's start_episode service
  ~max_reattach (3)          times an episode re-attaches to a restarted controller: when the
                             controller answers with another episode after it started ours, the
                             person asks it for a new episode from its next location (start_node
                             -1, the goal, the robots not yet placed) and walks on
  ~auto_start (false)        start one episode by itself once the controller is up, with
  ~start_node (0), ~start_dir (0), ~goal (1), ~robots (1)   its instance (for launch files)
"""
import math
import sys
import threading

import rospy
import tf2_ros
from geometry_msgs.msg import Pose, TransformStamped
from std_msgs.msg import Float64, UInt32

from multi_robot_guidance import human_model as hm
from multi_robot_guidance.msg import (EpisodeResult, GuidanceState, PersonLocation,
                                      RobotPlacement)
from multi_robot_guidance.srv import (StartEpisode, StartEpisodeRequest,
                                      StartSimulatedEpisode, StartSimulatedEpisodeResponse)


def yaw_quaternion(yaw):
    return (0.0, 0.0, math.sin(yaw / 2.0), math.cos(yaw / 2.0))


class Abandoned(Exception):
    pass


class ControllerRestarted(Exception):
    """The controller answered with another episode than ours after it had started ours: it was
    restarted (or someone started another episode)."""


class SimulatedHuman:
    def __init__(self):
        self.graph_file = rospy.get_param("~graph_file", "")
        self.map_file = rospy.get_param("~map_file", "")
        if not self.graph_file or not self.map_file:
            raise hm.ModelError("~graph_file and ~map_file must both be set (got '%s', '%s')"
                                % (self.graph_file, self.map_file))
        self.seed = int(rospy.get_param("~seed", 0))
        self.speed = float(rospy.get_param("~speed", 0.0))
        self.distance_cap = float(rospy.get_param("~distance_cap", 300.0))
        self.frame_id = rospy.get_param("~frame_id", "map")
        self.child_frame_id = rospy.get_param("~child_frame_id", "person")
        self.tf_rate = float(rospy.get_param("~tf_rate", 20.0))
        self.echo_timeout = float(rospy.get_param("~echo_timeout", 30.0))
        self.resend_period = float(rospy.get_param("~resend_period", 1.0))
        self.perception_timeout = float(rospy.get_param("~perception_timeout", 2.0))
        self.controller_wait = float(rospy.get_param("~controller_wait", 10.0))
        self.max_reattach = int(rospy.get_param("~max_reattach", 3))
        if self.speed < 0 or self.distance_cap <= 0 or self.tf_rate <= 0:
            raise hm.ModelError("~speed must be >= 0, ~distance_cap and ~tf_rate > 0")

        params = hm.ModelParams.from_option(rospy.get_param("~model", "exp1"))
        for name in ("visibility_cone", "robot_follow_probability", "gaussian_variance",
                     "gaussian_share"):
            setattr(params, name, float(rospy.get_param("~" + name, getattr(params, name))))
        for name in ("goal_attracts", "unknown_blocks_sight"):
            setattr(params, name, bool(rospy.get_param("~" + name, getattr(params, name))))
        if rospy.has_param("~visibility_range"):
            value = float(rospy.get_param("~visibility_range"))
            params.visibility_range = value if value > 0 else math.inf
        self.model = hm.HumanModel.from_files(self.graph_file, self.map_file, params)
        self.graph = self.model.graph
        rospy.loginfo("simulated_human: %d nodes from %s, visibility from %s (range %s), model %s",
                      self.graph.num_vertices(), self.graph_file, self.map_file,
                      params.visibility_range, rospy.get_param("~model", "exp1"))

        self.cv = threading.Condition()
        self.states = {}          # episode -> latest GuidanceState
        self.robots = {}          # episode -> {robot_id: [node, point_to, placement order]}
        self.placed_count = {}    # episode -> PLACED events seen
        self.events_seen = {}     # episode -> RobotPlacement messages seen
        self.latest_state = None  # the last GuidanceState of any episode
        self.placement_order = 0
        self.episodes_started = 0
        self.worker = None
        self.abort = threading.Event()
        self.position = (0.0, 0.0)
        self.yaw = 0.0

        self.tf = tf2_ros.TransformBroadcaster()
        self.location_pub = rospy.Publisher("person_location", PersonLocation, queue_size=100)
        self.distance_pub = rospy.Publisher("~walked_distance", Float64, queue_size=10, latch=True)
        self.result_pub = rospy.Publisher("~episode_result", EpisodeResult, queue_size=10, latch=True)
        self.episode_pub = rospy.Publisher("~controller_episode", UInt32, queue_size=10, latch=True)
        # tcp_nodelay: every step is a small message and a wait for the answer; without it
        # Nagle's algorithm adds tens of milliseconds per step
        rospy.Subscriber("robot_placements", RobotPlacement, self.on_placement, queue_size=1000,
                         tcp_nodelay=True)
        rospy.Subscriber("guidance_controller/guidance_state", GuidanceState, self.on_state,
                         queue_size=100, tcp_nodelay=True)
        self.start_client = rospy.ServiceProxy("guidance_controller/start_episode", StartEpisode)
        rospy.Service("~start_episode", StartSimulatedEpisode, self.on_start)
        self.walking = False
        rospy.Timer(rospy.Duration(1.0 / self.tf_rate), self.on_idle_tf)
        if rospy.get_param("~auto_start", False):
            threading.Thread(target=self.auto_start, daemon=True).start()

    def auto_start(self):
        req = StartSimulatedEpisode._request_class(
            start_node=int(rospy.get_param("~start_node", 0)),
            start_dir=int(rospy.get_param("~start_dir", 0)),
            goal=int(rospy.get_param("~goal", 1)), robots=int(rospy.get_param("~robots", 1)))
        rospy.loginfo("simulated_human: auto start: node %d, direction %d, goal %d, %d robots",
                      req.start_node, req.start_dir, req.goal, req.robots)
        response = self.on_start(req)
        if not response.success:
            rospy.logerr("simulated_human: auto start failed: %s", response.message)

    # ---- inputs --------------------------------------------------------------------------

    def on_placement(self, msg):
        with self.cv:
            self.events_seen[msg.episode] = self.events_seen.get(msg.episode, 0) + 1
            robots = self.robots.setdefault(msg.episode, {})
            if msg.event == RobotPlacement.PLACED:
                if not 0 <= msg.node < self.graph.num_vertices():
                    rospy.logwarn("simulated_human: placement of robot %d at unknown node %d ignored",
                                  msg.robot_id, msg.node)
                    return
                x, y = self.graph.positions[msg.node]
                if math.hypot(msg.pose.position.x - x, msg.pose.position.y - y) > 1e-3:
                    rospy.logwarn("simulated_human: robot %d is placed at node %d, pose (%.2f, %.2f), "
                                  "but node %d of ~graph_file is at (%.2f, %.2f): the controller "
                                  "guides on another graph", msg.robot_id, msg.node,
                                  msg.pose.position.x, msg.pose.position.y, msg.node, x, y)
                self.placement_order += 1
                robots[msg.robot_id] = [msg.node, msg.point_to, self.placement_order]
                self.placed_count[msg.episode] = self.placed_count.get(msg.episode, 0) + 1
            elif msg.event == RobotPlacement.POINTED:
                if msg.robot_id in robots:
                    robots[msg.robot_id][1] = msg.point_to
                else:
                    rospy.logwarn("simulated_human: arrow for robot %d that was never placed",
                                  msg.robot_id)
            elif msg.event == RobotPlacement.RELEASED:
                robots.pop(msg.robot_id, None)
            else:
                rospy.logwarn("simulated_human: unknown placement event %d ignored", msg.event)
            self.cv.notify_all()

    def on_state(self, msg):
        with self.cv:
            self.states[msg.episode] = msg
            self.latest_state = msg
            self.cv.notify_all()

    # ---- tf ------------------------------------------------------------------------------

    def broadcast(self, x, y, yaw):
        t = TransformStamped()
        t.header.stamp = rospy.Time.now()
        t.header.frame_id = self.frame_id
        t.child_frame_id = self.child_frame_id
        t.transform.translation.x, t.transform.translation.y = x, y
        q = yaw_quaternion(yaw)
        (t.transform.rotation.x, t.transform.rotation.y, t.transform.rotation.z,
         t.transform.rotation.w) = q
        self.tf.sendTransform(t)

    def on_idle_tf(self, _event):
        if not self.walking or self.speed == 0:
            self.broadcast(self.position[0], self.position[1], self.yaw)

    # ---- episodes ------------------------------------------------------------------------

    def on_start(self, req):
        n = self.graph.num_vertices()
        if not (0 <= req.start_node < n and 0 <= req.goal < n):
            return StartSimulatedEpisodeResponse(False, "start_node %d / goal %d not in 0..%d"
                                                 % (req.start_node, req.goal, n - 1), 0)
        if not 0 <= req.start_dir < hm.NUM_DIRECTIONS:
            return StartSimulatedEpisodeResponse(False, "start_dir %d not in 0..15" % req.start_dir, 0)
        if req.robots < 0:
            return StartSimulatedEpisodeResponse(False, "robots must be >= 0", 0)
        if self.worker is not None and self.worker.is_alive():
            if self.walking:
                rospy.logwarn("simulated_human: a new episode replaces the one still walking")
                self.abort.set()
                with self.cv:
                    self.cv.notify_all()
            self.worker.join()
        self.abort.clear()
        # teleport to the start
        self.position = self.graph.positions[req.start_node]
        self.yaw = hm.bin_center_angle(req.start_dir)
        self.broadcast(self.position[0], self.position[1], self.yaw)
        try:
            self.start_client.wait_for_service(timeout=self.controller_wait)
            response = self.start_client(StartEpisodeRequest(
                goal=req.goal, robots=req.robots, start_node=req.start_node, start_dir=req.start_dir))
        except (rospy.ROSException, rospy.ServiceException) as e:
            return StartSimulatedEpisodeResponse(False, "controller start_episode failed: %s" % e, 0)
        if not response.success:
            return StartSimulatedEpisodeResponse(False, "controller refused: %s" % response.message, 0)
        self.episode_pub.publish(UInt32(response.episode))
        rng = hm.make_rng("%d:%d" % (self.seed, self.episodes_started))
        self.episodes_started += 1
        self.worker = threading.Thread(target=self.walk_episode, daemon=True,
                                       args=(response.episode, req, rng))
        self.worker.start()
        return StartSimulatedEpisodeResponse(True, "walking", response.episode)

    def publish_location(self, seq, node):
        msg = PersonLocation()
        msg.header.stamp = rospy.Time.now()
        msg.header.frame_id = self.frame_id
        msg.seq_in_episode = seq
        msg.node = node
        pose = Pose()
        pose.position.x, pose.position.y = self.graph.positions[node]
        (pose.orientation.x, pose.orientation.y, pose.orientation.z,
         pose.orientation.w) = yaw_quaternion(self.yaw)
        msg.pose = pose
        self.location_pub.publish(msg)

    def wait_for_echo(self, episode, seq, node):
        """The controller's state answering location `seq` (re-sending the location meanwhile)."""
        deadline = rospy.get_time() + self.echo_timeout
        self.publish_location(seq, node)
        # re-send soon at first (a message published before a new subscriber connects is lost),
        # then every ~resend_period
        backoff = min(0.1, self.resend_period)
        next_send = rospy.get_time() + backoff
        with self.cv:
            while True:
                if self.abort.is_set() or rospy.is_shutdown():
                    raise Abandoned("aborted")
                state = self.states.get(episode)
                # the state start_episode publishes (no location answered yet) is no echo
                if (state is not None and state.location_seq == seq and
                        getattr(state, "locations_processed", 1) >= 1):
                    return state
                latest = self.latest_state
                if state is not None and latest is not None and latest.episode != episode:
                    raise ControllerRestarted()
                now = rospy.get_time()
                if now >= deadline:
                    raise Abandoned("no guidance_state for location %d within %.1f s"
                                    % (seq, self.echo_timeout))
                if now >= next_send:
                    self.cv.release()
                    try:
                        rospy.logdebug("simulated_human: re-sending location %d", seq)
                        self.publish_location(seq, node)
                    finally:
                        self.cv.acquire()
                    backoff = min(2.0 * backoff, self.resend_period)
                    next_send = now + backoff
                self.cv.wait(timeout=min(0.05, max(0.001, next_send - now)))

    def placements_match(self, episode, state, node):
        if hasattr(state, "events_published"):
            # the controller counts the RobotPlacement messages this state follows from
            return self.events_seen.get(episode, 0) >= state.events_published
        robots = self.robots.get(episode, {})
        expected = state.robots_available - state.robots_left
        if 0 <= expected and self.placed_count.get(episode, 0) < expected:
            return False
        if state.point_to >= 0 and not any(r[0] == node and r[1] == state.point_to
                                           for r in robots.values()):
            return False
        if state.vis_robot >= 0 and not any(r[0] == state.vis_robot for r in robots.values()):
            return False
        return True

    def wait_for_placements(self, episode, state, node):
        deadline = rospy.get_time() + self.perception_timeout
        with self.cv:
            while not self.placements_match(episode, state, node):
                if self.abort.is_set() or rospy.is_shutdown():
                    raise Abandoned("aborted")
                if rospy.get_time() >= deadline:
                    rospy.logwarn("simulated_human: the placements seen do not match guidance state "
                                  "(node %d, vis_robot %d, point_to %d, robots left %d of %d); walking on",
                                  node, state.vis_robot, state.point_to, state.robots_left,
                                  state.robots_available)
                    return
                self.cv.wait(timeout=0.05)

    def perceive(self, episode, node):
        """(visRobotLoc, pointToDir) as the person sees them."""
        with self.cv:
            robots = list(self.robots.get(episode, {}).values())
        return hm.perceive(self.model, node, robots,
                           lambda text: rospy.logwarn("simulated_human: %s", text))

    def walk_edge(self, a, b):
        (ax, ay), (bx, by) = self.graph.positions[a], self.graph.positions[b]
        self.yaw = math.atan2(by - ay, bx - ax)
        length = math.hypot(bx - ax, by - ay)
        if self.speed > 0 and length > 0:
            duration = length / self.speed
            start = rospy.get_time()
            rate = rospy.Rate(self.tf_rate)
            while not rospy.is_shutdown() and not self.abort.is_set():
                f = min(1.0, (rospy.get_time() - start) / duration)
                self.position = (ax + f * (bx - ax), ay + f * (by - ay))
                self.broadcast(self.position[0], self.position[1], self.yaw)
                if f >= 1.0:
                    break
                rate.sleep()
        self.position = (bx, by)
        if self.speed == 0:
            self.broadcast(bx, by, self.yaw)
        return length

    def reattach(self, episode, req, node, cur_dir):
        """Starts a new controller episode for the rest of this one: same goal, the robots not
        used yet, the start taken from the next location (start_node -1), which is the node the
        person stands at. Returns the new episode number."""
        with self.cv:
            used = self.placed_count.get(episode, 0)
        remaining = max(0, req.robots - used)
        rospy.logwarn("simulated_human: the controller lost episode %d (restarted?); starting a new "
                      "one from the next location: node %d, goal %d, %d robots left", episode, node,
                      req.goal, remaining)
        try:
            self.start_client.wait_for_service(timeout=self.controller_wait)
            response = self.start_client(StartEpisodeRequest(
                goal=req.goal, robots=remaining, start_node=-1, start_dir=cur_dir))
        except (rospy.ROSException, rospy.ServiceException) as e:
            raise Abandoned("re-attaching to the controller failed: %s" % e)
        if not response.success:
            raise Abandoned("the controller refused to re-attach: %s" % response.message)
        rospy.loginfo("simulated_human: episode %d continues as controller episode %d", episode,
                      response.episode)
        self.episode_pub.publish(UInt32(response.episode))
        return response.episode

    def walk_episode(self, episode, req, rng):
        node, cur_dir, goal = req.start_node, req.start_dir, req.goal
        distance, steps, seq = 0.0, 0, 0
        reached = False
        self.walking = True
        reattached = 0
        # a message published before the controller's subscription is connected is lost (and
        # re-sent only after ~resend_period): wait a little for the connection first
        deadline = rospy.get_time() + 2.0
        while self.location_pub.get_num_connections() == 0 and rospy.get_time() < deadline:
            rospy.sleep(0.01)
        try:
            while True:
                try:
                    state = self.wait_for_echo(episode, seq, node)
                except ControllerRestarted:
                    if reattached >= self.max_reattach:
                        raise Abandoned("the controller restarted %d times" % reattached)
                    reattached += 1
                    episode = self.reattach(episode, req, node, cur_dir)
                    seq = 0
                    continue
                if node == goal:
                    reached = True
                    break
                if distance >= self.distance_cap:
                    break
                self.wait_for_placements(episode, state, node)
                vis_robot, point_to = self.perceive(episode, node)
                nxt = hm.sample(self.model.motion(node, cur_dir, vis_robot, point_to, goal), rng)
                distance += self.walk_edge(node, nxt)
                steps += 1
                cur_dir = hm.discretize_angle(self.graph.node_angle(node, nxt))
                node = nxt
                seq += 1
                self.distance_pub.publish(Float64(distance))
        except Abandoned as e:
            rospy.logerr("simulated_human: episode %d abandoned at node %d after %.2f m: %s",
                         episode, node, distance, e)
        except hm.ModelError as e:
            rospy.logerr("simulated_human: episode %d stopped: %s", episode, e)
        finally:
            self.walking = False  # before the result: a start right after it replaces nothing
        self.distance_pub.publish(Float64(distance))
        result = EpisodeResult()
        result.header.stamp = rospy.Time.now()
        result.episode = episode
        result.start_node, result.start_dir = req.start_node, req.start_dir
        result.goal, result.robots = goal, req.robots
        result.reached_goal = reached
        result.distance = distance
        result.steps = steps
        self.result_pub.publish(result)
        rospy.loginfo("simulated_human: episode %d %s after %.2f m in %d steps", episode,
                      "reached the goal" if reached else "ended without the goal", distance, steps)
        with self.cv:  # forget the finished episode's robots and states
            self.robots.pop(episode, None)
            self.states.pop(episode, None)
            self.placed_count.pop(episode, None)
            self.events_seen.pop(episode, None)


# Every private parameter this node reads (the module docstring says what each does), so that a
# misspelt one is named in a warning instead of being silently ignored (as the C++ nodes do).
KNOWN_PARAMS = frozenset((
    "graph_file", "map_file", "seed", "speed", "distance_cap", "frame_id", "child_frame_id",
    "tf_rate", "echo_timeout", "resend_period", "perception_timeout", "controller_wait",
    "max_reattach", "model", "visibility_cone", "robot_follow_probability", "gaussian_variance",
    "gaussian_share", "goal_attracts", "unknown_blocks_sight", "visibility_range", "auto_start",
    "start_node", "start_dir", "goal", "robots"))


def unknown_private_params(names, node_name, known=KNOWN_PARAMS):
    """The private parameters among `names` (full parameter names) that `known` lacks, sorted."""
    prefix = node_name.rstrip("/") + "/"
    return sorted(n[len(prefix):] for n in names
                  if n.startswith(prefix) and n[len(prefix):].split("/")[0] not in known)


def command_line_params(argv):
    """The private parameter names given as `_name:=value` in `argv` (without the "_")."""
    return [a[1:a.index(":=")] for a in argv[1:]
            if ":=" in a and a.startswith("_") and not a.startswith("__")]


def delete_params(names):
    """Deletes the private parameters `names` (those of the command line) when the node ends,
    so that a later start on the same master does not take them as given (docs/nodes.md)."""
    for name in names:
        try:
            rospy.delete_param("~" + name)
        except (KeyError, OSError, rospy.ROSException):
            pass


def main():
    if "--help" in sys.argv[1:] or "-h" in sys.argv[1:]:
        print("usage: rosrun multi_robot_guidance simulated_human [_PARAM:=VALUE ...] [__name:=NAME]\n"
              "A person walking the topological graph by the paper's human motion model, guided by\n"
              "the guidance controller's robots (~start_episode). Private parameters are given as\n"
              "_name:=value; one the node does not read is named in a warning.\n"
              "Topics, services and every parameter with its default: docs/nodes.md#simulated_human")
        return
    given = command_line_params(sys.argv)
    rospy.init_node("simulated_human")
    rospy.on_shutdown(lambda: delete_params(given))
    try:
        SimulatedHuman()
    except hm.ModelError as e:
        rospy.logfatal("simulated_human: %s", e)
        sys.exit(1)
    for name in unknown_private_params(rospy.get_param_names(), rospy.get_name()):
        rospy.logwarn("%s/%s is not a parameter of this node and is ignored (misspelt?); it knows: %s",
                      rospy.get_name(), name, ", ".join(sorted(KNOWN_PARAMS)))
    rospy.spin()
