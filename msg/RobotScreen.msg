# What a fleet robot's screen shows (fleet_simulator robot_i/screen, set by fleet_controller
# through robot_i/set_screen): nothing, an arrow pointing toward an adjacent node, or "follow me".
std_msgs/Header header
uint8 NONE = 0
uint8 ARROW = 1
uint8 FOLLOW_ME = 2
uint8 mode
# ARROW: the arrow's direction in the map frame (rad, counter-clockwise from +x).
float64 angle
# ARROW / FOLLOW_ME: the adjacent graph node shown or led to; -1 with NONE.
int32 toward
