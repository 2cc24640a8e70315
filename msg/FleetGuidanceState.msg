# fleet_controller's state after it has acted on a location or a fault (published latched).
std_msgs/Header header
uint32 episode
# seq_in_episode of the last PersonLocation acted upon (the simulated person waits for it).
uint32 location_seq
string planner
int32 goal
int32 person_node
# Seconds since the episode started.
float64 time
# True while the episode runs; at_goal / capped say how it ended.
bool active
bool at_goal
bool capped
# The robots still in the fleet (ids i of robot_i) and, per robot, where it is sent (-1: none)
# and its screen (RobotScreen mode).
int32[] robots
int32[] help_nodes
uint8[] screens
# Robots taken out of the fleet (no tf for ~robot_timeout).
int32[] removed
# Decisions taken, replans after faults (aborted, preempted or late goals, removed robots).
uint32 decisions
uint32 replans
string last_replan
