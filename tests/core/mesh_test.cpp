// Plane and sphere meshes (unit normals, tangent frames, dP/du and dP/dv against the triangles'
// own uv -> position maps, winding, uvScale/uvOffset) and the texture-space transform of docs/design.md.
#include "core/mesh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/mat2x2.hpp>
#include <glm/mat3x3.hpp>
#include <string>
#include <vector>

namespace plab {
namespace {

template <class Case>
std::string caseName(const testing::TestParamInfo<Case>& p) {
    return p.param.name;
}

struct MeshCase {
    const char* name;
    MeshSettings settings;
    // Largest allowed |dP/du| mismatch per triangle beyond the spread of its vertex values,
    // relative to the size of those values (see PartialsMatchEachTriangle).
    double relativeTolerance;
};

MeshSettings settings(MeshKind kind, glm::vec2 scale, glm::vec2 offset, int segments) {
    MeshSettings s;
    s.kind = kind;
    s.uvScale = scale;
    s.uvOffset = offset;
    s.segments = segments;
    return s;
}

const std::vector<MeshCase> kMeshCases = {
    {"plane_one_quad", settings(MeshKind::Plane, {1, 1}, {0, 0}, 3), 1e-5},
    {"plane_grid", settings(MeshKind::Plane, {1, 1}, {0, 0}, 16), 1e-5},
    {"plane_stretched", settings(MeshKind::Plane, {3, 0.5f}, {0.25f, -2}, 8), 1e-5},
    {"sphere_coarse", settings(MeshKind::Sphere, {1, 1}, {0, 0}, 8), 1e-2},
    {"sphere_default", settings(MeshKind::Sphere, {1, 1}, {0, 0}, 64), 1e-2},
    {"sphere_stretched", settings(MeshKind::Sphere, {4, 2}, {0.5f, 0.5f}, 32), 1e-2},
    {"sphere_odd", settings(MeshKind::Sphere, {1, 1}, {0, 0}, 7), 1e-2},
};

class MeshFrames : public testing::TestWithParam<MeshCase> {};

TEST_P(MeshFrames, NormalsUnitAndFramesOrthogonalWithConsistentHandedness) {
    const Mesh mesh = makeMesh(GetParam().settings);
    ASSERT_FALSE(mesh.vertices.empty());
    for (size_t k = 0; k < mesh.vertices.size(); ++k) {
        SCOPED_TRACE(k);
        const Vertex& v = mesh.vertices[k];
        const glm::vec3 t(v.tangent), b = v.bitangent, n = v.normal;
        ASSERT_NEAR(glm::length(n), 1.0f, 1e-6f);
        ASSERT_GT(glm::length(t), 0.0f);
        ASSERT_GT(glm::length(b), 0.0f);
        // Both meshes are orthogonally parametrised (poles included, see mesh.cpp), so the
        // normalised frame is orthonormal to float precision.
        const glm::vec3 tn = glm::normalize(t), bn = glm::normalize(b);
        EXPECT_NEAR(glm::dot(tn, n), 0.0f, 1e-5f);
        EXPECT_NEAR(glm::dot(bn, n), 0.0f, 1e-5f);
        EXPECT_NEAR(glm::dot(tn, bn), 0.0f, 1e-5f);
        const float handedness = glm::dot(glm::cross(n, t), b) < 0.0f ? -1.0f : 1.0f;
        EXPECT_EQ(v.tangent.w, handedness);
        // u right and v down seen from outside: both meshes' frames are left-handed.
        EXPECT_EQ(v.tangent.w, -1.0f);
    }
}

TEST_P(MeshFrames, TrianglesCounterClockwiseSeenFromOutside) {
    const Mesh mesh = makeMesh(GetParam().settings);
    ASSERT_EQ(mesh.indices.size() % 3, 0u);
    for (size_t k = 0; k < mesh.indices.size(); k += 3) {
        SCOPED_TRACE(k / 3);
        const Vertex& a = mesh.vertices.at(mesh.indices[k]);
        const Vertex& b = mesh.vertices.at(mesh.indices[k + 1]);
        const Vertex& c = mesh.vertices.at(mesh.indices[k + 2]);
        const glm::vec3 geometric = glm::cross(b.position - a.position, c.position - a.position);
        ASSERT_GT(glm::length(geometric), 1e-6f) << "degenerate triangle";
        // Every vertex normal within 90 degrees of the face normal, not just their sum.
        for (const Vertex* v : {&a, &b, &c}) EXPECT_GT(glm::dot(glm::normalize(geometric), v->normal), 0.5f);
    }
}

// Per triangle, the affine map uv -> P through its three vertices has derivative J = [dP/du,
// dP/dv] = [P1 - P0, P2 - P0] * inverse([uv1 - uv0, uv2 - uv0]). The vertex values, interpolated
// at the centroid, must match it. On the plane J is exact (tolerance: float rounding). On the
// sphere the vertex values are the surface's analytic derivatives, which vary across a triangle:
// the mismatch may be as large as their spread there (max |Ti - Tj|), plus 1% of their size for
// the chord-versus-arc difference (~(segment angle)^2 / 24, under 0.1% at 32 segments but 2% at 7)
// and for float rounding. A missing uvScale divide or a wrong sign is far outside that.
TEST_P(MeshFrames, PartialsMatchEachTriangle) {
    const MeshCase& c = GetParam();
    const Mesh mesh = makeMesh(c.settings);
    const double slack = c.settings.segments < 8 ? 3 * c.relativeTolerance : c.relativeTolerance;
    for (size_t k = 0; k < mesh.indices.size(); k += 3) {
        SCOPED_TRACE(k / 3);
        const Vertex* v[3] = {&mesh.vertices[mesh.indices[k]], &mesh.vertices[mesh.indices[k + 1]],
                              &mesh.vertices[mesh.indices[k + 2]]};
        const glm::dmat2 duv(glm::dvec2(v[1]->uv - v[0]->uv), glm::dvec2(v[2]->uv - v[0]->uv));
        ASSERT_GT(std::abs(glm::determinant(duv)), 1e-12);
        const glm::dmat2 inv = glm::inverse(duv);
        const glm::dvec3 e1(v[1]->position - v[0]->position), e2(v[2]->position - v[0]->position);
        // J * duv = [e1, e2]  =>  J = [e1, e2] * inv (column k of J: e1 * inv[k][0] + e2 * inv[k][1]).
        const glm::dvec3 affine[2] = {e1 * inv[0][0] + e2 * inv[0][1], e1 * inv[1][0] + e2 * inv[1][1]};
        for (int axis = 0; axis < 2; ++axis) {
            auto value = [&](int i) {
                return axis == 0 ? glm::dvec3(glm::vec3(v[i]->tangent)) : glm::dvec3(v[i]->bitangent);
            };
            const glm::dvec3 centroid = (value(0) + value(1) + value(2)) / 3.0;
            double spread = 0.0;
            for (int i = 0; i < 3; ++i)
                for (int j = i + 1; j < 3; ++j) spread = std::max(spread, glm::length(value(i) - value(j)));
            const double allowed = spread + slack * glm::length(centroid);
            EXPECT_LE(glm::length(affine[axis] - centroid), allowed) << (axis == 0 ? "dP/du" : "dP/dv");
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Mesh, MeshFrames, testing::ValuesIn(kMeshCases), caseName<MeshCase>);

TEST(MeshPlane, LayoutUvScaleAndOffset) {
    const Mesh plain = makePlane(settings(MeshKind::Plane, {1, 1}, {0, 0}, 4));
    EXPECT_EQ(plain.vertices.size(), 25u);
    EXPECT_EQ(plain.indices.size(), 4u * 4u * 6u);
    const Mesh mesh = makePlane(settings(MeshKind::Plane, {2, 4}, {0.5f, -3}, 4));
    ASSERT_EQ(mesh.vertices.size(), plain.vertices.size());
    for (size_t k = 0; k < mesh.vertices.size(); ++k) {
        const Vertex &a = plain.vertices[k], &b = mesh.vertices[k];
        EXPECT_EQ(a.position, b.position);
        EXPECT_EQ(a.normal, glm::vec3(0, 0, 1));
        // uv = base_uv * uvScale + uvOffset; base u along +X from -1, base v along -Y from +1.
        EXPECT_NEAR(a.uv.x, (a.position.x + 1) / 2, 1e-6f);
        EXPECT_NEAR(a.uv.y, (1 - a.position.y) / 2, 1e-6f);
        EXPECT_NEAR(b.uv.x, a.uv.x * 2 + 0.5f, 1e-6f);
        EXPECT_NEAR(b.uv.y, a.uv.y * 4 - 3, 1e-6f);
        // Two world units per base uv unit, divided by the scale.
        EXPECT_EQ(a.tangent, glm::vec4(2, 0, 0, -1));
        EXPECT_EQ(a.bitangent, glm::vec3(0, -2, 0));
        EXPECT_EQ(b.tangent, glm::vec4(1, 0, 0, -1));
        EXPECT_EQ(b.bitangent, glm::vec3(0, -0.5f, 0));
    }
    EXPECT_EQ(plain.vertices.front().position, glm::vec3(-1, 1, 0));
    EXPECT_EQ(plain.vertices.back().position, glm::vec3(1, -1, 0));
}

TEST(MeshSphere, LayoutSeamPolesAndUv) {
    const int segments = 16, rings = 8;
    const Mesh mesh = makeSphere(settings(MeshKind::Sphere, {2, 1}, {0, 0.25f}, segments));
    ASSERT_EQ(mesh.vertices.size(), size_t(segments + 1) * size_t(rings + 1));
    for (const Vertex& v : mesh.vertices) {
        EXPECT_NEAR(glm::length(v.position), 1.0f, 1e-6f);
        EXPECT_NEAR(glm::distance(v.position, v.normal), 0.0f, 1e-6f);
        // u = longitude / 2pi, v = colatitude / pi (v = 0 at +Z), then scaled and offset.
        const double baseV = (v.uv.y - 0.25) / 1.0, baseU = v.uv.x / 2.0;
        EXPECT_NEAR(v.position.z, std::cos(M_PI * baseV), 1e-5);
        if (std::abs(v.position.z) < 0.999f) {
            const double lon = std::atan2(v.position.y, v.position.x);
            const double du = std::remainder(baseU * 2 * M_PI - lon, 2 * M_PI);
            EXPECT_NEAR(du, 0.0, 1e-5);
        }
    }
    // The seam: the last column repeats the first's positions with u one tile (times the scale) on.
    for (int j = 1; j < rings; ++j) {
        const Vertex& first = mesh.vertices[size_t(j) * (segments + 1)];
        const Vertex& last = mesh.vertices[size_t(j) * (segments + 1) + segments];
        EXPECT_NEAR(glm::distance(first.position, last.position), 0.0f, 1e-6f);
        EXPECT_NEAR(last.uv.x - first.uv.x, 2.0f, 1e-6f);
        EXPECT_NEAR(first.uv.x, 0.0f, 1e-6f);
    }
    // Poles: one vertex per segment at its mid-longitude, with a usable frame whose dP/du has
    // the length it has on the adjacent ring (2 pi sin(pi / rings) / uvScale.x).
    const float ringLength = float(2 * M_PI * std::sin(M_PI / rings) / 2.0);
    for (int i = 0; i < segments; ++i) {
        for (int j : {0, rings}) {
            const Vertex& p = mesh.vertices[size_t(j) * (segments + 1) + size_t(i)];
            EXPECT_NEAR(p.uv.x, (float(i) + 0.5f) / float(segments) * 2.0f, 1e-6f);
            EXPECT_EQ(p.normal.z, j == 0 ? 1.0f : -1.0f);
            EXPECT_NEAR(glm::length(glm::vec3(p.tangent)), ringLength, 1e-5f);
            EXPECT_NEAR(glm::length(p.bitangent), float(M_PI), 1e-5f);
            EXPECT_NE(toTextureSpace(glm::vec3(p.tangent), p.bitangent, p.normal, {0.3f, 0.2f, 0.9f}),
                      glm::vec3(0));
        }
    }
    // dP/dv per uv unit: pi / uvScale.y everywhere; dP/du: 2 pi sin(colatitude) / uvScale.x.
    const Vertex& equator = mesh.vertices[size_t(rings / 2) * (segments + 1) + 3];
    EXPECT_NEAR(glm::length(glm::vec3(equator.tangent)), float(M_PI), 1e-5f);
    EXPECT_NEAR(glm::length(equator.bitangent), float(M_PI), 1e-5f);
}

TEST(MeshSettingsClamp, OutOfRangeSettingsAreClampedNotTrusted) {
    const Mesh tiny = makeSphere(settings(MeshKind::Sphere, {1, 1}, {0, 0}, 0));  // segments -> 3
    EXPECT_EQ(tiny.vertices.size(), 4u * 3u);  // 3 + 1 per ring, max(2, 3 / 2) + 1 rings
    const Mesh nan = makePlane(settings(MeshKind::Plane, {NAN, 0}, {NAN, 0}, 2));
    for (const Vertex& v : nan.vertices) {
        EXPECT_TRUE(std::isfinite(v.uv.x) && std::isfinite(v.uv.y));
        EXPECT_TRUE(std::isfinite(v.tangent.x) && std::isfinite(v.bitangent.y));
    }
    EXPECT_EQ(nan.vertices.back().tangent.x, 2.0f);        // NaN scale -> default 1
    EXPECT_EQ(nan.vertices.back().bitangent.y, -2000.0f);  // 0 scale -> 1e-3
}

//-------------------------------------------------------------------------------------------------
// toTextureSpace.

struct SpaceCase {
    const char* name;
    glm::vec3 dPdu, dPdv, normal, world;
    glm::vec3 expected;  // texture-space direction (normalised here)
};

class TextureSpace : public testing::TestWithParam<SpaceCase> {};

TEST_P(TextureSpace, MatchesTheInverseFrame) {
    const SpaceCase& c = GetParam();
    const glm::vec3 e = toTextureSpace(c.dPdu, c.dPdv, c.normal, c.world);
    const glm::vec3 expected = glm::length(c.expected) > 0 ? glm::normalize(c.expected) : glm::vec3(0);
    EXPECT_NEAR(e.x, expected.x, 1e-6f);
    EXPECT_NEAR(e.y, expected.y, 1e-6f);
    EXPECT_NEAR(e.z, expected.z, 1e-6f);
}

const float kS2 = std::sqrt(2.0f);

INSTANTIATE_TEST_SUITE_P(
    TextureSpace, TextureSpace,
    testing::Values(
        // Orthonormal right-handed TBN: the transform is the identity.
        SpaceCase{"identity", {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.3f, -0.4f, 0.8f}, {0.3f, -0.4f, 0.8f}},
        // A rotated orthonormal frame: E = (e.T, e.B, e.N).
        SpaceCase{"rotated", {0, 1, 0}, {0, 0, 1}, {1, 0, 0}, {0.8f, 0.1f, -0.3f}, {0.1f, -0.3f, 0.8f}},
        // Mirrored (the plane's left-handed frame, v down): the bitangent part flips.
        SpaceCase{"mirrored", {1, 0, 0}, {0, -1, 0}, {0, 0, 1}, {0.3f, 0.4f, 0.5f}, {0.3f, -0.4f, 0.5f}},
        // Uniform scale (uvScale 4 on the plane) changes nothing after normalising.
        SpaceCase{
            "uniform_scale", {0.5f, 0, 0}, {0, 0.5f, 0}, {0, 0, 1}, {0.3f, -0.4f, 0.8f}, {0.3f, -0.4f, 0.8f}},
        // dP/du twice as long: [T, B, N sqrt(2)]^-1 e = (ex / 2, ey, ez / sqrt 2).
        SpaceCase{"stretched_u", {2, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.6f, 0, 0.8f}, {0.3f, 0, 0.8f / kS2}},
        // A non-unit normal is normalised first.
        SpaceCase{"long_normal", {1, 0, 0}, {0, 1, 0}, {0, 0, 7}, {0, 0.6f, 0.8f}, {0, 0.6f, 0.8f}},
        // Seen from behind: E.z < 0 survives.
        SpaceCase{"back_face", {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.1f, 0, -1}, {0.1f, 0, -1}},
        // The threshold is relative: a tiny but square frame (uvScale 65536 on the plane) is fine,
        // a huge frame whose partials are 1e-7 rad from parallel is degenerate.
        SpaceCase{
            "tiny_frame", {3e-5f, 0, 0}, {0, -3e-5f, 0}, {0, 0, 1}, {0.3f, 0.4f, 0.5f}, {0.3f, -0.4f, 0.5f}},
        SpaceCase{"huge_nearly_parallel", {1000, 0, 0}, {1000, 1e-4f, 0}, {0, 0, 1}, {0, 0, 1}, {0, 0, 0}},
        // Degenerate: parallel or zero partials, zero normal, zero or non-finite vector.
        SpaceCase{"parallel", {1, 0, 0}, {2, 0, 0}, {0, 0, 1}, {0, 0, 1}, {0, 0, 0}},
        SpaceCase{"nearly_parallel", {1, 0, 0}, {1, 1e-7f, 0}, {0, 0, 1}, {0, 0, 1}, {0, 0, 0}},
        SpaceCase{"zero_du", {0, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, 1}, {0, 0, 0}},
        SpaceCase{"zero_normal", {1, 0, 0}, {0, 1, 0}, {0, 0, 0}, {0, 0, 1}, {0, 0, 0}},
        SpaceCase{"normal_in_plane", {1, 0, 0}, {0, 1, 0}, {1, 0, 0}, {0, 0, 1}, {0, 0, 0}},
        SpaceCase{"zero_vector", {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, 0}, {0, 0, 0}},
        SpaceCase{"nan_vector", {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {NAN, 0, 1}, {0, 0, 0}},
        SpaceCase{"inf_frame", {INFINITY, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, 1}, {0, 0, 0}}),
    caseName<SpaceCase>);

TEST(TextureSpaceRay, StretchedUvFollowsTheWorldRay) {
    // A plane whose u is stretched: dP/du = (2, 0, 0) (half a repeat per world unit along X),
    // dP/dv = (0, -1, 0), normal +Z. The world ray from the surface point toward the eye, p(t) =
    // t e, is at uv offset (e.x / 2, -e.y) t and at height e.z t in world units, i.e. e.z t /
    // sqrt(|dP/du| |dP/dv|) in texture units (docs/design.md). E must give the same uv per unit height:
    // E.xy / E.z = (e.x / 2, -e.y) * sqrt(2) / e.z, and be unit length.
    const glm::vec3 t(2, 0, 0), b(0, -1, 0), n(0, 0, 1);
    for (const glm::vec3& world :
         {glm::vec3(0.6f, 0.0f, 0.8f), glm::vec3(-0.3f, 0.5f, 0.2f), glm::vec3(0, 0, 1)}) {
        SCOPED_TRACE(world.x);
        const glm::vec3 e = glm::normalize(world);
        const glm::vec3 eye = toTextureSpace(t, b, n, world);
        EXPECT_NEAR(glm::length(eye), 1.0f, 1e-6f);
        const float scale = std::sqrt(glm::length(t) * glm::length(b));
        EXPECT_NEAR(eye.x / eye.z, (e.x / 2) * scale / e.z, 1e-5f);
        EXPECT_NEAR(eye.y / eye.z, (-e.y) * scale / e.z, 1e-5f);
        // Reconstruct: the texture-space direction mapped back through the frame is along e.
        const glm::mat3 frame(t, b, n * scale);
        EXPECT_NEAR(glm::dot(glm::normalize(frame * eye), e), 1.0f, 1e-6f);
    }
}

TEST(TextureSpaceRay, SphereFramesGiveAnEyeVectorAboveTheSurface) {
    // An eye outside the sphere, seen from a visible vertex, has E.z > 0 there, poles included.
    const Mesh mesh = makeSphere(settings(MeshKind::Sphere, {3, 1}, {0, 0}, 24));
    const glm::vec3 eyePos(0.5f, -0.2f, 4.0f);
    int visible = 0;
    for (const Vertex& v : mesh.vertices) {
        const glm::vec3 toEye = eyePos - v.position;
        if (glm::dot(toEye, v.normal) <= 0.05f) continue;
        ++visible;
        const glm::vec3 e = toTextureSpace(glm::vec3(v.tangent), v.bitangent, v.normal, toEye);
        EXPECT_NEAR(glm::length(e), 1.0f, 1e-5f);
        EXPECT_GT(e.z, 0.0f);
    }
    EXPECT_GT(visible, 100);
}

}  // namespace
}  // namespace plab
