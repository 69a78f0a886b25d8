// Plane and sphere meshes with analytic tangent frames (dP/du, dP/dv per uv unit, so uv stretch is
// kept), tangent frames of other meshes from their uv derivatives, ray casts, and the texture-space
// transform of docs/design.md "Units and spaces". Pure geometry: GL buffers live in app/gl, files in
// app/io.
//
// [SECTION] plane and sphere
// [SECTION] tangent frames from uv derivatives
// [SECTION] ray cast, bounds, texture space
#include "core/mesh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <glm/glm.hpp>
#include <limits>
#include <stdexcept>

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

// [SECTION] plane and sphere ---------------------------------------------------------------------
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

namespace {

// A file's mesh with the preset's uv transform: uv * scale + offset, so d/du divides by scale.
Mesh fileMeshWithUvTransform(const MeshSettings& settings) {
    if (!settings.fileMesh)
        throw std::invalid_argument("the mesh file \"" + *settings.file + "\" was named but not loaded");
    const Sanitized s = sanitize(settings);
    Mesh mesh = *settings.fileMesh;
    for (Vertex& v : mesh.vertices) {
        v.uv = glm::vec2(glm::dvec2(v.uv) * s.uvScale + s.uvOffset);
        v.tangent = glm::vec4(glm::vec3(glm::dvec3(v.tangent) / s.uvScale.x), v.tangent.w);
        v.bitangent = glm::vec3(glm::dvec3(v.bitangent) / s.uvScale.y);
    }
    return mesh;
}

}  // namespace

Mesh makeMesh(const MeshSettings& settings) {
    if (settings.file) return fileMeshWithUvTransform(settings);
    switch (settings.kind) {
        case MeshKind::Sphere:
            return makeSphere(settings);
        case MeshKind::Plane:
            break;
    }
    return makePlane(settings);
}

// [SECTION] tangent frames from uv derivatives -------------------------------------------------
namespace {

// One triangle's affine uv -> position map: P(u, v) = P0 + dPdu (u - u0) + dPdv (v - v0), from
// e1 = P1 - P0 = dPdu du1 + dPdv dv1 and e2 likewise (Cramer's rule on the 2 x 2 uv system).
struct TriangleFrame {
    bool usable = false;  // non-zero uv area and finite derivatives
    glm::dvec3 dPdu{0.0}, dPdv{0.0};
    glm::dvec3 areaNormal{0.0};  // e1 x e2 (its length is twice the area)
};

TriangleFrame triangleFrame(const Mesh& mesh, size_t first) {
    const Vertex& a = mesh.vertices[mesh.indices[first]];
    const Vertex& b = mesh.vertices[mesh.indices[first + 1]];
    const Vertex& c = mesh.vertices[mesh.indices[first + 2]];
    const glm::dvec3 e1 = glm::dvec3(b.position) - glm::dvec3(a.position);
    const glm::dvec3 e2 = glm::dvec3(c.position) - glm::dvec3(a.position);
    const glm::dvec2 t1 = glm::dvec2(b.uv) - glm::dvec2(a.uv), t2 = glm::dvec2(c.uv) - glm::dvec2(a.uv);
    TriangleFrame f;
    f.areaNormal = glm::cross(e1, e2);
    const double det = t1.x * t2.y - t2.x * t1.y;
    // Zero uv area, relative to the uv extent: 1e-12 keeps any uv a float can tell apart.
    const double extent = std::max(std::abs(t1.x), std::abs(t2.x)) * std::max(std::abs(t1.y), std::abs(t2.y));
    if (!(std::abs(det) > 1e-12 * extent) || !(extent > 0.0)) return f;
    f.dPdu = (e1 * t2.y - e2 * t1.y) / det;
    f.dPdv = (e2 * t1.x - e1 * t2.x) / det;
    const double lu = glm::length(f.dPdu), lv = glm::length(f.dPdv);
    f.usable = std::isfinite(lu) && std::isfinite(lv) && lu > 0.0 && lv > 0.0;
    return f;
}

// The angle at corner `k` of a triangle, 0 when an edge has no length (atan2(0, 0) = 0).
double cornerAngle(const Mesh& mesh, size_t first, int k) {
    const glm::dvec3 p = mesh.vertices[mesh.indices[first + size_t(k)]].position;
    const glm::dvec3 q = mesh.vertices[mesh.indices[first + size_t((k + 1) % 3)]].position;
    const glm::dvec3 r = mesh.vertices[mesh.indices[first + size_t((k + 2) % 3)]].position;
    const glm::dvec3 x = q - p, y = r - p;
    const double angle = std::atan2(glm::length(glm::cross(x, y)), glm::dot(x, y));
    return std::isfinite(angle) ? angle : 0.0;
}

glm::dvec3 unitOr(glm::dvec3 v, glm::dvec3 fallback) {
    const double l = glm::length(v);
    return std::isfinite(l) && l > 0.0 ? v / l : fallback;
}

// A unit vector perpendicular to unit n: n crossed with the axis least aligned with it.
glm::dvec3 perpendicular(glm::dvec3 n) {
    const glm::dvec3 a = std::abs(n.x) <= std::abs(n.y) && std::abs(n.x) <= std::abs(n.z) ? glm::dvec3(1, 0, 0)
                         : std::abs(n.y) <= std::abs(n.z)                                 ? glm::dvec3(0, 1, 0)
                                                                                          : glm::dvec3(0, 0, 1);
    return glm::normalize(glm::cross(n, a));
}

// What one vertex (or, split, one handedness of it) gathers from its triangles' corners.
struct Gathered {
    glm::dvec3 dPdu{0.0}, dPdv{0.0};  // sums of angle * derivative
    double lengthU = 0.0, lengthV = 0.0;  // sums of angle * |derivative|
    double weight = 0.0;              // sum of angles of usable corners
    bool used = false;                // some corner refers to it
};

}  // namespace

Mesh generateTangentFrames(const Mesh& in, bool keepDirections) {
    const size_t triangles = in.indices.size() / 3, n = in.vertices.size();
    std::vector<TriangleFrame> frames(triangles);
    // Normals: the input's, else the angle-weighted face normal (finite, never NaN).
    std::vector<glm::dvec3> faceNormal(n, glm::dvec3(0.0));
    double sumU = 0.0, sumV = 0.0;
    size_t usable = 0;
    for (size_t t = 0; t < triangles; ++t) {
        frames[t] = triangleFrame(in, 3 * t);
        const glm::dvec3 unit = unitOr(frames[t].areaNormal, glm::dvec3(0.0));
        for (int k = 0; k < 3; ++k) faceNormal[in.indices[3 * t + size_t(k)]] += cornerAngle(in, 3 * t, k) * unit;
        if (frames[t].usable) {
            sumU += glm::length(frames[t].dPdu);
            sumV += glm::length(frames[t].dPdv);
            ++usable;
        }
    }
    std::vector<glm::dvec3> normal(n);
    for (size_t i = 0; i < n; ++i)
        normal[i] = unitOr(glm::dvec3(in.vertices[i].normal), unitOr(faceNormal[i], glm::dvec3(0, 0, 1)));
    const double meanU = usable ? sumU / double(usable) : 1.0, meanV = usable ? sumV / double(usable) : 1.0;

    // Slot 2i gathers vertex i's right-handed corners (dot(n, dP/du x dP/dv) >= 0), 2i + 1 its
    // left-handed ones; with keepDirections everything goes to slot 2i.
    std::vector<Gathered> slots(2 * n);
    std::vector<size_t> cornerSlot(in.indices.size());
    for (size_t t = 0; t < triangles; ++t)
        for (int k = 0; k < 3; ++k) {
            const size_t c = 3 * t + size_t(k), v = in.indices[c];
            const TriangleFrame& f = frames[t];
            const bool left = !keepDirections && f.usable && glm::dot(normal[v], glm::cross(f.dPdu, f.dPdv)) < 0.0;
            cornerSlot[c] = 2 * v + (left ? 1 : 0);
            Gathered& g = slots[cornerSlot[c]];
            g.used = true;
            if (!f.usable) continue;
            const double w = cornerAngle(in, 3 * t, k);
            g.dPdu += w * f.dPdu;
            g.dPdv += w * f.dPdv;
            g.lengthU += w * glm::length(f.dPdu);
            g.lengthV += w * glm::length(f.dPdv);
            g.weight += w;
        }
    // A corner of a triangle with zero uv area has no handedness of its own: it joins its vertex's
    // left-handed slot when only that one is used otherwise.
    for (size_t c = 0; c < in.indices.size(); ++c) {
        const size_t v = in.indices[c];
        if (!frames[c / 3].usable && slots[2 * v].weight == 0.0 && slots[2 * v + 1].weight > 0.0)
            cornerSlot[c] = 2 * v + 1;
    }
    for (Gathered& g : slots) g.used = false;
    for (size_t slot : cornerSlot) slots[slot].used = true;
    // A vertex no triangle uses is kept (with a fallback frame), so vertex indices keep their order.
    for (size_t v = 0; v < n; ++v)
        if (!slots[2 * v].used && !slots[2 * v + 1].used) slots[2 * v].used = true;

    Mesh out;
    out.vertices.reserve(n);
    std::vector<uint32_t> slotVertex(2 * n, 0);
    for (size_t slot = 0; slot < 2 * n; ++slot) {
        const Gathered& g = slots[slot];
        if (!g.used) continue;
        const Vertex& src = in.vertices[slot / 2];
        const glm::dvec3 nv = normal[slot / 2];
        const auto tangentPlane = [&](glm::dvec3 x) { return x - nv * glm::dot(nv, x); };
        glm::dvec3 dPdu, dPdv;
        if (keepDirections) {
            const double lu = g.weight > 0.0 ? g.lengthU / g.weight : meanU;
            const double lv = g.weight > 0.0 ? g.lengthV / g.weight : meanV;
            const glm::dvec3 t = unitOr(tangentPlane(glm::dvec3(src.tangent)), perpendicular(nv));
            dPdu = lu * t;
            dPdv = lv * unitOr(tangentPlane(glm::dvec3(src.bitangent)), glm::cross(nv, t));
        } else {
            dPdu = g.weight > 0.0 ? tangentPlane(g.dPdu / g.weight) : glm::dvec3(0.0);
            dPdv = g.weight > 0.0 ? tangentPlane(g.dPdv / g.weight) : glm::dvec3(0.0);
            const double lu = glm::length(dPdu), lv = glm::length(dPdv);
            if (!(lu > 0.0 && lv > 0.0 && std::isfinite(lu) && std::isfinite(lv))) {
                const glm::dvec3 t = perpendicular(nv);
                dPdu = meanU * t;
                dPdv = meanV * glm::cross(nv, t);
            }
        }
        Vertex v = src;
        v.normal = glm::vec3(nv);
        v.tangent = glm::vec4(glm::vec3(dPdu), signOf(glm::dot(glm::cross(nv, dPdu), dPdv)));
        v.bitangent = glm::vec3(dPdv);
        slotVertex[slot] = uint32_t(out.vertices.size());
        out.vertices.push_back(v);
    }
    out.indices.reserve(in.indices.size());
    for (size_t slot : cornerSlot) out.indices.push_back(slotVertex[slot]);
    return out;
}

// [SECTION] ray cast, bounds, texture space ------------------------------------------------------
std::optional<MeshHit> intersectMesh(const Mesh& mesh, glm::dvec3 origin, glm::dvec3 direction) {
    double best = std::numeric_limits<double>::infinity();
    size_t bestFirst = 0;
    glm::dvec2 bestBary(0.0);
    for (size_t i = 0; i + 2 < mesh.indices.size(); i += 3) {
        const glm::dvec3 p0(mesh.vertices[mesh.indices[i]].position);
        const glm::dvec3 p1(mesh.vertices[mesh.indices[i + 1]].position);
        const glm::dvec3 p2(mesh.vertices[mesh.indices[i + 2]].position);
        const glm::dvec3 e1 = p1 - p0, e2 = p2 - p0;
        const glm::dvec3 pv = glm::cross(direction, e2);
        const double det = glm::dot(e1, pv);
        if (std::abs(det) < 1e-14) continue;
        const glm::dvec3 tv = origin - p0;
        const double b1 = glm::dot(tv, pv) / det;
        if (b1 < 0.0 || b1 > 1.0) continue;
        const glm::dvec3 qv = glm::cross(tv, e1);
        const double b2 = glm::dot(direction, qv) / det;
        if (b2 < 0.0 || b1 + b2 > 1.0) continue;
        const double t = glm::dot(e2, qv) / det;
        if (t > 0.0 && t < best) {
            best = t;
            bestFirst = i;
            bestBary = {b1, b2};
        }
    }
    if (!std::isfinite(best)) return std::nullopt;
    const Vertex& a = mesh.vertices[mesh.indices[bestFirst]];
    const Vertex& b = mesh.vertices[mesh.indices[bestFirst + 1]];
    const Vertex& c = mesh.vertices[mesh.indices[bestFirst + 2]];
    const double w1 = bestBary.x, w2 = bestBary.y, w0 = 1.0 - w1 - w2;
    const auto mix3 = [&](glm::vec3 x, glm::vec3 y, glm::vec3 z) {
        return glm::vec3(w0 * glm::dvec3(x) + w1 * glm::dvec3(y) + w2 * glm::dvec3(z));
    };
    MeshHit hit;
    hit.distance = best;
    hit.position = origin + best * direction;
    hit.triangle = bestFirst / 3;
    hit.dPdu = mix3(glm::vec3(a.tangent), glm::vec3(b.tangent), glm::vec3(c.tangent));
    hit.dPdv = mix3(a.bitangent, b.bitangent, c.bitangent);
    hit.normal = glm::normalize(mix3(a.normal, b.normal, c.normal));
    hit.uv = glm::vec2(w0 * glm::dvec2(a.uv) + w1 * glm::dvec2(b.uv) + w2 * glm::dvec2(c.uv));
    return hit;
}

MeshBounds meshBounds(const Mesh& mesh) {
    if (mesh.vertices.empty()) return {};
    MeshBounds b{mesh.vertices[0].position, mesh.vertices[0].position};
    for (const Vertex& v : mesh.vertices) {
        b.lo = glm::min(b.lo, v.position);
        b.hi = glm::max(b.hi, v.position);
    }
    return b;
}

glm::vec3 toTextureSpace(glm::vec3 dPdu, glm::vec3 dPdv, glm::vec3 normal, glm::vec3 worldVector) {
    return texture_space_glsl::plabToTextureSpace(dPdu, dPdv, normal, worldVector);
}

}  // namespace plab
