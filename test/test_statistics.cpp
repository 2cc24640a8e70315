// Known answers for the statistics of the Experiment-1 summary. The literals were computed with
// scipy 1.10 (scipy.special.betainc, scipy.stats.t.cdf, scipy.stats.ttest_ind) and by hand where
// a closed form exists (I_x(1, 1) = x; t with 1 dof is Cauchy: 1/2 + atan(t)/pi).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "multi_robot_guidance/experiment/statistics.h"

using namespace mrg;

namespace {
// Relative comparison for values spanning many orders of magnitude.
void expectRelNear(double expected, double actual, double rel) {
  EXPECT_NEAR(actual, expected, std::fabs(expected) * rel) << "expected " << expected;
}
}  // namespace

TEST(SampleStats, MeanStddevStandardError) {
  const SampleStats s = sampleStats({1.2, 2.4, 3.1, 0.8, 2.2, 1.9});
  EXPECT_EQ(s.n, 6u);
  EXPECT_NEAR(s.mean, 1.9333333333333333, 1e-12);
  EXPECT_NEAR(s.standard_error, 0.34026133747132925, 1e-12);
  EXPECT_NEAR(s.stddev, 0.34026133747132925 * std::sqrt(6.0), 1e-12);
}

TEST(SampleStats, SingleAndEmpty) {
  const SampleStats one = sampleStats({4.5});
  EXPECT_EQ(one.mean, 4.5);
  EXPECT_EQ(one.standard_error, 0.0);
  EXPECT_TRUE(std::isnan(sampleStats({}).mean));
}

TEST(IncompleteBeta, ClosedFormsAndScipyValues) {
  EXPECT_NEAR(regularizedIncompleteBeta(1, 1, 0.7), 0.7, 1e-14);
  // I_x(2, 3) = 1 - (1-x)^3 (1+3x): 0.5248 at x = 0.4.
  EXPECT_NEAR(regularizedIncompleteBeta(2, 3, 0.4), 0.5248, 1e-13);
  EXPECT_NEAR(regularizedIncompleteBeta(0.5, 0.5, 0.3), 0.3690101195655454, 1e-13);
  EXPECT_NEAR(regularizedIncompleteBeta(10, 0.5, 0.99), 0.6579281751567843, 1e-12);
  EXPECT_NEAR(regularizedIncompleteBeta(5, 2, 0.999), 0.999985039955024, 1e-13);
  EXPECT_NEAR(regularizedIncompleteBeta(0.5, 0.5, 0.999999), 0.9993633801215199, 1e-12);
  expectRelNear(7.976289553984951e-72, regularizedIncompleteBeta(100, 0.5, 0.2), 1e-9);
  expectRelNear(0.0015441161074017501, regularizedIncompleteBeta(499, 0.5, 0.99), 1e-9);
  EXPECT_EQ(regularizedIncompleteBeta(3, 4, 0.0), 0.0);
  EXPECT_EQ(regularizedIncompleteBeta(3, 4, 1.0), 1.0);
}

// More scipy 1.10.1 values (scipy.special.betainc, 2 * scipy.stats.t.sf, scipy.stats.t.cdf):
// small and non-integer shape parameters and degrees of freedom.
TEST(IncompleteBeta, SmallShapesScipyValues) {
  EXPECT_NEAR(regularizedIncompleteBeta(0.3, 7, 0.01), 0.4874920509337245, 1e-13);
  EXPECT_NEAR(regularizedIncompleteBeta(2.5, 0.5, 0.9), 0.4895897445644274, 1e-13);
}

TEST(StudentT, NonIntegerDofScipyValues) {
  expectRelNear(0.016904343624830565, studentTTwoSidedP(3.7, 4.5), 1e-10);
  expectRelNear(0.007656644131043445, studentTTwoSidedP(-8.0, 2.5), 1e-10);
  expectRelNear(4.067640213581984e-05, studentTCdf(-30.0, 3), 1e-10);
}

TEST(IncompleteBeta, RejectsOutsideDomain) {
  EXPECT_THROW(regularizedIncompleteBeta(0, 1, 0.5), std::domain_error);
  EXPECT_THROW(regularizedIncompleteBeta(1, 1, 1.5), std::domain_error);
  EXPECT_THROW(regularizedIncompleteBeta(1, 1, std::nan("")), std::domain_error);
}

TEST(StudentT, CdfKnownValues) {
  EXPECT_NEAR(studentTCdf(0.0, 5), 0.5, 1e-15);
  // One degree of freedom is the Cauchy distribution.
  EXPECT_NEAR(studentTCdf(1.0, 1), 0.75, 1e-14);
  EXPECT_NEAR(studentTCdf(-3.0, 1), 0.5 + std::atan(-3.0) / 3.14159265358979323846, 1e-14);
  EXPECT_NEAR(studentTCdf(2.0, 3), 0.9303370157205785, 1e-13);
  EXPECT_NEAR(studentTCdf(-1.5, 10), 0.08225366322272008, 1e-13);
  EXPECT_NEAR(studentTCdf(3.0, 30), 0.997305017967174, 1e-13);
  EXPECT_NEAR(studentTCdf(0.5, 2.5), 0.6711510400651426, 1e-13);
  EXPECT_NEAR(studentTCdf(1.3, 2), 0.8383764840919797, 1e-13);
  expectRelNear(1.3932373089723729e-05, studentTCdf(-4.2, 1998), 1e-9);
}

TEST(StudentT, TinyTwoSidedPKeepDigits) {
  expectRelNear(0.040992218585752874, studentTTwoSidedP(2.5, 7), 1e-10);
  expectRelNear(2.2898597474521246e-27, studentTTwoSidedP(11.0, 1998), 1e-7);
  expectRelNear(2.9171813346684566e-81, studentTTwoSidedP(-20.0, 1998), 1e-7);
  EXPECT_EQ(studentTTwoSidedP(std::numeric_limits<double>::infinity(), 4), 0.0);
}

TEST(TTest, StudentMatchesScipy) {
  const std::vector<double> a{1.2, 2.4, 3.1, 0.8, 2.2, 1.9};
  const std::vector<double> b{2.5, 3.3, 2.9, 4.1, 3.6};
  const TTestResult r = studentTTest(a, b);
  EXPECT_NEAR(r.t, -2.983339989188842, 1e-12);
  EXPECT_EQ(r.dof, 9.0);
  EXPECT_NEAR(r.p, 0.015366067235692569, 1e-13);
  const TTestResult swapped = studentTTest(b, a);
  EXPECT_NEAR(swapped.t, 2.983339989188842, 1e-12);
  EXPECT_NEAR(swapped.p, r.p, 1e-15);

  const std::vector<double> x{10.2, 11.4, 9.8, 10.1, 10.9, 11.3, 10.0, 9.5};
  const std::vector<double> y{11.9, 12.3, 11.0, 12.8, 11.7, 12.1, 13.0};
  const TTestResult r2 = studentTTest(x, y);
  EXPECT_NEAR(r2.t, -4.770006564496721, 1e-11);
  EXPECT_NEAR(r2.p, 0.000366025243819967, 1e-14);
}

TEST(TTest, WelchMatchesScipy) {
  const TTestResult r = welchTTest({1.2, 2.4, 3.1, 0.8, 2.2, 1.9}, {2.5, 3.3, 2.9, 4.1, 3.6});
  EXPECT_NEAR(r.t, -3.0719102765959905, 1e-12);
  EXPECT_NEAR(r.p, 0.013450981864806585, 1e-12);
  const TTestResult r2 = welchTTest({10.2, 11.4, 9.8, 10.1, 10.9, 11.3, 10.0, 9.5},
                                    {11.9, 12.3, 11.0, 12.8, 11.7, 12.1, 13.0});
  EXPECT_NEAR(r2.t, -4.785981650670153, 1e-11);
  EXPECT_NEAR(r2.p, 0.000365064594521783, 1e-13);
}

TEST(TTest, ZeroVarianceAndBadSizes) {
  EXPECT_EQ(studentTTest({3, 3, 3}, {3, 3}).p, 1.0);
  const TTestResult differ = studentTTest({3, 3, 3}, {4, 4});
  EXPECT_EQ(differ.p, 0.0);
  EXPECT_TRUE(std::isinf(differ.t) && differ.t < 0);
  EXPECT_THROW(studentTTest({}, {1, 2, 3}), std::invalid_argument);
  EXPECT_THROW(studentTTest({1}, {2}), std::invalid_argument);
  EXPECT_THROW(welchTTest({1}, {2, 3}), std::invalid_argument);
}

TEST(TTest, PairedMatchesScipy) {
  // scipy.stats.ttest_rel
  TTestResult r = pairedTTest({1, 2, 3, 4, 5}, {1.5, 1.5, 3.5, 3, 4});
  EXPECT_NEAR(r.t, 0.8846517369293826, 1e-12);
  EXPECT_DOUBLE_EQ(r.dof, 4.0);
  EXPECT_NEAR(r.p, 0.4263172079403687, 1e-12);
  r = pairedTTest({10, 12, 9, 14, 11, 13}, {9, 10, 9.5, 11, 10, 10.5});
  EXPECT_NEAR(r.t, 2.904737509655563, 1e-12);
  EXPECT_NEAR(r.p, 0.033604836673520426, 1e-12);
  // Every difference the same: p 0 (or 1 when it is 0); sizes must agree.
  EXPECT_EQ(pairedTTest({2, 3, 4}, {1, 2, 3}).p, 0.0);
  EXPECT_EQ(pairedTTest({2, 3, 4}, {2, 3, 4}).p, 1.0);
  EXPECT_THROW(pairedTTest({1, 2}, {1, 2, 3}), std::invalid_argument);
  EXPECT_THROW(pairedTTest({1}, {1}), std::invalid_argument);
}
