// Normal maps in the lit picture, on the plane seen from straight above (orthographic, so E is the
// same everywhere) with technique `flat` (uv = To, known analytically) and a constant albedo:
//  - analytic maps tilted along +u (red) and along -v (green, "up" in the image), written as 8-bit
//    PNG files by the test: the side whose normals face the light is brighter than the flat
//    picture, the other darker; each picture matches a CPU oracle of lighting.glsl's Blinn-Phong
//    (bilinear between the decoded unit normals, renormalised) within one 8-bit step (1.5/255,
//    replay's rule on the recording renderer) at every covered pixel; the directx reading of the
//    green-flipped file gives the same picture as the opengl reading of the original (measured:
//    identical, asserted within 1/255).
//  - a normal map baked in the opengl convention from a height map's own gradient lights the
//    plane as that height map's gradient does (pixel centres on texel centres, where both are
//    the same vector: within 1.5/255); the same file read as directx does not (the green sign).
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <glm/glm.hpp>

#include "core/camera.h"
#include "core/normal_map.h"
#include "gl_fixture.h"
#include "io/image_io.h"

namespace plab::test {
namespace {
namespace fs = std::filesystem;

constexpr double kOneStep = 1.5 / 255.0;

fs::path outDir() {
    const fs::path d = fs::path(PLAB_TEST_OUTPUT_DIR) / "normal_map";
    fs::create_directories(d);
    return d;
}

// Plane, `flat`, top-down orthographic covering the plane exactly; light from `light` (world).
Preset topDown(glm::vec3 light, int size, const std::string& heightGenerator = "constant") {
    Preset p = makePreset(TechniqueKind::Flat, heightGenerator, MeshKind::Plane, 90.0f, 0.05f, 1.0f, {size, size});
    p.camera.azimuthDeg = 0.0f;
    p.camera.projection = Projection::Orthographic;
    p.camera.orthoHeight = 2.0f;
    p.albedo.generator = "constant";
    p.albedo.color = {0.6f, 0.6f, 0.6f};
    p.light = Light{};
    p.light->direction = light;
    p.light->ambient = 0.1f;
    p.effects = {"lighting"};
    return p;
}

struct Frame {
    Image color;  // sRGB-encoded, as the PNG would hold
    RenderTargets targets;
};

Frame draw(const Preset& p, const Image& normals = Image()) {
    const HeightMap map = generateHeightMap(p.heightMap.generator);
    Image albedo(1, 1, 3);
    for (int c = 0; c < 3; ++c) albedo.at(0, 0, c) = p.albedo.color[c];
    Renderer& r = glRenderer();
    r.setScene(p, map, albedo, normals);
    EXPECT_EQ(r.variant().normalMap, p.normalMap.has_value());
    r.render();
    Frame f;
    f.targets = r.readback(true);
    f.color = f.targets.color;
    return f;
}

// Writes an 8-bit PNG of encodeNormal(n(u, v)) at texel centres and returns its path.
template <class F>
std::string writeNormalPng(const std::string& name, int size, NormalConvention c, F normalAt) {
    Image img(size, size, 3);
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            const glm::vec3 e = encodeNormal(glm::normalize(normalAt((x + 0.5) / size, (y + 0.5) / size)), c);
            for (int k = 0; k < 3; ++k) img.at(x, y, k) = e[k];
        }
    const std::string path = (outDir() / name).string();
    writePng8(img, path);
    return path;
}

// The same file with green mirrored (what a tool converting opengl <-> directx writes).
std::string flipGreen(const std::string& from, const std::string& name) {
    Image img = readImage(from, 0, 3);
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) img.at(x, y, 1) = 1.0f - img.at(x, y, 1);
    const std::string path = (outDir() / name).string();
    writePng8(img, path);
    return path;
}

// Bilinear between texel centres, repeat (docs/design.md "Units and spaces"), renormalised as the
// shader does.
glm::dvec3 sampleNormal(const Image& n, double u, double v) {
    const double x = u * n.width - 0.5, y = v * n.height - 0.5;
    const double fx = std::floor(x), fy = std::floor(y);
    const double ax = x - fx, ay = y - fy;
    auto texel = [&](int64_t i, int64_t j) {
        const int ii = int(((i % n.width) + n.width) % n.width), jj = int(((j % n.height) + n.height) % n.height);
        return glm::dvec3(n.at(ii, jj, 0), n.at(ii, jj, 1), n.at(ii, jj, 2));
    };
    const int64_t i = int64_t(fx), j = int64_t(fy);
    const glm::dvec3 m = (1 - ay) * ((1 - ax) * texel(i, j) + ax * texel(i + 1, j)) +
                         ay * ((1 - ax) * texel(i, j + 1) + ax * texel(i + 1, j + 1));
    return glm::length(m) > 1e-6 ? glm::normalize(m) : glm::dvec3(0, 0, 1);
}

double srgb(double c) {
    c = std::clamp(c, 0.0, 1.0);
    return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
}

// The oracle: lighting.glsl's Blinn-Phong on the plane (dP/du = (2, 0, 0), dP/dv = (0, -2, 0),
// n = +Z: world (x, y, z) is texture space (x, -y, z) up to scale), encoded to sRGB.
struct Oracle {
    double worst = 0.0;
    int checked = 0;
};
Oracle compareWithOracle(const Preset& p, const Frame& f, const Image& normals) {
    const CameraFrame cam = cameraFrame(p.camera, 1.0f);
    const glm::dvec3 Lw = glm::normalize(glm::dvec3(p.light->direction));
    const glm::dvec3 L = glm::normalize(glm::dvec3(Lw.x, -Lw.y, Lw.z));
    const glm::dvec3 toEye = -glm::dvec3(cam.forward);
    const glm::dvec3 E = glm::normalize(glm::dvec3(toEye.x, -toEye.y, toEye.z));
    const glm::dvec3 H = glm::normalize(L + E);
    Oracle o;
    for (int y = 0; y < p.renderSize.y; ++y)
        for (int x = 0; x < p.renderSize.x; ++x) {
            const WorldRay ray = pixelRay(cam, p.renderSize, {x, y});
            const glm::dvec3 P = ray.origin + (-ray.origin.z / ray.direction.z) * ray.direction;
            if (std::abs(P.x) > 0.97 || std::abs(P.y) > 0.97) continue;
            EXPECT_TRUE(f.targets.covered(x, y));
            const glm::dvec3 n = sampleNormal(normals, (P.x + 1.0) / 2.0, (1.0 - P.y) / 2.0);
            const double diffuse = std::max(glm::dot(n, L), 0.0);
            const double spec = diffuse > 0.0 ? std::pow(std::max(glm::dot(n, H), 0.0), 48.0) * 0.25 : 0.0;
            for (int c = 0; c < 3; ++c) {
                const double lin = p.albedo.color[c] * (p.light->ambient + diffuse) + spec;
                o.worst = std::max(o.worst, std::abs(srgb(lin) - f.color.at(x, y, c)));
            }
            ++o.checked;
        }
    return o;
}

double meanRed(const Frame& f, int x0, int x1, int y0, int y1) {
    double sum = 0.0;
    int n = 0;
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) sum += f.color.at(x, y, 0), ++n;
    return sum / n;
}

double maxDifference(const Image& a, const Image& b) {
    double worst = 0.0;
    for (size_t i = 0; i < a.pixels.size(); ++i) worst = std::max(worst, double(std::abs(a.pixels[i] - b.pixels[i])));
    return worst;
}

struct TiltCase {
    const char* name;
    glm::vec3 light;  // world
    // The analytic normal at (u, v), texture space: tilted toward the light on one half.
    glm::dvec3 (*normal)(double u, double v);
    // The half facing the light, as image rows/columns [x0, x1) x [y0, y1) of a 64 x 64 frame,
    // and the opposite half.
    glm::ivec4 facing, away;
};

// Red: n.u = 0.6 sin(2 pi u) > 0 on u in (0, 1/2), the left half of the image (u = +X = right).
// Green: n.v = 0.6 sin(2 pi v) < 0 on v in (1/2, 1), the bottom half; -v is up the image, +Y in
// the world, where the light is: those normals face it. Bands keep a few pixels off the zeros.
const TiltCase kTilts[] = {
    {"red_tilts_along_u", {0.6f, 0.0f, 0.8f},
     [](double u, double) { return glm::dvec3(0.6 * std::sin(6.283185307179586 * u), 0.0, 1.0); },
     {6, 26, 4, 60}, {38, 58, 4, 60}},
    {"green_tilts_along_v", {0.0f, 0.6f, 0.8f},
     [](double, double v) { return glm::dvec3(0.0, 0.6 * std::sin(6.283185307179586 * v), 1.0); },
     {4, 60, 38, 58}, {4, 60, 6, 26}},
};

class NormalMapTilt : public testing::TestWithParam<TiltCase> {};

TEST_P(NormalMapTilt, TheSideFacingTheLightIsBrighterInBothConventions) {
    const TiltCase& c = GetParam();
    constexpr int kSize = 64, kMap = 16;
    Preset plain = topDown(c.light, kSize);
    const Frame flat = draw(plain);

    auto normalAt = [&](double u, double v) { return glm::vec3(c.normal(u, v)); };
    const std::string gl = writeNormalPng(std::string(c.name) + "_opengl.png", kMap, NormalConvention::OpenGl, normalAt);
    const std::string dx = flipGreen(gl, std::string(c.name) + "_directx.png");
    Image pictures[2];
    for (NormalConvention convention : {NormalConvention::OpenGl, NormalConvention::DirectX}) {
        SCOPED_TRACE(normalConventionName(convention));
        Preset p = plain;
        p.normalMap = NormalMapSource{convention == NormalConvention::OpenGl ? gl : dx, convention};
        const Image normals = loadNormalMap(*p.normalMap);
        const Frame f = draw(p, normals);
        pictures[int(convention)] = f.color;
        const double flatRed = meanRed(flat, 4, 60, 4, 60);
        const double facing = meanRed(f, c.facing.x, c.facing.y, c.facing.z, c.facing.w);
        const double away = meanRed(f, c.away.x, c.away.y, c.away.z, c.away.w);
        std::printf("[normal map] %s %s: facing %.3f, flat %.3f, away %.3f\n", c.name,
                    normalConventionName(convention), facing, flatRed, away);
        EXPECT_GT(facing, flatRed + 0.03);
        EXPECT_LT(away, flatRed - 0.03);
        const Oracle o = compareWithOracle(p, f, normals);
        std::printf("[normal map] %s %s: worst difference from the oracle %.4f (%d pixels)\n", c.name,
                    normalConventionName(convention), o.worst, o.checked);
        EXPECT_GT(o.checked, 3000);
        EXPECT_LE(o.worst, kOneStep);
        if (o.worst > kOneStep) writePng8(f.color, (outDir() / (std::string(c.name) + ".actual.png")).string());
    }
    const double between = maxDifference(pictures[0], pictures[1]);
    std::printf("[normal map] %s: opengl vs directx of the flipped file: max %.4f\n", c.name, between);
    EXPECT_LE(between, 1.0 / 255.0 + 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Table, NormalMapTilt, testing::ValuesIn(kTilts),
                         [](const testing::TestParamInfo<TiltCase>& i) { return std::string(i.param.name); });

TEST(NormalMap, BakedFromAHeightMapLightsAsItsGradientAndOnlyAsOpengl) {
    constexpr int kSize = 64;  // map and frame alike: pixel centres on texel centres
    Preset plain = topDown({0.3f, 0.5f, 0.8f}, kSize, "sine");
    plain.technique.heightScale = 0.05f;
    plain.heightMap.generator.width = kSize;
    plain.heightMap.generator.height = kSize;
    plain.heightMap.generator.params = {{"frequency_u", 2.0}, {"frequency_v", 3.0}, {"amplitude", 0.5}};
    const Frame fromHeight = draw(plain);

    // n = normalize(-s dh/du, -s dh/dv, 1) per texel (the shader's gradient normal), as an EXR.
    const HeightMap map = generateHeightMap(plain.heightMap.generator);
    const Image g = heightGradient(map, plain.wrap);
    Image encoded(kSize, kSize, 3);
    for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x) {
            const float s = plain.technique.heightScale;
            const glm::vec3 n = glm::normalize(glm::vec3(-s * g.at(x, y, 0), -s * g.at(x, y, 1), 1.0f));
            const glm::vec3 e = encodeNormal(n, NormalConvention::OpenGl);
            for (int k = 0; k < 3; ++k) encoded.at(x, y, k) = e[k];
        }
    const std::string file = (outDir() / "sine_normal_opengl.exr").string();
    writeImage(encoded, file);

    double worst[2] = {0.0, 0.0};
    for (NormalConvention convention : {NormalConvention::OpenGl, NormalConvention::DirectX}) {
        Preset p = plain;
        p.normalMap = NormalMapSource{file, convention};
        const Frame f = draw(p, loadNormalMap(*p.normalMap));
        for (int y = 0; y < kSize; ++y)
            for (int x = 0; x < kSize; ++x) {
                ASSERT_TRUE(f.targets.covered(x, y)) << x << "," << y;
                for (int c = 0; c < 3; ++c)
                    worst[int(convention)] = std::max(
                        worst[int(convention)], double(std::abs(f.color.at(x, y, c) - fromHeight.color.at(x, y, c))));
            }
    }
    std::printf("[normal map] baked from the sine's gradient vs the gradient: opengl %.4f, directx %.4f\n", worst[0],
                worst[1]);
    EXPECT_LE(worst[0], kOneStep);
    EXPECT_GT(worst[1], 0.05);  // green read the wrong way round mirrors every v slope
}

TEST(NormalMap, ThePresetMustComeWithItsDecodedMap) {
    Preset p = topDown({0.0f, 0.0f, 1.0f}, 16);
    p.normalMap = NormalMapSource{"unused.png", NormalConvention::OpenGl};
    const HeightMap map = generateHeightMap(p.heightMap.generator);
    EXPECT_THROW(glRenderer().setScene(p, map, deriveAlbedo(map)), std::invalid_argument);
}

}  // namespace
}  // namespace plab::test
