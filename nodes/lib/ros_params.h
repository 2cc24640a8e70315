#pragma once
// ROS parameters <-> the core's parameter lists (mrg::ParamField, parameters.h): any node fills
// its parameter structs from private parameters ~name, with the same names, bounds and checks
// as the command-line flags, and can publish the values it uses back to the parameter server.
#include <string>
#include <vector>

#include <ros/node_handle.h>

#include "multi_robot_guidance/util/parameters.h"

namespace mrg_ros {

// Reads every field present on the parameter server under `nh` (normally ros::NodeHandle("~")),
// leaving absent ones at their current value (the default). Accepted: numbers (int or double;
// integral doubles for Integer fields), booleans (also 0/1) for Flag fields, and strings that
// ParamField::set accepts ("inf", "true", "0.3"). Throws mrg::ParameterError naming the fully
// resolved parameter (e.g. "/graph_builder/min_clearance") and what is wrong.
void readParams(const ros::NodeHandle& nh, const std::vector<mrg::ParamField>& fields);

// readParams, but on a bad value logs ROS_FATAL naming the parameter and exits the process
// with status 1 (for node start-up, where a wrong parameter must not be silently ignored).
void readParamsOrExit(const ros::NodeHandle& nh, const std::vector<mrg::ParamField>& fields);

// Sets every field's current value on the parameter server under `nh` (so `rosparam get`
// shows what the node uses): doubles, ints and bools; an infinite Real as the string "inf".
void writeParams(const ros::NodeHandle& nh, const std::vector<mrg::ParamField>& fields);

// "  name = value unit" lines of the values in use, for the start-up log.
std::string describeParams(const std::vector<mrg::ParamField>& fields);

// A string parameter with a default; throws mrg::ParameterError when it is set but not a string.
std::string stringParam(const ros::NodeHandle& nh, const std::string& name,
                        const std::string& default_value);
// A bool parameter with a default; throws mrg::ParameterError when it is set but not a bool.
bool boolParam(const ros::NodeHandle& nh, const std::string& name, bool default_value);

}  // namespace mrg_ros
