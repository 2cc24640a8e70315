"""Starts one simulated guidance episode (simulated_human ~start_episode) and prints it as it
happens: every robot placement, arrow and release from the controller, every node the person
reaches, and the result; exits 0 when the person reached the goal, 1 otherwise.

  watch_guidance.py --start 0 --dir 0 --goal 24 --robots 2 [--timeout 300]

Needs a running roscore with the guidance nodes (launch/guidance_episode.launch with
auto_start:=false).
"""
import argparse
import math
import sys
import threading

import rospy

from multi_robot_guidance.msg import EpisodeResult, PersonLocation, RobotPlacement
from multi_robot_guidance.srv import StartSimulatedEpisode, StartSimulatedEpisodeRequest

EVENTS = {RobotPlacement.PLACED: "placed", RobotPlacement.POINTED: "points",
          RobotPlacement.RELEASED: "released"}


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
    episode = [None]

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

    def on_placement(msg):
        if episode[0] is not None and msg.episode != episode[0]:
            return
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

    def on_result(msg):
        outcome["result"] = msg
        done.set()

    rospy.Subscriber("person_location", PersonLocation, on_location, queue_size=1000)
    rospy.Subscriber("robot_placements", RobotPlacement, on_placement, queue_size=1000)
    rospy.Subscriber("simulated_human/episode_result", EpisodeResult, on_result, queue_size=10)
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
    episode[0] = response.episode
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
