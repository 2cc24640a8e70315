#include "multi_robot_guidance/experiment/uct_policy.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "multi_robot_guidance/experiment/experiment.h"
#include "multi_robot_guidance/util/uct.h"

namespace mrg {

std::vector<ParamField> GuidanceUctParams::fields() {
  return {
      ParamField::integerField("uct_rollouts", "tree search: simulations per decision", &rollouts, 1, 1e9),
      ParamField::realField("uct_reward_bound", "m",
                            "tree search: UCB scale; leaf 0, 1: a simulation ends once this much is walked, "
                            "returns clamped; leaf 2: the cap of the exact leaf values",
                            &reward_bound, 1e-9, 1e12),
      ParamField::realField("uct_exploration", "", "tree search: UCB exploration constant (returns scaled to [-1, 0])",
                            &exploration, 0.0, 1e6),
      ParamField::integerField("uct_max_nodes", "tree search: nodes per tree beyond which none is added",
                               &max_nodes, 1, 1e9),
      ParamField::flagField("uct_keep_tree", "tree search: keep and re-root the tree across an episode's decisions",
                            &keep_tree),
      ParamField::integerField("uct_backup",
                               "tree search: values backed up as 0 the means of the returns (UCT), 1 MaxUCT "
                               "(outcome-weighted, best edge), 2 expectations with the model's probabilities "
                               "(needs leaf 2; the choice: the best value), 3 the same with upper bounds (a robot to place at every "
                               "step) steering the search (needs leaf 2; exploration unused)",
                               &backup, 0, 3),
      ParamField::flagField("uct_share_nodes",
                            "tree search, backup 2 and 3: one node per state, shared by every path that "
                            "reaches it (a graph searched as RTDP does); 0 and 1 keep a node per path",
                            &share_nodes),
      ParamField::integerField("uct_leaf",
                               "tree search: leaf value: 0 heuristic rollout, 1 the same until no robot is left then "
                               "the exact no-robot distance, 2 exact: one robot placed now at the best node or none",
                               &leaf, 0, 2),
  };
}

std::vector<Action> uctSearchActions(const GuidanceModel& model, const State& s, VertexId goal) {
  std::vector<Action> actions = model.actions(s, goal);
  if (s.vis_robot != kNoVertex || s.point_to >= 0) {
    actions.erase(std::remove_if(actions.begin(), actions.end(),
                                 [](const Action& a) { return a.type == ActionType::PlaceRobot; }),
                  actions.end());
  }
  return actions;
}

namespace {

// The 2014 model as the generic tree search sees it: the model's actions, WAIT drawing the
// person's move from the human model (reward: minus the metres walked), tree lookups by the
// exact state index, leaves valued as GuidanceUctParams::leaf says (no_robot: noRobotDistances).
struct GuidanceSearchDomain {
  struct State {
    mrg::State state;
    double walked = 0.0;  // metres walked in this simulation
  };
  using Action = mrg::Action;
  const GuidanceModel* model = nullptr;
  const Policy* rollout_policy = nullptr;
  const std::vector<double>* no_robot = nullptr;  // noRobotDistances by combo (leaf 1, 2)
  const std::vector<double>* unlimited = nullptr;  // unlimitedRobotDistances by combo (backup 3)
  int leaf = 0;
  VertexId goal = kNoVertex;
  double bound = 0.0;

  std::vector<Action> actions(const State& s) const { return uctSearchActions(*model, s.state, goal); }
  bool concrete(const State& s, const Action& edge, Action* out) const {
    (void)s;
    *out = edge;
    return true;
  }
  bool sameEdge(const Action& a, const Action& b) const { return a == b; }
  // Every outcome of a in s (the expected backup): the person's moves with the model's
  // probabilities for WAIT, else the one deterministic state.
  void outcomes(const State& s, const Action& a, std::vector<UctDraw<State>>* out) const {
    if (a.type != ActionType::Wait) {
      out->push_back(UctDraw<State>{1.0, 0.0, State{model->applyDeterministic(s.state, a), s.walked}});
      return;
    }
    for (const MotionOutcome& m : model->humanMotion(s.state, goal)) {
      if (m.probability <= 0.0) continue;
      const double metres = euclidDist(model->graph(), s.state.cur_node, m.next);
      out->push_back(UctDraw<State>{m.probability, -metres, State{model->moveTo(s.state, m.next), s.walked + metres}});
    }
  }
  // With no robot left the exact leaf (2) is the exact value: only the arrow is left to choose.
  bool exact(const State& s) const { return leaf == 2 && s.state.robots_left == 0; }
  void beginSimulation(State& s, std::mt19937_64& rng) const {  // the model has no hidden future
    (void)s;
    (void)rng;
  }
  // With the exact leaf (2) a simulation is bounded by the tree's depth, and its return is not
  // clamped: clamping each sample at the bound (as the rollouts need) makes an action that often
  // leads the person far astray look better than its expected distance (capped per state, as VI's
  // values are) says.
  bool stop(const State& s) const { return s.state.cur_node == goal || (leaf != 2 && s.walked >= bound); }
  double apply(State& s, const Action& a, std::mt19937_64& rng) const {
    if (a.type != ActionType::Wait) {
      s.state = model->applyDeterministic(s.state, a);
      return 0.0;
    }
    const double before = s.walked;
    walkOneStep(*model, s.state, goal, rng, &s.walked);
    return before - s.walked;
  }
  // The exact metres still to walk from s when at most one robot more is placed, now, at the
  // best node (or none): noRobotDistances after each placement the search allows in s.
  double placeOneOrNone(const mrg::State& s) const {
    const auto noRobot = [&](const mrg::State& t) {
      return (*no_robot)[model->stateIndex(t) - model->levelOffset(t.robots_left)];
    };
    double best = noRobot(s);
    if (s.robots_left == 0) return best;
    for (const Action& a : uctSearchActions(*model, s, goal)) {
      if (a.type == ActionType::PlaceRobot) best = std::min(best, noRobot(model->applyDeterministic(s, a)));
    }
    return best;
  }
  uint64_t key(const State& s) const { return model->stateIndex(s.state); }
  // The bounded backup's upper bound: no policy makes the person walk less than one with a robot
  // to place at every step (asked only where the leaf is not exact: robots left, not the goal).
  double optimistic(const State& s) const {
    return -(*unlimited)[model->stateIndex(s.state) - model->levelOffset(s.state.robots_left)];
  }
  double rollout(const State& s, std::mt19937_64& rng) const {
    if (stop(s)) return 0.0;
    if (leaf == 2) return -placeOneOrNone(s.state);
    if (leaf == 1) {  // the heuristic until no robot is left, then the exact remaining distance
      State r = s;
      while (!stop(r)) {
        if (r.state.robots_left == 0) return s.walked - r.walked - (*no_robot)[model->stateIndex(r.state)];
        apply(r, rollout_policy->act(r.state), rng);
      }
      return s.walked - r.walked;
    }
    EpisodeOptions options;
    options.distance_cap = bound - s.walked;
    return -simulateEpisode(*model, *rollout_policy, s.state, rng, options).distance;
  }
};

}  // namespace

namespace {

// The sweep of noRobotDistances and unlimitedRobotDistances: the expected metres to walk from
// every combo of one robotsLeft level, where a placement (`placements`) leads to its combo in the
// same level, as if the robots never ran out.
std::vector<double> levelDistances(const GuidanceModel& model, VertexId goal, double floor, double epsilon,
                                   bool placements, const char* caller) {
  const Graph& graph = model.graph();
  if (!graph.contains(goal)) {
    throw std::out_of_range(std::string(caller) + ": goal " + std::to_string(goal) + " outside the graph");
  }
  const auto dist = model.waitDistributionFor(goal);
  const auto& wait_begin = model.waitBegin();
  const auto& wait_next = model.waitNext();
  const auto& det_begin = model.detBegin();
  const auto& det_next = model.detNext();
  const size_t n = model.numCombos();
  std::vector<double> metres(wait_next.size());  // per wait entry: the edge walked
  for (size_t c = 0; c < n; ++c) {
    for (uint32_t e = wait_begin[c]; e < wait_begin[c + 1]; ++e) {
      metres[e] = euclidDist(graph, model.comboNode(c), model.comboNode(wait_next[e]));
    }
  }
  std::vector<double> value(n, 0.0);
  for (double change = kInfinity; change > epsilon;) {
    change = 0.0;
    for (size_t c = 0; c < n; ++c) {
      if (model.comboNode(c) == goal) continue;
      double v = kInfinity;
      if (model.comboUnassigned(c)) {  // the best arrow (directHuman stays in the level)
        for (uint32_t e = det_begin[c]; e < det_begin[c + 1]; ++e) v = std::min(v, value[det_next[e]]);
      } else {
        double wait = 0.0;
        for (uint32_t e = wait_begin[c]; e < wait_begin[c + 1]; ++e) {
          wait += dist->probability[e] * (metres[e] + value[wait_next[e]]);
        }
        v = wait;
        if (placements) {
          for (uint32_t e = det_begin[c]; e < det_begin[c + 1]; ++e) v = std::min(v, value[det_next[e]]);
        }
      }
      v = std::min(v, floor);
      change = std::max(change, std::abs(v - value[c]));
      value[c] = v;
    }
  }
  return value;
}

}  // namespace

std::vector<double> noRobotDistances(const GuidanceModel& model, VertexId goal, double floor, double epsilon) {
  return levelDistances(model, goal, floor, epsilon, false, "noRobotDistances");
}

std::vector<double> unlimitedRobotDistances(const GuidanceModel& model, VertexId goal, double floor, double epsilon) {
  return levelDistances(model, goal, floor, epsilon, true, "unlimitedRobotDistances");
}

// The domain the searches run on (pointing at the policy's tables), the kept tree (keep_tree) and
// the decision that the next act continues from.
struct UctPolicy::Memory {
  GuidanceSearchDomain domain;
  UctTree<GuidanceSearchDomain> tree;
  bool has_last = false;  // the tree's root is the state of the last act, which chose last_action
  Action last_action;
};

UctPolicy::UctPolicy(const GuidanceModel& model, VertexId goal, const GuidanceUctParams& params)
    : model_(model), goal_(goal), params_(params), rollout_policy_(model, goal), memory_(std::make_unique<Memory>()) {
  if (params_.rollouts < 1) throw std::invalid_argument("UctPolicy: rollouts must be at least 1");
  if (!(params_.reward_bound > 0.0)) throw std::invalid_argument("UctPolicy: reward_bound must be positive");
  if (params_.leaf < 0 || params_.leaf > 2) throw std::invalid_argument("UctPolicy: leaf must be 0, 1 or 2");
  if (params_.backup < 0 || params_.backup > 3) throw std::invalid_argument("UctPolicy: backup must be 0, 1, 2 or 3");
  if (params_.backup >= 2 && params_.leaf != 2) {
    throw std::invalid_argument("UctPolicy: backup " + std::to_string(params_.backup) +
                                " (expectations) needs leaf 2 (exact leaf values)");
  }
  memory_->tree.shareNodes(sharesNodes());
  if (params_.leaf > 0) no_robot_ = noRobotDistances(model_, goal_, params_.reward_bound);
  if (params_.backup == 3) unlimited_ = unlimitedRobotDistances(model_, goal_, params_.reward_bound);
  memory_->domain = GuidanceSearchDomain{&model_, &rollout_policy_, &no_robot_, &unlimited_, params_.leaf, goal_,
                                         params_.reward_bound};
}

UctPolicy::~UctPolicy() = default;

void UctPolicy::startEpisode() const {
  memory_->tree.clear();
  memory_->has_last = false;
}

// Runs the decision's search in s into `tree`.
template <typename Domain>
void searchFrom(const GuidanceModel& model, const Domain& domain, const GuidanceUctParams& params, const State& s,
                UctTree<Domain>& tree) {
  const UctSearchParams search{params.reward_bound, params.exploration, params.max_nodes, params.leaf != 2,
                               static_cast<UctBackup>(params.backup)};
  tree.rng.seed(splitmix64(params.seed ^ splitmix64(model.stateIndex(s) + 1)));
  const typename Domain::State root{s, 0.0};
  tree.refreshRoot(domain, root);
  for (int i = 0; i < params.rollouts && !tree.rootSolved(); ++i) tree.simulate(domain, root, search);
}

std::vector<UctRootAction> UctPolicy::search(const State& s) const {
  if (!model_.isValid(s)) throw std::out_of_range("UctPolicy::search: invalid state " + toString(s));
  const GuidanceSearchDomain& domain = memory_->domain;
  UctTree<GuidanceSearchDomain> tree;
  tree.shareNodes(sharesNodes());
  searchFrom(model_, domain, params_, s, tree);
  std::vector<UctRootAction> out;
  for (const auto& edge : tree.rootEdges()) {
    const double value = edge.visits == 0 ? 0.0 : params_.backup != 0 ? edge.value : edge.total / edge.visits;
    out.push_back(UctRootAction{edge.action, edge.visits, value, params_.backup == 3 && edge.visits > 0 ? edge.upper : value});
  }
  return out;
}

uint32_t UctPolicy::keptVisits(const State& s) const {
  if (!memory_->has_last) return 0;
  const GuidanceSearchDomain& domain = memory_->domain;
  return memory_->tree.childVisits(domain, memory_->last_action, model_.stateIndex(s));
}

uint32_t UctPolicy::rootVisits() const { return memory_->tree.empty() ? 0 : memory_->tree.rootVisits(); }

Action UctPolicy::act(const State& s) const {
  if (!model_.isValid(s)) throw std::out_of_range("UctPolicy::act: invalid state " + toString(s));
  const std::vector<Action> actions = uctSearchActions(model_, s, goal_);
  if (actions.empty()) return Action{};  // the goal
  const GuidanceSearchDomain& domain = memory_->domain;
  Memory& memory = *memory_;
  UctTree<GuidanceSearchDomain>& tree = memory.tree;
  // Continue from s's subtree when s is an outcome of the last decision, else a fresh tree.
  if (params_.keep_tree && memory.has_last) {
    tree.advance(domain, memory.last_action, model_.stateIndex(s));
  } else {
    tree.clear();
  }
  Action action = actions.front();
  if (actions.size() > 1) {
    searchFrom(model_, domain, params_, s, tree);
    const GuidanceSearchDomain::State root{s, 0.0};
    if (params_.backup == 3) {
      bestValueRootAction(domain, tree, root, &action, -params_.reward_bound);
    } else if (params_.backup == 2) {
      bestValueRootAction(domain, tree, root, &action);
    } else {
      mostVisitedRootAction(domain, {&tree}, root, &action);
    }
  }
  memory.has_last = params_.keep_tree;
  memory.last_action = action;
  return action;
}

}  // namespace mrg
