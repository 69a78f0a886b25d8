// Meshes with per-vertex tangent frames, and the texture-space eye vector of docs/design.md
// "Units and spaces": E = normalize(inverse([dP/du, dP/dv, n * sqrt(|dP/du| |dP/dv|)]) * e).
// Pure geometry: tangent frames from uv derivatives, ray casts, bounds. Reading files is io's.
#pragma once

#include <cstdint>
#include <optional>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <vector>

#include "core/preset.h"

namespace plab {

struct Vertex {
    glm::vec3 position{0.0f};
    glm::vec3 normal{0.0f, 0.0f, 1.0f};  // unit
    glm::vec2 uv{0.0f};                  // includes the mesh's uvScale and uvOffset
    glm::vec4 tangent{0.0f};             // xyz = dP/du (not normalised: carries uv stretch),
                                         // w = bitangent sign: sign(dot(cross(n, T), dP/dv))
    glm::vec3 bitangent{0.0f};           // dP/dv (not normalised)
};

struct Mesh {
    std::vector<Vertex> vertices;
    std::vector<uint32_t> indices;  // triangles, counter-clockwise seen from outside
};

// Both meshes clamp uvScale, uvOffset and segments to core/limits.h (NaN -> the default). With u to
// the right and v down seen from outside, their frames are left-handed: tangent.w = -1.

// Plane: 2 x 2 world units in z = 0 centred at the origin, normal +Z; u grows along +X and v along
// -Y (v grows down the image, so the map reads upright seen from +Z with +Y up). A grid of
// segments x segments quads; dP/du = (2 / uvScale.x, 0, 0), dP/dv = (0, -2 / uvScale.y, 0).
Mesh makePlane(const MeshSettings& settings);
// Sphere of radius 1 at the origin: u = longitude / 2pi, v = colatitude / pi (v = 0 at +Z).
// `segments` longitude segments, max(2, segments / 2) latitude bands, the seam at u = 0 / 1
// duplicated. Each pole has one vertex per segment at the segment's mid-longitude; there dP/du
// (analytically zero) is its limit direction scaled to its length on the adjacent ring, so the
// pole triangles keep a usable frame that matches their own uv -> position map.
Mesh makeSphere(const MeshSettings& settings);
// The preset's mesh: plane, sphere, or the file's triangles (settings.fileMesh, which io loads;
// std::invalid_argument when a file is named but not loaded) with uv = uv * uvScale + uvOffset
// and dP/du, dP/dv divided by uvScale.
Mesh makeMesh(const MeshSettings& settings);

// Tangent frames from the uv derivatives (docs/presets.md "Mesh files"). Each triangle's affine
// uv -> position map gives its dP/du, dP/dv; a vertex gets the mean over its triangles weighted by
// the corner angle, projected onto the plane of its normal. Vertices are only shared by triangles
// of one handedness: a vertex whose triangles disagree (mirrored uv) is split in two. A triangle
// with zero uv area (or zero geometric area) contributes nothing; a vertex left with nothing gets
// a finite fallback frame perpendicular to its normal, of the mesh's mean |dP/du|, |dP/dv| (1
// when no triangle has any). A zero or non-finite normal is replaced by the vertex's angle-
// weighted face normal. With `keepDirections` the input's tangent.xyz and bitangent are the
// file's directions (any length; the sign is theirs) and only their lengths, the mean |dP/du| and
// |dP/dv|, come from the triangles; nothing is split.
Mesh generateTangentFrames(const Mesh& mesh, bool keepDirections = false);

// The first triangle hit by the ray origin + t * direction (t > 0, direction unit), by
// Moller-Trumbore in double precision, with its attributes interpolated as the rasteriser does
// (barycentric in world space): what the shader sees at that point. Null on a miss.
struct MeshHit {
    double distance = 0.0;  // t
    glm::dvec3 position{0.0};
    size_t triangle = 0;    // index into indices / 3
    glm::vec3 dPdu{0.0f}, dPdv{0.0f};
    glm::vec3 normal{0.0f, 0.0f, 1.0f};  // normalised
    glm::vec2 uv{0.0f};
};
std::optional<MeshHit> intersectMesh(const Mesh& mesh, glm::dvec3 origin, glm::dvec3 direction);

struct MeshBounds {
    glm::vec3 lo{0.0f}, hi{0.0f};  // axis-aligned, over every vertex; both 0 for an empty mesh
};
MeshBounds meshBounds(const Mesh& mesh);

// The texture-space transform (docs/design.md) of a world-space vector, normalised. A degenerate frame
// (zero or parallel dP/du, dP/dv) or a zero vector returns (0, 0, 0): techniques treat that as
// unusable and return To.
glm::vec3 toTextureSpace(glm::vec3 dPdu, glm::vec3 dPdv, glm::vec3 normal, glm::vec3 worldVector);

}  // namespace plab
