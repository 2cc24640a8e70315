#include "multi_robot_guidance/experiment/uct_policy.h"

#include <algorithm>
#include <stdexcept>

#include "multi_robot_guidance/experiment/experiment.h"
#include "multi_robot_guidance/util/uct.h"

namespace mrg {

std::vector<ParamField> GuidanceUctParams::fields() {
  return {
      ParamField::integerField("uct_rollouts", "tree search: simulations per decision", &rollouts, 1, 1e9),
      ParamField::realField("uct_reward_bound", "m", "tree search: a simulation ends once this much is walked",
                            &reward_bound, 1e-9, 1e12),
      ParamField::realField("uct_exploration", "", "tree search: UCB exploration constant (returns scaled to [-1, 0])",
                            &exploration, 0.0, 1e6),
      ParamField::integerField("uct_max_nodes", "tree search: nodes per decision's tree beyond which none is added",
                               &max_nodes, 1, 1e9),
  };
}

namespace {

// A_s without placeRobot while a placed robot still guides the person (visible ahead, or
// pointing at the current node): the restriction of the authors' planner (docs/fleet.md).
std::vector<Action> searchActions(const GuidanceModel& model, const State& s, VertexId goal) {
  std::vector<Action> actions = model.actions(s, goal);
  if (s.vis_robot != kNoVertex || s.point_to >= 0) {
    actions.erase(std::remove_if(actions.begin(), actions.end(),
                                 [](const Action& a) { return a.type == ActionType::PlaceRobot; }),
                  actions.end());
  }
  return actions;
}

// The 2014 model as the generic tree search sees it: the model's actions, WAIT drawing the
// person's move from the human model (reward: minus the metres walked), tree lookups by the
// exact state index, heuristic rollouts.
struct GuidanceSearchDomain {
  struct State {
    mrg::State state;
    double walked = 0.0;  // metres walked in this simulation
  };
  using Action = mrg::Action;
  const GuidanceModel* model = nullptr;
  const Policy* rollout_policy = nullptr;
  VertexId goal = kNoVertex;
  double bound = 0.0;

  std::vector<Action> actions(const State& s) const { return searchActions(*model, s.state, goal); }
  bool concrete(const State& s, const Action& edge, Action* out) const {
    (void)s;
    *out = edge;
    return true;
  }
  bool sameEdge(const Action& a, const Action& b) const { return a == b; }
  void beginSimulation(State& s, std::mt19937_64& rng) const {  // the model has no hidden future
    (void)s;
    (void)rng;
  }
  bool stop(const State& s) const { return s.state.cur_node == goal || s.walked >= bound; }
  double apply(State& s, const Action& a, std::mt19937_64& rng) const {
    if (a.type != ActionType::Wait) {
      s.state = model->applyDeterministic(s.state, a);
      return 0.0;
    }
    const double before = s.walked;
    walkOneStep(*model, s.state, goal, rng, &s.walked);
    return before - s.walked;
  }
  uint64_t key(const State& s) const { return model->stateIndex(s.state); }
  double rollout(const State& s, std::mt19937_64& rng) const {
    if (stop(s)) return 0.0;
    EpisodeOptions options;
    options.distance_cap = bound - s.walked;
    return -simulateEpisode(*model, *rollout_policy, s.state, rng, options).distance;
  }
};

}  // namespace

UctPolicy::UctPolicy(const GuidanceModel& model, VertexId goal, const GuidanceUctParams& params)
    : model_(model), goal_(goal), params_(params), rollout_policy_(model, goal) {
  if (params_.rollouts < 1) throw std::invalid_argument("UctPolicy: rollouts must be at least 1");
  if (!(params_.reward_bound > 0.0)) throw std::invalid_argument("UctPolicy: reward_bound must be positive");
}

// Runs the decision's search in s into `tree`.
template <typename Domain>
void searchFrom(const GuidanceModel& model, const Domain& domain, const GuidanceUctParams& params, const State& s,
                UctTree<Domain>& tree) {
  const UctSearchParams search{params.reward_bound, params.exploration, params.max_nodes};
  tree.rng.seed(splitmix64(params.seed ^ splitmix64(model.stateIndex(s) + 1)));
  const typename Domain::State root{s, 0.0};
  tree.refreshRoot(domain, root);
  for (int i = 0; i < params.rollouts; ++i) tree.simulate(domain, root, search);
}

std::vector<UctRootAction> UctPolicy::search(const State& s) const {
  if (!model_.isValid(s)) throw std::out_of_range("UctPolicy::search: invalid state " + toString(s));
  const GuidanceSearchDomain domain{&model_, &rollout_policy_, goal_, params_.reward_bound};
  UctTree<GuidanceSearchDomain> tree;
  searchFrom(model_, domain, params_, s, tree);
  std::vector<UctRootAction> out;
  for (const auto& edge : tree.rootEdges()) {
    out.push_back(UctRootAction{edge.action, edge.visits, edge.visits ? edge.total / edge.visits : 0.0});
  }
  return out;
}

Action UctPolicy::act(const State& s) const {
  if (!model_.isValid(s)) throw std::out_of_range("UctPolicy::act: invalid state " + toString(s));
  const std::vector<Action> actions = searchActions(model_, s, goal_);
  if (actions.empty()) return Action{};  // the goal
  if (actions.size() == 1) return actions.front();
  const GuidanceSearchDomain domain{&model_, &rollout_policy_, goal_, params_.reward_bound};
  UctTree<GuidanceSearchDomain> tree;
  searchFrom(model_, domain, params_, s, tree);
  const GuidanceSearchDomain::State root{s, 0.0};
  Action action;
  if (!mostVisitedRootAction(domain, {&tree}, root, &action)) return actions.front();
  return action;
}

}  // namespace mrg
