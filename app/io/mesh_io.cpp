// Mesh files through Assimp (io/mesh_io.h). Assimp triangulates, joins identical vertices, makes
// smooth normals where the file has none and flips v to plab's convention (v grows down the
// image: glTF's own uv, OBJ and FBX's 1 - v); this file walks the default scene's nodes, bakes
// their transforms, checks every number and index, and hands each mesh to core for its frames.
#include "io/mesh_io.h"

#include <assimp/DefaultLogger.hpp>
#include <assimp/Importer.hpp>
#include <assimp/LogStream.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <array>
#include <cmath>
#include <mutex>
#include <string_view>
#include <vector>

#include <fmt/format.h>
#include <glm/glm.hpp>

namespace plab {
namespace {

// Assimp warnings that mean it left part of the file out and carried on: the mesh would be
// silently partial, so each is an error here (the warning's text is quoted).
constexpr std::array<std::string_view, 4> kDroppedDataWarnings = {
    "out-of-range indices",        // glTF 2.0: faces with an index past the accessor, dropped
    "vertices were dropped",       // glTF 2.0: a vertex count that does not fit the primitive mode
    "index out of range",          // OBJ, and other readers' per-face checks
    "index is out of range",
};

// Collects what Assimp logs during one import (the logger is global: imports are serialised).
struct WarningCollector : Assimp::LogStream {
    std::vector<std::string> dropped;
    std::string lastError;
    void write(const char* message) override {
        std::string text(message);
        while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
        for (std::string_view needle : kDroppedDataWarnings)
            if (text.find(needle) != std::string::npos) dropped.push_back(text);
    }
};

std::mutex sImportMutex;

bool finite(const aiVector3D& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

std::string shown(const aiVector3D& v) { return fmt::format("({}, {}, {})", v.x, v.y, v.z); }

// The Assimp message without its "Warn,  T0: " prefix.
std::string messageText(const std::string& logged) {
    const size_t colon = logged.find(": ");
    return colon == std::string::npos ? logged : logged.substr(colon + 2);
}

struct Walk {
    const std::string& path;
    const aiScene& scene;
    std::vector<Vertex> vertices;
    std::vector<uint32_t> indices;
    MeshFileInfo info;

    [[noreturn]] void fail(const std::string& what) const { throw MeshFileError(path + ": " + what); }

    std::string meshName(unsigned m) const {
        const aiString& name = scene.mMeshes[m]->mName;
        return name.length ? fmt::format("mesh {} (\"{}\")", m, name.C_Str()) : fmt::format("mesh {}", m);
    }

    void node(const aiNode& n, const glm::dmat4& parent, int depth) {
        if (depth > 256) fail("the node hierarchy is more than 256 levels deep");
        const aiMatrix4x4& a = n.mTransformation;  // row-major; glm is column-major
        const glm::dmat4 local(a.a1, a.b1, a.c1, a.d1, a.a2, a.b2, a.c2, a.d2, a.a3, a.b3, a.c3, a.d3, a.a4, a.b4,
                               a.c4, a.d4);
        const glm::dmat4 world = parent * local;
        for (unsigned i = 0; i < n.mNumMeshes; ++i) {
            if (n.mMeshes[i] >= scene.mNumMeshes)
                fail(fmt::format("node \"{}\" names mesh {} of {}", n.mName.C_Str(), n.mMeshes[i], scene.mNumMeshes));
            mesh(n.mMeshes[i], world);
        }
        for (unsigned i = 0; i < n.mNumChildren; ++i) node(*n.mChildren[i], world, depth + 1);
    }

    void mesh(unsigned m, const glm::dmat4& world) {
        const aiMesh& a = *scene.mMeshes[m];
        // Points and lines are not part of a triangle mesh (Assimp sorts them into meshes of their own).
        size_t triangles = 0;
        for (unsigned f = 0; f < a.mNumFaces; ++f) triangles += a.mFaces[f].mNumIndices == 3;
        if (triangles == 0) return;
        const std::string name = meshName(m);
        // What the file holds is checked before what plab needs of it: a broken file is named as broken.
        for (unsigned v = 0; v < a.mNumVertices; ++v) {
            if (!finite(a.mVertices[v]))
                fail(fmt::format("{}: vertex {} has a non-finite position {}", name, v, shown(a.mVertices[v])));
            if (a.HasNormals() && !finite(a.mNormals[v]))
                fail(fmt::format("{}: vertex {} has a non-finite normal {}", name, v, shown(a.mNormals[v])));
            if (a.HasTextureCoords(0) && !finite(a.mTextureCoords[0][v]))
                fail(fmt::format("{}: vertex {} has a non-finite uv {}", name, v, shown(a.mTextureCoords[0][v])));
            if (a.HasTangentsAndBitangents() && !(finite(a.mTangents[v]) && finite(a.mBitangents[v])))
                fail(fmt::format("{}: vertex {} has a non-finite tangent {} or bitangent {}", name, v,
                                 shown(a.mTangents[v]), shown(a.mBitangents[v])));
        }
        if (!a.HasTextureCoords(0) || a.mNumUVComponents[0] < 2)
            fail(name + ": no uv set 0 (texture coordinates), which parallax mapping needs");
        const glm::dmat3 linear(world);
        const glm::dmat3 normalMatrix = glm::transpose(glm::inverse(linear));
        const bool mirrored = glm::determinant(linear) < 0.0;
        const bool fileTangents = a.HasTangentsAndBitangents();

        Mesh part;
        part.vertices.resize(a.mNumVertices);
        for (unsigned v = 0; v < a.mNumVertices; ++v) {
            const auto d3 = [](const aiVector3D& x) { return glm::dvec3(x.x, x.y, x.z); };
            const glm::dvec3 p = glm::dvec3(world * glm::dvec4(d3(a.mVertices[v]), 1.0));
            if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) ||
                std::abs(p.x) > 3e38 || std::abs(p.y) > 3e38 || std::abs(p.z) > 3e38)
                fail(fmt::format("{}: vertex {} is not finite in world space (the node transforms overflow)", name, v));
            Vertex& out = part.vertices[v];
            out.position = glm::vec3(p);
            out.normal = a.HasNormals() ? glm::vec3(normalMatrix * d3(a.mNormals[v])) : glm::vec3(0.0f);
            out.uv = glm::vec2(a.mTextureCoords[0][v].x, a.mTextureCoords[0][v].y);
            if (fileTangents) {
                // Assimp's bitangent points along its v, which grows up the image (glTF's
                // cross(n, t) * w, FBX's binormal); aiProcess_FlipUVs flips v but not the bitangent
                // (Assimp 5.2), so plab's dP/dv, toward v growing down, is its opposite.
                out.tangent = glm::vec4(glm::vec3(linear * d3(a.mTangents[v])), 0.0f);
                out.bitangent = glm::vec3(-(linear * d3(a.mBitangents[v])));
            }
        }
        part.indices.reserve(3 * triangles);
        for (unsigned f = 0; f < a.mNumFaces; ++f) {
            const aiFace& face = a.mFaces[f];
            if (face.mNumIndices != 3) continue;
            for (unsigned k = 0; k < 3; ++k)
                if (face.mIndices[k] >= a.mNumVertices)
                    fail(fmt::format("{}: face {} refers to vertex {}, past its {} vertices", name, f, face.mIndices[k],
                                     a.mNumVertices));
            // A mirroring transform turns counter-clockwise into clockwise: put it back.
            const unsigned i1 = mirrored ? 2 : 1, i2 = mirrored ? 1 : 2;
            part.indices.insert(part.indices.end(), {face.mIndices[0], face.mIndices[i1], face.mIndices[i2]});
        }
        const Mesh framed = generateTangentFrames(part, fileTangents);
        const auto base = uint32_t(vertices.size());
        if (vertices.size() + framed.vertices.size() > uint64_t(UINT32_MAX)) fail("more than 2^32 vertices");
        vertices.insert(vertices.end(), framed.vertices.begin(), framed.vertices.end());
        for (uint32_t i : framed.indices) indices.push_back(base + i);
        ++info.meshes;
        info.fileTangentMeshes += fileTangents;
        info.triangles += triangles;
    }
};

}  // namespace

Mesh loadMeshFile(const std::string& path, MeshFileInfo* info) {
    const std::lock_guard<std::mutex> lock(sImportMutex);
    Assimp::DefaultLogger::create(nullptr, Assimp::Logger::NORMAL, 0);
    auto* collector = new WarningCollector;  // owned by the logger once attached
    Assimp::DefaultLogger::get()->attachStream(collector, Assimp::Logger::Warn | Assimp::Logger::Err);
    Assimp::Importer importer;
    const unsigned flags = aiProcess_Triangulate | aiProcess_SortByPType | aiProcess_JoinIdenticalVertices |
                           aiProcess_GenSmoothNormals | aiProcess_FlipUVs | aiProcess_ValidateDataStructure;
    const aiScene* scene = importer.ReadFile(path, flags);
    const std::vector<std::string> dropped = collector->dropped;
    Assimp::DefaultLogger::kill();  // deletes the collector
    // Dropped data first: when Assimp then refuses the scene ("has no faces"), the drop is the cause.
    if (!dropped.empty())
        throw MeshFileError(fmt::format("{}: part of the file cannot be used (Assimp: \"{}\")", path, messageText(dropped[0])));
    if (!scene) throw MeshFileError(path + ": " + importer.GetErrorString());
    if ((scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) || !scene->mRootNode)
        throw MeshFileError(path + ": no triangle mesh in the default scene (the scene is incomplete or empty)");
    Walk walk{path, *scene, {}, {}, {}};
    walk.node(*scene->mRootNode, glm::dmat4(1.0), 0);
    if (walk.indices.empty()) throw MeshFileError(path + ": no triangle mesh in the default scene (zero triangles)");
    if (info) *info = walk.info;
    Mesh mesh;
    mesh.vertices = std::move(walk.vertices);
    mesh.indices = std::move(walk.indices);
    return mesh;
}

}  // namespace plab
