"""Starts one simulated guidance episode (simulated_human ~start_episode) and prints it as it
happens: every robot placement, arrow and release from the controller, every node the person
reaches, and the result; exits 0 when the person reached the goal, 1 otherwise.

  watch_guidance.py --start 0 --dir 0 --goal 24 --robots 2 [--timeout 300]

Needs a running roscore with the guidance nodes (launch/guidance_episode.launch with
auto_start:=false). When the controller restarts, the person re-attaches under a new controller
episode number (simulated_human ~controller_episode): the watch follows it.
"""
import argparse
import math
import sys
import threading

import rospy

from multi_robot_guidance.msg import EpisodeResult, PersonLocation, RobotPlacement
from multi_robot_guidance.srv import StartSimulatedEpisode, StartSimulatedEpisodeRequest
from std_msgs.msg import UInt32

EVENTS = {RobotPlacement.PLACED: "placed", RobotPlacement.POINTED: "points",
          RobotPlacement.RELEASED: "released"}


class EpisodeFollower:
    """Which controller episodes belong to the watched one: the first (start_episode's answer)
    and each it continues as after a controller restart (the person's ~controller_episode).
    Placements and the continuation come on different topics, in either order: a placement of
    an episode not (yet) ours is kept until that episode is announced. Not thread-safe."""

    MAX_PENDING = 1000  # placements kept per episode not (yet) ours

    def __init__(self):
        self.episodes = []  # ours, in order
        self.pending = {}   # episode -> placements received before it was ours

    def started(self, episode):
        """Our episode started as `episode` (its first placements may have come before the
        answer); placements of other episodes kept so far are not ours."""
        self.pending = {episode: self.pending.get(episode, [])}
        return self.continued(episode)

    def continued(self, episode):
        """Our episode goes on as `episode`: the placements of it that came first, to show now."""
        if episode in self.episodes:
            return []
        self.episodes.append(episode)
        return self.pending.pop(episode, [])

    def placement(self, msg):
        """The placements to show now for `msg`: [msg] when its episode is ours, else none."""
        if msg.episode in self.episodes:
            return [msg]
        kept = self.pending.setdefault(msg.episode, [])
        if len(kept) < self.MAX_PENDING:
            kept.append(msg)
        return []


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--start", type=int, required=True, help="start node")
    parser.add_argument("--dir", type=int, default=0, help="start direction bin 0..15")
    parser.add_argument("--goal", type=int, required=True, help="goal node")
    parser.add_argument("--robots", type=int, default=2, help="robots available")
    parser.add_argument("--timeout", type=float, default=300.0, help="seconds to wait for the end")
    args = parser.parse_args(rospy.myargv()[1:])

    rospy.init_node("watch_guidance", anonymous=True)
    done = threading.Event()
    outcome = {}
    t0 = [None]
    follower = EpisodeFollower()
    follow_lock = threading.Lock()  # the follower is shared by two callbacks and main

    print_lock = threading.Lock()

    def say(text):
        with print_lock:  # callbacks run in threads of their own
            print(text, flush=True)

    def stamp():
        now = rospy.get_time()
        if t0[0] is None:
            t0[0] = now
        return "[%7.2f s]" % (now - t0[0])

    def on_location(msg):
        say("%s person at node %d (location %d)" % (stamp(), msg.node, msg.seq_in_episode))

    def show(msg):
        text = "%s robot %d %s" % (stamp(), msg.robot_id, EVENTS.get(msg.event, "event %d" % msg.event))
        if msg.event == RobotPlacement.POINTED:
            text += " at node %d to node %d (arrow %.0f deg)" % (msg.node, msg.point_to,
                                                              math.degrees(msg.arrow_angle))
        else:
            text += " at node %d" % msg.node
        if msg.event == RobotPlacement.PLACED:
            q = msg.pose.orientation
            text += " (%.2f, %.2f), facing %.0f deg" % (msg.pose.position.x, msg.pose.position.y,
                                                       math.degrees(2.0 * math.atan2(q.z, q.w)))
        say(text)

    def on_placement(msg):
        with follow_lock:
            for shown in follower.placement(msg):
                show(shown)

    def on_controller_episode(msg):
        with follow_lock:
            if not follower.episodes or msg.data in follower.episodes:
                return  # not started yet (an older episode's latched number), or known
            say("%s the controller restarted: the episode continues as controller episode %d"
                % (stamp(), msg.data))
            for shown in follower.continued(msg.data):
                show(shown)

    def on_result(msg):
        outcome["result"] = msg
        done.set()

    rospy.Subscriber("person_location", PersonLocation, on_location, queue_size=1000)
    rospy.Subscriber("robot_placements", RobotPlacement, on_placement, queue_size=1000)
    rospy.Subscriber("simulated_human/episode_result", EpisodeResult, on_result, queue_size=10)
    rospy.Subscriber("simulated_human/controller_episode", UInt32, on_controller_episode,
                     queue_size=10)
    rospy.sleep(0.5)  # let the subscriptions connect; the latched result of an older episode
    done.clear()      # is not ours
    outcome.pop("result", None)
    try:
        rospy.wait_for_service("simulated_human/start_episode", timeout=60.0)
        response = rospy.ServiceProxy("simulated_human/start_episode", StartSimulatedEpisode)(
            StartSimulatedEpisodeRequest(start_node=args.start, start_dir=args.dir, goal=args.goal,
                                         robots=args.robots))
    except (rospy.ROSException, rospy.ServiceException) as e:
        print("watch_guidance: cannot start the episode: %s" % e, file=sys.stderr)
        return 1
    if not response.success:
        print("watch_guidance: the episode did not start: %s" % response.message, file=sys.stderr)
        return 1
    with follow_lock:
        for shown in follower.started(response.episode):
            show(shown)
    say("%s episode %d: start node %d, direction %d, goal %d, %d robots"
        % (stamp(), response.episode, args.start, args.dir, args.goal, args.robots))
    if not done.wait(args.timeout):
        print("watch_guidance: no result within %.0f s" % args.timeout, file=sys.stderr)
        return 1
    r = outcome["result"]
    say("%s episode %d: %s after %.1f m in %d steps" % (
        stamp(), r.episode, "reached the goal %d" % r.goal if r.reached_goal else "stopped by the cap",
        r.distance, r.steps))
    return 0 if r.reached_goal else 1
