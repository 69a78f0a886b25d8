// Plane and sphere meshes with analytic tangent frames (dP/du, dP/dv per uv unit, so uv stretch is
// kept), and the texture-space transform of docs/design.md "Units and spaces". Pure geometry: GL
// buffers live in app/gl.
#include "core/mesh.h"

#include <algorithm>
#include <cmath>
#include <glm/glm.hpp>

#include "core/limits.h"

namespace plab {
// The shader's transform compiled as C++ over GLM: one source, one threshold (texture_space.glsl).
namespace texture_space_glsl {
using namespace glm;
#include "common/texture_space.glsl"
}  // namespace texture_space_glsl

namespace {

constexpr double kPi = 3.14159265358979323846;

// The documented ranges (core/limits.h) applied to what a caller passed; NaN becomes the default.
struct Sanitized {
    glm::dvec2 uvScale;
    glm::dvec2 uvOffset;
    int segments;
};

Sanitized sanitize(const MeshSettings& s) {
    const MeshSettings d;
    return {
        {kUvScaleRange.clamp(s.uvScale.x, d.uvScale.x), kUvScaleRange.clamp(s.uvScale.y, d.uvScale.y)},
        {kUvOffsetRange.clamp(s.uvOffset.x, d.uvOffset.x), kUvOffsetRange.clamp(s.uvOffset.y, d.uvOffset.y)},
        int(kSegmentsRange.clamp(s.segments, d.segments))};
}

float signOf(double x) {
    return x < 0.0 ? -1.0f : 1.0f;
}

// A vertex from base uv (in [0, 1] over the mesh) and the derivatives with respect to base uv;
// the mesh's uv = base * uvScale + uvOffset, so d/du = d/dbase / uvScale.
Vertex makeVertex(const Sanitized& s, glm::dvec2 base, glm::dvec3 p, glm::dvec3 n, glm::dvec3 dPdBaseU,
                  glm::dvec3 dPdBaseV) {
    const glm::dvec3 dPdu = dPdBaseU / s.uvScale.x;
    const glm::dvec3 dPdv = dPdBaseV / s.uvScale.y;
    Vertex vtx;
    vtx.position = glm::vec3(p);
    vtx.normal = glm::vec3(glm::normalize(n));
    vtx.uv = glm::vec2(base * s.uvScale + s.uvOffset);
    vtx.tangent = glm::vec4(glm::vec3(dPdu), signOf(glm::dot(glm::cross(n, dPdu), dPdv)));
    vtx.bitangent = glm::vec3(dPdv);
    return vtx;
}

// Triangles of a (columns x rows) grid of quads whose vertex (i, j) is at index j * (columns + 1)
// + i, i along u and j along v. With u to the right and v down (seen from the front), the order
// below is counter-clockwise seen from the front.
void addQuad(Mesh& mesh, uint32_t columns, uint32_t i, uint32_t j) {
    const uint32_t stride = columns + 1;
    const uint32_t i00 = j * stride + i, i10 = i00 + 1, i01 = i00 + stride, i11 = i01 + 1;
    mesh.indices.insert(mesh.indices.end(), {i01, i11, i10, i01, i10, i00});
}

}  // namespace

Mesh makePlane(const MeshSettings& settings) {
    const Sanitized s = sanitize(settings);
    const int n = s.segments;
    Mesh mesh;
    mesh.vertices.reserve(size_t(n + 1) * size_t(n + 1));
    for (int j = 0; j <= n; ++j) {
        for (int i = 0; i <= n; ++i) {
            const glm::dvec2 base(double(i) / n, double(j) / n);
            const glm::dvec3 p(-1.0 + 2.0 * base.x, 1.0 - 2.0 * base.y, 0.0);
            mesh.vertices.push_back(makeVertex(s, base, p, {0, 0, 1}, {2, 0, 0}, {0, -2, 0}));
        }
    }
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) addQuad(mesh, uint32_t(n), uint32_t(i), uint32_t(j));
    return mesh;
}

// Rings j = 0 .. rings (colatitude j/rings * pi), each with segments + 1 vertices (the seam at
// u = 1 duplicates u = 0). Pole rings hold one vertex per segment at the segment's mid-longitude
// (i + 0.5) / segments; the (segments + 1)-th pole vertex is unused padding so that the grid
// indexing stays uniform. At a pole dP/du is analytically zero; each pole vertex instead gets the
// limit direction of dP/du at its mid-longitude scaled to the length it has on the adjacent ring
// (2 pi sin(pi / rings) / uvScale.x), close to the per-triangle affine dP/du of its triangle, so
// the tangent frame stays usable and orthogonal. dP/dv and the normal there are their limits.
Mesh makeSphere(const MeshSettings& settings) {
    const Sanitized s = sanitize(settings);
    const int segments = s.segments;
    const int rings = std::max(2, segments / 2);
    const double ringSin = std::sin(kPi / rings);
    Mesh mesh;
    mesh.vertices.reserve(size_t(rings + 1) * size_t(segments + 1));
    for (int j = 0; j <= rings; ++j) {
        const bool pole = j == 0 || j == rings;
        for (int i = 0; i <= segments; ++i) {
            const double baseU = (i + (pole ? 0.5 : 0.0)) / segments;
            const double baseV = double(j) / rings;
            const double phi = 2.0 * kPi * baseU, theta = kPi * baseV;
            const double st = pole ? 0.0 : std::sin(theta),
                         ct = pole ? (j == 0 ? 1.0 : -1.0) : std::cos(theta);
            const glm::dvec3 p(st * std::cos(phi), st * std::sin(phi), ct);
            const glm::dvec3 east(-std::sin(phi), std::cos(phi), 0.0);
            const double dUlength = 2.0 * kPi * (pole ? ringSin : st);
            const glm::dvec3 dPdBaseV = kPi * glm::dvec3(ct * std::cos(phi), ct * std::sin(phi), -st);
            mesh.vertices.push_back(makeVertex(s, {baseU, baseV}, p, p, dUlength * east, dPdBaseV));
        }
    }
    // A band at a pole keeps, of each quad, the one triangle that is not degenerate, with the
    // segment's pole vertex; the order is addQuad's, so winding stays counter-clockwise.
    const auto stride = uint32_t(segments + 1);
    for (int j = 0; j < rings; ++j) {
        for (int i = 0; i < segments; ++i) {
            const auto a = uint32_t(j) * stride + uint32_t(i), b = a + 1;  // vertices (i, j), (i+1, j)
            if (j == 0) {
                mesh.indices.insert(mesh.indices.end(), {a + stride, b + stride, a});  // a: pole i
            } else if (j == rings - 1) {
                mesh.indices.insert(mesh.indices.end(), {a + stride, b, a});  // a + stride: pole i
            } else {
                addQuad(mesh, uint32_t(segments), uint32_t(i), uint32_t(j));
            }
        }
    }
    return mesh;
}

Mesh makeMesh(const MeshSettings& settings) {
    switch (settings.kind) {
        case MeshKind::Sphere:
            return makeSphere(settings);
        case MeshKind::Plane:
            break;
    }
    return makePlane(settings);
}

glm::vec3 toTextureSpace(glm::vec3 dPdu, glm::vec3 dPdv, glm::vec3 normal, glm::vec3 worldVector) {
    return texture_space_glsl::plabToTextureSpace(dPdu, dPdv, normal, worldVector);
}

}  // namespace plab
