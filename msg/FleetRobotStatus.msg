# One fleet robot as the fleet simulator (or a real robot's task manager) reports it on
# robot_i/status: its background task and where it was sent. Its pose comes from tf.
std_msgs/Header header
int32 robot
# Graph node it stands at; -1 while it drives along an edge (from -> to, progress m from `from`).
int32 node
int32 from
int32 to
float64 progress
int32 home
# Background task: destination node, seconds of work left there, utility per second, tasks
# drawn so far.
int32 task_node
float64 task_time_left
float64 task_utility
int32 task_count
# The node of its move_base goal; -1: none (on its own task).
int32 goal_node
