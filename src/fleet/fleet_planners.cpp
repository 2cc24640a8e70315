#include "multi_robot_guidance/fleet/fleet_planners.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <thread>

#include "multi_robot_guidance/experiment/experiment.h"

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
  std::vector<VertexId> ahead = shortestPath(d.graph(), p.node, s.goal);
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
  };
}

namespace {

constexpr uint32_t kNoNode = 0xffffffffu;

struct UctEdge {
  FleetAction action;
  uint32_t visits = 0;
  double total = 0.0;
  std::vector<std::pair<uint64_t, uint32_t>> outcomes;  // abstract state key -> child node
};

struct UctNode {
  uint32_t visits = 0;
  std::vector<UctEdge> edges;
};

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

struct UctPlanner::Tree {
  const FleetDomain* domain = nullptr;
  const UctParams* params = nullptr;
  std::vector<UctNode> nodes;
  uint32_t root = kNoNode;
  std::mt19937_64 rng;

  uint32_t newNode(const FleetState& s) {
    UctNode node;
    for (const FleetAction& a : restrictedActions(*domain, s)) node.edges.push_back(UctEdge{a, 0, 0.0, {}});
    nodes.push_back(std::move(node));
    return static_cast<uint32_t>(nodes.size() - 1);
  }

  // The root's edges made those of the true state `s` (kept statistics where the action is
  // the same).
  void refreshRoot(const FleetState& s) {
    if (root == kNoNode) {
      root = newNode(s);
      return;
    }
    std::vector<UctEdge> old = std::move(nodes[root].edges);
    std::vector<UctEdge> edges;
    for (const FleetAction& a : restrictedActions(*domain, s)) {
      auto it = std::find_if(old.begin(), old.end(), [&](const UctEdge& e) { return sameTreeAction(e.action, a); });
      if (it != old.end()) {
        edges.push_back(std::move(*it));
        edges.back().action = a;
      } else {
        edges.push_back(UctEdge{a, 0, 0.0, {}});
      }
    }
    nodes[root].edges = std::move(edges);
  }

  // The concrete action of an edge in `s`, or false when it does not apply there.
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

  void simulate(const FleetState& root_state, double horizon_end) {
    const FleetDomain& d = *domain;
    FleetState s = root_state;
    s.task_seed = rng();  // the search does not know the robots' future tasks
    std::vector<std::pair<uint32_t, uint32_t>> path;  // (node, edge)
    std::vector<double> rewards;
    uint32_t node = root;
    double leaf = 0.0;
    while (true) {
      if (d.isTerminal(s) || s.time >= horizon_end) break;
      // UCB1 over the edges that apply here; an untried one first.
      const UctNode& n = nodes[node];
      int chosen = -1;
      FleetAction action;
      double best = -kInfinity;
      const double log_visits = std::log(std::max<uint32_t>(n.visits, 1));
      for (size_t e = 0; e < n.edges.size(); ++e) {
        FleetAction a;
        if (!concrete(s, n.edges[e].action, &a)) continue;
        const UctEdge& edge = n.edges[e];
        if (edge.visits == 0) {
          chosen = static_cast<int>(e);
          action = a;
          break;
        }
        const double score = edge.total / edge.visits / params->reward_bound +
                             params->exploration * std::sqrt(log_visits / edge.visits);
        if (score > best) {
          best = score;
          chosen = static_cast<int>(e);
          action = a;
        }
      }
      if (chosen < 0) {
        leaf = singleRobotRollout(d, s, horizon_end, rng);
        break;
      }
      const FleetStep step = d.apply(s, action, rng);
      path.emplace_back(node, static_cast<uint32_t>(chosen));
      rewards.push_back(step.reward);
      const uint64_t key = stateKey(d, s);
      auto& outcomes = nodes[node].edges[static_cast<size_t>(chosen)].outcomes;
      auto it = std::find_if(outcomes.begin(), outcomes.end(), [key](const auto& o) { return o.first == key; });
      if (it != outcomes.end()) {
        node = it->second;
        continue;
      }
      if (nodes.size() < static_cast<size_t>(params->max_nodes)) {
        const uint32_t child = newNode(s);  // may move nodes: `outcomes` is not used after this
        nodes[path.back().first].edges[path.back().second].outcomes.emplace_back(key, child);
      }
      leaf = singleRobotRollout(d, s, horizon_end, rng);
      break;
    }
    double ret = leaf;
    for (size_t i = path.size(); i-- > 0;) {
      ret += rewards[i];
      UctNode& n = nodes[path[i].first];
      UctEdge& edge = n.edges[path[i].second];
      ++n.visits;
      ++edge.visits;
      edge.total += std::max(ret, -params->reward_bound);
    }
  }

  // Keeps only the subtree below `new_root` (renumbered, the root first).
  void reroot(uint32_t new_root) {
    std::vector<UctNode> kept;
    std::vector<uint32_t> order = {new_root};
    std::vector<uint32_t> remap(nodes.size(), kNoNode);
    remap[new_root] = 0;
    for (size_t i = 0; i < order.size(); ++i) {
      for (const UctEdge& e : nodes[order[i]].edges) {
        for (const auto& o : e.outcomes) {
          if (remap[o.second] == kNoNode) {
            remap[o.second] = static_cast<uint32_t>(order.size());
            order.push_back(o.second);
          }
        }
      }
    }
    kept.reserve(order.size());
    for (uint32_t old : order) {
      kept.push_back(std::move(nodes[old]));
      for (UctEdge& e : kept.back().edges) {
        for (auto& o : e.outcomes) o.second = remap[o.second];
      }
    }
    nodes = std::move(kept);
    root = 0;
  }
};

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
    tree->domain = &domain_;
    tree->params = &params_;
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
  const double horizon_end = s.time + params_.horizon;
  for (auto& tree : trees_) tree->refreshRoot(s);
  const size_t threads = trees_.size();
  std::vector<uint64_t> done(threads, 0);
  const double budget = budgetSeconds(s);
  const auto search = [&](size_t t) {
    Tree& tree = *trees_[t];
    if (params_.rollouts > 0) {
      const uint64_t count = static_cast<uint64_t>(params_.rollouts) / threads +
                             (t < static_cast<uint64_t>(params_.rollouts) % threads ? 1 : 0);
      for (uint64_t i = 0; i < count; ++i) tree.simulate(s, horizon_end);
      done[t] = count;
    } else {
      do {
        for (int i = 0; i < 16; ++i) tree.simulate(s, horizon_end);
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
  // The root edges merged over the trees; the most visited wins (ties: the better mean return,
  // then the earlier edge).
  const UctNode& root0 = trees_[0]->nodes[trees_[0]->root];
  int chosen = -1;
  double best_mean = -kInfinity;
  uint64_t best_visits = 0;
  FleetAction action;
  for (size_t e = 0; e < root0.edges.size(); ++e) {
    FleetAction a;
    if (!trees_[0]->concrete(s, root0.edges[e].action, &a)) continue;
    uint64_t visits = 0;
    double total = 0.0;
    for (const auto& tree : trees_) {
      for (const UctEdge& edge : tree->nodes[tree->root].edges) {
        if (sameTreeAction(edge.action, a)) {
          visits += edge.visits;
          total += edge.total;
        }
      }
    }
    if (visits == 0) continue;
    const double mean = total / static_cast<double>(visits);
    if (chosen < 0 || visits > best_visits || (visits == best_visits && mean > best_mean)) {
      chosen = static_cast<int>(e);
      best_mean = mean;
      best_visits = visits;
      action = a;
    }
  }
  stats_.simulations = 0;
  for (uint64_t n : done) stats_.simulations += n;
  stats_.seconds = secondsSince(t0);
  stats_.nodes = trees_[0]->nodes.size();
  ++decisions_;
  if (chosen < 0) return SingleRobotPlanner(domain_).decide(s);  // nothing searched applies
  return action;
}

void UctPlanner::observe(const FleetAction& a, const FleetState& after) {
  const uint64_t key = stateKey(domain_, after);
  for (auto& tree : trees_) {
    if (tree->root == kNoNode) continue;
    uint32_t child = kNoNode;
    for (const UctEdge& e : tree->nodes[tree->root].edges) {
      if (!sameTreeAction(e.action, a)) continue;
      for (const auto& o : e.outcomes) {
        if (o.first == key) child = o.second;
      }
    }
    if (child == kNoNode) {
      tree->nodes.clear();
      tree->root = kNoNode;
    } else {
      tree->reroot(child);
    }
  }
}

}  // namespace mrg
