// An oracle that needs no reference image and no twin: a plane seen by a known camera. For every
// pixel the CPU intersects the pixel's ray with z = 0 in double precision, maps the hit to uv
// (the plane's documented mapping) and forms E analytically; `flat` must return exactly that uv
// and `parallax` To + s*(h(To) - r)*E.xy/E.z with h from HeightMap::sample (double).
// Tolerances: rasterisation interpolates uv in float (perspective-correct), a few ulps of uv
// (measured worst 3.3e-5 texels on a 64^2 map); kFlatTol = kParallaxTol = 5e-4 texels, far below
// the half-texel and larger mistakes this test exists to catch (texel-centre offsets, flipped v,
// a wrong E frame or uv stretch).
#include <cstdio>

#include <glm/glm.hpp>

#include "core/camera.h"
#include "gl_fixture.h"

namespace plab::test {
namespace {

struct OracleCase {
    const char* name;
    Projection projection;
    float elevationDeg;
    float azimuthDeg;
    glm::vec2 uvScale;
    float referencePlane;
};

class PlaneOracle : public testing::TestWithParam<OracleCase> {};

constexpr double kFlatTol = 5e-4;
constexpr double kParallaxTol = 5e-4;

TEST_P(PlaneOracle, FlatAndParallaxMatchTheRayPlaneUv) {
    const OracleCase& c = GetParam();
    for (TechniqueKind kind : {TechniqueKind::Flat, TechniqueKind::Parallax}) {
        Preset p = makePreset(kind, "noise", MeshKind::Plane, c.elevationDeg, 0.05f, c.referencePlane, {80, 64});
        p.camera.azimuthDeg = c.azimuthDeg;
        p.camera.projection = c.projection;
        p.camera.orthoHeight = 2.4f;
        p.mesh.uvScale = c.uvScale;
        const HeightMap map = generateHeightMap(p.heightMap.generator);
        Renderer& r = glRenderer();
        r.setScene(p, map, deriveAlbedo(map));
        r.render();
        const RenderTargets t = r.readback(true);
        const CameraFrame frame = cameraFrame(p.camera, float(p.renderSize.x) / float(p.renderSize.y));

        double worst = 0.0;
        int checked = 0;
        for (int y = 0; y < p.renderSize.y; ++y)
            for (int x = 0; x < p.renderSize.x; ++x) {
                const WorldRay ray = pixelRay(frame, p.renderSize, {x, y});
                const double tHit = -ray.origin.z / ray.direction.z;
                const glm::dvec3 P = ray.origin + tHit * ray.direction;
                // Stay a pixel away from the plane's border, where coverage is a rasterisation call.
                if (!(tHit > 0.0) || std::abs(P.x) > 0.97 || std::abs(P.y) > 0.97) continue;
                ASSERT_TRUE(t.covered(x, y)) << "pixel " << x << "," << y << " not covered";
                const glm::dvec2 To((P.x + 1.0) / 2.0 * c.uvScale.x, (1.0 - P.y) / 2.0 * c.uvScale.y);
                glm::dvec2 expected = To;
                if (kind == TechniqueKind::Parallax) {
                    const glm::dvec3 toEye = c.projection == Projection::Orthographic
                                                 ? -glm::dvec3(frame.forward)
                                                 : glm::normalize(glm::dvec3(frame.eye) - P);
                    // dP/du = (2/su, 0, 0), dP/dv = (0, -2/sv, 0), n = +Z: the inverse frame maps
                    // world (x, y, z) to (x*su/2, -y*sv/2, z / sqrt(4/(su*sv))) before normalising.
                    glm::dvec3 E(toEye.x * c.uvScale.x / 2.0, -toEye.y * c.uvScale.y / 2.0,
                                 toEye.z * std::sqrt(double(c.uvScale.x) * c.uvScale.y) / 2.0);
                    E = glm::normalize(E);
                    const double h = map.sample(To.x, To.y, p.wrap);
                    expected = To + glm::dvec2(E.x, E.y) / E.z * (0.05 * (h - c.referencePlane));
                }
                const double e = texelDistance(t.uvTo.at(x, y, 0) - expected.x, t.uvTo.at(x, y, 1) - expected.y,
                                               map.width(), map.height());
                worst = std::max(worst, e);
                ++checked;
            }
        std::printf("[oracle] %-22s %-8s pixels %5d worst %.2e texels\n", c.name, techniqueName(kind), checked, worst);
        ASSERT_GT(checked, 500);
        EXPECT_LE(worst, kind == TechniqueKind::Flat ? kFlatTol : kParallaxTol) << techniqueName(kind);
    }
}

const OracleCase kCases[] = {
    {"perspective_45", Projection::Perspective, 45, 25, {1, 1}, 1},
    {"perspective_20_r0", Projection::Perspective, 20, -60, {1, 1}, 0},
    {"ortho_30_stretched", Projection::Orthographic, 30, 140, {2, 0.5f}, 0.5f},
    {"ortho_70", Projection::Orthographic, 70, 10, {1, 1}, 1},
};
INSTANTIATE_TEST_SUITE_P(Cases, PlaneOracle, testing::ValuesIn(kCases),
                         [](const testing::TestParamInfo<OracleCase>& i) { return std::string(i.param.name); });

}  // namespace
}  // namespace plab::test
