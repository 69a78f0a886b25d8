// Tests of the exact hit B (core/exact_hit.h): analytic cases (planes, tilted planes, a step edge,
// the half-texel offset of texel centres), input handling and the work budget, long and grazing
// rays, huge uv, and random maps/rays against an independent long-double brute force.
// The brute force shares no code with the solver: its own wrap, bilinear, march and bisection.
#include "core/exact_hit.h"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace plab {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInfD = std::numeric_limits<double>::infinity();

// Deterministic randomness: splitmix64, no std:: distributions (their output is not portable).
struct Rng {
    uint64_t state;
    explicit Rng(uint64_t seed) : state(seed) {}
    uint64_t next() {
        uint64_t z = (state += 0x9e3779b97f4a7c15ull);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        return z ^ (z >> 31);
    }
    double uniform() { return double(next() >> 11) * 0x1.0p-53; }             // [0, 1)
    double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
    double logUniform(double lo, double hi) { return lo * std::pow(hi / lo, uniform()); }
    int integer(int lo, int hi) { return lo + int(next() % uint64_t(hi - lo + 1)); }  // [lo, hi]
};

HeightMap constantMap(int w, int h, float value) {
    return HeightMap(w, h, std::vector<float>(size_t(w) * size_t(h), value));
}

template <class F>
HeightMap mapFrom(int w, int h, F texel) {
    std::vector<float> t(size_t(w) * size_t(h));
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) t[size_t(j) * size_t(w) + size_t(i)] = float(texel(i, j));
    return HeightMap(w, h, std::move(t));
}

// Periodic value-noise fBm in [0, 1]: smooth at the texel scale for the coarse octaves.
HeightMap fbmMap(int w, int h, uint64_t seed, int octaves, int baseCells) {
    std::vector<double> acc(size_t(w) * size_t(h), 0.0);
    Rng rng(seed);
    double amp = 1.0, total = 0.0;
    for (int o = 0; o < octaves; ++o) {
        const int cells = baseCells << o;
        std::vector<double> lattice(size_t(cells) * size_t(cells));
        for (double& v : lattice) v = rng.uniform();
        for (int j = 0; j < h; ++j)
            for (int i = 0; i < w; ++i) {
                const double x = (i + 0.5) / w * cells, y = (j + 0.5) / h * cells;
                const int xi = int(std::floor(x)), yi = int(std::floor(y));
                double fx = x - xi, fy = y - yi;
                fx = fx * fx * (3 - 2 * fx), fy = fy * fy * (3 - 2 * fy);
                auto L = [&](int a, int b) {
                    return lattice[size_t((b % cells) * cells + (a % cells))];
                };
                const double v = (L(xi, yi) * (1 - fx) + L(xi + 1, yi) * fx) * (1 - fy) +
                                 (L(xi, yi + 1) * (1 - fx) + L(xi + 1, yi + 1) * fx) * fy;
                acc[size_t(j) * size_t(w) + size_t(i)] += amp * v;
            }
        total += amp;
        amp *= 0.5;
    }
    return mapFrom(w, h, [&](int i, int j) { return acc[size_t(j) * size_t(w) + size_t(i)] / total; });
}

glm::dvec3 eyeFrom(double azimuth, double ez) {
    const double sxy = std::sqrt(std::max(0.0, 1.0 - ez * ez));
    return {sxy * std::cos(azimuth), sxy * std::sin(azimuth), ez};
}

double texelDistance(glm::dvec2 a, glm::dvec2 b, const HeightMap& m) {
    return std::hypot((a.x - b.x) * m.width(), (a.y - b.y) * m.height());
}

// [SECTION] Independent brute force ---------------------------------------------------------------
// Its own long-double bilinear between texel centres ((i + .5)/W, (j + .5)/H), repeat or clamp.
struct Brute {
    const HeightMap& map;
    bool repeat;

    long double texel(long long i, long long j) const {
        const long long W = map.width(), H = map.height();
        if (repeat) {
            if (i < 0 || i >= W) i = ((i % W) + W) % W;
            if (j < 0 || j >= H) j = ((j % H) + H) % H;
        } else {
            i = i < 0 ? 0 : (i >= W ? W - 1 : i);
            j = j < 0 ? 0 : (j >= H ? H - 1 : j);
        }
        return map.texels()[size_t(j * W + i)];
    }
    long double height(long double u, long double v) const {
        const long double x = u * map.width() - 0.5L, y = v * map.height() - 0.5L;
        // floor, exact: the double cast only guesses (and avoids x87 rounding-mode switches).
        long long i = (long long)(double)x, j = (long long)(double)y;
        i -= x < (long double)i;
        j -= y < (long double)j;
        const long double fx = x - (long double)i, fy = y - (long double)j;
        const long double top = texel(i, j) + (texel(i + 1, j) - texel(i, j)) * fx;
        const long double bottom = texel(i, j + 1) + (texel(i + 1, j + 1) - texel(i, j + 1)) * fx;
        return top + (bottom - top) * fy;
    }
};

struct RayCase {
    glm::dvec2 To;
    glm::dvec3 E;
    double s, r;
};

std::string describe(const HeightMap& m, Wrap wrap, const RayCase& c) {
    char buf[320];
    std::snprintf(buf, sizeof buf, "map %dx%d %s To=(%.17g, %.17g) E=(%.17g, %.17g, %.17g) s=%.17g r=%.17g",
                  m.width(), m.height(), wrapName(wrap), c.To.x, c.To.y, c.E.x, c.E.y, c.E.z, c.s, c.r);
    return buf;
}

struct Verdict {
    bool ok = true;
    std::string why;
    double diffTexels = 0;  // |B_solver - B_brute| in texels
};

// Marches the ray in long double from the top of the map (nothing can be hit above the highest
// texel) down to the slab bottom with at least 1e5 steps (64 per crossed patch for long rays);
// a step that a Lipschitz bound cannot prove empty is bisected, down to 1e-15 of s, which finds
// the first crossing even where the ray clips a peak thinner than a step. Checks the solver's B:
// (1) on the ray, (2) on the surface, |s*(h(B) - r) - zB| within the rounding of double positions
// of that magnitude, (3) no earlier crossing: no march sample above zB lies below the relief by
// more than that, (4) the brute force's first crossing is within 1e-6 texels of B.
Verdict verify(const HeightMap& map, Wrap wrap, const RayCase& c, const ExactHit& hit) {
    Verdict v;
    auto fail = [&v](std::string why) { v.ok = false; v.why += why + "; "; };
    if (!hit.found()) {
        fail("not found, status " + std::to_string(int(hit.status)));
        return v;
    }
    const Brute brute{map, wrap == Wrap::Repeat};
    const long double W = map.width(), H = map.height();
    const glm::dvec3 En = c.E / glm::length(c.E);
    const long double dx = (long double)En.x / En.z, dy = (long double)En.y / En.z;
    const long double s = c.s, r = c.r;
    const long double zTop = s * (1 - r), zBot = -s * r;
    auto q = [&](long double z) {
        return z - s * (brute.height(c.To.x + z * dx, c.To.y + z * dy) - r);
    };
    const long double zB = hit.z;
    const long double travelToB = (zTop - zB) * (fabsl(dx) * W + fabsl(dy) * H);
    const long double magnitude = 1 + travelToB + fabsl(hit.uv.x) * W + fabsl(hit.uv.y) * H;
    // Double rounding of positions of this magnitude (in texels; |grad h| <= 1 per texel) and of
    // heights of order s.
    const long double tolQ = 64 * kEps * s * magnitude;
    const long double tolRay = 64 * kEps * magnitude;

    if (zB < zBot - 4 * kEps * s || zB > zTop + 4 * kEps * s) fail("z outside the slab");
    const long double ru = c.To.x + zB * dx, rv = c.To.y + zB * dy;
    const long double offRay = hypotl((hit.uv.x - ru) * W, (hit.uv.y - rv) * H);
    if (!(offRay <= tolRay)) fail("off the ray by " + std::to_string(double(offRay)) + " texels");
    const long double qB = zB - s * (brute.height(hit.uv.x, hit.uv.y) - r);
    if (!(fabsl(qB) <= tolQ)) fail("not on the surface: q = " + std::to_string(double(qB)));

    long double maxTexel = 0, minTexel = 1;
    for (float t : map.texels()) {
        maxTexel = std::max(maxTexel, (long double)t);
        minTexel = std::min(minTexel, (long double)t);
    }
    // |dh/dx| <= max - min per texel along each axis (bilinear), so q(z) is Lipschitz in z with
    // L = 1 + s * (max - min) * (|dx| W + |dy| H): a step whose end values exceed L * step / 2 on
    // average holds no crossing; any other step is subdivided. This catches the thin slivers where
    // the ray clips a peak between two samples, which a plain march steps over.
    const long double L = 1 + s * (maxTexel - minTexel) * (fabsl(dx) * W + fabsl(dy) * H);
    long long evaluations = 0;
    auto qCount = [&](long double z) { ++evaluations; return q(z); };
    // First z in [zLo, zHi) going down with q <= 0, given q(zHi) > 0; NaN if none.
    auto first = [&](auto&& self, long double zHi, long double qHi, long double zLo,
                     long double qLo) -> long double {
        if (qHi + qLo - L * (zHi - zLo) > 0 || evaluations > 50000000) return NAN;
        if (zHi - zLo <= 1e-15L * s) return qLo <= 0 ? zLo : NAN;
        const long double mid = 0.5L * (zHi + zLo), qm = qCount(mid);
        const long double upper = self(self, zHi, qHi, mid, qm);
        if (!std::isnan(upper)) return upper;
        if (qm <= 0) return mid;
        return self(self, mid, qm, zLo, qLo);
    };
    const long double zStart = std::min(zTop, s * (maxTexel - r));
    const long double travel = (zTop - zBot) * (fabsl(dx) * W + fabsl(dy) * H);
    const long double steps = std::max(1e5L, 64 * travel);
    const long double dz = s / steps;
    long double zPrev = zStart, qPrev = qCount(zStart);
    long double zRoot = qPrev <= 0 ? zStart : NAN;
    long double worstEarly = qPrev;
    for (long long k = 1; std::isnan(zRoot) || zPrev > zB; ++k) {
        const long double z = std::max(zBot, zStart - k * dz);
        const long double qz = qCount(z);
        if (z > zB) worstEarly = std::min(worstEarly, qz);
        if (std::isnan(zRoot) && qPrev > 0) zRoot = first(first, zPrev, qPrev, z, qz);
        zPrev = z;
        qPrev = qz;
        if (z <= zBot) break;
    }
    if (evaluations > 50000000) fail("brute force gave up");
    if (std::isnan(zRoot)) zRoot = zBot;  // q(zBot) <= 0 up to rounding: the slab bottom
    if (worstEarly < -tolQ)
        fail("the ray is below the relief before B: q = " + std::to_string(double(worstEarly)));
    const glm::dvec2 bruteUv(double(c.To.x + zRoot * dx), double(c.To.y + zRoot * dy));
    v.diffTexels = texelDistance(hit.uv, bruteUv, map);
    if (!(v.diffTexels <= 1e-6)) fail("differs from the brute force by " + std::to_string(v.diffTexels) + " texels");
    return v;
}

// [SECTION] Analytic cases ------------------------------------------------------------------------
struct PlaneCase {
    const char* name;
    int w, h;
    float value;
    Wrap wrap;
    glm::dvec2 To;
    glm::dvec3 E;
    double s, r;
};

TEST(ExactHitAnalytic, ConstantMapsHitThePlane) {
    const PlaneCase cases[] = {
        {"1x1 zero vertical", 1, 1, 0.0f, Wrap::Repeat, {0.3, 0.7}, {0, 0, 1}, 0.1, 0.0},
        {"1x1 one vertical", 1, 1, 1.0f, Wrap::Clamp, {0.3, 0.7}, {0, 0, 1}, 0.1, 0.0},
        {"1x1 half slanted", 1, 1, 0.5f, Wrap::Repeat, {-2.3, 5.1}, {0.6, -0.3, 0.5}, 0.2, 0.25},
        {"zero 4x4 r=1", 4, 4, 0.0f, Wrap::Clamp, {0.5, 0.5}, {0.3, 0.4, 0.2}, 0.05, 1.0},
        {"one 4x4 r=1 touches at entry", 4, 4, 1.0f, Wrap::Repeat, {0.1, 0.9}, {-0.7, 0.1, 0.3}, 0.05, 1.0},
        {"one 7x3 r=0 touches at entry", 7, 3, 1.0f, Wrap::Clamp, {0.4, 0.2}, {0.2, 0.9, 0.05}, 0.3, 0.0},
        {"0.37 7x3 grazing", 7, 3, 0.37f, Wrap::Repeat, {0.4, 0.2}, {0.2, 0.9, 1e-4}, 0.01, 0.5},
        {"0.37 3x7 clamp grazing", 3, 7, 0.37f, Wrap::Clamp, {1.4, -0.2}, {-0.9, 0.2, 1e-5}, 0.001, 0.1},
        {"zero 64x64 E.z 1e-7", 64, 64, 0.0f, Wrap::Repeat, {0.25, 0.75}, {0.8, 0.6, 1e-7}, 1e-6, 0.4},
        {"0.8 5x1 E.z 1e-7", 5, 1, 0.8f, Wrap::Clamp, {0.25, 0.75}, {-0.6, 0.8, 1e-7}, 1e-5, 0.9},
        {"max scale", 8, 8, 0.25f, Wrap::Repeat, {0.5, 0.5}, {0.1, 0.1, 0.9}, 10.0, 0.5},
    };
    for (const PlaneCase& c : cases) {
        SCOPED_TRACE(c.name);
        const HeightMap map = constantMap(c.w, c.h, c.value);
        const ExactHitSolver solver(map, c.wrap);
        const ExactHit hit = solver.intersect(c.To, c.E, c.s, c.r);
        ASSERT_TRUE(hit.found());
        const long double zB = (long double)c.s * ((long double)c.value - c.r);
        const long double dx = (long double)c.E.x / c.E.z, dy = (long double)c.E.y / c.E.z;
        const glm::dvec2 uvB(double(c.To.x + zB * dx), double(c.To.y + zB * dy));
        const double travel = double(fabsl(dx) * c.w + fabsl(dy) * c.h) * c.s;
        EXPECT_NEAR(hit.z, double(zB), 8 * kEps * c.s);
        EXPECT_LE(texelDistance(hit.uv, uvB, map), 64 * kEps * (1 + travel + 8 * c.w + 8 * c.h));
    }
}

// h affine in (x, y) = (u*W - .5, v*H - .5) inside the texel centres: h = ax*x + ay*y + h0 with
// texels exactly representable, so bilinear == affine there and B solves a linear equation.
struct TiltCase {
    const char* name;
    int w, h;
    double ax, ay, h0;
    Wrap wrap;
    glm::dvec2 To;
    glm::dvec3 E;
    double s, r;
};

TEST(ExactHitAnalytic, TiltedPlanesInsideTheTexelCentres) {
    const TiltCase cases[] = {
        {"ramp in u, rising ahead", 17, 3, 1.0 / 16, 0, 0, Wrap::Clamp, {0.4, 0.5}, {-0.6, 0.0, 0.8}, 0.2, 0.0},
        {"ramp in u, falling ahead", 17, 3, 1.0 / 16, 0, 0, Wrap::Repeat, {0.6, 0.5}, {0.5, 0.2, 0.6}, 0.2, 1.0},
        {"ramp in v, non-square", 4, 9, 0, 1.0 / 8, 0, Wrap::Clamp, {0.5, 0.3}, {0.1, -0.5, 0.7}, 0.3, 0.5},
        {"affine both, grazing", 9, 9, 1.0 / 32, 2.0 / 32, 0.125, Wrap::Repeat, {0.5, 0.55}, {-0.3, -0.4, 1e-2}, 0.002, 0.2},
        {"affine both, steep scale", 9, 5, 1.0 / 16, 1.0 / 8, 0, Wrap::Clamp, {0.45, 0.55}, {0.2, -0.1, 0.97}, 2.0, 0.3},
    };
    for (const TiltCase& c : cases) {
        SCOPED_TRACE(c.name);
        const HeightMap map = mapFrom(c.w, c.h, [&](int i, int j) { return c.ax * i + c.ay * j + c.h0; });
        for (float t : map.texels()) ASSERT_EQ(double(t), std::ldexp(std::round(std::ldexp(double(t), 20)), -20));
        const ExactHitSolver solver(map, c.wrap);
        const ExactHit hit = solver.intersect(c.To, c.E, c.s, c.r);
        ASSERT_TRUE(hit.found());
        const double dX = c.E.x / c.E.z * c.w, dY = c.E.y / c.E.z * c.h;  // texels per unit z
        const double xTo = c.To.x * c.w - 0.5, yTo = c.To.y * c.h - 0.5;
        // z = s*(ax*(xTo + z dX) + ay*(yTo + z dY) + h0 - r)
        const double zB = c.s * (c.ax * xTo + c.ay * yTo + c.h0 - c.r) / (1 - c.s * (c.ax * dX + c.ay * dY));
        // The case is valid only if the ray from the slab top to B stays where bilinear = affine.
        for (double z : {c.s * (1 - c.r), zB}) {
            ASSERT_GE(xTo + z * dX, 0.0);
            ASSERT_LE(xTo + z * dX, c.w - 1.0);
            ASSERT_GE(yTo + z * dY, 0.0);
            ASSERT_LE(yTo + z * dY, c.h - 1.0);
        }
        EXPECT_NEAR(hit.z, zB, 1e-14 * c.s);
        const glm::dvec2 uvB = c.To + zB * glm::dvec2(c.E.x / c.E.z, c.E.y / c.E.z);
        EXPECT_LT(texelDistance(hit.uv, uvB, map), 1e-11);
    }
}

// 0 on the left half, 1 on the right: h ramps from 0 at texel centre 3 (x = 3) to 1 at centre 4.
struct StepCase {
    const char* name;
    Wrap wrap;
    double uTo;
    glm::dvec3 E;
    double s, r;
};

TEST(ExactHitAnalytic, StepEdgeHitsTheRampBetweenTexelCentres) {
    const StepCase cases[] = {
        {"ramp, clamp", Wrap::Clamp, 0.25, {-0.8, 0.0, 0.6}, 0.1, 0.0},
        {"ramp, repeat, r=1", Wrap::Repeat, 0.3, {-0.7, 0.3, 0.5}, 0.05, 1.0},
        {"ramp, grazing", Wrap::Clamp, 0.45, {-0.6, 0.8, 1e-3}, 1e-4, 0.5},
        {"floor before the ramp", Wrap::Clamp, 0.1, {-0.1, 0.0, 0.99}, 0.2, 0.3},
        {"above the plateau: touch at entry", Wrap::Clamp, 0.7, {0.3, 0.1, 0.9}, 0.1, 0.6},
    };
    const HeightMap map = mapFrom(8, 2, [](int i, int) { return i < 4 ? 0.0 : 1.0; });
    for (const StepCase& c : cases) {
        SCOPED_TRACE(c.name);
        const ExactHitSolver solver(map, c.wrap);
        const glm::dvec2 To(c.uTo, 0.5);
        const ExactHit hit = solver.intersect(To, c.E, c.s, c.r);
        ASSERT_TRUE(hit.found());
        // Expected, piecewise: x(z) = xTo + z dX; h = clamp(x - 3, 0, 1) over x in [0, 7].
        const double dX = c.E.x / c.E.z * 8, xTo = c.uTo * 8 - 0.5, z0 = c.s * (1 - c.r);
        ASSERT_GE(xTo + z0 * dX, 0.0);
        double zB;
        if (xTo + z0 * dX >= 4) {
            zB = z0;  // starts on the plateau top
        } else {
            ASSERT_LE(dX, 0.0);  // the ray moves toward the ramp (+x) while descending
            const double zRamp = c.s * (xTo - 3 - c.r) / (1 - c.s * dX);
            const double xRamp = xTo + zRamp * dX;
            zB = xRamp >= 3 ? zRamp : -c.s * c.r;  // else it reaches the floor first
            ASSERT_LE(xTo - c.s * c.r * dX, 7.0);
        }
        EXPECT_NEAR(hit.z, zB, 1e-14 * c.s);
        const glm::dvec2 uvB = To + zB * glm::dvec2(c.E.x / c.E.z, c.E.y / c.E.z);
        EXPECT_LT(texelDistance(hit.uv, uvB, map), 1e-11);
    }
}

// Texels [[0, 1], [0, 1]]: centres at u = .25 (h = 0) and .75 (h = 1). Worked by hand; a solver
// that put the centres at u = 0 and .5 gets every one of these wrong.
TEST(ExactHitAnalytic, HalfTexelOffsetOfTexelCentres) {
    struct Case {
        const char* name;
        Wrap wrap;
        glm::dvec2 To;
        glm::dvec3 E;
        double s, r;
        glm::dvec2 uvB;
        double zB;
    };
    const Case cases[] = {
        // h(.5) = .5 midway between the centres (no offset: h(.5) = 1).
        {"vertical", Wrap::Repeat, {0.5, 0.3}, {0, 0, 1}, 1.0, 0.0, {0.5, 0.3}, 0.5},
        // p(z) = (.25 + z, .5) from u = 1.25 (the wrapped trough) down the slope h = 2 - 2z of
        // [.75, 1.25]: z = 2/3 (no offset: 1/2).
        {"repeat slope", Wrap::Repeat, {0.25, 0.5}, {1, 0, 1}, 1.0, 0.0, {0.25 + 2.0 / 3, 0.5}, 2.0 / 3},
        // p(z) = (1 - z, .5) from u = 0 (clamped floor) up the slope h = 1.5 - 2z of [.25, .75]:
        // z = 1/2 (no offset: 2/3).
        {"clamp slope", Wrap::Clamp, {1.0, 0.5}, {-1, 0, 1}, 1.0, 0.0, {0.5, 0.5}, 0.5},
        // r = 1, s = .5, p(z) = (.5 - z, .5): z = .5*(h - 1) with h = 2(u - .25) = .5 - 2z, so
        // z = -1/8 at u = .625 (no offset: h(.5) = 1, a touch at the entry z = 0).
        {"clamp slope r=1", Wrap::Clamp, {0.5, 0.5}, {-1, 0, 1}, 0.5, 1.0, {0.625, 0.5}, -0.125},
    };
    const HeightMap map(2, 2, {0.0f, 1.0f, 0.0f, 1.0f});
    for (const Case& c : cases) {
        SCOPED_TRACE(c.name);
        const ExactHitSolver solver(map, c.wrap);
        const ExactHit hit = solver.intersect(c.To, c.E, c.s, c.r);
        ASSERT_TRUE(hit.found());
        EXPECT_NEAR(hit.z, c.zB, 1e-15);
        EXPECT_NEAR(hit.uv.x, c.uvB.x, 1e-15);
        EXPECT_NEAR(hit.uv.y, c.uvB.y, 1e-15);
    }
}

// [SECTION] Input handling and budget -------------------------------------------------------------
TEST(ExactHitInput, RefusesWhatHasNoFrontFacingAnswer) {
    struct Case {
        const char* name;
        glm::dvec2 To;
        glm::dvec3 E;
        double s, r;
    };
    const Case cases[] = {
        {"E.z = 0", {0.5, 0.5}, {1, 0, 0}, 0.1, 0.5},
        {"E.z < 0", {0.5, 0.5}, {0.1, 0.2, -0.5}, 0.1, 0.5},
        {"-0 E.z", {0.5, 0.5}, {0.1, 0.2, -0.0}, 0.1, 0.5},
        {"zero E", {0.5, 0.5}, {0, 0, 0}, 0.1, 0.5},
        {"NaN E", {0.5, 0.5}, {kNaN, 0, 1}, 0.1, 0.5},
        {"inf E", {0.5, 0.5}, {0, 0, kInfD}, 0.1, 0.5},
        {"NaN To", {kNaN, 0.5}, {0, 0, 1}, 0.1, 0.5},
        {"inf To", {0.5, -kInfD}, {0, 0, 1}, 0.1, 0.5},
        {"NaN s", {0.5, 0.5}, {0, 0, 1}, kNaN, 0.5},
        {"inf s", {0.5, 0.5}, {0, 0, 1}, kInfD, 0.5},
        {"NaN r", {0.5, 0.5}, {0, 0, 1}, 0.1, kNaN},
    };
    const HeightMap map = fbmMap(16, 16, 7, 3, 2);
    for (Wrap wrap : {Wrap::Repeat, Wrap::Clamp}) {
        const ExactHitSolver solver(map, wrap);
        for (const Case& c : cases) {
            SCOPED_TRACE(c.name);
            const ExactHit hit = solver.intersect(c.To, c.E, c.s, c.r);
            EXPECT_EQ(hit.status, ExactStatus::NotFrontFacing);
            EXPECT_FALSE(hit.found());
        }
    }
}

TEST(ExactHitInput, ZeroScaleIsToAndRangesClamp) {
    const HeightMap map = fbmMap(16, 8, 3, 3, 2);
    const ExactHitSolver solver(map, Wrap::Repeat);
    const glm::dvec2 To(0.3, 0.6);
    const glm::dvec3 E(0.3, -0.2, 0.5);
    for (double s : {0.0, -0.0, -1.0, -1e300}) {
        const ExactHit hit = solver.intersect(To, E, s, 0.5);
        ASSERT_TRUE(hit.found());
        EXPECT_EQ(hit.uv, To);
        EXPECT_EQ(hit.z, 0.0);
        EXPECT_EQ(hit.work, 0);
    }
    auto same = [&](double s1, double r1, double s2, double r2) {
        const ExactHit a = solver.intersect(To, E, s1, r1), b = solver.intersect(To, E, s2, r2);
        ASSERT_TRUE(a.found() && b.found());
        EXPECT_EQ(a.uv, b.uv);
        EXPECT_EQ(a.z, b.z);
    };
    same(25.0, 0.5, 10.0, 0.5);
    same(0.1, -3.0, 0.1, 0.0);
    same(0.1, 7.0, 0.1, 1.0);
    // The scale of E does not matter (normalised inside, without overflow).
    const ExactHit unit = solver.intersect(To, E, 0.1, 0.5);
    for (double k : {1e-200, 1e-5, 3.0, 1e200}) {
        const ExactHit scaled = solver.intersect(To, E * k, 0.1, 0.5);
        ASSERT_TRUE(scaled.found());
        EXPECT_NEAR(scaled.z, unit.z, 1e-15);
        EXPECT_LT(texelDistance(scaled.uv, unit.uv, map), 1e-12);
    }
}

TEST(ExactHitInput, EmptyMapThrows) {
    const HeightMap empty;
    EXPECT_THROW(ExactHitSolver(empty, Wrap::Repeat), std::invalid_argument);
}

TEST(ExactHitBudget, StopsExactlyAtTheBudget) {
    // Low hills and one high texel: the ray comes down from the top through many nodes.
    HeightMap map = fbmMap(64, 64, 11, 5, 2);
    for (float& t : map.texels()) t *= 0.3f;
    map.texels()[64 * 10 + 20] = 1.0f;
    for (Wrap wrap : {Wrap::Repeat, Wrap::Clamp}) {
        const ExactHitSolver solver(map, wrap);
        const glm::dvec2 To(0.4, 0.45);
        const glm::dvec3 E = eyeFrom(0.7, 1e-3);
        const ExactHit full = solver.intersect(To, E, 0.05, 1.0);
        ASSERT_TRUE(full.found());
        ASSERT_GT(full.work, 10);
        ExactHitOptions options;
        options.workBudget = full.work;
        const ExactHit exact = solver.intersect(To, E, 0.05, 1.0, options);
        ASSERT_TRUE(exact.found());
        EXPECT_EQ(exact.uv, full.uv);
        EXPECT_EQ(exact.work, full.work);
        options.workBudget = full.work - 1;
        const ExactHit shortOf = solver.intersect(To, E, 0.05, 1.0, options);
        EXPECT_EQ(shortOf.status, ExactStatus::BudgetReached);
        EXPECT_EQ(shortOf.work, full.work - 1);
        options.workBudget = 0;
        EXPECT_EQ(solver.intersect(To, E, 0.05, 1.0, options).status, ExactStatus::BudgetReached);
    }
    // A ray crossing more than 2^52 patches is refused up front.
    const ExactHitSolver solver(map, Wrap::Repeat);
    const ExactHit far = solver.intersect({0.5, 0.5}, {1, 0, 1e-300}, 10.0, 0.0);
    EXPECT_EQ(far.status, ExactStatus::BudgetReached);
    EXPECT_EQ(far.work, 0);
}

// [SECTION] Long rays, grazing rays, huge uv -------------------------------------------------------
// A flat channel at h = .25 through a map of 1s: nothing in the pyramid can be skipped along it,
// so the walk tests every one of millions of patches; B is the channel floor, analytically.
TEST(ExactHitLongRays, MillionsOfPatchesKeepTheirPrecision) {
    constexpr int kSize = 1024;
    const double s = 0.01, r = 0.3, zB = s * (0.25 - r);
    struct Case {
        const char* name;
        glm::dvec2 To;
        glm::dvec3 E;
        bool diagonal;
    };
    const double ez = 4e-6, exy = std::sqrt(1 - ez * ez);
    const Case cases[] = {
        // Row channel: texel rows 500 and 501, the ray along +u in patch row 500.
        {"row channel", {0.3, 501.0 / kSize}, {-exy, 0.0, ez}, false},
        // Diagonal channel |i - j| <= 2 (mod 1024), the ray along +u+v half a texel off it.
        {"diagonal channel", {(300.75 + 0.5) / kSize, (300.25 + 0.5) / kSize}, {-exy / std::sqrt(2.0), -exy / std::sqrt(2.0), ez}, true},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.name);
        const HeightMap map = mapFrom(kSize, kSize, [&](int i, int j) {
            if (!c.diagonal) return (j == 500 || j == 501) ? 0.25 : 1.0;
            const int d = ((i - j) % kSize + kSize + kSize / 2) % kSize - kSize / 2;
            return std::abs(d) <= 2 ? 0.25 : 1.0;
        });
        const ExactHitSolver solver(map, Wrap::Repeat);
        const ExactHit hit = solver.intersect(c.To, c.E, s, r);
        ASSERT_TRUE(hit.found()) << int(hit.status);
        const glm::dvec2 d(c.E.x / c.E.z, c.E.y / c.E.z);
        const double patches = (s * (1 - r) - zB) * (std::abs(d.x) + std::abs(d.y)) * kSize;
        EXPECT_GT(patches, 1.5e6);
        EXPECT_GT(hit.work, int64_t(patches));  // it really walked them
        EXPECT_NEAR(hit.z, zB, 1e-15);
        EXPECT_LT(texelDistance(hit.uv, c.To + zB * d, map), 1e-6);
        std::cout << "[ exact    ] " << c.name << ": " << patches << " patches crossed, work "
                  << hit.work << ", error " << texelDistance(hit.uv, c.To + zB * d, map)
                  << " texels\n";
    }
}

// Under clamp, every patch beyond the last texel centre is the same strip: a grazing ray flying
// out of the map crosses it in O(1) work rather than patch by patch.
TEST(ExactHitLongRays, ClampStripsOutsideTheMapAreOneCell) {
    const HeightMap map = mapFrom(7, 3, [](int i, int j) { return i == 6 ? 0.375 : 0.1 * j + 0.05 * i; });
    const ExactHitSolver solver(map, Wrap::Clamp);
    const double s = 0.5, r = 0.2, zB = s * (0.375 - r);
    // From the slab top (u = 5e5 - 4e5) to B (u = 4e5) the ray stays right of the last centre.
    const glm::dvec2 To(5e5, 0.4);
    const glm::dvec3 E(-std::sqrt(1 - 1e-12), 0.0, 1e-6);
    const ExactHit hit = solver.intersect(To, E, s, r);
    ASSERT_TRUE(hit.found());
    EXPECT_NEAR(hit.z, zB, 1e-15);
    const glm::dvec2 uvB = To + zB * glm::dvec2(E.x / E.z, 0.0);
    EXPECT_LT(texelDistance(hit.uv, uvB, map), 1e-6);
    EXPECT_LT(hit.work, 100);
    // Absurdly far outside, straight down: the edge column's bilinear in v (v = .4: y = .7).
    const double hLeft = 0.7 * double(0.1f), hRight = 0.375;
    for (const auto& [u, h] : {std::pair{1e15, hRight}, std::pair{-1e300, hLeft}, std::pair{1e300, hRight}}) {
        const ExactHit down = solver.intersect({u, 0.4}, {0, 0, 1}, s, r);
        ASSERT_TRUE(down.found());
        EXPECT_NEAR(down.z, s * (h - r), 1e-15);
        EXPECT_EQ(down.uv.x, u);
        EXPECT_NEAR(down.uv.y, 0.4, 1e-15);
    }
}

// To + N tiles under repeat walks the very same relative numbers: B moves by exactly N, up to
// the rounding of the output uv (tolerance: 2 ulp of N per axis, in texels). The input is first
// rounded like To + N (To' = fl(To + N) - N, exact) so both rays are the same ray.
TEST(ExactHitHugeUv, WholeTileOffsetsMoveBByTheOffset) {
    const HeightMap map = fbmMap(64, 48, 5, 5, 2);
    const ExactHitSolver solver(map, Wrap::Repeat);
    Rng rng(99);
    for (double N : {65536.0, -65536.0, 1e6, -999999.0}) {
        const double tol = 2 * std::ldexp(kEps, std::ilogb(std::abs(N)) + 1) * std::hypot(64.0, 48.0);
        double worst = 0;
        for (int k = 0; k < 200; ++k) {
            const glm::dvec2 To0(rng.uniform(-1, 2), rng.uniform(-1, 2));
            const glm::dvec2 shifted = To0 + glm::dvec2(N, N);
            const glm::dvec2 To = shifted - glm::dvec2(N, N);
            const glm::dvec3 E = eyeFrom(rng.uniform(0, 6.283), rng.logUniform(1e-4, 1));
            const double s = rng.logUniform(1e-3, 0.3), r = rng.uniform();
            const ExactHit a = solver.intersect(To, E, s, r), b = solver.intersect(shifted, E, s, r);
            ASSERT_TRUE(a.found() && b.found());
            EXPECT_EQ(a.z, b.z);
            const double diff = texelDistance(a.uv, b.uv - glm::dvec2(N, N), map);
            EXPECT_LE(diff, tol);
            worst = std::max(worst, diff);
            // And the shifted ray is right in its own right (brute force on a sample of them).
            if (k % 8 == 0) {
                const Verdict v = verify(map, Wrap::Repeat, {shifted, E, s, r}, b);
                EXPECT_TRUE(v.ok) << v.why << describe(map, Wrap::Repeat, {shifted, E, s, r});
            }
        }
        std::cout << "[ exact    ] offset " << N << " tiles: worst shift error " << worst
                  << " texels (tolerance " << tol << ")\n";
    }
}

// [SECTION] Random maps and rays against the brute force -------------------------------------------
struct RandomWorld {
    std::vector<HeightMap> maps;
    explicit RandomWorld(uint64_t seed) {
        Rng rng(seed);
        const int sizes[][2] = {{1, 1}, {2, 2}, {7, 3}, {3, 7}, {5, 1}, {1, 6}, {16, 16}, {33, 17}, {64, 48}};
        for (const auto& wh : sizes) {
            const int w = wh[0], h = wh[1];
            maps.push_back(fbmMap(w, h, rng.next(), 4, 1));                                         // smooth
            maps.push_back(mapFrom(w, h, [&](int, int) { return rng.uniform(); }));                 // white noise
            maps.push_back(mapFrom(w, h, [&](int, int) { return std::floor(rng.uniform() * 4) / 3; }));  // terraces
            maps.push_back(mapFrom(w, h, [&](int, int) { return 0.02 * rng.uniform(); }));          // low
        }
    }
};

RayCase randomRay(Rng& rng, const HeightMap& map, Wrap wrap) {
    RayCase c;
    const double range = wrap == Wrap::Repeat ? 3.0 : 1.5;
    c.To = {rng.uniform(-range, 1 + range), rng.uniform(-range, 1 + range)};
    const double pick = rng.uniform();
    double ez = pick < 0.05 ? rng.logUniform(1e-7, 1e-5) : (pick < 0.1 ? 1.0 : rng.logUniform(1e-4, 1.0));
    double az = rng.uniform(0, 6.283185307179586);
    if (rng.uniform() < 0.1) az = 1.5707963267948966 * rng.integer(0, 3);  // axis-aligned
    c.E = eyeFrom(az, ez);
    if (rng.uniform() < 0.3) c.E *= rng.logUniform(1e-3, 1e3);  // not normalised
    const double rp = rng.uniform();
    c.r = rp < 0.2 ? 0.0 : (rp < 0.4 ? 1.0 : rng.uniform());
    c.s = rng.logUniform(1e-3, 1.0);
    // At most ~2000 patches crossed, so the brute force's steps resolve every patch finely.
    const double perS = (std::abs(c.E.x) * map.width() + std::abs(c.E.y) * map.height()) / c.E.z;
    c.s = std::min(c.s, 2000.0 / std::max(perS, 1e-300));
    return c;
}

struct Stats {
    int rays = 0, failures = 0, over1e6 = 0;
    double worstDiff = 0;
    std::string worstCase;
};

Stats runRandom(uint64_t seed, int rays, int threads) {
    const RandomWorld world(seed);
    std::vector<Stats> partial(static_cast<size_t>(threads));
    auto work = [&](int tid) {
        Stats& st = partial[size_t(tid)];
        Rng rng(seed * 1000003 + uint64_t(tid));
        std::vector<ExactHitSolver> solvers;
        for (const HeightMap& m : world.maps) {
            solvers.emplace_back(m, Wrap::Repeat);
            solvers.emplace_back(m, Wrap::Clamp);
        }
        for (int k = tid; k < rays; k += threads) {
            const ExactHitSolver& solver = solvers[size_t(rng.integer(0, int(solvers.size()) - 1))];
            const RayCase c = randomRay(rng, solver.map(), solver.wrap());
            const ExactHit hit = solver.intersect(c.To, c.E, c.s, c.r);
            const Verdict v = verify(solver.map(), solver.wrap(), c, hit);
            ++st.rays;
            if (!v.ok) {
                if (++st.failures <= 5)
                    ADD_FAILURE() << v.why << describe(solver.map(), solver.wrap(), c);
            }
            if (v.diffTexels > 1e-6) ++st.over1e6;
            if (v.diffTexels > st.worstDiff) {
                st.worstDiff = v.diffTexels;
                st.worstCase = describe(solver.map(), solver.wrap(), c);
            }
        }
    };
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t) pool.emplace_back(work, t);
    for (std::thread& t : pool) t.join();
    Stats all;
    for (const Stats& st : partial) {
        all.rays += st.rays, all.failures += st.failures, all.over1e6 += st.over1e6;
        if (st.worstDiff >= all.worstDiff) all.worstDiff = st.worstDiff, all.worstCase = st.worstCase;
    }
    return all;
}

void report(const char* what, const Stats& st) {
    std::cout << "[ exact    ] " << what << ": " << st.rays << " rays, " << st.failures
              << " failures, worst |B - brute force| = " << st.worstDiff << " texels, "
              << st.over1e6 << " rays over 1e-6 texels\n"
              << "[ exact    ] worst: " << st.worstCase << "\n";
}

TEST(ExactHitBruteForce, TwoThousandRandomRays) {
    const Stats st = runRandom(2024, 2000, 2);
    report("random", st);
    EXPECT_EQ(st.failures, 0);
    EXPECT_EQ(st.rays, 2000);
}

// E.z down to 1e-7 on a smooth map, s small enough that the ray crosses ~1000 patches.
TEST(ExactHitBruteForce, GrazingRays) {
    const HeightMap map = fbmMap(64, 64, 17, 5, 2);
    for (Wrap wrap : {Wrap::Repeat, Wrap::Clamp}) {
        const ExactHitSolver solver(map, wrap);
        Rng rng(5);
        for (double ez : {1e-3, 1e-5, 1e-6, 1e-7}) {
            for (int k = 0; k < 8; ++k) {
                RayCase c;
                c.To = {rng.uniform(0.1, 0.9), rng.uniform(0.1, 0.9)};
                c.E = eyeFrom(rng.uniform(0, 6.283), ez);
                c.r = rng.uniform();
                c.s = 1000.0 * ez / 64.0;
                const ExactHit hit = solver.intersect(c.To, c.E, c.s, c.r);
                const Verdict v = verify(map, wrap, c, hit);
                EXPECT_TRUE(v.ok) << v.why << describe(map, wrap, c);
                EXPECT_LT(v.diffTexels, 1e-6) << describe(map, wrap, c);
            }
        }
    }
}

TEST(ExactHitStress, TenThousandRays) {
    const Stats st = runRandom(77, 10000, 2);
    report("stress", st);
    EXPECT_EQ(st.failures, 0);
    EXPECT_EQ(st.rays, 10000);
}

// [SECTION] Benchmark (measures, asserts only correctness) ----------------------------------------
TEST(ExactHitBenchmark, GrazingRaysOnSmooth1024Map) {
    const HeightMap map = fbmMap(1024, 1024, 1234, 6, 4);
    for (Wrap wrap : {Wrap::Repeat, Wrap::Clamp}) {
        const ExactHitSolver solver(map, wrap);
        for (double s : {0.05, 0.1}) {
            Rng rng(42);
            constexpr int kRays = 2000;
            std::vector<RayCase> rays;
            for (int k = 0; k < kRays; ++k)
                rays.push_back({{rng.uniform(), rng.uniform()}, eyeFrom(rng.uniform(0, 6.283), 1e-3), s, 1.0});
            int64_t work = 0;
            int found = 0;
            const auto start = std::chrono::steady_clock::now();
            for (const RayCase& c : rays) {
                const ExactHit hit = solver.intersect(c.To, c.E, c.s, c.r);
                found += hit.found();
                work += hit.work;
            }
            const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
            EXPECT_EQ(found, kRays);
            std::cout << "[ exact    ] 1024^2 fBm " << wrapName(wrap) << ", E.z = 1e-3, s = " << s
                      << ", r = 1: " << us / kRays << " us per exact hit, " << double(work) / kRays
                      << " work units per ray\n";
        }
    }
}

}  // namespace
}  // namespace plab
