// The bench's pure arithmetic: percentiles, error classes and the Pareto frontier.
#include <cmath>

#include <gtest/gtest.h>

#include "core/bench_stats.h"

namespace plab {
namespace {

TEST(BenchStats, PercentileInterpolates) {
    std::vector<double> v{4, 1, 3, 2, 5};
    EXPECT_DOUBLE_EQ(percentile(v, 0.0), 1.0);
    EXPECT_DOUBLE_EQ(percentile(v, 0.5), 3.0);
    EXPECT_DOUBLE_EQ(percentile(v, 1.0), 5.0);
    EXPECT_DOUBLE_EQ(percentile(v, 0.125), 1.5);
    std::vector<double> empty;
    EXPECT_DOUBLE_EQ(percentile(empty, 0.5), 0.0);
}

// A 6 x 3 frame in 4 x 2 groups: groups (0,0) (4 x 2 pixels), (4,0) (2 x 2, cut by the frame's
// edge), (0,2) and (4,2) (one row each, cut). NaN: not covered, neither charged nor counted.
TEST(BenchStats, GroupMaxChargesEachCoveredPixelItsGroupsSlowest) {
    const double n = NAN;
    const std::vector<double> v{1, 2, 3, 9,   5, n,   // row 0
                                1, 1, n, 1,   7, n,   // row 1
                                2, 2, 2, 2,   n, n};  // row 2
    // group (0,0): 7 covered, max 9; (4,0): 2 covered, max 7; (0,2): 4 covered, max 2; (4,2): none.
    EXPECT_DOUBLE_EQ(groupMaxMean(v, 6, 3, 4, 2), (7 * 9.0 + 2 * 7.0 + 4 * 2.0) / 13.0);
    // 1 x 1 groups: the plain mean over covered pixels.
    double sum = 0;
    int covered = 0;
    for (double x : v)
        if (!std::isnan(x)) sum += x, ++covered;
    EXPECT_DOUBLE_EQ(groupMaxMean(v, 6, 3, 1, 1), sum / covered);
    // One group over everything: the frame's max.
    EXPECT_DOUBLE_EQ(groupMaxMean(v, 6, 3, 8, 4), 9.0);
    // Uniform values: no divergence, the mean whatever the groups.
    EXPECT_DOUBLE_EQ(groupMaxMean(std::vector<double>(12, 3.0), 4, 3, 4, 2), 3.0);
    // Nothing covered, a size that does not match, or empty groups: 0.
    EXPECT_DOUBLE_EQ(groupMaxMean(std::vector<double>(4, n), 2, 2, 4, 2), 0.0);
    EXPECT_DOUBLE_EQ(groupMaxMean(v, 5, 3, 4, 2), 0.0);
    EXPECT_DOUBLE_EQ(groupMaxMean(v, 6, 3, 0, 2), 0.0);
}

TEST(BenchStats, ErrorClassesUseTheDocumentedThresholds) {
    const ErrorSummary s = summarizeErrors({0.0, 0.04, 0.5, 2.0}, {0.0, -0.04, 0.5, -2.0}, 3);
    EXPECT_EQ(s.pixels, 4);
    EXPECT_EQ(s.undefinedPixels, 3);
    EXPECT_DOUBLE_EQ(s.missFraction, 0.25);        // 2.0 > 1 texel
    EXPECT_DOUBLE_EQ(s.overshootFraction, 0.25);   // +0.5
    EXPECT_DOUBLE_EQ(s.undershootFraction, 0.25);  // -2.0 (-0.04 is within 0.05)
    EXPECT_DOUBLE_EQ(s.max, 2.0);
}

// The summaries' p50 and p99 are those percentiles of the pixels' errors, max the largest: over
// 101 errors 0, 1, ..., 100 (shuffled) exactly 50, 99 and 100, in texels and in pixels alike.
TEST(BenchStats, SummariesReportTheFiftiethAndNinetyNinthPercentiles) {
    std::vector<double> errors, signedErrors;
    for (int k = 0; k <= 100; ++k) errors.push_back(double((k * 37) % 101));
    signedErrors.assign(errors.size(), 0.0);
    const ErrorSummary s = summarizeErrors(errors, signedErrors, 0);
    EXPECT_DOUBLE_EQ(s.p50, 50.0);
    EXPECT_DOUBLE_EQ(s.p99, 99.0);
    EXPECT_DOUBLE_EQ(s.max, 100.0);
    const PixelErrorSummary px = summarizePixelErrors(errors, 2);
    EXPECT_DOUBLE_EQ(px.p50, 50.0);
    EXPECT_DOUBLE_EQ(px.p99, 99.0);
    EXPECT_DOUBLE_EQ(px.max, 100.0);
    EXPECT_EQ(px.undefinedPixels, 2);
}

struct FrontierCase {
    const char* name;
    std::vector<FrontierCandidate> input;
    std::vector<std::string> expected;  // technique/setting of the frontier, ascending time
};

class Frontier : public testing::TestWithParam<FrontierCase> {};

TEST_P(Frontier, KeepsTheCheapestAtEachAccuracy) {
    const auto f = paretoFrontier(GetParam().input);
    std::vector<std::string> got;
    for (const auto& c : f) got.push_back(c.technique + "/" + c.settingKey);
    EXPECT_EQ(got, GetParam().expected);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, Frontier,
    testing::Values(
        FrontierCase{"empty", {}, {}},
        FrontierCase{"dominated_dropped",
                     {{"flat", "", 10, 1}, {"pom", "32", 1, 5}, {"steep", "32", 2, 6}, {"relief", "8", 0.5, 4}},
                     {"flat/", "relief/8"}},
        FrontierCase{"equal_time_more_accurate_wins",
                     {{"a", "1", 3, 2}, {"b", "1", 1, 2}, {"c", "1", 2, 3}},
                     {"b/1"}},
        FrontierCase{"equal_accuracy_cheaper_wins",
                     {{"a", "1", 1, 3}, {"b", "1", 1, 2}},
                     {"b/1"}},
        FrontierCase{"non_finite_ignored",
                     {{"a", "1", INFINITY, 1}, {"b", "1", 2, NAN}, {"c", "1", 2, 4}},
                     {"c/1"}},
        FrontierCase{"staircase",
                     {{"t", "8", 4, 2}, {"t", "16", 2, 3}, {"t", "32", 1, 5}, {"t", "64", 1.5, 9}},
                     {"t/8", "t/16", "t/32"}}),
    [](const testing::TestParamInfo<FrontierCase>& i) { return std::string(i.param.name); });

}  // namespace
}  // namespace plab
