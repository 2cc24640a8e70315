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
# fleet_simulator: the utility the robots' tasks lost in the episode, as the batch evaluator's
# FleetStep::utility_loss summed (every robot with a help node loses its task's utility per
# second for the delay); 0 from simulated_human (the 2014 model has no tasks).
float64 utility_loss
