// fragmentFrame: Moller-Trumbore over the mesh's triangles, barycentric frame interpolation.
#include "ui/fragment_frame.h"

#include <cmath>
#include <limits>

#include <glm/glm.hpp>

namespace plab::ui {

std::optional<FragmentFrame> fragmentFrame(const Mesh& mesh, const CameraFrame& camera, glm::ivec2 size,
                                           glm::ivec2 pixel, const std::optional<glm::vec3>& lightDirection) {
    const WorldRay ray = pixelRay(camera, size, glm::dvec2(pixel));
    double best = std::numeric_limits<double>::infinity();
    size_t bestTri = 0;
    glm::dvec2 bestBary(0.0);
    for (size_t i = 0; i + 2 < mesh.indices.size(); i += 3) {
        const glm::dvec3 p0(mesh.vertices[mesh.indices[i]].position);
        const glm::dvec3 p1(mesh.vertices[mesh.indices[i + 1]].position);
        const glm::dvec3 p2(mesh.vertices[mesh.indices[i + 2]].position);
        const glm::dvec3 e1 = p1 - p0, e2 = p2 - p0;
        const glm::dvec3 pv = glm::cross(ray.direction, e2);
        const double det = glm::dot(e1, pv);
        if (std::abs(det) < 1e-14) continue;
        const glm::dvec3 tv = ray.origin - p0;
        const double b1 = glm::dot(tv, pv) / det;
        if (b1 < 0.0 || b1 > 1.0) continue;
        const glm::dvec3 qv = glm::cross(tv, e1);
        const double b2 = glm::dot(ray.direction, qv) / det;
        if (b2 < 0.0 || b1 + b2 > 1.0) continue;
        const double t = glm::dot(e2, qv) / det;
        if (t > 0.0 && t < best) {
            best = t;
            bestTri = i;
            bestBary = {b1, b2};
        }
    }
    if (!std::isfinite(best)) return std::nullopt;
    const Vertex& a = mesh.vertices[mesh.indices[bestTri]];
    const Vertex& b = mesh.vertices[mesh.indices[bestTri + 1]];
    const Vertex& c = mesh.vertices[mesh.indices[bestTri + 2]];
    const float w1 = float(bestBary.x), w2 = float(bestBary.y), w0 = 1.0f - w1 - w2;
    FragmentFrame f;
    f.position = glm::vec3(ray.origin + best * ray.direction);
    f.dPdu = w0 * glm::vec3(a.tangent) + w1 * glm::vec3(b.tangent) + w2 * glm::vec3(c.tangent);
    f.dPdv = w0 * a.bitangent + w1 * b.bitangent + w2 * c.bitangent;
    f.normal = glm::normalize(w0 * a.normal + w1 * b.normal + w2 * c.normal);
    f.uv = w0 * a.uv + w1 * b.uv + w2 * c.uv;
    f.eyeTS = toTextureSpace(f.dPdu, f.dPdv, f.normal, glm::vec3(-ray.direction));
    if (lightDirection) f.lightTS = toTextureSpace(f.dPdu, f.dPdv, f.normal, *lightDirection);
    return f;
}

}  // namespace plab::ui
