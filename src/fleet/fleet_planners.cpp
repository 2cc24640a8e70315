#include "multi_robot_guidance/fleet/fleet_planners.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <thread>

#include "multi_robot_guidance/experiment/experiment.h"
#include "multi_robot_guidance/util/uct.h"

namespace mrg {

namespace {

FleetAction makeAction(FleetActionType type, int robot, VertexId node = kNoVertex) {
  FleetAction a;
  a.type = type;
  a.robot = robot;
  a.node = node;
  return a;
}

// The robot among `robots` (all when `only_helping` is false) reaching the person's node first.
int firstToArrive(const FleetDomain& d, const FleetState& s, bool only_helping) {
  int best = -1;
  double best_time = kInfinity;
  for (size_t i = 0; i < s.robots.size(); ++i) {
    if (only_helping && s.robots[i].help_node == kNoVertex) continue;
    const double t = d.robotTime(s.robots[i], s.person().node);
    if (t < best_time) {
      best_time = t;
      best = static_cast<int>(i);
    }
  }
  return best;
}

bool someoneSentTo(const FleetState& s, VertexId v) {
  for (const RobotState& r : s.robots) {
    if (r.help_node == v) return true;
  }
  return false;
}

bool someoneReleasedFrom(const FleetState& s, VertexId v) {
  return std::find(s.released_from.begin(), s.released_from.end(), v) != s.released_from.end();
}

}  // namespace

// ---- helpers ----------------------------------------------------------------------------------

int singleRobotLeader(const FleetDomain& d, const FleetState& s) {
  const PersonState& p = s.person();
  if (p.assistance == Assistance::Led && p.assisting_robot >= 0) return p.assisting_robot;
  const int helping = firstToArrive(d, s, true);
  return helping >= 0 ? helping : firstToArrive(d, s, false);
}

int assignableRobot(const FleetDomain& d, const FleetState& s, VertexId v) {
  const double limit = d.pathDistance(s.person().node, v) / d.params().person_speed + 1e-9;
  int best = -1;
  double best_loss = kInfinity;
  for (size_t i = 0; i < s.robots.size(); ++i) {
    const RobotState& r = s.robots[i];
    if (r.help_node != kNoVertex || d.robotTime(r, v) > limit) continue;
    const double loss = d.detourLoss(r, v);
    if (loss < best_loss) {
      best_loss = loss;
      best = static_cast<int>(i);
    }
  }
  return best;
}

int treeAssignRobot(const FleetDomain& d, const FleetState& s, VertexId v) {
  const int robot = assignableRobot(d, s, v);
  if (robot >= 0 || v != s.person().node) return robot;
  for (const RobotState& r : s.robots) {
    if (r.help_node != kNoVertex) return -1;
  }
  return firstToArrive(d, s, false);
}

std::vector<FleetAction> restrictedActions(const FleetDomain& d, const FleetState& s) {
  std::vector<FleetAction> actions;
  if (d.isTerminal(s)) return actions;
  const FleetAction& last = s.last_action;
  if (last.type == FleetActionType::DirectPerson) {
    if (s.robots[static_cast<size_t>(last.robot)].help_node != kNoVertex) {
      actions.push_back(makeAction(FleetActionType::ReleaseRobot, last.robot));
      return actions;
    }
  } else if (last.type == FleetActionType::LeadPerson) {
    actions.push_back(FleetAction{});
    return actions;
  }
  const PersonState& p = s.person();
  bool unused_here = false;
  if (p.assistance == Assistance::None) {
    for (size_t i = 0; i < s.robots.size(); ++i) {
      const RobotState& r = s.robots[i];
      if (r.help_node != p.node || !d.atPersonNode(r, p)) continue;
      unused_here = true;
      for (VertexId n : d.graph().adjacentNodes(p.node)) {
        actions.push_back(makeAction(FleetActionType::DirectPerson, static_cast<int>(i), n));
        actions.push_back(makeAction(FleetActionType::LeadPerson, static_cast<int>(i), n));
      }
    }
  }
  for (VertexId v : d.visibility().visibleNodes(p.node)) {
    if (someoneSentTo(s, v) || someoneReleasedFrom(s, v)) continue;
    const int robot = treeAssignRobot(d, s, v);
    if (robot >= 0) actions.push_back(makeAction(FleetActionType::AssignRobot, robot, v));
  }
  for (size_t i = 0; i < s.robots.size(); ++i) {
    if (s.robots[i].help_node != kNoVertex) actions.push_back(makeAction(FleetActionType::ReleaseRobot, static_cast<int>(i)));
  }
  if (!unused_here) actions.push_back(FleetAction{});
  return actions;
}

double singleRobotRollout(const FleetDomain& d, const FleetState& s, double end_time, std::mt19937_64& rng) {
  if (d.isTerminal(s)) return 0.0;
  const int leader = singleRobotLeader(d, s);
  RobotState robot = s.robots[static_cast<size_t>(leader)];
  PersonState p = s.person();
  const double end = std::min(end_time, d.params().time_cap);
  const double weight = d.params().utility_weight;
  double time = s.time, total = 0.0;
  while (p.node != s.goal && time < end) {
    // SingleRobotPlanner::decide's choice for this robot (the others are released).
    if (p.assistance == Assistance::None && d.atPersonNode(robot, p)) {
      p.assistance = Assistance::Led;
      p.assisting_robot = leader;
      p.toward = d.nextHop(p.node, s.goal);
      robot.help_node = p.node;
    } else if (p.assistance != Assistance::Led && robot.help_node != p.node) {
      robot.help_node = p.node;
    }
    const FleetStep step = d.personMove(p, rng);
    const double loss = d.stepRobot(robot, leader, step, p.assistance == Assistance::Led, s.task_seed);
    FleetDomain::finishPersonMove(p, step.moved_to);
    time += step.duration;
    total -= step.duration + weight * loss;
  }
  return total;
}

double heuristicRollout(const FleetDomain& d, const FleetState& s, double end_time, std::mt19937_64& rng) {
  HeuristicPlanner heuristic(d);
  FleetState x = s;
  double total = 0.0;
  int instant = 0;
  while (!d.isTerminal(x) && x.time < end_time) {
    const FleetAction a = heuristic.decide(x);
    if (a.type != FleetActionType::Wait && ++instant > 1000) {
      throw std::logic_error("heuristicRollout: the heuristic took more than 1000 actions without WAIT");
    }
    if (a.type == FleetActionType::Wait) instant = 0;
    total += d.apply(x, a, rng).reward;
  }
  return total;
}

// ---- SingleRobot ------------------------------------------------------------------------------

FleetAction SingleRobotPlanner::decide(const FleetState& s) {
  const int leader = singleRobotLeader(domain_, s);
  for (size_t i = 0; i < s.robots.size(); ++i) {
    if (static_cast<int>(i) != leader && s.robots[i].help_node != kNoVertex) {
      return makeAction(FleetActionType::ReleaseRobot, static_cast<int>(i));
    }
  }
  const PersonState& p = s.person();
  if (p.assistance == Assistance::Led) return FleetAction{};
  const RobotState& r = s.robots[static_cast<size_t>(leader)];
  if (p.assistance == Assistance::None && domain_.atPersonNode(r, p)) {
    return makeAction(FleetActionType::LeadPerson, leader, domain_.nextHop(p.node, s.goal));
  }
  if (r.help_node != p.node) return makeAction(FleetActionType::AssignRobot, leader, p.node);
  return FleetAction{};
}

// ---- Heuristic --------------------------------------------------------------------------------

VertexId HeuristicPlanner::likelyNext(const PersonState& p) const {
  VertexId best = kNoVertex;
  double best_p = -1.0;
  for (const MotionOutcome& o : domain_.humanMotion(p)) {
    if (o.probability > best_p) {
      best_p = o.probability;
      best = o.next;
    }
  }
  return best;
}

VertexId HeuristicPlanner::decisionPoint(VertexId cur, VertexId next, VertexId goal) const {
  if (next == goal) return kNoVertex;
  if (domain_.nextHop(cur, goal) != next) return next;
  PersonState walker;
  walker.prev_node = cur;
  walker.node = next;
  while (walker.node != goal) {
    const VertexId hop = domain_.nextHop(walker.node, goal);
    if (likelyNext(walker) != hop) return walker.node;
    walker.prev_node = walker.node;
    walker.node = hop;
  }
  return kNoVertex;
}

FleetAction HeuristicPlanner::decide(const FleetState& s) {
  const FleetDomain& d = domain_;
  const PersonState& p = s.person();
  const FleetAction& last = s.last_action;
  if (last.type == FleetActionType::DirectPerson && s.robots[static_cast<size_t>(last.robot)].help_node != kNoVertex) {
    return makeAction(FleetActionType::ReleaseRobot, last.robot);
  }
  if (p.assistance == Assistance::Led) return FleetAction{};
  int here = -1;
  for (size_t i = 0; i < s.robots.size() && here < 0; ++i) {
    if (s.robots[i].help_node == p.node && d.atPersonNode(s.robots[i], p)) here = static_cast<int>(i);
  }
  if (p.assistance == Assistance::None && here >= 0) {
    // Direct when the next decision point is covered (a robot sent there or one that can be),
    // else lead.
    const VertexId hop = d.nextHop(p.node, s.goal);
    const VertexId point = decisionPoint(p.node, hop, s.goal);
    const bool covered = point == kNoVertex || someoneSentTo(s, point) || assignableRobot(d, s, point) >= 0;
    return makeAction(covered ? FleetActionType::DirectPerson : FleetActionType::LeadPerson, here, hop);
  }
  const VertexId next = p.assistance == Assistance::Directed ? p.toward : likelyNext(p);
  // Release the robots that are no longer of use: sent off the way ahead, or to the person's
  // node when they already have their assistance or the robot is not there.
  std::vector<VertexId> ahead = d.shortestPath(p.node, s.goal);
  ahead.push_back(next);
  for (size_t i = 0; i < s.robots.size(); ++i) {
    const RobotState& r = s.robots[i];
    if (r.help_node == kNoVertex) continue;
    const bool off_way = std::find(ahead.begin(), ahead.end(), r.help_node) == ahead.end();
    const bool at_person = r.help_node == p.node && (p.assistance != Assistance::None || !d.atPersonNode(r, p));
    if (off_way || at_person) return makeAction(FleetActionType::ReleaseRobot, static_cast<int>(i));
  }
  const VertexId point = decisionPoint(p.node, next, s.goal);
  if (point != kNoVertex && d.visibility().visible(p.node, point) && !someoneSentTo(s, point) &&
      !someoneReleasedFrom(s, point)) {
    const int robot = assignableRobot(d, s, point);
    if (robot >= 0) return makeAction(FleetActionType::AssignRobot, robot, point);
  }
  return FleetAction{};
}

// ---- UCT --------------------------------------------------------------------------------------

std::vector<ParamField> UctParams::fields() {
  return {
      ParamField::realField("horizon", "s", "tree search: simulations look this far ahead", &horizon, 0.0, 1e9),
      ParamField::realField("reward_bound", "", "tree search: returns clamped to [-bound, 0] and scaled by it",
                            &reward_bound, 1e-9, 1e12),
      ParamField::realField("exploration", "", "tree search: UCB exploration constant (returns scaled to [-1, 0])",
                            &exploration, 0.0, 1e6),
      ParamField::realField("budget_factor", "",
                            "tree search: planning time per decision, times the person's current edge time",
                            &budget_factor, 0.0, 1e6),
      ParamField::integerField("rollouts", "tree search: > 0: this many simulations per decision (reproducible)",
                               &rollouts, 0, 1e9),
      ParamField::integerField("threads", "tree search: trees searched in parallel, merged at the root",
                               &threads, 1, 256),
      ParamField::integerField("max_nodes", "tree search: nodes per tree beyond which no node is added",
                               &max_nodes, 1, 1e9),
      ParamField::flagField("heuristic_rollout",
                            "tree search: rollouts follow the heuristic (whole fleet) instead of SingleRobot",
                            &heuristic_rollout),
  };
}

namespace {

// Tree edges stand for an action up to the robot of an ASSIGN (chosen when it is applied).
bool sameTreeAction(const FleetAction& a, const FleetAction& b) {
  if (a.type != b.type) return false;
  switch (a.type) {
    case FleetActionType::Wait: return true;
    case FleetActionType::AssignRobot: return a.node == b.node;
    case FleetActionType::ReleaseRobot: return a.robot == b.robot;
    default: return a.robot == b.robot && a.node == b.node;
  }
}

// The state as the tree looks it up (the abstraction of the robots' positions): the person,
// the last action, the nodes released from, and for each robot sent somewhere its help node
// and the node it is nearest along its edge. Robots on their own tasks are left out (where
// their tasks take them is random in the search; whether one can help is decided on the
// concrete state when an ASSIGN is applied), as are time and exact positions.
uint64_t stateKey(const FleetDomain& d, const FleetState& s) {
  uint64_t h = 0x8f1bbcdcULL;
  const auto mix = [&h](int64_t v) { h = splitmix64(h ^ static_cast<uint64_t>(v)); };
  const PersonState& p = s.person();
  mix(p.node);
  mix(p.prev_node);
  mix(static_cast<int>(p.assistance) * 65536 + p.assisting_robot);
  mix(p.toward);
  mix(static_cast<int>(s.last_action.type) * 65536 + s.last_action.robot);
  for (size_t i = 0; i < s.robots.size(); ++i) {
    const RobotState& r = s.robots[i];
    if (r.help_node == kNoVertex) continue;
    VertexId near = r.from;
    if (!r.atNode() && 2.0 * r.progress > d.pathDistance(r.from, r.to)) near = r.to;
    mix((static_cast<int64_t>(i) << 48) ^ (static_cast<int64_t>(near) << 24) ^ r.help_node);
  }
  for (VertexId v : s.released_from) mix(v);
  return h;
}

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

// The fleet domain as the generic tree search (util/uct.h) sees it: the restricted action set,
// simulations up to the horizon of the decision, SingleRobot (or heuristic) rollouts.
struct UctPlanner::SearchDomain {
  using State = FleetState;
  using Action = FleetAction;
  const FleetDomain* domain = nullptr;
  double horizon_end = 0.0;
  bool heuristic_rollout = false;

  std::vector<FleetAction> actions(const FleetState& s) const { return restrictedActions(*domain, s); }
  // The robot of an ASSIGN is chosen on the concrete state.
  bool concrete(const FleetState& s, const FleetAction& edge_action, FleetAction* out) const {
    FleetAction a = edge_action;
    if (a.type == FleetActionType::AssignRobot) {
      a.robot = treeAssignRobot(*domain, s, a.node);
      if (a.robot < 0) return false;
    }
    if (!domain->isApplicable(s, a)) return false;
    *out = a;
    return true;
  }
  bool sameEdge(const FleetAction& a, const FleetAction& b) const { return sameTreeAction(a, b); }
  // The search does not know the robots' future tasks.
  void beginSimulation(FleetState& s, std::mt19937_64& rng) const { s.task_seed = rng(); }
  bool stop(const FleetState& s) const { return domain->isTerminal(s) || s.time >= horizon_end; }
  double apply(FleetState& s, const FleetAction& a, std::mt19937_64& rng) const {
    return domain->apply(s, a, rng).reward;
  }
  uint64_t key(const FleetState& s) const { return stateKey(*domain, s); }
  double rollout(const FleetState& s, std::mt19937_64& rng) const {
    return heuristic_rollout ? heuristicRollout(*domain, s, horizon_end, rng)
                             : singleRobotRollout(*domain, s, horizon_end, rng);
  }
};

struct UctPlanner::Tree : UctTree<UctPlanner::SearchDomain> {};

UctPlanner::UctPlanner(const FleetDomain& domain, const UctParams& params, uint64_t seed)
    : domain_(domain), params_(params), seed_(seed) {
  if (params_.threads < 1) throw std::invalid_argument("UctPlanner: threads must be at least 1");
  if (params_.reward_bound <= 0.0) throw std::invalid_argument("UctPlanner: reward_bound must be positive");
  reset();
}

UctPlanner::~UctPlanner() = default;

void UctPlanner::reset() {
  trees_.clear();
  for (int t = 0; t < params_.threads; ++t) {
    auto tree = std::make_unique<Tree>();
    tree->rng.seed(splitmix64(seed_ ^ splitmix64(static_cast<uint64_t>(t) + 1)));
    trees_.push_back(std::move(tree));
  }
  decisions_ = 0;
}

double UctPlanner::budgetSeconds(const FleetState& s) const {
  const PersonState& p = s.person();
  double length = 0.0;
  if (p.prev_node != p.node && domain_.graph().hasEdge(p.prev_node, p.node)) {
    length = domain_.pathDistance(p.prev_node, p.node);
  } else {
    length = kInfinity;
    for (VertexId w : domain_.graph().adjacentNodes(p.node)) length = std::min(length, domain_.pathDistance(p.node, w));
  }
  return params_.budget_factor * length / domain_.params().person_speed;
}

FleetAction UctPlanner::decide(const FleetState& s) {
  const auto t0 = std::chrono::steady_clock::now();
  SearchDomain search_domain;
  search_domain.domain = &domain_;
  search_domain.horizon_end = s.time + params_.horizon;
  search_domain.heuristic_rollout = params_.heuristic_rollout;
  const UctSearchParams search_params = params_.searchParams();
  for (auto& tree : trees_) tree->refreshRoot(search_domain, s);
  const size_t threads = trees_.size();
  std::vector<uint64_t> done(threads, 0);
  const double budget = budgetSeconds(s);
  const auto search = [&](size_t t) {
    Tree& tree = *trees_[t];
    if (params_.rollouts > 0) {
      const uint64_t count = static_cast<uint64_t>(params_.rollouts) / threads +
                             (t < static_cast<uint64_t>(params_.rollouts) % threads ? 1 : 0);
      for (uint64_t i = 0; i < count; ++i) tree.simulate(search_domain, s, search_params);
      done[t] = count;
    } else {
      do {
        for (int i = 0; i < 16; ++i) tree.simulate(search_domain, s, search_params);
        done[t] += 16;
      } while (secondsSince(t0) < budget);
    }
  };
  if (threads == 1) {
    search(0);
  } else {
    std::vector<std::thread> workers;
    for (size_t t = 0; t < threads; ++t) workers.emplace_back(search, t);
    for (auto& w : workers) w.join();
  }
  // The root edges merged over the trees; the most visited wins.
  std::vector<const UctTree<SearchDomain>*> trees;
  for (const auto& tree : trees_) trees.push_back(tree.get());
  FleetAction action;
  const bool found = mostVisitedRootAction(search_domain, trees, s, &action);
  stats_.simulations = 0;
  for (uint64_t n : done) stats_.simulations += n;
  stats_.seconds = secondsSince(t0);
  stats_.nodes = trees_[0]->size();
  ++decisions_;
  if (!found) return SingleRobotPlanner(domain_).decide(s);  // nothing searched applies
  return action;
}

void UctPlanner::observe(const FleetAction& a, const FleetState& after) {
  SearchDomain search_domain;
  search_domain.domain = &domain_;
  const uint64_t key = stateKey(domain_, after);
  for (auto& tree : trees_) tree->advance(search_domain, a, key);
}

}  // namespace mrg
