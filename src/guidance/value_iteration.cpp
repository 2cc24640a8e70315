#include "multi_robot_guidance/guidance/value_iteration.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include "multi_robot_guidance/util/parallel.h"

namespace mrg {

std::vector<ParamField> ValueIterationParams::fields() {
  return {
      ParamField::realField("gamma", "", "discount factor", &gamma, 0.0, 1.0),
      ParamField::realField("epsilon", "m", "stop when max |V_new - V_old| <= this", &epsilon, 0.0, 1e300),
      ParamField::realField("value_floor", "m", "values are kept >= this (the paper's delta)", &value_floor,
                            -1e300, 0.0),
      ParamField::integerField("max_sweeps", "sweep limit per robotsLeft level", &max_sweeps, 1, 1e9),
      ParamField::flagField("in_place", "Gauss-Seidel sweeps (same fixed point, fewer sweeps)", &in_place),
      ParamField::flagField("by_level", "solve robotsLeft levels 0..m in turn (same fixed point)", &by_level),
      ParamField::flagField("by_component",
                            "in place and by level: solve each level's strongly connected components in "
                            "dependency order (same fixed point)",
                            &by_component),
  };
}

namespace {

constexpr float kMinusInf = -std::numeric_limits<float>::infinity();

// The backups over the model's flat tables. Values are float32; a state's index is
// levelOffset(r) + combo.
class Solver {
 public:
  Solver(const GuidanceModel& model, VertexId goal, const ValueIterationParams& params)
      : model_(model),
        goal_(goal),
        params_(params),
        dist_(model.waitDistributionFor(goal)),
        wait_begin_(model.waitBegin().data()),
        wait_next_(model.waitNext().data()),
        wait_prob_(dist_->probability.data()),
        expected_reward_(dist_->expected_reward.data()),
        det_begin_(model.detBegin().data()),
        det_next_(model.detNext().data()),
        gamma_(static_cast<float>(params.gamma)),
        floor_(static_cast<float>(params.value_floor)) {
    // Every combo of the goal node is terminal.
    terminal_.assign(model.numCombos(), 0);
    if (model.graph().contains(goal)) {
      const size_t g = static_cast<size_t>(goal);
      for (size_t c = g * kNumDirections; c < (g + 1) * kNumDirections; ++c) terminal_[c] = 1;
      const auto range = model.nodeBlockB(goal);
      for (size_t c = range.first; c < range.second; ++c) terminal_[c] = 1;
    }
    // Sweep order: the nodes nearest the goal first, so that one in-place sweep carries the
    // values outwards from the goal along many edges (Gauss-Seidel converges in fewer sweeps).
    const Graph& graph = model.graph();
    std::vector<VertexId> nodes(graph.numVertices());
    for (size_t v = 0; v < nodes.size(); ++v) nodes[v] = static_cast<VertexId>(v);
    if (graph.contains(goal)) {
      const std::vector<double> dist = shortestPathDistances(graph, goal);
      std::stable_sort(nodes.begin(), nodes.end(), [&](VertexId a, VertexId b) {
        return dist[static_cast<size_t>(a)] < dist[static_cast<size_t>(b)];
      });
    }
    for (VertexId v : nodes) {
      if (v == goal) continue;
      const size_t vv = static_cast<size_t>(v);
      top_ranges_.push_back({vv * kNumDirections, (vv + 1) * kNumDirections});
      full_ranges_.push_back(top_ranges_.back());
      full_ranges_.push_back(model.nodeBlockB(v));
    }
  }

  // Q of wait at combo c of the level starting at `level` in `v` (-inf without edges).
  float waitQ(const float* v, size_t level, size_t c) const {
    const uint32_t b = wait_begin_[c], e = wait_begin_[c + 1];
    if (b == e) return kMinusInf;
    float sum = 0.0f;
    for (uint32_t i = b; i < e; ++i) sum += wait_prob_[i] * v[level + wait_next_[i]];
    return expected_reward_[c] + gamma_ * sum;
  }
  // The best deterministic action's Q at combo c, its targets read at `level` of `v`.
  float bestDet(const float* v, size_t level, size_t c) const {
    float best = kMinusInf;
    for (uint32_t i = det_begin_[c], e = det_begin_[c + 1]; i < e; ++i) {
      best = std::max(best, gamma_ * v[level + det_next_[i]]);
    }
    return best;
  }

  // One sweep over robotsLeft level r: reads `src`, writes `dst` (the same array when in place).
  // best_place: per combo the best placeRobot Q (precomputed, by_level), or null to read them
  // from `src` at level r - 1.
  double sweepLevel(int r, const float* src, float* dst, const float* best_place) const {
    const size_t lo = model_.levelOffset(r);
    const size_t n = model_.levelSize(r);
    const size_t below = r > 0 ? model_.levelOffset(r - 1) : 0;
    double residual = 0.0;
    const auto& ranges = n == model_.numCombos() ? full_ranges_ : top_ranges_;
    for (const auto& range : ranges) {
     for (size_t c = range.first; c < range.second; ++c) {
      float q;
      if (model_.comboUnassigned(c)) {
        q = bestDet(src, lo, c);
      } else {
        q = waitQ(src, lo, c);
        if (r > 0) q = std::max(q, best_place ? best_place[c] : bestDet(src, below, c));
      }
      q = std::max(q, floor_);
      const float old = dst[lo + c];
      residual = std::max(residual, static_cast<double>(std::fabs(q - old)));
      dst[lo + c] = q;
     }
    }
    return residual;
  }

  // The backup of combo c at level r, in place.
  float backup(int r, const float* v, size_t c, const float* best_place) const {
    const size_t lo = model_.levelOffset(r);
    float q;
    if (model_.comboUnassigned(c)) {
      q = bestDet(v, lo, c);
    } else {
      q = waitQ(v, lo, c);
      if (r > 0) q = std::max(q, best_place[c]);
    }
    return std::max(q, floor_);
  }

  // Level r component by component (successors first): an acyclic component is one exact
  // backup, a cyclic one is swept in place until its residual is <= epsilon.
  void solveLevelByComponent(int r, float* v, const float* best_place, ValueIterationStats& stats) const {
    const ComponentOrder& order = model_.componentOrder(r);
    const size_t lo = model_.levelOffset(r);
    const double eps = params_.epsilon;
    int level_sweeps = 1;
    for (size_t k = 0; k + 1 < order.begin.size(); ++k) {
      const uint32_t* first = order.combos.data() + order.begin[k];
      const uint32_t* last = order.combos.data() + order.begin[k + 1];
      if (!order.cyclic[k]) {
        const uint32_t c = *first;
        if (!terminal_[c]) v[lo + c] = backup(r, v, c, best_place);
        stats.backups += 1;
        continue;
      }
      int sweeps = 0;
      double residual = 0.0;
      do {
        residual = 0.0;
        for (const uint32_t* it = first; it != last; ++it) {
          const uint32_t c = *it;
          if (terminal_[c]) continue;
          const float q = backup(r, v, c, best_place);
          residual = std::max(residual, static_cast<double>(std::fabs(q - v[lo + c])));
          v[lo + c] = q;
        }
        ++sweeps;
        stats.backups += static_cast<double>(last - first);
      } while (residual > eps && sweeps < params_.max_sweeps);
      if (residual > eps) stats.converged = false;
      stats.final_residual = std::max(stats.final_residual, residual);
      level_sweeps = std::max(level_sweeps, sweeps);
    }
    stats.level_sweeps.push_back(level_sweeps);
    stats.sweeps += level_sweeps;
  }

  void solve(ValueIterationSolution& out) {
    const int m = model_.maxRobots();
    std::vector<float>& v = out.values;
    v.assign(model_.numStates(), 0.0f);
    std::vector<float> old;
    if (!params_.in_place) old = v;
    ValueIterationStats& stats = out.stats;
    stats = ValueIterationStats{};
    const double eps = params_.epsilon;

    if (params_.by_level) {
      std::vector<float> best_place;
      for (int r = 0; r <= m; ++r) {
        const size_t lo = model_.levelOffset(r), n = model_.levelSize(r);
        if (r > 0) {
          // The level below is final: the best placeRobot of each combo is a constant now.
          best_place.assign(n, kMinusInf);
          const size_t below = model_.levelOffset(r - 1);
          for (size_t c = 0; c < n; ++c) {
            if (!terminal_[c] && !model_.comboUnassigned(c)) best_place[c] = bestDet(v.data(), below, c);
          }
        }
        if (params_.in_place && params_.by_component) {
          solveLevelByComponent(r, v.data(), r > 0 ? best_place.data() : nullptr, stats);
          continue;
        }
        int sweeps = 0;
        double residual = 0.0;
        do {
          if (!params_.in_place) std::copy(v.begin() + lo, v.begin() + lo + n, old.begin() + lo);
          residual = sweepLevel(r, params_.in_place ? v.data() : old.data(), v.data(),
                                r > 0 ? best_place.data() : nullptr);
          ++sweeps;
          stats.backups += static_cast<double>(n);
        } while (residual > eps && sweeps < params_.max_sweeps);
        if (residual > eps) stats.converged = false;
        stats.level_sweeps.push_back(sweeps);
        stats.sweeps += sweeps;
        stats.final_residual = std::max(stats.final_residual, residual);
      }
    } else {
      double residual = 0.0;
      do {
        if (!params_.in_place) old = v;
        residual = 0.0;
        for (int r = 0; r <= m; ++r) {
          residual = std::max(residual, sweepLevel(r, params_.in_place ? v.data() : old.data(), v.data(), nullptr));
        }
        ++stats.sweeps;
        stats.backups += static_cast<double>(v.size());
      } while (residual > eps && stats.sweeps < params_.max_sweeps);
      stats.converged = residual <= eps;
      stats.final_residual = residual;
    }
    extractPolicy(out);
  }

  // pi(s) = argmax_a Q(s, a) with the final values; the first action wins ties (wait first).
  void extractPolicy(ValueIterationSolution& out) const {
    const std::vector<float>& v = out.values;
    out.action_index.assign(v.size(), 0);
    for (int r = 0; r <= model_.maxRobots(); ++r) {
      const size_t lo = model_.levelOffset(r), n = model_.levelSize(r);
      const size_t below = r > 0 ? model_.levelOffset(r - 1) : 0;
      for (size_t c = 0; c < n; ++c) {
        if (terminal_[c]) continue;
        uint16_t best_index = 0;
        float best = kMinusInf;
        uint16_t index = 0;
        if (model_.comboUnassigned(c)) {
          for (uint32_t i = det_begin_[c], e = det_begin_[c + 1]; i < e; ++i, ++index) {
            const float q = gamma_ * v[lo + det_next_[i]];
            if (q > best) { best = q; best_index = index; }
          }
        } else {
          best = waitQ(v.data(), lo, c);
          index = 1;
          if (r > 0) {
            for (uint32_t i = det_begin_[c], e = det_begin_[c + 1]; i < e; ++i, ++index) {
              const float q = gamma_ * v[below + det_next_[i]];
              if (q > best) { best = q; best_index = index; }
            }
          }
        }
        out.action_index[lo + c] = best_index;
      }
    }
  }

 private:
  const GuidanceModel& model_;
  VertexId goal_;
  const ValueIterationParams& params_;
  std::shared_ptr<const WaitDistribution> dist_;
  const uint32_t* wait_begin_;
  const uint32_t* wait_next_;
  const float* wait_prob_;
  const float* expected_reward_;
  const uint32_t* det_begin_;
  const uint32_t* det_next_;
  float gamma_;
  float floor_;
  std::vector<uint8_t> terminal_;
  // Combo ranges of the non-goal nodes in sweep order, for the top level (NONE/NONE combos
  // only) and for the full levels.
  std::vector<std::pair<size_t, size_t>> top_ranges_, full_ranges_;
};

}  // namespace

ValueIterationSolution solveValueIteration(const GuidanceModel& model, VertexId goal,
                                           const ValueIterationParams& params) {
  if (!model.graph().contains(goal)) {
    throw std::out_of_range("solveValueIteration: goal " + std::to_string(goal) + " is not in the graph");
  }
  if (!(params.epsilon >= 0.0) || !(params.value_floor <= 0.0) || !(params.gamma >= 0.0 && params.gamma <= 1.0) ||
      params.max_sweeps < 1) {
    throw std::invalid_argument("solveValueIteration: need 0 <= gamma <= 1, epsilon >= 0, value_floor <= 0, max_sweeps >= 1");
  }
  const auto t0 = std::chrono::steady_clock::now();
  ValueIterationSolution out;
  out.goal = goal;
  out.max_robots = model.maxRobots();
  Solver solver(model, goal, params);
  solver.solve(out);
  out.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

void solveGoalsInParallel(const GuidanceModel& model, const std::vector<VertexId>& goals,
                          const ValueIterationParams& params, int threads,
                          const std::function<void(VertexId, const ValueIterationSolution&)>& on_solved) {
  for (VertexId g : goals) {
    if (!model.graph().contains(g)) {
      throw std::out_of_range("solveGoalsInParallel: goal " + std::to_string(g) + " is not in the graph");
    }
  }
  parallelFor(goals.size(), threads, [&](size_t i) {
    on_solved(goals[i], solveValueIteration(model, goals[i], params));
  });
}

std::vector<std::vector<double>> expectedDistances(const GuidanceModel& model,
                                                   const std::vector<ExpectedDistanceQuery>& queries,
                                                   const ValueIterationParams& params, int threads) {
  std::map<VertexId, std::vector<size_t>> by_goal;
  for (size_t i = 0; i < queries.size(); ++i) {
    const auto& q = queries[i];
    if (!model.graph().contains(q.goal)) {
      throw std::out_of_range("expectedDistances: goal node " + std::to_string(q.goal) + " is not in the graph");
    }
    model.startState(q.start, q.start_dir, 0);  // throws for a bad start node or direction
    by_goal[q.goal].push_back(i);
  }
  std::vector<VertexId> goals;
  for (const auto& entry : by_goal) goals.push_back(entry.first);
  // A start the goal cannot be reached from keeps the value floor: that is no distance, so the
  // query is refused before any solve.
  for (const auto& [goal, indices] : by_goal) {
    const std::vector<double> to_goal = shortestPathDistances(model.graph(), goal);
    for (size_t qi : indices) {
      if (std::isinf(to_goal[static_cast<size_t>(queries[qi].start)])) {
        throw UnreachableGoalError(qi, "expectedDistances: query " + std::to_string(qi) + ": goal node " +
                                           std::to_string(goal) + " cannot be reached from start node " +
                                           std::to_string(queries[qi].start) + ": " +
                                           unreachableReason(model.graph(), queries[qi].start, goal) +
                                           " (its value would be the floor, not an expected distance)");
      }
    }
  }
  const int m = model.maxRobots();
  std::vector<std::vector<double>> result(queries.size(), std::vector<double>(static_cast<size_t>(m), 0.0));
  // Each goal writes only its own queries' rows, so the workers need no lock.
  solveGoalsInParallel(model, goals, params, threads, [&](VertexId goal, const ValueIterationSolution& sol) {
    for (size_t qi : by_goal.at(goal)) {
      const auto& q = queries[qi];
      for (int k = 1; k <= m; ++k) {
        const float v = sol.values[model.stateIndex(model.startState(q.start, q.start_dir, k))];
        result[qi][static_cast<size_t>(k - 1)] = v == 0.0f ? 0.0 : -static_cast<double>(v);
      }
    }
  });
  return result;
}

ValueIterationPolicy::ValueIterationPolicy(const GuidanceModel& model,
                                           std::shared_ptr<const ValueIterationSolution> solution)
    : model_(model), solution_(std::move(solution)) {
  if (!solution_) throw std::invalid_argument("ValueIterationPolicy: no solution");
  if (solution_->values.size() != model.numStates() || solution_->action_index.size() != model.numStates()) {
    throw std::invalid_argument("ValueIterationPolicy: the solution has " + std::to_string(solution_->values.size()) +
                                " values for a model of " + std::to_string(model.numStates()) + " states");
  }
}

Action ValueIterationPolicy::act(const State& s) const {
  const size_t index = model_.stateIndex(s);
  if (s.cur_node == solution_->goal) return Action{};  // terminal: nothing to do but wait
  const std::vector<Action> actions = model_.actions(s, solution_->goal);
  const uint16_t a = solution_->action_index[index];
  if (a >= actions.size()) {
    throw std::out_of_range("ValueIterationPolicy: action index " + std::to_string(a) + " out of range in " + toString(s));
  }
  return actions[a];
}

double ValueIterationPolicy::expectedDistance(const State& s) const {
  const float v = solution_->values[model_.stateIndex(s)];
  return v == 0.0f ? 0.0 : -static_cast<double>(v);
}

std::optional<double> ValueIterationPolicy::expectedRemainingDistance(const State& s) const {
  if (!model_.isValid(s)) return std::nullopt;
  return expectedDistance(s);
}

}  // namespace mrg
