// policy_solver: precomputes (or reuses) the value-iteration policy of every goal of a map at
// start-up, publishes where the files are as parameters, and solves missing goals on demand.
// A thin layer over the core's solvePolicies (policy_solving.h); parameters, topics and
// outputs are documented in docs/nodes.md.
#include <filesystem>
#include <memory>
#include <mutex>

#include <ros/ros.h>

#include "lib/guidance_conversions.h"
#include "lib/ros_params.h"
#include "multi_robot_guidance/GetPolicy.h"
#include "multi_robot_guidance/graph/graph_io.h"
#include "multi_robot_guidance/guidance/guidance_model.h"
#include "multi_robot_guidance/map/map_loader.h"
#include "multi_robot_guidance/guidance/policy_solving.h"

namespace fs = std::filesystem;

namespace {

class PolicySolverNode {
 public:
  explicit PolicySolverNode(ros::NodeHandle pnh) : pnh_(std::move(pnh)) {}

  // Returns false (after logging why) when the node cannot run.
  bool start() {
    try {
      options_.map_file = mrg_ros::stringParam(pnh_, "map_file", "");
      options_.graph_file = mrg_ros::stringParam(pnh_, "graph_file", "");
      const std::string policy_dir = mrg_ros::stringParam(pnh_, "policy_dir", "");
      if (options_.map_file.empty()) throw mrg::ParameterError(pnh_.resolveName("map_file") + " is not set");
      if (options_.graph_file.empty()) throw mrg::ParameterError(pnh_.resolveName("graph_file") + " is not set");
      if (policy_dir.empty()) throw mrg::ParameterError(pnh_.resolveName("policy_dir") + " is not set");
      options_.out_dir = fs::absolute(policy_dir).lexically_normal().string();
      options_.model_name = mrg_ros::stringParam(pnh_, "model", "exp1");
      mrg::ModelParams params = mrg::ModelParams::preset(options_.model_name);
      mrg_ros::readParams(pnh_, params.fields());
      mrg_ros::readParams(pnh_, options_.solver.fields());
      const int max_robots = mrg_ros::intParam(pnh_, "max_robots", 5, 1, 1000);
      options_.threads = mrg_ros::intParam(pnh_, "threads", 0, 0, 1024);
      options_.reuse = mrg_ros::boolParam(pnh_, "reuse", true);

      const mrg::OccupancyGrid grid = mrg::loadMap(options_.map_file);
      const mrg::Graph graph = mrg::loadGraphYaml(options_.graph_file);
      if (graph.numVertices() == 0) throw mrg::ParameterError(options_.graph_file + ": the graph has no vertices");
      options_.goals = mrg_ros::goalsParam(pnh_, "goals", graph.numVertices());
      ROS_INFO("policy_solver: map %s, graph %s (%zu vertices), model %s, max_robots %d, %zu goals",
               options_.map_file.c_str(), options_.graph_file.c_str(), graph.numVertices(),
               options_.model_name.c_str(), max_robots, options_.goals.size());
      ROS_INFO_STREAM("policy_solver: model parameters:\n" << mrg_ros::describeParams(params.fields()));
      model_ = std::make_unique<mrg::GuidanceModel>(graph, grid, params, max_robots);
      ROS_INFO("policy_solver: %zu states per goal", model_->numStates());

      const mrg::PolicySolveResult result = mrg::solvePolicies(
          *model_, options_, [](const mrg::GoalSolveReport& r) {
            if (r.reused) {
              ROS_INFO("policy_solver: goal %d (%zu/%zu): reused %s", r.goal, r.done, r.total,
                       r.path.c_str());
            } else {
              ROS_INFO("policy_solver: goal %d (%zu/%zu): %d sweeps, %.3f s%s%s", r.goal, r.done,
                       r.total, r.sweeps, r.seconds, r.resolve_reason.empty() ? "" : "; re-solved: ",
                       r.resolve_reason.c_str());
            }
          });
      index_ = result.index;
      index_path_ = result.index_path;
      ROS_INFO("policy_solver: %zu goals solved, %zu reused, %.2f s on %d threads; index %s",
               result.solved, result.reused, result.wall_seconds, result.threads,
               index_path_.c_str());
    } catch (const std::exception& e) {
      ROS_FATAL("policy_solver: %s", e.what());
      return false;
    }
    pnh_.setParam("policy_dir", options_.out_dir);
    pnh_.setParam("index_file", index_path_);
    for (const auto& entry : index_.entries) publishEntry(entry);
    service_ = pnh_.advertiseService("get_policy", &PolicySolverNode::getPolicy, this);
    pnh_.setParam("ready", true);
    return true;
  }

 private:
  void publishEntry(const mrg::PolicyIndexEntry& entry) {
    pnh_.setParam(mrg_ros::policyFileParamName(entry.goal),
                  (fs::path(options_.out_dir) / entry.file).string());
  }

  bool getPolicy(multi_robot_guidance::GetPolicy::Request& req,
                 multi_robot_guidance::GetPolicy::Response& res) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!model_->graph().contains(req.goal)) {
      res.success = false;
      res.message = "goal " + std::to_string(req.goal) + " is not a vertex of the graph (0.." +
                    std::to_string(static_cast<long long>(model_->graph().numVertices()) - 1) + ")";
      ROS_WARN("policy_solver: get_policy: %s", res.message.c_str());
      return true;
    }
    try {
      if (const mrg::PolicyIndexEntry* entry = index_.find(req.goal)) {
        const std::string path = (fs::path(options_.out_dir) / entry->file).string();
        if (fs::exists(path)) {
          res.success = true;
          res.policy_file = path;
          res.message = "precomputed";
          return true;
        }
      }
      // Not precomputed (or deleted since): solve it now and add it to the index.
      mrg::PolicyIndexEntry entry;
      const mrg::GoalSolveReport report = mrg::solveOrReusePolicy(
          *model_, req.goal, options_.out_dir, options_.solver, options_.reuse, &entry);
      mrg::addIndexEntry(index_, entry);
      if (!index_path_.empty()) mrg::savePolicyIndex(index_, index_path_);
      publishEntry(entry);
      res.success = true;
      res.policy_file = report.path;
      res.message = report.reused ? "reused " + report.path
                                  : "solved on demand: " + std::to_string(report.sweeps) +
                                        " sweeps, " + std::to_string(report.seconds) + " s";
      ROS_INFO("policy_solver: goal %d: %s", req.goal, res.message.c_str());
    } catch (const std::exception& e) {
      res.success = false;
      res.message = e.what();
      ROS_ERROR("policy_solver: get_policy goal %d: %s", req.goal, e.what());
    }
    return true;
  }

  ros::NodeHandle pnh_;
  mrg::PolicySolveOptions options_;
  std::unique_ptr<mrg::GuidanceModel> model_;
  mrg::PolicyIndex index_;
  std::string index_path_;
  ros::ServiceServer service_;
  std::mutex mutex_;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "policy_solver");
  PolicySolverNode node(ros::NodeHandle("~"));
  if (!node.start()) return 1;
  ros::spin();
  return 0;
}
