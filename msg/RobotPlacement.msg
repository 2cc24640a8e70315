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
