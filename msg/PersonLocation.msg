# Where the person is on the topological graph. Published by the simulated person (or a person
# tracker) each time the person reaches a graph node.
std_msgs/Header header
# Counts location messages of one episode from 0; the controller echoes it in GuidanceState so
# a publisher can wait until its location has been acted upon.
uint32 seq_in_episode
# Graph vertex id.
int32 node
# The pose the node was taken from, in the map frame.
geometry_msgs/Pose pose
