#pragma once
// The statistics the paper's Fig. 4 reports: means with standard errors and Student's
// two-sample t-test, with the t distribution and the incomplete beta function from Boost.Math.
#include <cstddef>
#include <vector>

namespace mrg {

struct SampleStats {
  size_t n = 0;
  double mean = 0.0;            // NaN for an empty sample
  double stddev = 0.0;          // sample standard deviation (n - 1); 0 when n < 2
  double standard_error = 0.0;  // stddev / sqrt(n); 0 when n < 2
};
SampleStats sampleStats(const std::vector<double>& xs);

// sampleStats of a sample that is not held: every value goes to add() in a first pass, then
// every value again, in the same order, to addAgain(). The same arithmetic in the same order as
// sampleStats(vector) (the mean, then the squared deviations from it: no cancellation), so the
// same bits; sampleStats(vector) is this.
class TwoPassStats {
 public:
  void add(double x);
  void addAgain(double x);
  size_t count() const { return n_; }
  SampleStats result() const;

 private:
  size_t n_ = 0;
  double sum_ = 0.0;
  double squared_deviations_ = 0.0;
};

// I_x(a, b), the regularized incomplete beta function (boost::math::ibeta), for a, b > 0 and
// 0 <= x <= 1. Throws std::domain_error outside that domain.
double regularizedIncompleteBeta(double a, double b, double x);

// P(T <= t) for Student's t distribution with `dof` > 0 degrees of freedom (non-integer allowed).
double studentTCdf(double t, double dof);
// P(|T| >= |t|), computed as a complement (no cancellation) so that tiny p values (1e-80) keep
// their digits.
double studentTTwoSidedP(double t, double dof);

struct TTestResult {
  double t = 0.0;    // (mean_a - mean_b) / standard error of the difference
  double dof = 0.0;  // degrees of freedom
  double p = 1.0;    // two-sided p value
};
// Student's two-sample t-test with pooled variance (what scipy.stats.ttest_ind does by
// default, and what the paper used). Both samples need n >= 1 and n_a + n_b >= 3; throws
// std::invalid_argument otherwise. When both samples have zero variance, p = 1 if the means are
// equal and 0 if not (t = 0 or +-infinity).
TTestResult studentTTest(const std::vector<double>& a, const std::vector<double>& b);
// The same from the two samples' statistics.
TTestResult studentTTestFromStats(const SampleStats& a, const SampleStats& b);
// Welch's unequal-variance t-test (Welch-Satterthwaite degrees of freedom); needs n >= 2 each.
TTestResult welchTTest(const std::vector<double>& a, const std::vector<double>& b);
// The paired t-test of a[i] - b[i] (the same instances under two methods): t = mean of the
// differences / their standard error, n - 1 degrees of freedom. Needs equal sizes, n >= 2;
// when every difference is the same, p = 1 if it is 0 and 0 if not.
TTestResult pairedTTest(const std::vector<double>& a, const std::vector<double>& b);

}  // namespace mrg
