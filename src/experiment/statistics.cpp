#include "multi_robot_guidance/experiment/statistics.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace mrg {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The continued fraction of I_x(a, b) (Numerical Recipes' betacf, modified Lentz method);
// converges quickly for x < (a + 1) / (a + b + 2).
double betaContinuedFraction(double a, double b, double x) {
  constexpr int kMaxIterations = 10000;
  constexpr double kEpsilon = 1e-16;
  constexpr double kTiny = 1e-300;
  const double qab = a + b, qap = a + 1.0, qam = a - 1.0;
  double c = 1.0;
  double d = 1.0 - qab * x / qap;
  if (std::fabs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= kMaxIterations; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((qam + m2) * (a + m2));
    d = 1.0 + aa * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    h *= d * c;
    aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
    d = 1.0 + aa * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::fabs(delta - 1.0) < kEpsilon) return h;
  }
  return h;  // not converged to 1e-16; still accurate far beyond what a p value needs
}

// x^a (1-x)^b / (a B(a, b)) * continued fraction, in logs so that tiny results stay finite.
double incompleteBetaDirect(double a, double b, double x) {
  const double log_front = a * std::log(x) + b * std::log1p(-x) - logBeta(a, b) - std::log(a);
  return std::exp(log_front) * betaContinuedFraction(a, b, x);
}

}  // namespace

SampleStats sampleStats(const std::vector<double>& xs) {
  SampleStats s;
  s.n = xs.size();
  if (xs.empty()) {
    s.mean = kNaN;
    return s;
  }
  double sum = 0.0;
  for (double x : xs) sum += x;
  s.mean = sum / static_cast<double>(s.n);
  if (s.n < 2) return s;
  double ss = 0.0;  // two-pass: no cancellation for large means
  for (double x : xs) ss += (x - s.mean) * (x - s.mean);
  s.stddev = std::sqrt(ss / static_cast<double>(s.n - 1));
  s.standard_error = s.stddev / std::sqrt(static_cast<double>(s.n));
  return s;
}

double logBeta(double a, double b) { return std::lgamma(a) + std::lgamma(b) - std::lgamma(a + b); }

double regularizedIncompleteBeta(double a, double b, double x) {
  if (!(a > 0.0) || !(b > 0.0) || !(x >= 0.0) || !(x <= 1.0)) {
    throw std::domain_error("regularizedIncompleteBeta: needs a > 0, b > 0 and 0 <= x <= 1 (a = " +
                            std::to_string(a) + ", b = " + std::to_string(b) +
                            ", x = " + std::to_string(x) + ")");
  }
  if (x == 0.0) return 0.0;
  if (x == 1.0) return 1.0;
  if (x < (a + 1.0) / (a + b + 2.0)) return incompleteBetaDirect(a, b, x);
  return 1.0 - incompleteBetaDirect(b, a, 1.0 - x);
}

double studentTTwoSidedP(double t, double dof) {
  if (!(dof > 0.0)) throw std::domain_error("studentTTwoSidedP: dof must be > 0");
  if (std::isnan(t)) return kNaN;
  if (std::isinf(t)) return 0.0;
  // P(|T| >= |t|) = I_{dof / (dof + t^2)}(dof / 2, 1 / 2).
  const double x = dof / (dof + t * t);
  return regularizedIncompleteBeta(dof / 2.0, 0.5, x);
}

double studentTCdf(double t, double dof) {
  if (!(dof > 0.0)) throw std::domain_error("studentTCdf: dof must be > 0");
  if (std::isnan(t)) return kNaN;
  const double tail = 0.5 * studentTTwoSidedP(t, dof);  // P(T >= |t|)
  return t < 0.0 ? tail : 1.0 - tail;
}

namespace {

TTestResult testFromDifference(double mean_difference, double standard_error, double dof) {
  TTestResult r;
  r.dof = dof;
  if (standard_error == 0.0) {
    r.t = mean_difference == 0.0 ? 0.0
                                 : std::copysign(std::numeric_limits<double>::infinity(),
                                                 mean_difference);
    r.p = mean_difference == 0.0 ? 1.0 : 0.0;
    return r;
  }
  r.t = mean_difference / standard_error;
  r.p = studentTTwoSidedP(r.t, dof);
  return r;
}

}  // namespace

TTestResult studentTTest(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.empty() || b.empty() || a.size() + b.size() < 3) {
    throw std::invalid_argument("studentTTest: needs a sample of at least 1 on each side and 3 in all (got " +
                                std::to_string(a.size()) + " and " + std::to_string(b.size()) + ")");
  }
  const SampleStats sa = sampleStats(a), sb = sampleStats(b);
  const double na = static_cast<double>(sa.n), nb = static_cast<double>(sb.n);
  const double dof = na + nb - 2.0;
  const double pooled_variance =
      ((na - 1.0) * sa.stddev * sa.stddev + (nb - 1.0) * sb.stddev * sb.stddev) / dof;
  return testFromDifference(sa.mean - sb.mean, std::sqrt(pooled_variance * (1.0 / na + 1.0 / nb)),
                            dof);
}

TTestResult welchTTest(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() < 2 || b.size() < 2) {
    throw std::invalid_argument("welchTTest: needs at least 2 values on each side (got " +
                                std::to_string(a.size()) + " and " + std::to_string(b.size()) + ")");
  }
  const SampleStats sa = sampleStats(a), sb = sampleStats(b);
  const double va = sa.standard_error * sa.standard_error;
  const double vb = sb.standard_error * sb.standard_error;
  const double na = static_cast<double>(sa.n), nb = static_cast<double>(sb.n);
  const double var_sum = va + vb;
  // Welch-Satterthwaite; with both variances zero the dof does not matter (p is 0 or 1).
  const double dof = var_sum == 0.0 ? na + nb - 2.0
                                    : var_sum * var_sum /
                                          (va * va / (na - 1.0) + vb * vb / (nb - 1.0));
  return testFromDifference(sa.mean - sb.mean, std::sqrt(var_sum), dof);
}

}  // namespace mrg
