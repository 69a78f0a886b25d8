// Mesh files (glTF 2.0 .gltf/.glb, OBJ, FBX) through Assimp into core's Mesh: every triangle mesh
// of the default scene with its node transforms baked into world space, uv set 0, and tangent
// frames (the file's directions when it has them, else generated: core generateTangentFrames).
// Validates what Assimp returns; never a partial mesh. docs/presets.md "Mesh files".
#pragma once

#include "core/error.h"

#include <stdexcept>
#include <string>

#include "core/mesh.h"

namespace plab {

// "PATH: what is wrong" (one line).
struct MeshFileError : ErrorOf<ErrorKind::BadInput, true> {  // core/error.h
    using ErrorOf::ErrorOf;
};

struct MeshFileInfo {
    size_t meshes = 0;           // triangle meshes drawn (instances: a mesh under two nodes counts twice)
    size_t fileTangentMeshes = 0;  // of them, with the file's tangents
    size_t triangles = 0;
};

// Throws MeshFileError: unreadable, unparsable, non-finite positions, normals, uv or tangents, an
// index past the vertex list, data Assimp dropped (its warnings say so), no uv set 0, no triangle.
Mesh loadMeshFile(const std::string& path, MeshFileInfo* info = nullptr);

}  // namespace plab
