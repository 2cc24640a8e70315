#include "multi_robot_guidance/experiment/statistics.h"

#include <boost/math/distributions/students_t.hpp>
#include <boost/math/special_functions/beta.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace mrg {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Boost.Math's default evaluates double functions in long double; in double they are still
// accurate to a few ulp (far beyond a p value's needs: test_statistics) and about 4x faster.
using DoublePolicy = boost::math::policies::policy<boost::math::policies::promote_double<false>>;
using StudentT = boost::math::students_t_distribution<double, DoublePolicy>;

}  // namespace

void TwoPassStats::add(double x) {
  ++n_;
  sum_ += x;
}

void TwoPassStats::addAgain(double x) {
  const double mean = sum_ / static_cast<double>(n_);
  squared_deviations_ += (x - mean) * (x - mean);
}

SampleStats TwoPassStats::result() const {
  SampleStats s;
  s.n = n_;
  if (n_ == 0) {
    s.mean = kNaN;
    return s;
  }
  s.mean = sum_ / static_cast<double>(s.n);
  if (s.n < 2) return s;
  s.stddev = std::sqrt(squared_deviations_ / static_cast<double>(s.n - 1));
  s.standard_error = s.stddev / std::sqrt(static_cast<double>(s.n));
  return s;
}

SampleStats sampleStats(const std::vector<double>& xs) {
  TwoPassStats stats;
  for (double x : xs) stats.add(x);
  for (double x : xs) stats.addAgain(x);
  return stats.result();
}

double regularizedIncompleteBeta(double a, double b, double x) {
  if (!(a > 0.0) || !(b > 0.0) || !(x >= 0.0) || !(x <= 1.0)) {
    throw std::domain_error("regularizedIncompleteBeta: needs a > 0, b > 0 and 0 <= x <= 1 (a = " +
                            std::to_string(a) + ", b = " + std::to_string(b) +
                            ", x = " + std::to_string(x) + ")");
  }
  return boost::math::ibeta(a, b, x, DoublePolicy());
}

double studentTTwoSidedP(double t, double dof) {
  if (!(dof > 0.0)) throw std::domain_error("studentTTwoSidedP: dof must be > 0");
  if (std::isnan(t)) return kNaN;
  if (std::isinf(t)) return 0.0;
  // The upper tail as a complement keeps tiny p values' digits (no 1 - cdf cancellation).
  return 2.0 * boost::math::cdf(boost::math::complement(StudentT(dof), std::fabs(t)));
}

double studentTCdf(double t, double dof) {
  if (!(dof > 0.0)) throw std::domain_error("studentTCdf: dof must be > 0");
  if (std::isnan(t)) return kNaN;
  if (std::isinf(t)) return t < 0.0 ? 0.0 : 1.0;
  return boost::math::cdf(StudentT(dof), t);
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
  return studentTTestFromStats(sampleStats(a), sampleStats(b));
}

TTestResult studentTTestFromStats(const SampleStats& sa, const SampleStats& sb) {
  if (sa.n == 0 || sb.n == 0 || sa.n + sb.n < 3) {
    throw std::invalid_argument("studentTTest: needs a sample of at least 1 on each side and 3 in all (got " +
                                std::to_string(sa.n) + " and " + std::to_string(sb.n) + ")");
  }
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

TTestResult pairedTTest(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size() || a.size() < 2) {
    throw std::invalid_argument("pairedTTest: needs two samples of the same size, at least 2 (got " +
                                std::to_string(a.size()) + " and " + std::to_string(b.size()) + ")");
  }
  std::vector<double> differences(a.size());
  for (size_t i = 0; i < a.size(); ++i) differences[i] = a[i] - b[i];
  const SampleStats sd = sampleStats(differences);
  return testFromDifference(sd.mean, sd.standard_error, static_cast<double>(sd.n) - 1.0);
}

}  // namespace mrg
