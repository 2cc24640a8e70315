#!/usr/bin/python3
"""watch_guidance.py's EpisodeFollower: after a controller restart the person re-attaches under
another controller episode number; the watch shows that episode's placements too (it showed none
after a restart before), also those that came before the announcement of the new number, and
never another episode's."""
import unittest

from multi_robot_guidance.msg import RobotPlacement
from multi_robot_guidance.watch_guidance import EpisodeFollower


def placement(episode, robot, node):
    return RobotPlacement(episode=episode, robot_id=robot, event=RobotPlacement.PLACED, node=node,
                          point_to=-1)


class Follower(unittest.TestCase):
    def test_follows_the_episode_it_continues_as(self):
        f = EpisodeFollower()
        early = placement(3, 0, 7)  # placed by start_episode before its answer came
        self.assertEqual(f.placement(early), [])
        self.assertEqual(f.placement(placement(2, 0, 1)), [])  # an older episode's
        self.assertEqual(f.started(3), [early])
        ours = placement(3, 1, 8)
        self.assertEqual(f.placement(ours), [ours])
        # the controller restarts and numbers from 1 again; its placement comes before the
        # person's announcement of the new number
        after_restart = placement(1, 0, 9)
        self.assertEqual(f.placement(after_restart), [])
        self.assertEqual(f.continued(1), [after_restart])
        later = placement(1, 0, 10)
        self.assertEqual(f.placement(later), [later])
        self.assertEqual(f.placement(ours), [ours])  # still ours, too
        self.assertEqual(f.continued(1), [])  # announced twice: nothing new
        self.assertEqual(f.episodes, [3, 1])

    def test_an_episode_never_announced_is_not_shown(self):
        f = EpisodeFollower()
        f.started(5)
        self.assertEqual(f.placement(placement(6, 0, 1)), [])  # someone else's episode
        self.assertEqual(f.continued(7), [])
        self.assertEqual(f.episodes, [5, 7])

    def test_what_it_keeps_is_bounded(self):
        f = EpisodeFollower()
        f.started(1)
        for k in range(EpisodeFollower.MAX_PENDING + 50):
            f.placement(placement(2, 0, k))
        self.assertEqual(len(f.continued(2)), EpisodeFollower.MAX_PENDING)


if __name__ == "__main__":
    unittest.main()
