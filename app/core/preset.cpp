// Names of the preset enums (the JSON spellings).
#include "core/preset.h"

namespace plab {

const char* meshName(MeshKind kind) { return kind == MeshKind::Plane ? "plane" : "sphere"; }

std::optional<MeshKind> meshFromName(std::string_view name) {
    if (name == "plane") return MeshKind::Plane;
    if (name == "sphere") return MeshKind::Sphere;
    return std::nullopt;
}

const char* projectionName(Projection p) { return kProjectionNames[p == Projection::Perspective ? 0 : 1]; }

std::optional<Projection> projectionFromName(std::string_view name) {
    if (name == kProjectionNames[0]) return Projection::Perspective;
    if (name == kProjectionNames[1]) return Projection::Orthographic;
    return std::nullopt;
}

const char* normalConventionName(NormalConvention convention) {
    return convention == NormalConvention::OpenGl ? "opengl" : "directx";
}

std::optional<NormalConvention> normalConventionFromName(std::string_view name) {
    if (name == "opengl") return NormalConvention::OpenGl;
    if (name == "directx") return NormalConvention::DirectX;
    return std::nullopt;
}

}  // namespace plab
