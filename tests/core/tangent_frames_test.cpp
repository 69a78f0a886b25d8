// Tangent frames generated from uv derivatives (core generateTangentFrames): they reproduce the
// analytic frames of the plane and sphere, split vertices at a handedness flip, stay finite on
// triangles with zero uv area, and keep a file's directions when asked. Also the mesh ray cast,
// bounds, camera framing and a file mesh's uv transform.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <stdexcept>

#include "core/camera.h"
#include "core/mesh.h"

namespace plab {
namespace {

bool finite(glm::vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// Every vertex: unit normal, finite non-zero dP/du, dP/dv, sign = the handedness they form.
void expectUsableFrames(const Mesh& mesh) {
    for (size_t k = 0; k < mesh.vertices.size(); ++k) {
        SCOPED_TRACE(k);
        const Vertex& v = mesh.vertices[k];
        const glm::vec3 t(v.tangent);
        ASSERT_TRUE(finite(t) && finite(v.bitangent) && finite(v.normal));
        EXPECT_NEAR(glm::length(v.normal), 1.0f, 1e-5f);
        EXPECT_GT(glm::length(t), 0.0f);
        EXPECT_GT(glm::length(v.bitangent), 0.0f);
        EXPECT_EQ(v.tangent.w, glm::dot(glm::cross(v.normal, t), v.bitangent) < 0.0f ? -1.0f : 1.0f);
    }
}

Mesh withoutFrames(Mesh mesh) {
    for (Vertex& v : mesh.vertices) {
        v.tangent = glm::vec4(0.0f);
        v.bitangent = glm::vec3(0.0f);
    }
    return mesh;
}

MeshSettings shape(MeshKind kind, glm::vec2 uvScale, int segments) {
    MeshSettings s;
    s.kind = kind;
    s.uvScale = uvScale;
    s.segments = segments;
    return s;
}

// Generated against analytic. A generated dP/du (dP/dv) is the angle-weighted mean of the affine
// dP/du of the triangles around the vertex, with the part along the normal removed; the analytic
// one lies in the tangent plane, so the two differ by at most the largest difference between a
// triangle's affine derivative and the analytic one at that vertex (a convex combination, then an
// orthogonal projection). That bound is computed here from the triangles, independently of the
// generator, and asserted per vertex with `rounding` (relative) for float storage. The plane's uv
// map is affine, so the bound is 0 there. The sphere's is not small, and is not the chord-versus-arc
// error alone: |dP/du| = 2 pi sin(theta) changes across a band of triangles (first order in the
// ring spacing, large next to the poles), and the seam's vertices (u = 0 and u = 1 are separate
// vertices) see the triangles of one side only; at 32 segments the generated frames are up to 15%
// off the analytic ones at the seam and near the poles, 1.1% at the equator, and that halves with
// each doubling of the segments (SphereFramesConvergeToTheAnalyticOnes below). A missing uvScale
// divide, a swapped axis, a wrong sign or a wrong weight leaves the bound. Pole vertices are left
// out (analytically dP/du = 0 there: mesh.h).
struct AnalyticCase {
    const char* name;
    MeshSettings settings;
    double rounding;
};
const AnalyticCase kAnalyticCases[] = {
    {"plane", shape(MeshKind::Plane, {1, 1}, 8), 1e-5},
    {"plane_stretched", shape(MeshKind::Plane, {3, 0.5f}, 5), 1e-5},
    {"sphere", shape(MeshKind::Sphere, {1, 1}, 32), 1e-5},
    {"sphere_stretched", shape(MeshKind::Sphere, {2, 3}, 32), 1e-5},
};

// Per vertex: the largest |affine dP/du - analytic dP/du| (and dP/dv) over the triangles around it.
struct TriangleBound {
    std::vector<double> u, v;
};
TriangleBound triangleBound(const Mesh& analytic) {
    TriangleBound b{std::vector<double>(analytic.vertices.size(), 0.0), std::vector<double>(analytic.vertices.size(), 0.0)};
    for (size_t i = 0; i + 2 < analytic.indices.size(); i += 3) {
        const Vertex* c[3] = {&analytic.vertices[analytic.indices[i]], &analytic.vertices[analytic.indices[i + 1]],
                              &analytic.vertices[analytic.indices[i + 2]]};
        const glm::dvec3 e1 = glm::dvec3(c[1]->position) - glm::dvec3(c[0]->position);
        const glm::dvec3 e2 = glm::dvec3(c[2]->position) - glm::dvec3(c[0]->position);
        const glm::dvec2 t1 = glm::dvec2(c[1]->uv) - glm::dvec2(c[0]->uv), t2 = glm::dvec2(c[2]->uv) - glm::dvec2(c[0]->uv);
        // e1 = dPdu t1.x + dPdv t1.y, e2 = dPdu t2.x + dPdv t2.y.
        const double det = t1.x * t2.y - t2.x * t1.y;
        const glm::dvec3 dPdu = (e1 * t2.y - e2 * t1.y) / det, dPdv = (e2 * t1.x - e1 * t2.x) / det;
        for (size_t k = 0; k < 3; ++k) {
            const size_t vertex = analytic.indices[i + k];
            b.u[vertex] = std::max(b.u[vertex], glm::length(dPdu - glm::dvec3(glm::vec3(c[k]->tangent))));
            b.v[vertex] = std::max(b.v[vertex], glm::length(dPdv - glm::dvec3(c[k]->bitangent)));
        }
    }
    return b;
}

bool pole(const MeshSettings& settings, const Vertex& v) {
    return settings.kind == MeshKind::Sphere && std::abs(v.normal.z) > 0.999f;
}

class GeneratedFrames : public testing::TestWithParam<AnalyticCase> {};

TEST_P(GeneratedFrames, MatchTheAnalyticFrames) {
    const AnalyticCase& c = GetParam();
    const Mesh analytic = makeMesh(c.settings);
    const Mesh generated = generateTangentFrames(withoutFrames(analytic));
    // One handedness everywhere: nothing split, vertices in their order.
    ASSERT_EQ(generated.vertices.size(), analytic.vertices.size());
    ASSERT_EQ(generated.indices, analytic.indices);
    expectUsableFrames(generated);
    const TriangleBound bound = triangleBound(analytic);
    int compared = 0;
    for (size_t k = 0; k < analytic.vertices.size(); ++k) {
        const Vertex& a = analytic.vertices[k];
        if (pole(c.settings, a)) continue;
        SCOPED_TRACE(k);
        const glm::dvec3 ta(glm::vec3(a.tangent)), tg(glm::vec3(generated.vertices[k].tangent));
        const glm::dvec3 ba(a.bitangent), bg(generated.vertices[k].bitangent);
        EXPECT_LE(glm::length(tg - ta), bound.u[k] + c.rounding * glm::length(ta));
        EXPECT_LE(glm::length(bg - ba), bound.v[k] + c.rounding * glm::length(ba));
        EXPECT_EQ(generated.vertices[k].tangent.w, a.tangent.w);
        ++compared;
    }
    EXPECT_GT(compared, 20);
}

// The sphere's generated frames converge to the analytic ones: the worst relative difference
// (dP/du or dP/dv, every vertex but the poles, seam included) at least nearly halves with each
// doubling of the segments, as a first-order discretisation error does (measured: 15.2%, 7.9%,
// 4.0% at 32, 64, 128 segments; ratio 0.52, 0.50). Stretched uv, so the uvScale divides count.
TEST(GeneratedFrames, SphereFramesConvergeToTheAnalyticOnes) {
    double previous = 0.0;
    for (int segments : {32, 64, 128}) {
        const MeshSettings settings = shape(MeshKind::Sphere, {2, 3}, segments);
        const Mesh analytic = makeMesh(settings);
        const Mesh generated = generateTangentFrames(withoutFrames(analytic));
        ASSERT_EQ(generated.vertices.size(), analytic.vertices.size());
        double worst = 0.0;
        for (size_t k = 0; k < analytic.vertices.size(); ++k) {
            const Vertex& a = analytic.vertices[k];
            if (pole(settings, a)) continue;
            const glm::vec3 ta(a.tangent), tg(generated.vertices[k].tangent);
            worst = std::max({worst, double(glm::length(tg - ta) / glm::length(ta)),
                              double(glm::length(generated.vertices[k].bitangent - a.bitangent) / glm::length(a.bitangent))});
        }
        std::printf("[frames] sphere %3d segments: worst relative difference to the analytic frame %.4f\n", segments,
                    worst);
        if (previous > 0.0) {
            EXPECT_LE(worst, 0.6 * previous) << segments << " segments";
        }
        previous = worst;
    }
}

INSTANTIATE_TEST_SUITE_P(Shapes, GeneratedFrames, testing::ValuesIn(kAnalyticCases),
                         [](const testing::TestParamInfo<AnalyticCase>& i) { return std::string(i.param.name); });

Vertex at(glm::vec3 p, glm::vec2 uv) {
    Vertex v;
    v.position = p;
    v.uv = uv;
    return v;  // normal +Z (the default)
}

// Two triangles sharing the edge x = 0: the right one maps u along +X, the left one mirrors it
// (u along -X, as a mirrored half of a symmetric model). The shared vertices must be split, each
// copy with its own triangle's handedness and dP/du.
TEST(GeneratedFrames, MirroredUvSplitsTheSharedVertices) {
    Mesh mesh;
    mesh.vertices = {at({0, 0, 0}, {0, 0}), at({0, 1, 0}, {0, 1}), at({1, 0, 0}, {1, 0}), at({-1, 0, 0}, {1, 0})};
    mesh.indices = {0, 2, 1, 0, 1, 3};
    const Mesh out = generateTangentFrames(mesh);
    ASSERT_EQ(out.vertices.size(), 6u);
    expectUsableFrames(out);
    for (size_t t = 0; t < 2; ++t) {
        const float expectedU = t == 0 ? 1.0f : -1.0f;
        const float sign = out.vertices[out.indices[3 * t]].tangent.w;
        for (size_t k = 0; k < 3; ++k) {
            const Vertex& v = out.vertices[out.indices[3 * t + k]];
            EXPECT_NEAR(v.tangent.x, expectedU, 1e-6f) << "triangle " << t;
            EXPECT_NEAR(v.bitangent.y, 1.0f, 1e-6f);
            EXPECT_EQ(v.tangent.w, sign);
        }
        EXPECT_EQ(sign, t == 0 ? 1.0f : -1.0f);
    }
    EXPECT_NE(out.indices[0], out.indices[3]);  // vertex 0 split
}

// A triangle with zero uv area (all three uv equal, or on one line) next to a good one, and a mesh
// with no usable triangle at all: every frame finite and usable, never NaN; toTextureSpace of it finite.
struct DegenerateCase {
    const char* name;
    std::vector<Vertex> vertices;
    std::vector<uint32_t> indices;
};
const DegenerateCase kDegenerateCases[] = {
    {"one_point_uv_beside_good",
     {at({0, 0, 0}, {0, 0}), at({1, 0, 0}, {1, 0}), at({0, 1, 0}, {0, 1}), at({1, 1, 0}, {0.5f, 0.5f}),
      at({2, 1, 0}, {0.5f, 0.5f}), at({2, 2, 0}, {0.5f, 0.5f})},
     {0, 1, 2, 3, 4, 5}},
    {"collinear_uv_shared_vertex",
     {at({0, 0, 0}, {0, 0}), at({1, 0, 0}, {1, 0}), at({0, 1, 0}, {0, 1}), at({-1, -1, 0}, {2, 0})},
     {0, 1, 2, 0, 3, 1}},
    {"all_uv_equal", {at({0, 0, 0}, {0.3f, 0.3f}), at({1, 0, 0}, {0.3f, 0.3f}), at({0, 1, 0}, {0.3f, 0.3f})}, {0, 1, 2}},
    {"zero_geometric_area", {at({0, 0, 0}, {0, 0}), at({0, 0, 0}, {1, 0}), at({0, 0, 0}, {0, 1})}, {0, 1, 2}},
};

class DegenerateUv : public testing::TestWithParam<DegenerateCase> {};

TEST_P(DegenerateUv, FramesStayFinite) {
    Mesh mesh;
    mesh.vertices = GetParam().vertices;
    mesh.indices = GetParam().indices;
    for (bool keep : {false, true}) {
        SCOPED_TRACE(keep ? "file directions" : "generated");
        const Mesh out = generateTangentFrames(mesh, keep);
        ASSERT_EQ(out.indices.size(), mesh.indices.size());
        expectUsableFrames(out);
        for (const Vertex& v : out.vertices) {
            const glm::vec3 e = toTextureSpace(glm::vec3(v.tangent), v.bitangent, v.normal, {0.3f, 0.2f, 0.9f});
            EXPECT_TRUE(finite(e));
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Cases, DegenerateUv, testing::ValuesIn(kDegenerateCases),
                         [](const testing::TestParamInfo<DegenerateCase>& i) { return std::string(i.param.name); });

// The good triangle of a mixed mesh keeps its exact derivative; a zero normal is repaired.
TEST(GeneratedFrames, GoodTrianglesKeepTheirDerivativeAndZeroNormalsAreRepaired) {
    Mesh mesh;
    mesh.vertices = {at({0, 0, 0}, {0, 0}), at({2, 0, 0}, {1, 0}), at({0, 4, 0}, {0, 1})};
    mesh.vertices[1].normal = glm::vec3(0.0f);
    mesh.indices = {0, 1, 2};
    const Mesh out = generateTangentFrames(mesh);
    for (const Vertex& v : out.vertices) {
        EXPECT_NEAR(glm::length(glm::vec3(v.tangent) - glm::vec3(2, 0, 0)), 0.0f, 1e-6f);
        EXPECT_NEAR(glm::length(v.bitangent - glm::vec3(0, 4, 0)), 0.0f, 1e-6f);
        EXPECT_NEAR(glm::length(v.normal - glm::vec3(0, 0, 1)), 0.0f, 1e-6f);
    }
}

// keepDirections: the file's directions (and their sign) survive, lengths come from the uv map.
TEST(GeneratedFrames, FileDirectionsKeptWithGeneratedLengths) {
    Mesh mesh;
    mesh.vertices = {at({0, 0, 0}, {0, 0}), at({2, 0, 0}, {1, 0}), at({0, 4, 0}, {0, 1})};
    const glm::vec3 fileT = glm::normalize(glm::vec3(1, 1, 0)), fileB = glm::normalize(glm::vec3(1, -1, 0));
    for (Vertex& v : mesh.vertices) {
        v.tangent = glm::vec4(fileT * 0.5f, 1.0f);
        v.bitangent = fileB * 3.0f;
    }
    mesh.indices = {0, 1, 2};
    const Mesh out = generateTangentFrames(mesh, true);
    ASSERT_EQ(out.vertices.size(), 3u);
    for (const Vertex& v : out.vertices) {
        EXPECT_NEAR(glm::length(glm::vec3(v.tangent) - 2.0f * fileT), 0.0f, 1e-5f);
        EXPECT_NEAR(glm::length(v.bitangent - 4.0f * fileB), 0.0f, 1e-5f);
        EXPECT_EQ(v.tangent.w, -1.0f);  // cross(+Z, (1,1,0)) . (1,-1,0) < 0
    }
}

TEST(MeshRayCast, HitsTheNearestTriangleWithInterpolatedAttributes) {
    const Mesh plane = makePlane(shape(MeshKind::Plane, {2, 1}, 4));
    const auto hit = intersectMesh(plane, {0.5, -0.5, 3.0}, {0.0, 0.0, -1.0});
    ASSERT_TRUE(hit);
    EXPECT_NEAR(hit->distance, 3.0, 1e-12);
    // Plane: u = (x + 1) / 2 * uvScale.x, v = (1 - y) / 2 * uvScale.y (core/mesh.h).
    EXPECT_NEAR(hit->uv.x, 1.5f, 1e-6f);
    EXPECT_NEAR(hit->uv.y, 0.75f, 1e-6f);
    EXPECT_NEAR(glm::length(hit->dPdu - glm::vec3(1, 0, 0)), 0.0f, 1e-6f);
    EXPECT_FALSE(intersectMesh(plane, {3.0, 0.0, 1.0}, {0.0, 0.0, -1.0}));
    EXPECT_FALSE(intersectMesh(plane, {0.0, 0.0, 1.0}, {0.0, 0.0, 1.0}));  // behind the origin
}

TEST(CameraFraming, BoundsFitTheViewAndTheFarPlane) {
    for (Projection projection : {Projection::Perspective, Projection::Orthographic}) {
        Camera camera;
        camera.projection = projection;
        camera.frameMesh = true;
        const glm::vec3 lo(10, -4, 2), hi(30, 6, 12);
        frameBounds(camera, lo, hi);
        EXPECT_FALSE(camera.frameMesh);
        EXPECT_EQ(camera.target, glm::vec3(20, 1, 7));
        const CameraFrame frame = cameraFrame(camera, 1.0f);
        // Every corner of the box projects inside the view and between the clip planes.
        for (int corner = 0; corner < 8; ++corner) {
            const glm::vec3 p((corner & 1) ? hi.x : lo.x, (corner & 2) ? hi.y : lo.y, (corner & 4) ? hi.z : lo.z);
            const glm::vec4 clip = frame.viewProjection * glm::vec4(p, 1.0f);
            const glm::vec3 ndc = glm::vec3(clip) / clip.w;
            EXPECT_LT(glm::abs(ndc.x), 1.0f);
            EXPECT_LT(glm::abs(ndc.y), 1.0f);
            EXPECT_LT(glm::abs(ndc.z), 1.0f);
        }
    }
}

TEST(FileMesh, UvTransformAppliesAndAnUnloadedFileIsRefused) {
    Mesh file;
    file.vertices = {at({0, 0, 0}, {0.5f, 0.25f})};
    file.vertices[0].tangent = glm::vec4(2, 0, 0, -1);
    file.vertices[0].bitangent = glm::vec3(0, 3, 0);
    MeshSettings s;
    s.file = "model.glb";
    EXPECT_THROW(makeMesh(s), std::invalid_argument);
    s.fileMesh = std::make_shared<const Mesh>(file);
    s.uvScale = {2, 4};
    s.uvOffset = {1, 0};
    const Mesh m = makeMesh(s);
    EXPECT_EQ(m.vertices[0].uv, glm::vec2(2, 1));
    EXPECT_EQ(m.vertices[0].tangent, glm::vec4(1, 0, 0, -1));
    EXPECT_EQ(m.vertices[0].bitangent, glm::vec3(0, 0.75f, 0));
}

}  // namespace
}  // namespace plab
