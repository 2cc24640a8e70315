#include "multi_robot_guidance/fleet/fleet_domain.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "multi_robot_guidance/experiment/experiment.h"
#include "multi_robot_guidance/graph/direction.h"

namespace mrg {

// ---- FleetParams ------------------------------------------------------------------------------

FleetParams FleetParams::preset(const std::string& name) {
  if (name == "aamas2015") return FleetParams{};
  throw ParameterError("fleet preset '" + name + "' is unknown (expected aamas2015)");
}

std::vector<ParamField> FleetParams::fields() {
  return {
      ParamField::realField("person_speed", "m/s", "walking speed of the person (on their own or directed)",
                            &person_speed, 1e-6, 1e6),
      ParamField::realField("robot_speed", "m/s", "driving speed of every robot (a led person walks at the slower one)",
                            &robot_speed, 1e-6, 1e6),
      ParamField::realField("directed_variance", "rad^2",
                            "directed: sigma^2 of the Gaussian over the angle between an edge and the arrow",
                            &directed_variance, 1e-12, 1e300),
      ParamField::realField("heading_variance", "rad^2",
                            "on their own: sigma^2 of the Gaussian around the person's heading",
                            &heading_variance, 1e-12, 1e300),
      ParamField::realField("model_share", "",
                            "mass of the Gaussian in the human model; the rest is uniform over the edges",
                            &model_share, 0.0, 1.0),
      ParamField::realField("task_time", "s", "work time of a background task at its location", &task_time, 0.0, 1e6),
      ParamField::realField("task_hops_mean", "",
                            "Poisson mean of the hops from the home base to a new task", &task_hops_mean, 0.0, 100.0),
      ParamField::realField("task_utility", "1/s", "utility per second of every task (what a delay of it loses)",
                            &task_utility, 0.0, 1e6),
      ParamField::realField("utility_weight", "",
                            "weight of the tasks' lost utility in the reward (0: planners ignore the tasks)",
                            &utility_weight, 0.0, 1e6),
      ParamField::realField("time_cap", "s", "an episode ends at this time (the crossing step counted)",
                            &time_cap, 0.0, 1e9),
  };
}

std::string toString(const FleetAction& a) {
  switch (a.type) {
    case FleetActionType::Wait: return "WAIT";
    case FleetActionType::AssignRobot:
      return "ASSIGN_ROBOT(" + std::to_string(a.robot) + ", " + std::to_string(a.node) + ")";
    case FleetActionType::DirectPerson:
      return "DIRECT_PERSON(" + std::to_string(a.robot) + ", " + std::to_string(a.node) + ")";
    case FleetActionType::LeadPerson:
      return "LEAD_PERSON(" + std::to_string(a.robot) + ", " + std::to_string(a.node) + ")";
    case FleetActionType::ReleaseRobot: return "RELEASE_ROBOT(" + std::to_string(a.robot) + ")";
  }
  return "?";
}

// ---- FleetDomain ------------------------------------------------------------------------------

namespace {

// The Gaussian-plus-uniform mixture over the edges of `node`: weights exp(-d^2 / (2 var)) of the
// angle d between each edge and `angle`.
void mixture(const Graph& g, VertexId node, double angle, double variance, double share, double* out) {
  const auto& adj = g.adjacentNodes(node);
  const size_t k = adj.size();
  double sum = 0.0;
  for (size_t i = 0; i < k; ++i) {
    const double d = absAngleDiff(nodeAngle(g, node, adj[i]), angle);
    out[i] = std::exp(-d * d / (2.0 * variance));
    sum += out[i];
  }
  for (size_t i = 0; i < k; ++i) out[i] = share * out[i] / sum + (1.0 - share) / static_cast<double>(k);
}

int slotOf(const std::vector<VertexId>& adj, VertexId v) {
  const auto it = std::lower_bound(adj.begin(), adj.end(), v);
  return (it != adj.end() && *it == v) ? static_cast<int>(it - adj.begin()) : -1;
}

// A uniform number in [0, 1) from (seed, counter) alone: the task draws (cheap, no generator
// state to build).
double counterUniform(uint64_t seed, uint64_t counter) {
  return static_cast<double>(splitmix64(seed + counter * 0x9e3779b97f4a7c15ULL) >> 11) * 0x1.0p-53;
}

}  // namespace

FleetDomain::FleetDomain(const Graph& graph, VisibilityTable visibility, const FleetParams& params,
                         std::vector<VertexId> home_bases)
    : graph_(graph), visibility_(std::move(visibility)), params_(params), home_bases_(std::move(home_bases)),
      n_(graph.numVertices()) {
  if (visibility_.size() != n_) throw std::invalid_argument("FleetDomain: the visibility table is for another graph");
  if (home_bases_.empty()) throw std::invalid_argument("FleetDomain: the fleet has no robots (no home bases)");
  for (VertexId h : home_bases_) {
    if (!graph_.contains(h)) {
      throw std::invalid_argument("FleetDomain: home base " + std::to_string(h) + " is not a vertex of the graph (" +
                                  std::to_string(n_) + " vertices)");
    }
  }
  for (size_t v = 0; v < n_; ++v) {
    if (graph_.adjacentNodes(static_cast<VertexId>(v)).empty()) {
      throw std::invalid_argument("FleetDomain: vertex " + std::to_string(v) + " has no edges");
    }
  }
  dist_.assign(n_ * n_, kInfinity);
  next_hop_.assign(n_ * n_, kNoVertex);
  edge_length_.assign(n_ * n_, 0.0);
  for (size_t u = 0; u < n_; ++u) {
    const std::vector<double> d = shortestPathDistances(graph_, static_cast<VertexId>(u));
    std::copy(d.begin(), d.end(), dist_.begin() + static_cast<std::ptrdiff_t>(u * n_));
    for (VertexId w : graph_.adjacentNodes(static_cast<VertexId>(u))) {
      edge_length_[index(static_cast<VertexId>(u), w)] = euclidDist(graph_, static_cast<VertexId>(u), w);
    }
  }
  for (size_t u = 0; u < n_; ++u) {
    for (size_t v = 0; v < n_; ++v) {
      if (u == v) { next_hop_[index(static_cast<VertexId>(u), static_cast<VertexId>(v))] = static_cast<VertexId>(v); continue; }
      double best = kInfinity;
      VertexId hop = kNoVertex;
      for (VertexId w : graph_.adjacentNodes(static_cast<VertexId>(u))) {  // by id: ties to the lower
        const double via = edge_length_[index(static_cast<VertexId>(u), w)] + dist_[index(w, static_cast<VertexId>(v))];
        if (via < best - 1e-9) { best = via; hop = w; }
      }
      next_hop_[index(static_cast<VertexId>(u), static_cast<VertexId>(v))] = hop;
    }
  }
  table_begin_.assign(n_ + 1, 0);
  for (size_t v = 0; v < n_; ++v) {
    const size_t k = graph_.adjacentNodes(static_cast<VertexId>(v)).size();
    table_begin_[v + 1] = table_begin_[v] + (2 * k + 1) * k;
  }
  probs_.assign(table_begin_[n_], 0.0);
  for (size_t v = 0; v < n_; ++v) {
    const VertexId node = static_cast<VertexId>(v);
    const auto& adj = graph_.adjacentNodes(node);
    const size_t k = adj.size();
    double* block = probs_.data() + table_begin_[v];
    for (size_t i = 0; i < k; ++i) {
      mixture(graph_, node, nodeAngle(graph_, adj[i], node), params_.heading_variance, params_.model_share, block + i * k);
      mixture(graph_, node, nodeAngle(graph_, node, adj[i]), params_.directed_variance, params_.model_share,
              block + (k + i) * k);
    }
    for (size_t j = 0; j < k; ++j) block[2 * k * k + j] = 1.0 / static_cast<double>(k);
  }
  cumulative_ = probs_;
  for (size_t v = 0; v < n_; ++v) {
    const size_t k = graph_.adjacentNodes(static_cast<VertexId>(v)).size();
    for (size_t row = 0; row < 2 * k + 1; ++row) {
      double* c = cumulative_.data() + table_begin_[v] + row * k;
      for (size_t j = 1; j < k; ++j) c[j] += c[j - 1];
      c[k - 1] = 1.0;  // the last edge takes the rounding rest
    }
  }
  hop_rings_.resize(home_bases_.size());
  for (size_t r = 0; r < home_bases_.size(); ++r) {
    std::vector<int> hops(n_, -1);
    std::vector<VertexId> frontier = {home_bases_[r]};
    hops[static_cast<size_t>(home_bases_[r])] = 0;
    while (!frontier.empty()) {
      std::sort(frontier.begin(), frontier.end());
      hop_rings_[r].push_back(frontier);
      std::vector<VertexId> next;
      for (VertexId u : frontier) {
        for (VertexId w : graph_.adjacentNodes(u)) {
          if (hops[static_cast<size_t>(w)] < 0) {
            hops[static_cast<size_t>(w)] = hops[static_cast<size_t>(u)] + 1;
            next.push_back(w);
          }
        }
      }
      frontier.swap(next);
    }
  }
}

std::vector<VertexId> FleetDomain::shortestPath(VertexId u, VertexId v) const {
  if (pathDistance(u, v) == kInfinity) return {};
  // The walk of mrg::shortestPath back from v over the same sums: the predecessor is the
  // lowest-id neighbour w not yet on the path with d(u, w) + |w cur| == d(u, cur).
  std::vector<VertexId> path{v};
  std::vector<char> on_path(n_, 0);
  on_path[static_cast<size_t>(v)] = 1;
  for (VertexId cur = v; cur != u;) {
    const auto& adj = graph_.adjacentNodes(cur);
    const auto pred = std::find_if(adj.begin(), adj.end(), [&](VertexId w) {
      return !on_path[static_cast<size_t>(w)] && pathDistance(u, w) + edge_length_[index(w, cur)] == pathDistance(u, cur);
    });
    if (pred == adj.end()) return mrg::shortestPath(graph_, u, v);  // its error for degenerate lengths
    cur = *pred;
    on_path[static_cast<size_t>(cur)] = 1;
    path.push_back(cur);
  }
  std::reverse(path.begin(), path.end());
  return path;
}

double FleetDomain::robotDistance(const RobotState& r, VertexId v) const {
  if (r.atNode()) return dist_[index(r.from, v)];
  const double len = edge_length_[index(r.from, r.to)];
  return std::min(r.progress + dist_[index(r.from, v)], len - r.progress + dist_[index(r.to, v)]);
}

double FleetDomain::detourLoss(const RobotState& r, VertexId v) const {
  return r.task_utility * (robotDistance(r, v) + pathDistance(v, r.task_node) - robotDistance(r, r.task_node)) /
         params_.robot_speed;
}

void FleetDomain::assignTask(RobotState& r, int robot_index, int k, uint64_t task_seed) const {
  const auto& rings = hop_rings_.at(static_cast<size_t>(robot_index));
  const double mean = params_.task_hops_mean;
  const uint64_t seed = splitmix64(splitmix64(task_seed) ^ (static_cast<uint64_t>(robot_index) << 32 | static_cast<uint32_t>(k)));
  uint64_t counter = 0;
  size_t hops = 0;
  for (;; ++counter) {  // Poisson(mean) by inversion, drawn again while no vertex lies that far
    const double u = counterUniform(seed, counter);
    double term = std::exp(-mean), cumulative = term;
    hops = 0;
    while (u > cumulative && hops < rings.size()) {
      ++hops;
      term *= mean / static_cast<double>(hops);
      cumulative += term;
    }
    if (hops < rings.size()) break;
  }
  const auto& ring = rings[hops];
  const size_t pick = std::min(ring.size() - 1, static_cast<size_t>(counterUniform(seed, ++counter) *
                                                                     static_cast<double>(ring.size())));
  r.task_node = ring[pick];
  r.task_total = r.task_time_left = params_.task_time;
  r.task_utility = params_.task_utility;
  r.task_count = k + 1;
}

FleetState FleetDomain::startState(VertexId start, VertexId prev, VertexId goal, int assigned,
                                   uint64_t task_seed) const {
  if (!graph_.contains(start) || !graph_.contains(goal) || !graph_.contains(prev)) {
    throw std::invalid_argument("FleetDomain::startState: start, previous node or goal is not a vertex");
  }
  if (prev != start && !graph_.hasEdge(prev, start)) {
    throw std::invalid_argument("FleetDomain::startState: previous node " + std::to_string(prev) +
                                " is not adjacent to the start " + std::to_string(start));
  }
  if (assigned < -1 || assigned >= numRobots()) throw std::invalid_argument("FleetDomain::startState: no robot " + std::to_string(assigned));
  FleetState s;
  s.goal = goal;
  s.task_seed = task_seed;
  PersonState p;
  p.node = start;
  p.prev_node = prev;
  s.people.push_back(p);
  s.robots.resize(home_bases_.size());
  for (size_t i = 0; i < s.robots.size(); ++i) {
    RobotState& r = s.robots[i];
    r.from = r.to = r.home = home_bases_[i];
    assignTask(r, static_cast<int>(i), 0, task_seed);
  }
  if (assigned >= 0) s.robots[static_cast<size_t>(assigned)].help_node = start;
  return s;
}

bool FleetDomain::isTerminal(const FleetState& s) const {
  return s.person().node == s.goal || s.time >= params_.time_cap;
}

bool FleetDomain::isApplicable(const FleetState& s, const FleetAction& a, std::string* why) const {
  const auto fail = [why](const std::string& text) {
    if (why) *why = text;
    return false;
  };
  if (a.type == FleetActionType::Wait) return true;
  if (a.robot < 0 || a.robot >= static_cast<int>(s.robots.size())) return fail("there is no robot " + std::to_string(a.robot));
  const RobotState& r = s.robots[static_cast<size_t>(a.robot)];
  const PersonState& p = s.person();
  switch (a.type) {
    case FleetActionType::AssignRobot:
      if (!graph_.contains(a.node)) return fail("node " + std::to_string(a.node) + " is not a vertex");
      if (!visibility_.visible(p.node, a.node)) {
        return fail("node " + std::to_string(a.node) + " is not visible from the person's node " + std::to_string(p.node));
      }
      return true;
    case FleetActionType::DirectPerson:
    case FleetActionType::LeadPerson:
      if (!atPersonNode(r, p)) return fail("robot " + std::to_string(a.robot) + " is not at the person's node " + std::to_string(p.node));
      if (!graph_.contains(a.node) || !graph_.hasEdge(p.node, a.node)) {
        return fail("node " + std::to_string(a.node) + " is not adjacent to the person's node " + std::to_string(p.node));
      }
      if (p.assistance != Assistance::None) return fail("the person is already directed or led");
      return true;
    case FleetActionType::ReleaseRobot:
      if (r.help_node == kNoVertex) return fail("robot " + std::to_string(a.robot) + " is not helping");
      return true;
    case FleetActionType::Wait: break;
  }
  return true;
}

void FleetDomain::applyInstant(FleetState& s, const FleetAction& a) const {
  std::string why;
  if (a.type == FleetActionType::Wait) throw std::invalid_argument("FleetDomain::applyInstant: WAIT takes time (use wait)");
  if (!isApplicable(s, a, &why)) throw std::invalid_argument("FleetDomain: " + toString(a) + " does not apply: " + why);
  RobotState& r = s.robots[static_cast<size_t>(a.robot)];
  PersonState& p = s.person();
  switch (a.type) {
    case FleetActionType::AssignRobot: r.help_node = a.node; break;
    case FleetActionType::DirectPerson:
    case FleetActionType::LeadPerson:
      p.assistance = a.type == FleetActionType::LeadPerson ? Assistance::Led : Assistance::Directed;
      p.assisting_robot = a.robot;
      p.toward = a.node;
      r.help_node = p.node;
      break;
    case FleetActionType::ReleaseRobot:
      s.released_from.push_back(r.help_node);
      r.help_node = kNoVertex;
      if (p.assistance == Assistance::Led && p.assisting_robot == a.robot) {  // the arrow stays; a leader does not
        p.assistance = Assistance::None;
        p.assisting_robot = -1;
        p.toward = kNoVertex;
      }
      break;
    case FleetActionType::Wait: break;
  }
  s.last_action = a;
}

size_t FleetDomain::tableOffset(const PersonState& p) const {
  const auto& adj = graph_.adjacentNodes(p.node);
  const size_t k = adj.size();
  const size_t begin = table_begin_[static_cast<size_t>(p.node)];
  if (p.assistance == Assistance::Directed) {
    const int slot = slotOf(adj, p.toward);
    if (slot >= 0) return begin + (k + static_cast<size_t>(slot)) * k;
  }
  const int slot = p.prev_node == p.node ? -1 : slotOf(adj, p.prev_node);
  return slot >= 0 ? begin + static_cast<size_t>(slot) * k : begin + 2 * k * k;
}

std::vector<MotionOutcome> FleetDomain::humanMotion(const PersonState& p) const {
  const auto& adj = graph_.adjacentNodes(p.node);
  std::vector<MotionOutcome> out;
  if (p.assistance == Assistance::Led) {
    for (VertexId w : adj) out.push_back({w, w == p.toward ? 1.0 : 0.0});
    return out;
  }
  const double* probs = probs_.data() + tableOffset(p);
  for (size_t i = 0; i < adj.size(); ++i) out.push_back({adj[i], probs[i]});
  return out;
}

VertexId FleetDomain::sampleNext(const PersonState& p, double uniform) const {
  if (p.assistance == Assistance::Led) return p.toward;
  const auto& adj = graph_.adjacentNodes(p.node);
  const double* c = cumulative_.data() + tableOffset(p);
  size_t i = 0;
  while (uniform >= c[i] && i + 1 < adj.size()) ++i;
  return adj[i];
}

void FleetDomain::advanceRobot(RobotState& r, int robot_index, double dt, uint64_t task_seed) const {
  const double v = params_.robot_speed;
  double t = dt;
  while (t > 0.0) {
    const VertexId dest = destination(r);
    if (r.atNode() && r.from == dest) {
      if (r.help_node != kNoVertex) return;  // waits where it was sent
      if (r.task_time_left > t) {
        r.task_time_left -= t;
        return;
      }
      t -= r.task_time_left;
      assignTask(r, robot_index, r.task_count, task_seed);
      continue;
    }
    if (r.atNode()) {
      r.to = next_hop_[index(r.from, dest)];
      r.progress = 0.0;
    } else {
      const double len = edge_length_[index(r.from, r.to)];
      if (r.progress + dist_[index(r.from, dest)] < len - r.progress + dist_[index(r.to, dest)]) {
        std::swap(r.from, r.to);  // turns back on its edge
        r.progress = len - r.progress;
      }
    }
    const double remaining = edge_length_[index(r.from, r.to)] - r.progress;
    if (remaining > t * v) {
      r.progress += t * v;
      return;
    }
    t -= remaining / v;
    r.from = r.to;
    r.progress = 0.0;
  }
}

FleetStep FleetDomain::personMove(const PersonState& p, std::mt19937_64& rng) const {
  FleetStep step;
  const bool led = p.assistance == Assistance::Led;
  step.moved_to = led ? p.toward : sampleNext(p, uniformUnit(rng));
  step.distance = edge_length_[index(p.node, step.moved_to)];
  step.duration = step.distance / (led ? std::min(params_.person_speed, params_.robot_speed) : params_.person_speed);
  return step;
}

double FleetDomain::stepRobot(RobotState& r, int robot_index, const FleetStep& step, bool led, uint64_t task_seed) const {
  const bool helping = r.help_node != kNoVertex;
  const double before = helping ? robotDistance(r, r.task_node) : 0.0;
  if (led) {
    r.from = r.to = r.help_node = step.moved_to;  // walks with the person
    r.progress = 0.0;
  } else {
    advanceRobot(r, robot_index, step.duration, task_seed);
  }
  if (!helping) return 0.0;
  return r.task_utility * (step.duration + (robotDistance(r, r.task_node) - before) / params_.robot_speed);
}

void FleetDomain::finishPersonMove(PersonState& p, VertexId moved_to) {
  p.prev_node = p.node;
  p.node = moved_to;
  p.assistance = Assistance::None;
  p.assisting_robot = -1;
  p.toward = kNoVertex;
}

FleetStep FleetDomain::wait(FleetState& s, std::mt19937_64& rng) const {
  PersonState& p = s.person();
  FleetStep step = personMove(p, rng);
  const int leader = p.assistance == Assistance::Led ? p.assisting_robot : -1;
  for (size_t i = 0; i < s.robots.size(); ++i) {
    step.utility_loss += stepRobot(s.robots[i], static_cast<int>(i), step, static_cast<int>(i) == leader, s.task_seed);
  }
  finishPersonMove(p, step.moved_to);
  s.time += step.duration;
  s.last_action = FleetAction{};
  s.released_from.clear();
  step.reward = -(step.duration + params_.utility_weight * step.utility_loss);
  return step;
}

FleetStep FleetDomain::apply(FleetState& s, const FleetAction& a, std::mt19937_64& rng) const {
  if (a.type == FleetActionType::Wait) return wait(s, rng);
  applyInstant(s, a);
  return FleetStep{};
}

std::vector<VertexId> spreadHomeBases(const Graph& graph, int count) {
  const size_t n = graph.numVertices();
  if (count < 1 || static_cast<size_t>(count) > n) {
    throw std::invalid_argument("spreadHomeBases: " + std::to_string(count) + " home bases asked of a graph with " +
                                std::to_string(n) + " vertices");
  }
  std::vector<VertexId> bases = {0};
  std::vector<double> nearest = shortestPathDistances(graph, 0);
  while (static_cast<int>(bases.size()) < count) {
    VertexId far = kNoVertex;
    for (size_t v = 0; v < n; ++v) {  // the farthest from every base so far (unreachable first), lowest id on ties
      if (far == kNoVertex || nearest[v] > nearest[static_cast<size_t>(far)]) far = static_cast<VertexId>(v);
    }
    bases.push_back(far);
    const std::vector<double> d = shortestPathDistances(graph, far);
    for (size_t v = 0; v < n; ++v) nearest[v] = std::min(nearest[v], d[v]);
  }
  return bases;
}

Point2 robotPosition(const Graph& g, const RobotState& r) {
  const Point2 a = g.position(r.from);
  if (r.atNode()) return a;
  const Point2 b = g.position(r.to);
  const double len = std::hypot(b.x - a.x, b.y - a.y);
  const double f = len > 0.0 ? std::min(1.0, r.progress / len) : 0.0;
  return Point2{a.x + f * (b.x - a.x), a.y + f * (b.y - a.y)};
}

}  // namespace mrg
