#!/usr/bin/python3
"""rostest node: location handling never waits on a solve.
  - test_locations_are_answered_during_a_solve: an episode to ~precomputed_goal runs; another
    start_episode (to ~slow_goal, not precomputed) makes the controller wait for the solver's
    on-demand solve. Meanwhile the person sends a location every 0.1 s (alternating between two
    adjacent nodes); each must be answered (its GuidanceState, echoing its seq) within 100 ms of
    being sent, measured by the answer's stamp (the controller's clock; the arrival here is
    logged too); at least 20 locations fall inside the solve. Meanwhile get_policy of the
    precomputed goal is answered within 2 s. The slow episode then starts.
    (Before: the controller answered no location while it waited, and the solver answered no
    other get_policy while it solved.)
Parameters: ~graph_file, ~map_file, ~precomputed_goal, ~slow_goal.
"""
import threading
import time
import unittest

import rospy
import rostest

from multi_robot_guidance.guidance_recorder import GuidanceRecorder, load_model
from multi_robot_guidance.msg import PersonLocation
from multi_robot_guidance.srv import GetPolicy, StartEpisode

ANSWER_LIMIT = 0.1  # s from a location to the controller's answer
PERIOD = 0.1        # s between locations


class SlowSolve(unittest.TestCase):
    def test_locations_are_answered_during_a_solve(self):
        ready = RECORDER.wait_for(lambda: rospy.has_param("/policy_solver/ready"), 90.0)
        self.assertTrue(ready, "policy_solver did not get ready")
        precomputed = int(rospy.get_param("~precomputed_goal"))
        slow = int(rospy.get_param("~slow_goal"))
        self.assertFalse(rospy.has_param("/policy_solver/policy_files/goal_%d" % slow),
                         "goal %d is precomputed; the test needs one that is not" % slow)
        graph = load_model(rospy.get_param("~graph_file"), rospy.get_param("~map_file")).graph
        here = next(v for v in range(graph.num_vertices()) if v not in (precomputed, slow) and
                    all(n not in (precomputed, slow) for n in graph.adjacent(v)))
        there = graph.adjacent(here)[0]
        rospy.wait_for_service("guidance_controller/start_episode", timeout=30.0)
        start = rospy.ServiceProxy("guidance_controller/start_episode", StartEpisode)
        first = start(goal=precomputed, robots=1, start_node=here, start_dir=0)
        self.assertTrue(first.success, first.message)

        seq = [0]

        def send(node, timeout):
            """Publishes a location; (answer stamp - sent, arrival here - sent) or None."""
            msg = PersonLocation(seq_in_episode=seq[0], node=node)
            seq[0] += 1
            with RECORDER.cv:
                before = len(RECORDER.states)
            sent = rospy.Time.now()
            LOCATION_PUB.publish(msg)
            answer = RECORDER.wait_for(lambda: next((s for s in RECORDER.states[before:]
                                                     if s.episode == first.episode and
                                                     s.location_seq == msg.seq_in_episode), None),
                                       timeout)
            if answer is None:
                return None
            return (answer.header.stamp - sent).to_sec(), (rospy.Time.now() - sent).to_sec()

        # until the controller's subscription is connected and answers
        self.assertTrue(any(send(here, 0.2) for _ in range(50)), "the controller answered nothing")

        outcome = {}

        def slow_start():
            t0 = time.monotonic()
            outcome["response"] = start(goal=slow, robots=1, start_node=here, start_dir=0)
            outcome["seconds"] = time.monotonic() - t0
        worker = threading.Thread(target=slow_start)
        worker.start()
        # the stream runs for as long as the start_episode call takes
        latencies, arrivals, unanswered = [], [], 0
        other_answer = {}

        def other_goal():
            t0 = time.monotonic()
            reply = rospy.ServiceProxy("policy_solver/get_policy", GetPolicy)(goal=precomputed)
            other_answer["seconds"] = time.monotonic() - t0
            other_answer["reply"] = reply
        asker = None
        node = there
        while worker.is_alive():
            tick = time.monotonic()
            answered = send(node, 1.0)
            if worker.is_alive():  # count only the locations answered inside the solve
                if answered is None:
                    unanswered += 1
                else:
                    latencies.append(answered[0])
                    arrivals.append(answered[1])
            node = here if node == there else there
            if asker is None and len(latencies) + unanswered >= 10:
                asker = threading.Thread(target=other_goal)  # the solver is busy by now
                asker.start()
            time.sleep(max(0.0, PERIOD - (time.monotonic() - tick)))
        worker.join()
        if asker is not None:
            asker.join(30.0)
        response = outcome["response"]
        self.assertTrue(response.success, response.message)
        rospy.loginfo("guidance_slow_solve_check: start_episode of goal %d took %.1f s; %d "
                      "locations sent meanwhile, %d unanswered; answer within max %.1f ms "
                      "(median %.1f ms), arrival here max %.1f ms; get_policy of goal %d meanwhile "
                      "%.3f s", slow, outcome["seconds"], len(latencies) + unanswered, unanswered,
                      1000 * max(latencies or [0]), 1000 * sorted(latencies or [0])[len(latencies) // 2],
                      1000 * max(arrivals or [0]), precomputed, other_answer.get("seconds", -1))
        self.assertEqual(unanswered, 0, "%d locations were not answered within 1 s during the "
                         "solve" % unanswered)
        self.assertGreaterEqual(len(latencies), 20, "the solve was too short (%.1f s) to show "
                                "anything" % outcome["seconds"])
        self.assertLessEqual(max(latencies), ANSWER_LIMIT,
                             "a location was answered after %.0f ms" % (1000 * max(latencies)))
        self.assertIn("reply", other_answer, "get_policy of goal %d got no answer" % precomputed)
        self.assertTrue(other_answer["reply"].success, other_answer["reply"].message)
        self.assertLess(other_answer["seconds"], 2.0,
                        "get_policy of a precomputed goal waited for the other goal's solve")


if __name__ == "__main__":
    rospy.init_node("guidance_slow_solve_check")
    RECORDER = GuidanceRecorder()
    LOCATION_PUB = rospy.Publisher("person_location", PersonLocation, queue_size=10,
                                   tcp_nodelay=True)
    rostest.rosrun("multi_robot_guidance", "guidance_slow_solve_check", SlowSolve)
