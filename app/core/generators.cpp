// Procedural height maps, the derived albedo and the height gradient (see generators.h).
// Every generator is a function of uv that is 1-periodic through integer counts and lattice
// periods; noise comes from an integer hash of (x, y, seed), so maps are bit-identical everywhere.
//
// [SECTION] Hash and number formatting
// [SECTION] Generators: one function of (params, u, v) each
// [SECTION] Tables and validation
// [SECTION] Height map, albedo, gradient
#include "core/generators.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <stdexcept>

#include "core/limits.h"

namespace plab {
namespace {

//-------------------------------------------------------------------------------------------------
// [SECTION] Hash and number formatting
//-------------------------------------------------------------------------------------------------

constexpr double kTwoPi = 6.283185307179586476925;

constexpr uint32_t kPrime1 = 2654435761u;  // xxHash32 primes
constexpr uint32_t kPrime2 = 2246822519u;
constexpr uint32_t kPrime3 = 3266489917u;
constexpr uint32_t kPrime4 = 668265263u;
constexpr uint32_t kPrime5 = 374761393u;

constexpr uint32_t rotl(uint32_t x, int r) {
    return (x << r) | (x >> (32 - r));
}

// xxHash32-style mix of two lattice coordinates and a seed; unsigned arithmetic wraps, so the
// result is the same on every compiler and standard library.
constexpr uint32_t hash3(uint32_t x, uint32_t y, uint32_t seed) {
    uint32_t h = seed + kPrime5 + 8u;
    h = rotl(h + x * kPrime3, 17) * kPrime4;
    h = rotl(h + y * kPrime3, 17) * kPrime4;
    h ^= h >> 15;
    h *= kPrime2;
    h ^= h >> 13;
    h *= kPrime3;
    h ^= h >> 16;
    return h;
}

// In [0, 1), 24 bits.
constexpr double hash01(uint32_t x, uint32_t y, uint32_t seed) {
    return double(hash3(x, y, seed) >> 8) * (1.0 / 16777216.0);
}

// Non-negative remainder: wraps lattice and cell indices so each pattern repeats per tile.
int64_t wrapIndex(int64_t i, int64_t n) {
    const int64_t r = i % n;
    return r < 0 ? r + n : r;
}

uint32_t toSeed(double v) {
    return uint32_t(int64_t(v));
}

std::string formatNumber(double v) {
    if (std::isnan(v)) return "nan";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    std::ostringstream out;
    out.precision(10);
    out << v;
    return out.str();
}

double smoothQuintic(double t) {
    return t * t * t * (t * (t * 6.0 - 15.0) + 10.0);
}

//-------------------------------------------------------------------------------------------------
// [SECTION] Generators: one function of (params, u, v) each
//-------------------------------------------------------------------------------------------------

struct Context {
    const double* p;  // parameter values in table order
    int width;
    int height;
};

// Running-bond bricks: odd rows (of the tile's `rows`) shift by half a brick, so the bond stays
// periodic for any row count. Mortar is at height 0; a brick's top is 1 - variation * hash and
// its bevel a linear ramp from the mortar edge. Widths are fractions of a brick's height (1/rows v).
double bricks(const Context& c, double u, double v) {
    const int rows = int(c.p[0]), columns = int(c.p[1]);
    const double mortar = c.p[2], bevel = c.p[3], variation = c.p[4];
    const uint32_t seed = toSeed(c.p[5]);
    const double y = v * rows;
    const double row = std::floor(y);
    const int64_t rowIndex = wrapIndex(int64_t(row), rows);
    const double shift = (rowIndex & 1) ? 0.5 : 0.0;
    const double x = u * columns - shift;
    const double column = std::floor(x);
    const int64_t columnIndex = wrapIndex(int64_t(column), columns);
    const double fx = x - column, fy = y - row;
    // Distance to the brick's edge in units of brick height (a brick is rows/columns as wide).
    const double dx = std::min(fx, 1.0 - fx) * double(rows) / double(columns);
    const double dy = std::min(fy, 1.0 - fy);
    const double inside = std::min(dx, dy) - 0.5 * mortar;
    if (inside <= 0.0) return 0.0;
    const double ramp = bevel > 0.0 ? std::min(1.0, inside / bevel) : 1.0;
    const double top = 1.0 - variation * hash01(uint32_t(columnIndex), uint32_t(rowIndex), seed);
    return top * ramp;
}

// Cell coordinates in [-0.5, 0.5) about the centre of the cell of a count x count grid.
void cellLocal(double u, double v, int count, double& fx, double& fy) {
    const double x = u * count, y = v * count;
    fx = x - std::floor(x) - 0.5;
    fy = y - std::floor(y) - 0.5;
}

double bumps(const Context& c, double u, double v) {
    double fx = 0.0, fy = 0.0;
    cellLocal(u, v, int(c.p[0]), fx, fy);
    const double radius = c.p[1];
    const double q = (fx * fx + fy * fy) / (radius * radius);
    return q < 1.0 ? std::sqrt(1.0 - q) : 0.0;
}

double sine(const Context& c, double u, double v) {
    const double amplitude = c.p[2];
    return 0.5 + 0.5 * amplitude * (std::sin(kTwoPi * c.p[0] * u) + std::sin(kTwoPi * c.p[1] * v));
}

double pyramids(const Context& c, double u, double v) {
    double fx = 0.0, fy = 0.0;
    cellLocal(u, v, int(c.p[0]), fx, fy);
    return 1.0 - 2.0 * std::max(std::abs(fx), std::abs(fy));
}

// Square pillars of height 1 on a floor of 0: vertical walls, thin when `width` is small.
double pillars(const Context& c, double u, double v) {
    double fx = 0.0, fy = 0.0;
    cellLocal(u, v, int(c.p[0]), fx, fy);
    const double half = 0.5 * c.p[1];
    return (std::abs(fx) < half && std::abs(fy) < half) ? 1.0 : 0.0;
}

// A staircase of `count` terraces per tile at heights 1/count .. 1, rising along u (direction 0)
// or v (direction 1); it falls back to the first step at each tile edge (a cliff of 1 - 1/count).
double steps(const Context& c, double u, double v) {
    const int count = int(c.p[0]);
    const double t = c.p[1] < 0.5 ? u : v;
    const int64_t k = wrapIndex(int64_t(std::floor(t * count)), count);
    return double(k + 1) / double(count);
}

// Periodic 2D gradient (Perlin) noise with a lattice of period x period cells per tile.
constexpr double kDiagonal = 0.70710678118654752;
constexpr std::array<std::array<double, 2>, 8> kGradients = {{{1.0, 0.0},
                                                              {-1.0, 0.0},
                                                              {0.0, 1.0},
                                                              {0.0, -1.0},
                                                              {kDiagonal, kDiagonal},
                                                              {-kDiagonal, kDiagonal},
                                                              {kDiagonal, -kDiagonal},
                                                              {-kDiagonal, -kDiagonal}}};

double gradientNoise(double x, double y, int64_t period, uint32_t seed) {
    const double x0 = std::floor(x), y0 = std::floor(y);
    const double fx = x - x0, fy = y - y0;
    const int64_t ix = int64_t(x0), iy = int64_t(y0);
    auto corner = [&](int64_t dx, int64_t dy) {
        const auto hx = uint32_t(wrapIndex(ix + dx, period)), hy = uint32_t(wrapIndex(iy + dy, period));
        const auto& g = kGradients[hash3(hx, hy, seed) & 7u];
        return g[0] * (fx - double(dx)) + g[1] * (fy - double(dy));
    };
    const double sx = smoothQuintic(fx), sy = smoothQuintic(fy);
    const double a = corner(0, 0) + sx * (corner(1, 0) - corner(0, 0));
    const double b = corner(0, 1) + sx * (corner(1, 1) - corner(0, 1));
    return a + sy * (b - a);
}

// fBm: octave o has period frequency * 2^o (so every octave tiles) and amplitude gain^o. The sum
// is mapped to [0, 1] by 0.5 + 0.5 * sum / (0.7 * total amplitude) and clamped: |Perlin| <= 0.71
// with these unit gradients, so the clamp is reached only at rare extremes.
double noise(const Context& c, double u, double v) {
    const int octaves = int(c.p[0]);
    const auto frequency = int64_t(c.p[1]);
    const double gain = c.p[2];
    const uint32_t seed = toSeed(c.p[3]);
    double sum = 0.0, amplitude = 1.0, total = 0.0;
    for (int o = 0; o < octaves; ++o) {
        const int64_t period = frequency << o;
        sum += amplitude *
               gradientNoise(u * double(period), v * double(period), period, seed + uint32_t(o) * kPrime1);
        total += amplitude;
        amplitude *= gain;
    }
    return std::clamp(0.5 + 0.5 * sum / (0.7 * total), 0.0, 1.0);
}

// One-texel spikes of `height` on a floor of 0: texel (i, j) of the spec's grid is a spike when
// its hash falls below `density`.
double spikes(const Context& c, double u, double v) {
    const auto i = wrapIndex(int64_t(std::floor(u * c.width)), c.width);
    const auto j = wrapIndex(int64_t(std::floor(v * c.height)), c.height);
    return hash01(uint32_t(i), uint32_t(j), toSeed(c.p[2])) < c.p[0] ? c.p[1] : 0.0;
}

// Periodic offset of a from b on the unit torus, per axis in [-0.5, 0.5).
double torusDelta(double a, double b) {
    const double d = a - b;
    return d - std::floor(d + 0.5);
}

// A plateau at 1 with `count` round pits of full depth (floor 0, vertical walls): centres and radii
// (in [radius_min, radius_max], fractions of the tile) by hash; pits may overlap and wrap across
// the tile edge. What a ray at a grazing angle must not step over: a pit's far wall.
double pits(const Context& c, double u, double v) {
    const int count = int(c.p[0]);
    const double rMin = std::min(c.p[1], c.p[2]), rMax = std::max(c.p[1], c.p[2]);
    const uint32_t seed = toSeed(c.p[3]);
    for (int k = 0; k < count; ++k) {
        const double cu = hash01(uint32_t(k), 0u, seed), cv = hash01(uint32_t(k), 1u, seed);
        const double r = rMin + (rMax - rMin) * hash01(uint32_t(k), 2u, seed);
        const double du = torusDelta(u, cu), dv = torusDelta(v, cv);
        if (du * du + dv * dv < r * r) return 0.0;
    }
    return 1.0;
}

// A plate at 1 pierced by small square holes to a floor of 0, one per cell of a count x count
// grid, each placed by hash within its cell: narrow shafts a coarse march steps across.
double holes(const Context& c, double u, double v) {
    const int count = int(c.p[0]);
    const double size = c.p[1];  // "width"
    const uint32_t seed = toSeed(c.p[2]);
    const double x = u * count, y = v * count;
    const double cx = std::floor(x), cy = std::floor(y);
    const auto i = uint32_t(wrapIndex(int64_t(cx), count)), j = uint32_t(wrapIndex(int64_t(cy), count));
    // The hole's low corner in the cell, so that it stays inside it.
    const double ox = (1.0 - size) * hash01(i, j, seed), oy = (1.0 - size) * hash01(i, j, seed + 1u);
    const double fx = x - cx - ox, fy = y - cy - oy;
    return (fx >= 0.0 && fx < size && fy >= 0.0 && fy < size) ? 0.0 : 1.0;
}

// Thin walls of height 1 on a floor of 0 along the lines of a count x count grid: rooms whose walls
// are `thickness` of a cell thick (about two texels at the defaults on 256^2).
double thinWalls(const Context& c, double u, double v) {
    double fx = 0.0, fy = 0.0;
    cellLocal(u, v, int(c.p[0]), fx, fy);
    const double half = 0.5 * c.p[1];
    return (0.5 - std::abs(fx) < half || 0.5 - std::abs(fy) < half) ? 1.0 : 0.0;
}

// Hexagonal tiles: the Voronoi cells of the lattice ((i + (j odd) / 2) / columns, j / rows), rows
// even so that it tiles, with grout at 0 where a point is within grout / 2 (of a cell's height
// 1 / rows) of the cell's edge, a bevel ramp inside it and a hashed top in [1 - variation, 1].
double hexTiles(const Context& c, double u, double v) {
    const int columns = int(c.p[0]), rows = 2 * int(c.p[1]);
    const double grout = c.p[2], bevel = c.p[3], variation = c.p[4];
    const uint32_t seed = toSeed(c.p[5]);
    const double jy = std::floor(v * rows);
    struct Site {
        double u, v;
        int64_t i, j;
    };
    std::array<Site, 12> sites{};
    size_t n = 0;
    for (int dj = -1; dj <= 1; ++dj) {
        const int64_t j = int64_t(jy) + dj;
        const double shift = (wrapIndex(j, rows) & 1) ? 0.5 : 0.0;
        const double ix = std::floor(u * columns - shift);
        for (int di = -1; di <= 2 && n < sites.size(); ++di) {
            const int64_t i = int64_t(ix) + di;
            sites[n++] = {(double(i) + shift) / columns, double(j) / rows + 0.5 / rows, wrapIndex(i, columns),
                          wrapIndex(j, rows)};
        }
    }
    size_t best = 0;
    double bestD = 1e300;
    for (size_t k = 0; k < n; ++k) {
        const double du = u - sites[k].u, dv = v - sites[k].v, d = du * du + dv * dv;
        if (d < bestD) bestD = d, best = k;
    }
    // Distance to the nearest bisector: (|p - b|^2 - |p - a|^2) / (2 |b - a|).
    double edge = 1e300;
    for (size_t k = 0; k < n; ++k) {
        if (k == best) continue;
        const double du = u - sites[k].u, dv = v - sites[k].v;
        const double bu = sites[k].u - sites[best].u, bv = sites[k].v - sites[best].v;
        edge = std::min(edge, (du * du + dv * dv - bestD) / (2.0 * std::sqrt(bu * bu + bv * bv)));
    }
    const double inside = edge * rows - 0.5 * grout;  // in cell heights
    if (inside <= 0.0) return 0.0;
    const double ramp = bevel > 0.0 ? std::min(1.0, inside / bevel) : 1.0;
    const double top =
        1.0 - variation * hash01(uint32_t(sites[best].i), uint32_t(sites[best].j), seed);
    return top * ramp;
}

double constant(const Context& c, double, double) {
    return c.p[0];
}

//-------------------------------------------------------------------------------------------------
// [SECTION] Tables and validation
//-------------------------------------------------------------------------------------------------

using GeneratorFunction = double (*)(const Context&, double, double);

constexpr double kSeedMax = 4294967295.0;

struct Entry {
    GeneratorInfo info;
    GeneratorFunction function;
};

const std::vector<Entry>& entries() {
    static const std::vector<Entry> kEntries = {
        {{"bricks",
          "running-bond bricks with mortar, bevelled edges and a hashed height per brick",
          {{"rows", 8, 1, 64, "brick rows per tile (even keeps the running bond across the tile edge)", true},
           {"columns", 4, 1, 64, "bricks per row per tile", true},
           {"mortar", 0.08, 0, 0.4, "mortar width, fraction of a brick's height", false},
           {"bevel", 0.1, 0, 0.5, "width of the edge ramp, fraction of a brick's height (0 = vertical)",
            false},
           {"variation", 0.2, 0, 1, "brick tops lie in [1 - variation, 1], by hash", false},
           {"seed", 0, 0, kSeedMax, "seed of the per-brick variation", true}}},
         bricks},
        {{"bumps",
          "hemispherical bumps on a square grid",
          {{"count", 4, 1, 64, "bumps per tile along u and v", true},
           {"radius", 0.4, 0.05, 0.5, "bump radius, fraction of a grid cell", false}}},
         bumps},
        {{"sine",
          "0.5 + amplitude / 2 * (sin(2 pi fu u) + sin(2 pi fv v))",
          {{"frequency_u", 4, 0, 64, "waves per tile along u", true},
           {"frequency_v", 2, 0, 64, "waves per tile along v", true},
           {"amplitude", 0.5, 0, 0.5, "half the peak-to-peak height of the sum", false}}},
         sine},
        {{"pyramids",
          "square pyramids on a grid, apex 1, base 0",
          {{"count", 4, 1, 64, "pyramids per tile along u and v", true}}},
         pyramids},
        {{"pillars",
          "thin square pillars of height 1 on a floor of 0 (vertical walls)",
          {{"count", 8, 1, 64, "pillars per tile along u and v", true},
           {"width", 0.25, 0.01, 1, "pillar width, fraction of a grid cell", false}}},
         pillars},
        {{"steps",
          "a staircase of terraces at 1/count .. 1, falling back at the tile edge",
          {{"count", 8, 1, 64, "terraces per tile", true},
           {"direction", 0, 0, 1, "0: rises along u, 1: rises along v", true}}},
         steps},
        {{"noise",
          "fBm of periodic gradient noise",
          {{"octaves", 5, 1, 10, "octaves; each doubles the frequency", true},
           {"frequency", 4, 1, 64, "lattice cells per tile of the first octave", true},
           {"gain", 0.5, 0, 1, "amplitude ratio between octaves", false},
           {"seed", 0, 0, kSeedMax, "noise seed", true}}},
         noise},
        {{"spikes",
          "one-texel spikes at hashed texels on a floor of 0",
          {{"density", 0.01, 0, 1, "fraction of texels that are spikes", false},
           {"height", 1, 0, 1, "spike height", false},
           {"seed", 0, 0, kSeedMax, "spike placement seed", true}}},
         spikes},
        {{"pits",
          "a plateau at 1 with round pits of full depth at hashed places (vertical walls)",
          {{"count", 60, 1, 512, "pits per tile", true},
           {"radius_min", 2.0 / 256.0, 0.001, 0.25, "smallest pit radius, fraction of the tile", false},
           {"radius_max", 12.0 / 256.0, 0.001, 0.25, "largest pit radius, fraction of the tile", false},
           {"seed", 0, 0, kSeedMax, "placement seed", true}}},
         pits},
        {{"holes",
          "a plate at 1 pierced by one small square hole to 0 per grid cell, placed by hash",
          {{"count", 16, 1, 64, "cells per tile along u and v", true},
           {"width", 0.2, 0.01, 0.9, "hole side, fraction of a cell", false},
           {"seed", 0, 0, kSeedMax, "placement seed", true}}},
         holes},
        {{"thin_walls",
          "thin walls of height 1 on a floor of 0 along a square grid (rooms)",
          {{"count", 8, 1, 64, "rooms per tile along u and v", true},
           {"thickness", 0.08, 0.001, 0.5, "wall thickness, fraction of a room (a wall narrower than a texel may fall between texel centres)", false}}},
         thinWalls},
        {{"hex_tiles",
          "hexagonal tiles with grout, bevelled edges and a hashed height per tile",
          {{"columns", 8, 1, 64, "tiles per row per tile", true},
           {"row_pairs", 5, 1, 32, "pairs of tile rows per tile (rows are offset by half a tile)", true},
           {"grout", 0.08, 0, 0.5, "grout width, fraction of a row's height", false},
           {"bevel", 0.1, 0, 0.5, "width of the edge ramp, fraction of a row's height (0 = vertical)", false},
           {"variation", 0.2, 0, 1, "tile tops lie in [1 - variation, 1], by hash", false},
           {"seed", 0, 0, kSeedMax, "seed of the per-tile variation", true}}},
         hexTiles},
        {{"constant", "the same height everywhere", {{"value", 0.5, 0, 1, "the height", false}}}, constant},
    };
    return kEntries;
}

const Entry* findEntry(std::string_view name) {
    for (const auto& e : entries())
        if (name == e.info.name) return &e;
    return nullptr;
}

[[noreturn]] void fail(const std::string& generator, const std::string& what) {
    throw std::invalid_argument("generator \"" + generator + "\": " + what);
}

struct Resolved {
    const Entry* entry = nullptr;
    std::array<double, 8> values{};
};

Resolved resolve(const GeneratorSpec& spec) {
    Resolved r;
    r.entry = findEntry(spec.name);
    if (!r.entry)
        throw std::invalid_argument("unknown generator \"" + spec.name + "\" (known: " + generatorNameList() +
                                    ")");
    const auto& params = r.entry->info.params;
    if (!kMapSizeRange.contains(spec.width) || !kMapSizeRange.contains(spec.height))
        fail(spec.name, "size " + std::to_string(spec.width) + "x" + std::to_string(spec.height) +
                            " is outside [" + formatNumber(kMapSizeRange.min) + ", " +
                            formatNumber(kMapSizeRange.max) + "] texels per side");
    for (const auto& [key, value] : spec.params) {
        const auto it = std::find_if(params.begin(), params.end(),
                                     [&key = key](const GeneratorParamInfo& p) { return key == p.key; });
        if (it == params.end()) {
            std::string known;
            for (const auto& p : params) known += (known.empty() ? "" : ", ") + std::string(p.key);
            fail(spec.name, "unknown parameter \"" + key + "\" (known: " + known + ")");
        }
        const std::string name = "parameter \"" + key + "\": " + formatNumber(value);
        if (!std::isfinite(value)) fail(spec.name, name + " is not a finite number");
        if (value < it->min || value > it->max)
            fail(spec.name,
                 name + " is outside [" + formatNumber(it->min) + ", " + formatNumber(it->max) + "]");
        if (it->integer && value != std::floor(value)) fail(spec.name, name + " is not a whole number");
    }
    for (size_t k = 0; k < params.size(); ++k) {
        const auto it = spec.params.find(params[k].key);
        r.values[k] = it == spec.params.end() ? params[k].defaultValue : it->second;
    }
    return r;
}

}  // namespace

const std::vector<GeneratorInfo>& generators() {
    static const std::vector<GeneratorInfo> kInfos = [] {
        std::vector<GeneratorInfo> infos;
        for (const auto& e : entries()) infos.push_back(e.info);
        return infos;
    }();
    return kInfos;
}

const GeneratorInfo* findGenerator(std::string_view name) {
    const Entry* e = findEntry(name);
    if (!e) return nullptr;
    // Point into generators(), not into the private table, so callers see one set of objects.
    for (const auto& info : generators())
        if (name == info.name) return &info;
    return nullptr;
}

std::string generatorNameList() {
    std::string list;
    for (const auto& e : entries()) list += (list.empty() ? "" : ", ") + std::string(e.info.name);
    return list;
}

void validateGeneratorSpec(const GeneratorSpec& spec) {
    (void)resolve(spec);
}

double generatorHeightAt(const GeneratorSpec& spec, double u, double v) {
    const Resolved r = resolve(spec);
    const Context c{r.values.data(), spec.width, spec.height};
    return std::clamp(r.entry->function(c, u, v), 0.0, 1.0);
}

//-------------------------------------------------------------------------------------------------
// [SECTION] Height map, albedo, gradient
//-------------------------------------------------------------------------------------------------

HeightMap generateHeightMap(const GeneratorSpec& spec) {
    const Resolved r = resolve(spec);
    const Context c{r.values.data(), spec.width, spec.height};
    std::vector<float> texels(size_t(spec.width) * size_t(spec.height));
    for (int j = 0; j < spec.height; ++j) {
        const double v = (j + 0.5) / spec.height;
        for (int i = 0; i < spec.width; ++i) {
            const double u = (i + 0.5) / spec.width;
            texels[size_t(j) * size_t(spec.width) + size_t(i)] =
                float(std::clamp(r.entry->function(c, u, v), 0.0, 1.0));
        }
    }
    return HeightMap(spec.width, spec.height, std::move(texels));
}

namespace {

// Texel i of an n-texel axis is on a grid line when its span [i/n, (i+1)/n) holds a multiple of 1/8.
bool onGridLine(int i, int n) {
    return n >= 16 && (int64_t(i) * 8) % n < 8;
}

}  // namespace

Image deriveAlbedo(const HeightMap& map) {
    struct Stop {
        float h, r, g, b;
    };
    constexpr std::array<Stop, 3> kRamp = {
        {{0.0f, 0.16f, 0.09f, 0.05f}, {0.5f, 0.60f, 0.42f, 0.27f}, {1.0f, 0.93f, 0.90f, 0.83f}}};
    constexpr float kLineFactor = 0.8f;
    Image out(map.width(), map.height(), 3);
    for (int j = 0; j < map.height(); ++j) {
        for (int i = 0; i < map.width(); ++i) {
            const float h = std::clamp(map.texel(i, j, Wrap::Clamp), 0.0f, 1.0f);
            const size_t k = h < kRamp[1].h ? 0 : 1;
            const float t = (h - kRamp[k].h) / (kRamp[k + 1].h - kRamp[k].h);
            const float line =
                (onGridLine(i, map.width()) || onGridLine(j, map.height())) ? kLineFactor : 1.0f;
            out.at(i, j, 0) = line * (kRamp[k].r + t * (kRamp[k + 1].r - kRamp[k].r));
            out.at(i, j, 1) = line * (kRamp[k].g + t * (kRamp[k + 1].g - kRamp[k].g));
            out.at(i, j, 2) = line * (kRamp[k].b + t * (kRamp[k + 1].b - kRamp[k].b));
        }
    }
    return out;
}

namespace {

// Derivative along one axis at index i of n, per uv unit: texels are 1/n apart.
double axisDerivative(double prev, double here, double next, int i, int n, Wrap wrap) {
    if (n == 1) return 0.0;
    if (wrap == Wrap::Clamp) {
        if (i == 0) return (next - here) * n;
        if (i == n - 1) return (here - prev) * n;
    }
    return (next - prev) * n * 0.5;
}

}  // namespace

Image heightGradient(const HeightMap& map, Wrap wrap) {
    const int w = map.width(), h = map.height();
    Image out(w, h, 2);
    for (int j = 0; j < h; ++j) {
        for (int i = 0; i < w; ++i) {
            const double here = map.texel(i, j, wrap);
            out.at(i, j, 0) =
                float(axisDerivative(map.texel(i - 1, j, wrap), here, map.texel(i + 1, j, wrap), i, w, wrap));
            out.at(i, j, 1) =
                float(axisDerivative(map.texel(i, j - 1, wrap), here, map.texel(i, j + 1, wrap), j, h, wrap));
        }
    }
    return out;
}

}  // namespace plab
