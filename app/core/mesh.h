// Meshes with per-vertex tangent frames, and the texture-space eye vector of DESIGN.md:
// E = normalize(inverse([dP/du, dP/dv, n * sqrt(|dP/du| |dP/dv|)]) * e). Pure geometry.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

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

// Plane: 2 x 2 world units in z = 0 centred at the origin, normal +Z; u grows along +X and v along
// -Y (v grows down the image, so the map reads upright seen from +Z with +Y up).
Mesh makePlane(const MeshSettings& settings);
// Sphere of radius 1 at the origin: u = longitude / 2pi, v = colatitude / pi (v = 0 at +Z).
Mesh makeSphere(const MeshSettings& settings);
Mesh makeMesh(const MeshSettings& settings);

// DESIGN.md's texture-space transform of a world-space vector, normalised. A degenerate frame
// (zero or parallel dP/du, dP/dv) or a zero vector returns (0, 0, 0): techniques treat that as
// unusable and return To.
glm::vec3 toTextureSpace(glm::vec3 dPdu, glm::vec3 dPdv, glm::vec3 normal, glm::vec3 worldVector);

}  // namespace plab
