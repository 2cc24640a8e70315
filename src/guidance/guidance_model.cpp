#include "multi_robot_guidance/guidance/guidance_model.h"
#include "multi_robot_guidance/guidance/human_motion.h"
#include "multi_robot_guidance/util/hash.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>

namespace mrg {

// ---- ModelParams ------------------------------------------------------------------------------

ModelParams ModelParams::preset(const std::string& name) {
  ModelParams p;
  if (name == "exp1") return p;
  if (name == "exp2") {
    p.visibility_range = 30.0;
    p.allow_place_at_current = false;
    p.goal_attracts = true;
    return p;
  }
  throw ParameterError("model preset '" + name + "' is unknown (expected exp1 or exp2)");
}

std::vector<ParamField> ModelParams::fields() {
  return {
      ParamField::realField("visibility_cone", "rad",
                            "Case 1: a visible robot attracts when within +- this of curDir (strict <)",
                            &visibility_cone, 0.0, kPi),
      ParamField::realField("robot_follow_probability", "",
                            "Case 1: probability mass on the robot's direction (split when confusing)",
                            &robot_follow_probability, 0.0, 1.0),
      ParamField::realField("gaussian_variance", "rad^2", "Case 2: sigma^2 of the Gaussian edge weights",
                            &gaussian_variance, 1e-12, 1e300),
      ParamField::realField("gaussian_share", "", "Case 2: probability mass given by the Gaussian weights",
                            &gaussian_share, 0.0, 1.0),
      ParamField::realField("visibility_range", "m",
                            "nodes are visible only nearer than this (strict <; inf = unlimited)",
                            &visibility_range, 0.0, 1e300),
      ParamField::flagField("allow_place_at_current", "placeRobot(curNode) is allowed (Exp. 2: false)",
                            &allow_place_at_current),
      ParamField::flagField("goal_attracts",
                            "a visible goal inside the cone acts like a visible robot in Case 1 (Exp. 2)",
                            &goal_attracts),
      ParamField::flagField("unknown_blocks_sight", "unknown map cells block visibility",
                            &unknown_blocks_sight),
  };
}

uint64_t ModelParams::hash() const {
  // Every field through fields(), so a field added there is hashed without touching this.
  ModelParams copy = *this;
  uint64_t h = kFnvRecordSeed;
  auto mix_bytes = [&h](const void* data, size_t size) { h = fnv1a64(data, size, h); };
  for (const ParamField& f : copy.fields()) {
    mix_bytes(f.name.data(), f.name.size());
    switch (f.kind) {
      case ParamField::Kind::Real: {
        double v = *f.real;
        if (v == 0.0) v = 0.0;  // -0 and +0 hash alike
        mix_bytes(&v, sizeof v);
        break;
      }
      case ParamField::Kind::Integer: mix_bytes(f.integer, sizeof *f.integer); break;
      case ParamField::Kind::Flag: {
        const unsigned char b = *f.flag ? 1 : 0;
        mix_bytes(&b, 1);
        break;
      }
    }
  }
  return h;
}

VisibilityOptions ModelParams::visibilityOptions() const {
  VisibilityOptions o;
  o.max_range = visibility_range;
  o.unknown_blocks = unknown_blocks_sight;
  return o;
}

// ---- printing ---------------------------------------------------------------------------------

std::string toString(const State& s) {
  std::ostringstream out;
  out << "<node " << s.cur_node << ", dir " << s.cur_dir << ", visRobot ";
  if (s.vis_robot == kNoVertex) out << "NONE"; else out << s.vis_robot;
  out << ", pointTo ";
  if (s.point_to == kPointNone) out << "NONE";
  else if (s.point_to == kPointUnassigned) out << "UNASSIGNED";
  else out << s.point_to;
  out << ", robotsLeft " << s.robots_left << ">";
  return out.str();
}

std::string toString(const Action& a) {
  switch (a.type) {
    case ActionType::Wait: return "wait";
    case ActionType::PlaceRobot: return "placeRobot(" + std::to_string(a.target) + ")";
    case ActionType::DirectHuman: return "directHuman(" + std::to_string(a.target) + ")";
  }
  return "?";
}

// ---- GuidanceModel ----------------------------------------------------------------------------

GuidanceModel::GuidanceModel(const Graph& graph, const OccupancyGrid& grid, const ModelParams& params,
                             int max_robots)
    : GuidanceModel(graph, VisibilityTable(graph, grid, params.visibilityOptions()), params, max_robots) {}

GuidanceModel::GuidanceModel(const Graph& graph, VisibilityTable visibility, const ModelParams& params,
                             int max_robots)
    : graph_(graph), visibility_(std::move(visibility)), params_(params), max_robots_(max_robots) {
  if (max_robots < 0) throw std::invalid_argument("GuidanceModel: max_robots must be >= 0");
  if (visibility_.size() != graph_.numVertices()) {
    throw std::invalid_argument("GuidanceModel: the visibility table is for another graph (" +
                                std::to_string(visibility_.size()) + " vertices, graph has " +
                                std::to_string(graph_.numVertices()) + ")");
  }
  if (graph_.numVertices() > 65535) {
    throw std::invalid_argument("GuidanceModel: more than 65535 vertices are not supported");
  }
  build();
}

int GuidanceModel::adjSlot(VertexId from, VertexId u) const {
  const auto& adj = graph_.adjacentNodes(from);
  auto it = std::lower_bound(adj.begin(), adj.end(), u);
  return (it != adj.end() && *it == u) ? static_cast<int>(it - adj.begin()) : -1;
}

namespace {
// Index of pointToDir within a node's pairs: 0 NONE, 1 UNASSIGNED, 2 + i the i-th adjacent node.
constexpr int kSlotNone = 0;
constexpr int kSlotUnassigned = 1;
}  // namespace

size_t GuidanceModel::comboIndex(VertexId node, DirectionBin dir, VertexId vis_robot, int point_to) const {
  if (!graph_.contains(node)) throw std::out_of_range("GuidanceModel: node " + std::to_string(node) + " is not in the graph");
  if (dir < 0 || dir >= kNumDirections) throw std::out_of_range("GuidanceModel: direction bin " + std::to_string(dir) + " is outside 0..15");
  int q = 0;
  if (vis_robot != kNoVertex) {
    if (!graph_.contains(vis_robot) || vis_robot == node || (q = visSlot(node, vis_robot)) == 0) {
      throw std::out_of_range("GuidanceModel: visRobotLoc " + std::to_string(vis_robot) +
                              " is not a node visible from node " + std::to_string(node));
    }
  }
  int p = kSlotNone;
  if (point_to == kPointUnassigned) {
    p = kSlotUnassigned;
  } else if (point_to != kPointNone) {
    const int slot = graph_.contains(point_to) ? adjSlot(node, point_to) : -1;
    if (slot < 0) {
      throw std::out_of_range("GuidanceModel: pointToDir " + std::to_string(point_to) +
                              " is not adjacent to node " + std::to_string(node));
    }
    p = 2 + slot;
  }
  const size_t v = static_cast<size_t>(node);
  if (p == kSlotNone && q == 0) return v * kNumDirections + static_cast<size_t>(dir);
  const size_t width_q = visible_others_[v].size() + 1;
  const size_t pairs = (graph_.adjacentNodes(node).size() + 2) * width_q - 1;
  return block_b_begin_[v] + static_cast<size_t>(dir) * pairs + static_cast<size_t>(p) * width_q +
         static_cast<size_t>(q) - 1;
}

size_t GuidanceModel::nextCombo(VertexId node, VertexId vis_robot, VertexId next) const {
  // Alg. 1: the state after the person walked node -> next.
  const DirectionBin dir = discretizeAngle(nodeAngle(graph_, node, next));
  if (vis_robot == kNoVertex) return comboIndex(next, dir, kNoVertex, kPointNone);
  if (vis_robot == next) return comboIndex(next, dir, kNoVertex, kPointUnassigned);
  if (!visibility_.visible(next, vis_robot)) return comboIndex(next, dir, kNoVertex, kPointNone);
  return comboIndex(next, dir, vis_robot, kPointNone);
}

void GuidanceModel::motionProbabilities(VertexId node, DirectionBin dir, int point_to, VertexId vis_robot,
                                        VertexId goal, MotionGeometry& scratch,
                                        std::vector<double>& probs) const {
  motionGeometry(graph_, visibility_, params_.goal_attracts, node, dir, point_to, vis_robot, goal, scratch,
                 &params_.visibility_cone);
  mrg::motionProbabilities(scratch, params_, probs);
}

void GuidanceModel::indexVisibleNodes() {
  const size_t n = graph_.numVertices();
  visible_others_.assign(n, {});
  vis_slot_.assign(n * n, 0);
  for (size_t v = 0; v < n; ++v) {
    for (VertexId u : visibility_.visibleNodes(static_cast<VertexId>(v))) {
      if (u == static_cast<VertexId>(v)) continue;
      visible_others_[v].push_back(u);
      vis_slot_[v * n + static_cast<size_t>(u)] = static_cast<int>(visible_others_[v].size());
    }
  }
}

void GuidanceModel::layOutCombos() {
  const size_t n = graph_.numVertices();
  block_b_begin_.assign(n + 1, 0);
  size_t total = kNumDirections * n;
  for (size_t v = 0; v < n; ++v) {
    block_b_begin_[v] = total;
    total += kNumDirections * ((graph_.adjacentNodes(static_cast<VertexId>(v)).size() + 2) *
                                   (visible_others_[v].size() + 1) - 1);
  }
  block_b_begin_[n] = total;
  num_combos_ = total;
  if (static_cast<double>(num_combos_) * (max_robots_ + 1) > 4.0e9) {
    throw std::invalid_argument("GuidanceModel: the state space is too large for 32-bit indices");
  }
}

void GuidanceModel::build() {
  const size_t n = graph_.numVertices();
  indexVisibleNodes();
  layOutCombos();

  combo_node_.assign(num_combos_, 0);
  combo_flags_.assign(num_combos_, 0);
  wait_begin_.assign(num_combos_ + 1, 0);
  det_begin_.assign(num_combos_ + 1, 0);
  wait_next_.clear();
  det_next_.clear();
  auto dist = std::make_shared<WaitDistribution>();
  dist->expected_reward.assign(num_combos_, 0.0f);

  std::vector<double> probs;
  MotionGeometry geometry;
  // Visits the combos in index order: block A (NONE, NONE per node and direction), then block B.
  auto emit = [&](size_t c, VertexId v, DirectionBin d, int p_slot, int q) {
    const auto& adj = graph_.adjacentNodes(v);
    const VertexId vis_robot = q == 0 ? kNoVertex : visible_others_[static_cast<size_t>(v)][static_cast<size_t>(q - 1)];
    const int point_to = p_slot == kSlotNone ? kPointNone
                         : p_slot == kSlotUnassigned ? kPointUnassigned
                                                     : adj[static_cast<size_t>(p_slot - 2)];
    combo_node_[c] = static_cast<uint16_t>(v);
    wait_begin_[c] = static_cast<uint32_t>(wait_next_.size());
    det_begin_[c] = static_cast<uint32_t>(det_next_.size());
    if (p_slot == kSlotUnassigned) {
      combo_flags_[c] |= kFlagUnassigned;
      for (VertexId a : adj) det_next_.push_back(static_cast<uint32_t>(comboIndex(v, d, vis_robot, a)));
      return;
    }
    motionProbabilities(v, d, point_to, vis_robot, kNoVertex, geometry, probs);
    double expected_reward = 0.0;
    for (size_t i = 0; i < adj.size(); ++i) {
      wait_next_.push_back(static_cast<uint32_t>(nextCombo(v, vis_robot, adj[i])));
      dist->probability.push_back(static_cast<float>(probs[i]));
      expected_reward -= probs[i] * euclidDist(graph_, v, adj[i]);
    }
    dist->expected_reward[c] = static_cast<float>(expected_reward);
    // placeRobot targets in actions() order (visibleNodes by id, the current node included).
    for (VertexId u : visibility_.visibleNodes(v)) {
      if (u == v) {
        if (p_slot == kSlotNone && params_.allow_place_at_current) {
          det_next_.push_back(static_cast<uint32_t>(comboIndex(v, d, vis_robot, kPointUnassigned)));
        }
      } else if (q == 0) {
        det_next_.push_back(static_cast<uint32_t>(comboIndex(v, d, u, point_to)));
      }
    }
  };
  for (size_t v = 0; v < n; ++v) {
    for (int d = 0; d < kNumDirections; ++d) {
      emit(v * kNumDirections + static_cast<size_t>(d), static_cast<VertexId>(v), d, kSlotNone, 0);
    }
  }
  for (size_t v = 0; v < n; ++v) {
    const int width_p = static_cast<int>(graph_.adjacentNodes(static_cast<VertexId>(v)).size()) + 2;
    const int width_q = static_cast<int>(visible_others_[v].size()) + 1;
    size_t c = block_b_begin_[v];
    for (int d = 0; d < kNumDirections; ++d) {
      for (int p = 0; p < width_p; ++p) {
        for (int q = 0; q < width_q; ++q) {
          if (p == 0 && q == 0) continue;
          emit(c++, static_cast<VertexId>(v), d, p, q);
        }
      }
    }
  }
  wait_begin_[num_combos_] = static_cast<uint32_t>(wait_next_.size());
  det_begin_[num_combos_] = static_cast<uint32_t>(det_next_.size());
  wait_next_.shrink_to_fit();
  det_next_.shrink_to_fit();
  dist->probability.shrink_to_fit();
  wait_distribution_ = dist;
  buildComponents();
}

size_t ComponentOrder::cyclicCombos() const {
  size_t n = 0;
  for (size_t k = 0; k + 1 < begin.size(); ++k) {
    if (cyclic[k]) n += begin[k + 1] - begin[k];
  }
  return n;
}

void GuidanceModel::buildComponents() {
  // Within a level a combo leads by wait (UNASSIGNED: by directHuman) to other combos of the
  // same level. Iterative Tarjan: it emits a component only after all components reachable
  // from it, which is the order the solver needs.
  // Kept by hand rather than boost::strong_components: Boost needs the transitions copied into a
  // graph of its own (compressed_sparse_row_graph) plus root and discover-time maps to recover
  // the order inside a component. Measured (same components, same order; GuidanceModel build
  // with 5 robots, thread CPU, median of 5 x 3 alternated runs): map1 12.3 ms by hand, 14.4 ms
  // with Boost; map3 30.5 ms by hand, 33.2 ms with Boost.
  const size_t n = num_combos_;
  auto successors = [this](size_t c) -> std::pair<const uint32_t*, const uint32_t*> {
    if (combo_flags_[c] & kFlagUnassigned) return {det_next_.data() + det_begin_[c], det_next_.data() + det_begin_[c + 1]};
    return {wait_next_.data() + wait_begin_[c], wait_next_.data() + wait_begin_[c + 1]};
  };
  constexpr uint32_t kUnvisited = UINT32_MAX;
  std::vector<uint32_t> index(n, kUnvisited), low(n, 0);
  std::vector<uint8_t> on_stack(n, 0);
  std::vector<uint32_t> stack;
  std::vector<std::pair<uint32_t, uint32_t>> calls;  // (combo, next successor position)
  ComponentOrder& full = full_components_;
  full = ComponentOrder{};
  full.combos.reserve(n);
  uint32_t counter = 0;
  for (size_t root = 0; root < n; ++root) {
    if (index[root] != kUnvisited) continue;
    index[root] = low[root] = counter++;
    stack.push_back(static_cast<uint32_t>(root));
    on_stack[root] = 1;
    calls.push_back({static_cast<uint32_t>(root), 0});
    while (!calls.empty()) {
      const uint32_t v = calls.back().first;
      const auto range = successors(v);
      const uint32_t pos = calls.back().second;
      if (range.first + pos < range.second) {
        calls.back().second = pos + 1;
        const uint32_t w = range.first[pos];
        if (index[w] == kUnvisited) {
          index[w] = low[w] = counter++;
          stack.push_back(w);
          on_stack[w] = 1;
          calls.push_back({w, 0});
        } else if (on_stack[w]) {
          low[v] = std::min(low[v], index[w]);
        }
        continue;
      }
      calls.pop_back();
      if (!calls.empty()) low[calls.back().first] = std::min(low[calls.back().first], low[v]);
      if (low[v] != index[v]) continue;
      full.begin.push_back(static_cast<uint32_t>(full.combos.size()));
      uint32_t w;
      do {
        w = stack.back();
        stack.pop_back();
        on_stack[w] = 0;
        full.combos.push_back(w);
      } while (w != v);
      bool cyclic = full.combos.size() - full.begin.back() > 1;
      if (!cyclic) {
        const auto r = successors(v);
        cyclic = std::find(r.first, r.second, v) != r.second;
      }
      full.cyclic.push_back(cyclic ? 1 : 0);
    }
  }
  full.begin.push_back(static_cast<uint32_t>(full.combos.size()));
  buildTopComponents();
}

void GuidanceModel::buildTopComponents() {
  // The top level: the components of the (NONE, NONE) combos, which lead only to each other.
  const ComponentOrder& full = full_components_;
  ComponentOrder& top = top_components_;
  top = ComponentOrder{};
  const size_t top_size = numTopCombos();
  for (size_t k = 0; k + 1 < full.begin.size(); ++k) {
    if (full.combos[full.begin[k]] >= top_size) continue;
    top.begin.push_back(static_cast<uint32_t>(top.combos.size()));
    for (uint32_t i = full.begin[k]; i < full.begin[k + 1]; ++i) {
      if (full.combos[i] >= top_size) throw std::logic_error("GuidanceModel: a (NONE, NONE) component left the top level");
      top.combos.push_back(full.combos[i]);
    }
    top.cyclic.push_back(full.cyclic[k]);
  }
  top.begin.push_back(static_cast<uint32_t>(top.combos.size()));
}

std::shared_ptr<const WaitDistribution> GuidanceModel::waitDistributionFor(VertexId goal) const {
  if (!params_.goal_attracts || !graph_.contains(goal)) return wait_distribution_;
  auto dist = std::make_shared<WaitDistribution>(*wait_distribution_);
  std::vector<double> probs;
  MotionGeometry geometry;
  for (VertexId v : visibility_.visibleNodes(goal)) {
    if (v == goal) continue;
    const auto& adj = graph_.adjacentNodes(v);
    auto redo = [&](size_t c) {
      if (combo_flags_[c] & kFlagUnassigned) return;
      const State s = comboState(c);
      motionProbabilities(v, s.cur_dir, s.point_to, s.vis_robot, goal, geometry, probs);
      double expected_reward = 0.0;
      for (size_t i = 0; i < adj.size(); ++i) {
        dist->probability[wait_begin_[c] + i] = static_cast<float>(probs[i]);
        expected_reward -= probs[i] * euclidDist(graph_, v, adj[i]);
      }
      dist->expected_reward[c] = static_cast<float>(expected_reward);
    };
    const size_t vv = static_cast<size_t>(v);
    for (size_t c = vv * kNumDirections; c < (vv + 1) * kNumDirections; ++c) redo(c);
    for (size_t c = block_b_begin_[vv]; c < block_b_begin_[vv + 1]; ++c) redo(c);
  }
  return dist;
}

size_t GuidanceModel::memoryBytes() const {
  auto components = [](const ComponentOrder& o) {
    return (o.combos.size() + o.begin.size()) * sizeof(uint32_t) + o.cyclic.size();
  };
  return components(full_components_) + components(top_components_) +
         vis_slot_.size() * sizeof(int) + combo_node_.size() * sizeof(uint16_t) + combo_flags_.size() +
         (wait_begin_.size() + wait_next_.size() + det_begin_.size() + det_next_.size()) * sizeof(uint32_t) +
         (wait_distribution_->probability.size() + wait_distribution_->expected_reward.size()) * sizeof(float);
}

size_t GuidanceModel::numStates() const {
  return static_cast<size_t>(max_robots_) * num_combos_ + numTopCombos();
}

bool GuidanceModel::isValid(const State& s) const {
  if (s.robots_left < 0 || s.robots_left > max_robots_) return false;
  if (s.robots_left == max_robots_ && (s.vis_robot != kNoVertex || s.point_to != kPointNone)) return false;
  try {
    comboIndex(s.cur_node, s.cur_dir, s.vis_robot, s.point_to);
  } catch (const std::out_of_range&) {
    return false;
  }
  return true;
}

size_t GuidanceModel::stateIndex(const State& s) const {
  if (s.robots_left < 0 || s.robots_left > max_robots_) {
    throw std::out_of_range("GuidanceModel: robotsLeft " + std::to_string(s.robots_left) + " is outside 0.." +
                            std::to_string(max_robots_) + " in " + toString(s));
  }
  if (s.robots_left == max_robots_ && (s.vis_robot != kNoVertex || s.point_to != kPointNone)) {
    throw std::out_of_range("GuidanceModel: with all robots left no robot can be placed: " + toString(s));
  }
  return levelOffset(s.robots_left) + comboIndex(s.cur_node, s.cur_dir, s.vis_robot, s.point_to);
}

State GuidanceModel::state(size_t index) const {
  if (index >= numStates()) throw std::out_of_range("GuidanceModel: state index " + std::to_string(index) + " is out of range");
  const int robots_left = num_combos_ == 0 ? 0 : static_cast<int>(std::min<size_t>(index / num_combos_, static_cast<size_t>(max_robots_)));
  State s = comboState(index - levelOffset(robots_left));
  s.robots_left = robots_left;
  return s;
}

State GuidanceModel::comboState(size_t c) const {
  State s;
  const size_t top = numTopCombos();
  if (c < top) {
    s.cur_node = static_cast<VertexId>(c / kNumDirections);
    s.cur_dir = static_cast<DirectionBin>(c % kNumDirections);
    return s;
  }
  const size_t v = static_cast<size_t>(combo_node_[c]);
  s.cur_node = static_cast<VertexId>(v);
  const auto& adj = graph_.adjacentNodes(s.cur_node);
  const size_t width_q = visible_others_[v].size() + 1;
  const size_t pairs = (adj.size() + 2) * width_q - 1;
  const size_t local = c - block_b_begin_[v];
  s.cur_dir = static_cast<DirectionBin>(local / pairs);
  const size_t pair = local % pairs + 1;
  const size_t p = pair / width_q, q = pair % width_q;
  s.vis_robot = q == 0 ? kNoVertex : visible_others_[v][q - 1];
  s.point_to = p == kSlotNone ? kPointNone : p == kSlotUnassigned ? kPointUnassigned : adj[p - 2];
  return s;
}

State GuidanceModel::startState(VertexId start, DirectionBin dir, int robots) const {
  if (!graph_.contains(start)) throw std::out_of_range("GuidanceModel: start node " + std::to_string(start) + " is not in the graph");
  if (dir < 0 || dir >= kNumDirections) throw std::out_of_range("GuidanceModel: start direction " + std::to_string(dir) + " is outside 0..15");
  if (robots < 0 || robots > max_robots_) {
    throw std::out_of_range("GuidanceModel: " + std::to_string(robots) + " robots is outside 0.." + std::to_string(max_robots_));
  }
  State s;
  s.cur_node = start;
  s.cur_dir = dir;
  s.robots_left = robots;
  return s;
}

std::vector<Action> GuidanceModel::actions(const State& s, VertexId goal) const {
  if (!isValid(s)) throw std::out_of_range("GuidanceModel::actions: invalid state " + toString(s));
  std::vector<Action> result;
  if (s.cur_node == goal) return result;
  if (s.point_to == kPointUnassigned) {
    for (VertexId a : graph_.adjacentNodes(s.cur_node)) result.push_back(Action{ActionType::DirectHuman, a});
    return result;
  }
  result.push_back(Action{ActionType::Wait, kNoVertex});
  if (s.robots_left == 0) return result;
  for (VertexId u : visibility_.visibleNodes(s.cur_node)) {
    const bool allowed = u == s.cur_node ? (s.point_to == kPointNone && params_.allow_place_at_current)
                                         : s.vis_robot == kNoVertex;
    if (allowed) result.push_back(Action{ActionType::PlaceRobot, u});
  }
  return result;
}

State GuidanceModel::applyDeterministic(const State& s, const Action& a) const {
  if (!isValid(s)) throw std::invalid_argument("GuidanceModel::applyDeterministic: invalid state " + toString(s));
  State next = s;
  switch (a.type) {
    case ActionType::Wait:
      throw std::invalid_argument("GuidanceModel::applyDeterministic: wait is not deterministic");
    case ActionType::DirectHuman:
      if (s.point_to != kPointUnassigned) {
        throw std::invalid_argument("GuidanceModel: directHuman needs pointToDir = UNASSIGNED in " + toString(s));
      }
      if (!graph_.contains(a.target) || adjSlot(s.cur_node, a.target) < 0) {
        throw std::invalid_argument("GuidanceModel: directHuman(" + std::to_string(a.target) +
                                    ") is not towards an adjacent node in " + toString(s));
      }
      next.point_to = a.target;
      return next;
    case ActionType::PlaceRobot:
      if (s.robots_left <= 0) throw std::invalid_argument("GuidanceModel: placeRobot with no robots left in " + toString(s));
      if (s.point_to == kPointUnassigned) {
        throw std::invalid_argument("GuidanceModel: placeRobot while a robot awaits its direction in " + toString(s));
      }
      if (!graph_.contains(a.target) || !visibility_.visible(s.cur_node, a.target)) {
        throw std::invalid_argument("GuidanceModel: placeRobot(" + std::to_string(a.target) +
                                    ") is not at a node visible from " + toString(s));
      }
      if (a.target == s.cur_node) {
        if (s.point_to != kPointNone || !params_.allow_place_at_current) {
          throw std::invalid_argument("GuidanceModel: placeRobot at the current node is not allowed in " + toString(s));
        }
        next.point_to = kPointUnassigned;
      } else {
        if (s.vis_robot != kNoVertex) {
          throw std::invalid_argument("GuidanceModel: placeRobot while a robot is visible in " + toString(s));
        }
        next.vis_robot = a.target;
      }
      next.robots_left = s.robots_left - 1;
      return next;
  }
  throw std::invalid_argument("GuidanceModel::applyDeterministic: unknown action");
}

State GuidanceModel::moveTo(const State& s, VertexId next) const {
  if (!graph_.contains(s.cur_node)) throw std::invalid_argument("GuidanceModel::moveTo: invalid state " + toString(s));
  if (!graph_.contains(next) || next == s.cur_node) {
    throw std::invalid_argument("GuidanceModel::moveTo: " + std::to_string(next) +
                                " is not another node of the graph (from " + toString(s) + ")");
  }
  State out;
  out.cur_node = next;
  out.cur_dir = discretizeAngle(nodeAngle(graph_, s.cur_node, next));
  out.robots_left = s.robots_left;
  if (s.vis_robot == kNoVertex) {
    // Lines 3-5: no robot was visible, so none can be there now.
  } else if (s.vis_robot == next) {
    out.point_to = kPointUnassigned;  // lines 7-9: the person reached the robot
  } else if (visibility_.visible(next, s.vis_robot)) {
    out.vis_robot = s.vis_robot;  // lines 13-15: still visible, keep tracking it
  }  // lines 10-12: lost sight of it
  return out;
}

std::vector<MotionOutcome> GuidanceModel::humanMotion(const State& s, VertexId goal) const {
  try {
    comboIndex(s.cur_node, s.cur_dir, s.vis_robot, s.point_to);
  } catch (const std::out_of_range& e) {
    throw std::invalid_argument("GuidanceModel::humanMotion: invalid state " + toString(s) + ": " + e.what());
  }
  std::vector<double> probs;
  MotionGeometry geometry;
  motionProbabilities(s.cur_node, s.cur_dir, s.point_to, s.vis_robot, goal, geometry, probs);
  const auto& adj = graph_.adjacentNodes(s.cur_node);
  std::vector<MotionOutcome> out(adj.size());
  for (size_t i = 0; i < adj.size(); ++i) out[i] = MotionOutcome{adj[i], probs[i]};
  return out;
}

}  // namespace mrg
