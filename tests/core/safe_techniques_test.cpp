// The structure-based techniques (cone, distance, maxmip) and their builders, against brute force
// and the exact hit (core/exact_hit.h) as the oracle: maxmip equals B wherever its cap is not
// reached; cone steps never leave the first solid they enter (the relaxed-cone property); sphere
// tracing never passes the first hit. Rays from an integer hash, the same on every library.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>

#include <gtest/gtest.h>

#include "core/cone_map.h"
#include "core/distance_volume.h"
#include "core/exact_hit.h"
#include "core/generators.h"
#include "core/max_pyramid.h"
#include "core/technique.h"
#include "hash_rng.h"

namespace plab::test {
namespace {

HeightMap makeMap(const char* generator, int w, int h) {
    GeneratorSpec g;
    g.name = generator;
    g.width = w;
    g.height = h;
    return generateHeightMap(g);
}

// A random front-facing eye vector with elevation in [minDeg, 89] degrees.
glm::vec3 randomEye(HashRng& rng, double minDeg) {
    const double el = (minDeg + (89.0 - minDeg) * rng.next()) * M_PI / 180.0, az = 2.0 * M_PI * rng.next();
    return glm::vec3(float(std::cos(el) * std::cos(az)), float(std::cos(el) * std::sin(az)), float(std::sin(el)));
}

double texels(glm::dvec2 a, glm::dvec2 b, const HeightMap& m) {
    return std::hypot((a.x - b.x) * m.width(), (a.y - b.y) * m.height());
}

// q(t) = ray height - relief height at descent t below the slab top, in double (> 0: above).
double above(const HeightMap& map, Wrap wrap, glm::vec2 To, glm::vec3 E, double s, double r, double t) {
    const double z = s * (1.0 - r) - t;
    const double u = To.x + z * E.x / E.z, v = To.y + z * E.y / E.z;
    return z - s * (map.sample(u, v, wrap) - r);
}

// Descent of a recorded sample (u, v, z) below the slab top.
double descent(glm::vec3 sample, double s, double r) { return s * (1.0 - r) - double(sample.z); }

// ---- max pyramid -------------------------------------------------------------------------------
TEST(MaxPyramid, LevelsHalveRoundingUpAndBoundEachPatchAboveAndBelow) {
    for (Wrap wrap : {Wrap::Repeat, Wrap::Clamp})
        for (auto [w, h] : {std::pair{24, 10}, std::pair{1, 1}, std::pair{16, 16}, std::pair{7, 3}, std::pair{257, 5}, std::pair{1, 40}}) {
            const HeightMap map = makeMap("noise", w, h);
            const MaxPyramid p(map, wrap);
            const int cw = wrap == Wrap::Repeat ? w : w + 1, ch = wrap == Wrap::Repeat ? h : h + 1;
            ASSERT_EQ(p.level(0).width, cw);
            ASSERT_EQ(p.level(0).height, ch);
            for (int k = 1; k < p.levelCount(); ++k) {
                EXPECT_EQ(p.level(k).width, (p.level(k - 1).width + 1) / 2);
                EXPECT_EQ(p.level(k).height, (p.level(k - 1).height + 1) / 2);
            }
            EXPECT_EQ(p.level(p.levelCount() - 1).width, 1);
            EXPECT_EQ(p.level(p.levelCount() - 1).height, 1);
            // The flat layout maxmip.glsl derives without a table: level k is ((cells - 1) >> k) + 1
            // a side and starts where the level before it ends.
            int64_t first = 0;
            for (int k = 0; k < p.levelCount(); ++k) {
                EXPECT_EQ(p.level(k).width, ((cw - 1) >> k) + 1);
                EXPECT_EQ(p.level(k).height, ((ch - 1) >> k) + 1);
                EXPECT_EQ(p.level(k).first, first);
                first += int64_t(p.level(k).width) * p.level(k).height;
            }
            EXPECT_EQ(p.texelCount(), first);
            // GL's floor-halving mip chain of the padded base holds every level.
            for (int k = 0; k < p.levelCount(); ++k) {
                EXPECT_LE(p.level(k).width, std::max(1, p.paddedWidth() >> k));
                EXPECT_LE(p.level(k).height, std::max(1, p.paddedHeight() >> k));
            }
            EXPECT_EQ(p.levelCount() - 1, int(std::log2(std::max(p.paddedWidth(), p.paddedHeight()))));
            // Level 0 is the max of the patch's four corners: the bilinear patch never exceeds it.
            HashRng rng{uint64_t(w * 131 + h)};
            for (int n = 0; n < 400; ++n) {
                const double u = rng.next() * 1.2 - 0.1, v = rng.next() * 1.2 - 0.1;
                const double x = u * w - 0.5, y = v * h - 0.5;
                int cx = int(std::floor(x)), cy = int(std::floor(y));
                if (wrap == Wrap::Repeat) {
                    cx = (cx % w + w) % w;
                    cy = (cy % h + h) % h;
                } else {
                    cx = std::clamp(cx, -1, w - 1) + 1;
                    cy = std::clamp(cy, -1, h - 1) + 1;
                }
                EXPECT_LE(map.sample(u, v, wrap), double(p.level(0).at(cx, cy)) + 1e-7);
                // and never goes below its min
                EXPECT_GE(map.sample(u, v, wrap), double(p.level(0).minAt(cx, cy)) - 1e-7);
            }
            // Each coarser node is the max and the min of its (up to) four children.
            for (int k = 1; k < p.levelCount(); ++k) {
                const MaxPyramid::Level &fine = p.level(k - 1), &coarse = p.level(k);
                for (int y = 0; y < coarse.height; ++y)
                    for (int x = 0; x < coarse.width; ++x) {
                        float hi = 0.0f, lo = 1.0f;
                        for (int dy = 0; dy < 2; ++dy)
                            for (int dx = 0; dx < 2; ++dx)
                                if (2 * x + dx < fine.width && 2 * y + dy < fine.height) {
                                    hi = std::max(hi, fine.at(2 * x + dx, 2 * y + dy));
                                    lo = std::min(lo, fine.minAt(2 * x + dx, 2 * y + dy));
                                }
                        ASSERT_EQ(coarse.at(x, y), hi) << "level " << k << " node " << x << "," << y;
                        ASSERT_EQ(coarse.minAt(x, y), lo) << "level " << k << " node " << x << "," << y;
                    }
            }
        }
}

// ---- maxmip --------------------------------------------------------------------------------------
// Every generator the presets use, square, non-square and 1x1, both wraps, random rays down to 3 deg.
// The power-of-two sides of different lengths (64x16, 8x128, 2x1) take the power-of-two walk under
// repeat, whose level starts are closed-form for level <= min(log2 W, log2 H) (plabMaxmipPow2Base).
TEST(Maxmip, EqualsTheExactHitWhereverTheCapIsNotReached) {
    int rays = 0, capped = 0;
    double worst = 0.0;
    for (const GeneratorInfo& gen : generators())
        for (auto [w, h] : {std::pair{64, 64}, std::pair{40, 24}, std::pair{1, 1}, std::pair{64, 16}, std::pair{8, 128},
                            std::pair{2, 1}})
            for (Wrap wrap : {Wrap::Repeat, Wrap::Clamp}) {
                const HeightMap map = makeMap(gen.name, w, h);
                const ExactHitSolver exact(map, wrap);
                TechniqueSettings s;
                s.kind = TechniqueKind::Maxmip;
                s.maxmipSteps = 1024;
                const TechniqueResources res = techniqueResources(s, map, wrap);
                HashRng rng{uint64_t(w * 7 + h) ^ uint64_t(wrap == Wrap::Repeat ? 1 : 2) ^ std::hash<std::string>{}(gen.name)};
                for (int n = 0; n < 300; ++n) {
                    s.heightScale = float(0.01 + 0.12 * rng.next());
                    s.referencePlane = float(rng.next());
                    const glm::vec2 To(float(rng.next() * 3.0 - 1.0), float(rng.next() * 3.0 - 1.0));
                    const glm::vec3 E = randomEye(rng, 3.0);
                    const ExactHit b = exact.intersect(To, E, s.heightScale, s.referencePlane);
                    const TechniqueResult m = runTechnique(s, map, wrap, To, E, res);
                    ASSERT_LE(m.steps, stepCap(s));
                    ASSERT_TRUE(std::isfinite(m.uv.x) && std::isfinite(m.uv.y));
                    ++rays;
                    if (m.capReached) {
                        ++capped;
                        continue;
                    }
                    ASSERT_TRUE(b.found()) << gen.name;
                    const double e = texels(glm::dvec2(m.uv), b.uv, map);
                    worst = std::max(worst, e);
                    // Float traversal of the same patches: B to float rounding of uv = To + z*dir.
                    EXPECT_LE(e, 1e-3) << gen.name << " " << w << "x" << h << " ray " << n;
                }
            }
    std::printf("[maxmip] %d rays, cap reached on %d (%.3f%%), worst %.2e texels\n", rays, capped,
                100.0 * capped / rays, worst);
    EXPECT_LE(capped, rays / 100);  // the cap is meant for pathological rays, not these
}

TEST(Maxmip, UnusableEyeOrFlatSlabGivesToWithinTheCap) {
    const HeightMap map = makeMap("bumps", 16, 16);
    TechniqueSettings s;
    s.kind = TechniqueKind::Maxmip;
    const TechniqueResources res = techniqueResources(s, map, Wrap::Repeat);
    for (glm::vec3 E : {glm::vec3(0, 0, 0), glm::vec3(1, 0, 0), glm::vec3(0.5f, 0, -0.8f), glm::vec3(NAN, 0, 1)}) {
        const TechniqueResult r = runTechnique(s, map, Wrap::Repeat, {0.3f, 0.7f}, E, res);
        EXPECT_EQ(r.uv, glm::vec2(0.3f, 0.7f));
        EXPECT_EQ(r.steps, 0);
    }
    s.heightScale = 0.0f;
    EXPECT_EQ(runTechnique(s, map, Wrap::Repeat, {0.3f, 0.7f}, {0.3f, 0.1f, 0.9f}, res).uv, glm::vec2(0.3f, 0.7f));
}

// ---- cone ----------------------------------------------------------------------------------------
TEST(ConeMap, MeetsTheBruteForceMinimumWithinTheSlackOnEveryCell) {
    for (Wrap wrap : {Wrap::Repeat, Wrap::Clamp})
        for (auto [gen, w, h] : {std::tuple{"noise", 16, 16}, std::tuple{"bricks", 24, 10}, std::tuple{"pillars", 16, 16},
                                 std::tuple{"steps", 20, 12}, std::tuple{"bumps", 16, 16}, std::tuple{"constant", 8, 8},
                                 std::tuple{"sine", 17, 9}, std::tuple{"noise", 1, 1}, std::tuple{"bumps", 3, 1},
                                 std::tuple{"sine", 40, 33}}) {
            const HeightMap map = makeMap(gen, w, h);
            const ConeMap cones(map, wrap, MaxPyramid(map, wrap));
            const std::vector<float> brute = ConeMap::bruteForce(map, wrap);
            for (int ay = 0; ay < cones.height(); ++ay)
                for (int ax = 0; ax < cones.width(); ++ax) {
                    // Within the search slack below the exact minimum, never above it (float
                    // rounding of either side allowed for).
                    const double exact = brute[size_t(ay) * size_t(cones.width()) + size_t(ax)];
                    ASSERT_LE(cones.at(ax, ay), exact) << gen << " cell " << ax << "," << ay;
                    ASSERT_GE(cones.at(ax, ay), exact / (1.0 + kConeSearchSlack) * (1.0 - 1e-6))
                        << gen << " cell " << ax << "," << ay;
                    ASSERT_GT(cones.at(ax, ay), 0.0f);
                }
        }
}

// The guarantee itself (core/cone_map.h), checked against the definition rather than the
// builder's own bound: for apexes a sampled over each patch P (corners, edge midpoints, centre)
// and points X sampled inside every patch of the tiles around, no X where the relief rises above
// h(a) and falls along X - a (an exit) lies inside P's cone: |X - a| >= c(P) * (h(X) - h(a)).
// Smooth maps at a size where the gradient-spread bound widens the cones, both wraps.
TEST(ConeMap, NoSampledExitLiesInsideACone) {
    struct Case {
        const char* gen;
        const char* key;
        double value;
    };
    long checked = 0;
    for (Wrap wrap : {Wrap::Repeat, Wrap::Clamp})
        for (Case c : {Case{"sine", "frequency_u", 1}, Case{"noise", "octaves", 1}, Case{"bumps", "count", 1}}) {
            GeneratorSpec g;
            g.name = c.gen;
            g.width = g.height = 32;
            g.params[c.key] = c.value;
            const HeightMap map = generateHeightMap(g);
            const int W = map.width(), H = map.height();
            const ConeMap cones(map, wrap, MaxPyramid(map, wrap));
            // Height and gradient (per uv) at texel-centre coordinates (x, y) inside a patch.
            auto at = [&](double x, double y, double& gu, double& gv) {
                const double fx = std::floor(x), fy = std::floor(y), a = x - fx, b = y - fy;
                const auto i = int64_t(fx), j = int64_t(fy);
                const double h00 = map.texel(i, j, wrap), h10 = map.texel(i + 1, j, wrap);
                const double h01 = map.texel(i, j + 1, wrap), h11 = map.texel(i + 1, j + 1, wrap);
                gu = ((h10 - h00) * (1 - b) + (h11 - h01) * b) * W;
                gv = ((h01 - h00) * (1 - a) + (h11 - h10) * a) * H;
                return (h00 * (1 - a) + h10 * a) * (1 - b) + (h01 * (1 - a) + h11 * a) * b;
            };
            struct Sample {
                double u, v, h, gu, gv;
            };
            std::vector<Sample> xs;  // X: 2x2 points inside every patch of the map
            for (int j = 0; j < (wrap == Wrap::Repeat ? H : H - 1); ++j)
                for (int i = 0; i < (wrap == Wrap::Repeat ? W : W - 1); ++i)
                    for (double oy : {0.25, 0.75})
                        for (double ox : {0.25, 0.75}) {
                            Sample x{(i + ox + 0.5) / W, (j + oy + 0.5) / H, 0, 0, 0};
                            x.h = at(i + ox, j + oy, x.gu, x.gv);
                            xs.push_back(x);
                        }
            const int reach = wrap == Wrap::Repeat ? 1 : 0;
            // Cells whose patch is bounded: all under repeat; under clamp not the outer strips.
            const int first = wrap == Wrap::Repeat ? 0 : 1;
            for (int cy = first; cy < cones.height() - first; ++cy)
                for (int cx = first; cx < cones.width() - first; ++cx) {
                    const double ratio = cones.at(cx, cy);
                    // Texel-centre coordinates of the patch's low corner (core/max_pyramid.h layout).
                    const int i0 = wrap == Wrap::Repeat ? cx : cx - 1, j0 = wrap == Wrap::Repeat ? cy : cy - 1;
                    for (double ay : {0.0, 0.5, 1.0})
                        for (double ax : {0.0, 0.5, 1.0}) {
                            double unused0, unused1;
                            const double au = (i0 + ax + 0.5) / W, av = (j0 + ay + 0.5) / H;
                            const double ah = at(i0 + ax, j0 + ay, unused0, unused1);
                            for (int ty = -reach; ty <= reach; ++ty)
                                for (int tx = -reach; tx <= reach; ++tx)
                                    for (const Sample& x : xs) {
                                        const double du = x.u + tx - au, dv = x.v + ty - av;
                                        const double dist2 = du * du + dv * dv;
                                        if (dist2 >= ratio * ratio) continue;  // rise <= 1: outside
                                        const double rise = x.h - ah;
                                        const double slope = x.gu * du + x.gv * dv;
                                        if (rise <= 0.0 || slope >= -1e-9 * std::sqrt((x.gu * x.gu + x.gv * x.gv) * dist2))
                                            continue;
                                        ++checked;
                                        ASSERT_GE(std::sqrt(dist2), ratio * rise * (1.0 - 1e-6))
                                            << c.gen << (wrap == Wrap::Repeat ? " repeat" : " clamp") << " cell "
                                            << cx << "," << cy << ": an exit inside the cone";
                                    }
                        }
                }
        }
    std::printf("[cone map] %ld sampled exits near apexes checked\n", checked);
    EXPECT_GT(checked, 10000);
}

// Relaxed cones may end a step inside the first solid the ray meets, never past where it leaves
// it: every cone step beyond B must have stayed on or below the relief all the way from B.
TEST(Cone, NeverStepsPastTheFirstSolidAndRefinesToTheExactHit) {
    int rays = 0, refined = 0, accurate = 0;
    for (Wrap wrap : {Wrap::Repeat, Wrap::Clamp})
        for (auto [gen, w, h] : {std::tuple{"bricks", 32, 32}, std::tuple{"pillars", 24, 10}, std::tuple{"noise", 32, 32},
                                 std::tuple{"spikes", 16, 16}}) {
            const HeightMap map = makeMap(gen, w, h);
            const ExactHitSolver exact(map, wrap);
            TechniqueSettings s;
            s.kind = TechniqueKind::Cone;
            s.coneSteps = 64;
            s.refineSteps = 0;
            const TechniqueResources res = techniqueResources(s, map, wrap);
            HashRng rng{uint64_t(w * 31 + h + (wrap == Wrap::Repeat ? 0 : 7))};
            for (int n = 0; n < 150; ++n) {
                s.heightScale = float(0.02 + 0.1 * rng.next());
                s.referencePlane = float(rng.next());
                const glm::vec2 To(float(rng.next()), float(rng.next()));
                const glm::vec3 E = randomEye(rng, 5.0);
                const ExactHit b = exact.intersect(To, E, s.heightScale, s.referencePlane);
                ASSERT_TRUE(b.found());
                const double sd = s.heightScale, rd = s.referencePlane;
                const double tB = sd * (1.0 - rd) - b.z;
                s.refineSteps = 0;
                const TechniqueResult r = runTechnique(s, map, wrap, To, E, res, true);
                ++rays;
                for (const glm::vec3& p : r.samples) {
                    const double t = descent(p, sd, rd);
                    if (t <= tB + 1e-6 * sd) continue;
                    for (int k = 1; k <= 512; ++k) {
                        const double tk = tB + (t - tB) * k / 512.0;
                        ASSERT_LE(above(map, wrap, To, E, sd, rd, tk), 1e-5 * sd)
                            << gen << " ray " << n << ": a cone step left the first solid";
                    }
                }
                // With refinement the answer converges on B.
                s.refineSteps = 24;
                const TechniqueResult f = runTechnique(s, map, wrap, To, E, res);
                const double e = texels(glm::dvec2(f.uv), b.uv, map);
                if (f.steps < stepCap(s)) {
                    ++refined;
                    if (e <= 0.05) ++accurate;  // else a near miss stopped the steps (cone.glsl)
                }
            }
        }
    std::printf("[cone] %d rays checked, %d ended within the cap, %d of them within 0.05 texels of B\n", rays,
                refined, accurate);
    EXPECT_GE(refined, rays * 9 / 10);
    EXPECT_GE(accurate, refined * 95 / 100);
}

// ---- distance ------------------------------------------------------------------------------------
// A rigorous lower bound on the true distance D(p) from p = (u, v, level w) to the solid {w' <= h}
// (z scaled by s), independent of the volume's code: the min over fine cells F (1/sub texel, their
// edges on texel centres, so h is bilinear on each and its sup is at a corner) of the distance to
// F's column up to sup_F h. Every solid point lies in such a column, so FineBound <= D; every
// column's top is attained in F, so D <= FineBound + (F's diagonal). For clamp, p inside [0, 1]^2
// (the nearest solid point then lies over the texel-centre box the cells cover).
struct FineBound {
    struct Cell {
        double u0, u1, v0, v1, top;
    };
    std::vector<Cell> cells;
    double s = 0;
    bool repeat = false;
    double diagonal = 0;  // of a cell, uv

    FineBound(const HeightMap& map, Wrap wrap, double heightScale, int sub)
        : s(heightScale), repeat(wrap == Wrap::Repeat) {
        const int W = map.width(), H = map.height();
        for (int y = 0; y < H * sub; ++y)
            for (int x = 0; x < W * sub; ++x) {
                const double t0 = -0.5 + double(x) / sub, t1 = -0.5 + double(x + 1) / sub;
                const double r0 = -0.5 + double(y) / sub, r1 = -0.5 + double(y + 1) / sub;
                double top = 0;
                for (double tx : {t0, t1})
                    for (double ty : {r0, r1})
                        top = std::max(top, map.sample((tx + 0.5) / W, (ty + 0.5) / H, wrap));
                cells.push_back({(t0 + 0.5) / W, (t1 + 0.5) / W, (r0 + 0.5) / H, (r1 + 0.5) / H, top});
            }
        diagonal = std::hypot(1.0 / (sub * W), 1.0 / (sub * H));
    }
    double operator()(glm::dvec3 p) const {
        double best = s * std::max(p.z, 0.0);  // the floor w' = 0 is solid
        const int reach = repeat ? 1 + int(std::floor(best)) : 0;
        const double u = repeat ? p.x - std::floor(p.x) : p.x, v = repeat ? p.y - std::floor(p.y) : p.y;
        for (int ty = -reach; ty <= reach; ++ty)
            for (int tx = -reach; tx <= reach; ++tx)
                for (const Cell& c : cells) {
                    const double gu = std::max({0.0, c.u0 + tx - u, u - (c.u1 + tx)});
                    const double gv = std::max({0.0, c.v0 + ty - v, v - (c.v1 + ty)});
                    const double dz = s * std::max(0.0, p.z - c.top);
                    best = std::min(best, std::sqrt(gu * gu + gv * gv + dz * dz));
                }
        return best;
    }
};

struct VolumeCase {
    const char* generator;
    int w, h;
};
// Smooth, spiky (isolated full-height texels), discontinuous (terraces, pillars), anisotropic
// (W != H) and odd sizes.
const VolumeCase kVolumeCases[] = {
    {"bumps", 16, 16}, {"pillars", 24, 10}, {"spikes", 12, 20}, {"steps", 16, 8}, {"noise", 9, 7}};

// The voxels are the exact transform of the sampled function (brute force over every column and
// periodic image), at the map's resolution and on a coarser grid, for height scales whose reach
// stays in the tile and spans several tiles.
TEST(DistanceVolume, IsTheExactTransformOfItsSamples) {
    for (Wrap wrap : {Wrap::Repeat, Wrap::Clamp})
        for (const VolumeCase& vc : kVolumeCases) {
            const HeightMap map = makeMap(vc.generator, vc.w, vc.h);
            for (float s : {0.1f, 1.5f})
                for (glm::ivec3 size : {DistanceVolume::sizeFor({vc.w, vc.h}, 5),
                                        glm::ivec3((vc.w + 1) / 2, (vc.h + 2) / 3, 3)}) {
                    const DistanceVolume vol(map, wrap, size, s);
                    ASSERT_EQ(vol.size(), size);
                    for (int k = 0; k < size.z; ++k)
                        for (int j = 0; j < size.y; ++j)
                            for (int i = 0; i < size.x; ++i) {
                                const glm::dvec3 p((i + 0.5) / size.x, (j + 0.5) / size.y,
                                                   (k + 0.5) / size.z);
                                const double brute = DistanceVolume::bruteForce(map, wrap, size, s, p);
                                ASSERT_NEAR(vol.at(i, j, k), brute, 2e-7 * s)
                                    << vc.generator << " " << wrapName(wrap) << " s " << s << " grid "
                                    << size.x << "x" << size.y << "x" << size.z << " voxel " << i << "," << j
                                    << "," << k;
                            }
                }
        }
}

// At every voxel centre: G - offset() <= D, checked against FineBound <= D (with quarter-texel cells
// FineBound >= D - hd, so a correct volume always passes); G >= 0; G <= D, checked against
// FineBound + its cell diagonal >= D (sound, not sufficient); and G >= D - 2 delta, not uselessly
// loose (D >= FineBound). Prints the mean slack of the bound trilinear(G) - offset() in texels.
TEST(DistanceVolume, BoundsTheTrueDistanceAndIsNotLoose) {
    for (Wrap wrap : {Wrap::Repeat, Wrap::Clamp})
        for (const VolumeCase& vc : kVolumeCases) {
            const HeightMap map = makeMap(vc.generator, vc.w, vc.h);
            const float s = 0.1f;
            const FineBound fine(map, wrap, s, 4);
            for (glm::ivec3 size :
                 {DistanceVolume::sizeFor({vc.w, vc.h}, 6), glm::ivec3((vc.w + 1) / 2, (vc.h + 1) / 2, 4)}) {
                const DistanceVolume vol(map, wrap, size, s);
                ASSERT_LE(fine.diagonal, vol.halfDiagonal());
                const double delta = vol.sampleHalfDiagonal(), texel = 1.0 / std::max(vc.w, vc.h);
                double slack = 0;
                for (int k = 0; k < size.z; ++k)
                    for (int j = 0; j < size.y; ++j)
                        for (int i = 0; i < size.x; ++i) {
                            const glm::dvec3 p((i + 0.5) / size.x, (j + 0.5) / size.y, (k + 0.5) / size.z);
                            const double g = vol.at(i, j, k), lower = fine(p);
                            ASSERT_GE(g, 0.0);
                            ASSERT_LE(g - vol.offset(), lower + 1e-7)
                                << vc.generator << " " << wrapName(wrap) << " voxel " << i << "," << j << ","
                                << k;
                            ASSERT_LE(g, lower + fine.diagonal + 1e-7)
                                << vc.generator << " " << wrapName(wrap) << " voxel " << i << "," << j << ","
                                << k;
                            ASSERT_GE(g, lower - 2.0 * delta - 1e-7)
                                << vc.generator << " " << wrapName(wrap) << " voxel " << i << "," << j << ","
                                << k;
                            slack += lower - (g - vol.offset());
                        }
                std::printf(
                    "[distance volume] %-7s %2dx%-2d %-6s grid %2dx%-2dx%d: mean slack of the bound %.2f "
                    "texels "
                    "(offset %.2f)\n",
                    vc.generator, vc.w, vc.h, wrapName(wrap), size.x, size.y, size.z,
                    slack / (size.x * size.y * size.z) / texel, vol.offset() / texel);
            }
        }
}

// Trilinear filtering (the twin's sampleDistanceF, which the GPU matches) between voxel centres,
// beyond the top and bottom layers and, for repeat, beyond the tile: trilinear(G) - offset() <=
// dist(p, S') by brute force at p itself (the Jensen step, exact), and dist(p, S') <= D(p),
// checked against FineBound + its cell diagonal (sound; within a quarter of a texel sufficient).
TEST(DistanceVolume, TrilinearSamplesStayBelowTheDistance) {
    int points = 0;
    for (Wrap wrap : {Wrap::Repeat, Wrap::Clamp})
        for (const VolumeCase& vc : kVolumeCases) {
            const HeightMap map = makeMap(vc.generator, vc.w, vc.h);
            const float s = 0.1f;
            const FineBound fine(map, wrap, s, 8);
            const DistanceVolume vol(map, wrap, 6, s);
            HashRng rng{uint64_t(vc.w * 31 + vc.h + (wrap == Wrap::Repeat ? 0 : 7))};
            for (int n = 0; n < 300; ++n) {
                const bool repeat = wrap == Wrap::Repeat;
                const glm::dvec3 p(repeat ? -1.0 + 3.0 * rng.next() : rng.next(),
                                   repeat ? -1.0 + 3.0 * rng.next() : rng.next(), -0.05 + 1.1 * rng.next());
                const double sampled = double(sampleDistanceF(vol, glm::vec3(p))) - vol.offset();
                const double lb = DistanceVolume::bruteForce(map, wrap, vol.size(), s, p);
                ASSERT_LE(sampled, lb + 1e-6 * s) << vc.generator << " " << wrapName(wrap) << " point " << n;
                ASSERT_LE(lb, fine(p) + fine.diagonal + 1e-9)
                    << vc.generator << " " << wrapName(wrap) << " point " << n;
                ++points;
            }
        }
    std::printf("[distance volume] %d trilinear samples checked\n", points);
}

// W x H x layers up to the caps (GL's least 3D texture side, the byte budget), halved beyond.
TEST(DistanceVolume, SizeIsTheMapsUpToTheCaps) {
    EXPECT_EQ(DistanceVolume::sizeFor({256, 256}, 16), glm::ivec3(256, 256, 16));
    EXPECT_EQ(DistanceVolume::sizeFor({640, 200}, 32), glm::ivec3(640, 200, 32));
    EXPECT_EQ(DistanceVolume::sizeFor({1024, 1024}, 32), glm::ivec3(1024, 1024, 32));
    EXPECT_EQ(DistanceVolume::sizeFor({1024, 1024}, 64), glm::ivec3(512, 512, 64));
    EXPECT_EQ(DistanceVolume::sizeFor({4096, 16}, 4), glm::ivec3(2048, 8, 4));
    EXPECT_EQ(DistanceVolume::sizeFor({4095, 4095}, 16), glm::ivec3(1024, 1024, 16));
    for (glm::ivec2 m : {glm::ivec2(4096, 4096), glm::ivec2(3000, 1), glm::ivec2(1, 1)})
        for (int layers : {1, 16, 256}) {
            const glm::ivec3 n = DistanceVolume::sizeFor(m, layers);
            EXPECT_LE(n.x, DistanceVolume::kMaxSide);
            EXPECT_LE(n.y, DistanceVolume::kMaxSide);
            EXPECT_LE(size_t(n.x) * size_t(n.y) * size_t(n.z) * sizeof(float), DistanceVolume::kMaxBytes);
            EXPECT_EQ(n.z, layers);
        }
}

TEST(Distance, SphereTracingNeverPassesTheFirstHit) {
    int rays = 0;
    for (Wrap wrap : {Wrap::Repeat, Wrap::Clamp})
        for (auto [gen, w, h] :
             {std::tuple{"bumps", 32, 32}, std::tuple{"pillars", 24, 10}, std::tuple{"noise", 32, 32}}) {
            const HeightMap map = makeMap(gen, w, h);
            const ExactHitSolver exact(map, wrap);
            TechniqueSettings s;
            s.kind = TechniqueKind::Distance;
            s.heightScale = 0.08f;
            s.distanceSteps = 64;
            s.refineSteps = 0;  // the sphere-tracing phase only
            s.distanceLayers = 8;
            const TechniqueResources res = techniqueResources(s, map, wrap);
            HashRng rng{uint64_t(w * 17 + h + (wrap == Wrap::Repeat ? 0 : 3))};
            for (int n = 0; n < 200; ++n) {
                // Half the rays at a smaller scale than the volume's: the conservative rescale.
                s.heightScale = n % 2 ? 0.08f : float(0.02 + 0.1 * rng.next());
                s.referencePlane = float(rng.next());
                const glm::vec2 To(float(rng.next()), float(rng.next()));
                const glm::vec3 E = randomEye(rng, 5.0);
                const ExactHit b = exact.intersect(To, E, s.heightScale, s.referencePlane);
                ASSERT_TRUE(b.found());
                const double tB = double(s.heightScale) * (1.0 - s.referencePlane) - b.z;
                const TechniqueResult r = runTechnique(s, map, wrap, To, E, res, true);
                ++rays;
                for (const glm::vec3& p : r.samples)
                    ASSERT_LE(descent(p, s.heightScale, s.referencePlane), tB + 1e-5 * s.heightScale)
                        << gen << " ray " << n << ": sphere tracing passed the first hit";
            }
        }
    std::printf("[distance] %d rays traced\n", rays);
}

// The acceptance of issue 13 on the CPU twin (the GPU runs the same source; tests/gl checks they
// agree): on the bench's three maps (presets/bench: smooth fBm, bricks with vertical edges, thin
// pillars; 256^2, s = 0.05, r = 1) at 40 and 60 degrees, random To and azimuth, the default layers
// and refine_steps, 64 distance steps put p99 of the error against B within half a texel, and the
// mean error at 8 steps is no smaller (measured: p99 0 / 4.3 to 12.5 texels at 8 steps, 0.000 at 64).
TEST(Distance, ReachesHalfATexelOnTheBenchMapsAt40And60Degrees) {
    struct BenchMap {
        const char* name;
        GeneratorSpec spec;
    };
    std::vector<BenchMap> maps(3);
    maps[0] = {"smooth", {}};
    maps[0].spec.name = "noise";
    maps[0].spec.params = {{"octaves", 3}, {"frequency", 4}, {"gain", 0.5}, {"seed", 11}};
    maps[1] = {"discontinuous", {}};
    maps[1].spec.name = "bricks";
    maps[1].spec.params = {{"rows", 8},  {"columns", 4},     {"mortar", 0.08},
                           {"bevel", 0}, {"variation", 0.3}, {"seed", 0}};
    maps[2] = {"spiky", {}};
    maps[2].spec.name = "pillars";
    maps[2].spec.params = {{"count", 16}, {"width", 0.2}};
    for (BenchMap& m : maps) {
        m.spec.width = m.spec.height = 256;
        const HeightMap map = generateHeightMap(m.spec);
        const ExactHitSolver exact(map, Wrap::Repeat);
        TechniqueSettings s;
        s.kind = TechniqueKind::Distance;
        s.heightScale = 0.05f;
        const TechniqueResources res = techniqueResources(s, map, Wrap::Repeat);
        for (double elDeg : {40.0, 60.0}) {
            std::vector<double> at8, at64;
            HashRng rng{uint64_t(elDeg) * 7 + uint64_t(m.name[0])};
            for (int n = 0; n < 3000; ++n) {
                const double el = elDeg * M_PI / 180.0, az = 2.0 * M_PI * rng.next();
                const glm::vec3 E(float(std::cos(el) * std::cos(az)), float(std::cos(el) * std::sin(az)),
                                  float(std::sin(el)));
                const glm::vec2 To(float(rng.next()), float(rng.next()));
                const ExactHit b = exact.intersect(To, E, s.heightScale, s.referencePlane);
                ASSERT_TRUE(b.found());
                for (int steps : {8, 64}) {
                    s.distanceSteps = steps;
                    const TechniqueResult r = runTechnique(s, map, Wrap::Repeat, To, E, res);
                    (steps == 8 ? at8 : at64).push_back(texels(glm::dvec2(r.uv), b.uv, map));
                }
            }
            std::sort(at8.begin(), at8.end());
            std::sort(at64.begin(), at64.end());
            const double p99at8 = at8[at8.size() * 99 / 100], p99at64 = at64[at64.size() * 99 / 100];
            double mean8 = 0, mean64 = 0;
            for (size_t i = 0; i < at8.size(); ++i) mean8 += at8[i], mean64 += at64[i];
            std::printf(
                "[distance] %-13s %2.0f deg: p99 %.3f texels at 8 steps, %.3f at 64 (mean %.3f, %.4f)\n",
                m.name, elDeg, p99at8, p99at64, mean8 / at8.size(), mean64 / at64.size());
            EXPECT_LE(p99at64, 0.5) << m.name << " at " << elDeg << " degrees";
            EXPECT_LE(mean64, mean8) << m.name << " at " << elDeg << " degrees";
        }
    }
}

TEST(StructureCache, ReopeningReusesTheBuiltStructures) {
    const HeightMap a = makeMap("bricks", 32, 32), b = makeMap("bricks", 32, 32);
    EXPECT_EQ(cachedMaxPyramid(a, Wrap::Repeat).get(), cachedMaxPyramid(b, Wrap::Repeat).get());
    EXPECT_EQ(cachedConeMap(a, Wrap::Repeat).get(), cachedConeMap(b, Wrap::Repeat).get());
    EXPECT_NE(cachedConeMap(a, Wrap::Repeat).get(), cachedConeMap(a, Wrap::Clamp).get());
    EXPECT_EQ(cachedDistanceVolume(a, Wrap::Repeat, 4, 0.05f).get(),
              cachedDistanceVolume(b, Wrap::Repeat, 4, 0.05f).get());
    EXPECT_NE(cachedDistanceVolume(a, Wrap::Repeat, 4, 0.05f).get(),
              cachedDistanceVolume(a, Wrap::Repeat, 4, 0.06f).get());
    EXPECT_NE(cachedDistanceVolume(a, Wrap::Repeat, 4, 0.05f).get(),
              cachedDistanceVolume(a, Wrap::Repeat, 8, 0.05f).get());
}

}  // namespace
}  // namespace plab::test
