// Heat maps of the float targets and the per-pixel error field (core/heat_map.h).
#include "core/heat_map.h"

#include <algorithm>
#include <cmath>

#include <glm/glm.hpp>

#include "core/probe.h"

namespace plab {

namespace {
bool surfaceAt(const Image& uvTo, int x, int y) {
    return std::isfinite(uvTo.at(x, y, 0)) && std::isfinite(uvTo.at(x, y, 2)) && std::isfinite(uvTo.at(x, y, 3));
}
}  // namespace

ExactField exactField(const Image& uvTo, const Image& eyeSteps, const ExactHitSolver& solver, double heightScale,
                      double referencePlane, int stride) {
    ExactField f;
    f.width = uvTo.width;
    f.height = uvTo.height;
    f.stride = std::max(stride, 1);
    f.gridWidth = (f.width + f.stride - 1) / f.stride;
    f.gridHeight = (f.height + f.stride - 1) / f.stride;
    f.hits.resize(size_t(f.gridWidth) * size_t(f.gridHeight));
    for (int gy = 0; gy < f.gridHeight; ++gy)
        for (int gx = 0; gx < f.gridWidth; ++gx) {
            const int x = gx * f.stride, y = gy * f.stride;
            if (!surfaceAt(uvTo, x, y)) continue;  // default: NotFrontFacing
            const glm::dvec2 To(uvTo.at(x, y, 2), uvTo.at(x, y, 3));
            const glm::dvec3 E(eyeSteps.at(x, y, 0), eyeSteps.at(x, y, 1), eyeSteps.at(x, y, 2));
            f.hits[size_t(gy) * f.gridWidth + gx] = solver.intersect(To, E, heightScale, referencePlane);
        }
    return f;
}

ErrorField errorField(const Image& uvTo, const Image& eyeSteps, const ExactField& exact, int mapWidth, int mapHeight) {
    ErrorField f;
    f.width = uvTo.width;
    f.height = uvTo.height;
    const size_t n = size_t(f.width) * size_t(f.height);
    f.error.assign(n, NAN);
    f.signedError.assign(n, NAN);
    if (exact.width != f.width || exact.height != f.height) return f;
    for (int y = 0; y < f.height; ++y)
        for (int x = 0; x < f.width; ++x) {
            if (!surfaceAt(uvTo, x, y)) continue;
            const int sx = (x / exact.stride) * exact.stride, sy = (y / exact.stride) * exact.stride;
            const ExactHit& b = exact.hits[size_t(sy / exact.stride) * exact.gridWidth + size_t(sx / exact.stride)];
            if (!b.found() || !surfaceAt(uvTo, sx, sy)) {
                ++f.undefined;
                continue;
            }
            // The sample pixel's answer stands for its cell, so error and B belong to one fragment.
            const glm::dvec2 uv(uvTo.at(sx, sy, 0), uvTo.at(sx, sy, 1));
            const glm::dvec3 E(eyeSteps.at(sx, sy, 0), eyeSteps.at(sx, sy, 1), eyeSteps.at(sx, sy, 2));
            const size_t i = size_t(y) * f.width + x;
            f.error[i] = float(errorTexels(uv, b.uv, mapWidth, mapHeight));
            f.signedError[i] = float(signedErrorTexels(uv, b.uv, E, mapWidth, mapHeight));
            ++f.pixels;
        }
    return f;
}

glm::vec3 heatColour(double x) {
    // Piecewise-linear through five stops; perceptually ordered dark -> bright -> hot.
    static const glm::vec3 kStops[] = {{0.19f, 0.07f, 0.23f}, {0.16f, 0.55f, 0.92f}, {0.20f, 0.85f, 0.35f},
                                       {0.97f, 0.82f, 0.19f}, {0.85f, 0.10f, 0.05f}};
    const double t = std::clamp(std::isfinite(x) ? x : 0.0, 0.0, 1.0) * 4.0;
    const int i = std::min(int(t), 3);
    return glm::mix(kStops[i], kStops[i + 1], float(t - i));
}

HeatMapImage buildHeatMap(const Image& eyeSteps, const ErrorField* errors, const HeatMapOptions& options) {
    HeatMapImage out;
    const int w = eyeSteps.width, h = eyeSteps.height;
    out.rgba = Image(w, h, 4);
    const bool error = options.kind == HeatMapKind::Error;
    if (error && (!errors || errors->width != w || errors->height != h)) return out;
    std::vector<float> values(size_t(w) * size_t(h), NAN);
    std::vector<char> surface(values.size(), 0);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const size_t i = size_t(y) * w + x;
            surface[i] = std::isfinite(eyeSteps.at(x, y, 2)) ? 1 : 0;
            if (!surface[i]) continue;
            values[i] = error ? errors->error[i] : eyeSteps.at(x, y, 3);
            if (std::isfinite(values[i]))
                out.dataMax = std::max(out.dataMax, double(values[i]));
        }
    out.legendMin = 0.0;
    out.legendMax = options.legendMax > 0.0 ? options.legendMax : std::max(out.dataMax, 1.0);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const size_t i = size_t(y) * w + x;
            if (!surface[i]) continue;  // transparent
            glm::vec3 c(0.5f);
            if (std::isfinite(values[i])) {
                c = heatColour((double(values[i]) - out.legendMin) / (out.legendMax - out.legendMin));
                ++out.pixels;
            } else {
                ++out.undefined;
            }
            out.rgba.at(x, y, 0) = c.r;
            out.rgba.at(x, y, 1) = c.g;
            out.rgba.at(x, y, 2) = c.b;
            out.rgba.at(x, y, 3) = options.alpha;
        }
    return out;
}

}  // namespace plab
