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
