// fragmentFrame: the mesh's ray cast (core intersectMesh) at a pixel, and its texture-space vectors.
#include "ui/fragment_frame.h"

#include <glm/glm.hpp>

namespace plab::ui {

std::optional<FragmentFrame> fragmentFrame(const Mesh& mesh, const CameraFrame& camera, glm::ivec2 size,
                                           glm::ivec2 pixel, const std::optional<glm::vec3>& lightDirection) {
    const WorldRay ray = pixelRay(camera, size, glm::dvec2(pixel));
    const std::optional<MeshHit> hit = intersectMesh(mesh, ray.origin, ray.direction);
    if (!hit) return std::nullopt;
    FragmentFrame f;
    f.position = glm::vec3(hit->position);
    f.dPdu = hit->dPdu;
    f.dPdv = hit->dPdv;
    f.normal = hit->normal;
    f.uv = hit->uv;
    f.eyeTS = toTextureSpace(f.dPdu, f.dPdv, f.normal, glm::vec3(-ray.direction));
    if (lightDirection) f.lightTS = toTextureSpace(f.dPdu, f.dPdv, f.normal, *lightDirection);
    return f;
}

}  // namespace plab::ui
