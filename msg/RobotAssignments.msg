# Where every guide robot of the episode should be now: published latched by the controller
# after every change (start, each placement, arrow and release, stop), so a late subscriber or
# a restarted robot learns its place from the last message alone.
std_msgs/Header header
uint32 episode
# Robots available in the episode (StartEpisode robots); 0 before the first episode.
int32 robots
# One per robot placed and not released, in robot id order: event PLACED (no arrow yet) or
# POINTED (with point_to and arrow_angle), with the pose where it stands. A robot id that is
# not listed has no place now (not placed yet, or released).
RobotPlacement[] placements
