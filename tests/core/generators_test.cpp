// Procedural height maps: range, seamless tiling, determinism and parameter validation of every
// generator, plus the derived albedo and height gradient. Pure core, no files.
#include "core/generators.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace plab {
namespace {

using Params = std::map<std::string, double>;

GeneratorSpec spec(std::string name, int w, int h, Params params = {}) {
    GeneratorSpec s;
    s.name = std::move(name);
    s.width = w;
    s.height = h;
    s.params = std::move(params);
    return s;
}

struct ParamCase {
    const char* name;
    const char* generator;
    Params params;
};

// Several parameter sets per generator, extremes of the ranges included.
const std::vector<ParamCase> kParamCases = {
    {"bricks_default", "bricks", {}},
    {"bricks_sharp", "bricks", {{"bevel", 0}, {"mortar", 0.4}, {"variation", 1}, {"seed", 7}}},
    {"bricks_odd_rows", "bricks", {{"rows", 5}, {"columns", 3}, {"bevel", 0.5}}},
    {"bumps_default", "bumps", {}},
    {"bumps_big", "bumps", {{"count", 1}, {"radius", 0.5}}},
    {"bumps_small", "bumps", {{"count", 64}, {"radius", 0.05}}},
    {"sine_default", "sine", {}},
    {"sine_u_only", "sine", {{"frequency_u", 7}, {"frequency_v", 0}, {"amplitude", 0.5}}},
    {"sine_flat", "sine", {{"amplitude", 0}}},
    {"pyramids_default", "pyramids", {}},
    {"pyramids_one", "pyramids", {{"count", 1}}},
    {"pillars_default", "pillars", {}},
    {"pillars_thin", "pillars", {{"count", 32}, {"width", 0.01}}},
    {"pillars_full", "pillars", {{"width", 1}}},
    {"steps_default", "steps", {}},
    {"steps_v", "steps", {{"count", 3}, {"direction", 1}}},
    {"steps_one", "steps", {{"count", 1}}},
    {"noise_default", "noise", {}},
    {"noise_rough", "noise", {{"octaves", 10}, {"frequency", 64}, {"gain", 1}, {"seed", 4294967295.0}}},
    {"noise_single", "noise", {{"octaves", 1}, {"frequency", 1}, {"gain", 0}}},
    {"spikes_default", "spikes", {}},
    {"spikes_dense", "spikes", {{"density", 1}, {"height", 0.7}, {"seed", 3}}},
    {"pits_default", "pits", {}},
    {"pits_many_big", "pits", {{"count", 512}, {"radius_min", 0.25}, {"radius_max", 0.25}, {"seed", 9}}},
    {"pits_tiny", "pits", {{"count", 1}, {"radius_min", 0.001}, {"radius_max", 0.001}}},
    {"holes_default", "holes", {}},
    {"holes_extremes", "holes", {{"count", 64}, {"width", 0.9}, {"seed", 5}}},
    {"holes_one", "holes", {{"count", 1}, {"width", 0.01}}},
    {"thin_walls_default", "thin_walls", {}},
    {"thin_walls_thick", "thin_walls", {{"count", 1}, {"thickness", 0.5}}},
    {"thin_walls_hairline", "thin_walls", {{"count", 64}, {"thickness", 0.001}}},
    {"hex_tiles_default", "hex_tiles", {}},
    {"hex_tiles_sharp", "hex_tiles", {{"grout", 0.5}, {"bevel", 0}, {"variation", 1}, {"seed", 2}}},
    {"hex_tiles_one", "hex_tiles", {{"columns", 1}, {"row_pairs", 1}}},
    {"constant_default", "constant", {}},
    {"constant_top", "constant", {{"value", 1}}},
};

// Test names from each case's `name` (a named function: a lambda inside the macro shadows).
template <class Case>
std::string caseName(const testing::TestParamInfo<Case>& p) {
    return p.param.name;
}

//-------------------------------------------------------------------------------------------------
// Range: every texel finite and in [0, 1], at awkward sizes.

class GeneratorRange : public testing::TestWithParam<ParamCase> {};

TEST_P(GeneratorRange, StaysInUnitIntervalAtEverySize) {
    const ParamCase& c = GetParam();
    for (const auto& [w, h] :
         std::vector<std::pair<int, int>>{{1, 1}, {7, 3}, {3, 7}, {100, 37}, {256, 256}}) {
        SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h));
        const HeightMap map = generateHeightMap(spec(c.generator, w, h, c.params));
        ASSERT_EQ(map.width(), w);
        ASSERT_EQ(map.height(), h);
        for (float t : map.texels()) {
            ASSERT_TRUE(std::isfinite(t));
            ASSERT_GE(t, 0.0f);
            ASSERT_LE(t, 1.0f);
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Generator, GeneratorRange, testing::ValuesIn(kParamCases), caseName<ParamCase>);

TEST(GeneratorRange, NonConstantGeneratorsSpanTheirRange) {
    // Range checks alone pass for an all-zero map; each generator's default must use the range.
    for (const auto& info : generators()) {
        if (std::string(info.name) == "constant") continue;
        SCOPED_TRACE(info.name);
        GeneratorSpec s = spec(info.name, 128, 128);
        if (s.name == "spikes") s.params["density"] = 0.05;
        const HeightMap map = generateHeightMap(s);
        const auto [lo, hi] = std::minmax_element(map.texels().begin(), map.texels().end());
        EXPECT_LT(*lo, 0.25f);
        EXPECT_GT(*hi, 0.75f);
    }
}

TEST(GeneratorRange, EveryDocumentedGeneratorExists) {
    std::set<std::string> names;
    for (const auto& info : generators()) {
        names.insert(info.name);
        EXPECT_EQ(findGenerator(info.name), &info);
        for (const auto& p : info.params) {
            EXPECT_LE(p.min, p.defaultValue) << info.name << "." << p.key;
            EXPECT_LE(p.defaultValue, p.max) << info.name << "." << p.key;
            EXPECT_NO_THROW(generateHeightMap(spec(info.name, 4, 4, {{p.key, p.min}})));
            EXPECT_NO_THROW(generateHeightMap(spec(info.name, 4, 4, {{p.key, p.max}})));
        }
    }
    EXPECT_EQ(names, (std::set<std::string>{"bricks", "bumps", "sine", "pyramids", "pillars", "steps",
                                            "noise", "spikes", "pits", "holes", "thin_walls",
                                            "hex_tiles", "constant"}));
    EXPECT_EQ(findGenerator("nope"), nullptr);
}

//-------------------------------------------------------------------------------------------------
// Tiling.
//
// 1. The map is the underlying function at texel centres, and that function is 1-periodic:
//    h(u + k, v + l) = h(u, v) for integer k, l. generatorHeightAt does not reduce (u, v) modulo 1,
//    so a generator that is not periodic (a non-integer period, an unwrapped lattice or cell
//    index, a row parity taken before wrapping) fails here, discontinuous ones included.
// 2. Continuous generators: the differences across the seam (first and second, so a kink fails
//    too) are no larger than the largest of the same differences inside the map.
// 3. Cell patterns (pillars, bumps, pyramids, bricks without variation): shifting the map by one
//    cell with wraparound gives the same map, so the seam sits where any cell boundary does.

class GeneratorTiling : public testing::TestWithParam<ParamCase> {};

TEST_P(GeneratorTiling, UnderlyingFunctionIsPeriodicAndSampledAtTexelCentres) {
    const ParamCase& c = GetParam();
    const GeneratorSpec s = spec(c.generator, 37, 23, c.params);
    const HeightMap map = generateHeightMap(s);
    for (int j = 0; j < s.height; j += 5)
        for (int i = 0; i < s.width; i += 3)
            ASSERT_EQ(map.texel(i, j, Wrap::Repeat),
                      float(generatorHeightAt(s, (i + 0.5) / s.width, (j + 0.5) / s.height)))
                << i << "," << j;
    // Irrational-ish strides keep the points off cell edges, where a rounding of 1e-15 would flip
    // a discontinuous pattern.
    int mismatches = 0;
    for (int k = 0; k < 400; ++k) {
        const double u = std::fmod(0.1234567 + k * 0.6180339887, 1.0);
        const double v = std::fmod(0.7654321 + k * 0.4142135623, 1.0);
        const double h = generatorHeightAt(s, u, v);
        for (const auto& [du, dv] : std::vector<std::pair<int, int>>{{1, 0}, {0, 1}, {-1, 2}, {3, -2}})
            if (std::abs(generatorHeightAt(s, u + du, v + dv) - h) > 1e-9) ++mismatches;
    }
    EXPECT_EQ(mismatches, 0);
}

INSTANTIATE_TEST_SUITE_P(Generator, GeneratorTiling, testing::ValuesIn(kParamCases), caseName<ParamCase>);

// Largest |first| and |second| differences along u (axis 0) or v, inside the map and across the seam.
struct SeamStats {
    double interior1 = 0, seam1 = 0, interior2 = 0, seam2 = 0;
};

SeamStats seamStats(const HeightMap& m, int axis) {
    SeamStats st;
    const int n = axis == 0 ? m.width() : m.height(), other = axis == 0 ? m.height() : m.width();
    auto at = [&](int k, int o) {
        return double(axis == 0 ? m.texel(k, o, Wrap::Repeat) : m.texel(o, k, Wrap::Repeat));
    };
    for (int o = 0; o < other; ++o) {
        for (int k = 1; k < n; ++k) st.interior1 = std::max(st.interior1, std::abs(at(k, o) - at(k - 1, o)));
        st.seam1 = std::max(st.seam1, std::abs(at(0, o) - at(n - 1, o)));
        for (int k = 1; k + 1 < n; ++k)
            st.interior2 = std::max(st.interior2, std::abs(at(k + 1, o) - 2 * at(k, o) + at(k - 1, o)));
        st.seam2 = std::max({st.seam2, std::abs(at(0, o) - 2 * at(n - 1, o) + at(n - 2, o)),
                             std::abs(at(1, o) - 2 * at(0, o) + at(n - 1, o))});
    }
    return st;
}

const std::vector<ParamCase> kContinuousCases = {
    {"bricks_bevelled", "bricks", {{"bevel", 0.3}, {"rows", 6}, {"columns", 3}}},
    {"bumps", "bumps", {{"count", 3}, {"radius", 0.45}}},
    {"sine", "sine", {{"frequency_u", 3}, {"frequency_v", 5}}},
    {"pyramids", "pyramids", {{"count", 3}}},
    {"noise", "noise", {{"octaves", 3}, {"frequency", 3}, {"seed", 11}}},
    {"noise_one_cell", "noise", {{"octaves", 2}, {"frequency", 1}, {"seed", 5}}},
    {"constant", "constant", {{"value", 0.3}}},
};

class GeneratorSeam : public testing::TestWithParam<ParamCase> {};

TEST_P(GeneratorSeam, ContinuousGeneratorsAreAsSmoothAcrossTheSeamAsInside) {
    const ParamCase& c = GetParam();
    for (const auto& [w, h] : std::vector<std::pair<int, int>>{{200, 200}, {257, 131}}) {
        const HeightMap map = generateHeightMap(spec(c.generator, w, h, c.params));
        for (int axis = 0; axis < 2; ++axis) {
            SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h) + (axis == 0 ? " along u" : " along v"));
            const SeamStats st = seamStats(map, axis);
            // The seam's pair of texels may sit more squarely on the steepest slope than any inside
            // pair does (odd sizes): allow 2% over the inside maximum, plus float rounding. A map that
            // does not tile differs across the seam by a sizeable fraction of its range instead.
            constexpr double kRelative = 1.02, kAbsolute = 1e-6;
            EXPECT_LE(st.seam1, st.interior1 * kRelative + kAbsolute);
            EXPECT_LE(st.seam2, st.interior2 * kRelative + kAbsolute);
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Generator, GeneratorSeam, testing::ValuesIn(kContinuousCases), caseName<ParamCase>);

struct ShiftCase {
    const char* name;
    const char* generator;
    Params params;
    int cellsU, cellsV;  // the pattern repeats every 1/cellsU along u and 1/cellsV along v
};

class GeneratorCellShift : public testing::TestWithParam<ShiftCase> {};

TEST_P(GeneratorCellShift, ShiftByOneCellWithWraparoundIsTheSameMap) {
    const ShiftCase& c = GetParam();
    constexpr int kSize = 240;  // divisible by every cell count below
    const HeightMap map = generateHeightMap(spec(c.generator, kSize, kSize, c.params));
    const int du = kSize / c.cellsU, dv = kSize / c.cellsV;
    int differ = 0;
    for (int j = 0; j < kSize; ++j)
        for (int i = 0; i < kSize; ++i)
            if (std::abs(map.texel(i + du, j + dv, Wrap::Repeat) - map.texel(i, j, Wrap::Repeat)) > 1e-5f)
                ++differ;
    EXPECT_EQ(differ, 0);
}

INSTANTIATE_TEST_SUITE_P(
    Generator, GeneratorCellShift,
    testing::Values(
        ShiftCase{"pillars", "pillars", {{"count", 8}, {"width", 0.12}}, 8, 8},
        ShiftCase{"bumps", "bumps", {{"count", 6}}, 6, 6},
        ShiftCase{"thin_walls", "thin_walls", {{"count", 6}, {"thickness", 0.05}}, 6, 6},
        ShiftCase{"pyramids", "pyramids", {{"count", 5}}, 5, 5},
        // Running bond: one brick along u, two rows along v.
        ShiftCase{
            "bricks_sharp", "bricks", {{"rows", 6}, {"columns", 4}, {"bevel", 0}, {"variation", 0}}, 4, 3},
        ShiftCase{"sine", "sine", {{"frequency_u", 4}, {"frequency_v", 3}}, 4, 3}),
    caseName<ShiftCase>);

TEST(GeneratorTiling, StepsRiseOneTerracePerStepAndFallOnlyAtTheSeam) {
    // The staircase's one intended discontinuity besides its terraces is the fall at the tile edge.
    for (int direction = 0; direction < 2; ++direction) {
        SCOPED_TRACE(direction);
        const HeightMap map =
            generateHeightMap(spec("steps", 60, 45, {{"count", 5}, {"direction", direction}}));
        const int n = direction == 0 ? map.width() : map.height();
        auto at = [&](int k) {
            return direction == 0 ? map.texel(k, 7, Wrap::Repeat) : map.texel(7, k, Wrap::Repeat);
        };
        int rises = 0;
        for (int k = 1; k < n; ++k) {
            const float d = at(k) - at(k - 1);
            if (d != 0.0f) {
                EXPECT_NEAR(d, 0.2f, 1e-6f) << k;
                ++rises;
            }
        }
        EXPECT_EQ(rises, 4);
        EXPECT_NEAR(at(0) - at(n - 1), -0.8f, 1e-6f);
        EXPECT_FLOAT_EQ(at(0), 0.2f);
    }
}

//-------------------------------------------------------------------------------------------------
// Determinism.

TEST(GeneratorDeterminism, SameSpecSameHashDifferentSeedsDiffer) {
    for (const char* name : {"bricks", "noise", "spikes"}) {
        SCOPED_TRACE(name);
        const GeneratorSpec a = spec(name, 96, 64, {{"seed", 1}});
        const GeneratorSpec b = spec(name, 96, 64, {{"seed", 2}});
        EXPECT_EQ(generateHeightMap(a).contentHash(), generateHeightMap(a).contentHash());
        EXPECT_NE(generateHeightMap(a).contentHash(), generateHeightMap(b).contentHash());
    }
    for (const auto& info : generators()) {
        const GeneratorSpec s = spec(info.name, 33, 17);
        EXPECT_EQ(generateHeightMap(s).contentHash(), generateHeightMap(s).contentHash()) << info.name;
    }
}

TEST(GeneratorDeterminism, SpikesArePinned) {
    // Spikes use only the integer hash (no libm): its output is the same bit for bit everywhere,
    // so a change to the hash (which would change every preset's noise) shows up here.
    const HeightMap map = generateHeightMap(spec("spikes", 64, 64, {{"density", 0.1}, {"seed", 42}}));
    int count = 0;
    for (float t : map.texels()) count += t > 0.5f;
    EXPECT_NEAR(count, 410, 80);  // ~10% of 4096
    EXPECT_EQ(map.contentHash(), 9392027577078997219ull);
}

//-------------------------------------------------------------------------------------------------
// Validation.

struct BadCase {
    const char* name;
    GeneratorSpec spec;
    const char* message;
};

class GeneratorBadParams : public testing::TestWithParam<BadCase> {};

TEST_P(GeneratorBadParams, RefusedWithOneLineNamingIt) {
    const BadCase& c = GetParam();
    try {
        (void)generateHeightMap(c.spec);
        FAIL() << "accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_EQ(std::string(e.what()), c.message);
    }
    EXPECT_THROW(validateGeneratorSpec(c.spec), std::invalid_argument);
    EXPECT_THROW((void)generatorHeightAt(c.spec, 0.5, 0.5), std::invalid_argument);
}

INSTANTIATE_TEST_SUITE_P(
    Generator, GeneratorBadParams,
    testing::Values(BadCase{"out_of_range", spec("bricks", 8, 8, {{"mortar", 0.9}}),
                            "generator \"bricks\": parameter \"mortar\": 0.9 is outside [0, 0.4]"},
                    BadCase{"below_range", spec("bumps", 8, 8, {{"radius", 0.01}}),
                            "generator \"bumps\": parameter \"radius\": 0.01 is outside [0.05, 0.5]"},
                    BadCase{"unknown_key", spec("sine", 8, 8, {{"frequency", 2}}),
                            "generator \"sine\": unknown parameter \"frequency\" (known: frequency_u, "
                            "frequency_v, amplitude)"},
                    BadCase{"nan", spec("noise", 8, 8, {{"gain", std::nan("")}}),
                            "generator \"noise\": parameter \"gain\": nan is not a finite number"},
                    BadCase{"infinite", spec("constant", 8, 8, {{"value", -INFINITY}}),
                            "generator \"constant\": parameter \"value\": -inf is not a finite number"},
                    BadCase{"fractional_count", spec("sine", 8, 8, {{"frequency_u", 2.5}}),
                            "generator \"sine\": parameter \"frequency_u\": 2.5 is not a whole number"},
                    BadCase{"fractional_seed", spec("spikes", 8, 8, {{"seed", 0.5}}),
                            "generator \"spikes\": parameter \"seed\": 0.5 is not a whole number"},
                    BadCase{"zero_width", spec("pyramids", 0, 8),
                            "generator \"pyramids\": size 0x8 is outside [1, 4096] texels per side"},
                    BadCase{"huge_height", spec("steps", 8, 5000),
                            "generator \"steps\": size 8x5000 is outside [1, 4096] texels per side"},
                    BadCase{"unknown_generator", spec("marble", 8, 8),
                            "unknown generator \"marble\" (known: bricks, bumps, sine, pyramids, pillars, "
                            "steps, noise, spikes, pits, holes, thin_walls, hex_tiles, constant)"}),
    caseName<BadCase>);

//-------------------------------------------------------------------------------------------------
// Derived maps.

TEST(GeneratorAlbedo, RampByHeightWithGridLinesEveryEighth) {
    const HeightMap map = generateHeightMap(spec("steps", 64, 64, {{"count", 64}}));  // h = (i + 1) / 64
    const Image albedo = deriveAlbedo(map);
    ASSERT_EQ(albedo.width, 64);
    ASSERT_EQ(albedo.height, 64);
    ASSERT_EQ(albedo.channels, 3);
    for (float p : albedo.pixels) {
        ASSERT_GE(p, 0.0f);
        ASSERT_LE(p, 1.0f);
    }
    const int row = 3;  // not a line row
    // Low is dark and warm (red over blue), high is light.
    const float lowR = albedo.at(1, row, 0), lowB = albedo.at(1, row, 2);
    EXPECT_GT(lowR, lowB);
    EXPECT_LT(lowR + albedo.at(1, row, 1) + lowB, 0.6f);
    EXPECT_GT(albedo.at(63, row, 0) + albedo.at(63, row, 1) + albedo.at(63, row, 2), 2.4f);
    // Brightness rises with height away from the lines.
    for (int i = 2; i < 64; ++i) {
        if (i % 8 == 0 || (i - 1) % 8 == 0) continue;
        EXPECT_GT(albedo.at(i, row, 1), albedo.at(i - 1, row, 1)) << i;
    }
    // Lines: columns 0, 8, .., 56 and rows alike are darker than their neighbours' height would give.
    const HeightMap flat = generateHeightMap(spec("constant", 64, 64));
    const Image grid = deriveAlbedo(flat);
    for (int i = 0; i < 64; ++i) {
        const bool line = i % 8 == 0;
        EXPECT_EQ(grid.at(i, 3, 1) < grid.at(3, 3, 1), line) << i;
        EXPECT_EQ(grid.at(3, i, 1) < grid.at(3, 3, 1), line) << i;
    }
    EXPECT_EQ(deriveAlbedo(map).pixels, albedo.pixels);  // deterministic
}

TEST(GeneratorGradient, CentralDifferencesPerUvUnit) {
    // sin(2 pi 2 u): dh/du = 0.5 * 2 pi 2 cos(2 pi 2 u) * amplitude; central differences with
    // 128 texels are within 0.2% of that (the error of the difference is ~(2 pi 2 / 128)^2 / 6).
    const GeneratorSpec s =
        spec("sine", 128, 32, {{"frequency_u", 2}, {"frequency_v", 0}, {"amplitude", 0.5}});
    const HeightMap map = generateHeightMap(s);
    for (Wrap wrap : {Wrap::Repeat, Wrap::Clamp}) {
        const Image g = heightGradient(map, wrap);
        ASSERT_EQ(g.channels, 2);
        for (int i = 1; i < 127; ++i) {
            const double u = (i + 0.5) / 128.0;
            const double expected = 0.25 * 4 * M_PI * std::cos(4 * M_PI * u);
            EXPECT_NEAR(g.at(i, 5, 0), expected, 0.01) << i;
            EXPECT_NEAR(g.at(i, 5, 1), 0.0, 1e-5) << i;
        }
    }
    // Edges: repeat wraps, clamp is one-sided.
    const Image repeat = heightGradient(map, Wrap::Repeat);
    const Image clamp = heightGradient(map, Wrap::Clamp);
    auto h = [&](int i) { return double(map.texel(i, 0, Wrap::Repeat)); };
    EXPECT_NEAR(repeat.at(0, 0, 0), (h(1) - h(127)) * 64, 1e-4);
    EXPECT_NEAR(clamp.at(0, 0, 0), (h(1) - h(0)) * 128, 1e-4);
    EXPECT_NEAR(clamp.at(127, 0, 0), (h(127) - h(126)) * 128, 1e-4);
    // A 1-texel axis has no slope.
    const Image one = heightGradient(generateHeightMap(spec("noise", 1, 9)), Wrap::Repeat);
    for (int j = 0; j < 9; ++j) EXPECT_EQ(one.at(0, j, 0), 0.0f);
}

}  // namespace
}  // namespace plab
