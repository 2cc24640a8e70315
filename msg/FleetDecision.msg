# One action fleet_controller took (topic fleet_controller/decisions).
std_msgs/Header header
uint32 episode
# WAIT, ASSIGN, DIRECT, LEAD or RELEASE.
string action
# Robot id (robot_i); -1 for WAIT.
int32 robot
# ASSIGN: the destination; DIRECT / LEAD: the adjacent node; else -1.
int32 node
int32 person_node
# ASSIGN: seconds the robot needs to drive there and the person to walk there (shortest paths).
float64 robot_time
float64 person_time
# "plan" (the person reached a node) or the fault that made the controller replan.
string reason
