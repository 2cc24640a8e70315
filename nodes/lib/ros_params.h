#pragma once
// Every ROS parameter a node reads goes through here, with one error format ("ROS parameter
// /node/name: what is wrong") and one record of the names asked for, so that a node can warn,
// naming it, about a private parameter it does not know (a misspelt ~max_robot would otherwise
// be silently ignored). The core's parameter lists (mrg::ParamField, parameters.h) are read with
// the same names, bounds and checks as the command-line flags.
#include <set>
#include <string>
#include <vector>

#include <ros/node_handle.h>

#include "multi_robot_guidance/graph/graph.h"
#include "multi_robot_guidance/util/parameters.h"

namespace mrg_ros {

// Sets every field's current value on the parameter server under `nh` (so `rosparam get`
// shows what the node uses): doubles, ints and bools; an infinite Real as the string "inf".
void writeParams(const ros::NodeHandle& nh, const std::vector<mrg::ParamField>& fields);

// "  name = value unit" lines of the values in use, for the start-up log.
std::string describeParams(const std::vector<mrg::ParamField>& fields);

// The reader of one node's private parameters (normally ros::NodeHandle("~")). Each getter
// returns the default when the parameter is absent and throws mrg::ParameterError naming the
// fully resolved parameter when it is set but of the wrong type or out of bounds.
class NodeParams {
 public:
  explicit NodeParams(ros::NodeHandle nh) : nh_(std::move(nh)) {}

  // Every field present on the server (numbers, booleans, or strings ParamField::set accepts
  // such as "inf"); absent ones keep their current value.
  void fields(const std::vector<mrg::ParamField>& fields);
  std::string string(const std::string& name, const std::string& default_value);
  // A string that must be set (and not empty).
  std::string requiredString(const std::string& name);
  bool boolean(const std::string& name, bool default_value);
  int integer(const std::string& name, int default_value, int min, int max);
  double number(const std::string& name, double default_value, double min, double max);
  // "all", a list of ints, or a string "3,7,12"; sorted, duplicates removed. Absent: every
  // vertex.
  std::vector<mrg::VertexId> goals(const std::string& name, size_t num_vertices);
  // Whether the parameter is set (and records the name as known).
  bool has(const std::string& name);
  // A name the node sets itself (a status such as ~ready) or reads in another way; a name
  // ending in "/" stands for everything below it (~policy_files/).
  void known(const std::string& name);

  // The private parameters on the server that no call above named, sorted; each is logged
  // with ROS_WARN, naming the node's known parameters. Call once the node has read its
  // parameters.
  std::vector<std::string> warnUnknown() const;

  const ros::NodeHandle& handle() const { return nh_; }
  std::string resolve(const std::string& name) const { return nh_.resolveName(name); }

 private:
  ros::NodeHandle nh_;
  std::set<std::string> known_;
};

// The error every getter throws: "ROS parameter <resolved name>: <what>".
mrg::ParameterError paramError(const ros::NodeHandle& nh, const std::string& name,
                               const std::string& what);

// The private parameters a node leaves on the parameter server: the status parameters it sets
// itself (~ready, ~index_file ...) and those given on its command line (`_name:=value`, which
// ros::init puts there). Neither may outlive the node, or a later start on the same master reads
// them as if they were meant for it. The status ones are deleted when the node starts (what an
// earlier run left) and both when it ends (this object's destructor, after ros::spin returns or
// on a failed start). Parameters set by a launch file are not touched: a respawned node needs
// them again. A node killed by SIGKILL cannot clean up; its next start deletes its stale status.
class OwnParams {
 public:
  // The `_name:=value` names of `argv` (without the "_"), read before ros::init takes them out.
  static std::vector<std::string> fromCommandLine(int argc, char** argv);

  // Deletes every `status` name now (a name stands for everything below it too).
  OwnParams(ros::NodeHandle pnh, std::vector<std::string> command_line,
            std::vector<std::string> status);
  ~OwnParams();
  OwnParams(const OwnParams&) = delete;
  OwnParams& operator=(const OwnParams&) = delete;

  // Also delete `name` when the node ends (a value the node sets that it was not given).
  void addStatus(const std::string& name);

 private:
  ros::NodeHandle pnh_;
  std::vector<std::string> command_line_, status_;
};

}  // namespace mrg_ros
