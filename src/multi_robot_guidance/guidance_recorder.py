"""What the guidance rostest check nodes (test/rostest/*_check.py) share: records what the
guidance loop says (person locations, robot placements, controller states, episode results) and
runs simulated episodes through the simulated_human's ~start_episode service. Not a node itself;
needs rospy and an initialised node."""
import math
import threading

import rospy
from std_msgs.msg import UInt32

from multi_robot_guidance import human_model as hm
from multi_robot_guidance.msg import EpisodeResult, GuidanceState, PersonLocation, RobotPlacement
from multi_robot_guidance.srv import StartSimulatedEpisode, StartSimulatedEpisodeRequest


class GuidanceRecorder:
    """Everything published on the loop's topics, in arrival order per topic."""

    def __init__(self, person_ns="simulated_human", controller_ns="guidance_controller"):
        self.cv = threading.Condition()
        self.locations = []   # PersonLocation
        self.placements = []  # RobotPlacement
        self.states = []      # GuidanceState
        self.results = []     # EpisodeResult
        # the person's ~controller_episode: the controller episode it walks in, a new one after
        # each re-attach to a restarted controller (an episode's placements and states come
        # under each of these numbers)
        self.controller_episodes = []  # int
        rospy.Subscriber("person_location", PersonLocation, self._add(self.locations), queue_size=1000)
        rospy.Subscriber("robot_placements", RobotPlacement, self._add(self.placements), queue_size=1000)
        rospy.Subscriber(controller_ns + "/guidance_state", GuidanceState, self._add(self.states),
                         queue_size=1000)
        rospy.Subscriber(person_ns + "/episode_result", EpisodeResult, self._add(self.results),
                         queue_size=100)
        add_episode = self._add(self.controller_episodes)
        rospy.Subscriber(person_ns + "/controller_episode", UInt32,
                         lambda msg: add_episode(msg.data), queue_size=100)
        self.start_service = person_ns + "/start_episode"
        self.start = rospy.ServiceProxy(self.start_service, StartSimulatedEpisode)

    def _add(self, store):
        def callback(msg):
            with self.cv:
                store.append(msg)
                self.cv.notify_all()
        return callback

    def wait_for(self, predicate, timeout):
        """Waits until predicate() (called under the lock) is true; returns its value or None."""
        deadline = rospy.get_time() + timeout
        with self.cv:
            while not rospy.is_shutdown():
                value = predicate()
                if value:
                    return value
                remaining = deadline - rospy.get_time()
                if remaining <= 0:
                    return None
                self.cv.wait(timeout=min(remaining, 0.1))
        return None

    def run_episode(self, start, direction, goal, robots, timeout=60.0):
        """Starts an episode and waits for its result: (EpisodeResult or None, start response)."""
        rospy.wait_for_service(self.start_service, timeout=30.0)
        with self.cv:
            first_result = len(self.results)
        response = self.start(StartSimulatedEpisodeRequest(
            start_node=start, start_dir=direction, goal=goal, robots=robots))
        if not response.success:
            return None, response
        result = self.wait_for(lambda: next((r for r in self.results[first_result:]), None), timeout)
        return result, response

    def episode_log(self, episode):
        """(placements, states) of one controller episode, in arrival order."""
        with self.cv:
            return ([p for p in self.placements if p.episode == episode],
                    [s for s in self.states if s.episode == episode])


def load_model(graph_file, map_file, preset="exp1"):
    params = hm.ModelParams.preset(preset)
    return hm.HumanModel.from_files(graph_file, map_file, params)


def placement_origins(placements, states):
    """For each PLACED event: (node placed at, the person's node when it was placed, the
    RobotPlacement). Event k (1-based, all events of the episode) belongs to the first state
    whose events_published >= k: the controller publishes a state after the events of each
    location it handles."""
    origins = []
    for k, p in enumerate(placements, start=1):
        if p.event != RobotPlacement.PLACED:
            continue
        owner = next((s for s in states if s.events_published >= k), None)
        origins.append((p.node, owner.cur_node if owner is not None else None, p))
    return origins


def placement_pose_error(graph, placement, person_node):
    """Why a PLACED message's pose is not where the robot should stand (its node's position,
    facing the person's node when placed ahead of the person), or None when it is."""
    x, y = graph.positions[placement.node]
    pose = placement.pose
    if math.hypot(pose.position.x - x, pose.position.y - y) > 1e-6:
        return "pose (%.3f, %.3f) is not node %d at (%.3f, %.3f)" % (
            pose.position.x, pose.position.y, placement.node, x, y)
    if person_node is not None and person_node != placement.node:
        yaw = 2.0 * math.atan2(pose.orientation.z, pose.orientation.w)
        towards = graph.node_angle(placement.node, person_node)
        if abs(math.remainder(yaw - towards, 2.0 * math.pi)) > 1e-6:
            return "robot at %d faces %.3f rad, not the person's node %d (%.3f rad)" % (
                placement.node, yaw, person_node, towards)
    return None
