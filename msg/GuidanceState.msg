# The controller's MDP state after it has acted on a location (published latched).
std_msgs/Header header
uint32 episode
# seq_in_episode of the PersonLocation this state answers (so the person can wait for it).
uint32 location_seq
string policy
int32 goal
int32 cur_node
# Direction bin 0..15 (bin 0 = +x, counter-clockwise).
int32 cur_dir
# Tracked visible robot's node; -1 = NONE.
int32 vis_robot
# -2 = NONE (no robot here), -1 = UNASSIGNED, else the adjacent node the robot points to.
int32 point_to
int32 robots_left
int32 robots_available
bool at_goal
# Minus the VI value of the state (metres still expected to walk); NaN for the heuristic.
float64 expected_distance
