#include "multi_robot_guidance/guidance/human_model_fit.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <sstream>
#include <utility>

#include <boost/math/tools/minima.hpp>
#include <boost/math/tools/roots.hpp>

#include "multi_robot_guidance/guidance/human_motion.h"
#include "multi_robot_guidance/util/csv.h"
#include "multi_robot_guidance/util/files.h"
#include "multi_robot_guidance/util/hash.h"

namespace mrg {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Brent's precision: half the mantissa, the best a minimum can be located to.
constexpr int kBrentBits = std::numeric_limits<double>::digits / 2;
constexpr int kVarianceGrid = 31;  // points of the log-variance grid before Brent refines
// A fitted value this near a bound of its range is at the bound (no standard error).
constexpr double kAtBound = 1e-6;

std::string describe(const ObservedDecision& d) {
  std::ostringstream out;
  out << "decision (participant '" << d.participant << "', node " << d.node << ", dir " << d.dir
      << ", vis_robot " << d.vis_robot << ", point_to " << d.point_to << ", goal " << d.goal
      << ", next " << d.next << ")";
  return out.str();
}

// The decisions as the fit uses them: the geometry of each state and the slot of `next`.
struct Prepared {
  std::vector<MotionGeometry> geometry;
  std::vector<size_t> next;                // index of next in adjacentNodes(node)
  std::vector<std::string> participant;
};

Prepared prepare(const Graph& graph, const VisibilityTable& visibility, const ModelParams& params,
                 const std::vector<ObservedDecision>& decisions) {
  Prepared p;
  p.geometry.resize(decisions.size());
  for (size_t i = 0; i < decisions.size(); ++i) {
    const ObservedDecision& d = decisions[i];
    const std::string problem = decisionProblem(graph, visibility, d);
    if (!problem.empty()) throw std::invalid_argument(describe(d) + ": " + problem);
    motionGeometry(graph, visibility, params.goal_attracts, d.node, d.dir, d.point_to, d.vis_robot,
                   d.goal, p.geometry[i]);
    const auto& adj = graph.adjacentNodes(d.node);
    p.next.push_back(static_cast<size_t>(std::lower_bound(adj.begin(), adj.end(), d.next) - adj.begin()));
    p.participant.push_back(d.participant);
  }
  return p;
}

double logLikelihood(const Prepared& p, const std::vector<size_t>& which, const ModelParams& params) {
  std::vector<double> probs;
  double total = 0.0;
  for (size_t i : which) {
    motionProbabilities(p.geometry[i], params, probs);
    total += std::log(probs[p.next[i]]);
  }
  return total;
}

std::vector<size_t> allIndices(size_t n) {
  std::vector<size_t> all(n);
  for (size_t i = 0; i < n; ++i) all[i] = i;
  return all;
}

// The probability of the observed next node as a linear function a + b x of one parameter
// (the follow probability in Case 1, the share in Case 2), from the model at x = 0 and x = 1.
struct Line {
  double at0 = 0.0, at1 = 0.0;
  double at(double x) const { return (1.0 - x) * at0 + x * at1; }
};

// sum_g w_g log(line_g(x)), maximised over x in [0, 1] (concave: the log of a linear function).
double lineLogLikelihood(const std::vector<std::pair<Line, double>>& groups, double x) {
  double total = 0.0;
  for (const auto& [line, weight] : groups) total += weight * std::log(line.at(x));
  return total;
}

// What Brent minimises: -log-likelihood, +infinity where it is not a number.
double toMinimise(double log_likelihood) { return std::isnan(log_likelihood) ? kInfinity : -log_likelihood; }

// The maximum over [0, 1]: the log-likelihood is concave, so it is at 0 when its derivative
// there is <= 0, at 1 when the derivative there is >= 0, else at the derivative's one root (Newton
// with bisection inside the bracket, boost::math::tools::newton_raphson_iterate).
double maximiseOnUnit(const std::vector<std::pair<Line, double>>& groups) {
  auto derivatives = [&](double x) {
    double first = 0.0, second = 0.0;
    for (const auto& [line, weight] : groups) {
      const double slope = line.at1 - line.at0, p = line.at(x);
      first += weight * slope / p;
      second -= weight * slope * slope / (p * p);
    }
    return std::make_pair(first, second);
  };
  if (!(derivatives(0.0).first > 0)) return 0.0;
  if (derivatives(1.0).first >= 0) return 1.0;
  std::uintmax_t iterations = 200;
  return boost::math::tools::newton_raphson_iterate(derivatives, 0.5, 0.0, 1.0,
                                                    std::numeric_limits<double>::digits - 4, iterations);
}

// Decisions grouped by what their likelihood depends on, for one cone.
struct CaseGroups {
  size_t case1 = 0, case2 = 0;
  std::vector<std::pair<Line, double>> follow;   // Case 1: line in the follow probability
  std::vector<std::pair<size_t, double>> gauss;  // Case 2: (representative decision, count)
};

struct Fitter {
  const Prepared& p;
  ModelParams given;
  // Per decision: its Case-1 line (robot, goal) and its Case-2 group.
  std::vector<Line> robot_line, goal_line;
  std::vector<size_t> gauss_group;
  std::vector<size_t> gauss_representative;

  Fitter(const Prepared& prepared, const ModelParams& params) : p(prepared), given(params) {
    const size_t n = p.geometry.size();
    robot_line.resize(n);
    goal_line.resize(n);
    gauss_group.resize(n);
    std::map<std::pair<std::vector<double>, size_t>, size_t> groups;
    std::vector<double> probs;
    for (size_t i = 0; i < n; ++i) {
      // Case 1 at follow 0 and 1, through the model with a cone that admits the robot (or, with
      // the robot taken out, the goal).
      MotionGeometry g = p.geometry[i];
      ModelParams m = given;
      m.visibility_cone = kInfinity;
      auto line = [&](const MotionGeometry& geometry) {
        Line l;
        m.robot_follow_probability = 0.0;
        motionProbabilities(geometry, m, probs);
        l.at0 = probs[p.next[i]];
        m.robot_follow_probability = 1.0;
        motionProbabilities(geometry, m, probs);
        l.at1 = probs[p.next[i]];
        return l;
      };
      if (g.robot_diff < kInfinity) robot_line[i] = line(g);
      g.robot_diff = kInfinity;
      if (g.goal_diff < kInfinity) goal_line[i] = line(g);
      const auto key = std::make_pair(p.geometry[i].case2_diffs, p.next[i]);
      const auto it = groups.emplace(key, groups.size()).first;
      gauss_group[i] = it->second;
      if (it->second == gauss_representative.size()) gauss_representative.push_back(i);
    }
  }

  CaseGroups groupsFor(const std::vector<size_t>& which, double cone) const {
    CaseGroups out;
    std::map<std::pair<double, double>, double> follow;
    std::vector<double> gauss(gauss_representative.size(), 0.0);
    for (size_t i : which) {
      const MotionCase c = motionCase(p.geometry[i], cone);
      if (c == MotionCase::Gaussian) {
        gauss[gauss_group[i]] += 1.0;
        ++out.case2;
      } else {
        const Line& l = c == MotionCase::Robot ? robot_line[i] : goal_line[i];
        follow[{l.at0, l.at1}] += 1.0;
        ++out.case1;
      }
    }
    for (const auto& [key, weight] : follow) out.follow.push_back({Line{key.first, key.second}, weight});
    for (size_t g = 0; g < gauss.size(); ++g) {
      if (gauss[g] > 0) out.gauss.push_back({gauss_representative[g], gauss[g]});
    }
    return out;
  }

  // Case 2 with this variance: each group's line in the share.
  std::vector<std::pair<Line, double>> shareLines(const CaseGroups& groups, double variance) const {
    std::vector<std::pair<Line, double>> lines;
    std::vector<double> probs;
    ModelParams m = given;
    m.visibility_cone = 0.0;  // Case 2 whatever the geometry
    m.gaussian_variance = variance;
    for (const auto& [i, weight] : groups.gauss) {
      Line l;
      m.gaussian_share = 0.0;
      motionProbabilities(p.geometry[i], m, probs);
      l.at0 = probs[p.next[i]];
      m.gaussian_share = 1.0;
      motionProbabilities(p.geometry[i], m, probs);
      l.at1 = probs[p.next[i]];
      lines.push_back({l, weight});
    }
    return lines;
  }

  double case2LogLikelihood(const CaseGroups& groups, double variance, double share) const {
    return lineLogLikelihood(shareLines(groups, variance), share);
  }

  struct Case2Fit {
    double variance, share, log_likelihood;
  };
  // The best share for a variance, and its log-likelihood.
  std::pair<double, double> bestShare(const CaseGroups& groups, double variance) const {
    const auto lines = shareLines(groups, variance);
    const double share = maximiseOnUnit(lines);
    return {share, lineLogLikelihood(lines, share)};
  }
  Case2Fit fitCase2(const CaseGroups& groups) const {
    const double lo = std::log(kVarianceSearchMin), hi = std::log(kVarianceSearchMax);
    std::vector<double> grid(kVarianceGrid), value(kVarianceGrid);
    size_t best = 0;
    for (int k = 0; k < kVarianceGrid; ++k) {
      grid[k] = lo + (hi - lo) * k / (kVarianceGrid - 1);
      value[k] = bestShare(groups, std::exp(grid[k])).second;
      if (value[k] > value[best]) best = static_cast<size_t>(k);
    }
    const double a = grid[best == 0 ? 0 : best - 1];
    const double b = grid[std::min<size_t>(best + 1, kVarianceGrid - 1)];
    const auto r = boost::math::tools::brent_find_minima(
        [&](double log_v) { return toMinimise(bestShare(groups, std::exp(log_v)).second); }, a, b, kBrentBits);
    const double variance = std::exp(r.first);
    const auto share = bestShare(groups, variance);
    return Case2Fit{variance, share.first, share.second};
  }
};

// Second derivatives of f at x by central differences with steps h (x +- h inside the domain).
using Point = std::vector<double>;
std::vector<Point> numericalHessian(const std::function<double(const Point&)>& f, const Point& x,
                                    const Point& h) {
  const size_t n = x.size();
  std::vector<Point> hess(n, Point(n, 0.0));
  const double f0 = f(x);
  auto at = [&](size_t i, double si, size_t j, double sj) {
    Point y = x;
    y[i] += si * h[i];
    y[j] += sj * h[j];
    return f(y);
  };
  for (size_t i = 0; i < n; ++i) {
    hess[i][i] = (at(i, 1, i, 0) - 2 * f0 + at(i, -1, i, 0)) / (h[i] * h[i]);
    for (size_t j = i + 1; j < n; ++j) {
      hess[i][j] = hess[j][i] =
          (at(i, 1, j, 1) - at(i, 1, j, -1) - at(i, -1, j, 1) + at(i, -1, j, -1)) / (4 * h[i] * h[j]);
    }
  }
  return hess;
}

// Standard errors from the observed information -H (one or two parameters: the inverse in
// closed form); NaN when -H is not positive definite.
std::vector<double> standardErrors(const std::vector<Point>& hess) {
  std::vector<double> se(hess.size(), kNaN);
  if (hess.size() == 1) {
    if (-hess[0][0] > 0) se[0] = std::sqrt(1.0 / -hess[0][0]);
  } else if (hess.size() == 2) {
    const double a = -hess[0][0], b = -hess[0][1], d = -hess[1][1];
    const double det = a * d - b * b;
    if (a > 0 && det > 0 && std::isfinite(det)) {
      se[0] = std::sqrt(d / det);
      se[1] = std::sqrt(a / det);
    }
  } else {
    throw std::logic_error("standardErrors: one or two parameters only");
  }
  return se;
}

bool nearBound(double x, double lo, double hi) {
  return x - lo <= kAtBound * std::max(1.0, std::fabs(lo)) || hi - x <= kAtBound * std::max(1.0, std::fabs(hi));
}

HumanModelFit fit(const Prepared& prepared, const std::vector<size_t>& which, const ModelParams& given,
                  bool with_standard_errors) {
  const Fitter fitter(prepared, given);
  HumanModelFit result;
  result.decisions = which.size();
  result.hand_coded_log_likelihood = logLikelihood(prepared, which, given);

  // The cone's breakpoints: every observed angle difference of a robot or goal within [0, pi].
  std::vector<double> breaks;
  for (size_t i : which) {
    for (double d : {prepared.geometry[i].robot_diff, prepared.geometry[i].goal_diff}) {
      if (d <= kPi) breaks.push_back(d);
    }
  }
  std::sort(breaks.begin(), breaks.end());
  breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());
  // Intervals [0, b1], (b1, b2], ..., (bK, pi]: a cone c in (b_j, b_j+1] admits exactly the
  // differences <= b_j (the test is strict), so the upper end stands for the interval.
  struct Interval {
    double lo, hi;
    bool lo_open;
    double log_likelihood = -kInfinity;
    double follow = 0.0, variance = 0.0, share = 0.0;
    size_t case1 = 0, case2 = 0;
  };
  std::vector<Interval> intervals;
  double lo = 0.0;
  bool open = false;
  for (double b : breaks) {
    if (b > lo || (!open && b == lo)) intervals.push_back(Interval{lo, b, open});
    lo = b;
    open = true;
  }
  if (!open || lo < kPi) intervals.push_back(Interval{lo, kPi, open});

  for (Interval& iv : intervals) {
    const CaseGroups groups = fitter.groupsFor(which, iv.hi);
    iv.case1 = groups.case1;
    iv.case2 = groups.case2;
    double ll = 0.0;
    iv.follow = given.robot_follow_probability;
    if (!groups.follow.empty()) {
      iv.follow = maximiseOnUnit(groups.follow);
      ll += lineLogLikelihood(groups.follow, iv.follow);
    }
    iv.variance = given.gaussian_variance;
    iv.share = given.gaussian_share;
    if (!groups.gauss.empty()) {
      const auto c2 = fitter.fitCase2(groups);
      iv.variance = c2.variance;
      iv.share = c2.share;
      ll += c2.log_likelihood;
    }
    iv.log_likelihood = ll;
  }
  // The best intervals (equal up to rounding); the run of adjacent ones holding the given cone
  // if it is among them, else the first run.
  double best_ll = -kInfinity;
  for (const Interval& iv : intervals) best_ll = std::max(best_ll, iv.log_likelihood);
  const double tolerance = 1e-9 * std::max(1.0, std::fabs(best_ll));
  auto is_best = [&](size_t k) { return intervals[k].log_likelihood >= best_ll - tolerance; };
  auto contains = [&](const Interval& iv, double c) {
    return (iv.lo_open ? c > iv.lo : c >= iv.lo) && c <= iv.hi;
  };
  size_t chosen = intervals.size();
  for (size_t k = 0; k < intervals.size(); ++k) {
    if (is_best(k) && contains(intervals[k], given.visibility_cone)) chosen = k;
  }
  const bool given_inside = chosen < intervals.size();
  if (!given_inside) {
    for (size_t k = 0; k < intervals.size() && chosen == intervals.size(); ++k) {
      if (is_best(k)) chosen = k;
    }
  }
  if (chosen == intervals.size()) {
    throw std::runtime_error("fitHumanModel: the log-likelihood is not finite for any cone");
  }
  size_t first = chosen, last = chosen;
  while (first > 0 && is_best(first - 1)) --first;
  while (last + 1 < intervals.size() && is_best(last + 1)) ++last;
  const Interval& iv = intervals[chosen];
  result.cone_lower = intervals[first].lo;
  result.cone_lower_open = intervals[first].lo_open;
  result.cone_upper = intervals[last].hi;
  {
    size_t lo_k = intervals.size(), hi_k = 0;
    for (size_t k = 0; k < intervals.size(); ++k) {
      if (intervals[k].log_likelihood >= best_ll - kConeLikelihoodDrop) {
        lo_k = std::min(lo_k, k);
        hi_k = k;
      }
    }
    result.cone_confidence_lower = intervals[lo_k].lo;
    result.cone_confidence_upper = intervals[hi_k].hi;
  }

  ModelParams& m = result.params;
  m = given;
  m.robot_follow_probability = iv.follow;
  m.gaussian_variance = iv.variance;
  m.gaussian_share = iv.share;
  if (!given_inside) {
    double mid = 0.5 * (result.cone_lower + result.cone_upper);
    if (result.cone_lower_open && mid <= result.cone_lower) mid = result.cone_upper;
    m.visibility_cone = mid;
  }
  result.case1_decisions = iv.case1;
  result.case2_decisions = iv.case2;
  result.log_likelihood = logLikelihood(prepared, which, m);

  auto parameter = [](const char* name, double hand_coded, double fitted) {
    FittedParameter f;
    f.name = name;
    f.hand_coded = hand_coded;
    f.fitted = fitted;
    return f;
  };
  FittedParameter follow = parameter("robot_follow_probability", given.robot_follow_probability, m.robot_follow_probability);
  FittedParameter variance = parameter("gaussian_variance", given.gaussian_variance, m.gaussian_variance);
  FittedParameter share = parameter("gaussian_share", given.gaussian_share, m.gaussian_share);
  FittedParameter cone = parameter("visibility_cone", given.visibility_cone, m.visibility_cone);
  cone.standard_error = kNaN;
  cone.lower = result.cone_confidence_lower;
  cone.upper = result.cone_confidence_upper;
  cone.note = "no standard error: the likelihood is a step function of the cone; lower..upper is its "
              "likelihood-ratio 95 % confidence set (hull)";
  for (FittedParameter* f : {&follow, &variance, &share}) f->standard_error = kNaN;
  if (with_standard_errors) {
    const CaseGroups groups = fitter.groupsFor(which, iv.hi);
    if (groups.follow.empty()) {
      follow.note = "not identified: no Case-1 decision with this cone (given value kept)";
    } else if (nearBound(m.robot_follow_probability, 0.0, 1.0)) {
      follow.note = "at a bound of 0..1: no standard error";
    } else {
      const double h = 1e-4 * std::min(m.robot_follow_probability, 1.0 - m.robot_follow_probability);
      const auto se = standardErrors(numericalHessian(
          [&](const Point& x) { return lineLogLikelihood(groups.follow, x[0]); },
          {m.robot_follow_probability}, {h}));
      follow.standard_error = se[0];
      if (std::isnan(se[0])) follow.note = "the observed information is not positive";
    }
    if (groups.gauss.empty()) {
      variance.note = share.note = "not identified: no Case-2 decision with this cone (given value kept)";
    } else {
      const bool share_at_bound = nearBound(m.gaussian_share, 0.0, 1.0);
      const bool variance_at_bound = nearBound(m.gaussian_variance, kVarianceSearchMin, kVarianceSearchMax);
      if (share_at_bound) share.note = "at a bound of 0..1: no standard error";
      if (variance_at_bound) variance.note = "at a bound of the search range: no standard error";
      if (m.gaussian_share <= kAtBound) variance.note = "not identified: the fitted share is 0";
      // The free parameters: those not at a bound (the others held fixed).
      std::vector<int> free;
      if (!variance_at_bound && m.gaussian_share > kAtBound) free.push_back(0);
      if (!share_at_bound) free.push_back(1);
      if (!free.empty()) {
        const double v = m.gaussian_variance, s = m.gaussian_share;
        Point x, h;
        for (int which_free : free) {
          x.push_back(which_free == 0 ? v : s);
          h.push_back(which_free == 0 ? 1e-4 * v : 1e-4 * std::min(s, 1.0 - s));
        }
        const auto se = standardErrors(numericalHessian(
            [&](const Point& y) {
              double vv = v, ss = s;
              for (size_t k = 0; k < free.size(); ++k) (free[k] == 0 ? vv : ss) = y[k];
              return fitter.case2LogLikelihood(groups, vv, ss);
            },
            x, h));
        for (size_t k = 0; k < free.size(); ++k) {
          FittedParameter& f = free[k] == 0 ? variance : share;
          f.standard_error = se[k];
          if (std::isnan(se[k])) f.note = "the observed information is not positive definite";
        }
      }
    }
    auto interval = [](FittedParameter& f, double lo, double hi) {
      f.lower = std::max(lo, f.fitted - 1.96 * f.standard_error);
      f.upper = std::min(hi, f.fitted + 1.96 * f.standard_error);
      if (std::isnan(f.standard_error)) f.lower = f.upper = kNaN;
    };
    interval(follow, 0.0, 1.0);
    interval(variance, 0.0, kInfinity);
    interval(share, 0.0, 1.0);
  }
  result.parameters = {follow, variance, share, cone};
  return result;
}

}  // namespace

std::string decisionProblem(const Graph& graph, const VisibilityTable& visibility,
                            const ObservedDecision& d) {
  auto vertex = [&](VertexId v) { return graph.contains(v); };
  if (!vertex(d.node)) return "node " + std::to_string(d.node) + " is not a vertex of the graph";
  if (d.dir < 0 || d.dir >= kNumDirections) return "dir " + std::to_string(d.dir) + " is outside 0..15";
  if (!vertex(d.goal)) return "goal " + std::to_string(d.goal) + " is not a vertex of the graph";
  if (d.node == d.goal) return "node " + std::to_string(d.node) + " is the goal (the walk is over)";
  const auto& adj = graph.adjacentNodes(d.node);
  auto adjacent = [&](int v) { return std::binary_search(adj.begin(), adj.end(), static_cast<VertexId>(v)); };
  if (!vertex(d.next) || !adjacent(d.next)) {
    return "next " + std::to_string(d.next) + " is not adjacent to node " + std::to_string(d.node);
  }
  if (d.vis_robot != kNoVertex &&
      (!vertex(d.vis_robot) || d.vis_robot == d.node || !visibility.visible(d.node, d.vis_robot))) {
    return "vis_robot " + std::to_string(d.vis_robot) + " is not another node visible from node " +
           std::to_string(d.node);
  }
  if (d.point_to != kPointNone && d.point_to != kPointUnassigned && (!vertex(d.point_to) || !adjacent(d.point_to))) {
    return "point_to " + std::to_string(d.point_to) + " is neither -2, -1 nor adjacent to node " +
           std::to_string(d.node);
  }
  return "";
}

DecisionsRead parseDecisionsCsv(const std::string& raw, const std::string& source_name, const Graph& graph,
                                const VisibilityTable& visibility) {
  const std::string text_problem = csvTextProblem(raw);
  if (!text_problem.empty()) throw DecisionFormatError(source_name + ": " + text_problem);
  std::istringstream in(withoutUtf8Bom(raw));
  int line_number = 0;
  auto fail = [&](const std::string& what) {
    return DecisionFormatError(source_name + ":" + std::to_string(line_number) + ": " + what);
  };
  const std::vector<std::string> header = readCsvHeader(in, &line_number);
  const std::vector<std::string> required{"participant", "node", "dir", "vis_robot", "point_to", "goal", "next"};
  if (header.empty()) {
    throw DecisionFormatError(source_name + ": empty file (expected a header with participant,node,dir,"
                              "vis_robot,point_to,goal,next)");
  }
  std::string column_problem;
  const std::vector<size_t> column = csvColumns(header, required, &column_problem);
  if (!column_problem.empty()) throw fail(column_problem);
  DecisionsRead result;
  std::vector<std::string> fields;
  while (readCsvRow(in, &line_number, &fields)) {
    ++result.rows;
    for (size_t r = 0; r < required.size(); ++r) {
      if (column[r] >= fields.size()) {
        throw fail("missing value for '" + required[r] + "' (column " + std::to_string(column[r] + 1) + ")");
      }
    }
    ObservedDecision d;
    d.participant = fields[column[0]];
    int* targets[6] = {&d.node, &d.dir, &d.vis_robot, &d.point_to, &d.goal, &d.next};
    for (size_t r = 1; r < required.size(); ++r) {
      const std::string& text = fields[column[r]];
      long long value = 0;
      const IntParse parsed = parseInt(text, &value);
      if (parsed != IntParse::Ok || value < std::numeric_limits<int>::min() || value > std::numeric_limits<int>::max()) {
        throw fail("'" + required[r] + "' is not an integer: '" + text + "' (column " + std::to_string(column[r] + 1) + ")");
      }
      *targets[r - 1] = static_cast<int>(value);
    }
    const std::string problem = decisionProblem(graph, visibility, d);
    if (problem.empty()) {
      result.decisions.push_back(d);
    } else {
      result.skipped.push_back(source_name + ":" + std::to_string(line_number) + ": " + problem);
    }
  }
  return result;
}

DecisionsRead readDecisionsCsv(const std::string& path, const Graph& graph, const VisibilityTable& visibility) {
  std::string text;
  try {
    text = readWholeFile(path);
  } catch (const FileReadError& e) {
    throw DecisionFormatError(std::string("decisions file ") + e.what());
  }
  return parseDecisionsCsv(text, path, graph, visibility);
}

double decisionLogLikelihood(const Graph& graph, const VisibilityTable& visibility, const ModelParams& params,
                             const std::vector<ObservedDecision>& decisions) {
  const Prepared p = prepare(graph, visibility, params, decisions);
  return logLikelihood(p, allIndices(decisions.size()), params);
}

HumanModelFit fitHumanModel(const Graph& graph, const VisibilityTable& visibility, const ModelParams& given,
                            const std::vector<ObservedDecision>& decisions) {
  const Prepared p = prepare(graph, visibility, given, decisions);
  return fit(p, allIndices(decisions.size()), given, /*with_standard_errors=*/true);
}

std::vector<std::vector<std::string>> participantFolds(std::vector<std::string> participants, int folds,
                                                       uint64_t seed) {
  if (folds < 1) throw std::invalid_argument("participantFolds: folds must be at least 1");
  std::sort(participants.begin(), participants.end());
  participants.erase(std::unique(participants.begin(), participants.end()), participants.end());
  const uint64_t salt = fnv1a64Int(static_cast<int64_t>(seed), kFnvOffsetBasis);
  std::vector<std::pair<uint64_t, std::string>> order;
  for (const std::string& name : participants) order.push_back({fnv1a64(name.data(), name.size(), salt), name});
  std::sort(order.begin(), order.end());
  const size_t k = std::min(static_cast<size_t>(folds), participants.size());
  std::vector<std::vector<std::string>> out(k);
  for (size_t i = 0; i < order.size(); ++i) out[i % k].push_back(order[i].second);
  for (auto& fold : out) std::sort(fold.begin(), fold.end());
  return out;
}

CrossValidation crossValidateHumanModel(const Graph& graph, const VisibilityTable& visibility,
                                        const ModelParams& given, const std::vector<ObservedDecision>& decisions,
                                        int folds, uint64_t seed) {
  if (folds < 2) throw std::invalid_argument("crossValidateHumanModel: folds must be at least 2");
  const Prepared p = prepare(graph, visibility, given, decisions);
  std::vector<std::string> names = p.participant;
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
  CrossValidation cv;
  if (names.size() < 2) return cv;
  const auto assignment = participantFolds(names, folds, seed);
  const size_t k = assignment.size();
  std::map<std::string, size_t> fold_of;
  cv.folds.resize(k);
  for (size_t f = 0; f < k; ++f) {
    cv.folds[f].participants = assignment[f];
    for (const std::string& name : assignment[f]) fold_of[name] = f;
  }
  for (size_t f = 0; f < k; ++f) {
    std::vector<size_t> train, test;
    for (size_t i = 0; i < decisions.size(); ++i) (fold_of[p.participant[i]] == f ? test : train).push_back(i);
    const HumanModelFit fitted = fit(p, train, given, /*with_standard_errors=*/false);
    CrossValidationFold& fold = cv.folds[f];
    fold.decisions = test.size();
    fold.hand_coded_log_likelihood = logLikelihood(p, test, given);
    fold.fitted_log_likelihood = logLikelihood(p, test, fitted.params);
    cv.decisions += fold.decisions;
    cv.hand_coded_log_likelihood += fold.hand_coded_log_likelihood;
    cv.fitted_log_likelihood += fold.fitted_log_likelihood;
  }
  return cv;
}

}  // namespace mrg
