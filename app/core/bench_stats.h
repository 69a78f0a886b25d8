// The bench's arithmetic, pure and unit-tested: percentiles, per-pixel error classes, how a
// setting's runs aggregate (docs/design.md "plab bench --json output"), and the Pareto frontier.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace plab {

// Linear-interpolated percentile (q in [0, 1]) of `values`, which it sorts. 0 when empty.
double percentile(std::vector<double>& values, double q);

// Per-pixel error classes. Thresholds in texels (README "plab bench"):
inline constexpr double kMissTexels = 1.0;       // error > 1 texel: the answer is visibly elsewhere
inline constexpr double kOverUnderTexels = 0.05;  // |signed error| > 0.05 texel: over/undershoot

struct ErrorSummary {
    double p50 = 0.0, p99 = 0.0, max = 0.0;
    double missFraction = 0.0;        // error > kMissTexels
    double overshootFraction = 0.0;   // signed error > +kOverUnderTexels (beyond B)
    double undershootFraction = 0.0;  // signed error < -kOverUnderTexels (short of B)
    long long pixels = 0;
    long long undefinedPixels = 0;    // where B was not found (budget): left out of the stats
};

// The same error in screen pixels (core/screen_error.h) over the pixels where it is defined: B
// found and the footprint not singular.
struct PixelErrorSummary {
    double p50 = 0.0, p99 = 0.0, max = 0.0;
    long long pixels = 0;
    long long undefinedPixels = 0;  // B found but the footprint singular (silhouette): left out
};
PixelErrorSummary summarizePixelErrors(std::vector<double> errorsPx, long long undefinedPixels);

// `errors` and `signedErrors` per pixel where B exists (same length).
ErrorSummary summarizeErrors(std::vector<double> errors, const std::vector<double>& signedErrors,
                             long long undefinedPixels);

// What a SIMD machine pays per pixel when a group of pixels runs in lock step: every covered
// pixel charged with the most that any covered pixel of its group spent (fetches or iterations),
// averaged over the covered pixels; `values` row-major, width x height, NaN where not covered.
// Groups are groupW x groupH pixels from (0, 0) (measure/measure.cpp passes the frame in GL's
// row order, bottom row first, so that (0, 0) is where quads and llvmpipe's tiles start). A loop
// in a shader runs while any pixel of the group still needs it, so where the per-pixel mean is
// what a scalar machine pays, this is what llvmpipe (8 lanes with 256-bit vectors: two 2 x 2
// quads, 4 x 2) or a 32-lane GPU warp (eight quads, 8 x 4 here) pays. At least the mean; equal to
// it where each group's pixels agree. 0 when nothing is covered.
double groupMaxMean(const std::vector<double>& values, int width, int height, int groupW, int groupH);

struct FrontierCandidate {
    std::string technique;
    std::string settingKey;  // a stable text form of the setting, e.g. "max_steps=32"
    double p99 = 0.0;        // worst per-elevation p99 (texels)
    double timeRatio = 0.0;  // mean over elevations of time / flat's time
};

// The cheapest candidate at each accuracy level: sorted by time ratio ascending, a candidate is
// kept when its p99 is strictly below every cheaper kept one's (ties in time: the more accurate
// first). Returned in ascending time (so descending p99).
std::vector<FrontierCandidate> paretoFrontier(std::vector<FrontierCandidate> candidates);

}  // namespace plab
