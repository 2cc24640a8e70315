# The controller's MDP state after it has acted on a location (published latched).
std_msgs/Header header
uint32 episode
# seq_in_episode of the PersonLocation this state answers (so the person can wait for it); for
# locations taken from poses (person_pose, tf) the controller's own count of node changes.
uint32 location_seq
# Location messages answered in this episode so far, ignored ones included (0: the state
# published by start_episode).
uint32 locations_processed
# RobotPlacement messages published in this episode so far: a subscriber that has received this
# many has every placement this state follows from.
uint32 events_published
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
# True while the episode runs (started, goal not reached, not stopped).
bool active
# True while the person's track is lost (poses in use and none for the controller's
# ~lost_timeout): the episode is paused, nothing changes until the next pose, which resumes it.
bool track_lost
# Minus the VI value of the state (metres still expected to walk); NaN for the heuristic.
float64 expected_distance
