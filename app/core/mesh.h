// Meshes with per-vertex tangent frames, and the texture-space eye vector of docs/design.md
// "Units and spaces": E = normalize(inverse([dP/du, dP/dv, n * sqrt(|dP/du| |dP/dv|)]) * e).
// Pure geometry.
#pragma once

#include <cstdint>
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
Mesh makeMesh(const MeshSettings& settings);

// The texture-space transform (docs/design.md) of a world-space vector, normalised. A degenerate frame
// (zero or parallel dP/du, dP/dv) or a zero vector returns (0, 0, 0): techniques treat that as
// unusable and return To.
glm::vec3 toTextureSpace(glm::vec3 dPdu, glm::vec3 dPdv, glm::vec3 normal, glm::vec3 worldVector);

}  // namespace plab
