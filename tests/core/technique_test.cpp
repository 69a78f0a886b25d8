// The marching techniques against the exact hit on analytic cases, their ids against the shared
// GLSL, and the one place they knowingly depart from their paper: relief mapping returns the
// midpoint of its final bracket, not the last depth found below (Policarpo et al. 2005); measured.
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include <glm/glm.hpp>
#include <gtest/gtest.h>

#include "core/exact_hit.h"
#include "core/generators.h"
#include "core/probe.h"
#include "core/technique.h"

namespace plab {
namespace {

// A size x size map of one height (the analytic cases: the relief is a plane).
HeightMap constantMap(double value, int size) {
    GeneratorSpec spec;
    spec.name = "constant";
    spec.params = {{"value", value}};
    spec.width = spec.height = size;
    return generateHeightMap(spec);
}

TEST(Techniques, NamesRoundTrip) {
    for (int k = 0; k < kTechniqueCount; ++k) {
        const auto kind = techniqueFromName(techniqueName(TechniqueKind(k)));
        ASSERT_TRUE(kind.has_value());
        EXPECT_EQ(int(*kind), k);
    }
    EXPECT_FALSE(techniqueFromName("bogus").has_value());
}

// Every PLAB_TECH_* id of the shared GLSL names the technique with that enum value, and every
// technique has one: a swapped pair of ids (pom's and steep's) fails here.
TEST(Techniques, EveryGlslIdMatchesTheEnum) {
    std::ifstream in(std::string(PLAB_SOURCE_DIR) + "/shaders/techniques/common.glsl");
    ASSERT_TRUE(in.good());
    std::stringstream text;
    text << in.rdbuf();
    const std::string source = text.str();
    const std::regex define(R"(#define PLAB_TECH_([A-Z_]+) (\d+))");
    std::map<std::string, int> ids;
    for (auto it = std::sregex_iterator(source.begin(), source.end(), define); it != std::sregex_iterator(); ++it) {
        std::string name = (*it)[1];
        for (char& c : name) c = char(std::tolower(static_cast<unsigned char>(c)));
        ids[name] = std::stoi((*it)[2]);
    }
    ASSERT_EQ(int(ids.size()), kTechniqueCount);
    for (const auto& [name, id] : ids) {
        const auto kind = techniqueFromName(name);
        ASSERT_TRUE(kind.has_value()) << name;
        EXPECT_EQ(int(*kind), id) << name;
    }
}

// The entry point normalises E for every technique: an eye vector of length 5e-8 or 1e6 gives the
// answer of the unit vector (the maxmip twin once skipped the entry point and returned To, 0 steps).
TEST(Techniques, EveryTechniqueIgnoresTheEyeVectorsLength) {
    GeneratorSpec spec;
    spec.name = "noise";
    spec.width = spec.height = 64;
    const HeightMap map = generateHeightMap(spec);
    const glm::vec3 unit(0.6f, 0.0f, 0.8f);
    for (int k = 0; k < kTechniqueCount; ++k) {
        TechniqueSettings s;
        s.kind = TechniqueKind(k);
        s.heightScale = 0.05f;
        const TechniqueResources resources = techniqueResources(s, map, Wrap::Repeat);
        for (const glm::vec2& To : {glm::vec2(0.3f, 0.4f), glm::vec2(0.71f, 0.13f)}) {
            const TechniqueResult ref = runTechnique(s, map, Wrap::Repeat, To, unit, resources);
            if (k != int(TechniqueKind::Flat)) {
                EXPECT_GT(ref.steps, 0) << techniqueName(s.kind);
            }
            for (float scale : {5e-8f, 1e6f}) {
                const TechniqueResult r = runTechnique(s, map, Wrap::Repeat, To, unit * scale, resources);
                EXPECT_EQ(r.steps, ref.steps) << techniqueName(s.kind) << " |E| = " << scale;
                EXPECT_LT(errorTexels(glm::dvec2(r.uv), glm::dvec2(ref.uv), 64, 64), 1e-3)
                    << techniqueName(s.kind) << " |E| = " << scale;
            }
        }
    }
}

// Plain parallax divides by max(E.z, 1e-3) (PLAB_PARALLAX_MIN_EZ, docs/design.md): just above the
// floor the offset is the textbook s (h - r) E.xy / E.z; below it, the offset stops growing at the
// floor's value. A changed floor (1e-2, say) moves one or the other.
TEST(Techniques, ParallaxOffsetGrowsAsOneOverEzDownToTheDocumentedFloor) {
    const HeightMap map = constantMap(0.25, 8);
    TechniqueSettings s;
    s.kind = TechniqueKind::Parallax;
    s.heightScale = 1e-4f;
    s.referencePlane = 1.0f;
    const glm::vec2 To(0.5f, 0.5f);
    for (const double ez : {2e-3, 1.5e-3, 5e-4, 1e-5}) {
        const glm::dvec3 E(std::sqrt(1.0 - ez * ez), 0.0, ez);
        const TechniqueResult r = runTechnique(s, map, Wrap::Repeat, To, glm::vec3(E));
        const double expected = 1e-4 * (0.25 - 1.0) * E.x / std::max(ez, 1e-3);
        EXPECT_NEAR(double(r.uv.x) - 0.5, expected, 1e-3 * std::abs(expected)) << "E.z = " << ez;
    }
}

// The portable cost: every texture read and every loop pass, counted by the shared source.
// flat reads nothing; parallax and offset limiting one height; the marching family one height per
// step (a ray through an empty slab takes all n + 1 layers); cone one cone cell and one height per
// step; maxmip one pyramid node per node visit and four texels per patch test.
TEST(Techniques, FetchesAndIterationsCountEveryReadAndLoopPass) {
    const HeightMap empty = constantMap(0.0, 16);  // h = 0: with r = 0 the ray reaches the bottom
    const glm::vec3 E = glm::normalize(glm::vec3(0.3f, 0.2f, 0.9f));
    const glm::vec2 To(0.4f, 0.6f);
    auto run = [&](TechniqueKind kind, const HeightMap& map, int steps) {
        TechniqueSettings s;
        s.kind = kind;
        s.heightScale = 0.05f;
        s.referencePlane = 0.0f;
        s.minSteps = s.maxSteps = s.coneSteps = s.distanceSteps = steps;
        s.refineSteps = 3;
        return runTechnique(s, map, Wrap::Repeat, To, E);
    };
    const TechniqueResult f = run(TechniqueKind::Flat, empty, 8);
    EXPECT_EQ(f.fetches, 0);
    EXPECT_EQ(f.iterations, 0);
    for (TechniqueKind k : {TechniqueKind::Parallax, TechniqueKind::OffsetLimited}) {
        const TechniqueResult r = run(k, empty, 8);
        EXPECT_EQ(r.fetches, 1) << techniqueName(k);
        EXPECT_EQ(r.iterations, 0) << techniqueName(k);
    }
    for (TechniqueKind k : {TechniqueKind::Steep, TechniqueKind::Pom, TechniqueKind::Relief, TechniqueKind::Secant}) {
        const TechniqueResult r = run(k, empty, 8);
        // Layers 0..8, the last on the slab bottom (where the relief is); relief and secant then
        // refine the bracket [layer 7, layer 8] with their 3 steps.
        const bool refines = k == TechniqueKind::Relief || k == TechniqueKind::Secant;
        EXPECT_EQ(r.fetches, refines ? 12 : 9) << techniqueName(k);
        EXPECT_EQ(r.iterations, refines ? 12 : 9) << techniqueName(k);
        EXPECT_EQ(r.fetches, r.steps) << techniqueName(k);
    }
    GeneratorSpec noise;
    noise.name = "noise";
    noise.width = noise.height = 64;
    const HeightMap rough = generateHeightMap(noise);
    for (TechniqueKind k : {TechniqueKind::Steep, TechniqueKind::Pom, TechniqueKind::Relief, TechniqueKind::Secant,
                            TechniqueKind::Distance}) {
        const TechniqueResult r = run(k, rough, 16);
        EXPECT_EQ(r.fetches, r.steps) << techniqueName(k);  // one read per step, none besides
        EXPECT_GE(r.iterations, 1) << techniqueName(k);
    }
    const TechniqueResult cone = run(TechniqueKind::Cone, rough, 16);
    EXPECT_GT(cone.fetches, cone.steps);  // a cone cell and a height per cone step
    const TechniqueResult maxmip = run(TechniqueKind::Maxmip, rough, 16);
    // One read per step (a node max, or a patch's four corners in one gather; the global max is a
    // parameter), and every step is a loop pass.
    EXPECT_EQ(maxmip.fetches, maxmip.steps);
    EXPECT_EQ(maxmip.iterations, maxmip.steps);
    EXPECT_GE(maxmip.steps, 2);  // at least one node, the patch test that hits
}

// On a constant map parallax and every technique that interpolates lands on B exactly (the plane z = s (c - r)).
TEST(Techniques, ConstantMapGivesTheAnalyticHit) {
    const HeightMap map = constantMap(0.25, 16);
    const glm::vec3 E = glm::normalize(glm::vec3(0.5f, -0.3f, 0.4f));
    const glm::vec2 To(0.3f, 0.7f);
    // (relief is left out: bisection stops a 2^-(refine+1) layer short of exact, by design.)
    for (TechniqueKind kind : {TechniqueKind::Parallax, TechniqueKind::Pom, TechniqueKind::Secant}) {
        for (float r : {0.0f, 0.5f, 1.0f}) {
            TechniqueSettings s;
            s.kind = kind;
            s.heightScale = 0.08f;
            s.referencePlane = r;
            const TechniqueResult res = runTechnique(s, map, Wrap::Repeat, To, E);
            const glm::dvec2 expected = glm::dvec2(To) + glm::dvec2(E.x, E.y) / double(E.z) * (0.08 * (0.25 - r));
            EXPECT_LT(errorTexels(glm::dvec2(res.uv), expected, 16, 16), 1e-4) << techniqueName(kind) << " r=" << r;
        }
    }
}

// Policarpo et al. return the last depth found below the surface after the binary search; this
// project returns the midpoint of the final bracket [last above, last below], which halves the
// worst case at no extra fetch. Measured here over random rays on fBm noise: the paper's answer is
// rebuilt from the recorded samples (the last refinement sample below the relief, else the linear
// search's first sample below).
TEST(Techniques, ReliefMidpointBeatsLastBelow) {
    GeneratorSpec spec;
    spec.name = "noise";
    spec.width = spec.height = 128;
    const HeightMap map = generateHeightMap(spec);
    const ExactHitSolver solver(map, Wrap::Repeat);
    TechniqueSettings s;
    s.kind = TechniqueKind::Relief;
    s.heightScale = 0.05f;
    s.maxSteps = 16;
    for (int refine : {2, 4, 6}) {
        s.refineSteps = refine;
        double sumMid = 0.0, sumPaper = 0.0;
        int n = 0;
        uint32_t state = 777u;
        auto rnd = [&state] {
            state = state * 1664525u + 1013904223u;
            return double(state >> 8) / double(1u << 24);
        };
        for (int k = 0; k < 2000; ++k) {
            const double el = 0.15 + 1.2 * rnd(), az = 6.283185307179586 * rnd();
            const glm::vec3 E(float(std::cos(el) * std::cos(az)), float(std::cos(el) * std::sin(az)), float(std::sin(el)));
            const glm::vec2 To{float(rnd()), float(rnd())};
            const ExactHit hit = solver.intersect(glm::dvec2(To), glm::dvec3(E), s.heightScale, s.referencePlane);
            if (!hit.found()) continue;
            const TechniqueResult r = runTechnique(s, map, Wrap::Repeat, To, E, true);
            ASSERT_EQ(int(r.samples.size()), r.steps);
            // The paper's answer: the last sample (linear or binary) found on or below the relief.
            glm::vec2 paper = r.uv;
            for (const glm::vec3& smp : r.samples) {
                const float h = sampleBilinearF(map, Wrap::Repeat, glm::vec2(smp.x, smp.y));
                if (smp.z - s.heightScale * (h - s.referencePlane) <= 0.0f) paper = glm::vec2(smp.x, smp.y);
            }
            sumMid += errorTexels(glm::dvec2(r.uv), hit.uv, map.width(), map.height());
            sumPaper += errorTexels(glm::dvec2(paper), hit.uv, map.width(), map.height());
            ++n;
        }
        std::printf("[relief] refine %d: mean error, midpoint %.4f texels, last-below (paper) %.4f texels, %d rays\n",
                    refine, sumMid / n, sumPaper / n, n);
        EXPECT_LT(sumMid, sumPaper) << "refine " << refine;
    }
}


// The footprint limits (docs/design.md "Steps spent where a pixel can show them"). layers_per_px: the
// layers come from the ray's screen length through the slab times layers_per_px, rounded up, at most
// the angle's count. At 45 degrees along u, s = 0.05 on a 64-texel map seen one texel a pixel, the
// ray crosses s * |E.xy| / E.z = 0.05 uv = 3.2 texels = 3.2 px: 4 layers at 1 a px, 7 at 2, 13 at 4,
// each ending at the slab's bottom on a map at 0 (r = 1), so n + 1 fetches.
TEST(Techniques, LayersPerPxTakesTheLayersFromTheFootprint) {
    const HeightMap map = constantMap(0.0, 64);
    const glm::vec3 E(std::sqrt(0.5f), 0.0f, std::sqrt(0.5f));
    const glm::vec4 oneTexel(1.0f / 64.0f, 0.0f, 0.0f, 1.0f / 64.0f);
    TechniqueSettings t;
    t.heightScale = 0.05f;
    t.referencePlane = 1.0f;
    t.minSteps = 8;
    t.maxSteps = 32;
    for (TechniqueKind kind : {TechniqueKind::Steep, TechniqueKind::Pom, TechniqueKind::Relief, TechniqueKind::Secant}) {
        SCOPED_TRACE(techniqueName(kind));
        t.kind = kind;
        t.layersPerPx = 0;
        const int angle = runTechnique(t, map, Wrap::Repeat, {0.5f, 0.5f}, E, {}, oneTexel).steps;
        EXPECT_GT(angle, 8);
        for (const auto& [px, layers] : std::vector<std::pair<int, int>>{{1, 4}, {2, 7}, {4, 13}}) {
            t.layersPerPx = px;
            const TechniqueResult r = runTechnique(t, map, Wrap::Repeat, {0.5f, 0.5f}, E, {}, oneTexel);
            // Relief and secant refine the last layer after (at most refine_steps fetches more).
            const bool refines = kind == TechniqueKind::Relief || kind == TechniqueKind::Secant;
            if (refines) EXPECT_LE(r.steps, layers + 1 + t.refineSteps) << px << " px";
            else EXPECT_EQ(r.steps, layers + 1) << px << " px";
            // B: the slab's bottom, s along -u (relief: its last bracket's midpoint, within a layer).
            EXPECT_NEAR(r.uv.x, 0.45f, refines ? 0.05f / float(layers) : 1e-6f) << px << " px";
        }
        // A sheared footprint (dTo/dx = (1, 0), dTo/dy = (1, 1) texels) and the ray along v: J^-1
        // maps its 3.2 texels (0, 3.2) to (-3.2, 3.2) px, 4.5 px: 5 layers (J transposed: 4).
        if (!(kind == TechniqueKind::Relief || kind == TechniqueKind::Secant)) {
            t.layersPerPx = 1;
            const glm::vec3 alongV(0.0f, std::sqrt(0.5f), std::sqrt(0.5f));
            const glm::vec4 sheared(1.0f / 64.0f, 0.0f, 1.0f / 64.0f, 1.0f / 64.0f);
            EXPECT_EQ(runTechnique(t, map, Wrap::Repeat, {0.5f, 0.5f}, alongV, {}, sheared).steps, 5 + 1);
        }
        // 64 a pixel, or a footprint 100 times finer, ask for more layers than the angle's: its count
        // stays the most.
        t.layersPerPx = 64;
        EXPECT_EQ(runTechnique(t, map, Wrap::Repeat, {0.5f, 0.5f}, E, {}, oneTexel).steps, angle);
        t.layersPerPx = 1;
        EXPECT_EQ(runTechnique(t, map, Wrap::Repeat, {0.5f, 0.5f}, E, {}, oneTexel / 100.0f).steps, angle);
        // No footprint, a singular one (dx = dy) or a non-finite one: the limit is off.
        for (const glm::vec4 f : {glm::vec4(0.0f), glm::vec4(0.01f, 0.01f, 0.01f, 0.01f),
                                  glm::vec4(NAN, 0.0f, 0.0f, 0.01f), glm::vec4(INFINITY, 0.0f, 0.0f, 0.01f)})
            EXPECT_EQ(runTechnique(t, map, Wrap::Repeat, {0.5f, 0.5f}, E, {}, f).steps, angle);
    }
    // Cone and distance do not read it, even when set.
    t.kind = TechniqueKind::Cone;
    t.layersPerPx = 0;
    const TechniqueResources cone = techniqueResources(t, map, Wrap::Repeat);
    const int coneSteps = runTechnique(t, map, Wrap::Repeat, {0.5f, 0.5f}, E, cone, oneTexel).steps;
    t.layersPerPx = 1;
    EXPECT_EQ(runTechnique(t, map, Wrap::Repeat, {0.5f, 0.5f}, E, cone, oneTexel).steps, coneSteps);
}

// maxmip_lod_px: the descent stops at nodes at most that many pixels wide and answers where the
// ray meets the node's top. On random rays over noise, with a pixel two texels wide: never past B
// (conservative), within the stop level's node of B on every ray, fewer fetches than the exact
// descent, and 0 is the exact technique.
TEST(Techniques, MaxmipLodPxStopsAtTheFootprintsLevelShortOfB) {
    GeneratorSpec spec;
    spec.name = "noise";
    spec.width = spec.height = 128;
    const HeightMap map = generateHeightMap(spec);
    const ExactHitSolver solver(map, Wrap::Repeat);
    const glm::vec4 twoTexels(2.0f / 128.0f, 0.0f, 0.0f, 2.0f / 128.0f);
    TechniqueSettings t;
    t.kind = TechniqueKind::Maxmip;
    t.heightScale = 0.06f;
    t.referencePlane = 1.0f;
    t.maxmipSteps = 1024;
    const TechniqueResources res = techniqueResources(t, map, Wrap::Repeat);
    long long exactFetches = 0, lodFetches = 0;
    int rays = 0, withinNode = 0;
    for (int i = 0; i < 300; ++i) {
        const double az = 0.37 * i, el = glm::radians(10.0 + 70.0 * ((i * 7919) % 300) / 300.0);
        const glm::vec3 E(float(std::cos(el) * std::cos(az)), float(std::cos(el) * std::sin(az)), float(std::sin(el)));
        const glm::vec2 To(float((i * 37 % 300) / 300.0), float((i * 101 % 300) / 300.0));
        const ExactHit b = solver.intersect(glm::dvec2(To), glm::dvec3(E), t.heightScale, t.referencePlane);
        ASSERT_TRUE(b.found());
        t.maxmipLodPx = 0;
        const TechniqueResult exact = runTechnique(t, map, Wrap::Repeat, To, E, res, twoTexels);
        EXPECT_LT(errorTexels(glm::dvec2(exact.uv), b.uv, 128, 128), 1e-3);
        t.maxmipLodPx = 2;  // 2 px = 4 texels: level 2
        const TechniqueResult lod = runTechnique(t, map, Wrap::Repeat, To, E, res, twoTexels);
        EXPECT_FALSE(lod.capReached);
        EXPECT_LE(signedErrorTexels(glm::dvec2(lod.uv), b.uv, glm::dvec3(E), 128, 128), 2e-3) << "ray " << i;
        withinNode += errorTexels(glm::dvec2(lod.uv), b.uv, 128, 128) <= 4.0 * std::sqrt(2.0);
        exactFetches += exact.fetches;
        lodFetches += lod.fetches;
        ++rays;
    }
    // The stop asks that the ray leave the node no higher than its min, so B is in the node: every
    // answer is within the node's diagonal of B (stopping on the max alone left one of these 300
    // rays a groove away).
    EXPECT_EQ(withinNode, rays);
    EXPECT_LT(lodFetches, exactFetches);
    std::printf("[maxmip lod] %d rays: %d within a level-2 node of B; fetches %lld exact, %lld at 2 px\n", rays,
                withinNode, exactFetches, lodFetches);
}

// filter_reads' mip chain: GL's level sizes (floor halving, at least 1) down to 1 x 1, each texel the
// mean of its 2 x 2 (an odd side's last texel unread), and the twin's read at LOD 0 the plain
// bilinear fetch, at LOD 1 level 1's, between them the two mixed.
TEST(Techniques, FilterReadsReadsTheMipChainAtTheFootprintsLod) {
    std::vector<float> t(7 * 5);
    for (size_t i = 0; i < t.size(); ++i) t[i] = float(i % 7) / 7.0f + float(i / 7) / 50.0f;
    const HeightMap map(7, 5, t);
    const std::vector<HeightMap> chain = heightMipChain(map);
    ASSERT_EQ(chain.size(), 2u);  // 3 x 2, 1 x 1
    EXPECT_EQ(chain[0].width(), 3);
    EXPECT_EQ(chain[0].height(), 2);
    EXPECT_EQ(chain[1].width(), 1);
    EXPECT_EQ(chain[1].height(), 1);
    EXPECT_FLOAT_EQ(chain[0].texel(1, 1, Wrap::Clamp), 0.25f * (t[2 * 7 + 2] + t[2 * 7 + 3] + t[3 * 7 + 2] + t[3 * 7 + 3]));
    EXPECT_FLOAT_EQ(chain[1].texel(0, 0, Wrap::Clamp),
                    0.25f * (chain[0].texel(0, 0, Wrap::Clamp) + chain[0].texel(1, 0, Wrap::Clamp) +
                             chain[0].texel(0, 1, Wrap::Clamp) + chain[0].texel(1, 1, Wrap::Clamp)));
    // A 64^2 noise map seen two texels a pixel: LOD 1. POM's answer with filtered reads differs
    // from the level-0 one, and equals a march over level 1 where the whole ray reads level 1.
    GeneratorSpec spec;
    spec.name = "noise";
    spec.width = spec.height = 64;
    const HeightMap noise = generateHeightMap(spec);
    TechniqueSettings s;
    s.kind = TechniqueKind::Pom;
    s.heightScale = 0.06f;
    const glm::vec3 E(0.6f, 0.0f, 0.8f);
    const glm::vec4 twoTexels(2.0f / 64.0f, 0.0f, 0.0f, 2.0f / 64.0f);
    s.filterReads = 0;
    const TechniqueResult plain = runTechnique(s, noise, Wrap::Repeat, {0.3f, 0.4f}, E, {}, twoTexels);
    s.filterReads = 1;
    const TechniqueResources res = techniqueResources(s, noise, Wrap::Repeat);
    ASSERT_TRUE(res.heightMips);
    EXPECT_EQ(res.heightMips->size(), 6u);
    const TechniqueResult filtered = runTechnique(s, noise, Wrap::Repeat, {0.3f, 0.4f}, E, res, twoTexels);
    EXPECT_NE(filtered.uv, plain.uv);
    EXPECT_EQ(filtered.fetches, plain.fetches);  // the same reads, one level coarser
    TechniqueSettings level1 = s;
    level1.filterReads = 0;
    const TechniqueResult onLevel1 =
        runTechnique(level1, (*res.heightMips)[0], Wrap::Repeat, {0.3f, 0.4f}, E, {}, twoTexels);
    EXPECT_NEAR(filtered.uv.x, onLevel1.uv.x, 1e-6f);
    EXPECT_NEAR(filtered.uv.y, onLevel1.uv.y, 1e-6f);
    // No footprint, or a magnified one (a texel wider than the pixel): level 0, the plain answer.
    EXPECT_EQ(runTechnique(s, noise, Wrap::Repeat, {0.3f, 0.4f}, E, res).uv, plain.uv);
    EXPECT_EQ(runTechnique(s, noise, Wrap::Repeat, {0.3f, 0.4f}, E, res, twoTexels / 4.0f).uv, plain.uv);
}

}  // namespace
}  // namespace plab
