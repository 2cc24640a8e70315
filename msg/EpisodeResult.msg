# How a simulated guidance episode ended.
std_msgs/Header header
uint32 episode
int32 start_node
int32 start_dir
int32 goal
int32 robots
bool reached_goal
# Metres walked (the step that crosses the cap is counted).
float64 distance
int32 steps
