// Percentiles, error classes and the Pareto frontier of the accuracy-versus-time sweep.
#include "core/bench_stats.h"

#include <algorithm>
#include <cmath>

namespace plab {

double percentile(std::vector<double>& values, double q) {
    if (values.empty()) return 0.0;
    std::sort(values.begin(), values.end());
    const double pos = std::clamp(q, 0.0, 1.0) * double(values.size() - 1);
    const auto lo = size_t(std::floor(pos));
    const size_t hi = std::min(lo + 1, values.size() - 1);
    return values[lo] + (values[hi] - values[lo]) * (pos - double(lo));
}

PixelErrorSummary summarizePixelErrors(std::vector<double> errorsPx, long long undefinedPixels) {
    PixelErrorSummary s;
    s.pixels = (long long)errorsPx.size();
    s.undefinedPixels = undefinedPixels;
    if (errorsPx.empty()) return s;
    s.p50 = percentile(errorsPx, 0.5);
    s.p99 = percentile(errorsPx, 0.99);
    s.max = errorsPx.back();  // percentile sorted them
    return s;
}

ErrorSummary summarizeErrors(std::vector<double> errors, const std::vector<double>& signedErrors,
                             long long undefinedPixels) {
    ErrorSummary s;
    s.pixels = (long long)errors.size();
    s.undefinedPixels = undefinedPixels;
    if (errors.empty()) return s;
    long long miss = 0, over = 0, under = 0;
    for (size_t k = 0; k < errors.size(); ++k) {
        miss += errors[k] > kMissTexels;
        over += signedErrors[k] > kOverUnderTexels;
        under += signedErrors[k] < -kOverUnderTexels;
    }
    const double n = double(errors.size());
    s.missFraction = double(miss) / n;
    s.overshootFraction = double(over) / n;
    s.undershootFraction = double(under) / n;
    s.p50 = percentile(errors, 0.5);
    s.p99 = percentile(errors, 0.99);
    s.max = errors.back();  // sorted by percentile()
    return s;
}

double groupMaxMean(const std::vector<double>& values, int width, int height, int groupW, int groupH) {
    if (width <= 0 || height <= 0 || groupW <= 0 || groupH <= 0 || values.size() != size_t(width) * size_t(height))
        return 0.0;
    double sum = 0.0;
    long long covered = 0;
    for (int gy = 0; gy < height; gy += groupH)
        for (int gx = 0; gx < width; gx += groupW) {
            double most = -INFINITY;
            long long n = 0;
            for (int y = gy; y < std::min(gy + groupH, height); ++y)
                for (int x = gx; x < std::min(gx + groupW, width); ++x) {
                    const double v = values[size_t(y) * size_t(width) + size_t(x)];
                    if (std::isnan(v)) continue;
                    most = std::max(most, v);
                    ++n;
                }
            if (n == 0) continue;
            sum += most * double(n);
            covered += n;
        }
    return covered ? sum / double(covered) : 0.0;
}

std::vector<FrontierCandidate> paretoFrontier(std::vector<FrontierCandidate> candidates) {
    std::sort(candidates.begin(), candidates.end(), [](const FrontierCandidate& a, const FrontierCandidate& b) {
        return a.timeRatio != b.timeRatio ? a.timeRatio < b.timeRatio : a.p99 < b.p99;
    });
    std::vector<FrontierCandidate> frontier;
    double best = INFINITY;
    for (auto& c : candidates) {
        if (!std::isfinite(c.p99) || !std::isfinite(c.timeRatio)) continue;
        if (c.p99 < best) {
            best = c.p99;
            frontier.push_back(std::move(c));
        }
    }
    return frontier;
}

}  // namespace plab
