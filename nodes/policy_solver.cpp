// policy_solver: precomputes (or reuses) the value-iteration policy of every goal of a map at
// start-up, publishes where the files are as parameters, and solves missing goals on demand.
// A thin layer over the core's solvePolicies (policy_solving.h); parameters, topics and
// outputs are documented in docs/nodes.md.
//
// Threads: get_policy runs on a MultiThreadedSpinner, so a goal solved on demand (seconds to
// minutes) does not hold up the answer for another goal. mutex_ guards the index; the solve
// itself runs outside it, and a second request for a goal being solved waits for that solve.
#include <condition_variable>
#include <filesystem>
#include <memory>
#include <mutex>
#include <set>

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
    try {
      mrg_ros::NodeParams params(pnh_);
      const std::string map_file = params.requiredString("map_file");
      const std::string graph_file = params.requiredString("graph_file");
      options_.out_dir = fs::absolute(params.requiredString("policy_dir")).lexically_normal().string();
      mrg::GuidanceProblemParams problem_params =
          mrg::GuidanceProblemParams::fromModelOption(params.string("model", "exp1"));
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
    const mrg::GuidanceModel& model = problem_->model();
    if (!model.graph().contains(req.goal)) {
      res.success = false;
      res.message = "goal " + std::to_string(req.goal) + " is not a vertex of the graph (0.." +
                    std::to_string(static_cast<long long>(model.graph().numVertices()) - 1) + ")";
      ROS_WARN("policy_solver: get_policy: %s", res.message.c_str());
      return true;
    }
    // One solve per goal at a time: a request for a goal being solved waits for that solve
    // (and then finds its file).
    std::unique_lock<std::mutex> lock(mutex_);
    solved_cv_.wait(lock, [&] { return solving_.count(req.goal) == 0; });
    solving_.insert(req.goal);
    const mrg::PolicyIndexEntry* indexed = index_.find(req.goal);
    const std::string indexed_file = indexed ? indexed->file : "";
    lock.unlock();
    try {
      std::string damage;  // why the indexed file cannot be used (empty: none indexed)
      if (!indexed_file.empty()) {
        // Checked before it is named: a deleted or corrupted file (or one for another problem)
        // is solved again instead of being handed out for ever.
        const std::string path = (fs::path(options_.out_dir) / indexed_file).string();
        try {
          mrg::loadPolicyFile(path, mrg::PolicyFileExpectation::forModel(model, req.goal,
                                                                          options_.solver));
          res.success = true;
          res.policy_file = path;
          res.message = "precomputed";
        } catch (const mrg::PolicyFileError& e) {
          damage = e.what();
          ROS_WARN("policy_solver: get_policy goal %d: the indexed file cannot be used (%s); "
                   "solving the goal again", req.goal, damage.c_str());
        }
      }
      if (!res.success) {
        // Not precomputed (or damaged since): solve it now and add it to the index.
        mrg::PolicyIndexEntry entry;
        const mrg::GoalSolveReport report =
            mrg::solveOrReusePolicy(model, req.goal, options_.out_dir, options_.solver,
                                    options_.reuse && damage.empty(), &entry);
        {
          std::lock_guard<std::mutex> index_lock(mutex_);
          mrg::addIndexEntry(index_, entry);
          if (!index_path_.empty()) mrg::savePolicyIndex(index_, index_path_);
        }
        publishEntry(entry);
        res.success = true;
        res.policy_file = report.path;
        res.message = report.reused ? "reused " + report.path
                                    : std::string(damage.empty() ? "solved on demand"
                                                                 : "solved again") +
                                          ": " + std::to_string(report.sweeps) + " sweeps, " +
                                          std::to_string(report.seconds) + " s";
        ROS_INFO("policy_solver: goal %d: %s", req.goal, res.message.c_str());
      }
    } catch (const std::exception& e) {
      res.success = false;
      res.message = e.what();
      ROS_ERROR("policy_solver: get_policy goal %d: %s", req.goal, e.what());
    }
    lock.lock();
    solving_.erase(req.goal);
    solved_cv_.notify_all();
    return true;
  }

  ros::NodeHandle pnh_;
  mrg::PolicySolveOptions options_;
  std::unique_ptr<mrg::GuidanceProblem> problem_;
  mrg::PolicyIndex index_;
  std::string index_path_;
  ros::ServiceServer service_;
  std::mutex mutex_;  // index_, solving_
  std::condition_variable solved_cv_;
  std::set<mrg::VertexId> solving_;  // goals a get_policy call is solving now
};

}  // namespace

int main(int argc, char** argv) {
  if (mrg_ros::printHelpIfAsked(argc, argv, "policy_solver",
                                "Precomputes (or reuses) the value-iteration policy files of the "
                                "goals of ~map_file / ~graph_file, names them on the parameter "
                                "server, and solves a missing goal on demand (~get_policy).")) {
    return 0;
  }
  const std::vector<std::string> command_line = mrg_ros::OwnParams::fromCommandLine(argc, argv);
  ros::init(argc, argv, "policy_solver");
  // Status left by an earlier run on the same master must not tell a controller that this run
  // is ready (or where its files are) before it is; this run's goes when it ends.
  mrg_ros::OwnParams own(ros::NodeHandle("~"), command_line,
                         {"ready", "index_file", "policy_files"});
  PolicySolverNode node(ros::NodeHandle("~"));
  if (!node.start()) return 1;
  // Threads for get_policy: one may solve a goal while the others answer (see the top).
  ros::MultiThreadedSpinner spinner(4);
  spinner.spin();
  return 0;
}
