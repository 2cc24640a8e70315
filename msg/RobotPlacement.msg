# A change to one guide robot: placed at a node, given an arrow, or released.
std_msgs/Header header
uint8 PLACED = 0
uint8 POINTED = 1
uint8 RELEASED = 2
uint32 episode
# Which robot of the fleet (0 .. robots-1 in placement order).
int32 robot_id
uint8 event
# The node the robot stands at.
int32 node
# The adjacent node its arrow points to; -1 while it shows no arrow.
int32 point_to
# Where the robot should stand, in the map frame (header.frame_id): x, y of its node, z = 0, and
# the orientation (yaw about z) facing the person's approach: towards the person's node when
# placed ahead, towards where the person came from when placed at the person's node. The same
# in every event of the robot, so a robot needs no graph file to drive there.
geometry_msgs/Pose pose
# The arrow's direction in the map frame (rad, counter-clockwise from +x, (-pi, pi]), from the
# robot's node towards point_to, for the robot's screen; NaN while it shows no arrow.
float64 arrow_angle
