#pragma once
// Monte-Carlo tree search with UCB1 (UCT), generic over the planning domain: one home for the
// tree search of the fleet planner (fleet/fleet_planners.h) and of the 2014 guidance model
// (experiment/uct_policy.h).
//
// A tree node holds one edge per action of the state it was made for; each edge keeps its visits,
// its summed return and its outcomes (the child node of each abstract next state, looked up by
// the domain's key). A simulation descends by UCB1 over the edges that apply in the concrete
// state (an untried one first), adds one node, then rolls out with the domain's default policy;
// the return (clamped to [-reward_bound, 0] unless clamp_returns is off) is backed up along the
// path. With the expected backup (a domain that lists outcomes with their probabilities) the
// values are Bellman backups instead (UctBackup::kExpected), and with the bounded backup upper
// bounds as well, which steer the descent (UctBackup::kBounded). With those two the nodes can be
// shared (shareNodes): one per key, a graph of the states seen instead of a tree of paths.
//
// The domain (a class with the types State and Action and these const members):
//   std::vector<Action> actions(const State& s)        the edges of a new node for s
//   bool concrete(const State& s, const Action& edge, Action* out)
//                                                      the action an edge stands for in s, or
//                                                      false when it does not apply there
//   bool sameEdge(const Action& a, const Action& b)    a and b are the same tree edge
//   void beginSimulation(State& s, std::mt19937_64& rng)  before each simulation (e.g. hide the
//                                                      future the planner does not know)
//   bool stop(const State& s)                          the simulation ends here (terminal,
//                                                      horizon), with no rollout
//   double apply(State& s, const Action& a, std::mt19937_64& rng)   steps s, returns the reward
//   uint64_t key(const State& s)                       the abstract state the tree looks up
//   double rollout(const State& s, std::mt19937_64& rng)  the default policy's return from s
//                                                      (0 where stop(s))
// and, for UctBackup::kExpected only (a domain whose model it knows exactly):
//   void outcomes(const State& s, const Action& a, std::vector<UctDraw<State>>* out)
//                                                      every outcome of a in s, with its
//                                                      probability and reward (the same list,
//                                                      in the same order, each time)
//   bool exact(const State& s)                         rollout(s) (then deterministic) is the
//                                                      exact value of s: no choice is left there
// and, for UctBackup::kBounded also:
//   double optimistic(const State& s)                  an upper bound of the value of s (no
//                                                      policy does better from s)
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <type_traits>
#include <unordered_map>
#include <utility>
#include <vector>

namespace mrg {

// How an edge's value is formed from the simulations through it.
enum class UctBackup {
  // The mean of the returns simulated through the edge (UCT), which undervalues an edge that
  // leads to many choices, all tried while its mean is formed.
  kMean = 0,
  // As MaxUCT: the mean over the edge's outcomes, weighted by how often each came, of its reward
  // plus its child's value; a node's value the best of its tried edges' (a new node's: its
  // rollout).
  kMax = 1,
  // Bellman backups with the model's probabilities (as DP-UCT in trial-based heuristic tree
  // search): trying an edge enumerates all its outcomes (Domain::outcomes), each valued by the
  // domain's (deterministic) rollout until it has a node; an edge's value is the expectation of
  // reward plus value over them, a node's the best of its leaf value and its tried edges'. Each
  // value is then that of a policy the tree spells out, with no sampling noise. A simulation
  // draws only outcomes whose value is not yet exact; an edge whose outcomes are all exact (and a
  // node whose edges all are) is solved and no longer descended.
  kExpected = 2,
  // kExpected with optimistic bounds as well (as bounded RTDP, McMahan, Likhachev and Gordon
  // 2005, in a tree): every outcome and node also carries an upper bound of its value
  // (Domain::optimistic until it has a node, then backed up as the values are). A simulation
  // descends by the best upper bound (optimism: an edge whose bound is above the others' must be
  // looked at, however poor its value so far) and draws outcomes by probability times the gap
  // between bound and value, so the search goes where the best policy may still be better than
  // the tree's; a node whose gap has closed is solved. The action taken is the best value's.
  kBounded = 3,
};

// One outcome of an action, as Domain::outcomes gives it (UctBackup::kExpected).
template <typename State>
struct UctDraw {
  double probability = 0.0;
  double reward = 0.0;
  State next;
};

struct UctSearchParams {
  double reward_bound = 500.0;  // returns clamped to [-bound, 0] and scaled by it in UCB
  double exploration = 0.1;     // UCB constant on returns scaled to [-1, 0]
  int max_nodes = 200000;       // beyond it simulations add no nodes (bounds the memory)
  // Each simulation's return clamped to [-bound, 0] before it is backed up. Off: returns are
  // backed up as they are (the domain bounds them; UCB still scales by the bound).
  bool clamp_returns = true;
  // UCB and (kExpected) the final choice use the values this backup forms.
  UctBackup backup = UctBackup::kMean;
};

// Whether Domain has outcomes() (needed by UctBackup::kExpected and kBounded).
template <typename Domain, typename = void>
struct UctKnowsOutcomes : std::false_type {};
template <typename Domain>
struct UctKnowsOutcomes<Domain, std::void_t<decltype(std::declval<const Domain&>().outcomes(
                                    std::declval<const typename Domain::State&>(),
                                    std::declval<const typename Domain::Action&>(),
                                    std::declval<std::vector<UctDraw<typename Domain::State>>*>()))>>
    : std::true_type {};

// Whether Domain has `double optimistic(const State& s)`, an upper bound of the value of s
// (needed by UctBackup::kBounded).
template <typename Domain, typename = void>
struct UctKnowsBounds : std::false_type {};
template <typename Domain>
struct UctKnowsBounds<Domain, std::void_t<decltype(std::declval<const Domain&>().optimistic(
                                  std::declval<const typename Domain::State&>()))>> : std::true_type {};

template <typename Domain>
class UctTree {
 public:
  using State = typename Domain::State;
  using Action = typename Domain::Action;
  static constexpr uint32_t kNoNode = 0xffffffffu;

  struct Outcome {
    uint64_t key = 0;          // the abstract next state
    uint32_t child = kNoNode;  // its node (kNoNode: none, the tree was full)
    uint32_t count = 0;        // simulations that came here (max backup)
    double reward_total = 0.0;
    double leaf_total = 0.0;   // their rollout returns, where there is no child
    // Expected backup: the outcome's probability, reward and leaf value (its value while it has
    // no node), and whether that value is exact.
    double probability = 0.0;
    double reward = 0.0;
    double leaf = 0.0;
    bool exact = false;
    double upper = 0.0;  // bounded backup: the upper bound of its value while it has no node
  };
  struct Edge {
    Action action;
    uint32_t visits = 0;
    double total = 0.0;
    double value = 0.0;  // max and expected backup: the outcomes' mean reward plus child value
    std::vector<Outcome> outcomes;
    bool solved = false;  // expected backup: every outcome's value is exact
    double upper = std::numeric_limits<double>::infinity();  // bounded backup: of value
  };
  struct Node {
    uint32_t visits = 0;
    double value = 0.0;  // max and expected backup: the best tried edge's value (or the leaf's)
    std::vector<Edge> edges;
    double leaf = -std::numeric_limits<double>::infinity();  // expected backup: the leaf value
    bool solved = false;  // expected backup: every edge is solved, value is exact
    // Bounded backup: the upper bound of the node's value, and the domain's for its state (the
    // bound of an edge not yet tried; a root's is not asked for, infinite, unless nodes are
    // shared: valueRoot).
    double upper = std::numeric_limits<double>::infinity();
    double leaf_upper = std::numeric_limits<double>::infinity();
    uint64_t key = 0;        // with shared nodes: the state it stands for
    uint32_t on_path = 0;    // with shared nodes: the simulation whose path holds it
  };

  std::mt19937_64 rng;

  bool empty() const { return root_ == kNoNode; }
  size_t size() const { return nodes_.size(); }
  void clear() {
    nodes_.clear();
    by_key_.clear();
    root_ = kNoNode;
  }
  // With the expected and bounded backups only, for a domain whose key is its exact state (its
  // value depends on nothing else): one node per key, shared by every path that reaches it (a
  // graph with cycles, as the person can come back to a state, searched as RTDP searches its
  // state space), instead of a node per path. A state the person reaches along many walks, as
  // the waits of a long guidance do, is then valued once and its value serves them all.
  // Set it on an empty tree.
  void shareNodes(bool on) {
    if (!empty()) throw std::logic_error("UctTree::shareNodes: the tree is not empty");
    share_nodes_ = on;
  }
  bool sharesNodes() const { return share_nodes_; }
  // The root's edges and its simulations (valid while the tree is not empty).
  const std::vector<Edge>& rootEdges() const { return nodes_[root_].edges; }
  uint32_t rootVisits() const { return nodes_[root_].visits; }
  // The expected backup has found the root's exact value: further simulations change nothing.
  bool rootSolved() const { return root_ != kNoNode && nodes_[root_].solved; }
  // The simulations through the root's child that edge `a` led to with key `key` (the visits
  // advance(d, a, key) keeps at the new root); 0 when that outcome has no node.
  uint32_t childVisits(const Domain& d, const Action& a, uint64_t key) const {
    const uint32_t child = share_nodes_ ? nodeOf(key) : childOf(d, a, key);
    return child == kNoNode ? 0 : nodes_[child].visits;
  }

  // Makes the root's edges those of the true state `s` (a new root when the tree is empty;
  // else the statistics kept where the edge is the same).
  void refreshRoot(const Domain& d, const State& s) {
    if (root_ == kNoNode) {
      root_ = newNode(d, s);
      return;
    }
    if (share_nodes_ && nodes_[root_].key != d.key(s)) {  // a state of the graph, or a new one
      const uint32_t known = nodeOf(d.key(s));
      root_ = known != kNoNode ? known : newNode(d, s);
    }
    std::vector<Edge> old = std::move(nodes_[root_].edges);
    std::vector<Edge> edges;
    for (const Action& a : d.actions(s)) {
      auto it = std::find_if(old.begin(), old.end(), [&](const Edge& e) { return d.sameEdge(e.action, a); });
      if (it != old.end()) {
        edges.push_back(std::move(*it));
        edges.back().action = a;
      } else {
        edges.push_back(Edge{a, 0, 0.0, 0.0, {}, false});
      }
    }
    nodes_[root_].edges = std::move(edges);
  }

  // One simulation from the root, whose state is `root_state` (refreshRoot first). Throws
  // std::invalid_argument for the expected or bounded backup with a domain that has no
  // outcomes(), and for the bounded one with a domain that has no optimistic().
  void simulate(const Domain& d, const State& root_state, const UctSearchParams& params) {
    if (params.backup == UctBackup::kExpected || params.backup == UctBackup::kBounded) {
      if constexpr (UctKnowsOutcomes<Domain>::value) {
        if (params.backup == UctBackup::kBounded && !UctKnowsBounds<Domain>::value) {
          throw std::invalid_argument("UctTree: the bounded backup needs a domain with optimistic bounds");
        }
        simulateExpected(d, root_state, params);
        return;
      } else {
        throw std::invalid_argument("UctTree: the expected backup needs a domain that enumerates outcomes");
      }
    }
    if (share_nodes_) {
      throw std::invalid_argument("UctTree: shared nodes need the expected or the bounded backup (a mean is one path's)");
    }
    State s = root_state;
    d.beginSimulation(s, rng);
    std::vector<std::pair<uint32_t, uint32_t>> path;  // (node, edge)
    std::vector<double> rewards;
    std::vector<size_t> taken;  // per step: the outcome's index in the edge's outcomes
    bool added = false;         // the last step's outcome is new (its node, if any, just made)
    uint32_t node = root_;
    double leaf = 0.0;
    while (!d.stop(s)) {
      Action action{};
      const int chosen = selectEdge(d, s, nodes_[node], params, &action);
      if (chosen < 0) {
        leaf = d.rollout(s, rng);
        break;
      }
      const double reward = d.apply(s, action, rng);
      path.emplace_back(node, static_cast<uint32_t>(chosen));
      rewards.push_back(reward);
      const uint64_t key = d.key(s);
      auto& outcomes = nodes_[node].edges[static_cast<size_t>(chosen)].outcomes;
      auto it = std::find_if(outcomes.begin(), outcomes.end(), [key](const Outcome& o) { return o.key == key; });
      taken.push_back(static_cast<size_t>(it - outcomes.begin()));
      if (it != outcomes.end() && it->child != kNoNode) {
        node = it->child;
        continue;
      }
      uint32_t child = kNoNode;
      if (it == outcomes.end() && nodes_.size() < static_cast<size_t>(params.max_nodes)) {
        child = newNode(d, s);  // may move nodes_: `outcomes` is not used after this
      }
      auto& kept = nodes_[path.back().first].edges[path.back().second].outcomes;
      if (it == outcomes.end()) kept.push_back(Outcome{key, child, 0, 0.0, 0.0});
      added = child != kNoNode;
      leaf = d.rollout(s, rng);
      if (added) nodes_[child].value = leaf;
      break;
    }
    double ret = leaf;
    for (size_t i = path.size(); i-- > 0;) {
      ret += rewards[i];
      Node& n = nodes_[path[i].first];
      Edge& edge = n.edges[path[i].second];
      ++n.visits;
      ++edge.visits;
      edge.total += params.clamp_returns ? std::max(ret, -params.reward_bound) : ret;
      if (params.backup == UctBackup::kMax && i < taken.size()) {
        const bool last = i + 1 == path.size();
        backUpMax(n, edge, taken[i], rewards[i], last ? leaf : 0.0, last && !added, params.reward_bound);
      }
    }
  }

  // After the root's edge `a` led to a state with key `key`: keeps only that child's subtree
  // (renumbered, the root first), or empties the tree when the outcome was never simulated.
  void advance(const Domain& d, const Action& a, uint64_t key) {
    if (root_ == kNoNode) return;
    const uint32_t child = share_nodes_ ? nodeOf(key) : childOf(d, a, key);
    if (child == kNoNode) {
      clear();
    } else {
      reroot(child);
    }
  }

 private:
  // UCB1 over n's edges that apply in s (with the expected and bounded backups, those not
  // solved): an untried one first, else the best value (the mean return, or the backed-up value
  // of kMax and kExpected) scaled by the bound plus the exploration term; kBounded: the best
  // upper bound. Its index and its action in s, or -1 when none applies.
  int selectEdge(const Domain& d, const State& s, const Node& n, const UctSearchParams& params, Action* action) const {
    int chosen = -1;
    double best = -std::numeric_limits<double>::infinity();
    const double log_visits = std::log(std::max<uint32_t>(n.visits, 1));
    const bool bounded = params.backup == UctBackup::kBounded;
    for (size_t e = 0; e < n.edges.size(); ++e) {
      const Edge& edge = n.edges[e];
      if ((params.backup == UctBackup::kExpected || bounded) && edge.solved) continue;
      Action a{};
      if (!d.concrete(s, edge.action, &a)) continue;
      if (edge.visits == 0) {
        *action = a;
        return static_cast<int>(e);
      }
      const double mean = params.backup == UctBackup::kMean ? edge.total / edge.visits : edge.value;
      // Bounded: the best upper bound, ties to the better value (no exploration term: the bounds
      // already say where to look).
      const double score = bounded ? edge.upper + 1e-9 * mean / params.reward_bound
                                   : mean / params.reward_bound + params.exploration * std::sqrt(log_visits / edge.visits);
      if (score > best) {
        best = score;
        chosen = static_cast<int>(e);
        *action = a;
      }
    }
    return chosen;
  }

  bool settled(const Outcome& o) const { return o.exact || (o.child != kNoNode && nodes_[o.child].solved); }
  // Bounded backup: how much better than its value an outcome may still be.
  double gap(const Outcome& o) const {
    if (o.exact) return 0.0;
    return o.child != kNoNode ? nodes_[o.child].upper - nodes_[o.child].value : o.upper - o.leaf;
  }

  // A simulation of the expected (and bounded) backup: selectEdge over the unsolved edges (an
  // untried one first, which is then tried: its outcomes enumerated and valued), drawing among
  // the outcomes not yet exact by their probabilities (bounded: times their gaps), until it tries
  // an edge or adds a node; then the Bellman backups along its path.
  void simulateExpected(const Domain& d, const State& root_state, const UctSearchParams& params) {
    State s = root_state;
    d.beginSimulation(s, rng);
    std::vector<std::pair<uint32_t, uint32_t>> path;  // (node, edge)
    std::vector<UctDraw<State>> draws;
    uint32_t node = root_;
    if (share_nodes_) {
      ++simulation_;
      nodes_[node].on_path = simulation_;
      if (nodes_[node].leaf == -std::numeric_limits<double>::infinity()) valueRoot(d, s, params);
    }
    while (!nodes_[node].solved && !d.stop(s)) {
      Node& n = nodes_[node];
      Action action{};
      const int chosen = selectEdge(d, s, n, params, &action);  // (solved edges skipped)
      if (chosen < 0) {  // every edge that applies solved
        n.solved = std::all_of(n.edges.begin(), n.edges.end(), [](const Edge& e) { return e.solved; });
        break;
      }
      path.emplace_back(node, static_cast<uint32_t>(chosen));
      draws.clear();
      d.outcomes(s, action, &draws);
      Edge& edge = n.edges[static_cast<size_t>(chosen)];
      if (edge.visits == 0) {  // tried: its outcomes valued
        tryEdge(d, draws, params, edge);
        break;
      }
      // The outcomes not yet exact, by probability (bounded: times their gap).
      const auto weight = [&](const Outcome& o) {
        return settled(o) ? 0.0 : o.probability * (params.backup == UctBackup::kBounded ? gap(o) : 1.0);
      };
      double mass = 0.0;  // (> 0: the edge is not solved)
      for (const Outcome& o : edge.outcomes) mass += weight(o);
      double u = std::uniform_real_distribution<double>(0.0, mass)(rng);
      size_t k = 0;
      for (size_t i = 0; i < edge.outcomes.size(); ++i) {
        const double w = weight(edge.outcomes[i]);
        if (w <= 0.0) continue;
        k = i;
        u -= w;
        if (u < 0.0) break;
      }
      s = draws[k].next;
      if (share_nodes_ && edge.outcomes[k].child == kNoNode) edge.outcomes[k].child = nodeOf(edge.outcomes[k].key);
      if (edge.outcomes[k].child != kNoNode) {
        node = edge.outcomes[k].child;
        if (share_nodes_) {
          if (nodes_[node].on_path == simulation_) break;  // a cycle: back up the path up to it
          nodes_[node].on_path = simulation_;
        }
        continue;
      }
      if (nodes_.size() >= static_cast<size_t>(params.max_nodes)) break;
      const double leaf = edge.outcomes[k].leaf;
      const double upper = edge.outcomes[k].upper;
      const uint32_t child = newNode(d, s);  // may move nodes_: `n` and `edge` are not used after this
      nodes_[child].leaf = leaf;
      nodes_[child].value = leaf;
      if (params.backup == UctBackup::kBounded) nodes_[child].upper = nodes_[child].leaf_upper = upper;
      nodes_[path.back().first].edges[path.back().second].outcomes[k].child = child;
      break;
    }
    for (size_t i = path.size(); i-- > 0;) {
      Node& n = nodes_[path[i].first];
      Edge& edge = n.edges[path[i].second];
      ++n.visits;
      ++edge.visits;
      backUpExpected(n, edge, params);
    }
  }

  // Gives `edge` (untried) its outcomes, `draws`, each with its leaf value.
  void tryEdge(const Domain& d, const std::vector<UctDraw<State>>& draws, const UctSearchParams& params, Edge& edge) {
    edge.outcomes.clear();
    for (const auto& draw : draws) {
      Outcome o;
      o.key = d.key(draw.next);
      o.probability = draw.probability;
      o.reward = draw.reward;
      o.exact = d.stop(draw.next) || d.exact(draw.next);
      // Valued already, along another path: its node's value and bound serve (the outcome's own
      // are read only while it has no node).
      if (share_nodes_ && !o.exact) o.child = nodeOf(o.key);
      if (o.child == kNoNode) leafValue(d, draw.next, o.exact, params, &o.leaf, &o.upper);
      edge.outcomes.push_back(o);
    }
  }

  // The leaf value of s (0 where a simulation stops there, else the domain's rollout) and its
  // upper bound: the bounded backup's the domain's optimistic one where the leaf is not `exact`,
  // else the leaf value itself.
  void leafValue(const Domain& d, const State& s, bool exact, const UctSearchParams& params, double* value,
                 double* upper) {
    *value = d.stop(s) ? 0.0 : d.rollout(s, rng);
    *upper = *value;
    if constexpr (UctKnowsBounds<Domain>::value) {
      if (params.backup == UctBackup::kBounded && !exact) *upper = std::max(*value, d.optimistic(s));
    }
  }

  // The Bellman backup of `edge` (from node n), then of n.
  // Bounded: the same for the upper bounds, and an edge or node whose bound has come down to its
  // value is solved.
  void backUpExpected(Node& n, Edge& edge, const UctSearchParams& params) {
    const bool bounded = params.backup == UctBackup::kBounded;
    const double tolerance = 1e-9 * params.reward_bound;
    double value = 0.0;
    double upper = 0.0;
    bool solved = true;
    for (const Outcome& o : edge.outcomes) {
      value += o.probability * (o.reward + (o.child != kNoNode ? nodes_[o.child].value : o.leaf));
      if (bounded) upper += o.probability * (o.reward + (o.child != kNoNode ? nodes_[o.child].upper : o.upper));
      solved = solved && settled(o);
    }
    edge.value = value;
    if (bounded) {
      edge.upper = std::max(upper, value);
      solved = solved || edge.upper - edge.value <= tolerance;
    }
    edge.solved = solved;
    double best_edge = -std::numeric_limits<double>::infinity();
    double best_upper = -std::numeric_limits<double>::infinity();
    bool all_solved = true;
    for (const Edge& e : n.edges) {
      if (e.visits > 0) best_edge = std::max(best_edge, e.value);
      best_upper = std::max(best_upper, e.visits > 0 ? e.upper : n.leaf_upper);  // untried: the node's bound
      all_solved = all_solved && e.solved;
    }
    // At least minus the bound, as VI's value floor.
    n.value = std::max({n.leaf, best_edge, -params.reward_bound});
    n.solved = all_solved;
    if (bounded) {
      // The floored value is at least -bound, whatever the edges promise.
      n.upper = std::max({std::min(n.leaf_upper, best_upper), -params.reward_bound, n.value});
      // Proved once the bound has come down to the value, and the value is that of a tried edge
      // (or the floor): a value that is still the leaf's belongs to an edge not yet tried, and a
      // node solved then would leave, as the root of a later decision, only worse edges to take.
      const bool attained = best_edge >= n.value - tolerance || n.value <= -params.reward_bound + tolerance;
      n.solved = n.solved || (n.upper - n.value <= tolerance && attained);
    }
  }

  uint32_t childOf(const Domain& d, const Action& a, uint64_t key) const {
    if (root_ == kNoNode) return kNoNode;
    uint32_t child = kNoNode;
    for (const Edge& e : nodes_[root_].edges) {
      if (!d.sameEdge(e.action, a)) continue;
      for (const Outcome& o : e.outcomes) {
        if (o.key == key) child = o.child;
      }
    }
    return child;
  }

  // Max backup of one step: the outcome `taken` of `edge` (from node n) came with `reward`
  // (and, when it has no child and `at_leaf`, the rollout return `leaf`); then the edge's and the
  // node's values (a node's at least -bound).
  void backUpMax(Node& n, Edge& edge, size_t taken, double reward, double leaf, bool at_leaf, double bound) {
    Outcome& o = edge.outcomes[taken];
    ++o.count;
    o.reward_total += reward;
    if (o.child == kNoNode && at_leaf) o.leaf_total += leaf;
    double value = 0.0;
    uint32_t count = 0;
    for (const Outcome& x : edge.outcomes) {
      if (x.count == 0) continue;
      const double next = x.child != kNoNode ? nodes_[x.child].value : x.leaf_total / x.count;
      value += x.reward_total + x.count * next;
      count += x.count;
    }
    edge.value = value / count;
    double best = -std::numeric_limits<double>::infinity();
    for (const Edge& e : n.edges) {
      if (e.visits > 0) best = std::max(best, e.value);
    }
    n.value = std::max(best, -bound);  // at least minus the bound, as VI's value floor
  }

  uint32_t newNode(const Domain& d, const State& s) {
    Node node;
    for (const Action& a : d.actions(s)) node.edges.push_back(Edge{a, 0, 0.0, 0.0, {}, false});
    const auto index = static_cast<uint32_t>(nodes_.size());
    if (share_nodes_) {
      node.key = d.key(s);
      by_key_[node.key] = index;
    }
    nodes_.push_back(std::move(node));
    return index;
  }

  // With shared nodes: the node of `key`, or kNoNode.
  uint32_t nodeOf(uint64_t key) const {
    const auto it = by_key_.find(key);
    return it == by_key_.end() ? kNoNode : it->second;
  }

  // With shared nodes the root may be reached again as another node's outcome, where its leaf
  // value and bound are needed as every other node's (a root of its own tree needs neither).
  void valueRoot(const Domain& d, const State& s, const UctSearchParams& params) {
    Node& root = nodes_[root_];
    leafValue(d, s, d.stop(s) || d.exact(s), params, &root.leaf, &root.leaf_upper);
    if (root.visits == 0) {
      root.value = root.leaf;
      if (params.backup == UctBackup::kBounded) root.upper = root.leaf_upper;
    }
  }

  void reroot(uint32_t new_root) {
    std::vector<Node> kept;
    std::vector<uint32_t> order = {new_root};
    std::vector<uint32_t> remap(nodes_.size(), kNoNode);
    remap[new_root] = 0;
    for (size_t i = 0; i < order.size(); ++i) {
      for (const Edge& e : nodes_[order[i]].edges) {
        for (const Outcome& o : e.outcomes) {
          if (o.child != kNoNode && remap[o.child] == kNoNode) {
            remap[o.child] = static_cast<uint32_t>(order.size());
            order.push_back(o.child);
          }
        }
      }
    }
    kept.reserve(order.size());
    for (uint32_t old : order) {
      kept.push_back(std::move(nodes_[old]));
      for (Edge& e : kept.back().edges) {
        for (Outcome& o : e.outcomes) {
          if (o.child != kNoNode) o.child = remap[o.child];
        }
      }
    }
    nodes_ = std::move(kept);
    root_ = 0;
    if (share_nodes_) {
      by_key_.clear();
      for (uint32_t i = 0; i < nodes_.size(); ++i) by_key_[nodes_[i].key] = i;
    }
  }

  std::vector<Node> nodes_;
  uint32_t root_ = kNoNode;
  bool share_nodes_ = false;
  std::unordered_map<uint64_t, uint32_t> by_key_;  // with shared nodes: the node of each key
  uint32_t simulation_ = 0;  // with shared nodes: the number of the simulation running
};

// The action to take in `s` from the root statistics of `trees` (root parallelism: each edge's
// visits and returns summed over the trees): the most visited edge that applies in s (ties: the
// better mean return, then the earlier edge of the first tree). False when no applicable edge
// was visited.
template <typename Domain>
bool mostVisitedRootAction(const Domain& d, const std::vector<const UctTree<Domain>*>& trees,
                           const typename Domain::State& s, typename Domain::Action* out) {
  using Action = typename Domain::Action;
  bool found = false;
  double best_mean = -std::numeric_limits<double>::infinity();
  uint64_t best_visits = 0;
  for (const auto& root_edge : trees.front()->rootEdges()) {
    Action a{};
    if (!d.concrete(s, root_edge.action, &a)) continue;
    uint64_t visits = 0;
    double total = 0.0;
    for (const UctTree<Domain>* tree : trees) {
      for (const auto& edge : tree->rootEdges()) {
        if (d.sameEdge(edge.action, a)) {
          visits += edge.visits;
          total += edge.total;
        }
      }
    }
    if (visits == 0) continue;
    const double mean = total / static_cast<double>(visits);
    if (!found || visits > best_visits || (visits == best_visits && mean > best_mean)) {
      found = true;
      best_mean = mean;
      best_visits = visits;
      *out = a;
    }
  }
  return found;
}

// The tried root edge that applies in s with the greatest value (the expected backup's choice;
// ties: more visits, then the earlier edge). False when no applicable edge was tried.
// With `floor` (the bounded backup, floor = -reward_bound): when no edge's value is above the
// floor, the search has found nothing better than the floor anywhere, and the values only say
// that an action costing nothing now (a placement) beats one that walks; then the edge of the
// greatest upper bound is taken instead, the one that may be best.
template <typename Domain>
bool bestValueRootAction(const Domain& d, const UctTree<Domain>& tree, const typename Domain::State& s,
                         typename Domain::Action* out,
                         double floor = -std::numeric_limits<double>::infinity()) {
  using Action = typename Domain::Action;
  bool above_floor = false;
  for (const auto& edge : tree.rootEdges()) above_floor = above_floor || (edge.visits > 0 && edge.value > floor);
  const auto score = [&](const typename UctTree<Domain>::Edge& e) { return above_floor ? e.value : e.upper; };
  bool found = false;
  double best_score = 0.0;
  uint32_t best_visits = 0;
  for (const auto& edge : tree.rootEdges()) {
    Action a{};
    if (edge.visits == 0 || !d.concrete(s, edge.action, &a)) continue;
    const double x = score(edge);
    if (!found || x > best_score || (x == best_score && edge.visits > best_visits)) {
      found = true;
      best_score = x;
      best_visits = edge.visits;
      *out = a;
    }
  }
  return found;
}

}  // namespace mrg
