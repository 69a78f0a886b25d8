// Error in screen pixels (core/screen_error.h).
#include "core/screen_error.h"

#include <cmath>

#include <glm/glm.hpp>

namespace plab {
namespace {

bool coveredAt(const Image& uvTo, int x, int y) {
    return x >= 0 && y >= 0 && x < uvTo.width && y < uvTo.height && !std::isnan(uvTo.at(x, y, 2)) &&
           !std::isnan(uvTo.at(x, y, 0));
}

glm::dvec2 toAt(const Image& uvTo, int x, int y) { return {uvTo.at(x, y, 2), uvTo.at(x, y, 3)}; }

// ∂To along one screen axis (dx, dy one of (1, 0), (0, 1)).
std::optional<glm::dvec2> derivative(const Image& uvTo, int x, int y, int dx, int dy) {
    const bool back = coveredAt(uvTo, x - dx, y - dy), ahead = coveredAt(uvTo, x + dx, y + dy);
    if (back && ahead) return 0.5 * (toAt(uvTo, x + dx, y + dy) - toAt(uvTo, x - dx, y - dy));
    if (ahead) return toAt(uvTo, x + dx, y + dy) - toAt(uvTo, x, y);
    if (back) return toAt(uvTo, x, y) - toAt(uvTo, x - dx, y - dy);
    return std::nullopt;
}

}  // namespace

std::optional<glm::dmat2> footprintAt(const Image& uvTo, int x, int y) {
    if (uvTo.channels < 4 || !coveredAt(uvTo, x, y)) return std::nullopt;
    const auto ddx = derivative(uvTo, x, y, 1, 0), ddy = derivative(uvTo, x, y, 0, 1);
    if (!ddx || !ddy) return std::nullopt;
    return glm::dmat2(*ddx, *ddy);  // columns: ∂To/∂x, ∂To/∂y
}

std::optional<double> errorPixels(const glm::dmat2& J, glm::dvec2 deltaUv) {
    const double det = glm::determinant(J);
    const double norm2 = J[0][0] * J[0][0] + J[0][1] * J[0][1] + J[1][0] * J[1][0] + J[1][1] * J[1][1];
    if (!std::isfinite(det) || !std::isfinite(norm2) || !(norm2 > 0.0) || !(std::abs(det) > kSingularFootprint * norm2))
        return std::nullopt;
    const glm::dvec2 px = glm::inverse(J) * deltaUv;
    const double e = glm::length(px);
    if (!std::isfinite(e)) return std::nullopt;
    return e;
}

}  // namespace plab
