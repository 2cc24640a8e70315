// policy_solver: precomputes (or reuses) the value-iteration policy of every goal of a map at
// start-up, publishes where the files are as parameters, and solves missing goals on demand.
// A thin layer over the core's solvePolicies (policy_solving.h); parameters, topics and
// outputs are documented in docs/nodes.md.
#include <filesystem>
#include <memory>
#include <mutex>

#include <ros/ros.h>

#include "lib/node_help.h"
#include "lib/guidance_conversions.h"
#include "lib/ros_params.h"
#include "multi_robot_guidance/GetPolicy.h"
#include "multi_robot_guidance/guidance/guidance_problem.h"
#include "multi_robot_guidance/guidance/policy_solving.h"

namespace fs = std::filesystem;

namespace {

class PolicySolverNode {
 public:
  explicit PolicySolverNode(ros::NodeHandle pnh) : pnh_(std::move(pnh)) {}

  // Returns false (after logging why) when the node cannot run.
  bool start() {
    // Status left by an earlier run on the same master must not tell a controller that this
    // run is ready (or where its files are) before it is.
    for (const char* status : {"ready", "index_file", "policy_files"}) pnh_.deleteParam(status);
    try {
      mrg_ros::NodeParams params(pnh_);
      const std::string map_file = params.requiredString("map_file");
      const std::string graph_file = params.requiredString("graph_file");
      options_.out_dir = fs::absolute(params.requiredString("policy_dir")).lexically_normal().string();
      mrg::GuidanceProblemParams problem_params =
          mrg::GuidanceProblemParams::fromPreset(params.string("model", "exp1"));
      params.fields(problem_params.fields());
      params.fields(options_.solver.fields());
      options_.threads = params.integer("threads", 0, 0, 1024);
      options_.reuse = params.boolean("reuse", true);
      // What this node sets itself: where the files are, and that it is ready.
      for (const char* status : {"index_file", "ready", "policy_files/"}) params.known(status);

      problem_ = std::make_unique<mrg::GuidanceProblem>(map_file, graph_file, problem_params);
      for (const std::string& warning : problem_->graphWarnings()) {
        ROS_WARN("policy_solver: %s", warning.c_str());
      }
      options_.goals = params.goals("goals", problem_->graph().numVertices());
      params.warnUnknown();
      ROS_INFO("policy_solver: %s; %zu goals", problem_->summary().c_str(), options_.goals.size());
      ROS_INFO_STREAM("policy_solver: model parameters:\n"
                      << mrg_ros::describeParams(problem_params.fields()));

      const mrg::PolicySolveResult result = mrg::solvePolicies(
          *problem_, options_, [](const mrg::GoalSolveReport& r) {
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
    const mrg::GuidanceModel& model = problem_->model();
    if (!model.graph().contains(req.goal)) {
      res.success = false;
      res.message = "goal " + std::to_string(req.goal) + " is not a vertex of the graph (0.." +
                    std::to_string(static_cast<long long>(model.graph().numVertices()) - 1) + ")";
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
          model, req.goal, options_.out_dir, options_.solver, options_.reuse, &entry);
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
  std::unique_ptr<mrg::GuidanceProblem> problem_;
  mrg::PolicyIndex index_;
  std::string index_path_;
  ros::ServiceServer service_;
  std::mutex mutex_;
};

}  // namespace

int main(int argc, char** argv) {
  if (mrg_ros::printHelpIfAsked(argc, argv, "policy_solver",
                                "Precomputes (or reuses) the value-iteration policy files of the "
                                "goals of ~map_file / ~graph_file, names them on the parameter "
                                "server, and solves a missing goal on demand (~get_policy).")) {
    return 0;
  }
  ros::init(argc, argv, "policy_solver");
  PolicySolverNode node(ros::NodeHandle("~"));
  if (!node.start()) return 1;
  ros::spin();
  return 0;
}
