// Mesh files (io/mesh_io.h): glTF 2.0 in its three layouts, OBJ and FBX load with their node
// transforms, uv and tangent frames; every malformed input (made here, and every broken file of
// Debian's assimp-testmodels glTF2 folder) is refused with one line naming the file, or loads
// finite where the file is legal. Never a crash or a partial mesh.
#include "io/mesh_io.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "io/preset_io.h"
#include "io/scene_io.h"
#include "mesh_files.h"
#include "test_paths.h"

namespace plab {
namespace {

using test::GltfLayout;

const std::string kModels = "/usr/share/assimp/models/";  // assimp-testmodels (scripts/deps.sh)

bool finite(glm::vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

void expectFiniteFrames(const Mesh& mesh) {
    ASSERT_FALSE(mesh.indices.empty());
    ASSERT_EQ(mesh.indices.size() % 3, 0u);
    for (uint32_t i : mesh.indices) ASSERT_LT(i, mesh.vertices.size());
    for (const Vertex& v : mesh.vertices) {
        ASSERT_TRUE(finite(v.position) && finite(v.normal) && finite(glm::vec3(v.tangent)) && finite(v.bitangent));
        ASSERT_TRUE(std::isfinite(v.uv.x) && std::isfinite(v.uv.y));
        EXPECT_NEAR(glm::length(v.normal), 1.0f, 1e-4f);
        EXPECT_GT(glm::length(glm::vec3(v.tangent)), 0.0f);
    }
}

// The torus written in each layout loads as the same surface: every loaded vertex is a torus
// vertex (position, normal and uv equal to float precision after the node matrix), all
// triangles kept, frames along the analytic ones (dP/du along the ring, dP/dv along the tube).
struct LayoutCase {
    const char* name;
    const char* file;
    GltfLayout layout;
    bool obj;
    bool tangents;
};
const LayoutCase kLayouts[] = {
    {"gltf_embedded", "torus.gltf", GltfLayout::Embedded, false, false},
    {"gltf_external_bin", "torus.gltf", GltfLayout::External, false, false},
    {"glb", "torus.glb", GltfLayout::Binary, false, false},
    {"glb_with_tangents", "torus.glb", GltfLayout::Binary, false, true},
    {"obj", "torus.obj", GltfLayout::Embedded, true, false},
};

class MeshLayouts : public testing::TestWithParam<LayoutCase> {};

TEST_P(MeshLayouts, LoadTheSameSurfaceWithItsNodeTransform) {
    const LayoutCase& c = GetParam();
    const auto dir = test::scratchDir("mesh_io", c.name);
    const std::string path = (dir / c.file).string();
    const test::TestMesh torus = test::torusMesh(48, 48);  // fine: one-sided seam frames within 4 degrees
    // glTF: a node matrix turning the torus about X by 90 degrees, then moving it by (0.5, 0, 2).
    const std::vector<float> matrix = {1, 0, 0, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0.5f, 0, 2, 1};
    const glm::mat4 m = c.obj ? glm::mat4(1.0f) : glm::make_mat4(matrix.data());
    if (c.obj)
        test::writeObj(path, torus);
    else
        test::writeGltf(path, torus, {c.layout, c.tangents, matrix});
    MeshFileInfo info;
    const Mesh mesh = loadMeshFile(path, &info);
    expectFiniteFrames(mesh);
    EXPECT_EQ(info.triangles, torus.indices.size() / 3);
    EXPECT_EQ(mesh.indices.size(), torus.indices.size());
    EXPECT_EQ(info.fileTangentMeshes, c.tangents ? 1u : 0u);
    for (const Vertex& v : mesh.vertices) {
        bool matched = false;
        for (size_t k = 0; k < torus.positions.size() && !matched; ++k) {
            const glm::vec3 p(m * glm::vec4(torus.positions[k], 1.0f));
            const glm::vec3 n = glm::normalize(glm::mat3(m) * torus.normals[k]);
            matched = glm::length(p - v.position) < 1e-4f && glm::length(torus.uvs[k] - v.uv) < 1e-4f &&
                      glm::dot(n, v.normal) > 0.9999f;
            if (!matched) continue;
            // Frames: along the analytic tangent (ring) and the tube direction, handedness as analytic.
            const glm::vec3 t = glm::mat3(m) * glm::vec3(torus.tangents[k]);
            EXPECT_GT(glm::dot(glm::normalize(glm::vec3(v.tangent)), t), 0.99f) << "dP/du at vertex " << k;
            const glm::vec3 bt = glm::mat3(m) * torus.dPdv[k];
            EXPECT_GT(glm::dot(glm::normalize(v.bitangent), bt), 0.99f) << "dP/dv at vertex " << k;
            // plab's sign is sign(dot(cross(n, dP/du), dP/dv)): glTF's w, which points up the image, negated.
            EXPECT_EQ(v.tangent.w, -torus.tangents[k].w);
        }
        EXPECT_TRUE(matched) << "loaded vertex at " << v.position.x << "," << v.position.y << "," << v.position.z
                             << " uv " << v.uv.x << "," << v.uv.y << " is not a torus vertex";
    }
    // Counter-clockwise seen from outside: each face normal along its vertices' normals.
    for (size_t i = 0; i < mesh.indices.size(); i += 3) {
        const Vertex &a = mesh.vertices[mesh.indices[i]], &b = mesh.vertices[mesh.indices[i + 1]],
                     &cc = mesh.vertices[mesh.indices[i + 2]];
        EXPECT_GT(glm::dot(glm::cross(b.position - a.position, cc.position - a.position), a.normal), 0.0f);
    }
}

INSTANTIATE_TEST_SUITE_P(Files, MeshLayouts, testing::ValuesIn(kLayouts),
                         [](const testing::TestParamInfo<LayoutCase>& i) { return std::string(i.param.name); });

// The file's TANGENT sign is used: flipping w in the file flips dP/dv (and the sign) in plab.
TEST(MeshTangents, TheFilesHandednessSignIsKept) {
    const auto dir = test::scratchDir("mesh_io", "tangent_sign");
    test::TestMesh torus = test::torusMesh(16, 8);
    for (glm::vec4& t : torus.tangents) t.w = -t.w;
    const std::string path = (dir / "flipped.glb").string();
    test::writeGltf(path, torus, {GltfLayout::Binary, true, {}});
    const Mesh flipped = loadMeshFile(path);
    const Mesh generated = generateTangentFrames(flipped);  // from the uv: the true handedness
    ASSERT_EQ(flipped.vertices.size(), generated.vertices.size());
    for (size_t k = 0; k < flipped.vertices.size(); ++k) {
        EXPECT_EQ(flipped.vertices[k].tangent.w, -generated.vertices[k].tangent.w);
        EXPECT_LT(glm::dot(flipped.vertices[k].bitangent, generated.vertices[k].bitangent), 0.0f);
    }
}

// FBX from assimp-testmodels: a cube with uv (frames generated) and mirrored cubes whose file
// carries tangents; both finite, every triangle kept.
TEST(MeshFbx, TestModelsLoad) {
    for (const auto& [file, triangles, tangentMeshes] :
         {std::tuple{"FBX/phong_cube.fbx", size_t(12), size_t(0)},
          std::tuple{"FBX/cubes_with_mirroring_and_pivot.fbx", size_t(12 * 3 + 384), size_t(4)}}) {
        SCOPED_TRACE(file);
        MeshFileInfo info;
        const Mesh mesh = loadMeshFile(kModels + file, &info);
        expectFiniteFrames(mesh);
        EXPECT_EQ(info.triangles, triangles);
        EXPECT_EQ(info.fileTangentMeshes, tangentMeshes);
    }
}

// Malformed input, one case a row: the file's text (or a testmodels path) and what the one-line
// message must say. Every message starts with the file's path.
struct BadCase {
    const char* name;
    const char* file;      // written into the scratch folder from `text`, or under kModels when text is null
    const char* text;
    const char* expected;  // substring of the message; null: the file is legal and must load finite
};
const BadCase kBadCases[] = {
    {"missing_file", "absent.obj", nullptr, "Unable to open file"},
    {"parse_failure", "junk.glb", "not a mesh\n", "No suitable reader"},
    {"gltf_truncated", "cut.gltf", "{\"asset\": {\"version\": \"2.0\"}, \"meshes\": [", "cut.gltf"},
    {"nan_position", "nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n",
     "vertex 1 has a non-finite position"},
    {"inf_position", "inf.obj", "v 0 0 0\nv inf 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n",
     "non-finite position"},
    {"face_past_vertices", "past.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\nf 1/1 2/2 7/3\n",
     "vertex index out of range"},
    {"zero_triangles", "points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n", "no faces"},
    {"only_lines", "lines.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nl 1 2\n", "zero triangles"},
    {"no_uv", "nouv.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "no uv set 0"},
    // Every broken file of assimp-testmodels' glTF2 folder.
    {"tm_bad_normals", "glTF2/BoxBadNormals-glTF-Binary/BoxBadNormals.glb", nullptr, "no uv set 0"},
    {"tm_infinites", "glTF2/BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb", nullptr, "non-finite position"},
    {"tm_incorrect_vertex_arrays", "glTF2/IncorrectVertexArrays/Cube.gltf", nullptr, "vertices were dropped"},
    {"tm_index_out_of_range", "glTF2/IndexOutOfRange/IndexOutOfRange.gltf", nullptr, "out-of-range indices"},
    {"tm_all_indices_out_of_range", "glTF2/IndexOutOfRange/AllIndicesOutOfRange.gltf", nullptr, "out-of-range indices"},
    {"tm_missing_bin", "glTF2/MissingBin/BoxTextured.gltf", nullptr, "could not open referenced file"},
    {"tm_recursive_nodes", "glTF2/RecursiveNodes/RecursiveNodes.gltf", nullptr, "recursive reference"},
    {"tm_schema_failure", "glTF2/SchemaFailures/sceneWrongType.gltf", nullptr, "not of type \"uint\""},
    {"tm_no_scene", "glTF2/TestNoRootNode/NoScene.gltf", nullptr, "No scene"},
    {"tm_scene_without_nodes", "glTF2/TestNoRootNode/SceneWithoutNodes.gltf", nullptr, "no triangle mesh"},
    {"tm_bad_array", "glTF2/wrongTypes/badArray.gltf", nullptr, "not of type \"array\""},
    {"tm_bad_extension", "glTF2/wrongTypes/badExtension.gltf", nullptr, "not of type \"object\""},
    {"tm_bad_number", "glTF2/wrongTypes/badNumber.gltf", nullptr, "not of type \"number\""},
    {"tm_bad_object", "glTF2/wrongTypes/badObject.gltf", nullptr, "not of type \"object\""},
    {"tm_bad_string", "glTF2/wrongTypes/badString.gltf", nullptr, "not of type \"string\""},
    {"tm_bad_uint", "glTF2/wrongTypes/badUint.gltf", nullptr, "not of type \"uint\""},
};

class MalformedMesh : public testing::TestWithParam<BadCase> {};

TEST_P(MalformedMesh, OneLineNamingTheFileOrAFiniteMesh) {
    const BadCase& c = GetParam();
    std::string path = kModels + c.file;
    if (c.text || std::string(c.name) == "missing_file") {
        const auto dir = test::scratchDir("mesh_io_bad", c.name);
        path = (dir / c.file).string();
        if (c.text) std::ofstream(path, std::ios::binary) << c.text;
    }
    if (!c.expected) {
        expectFiniteFrames(loadMeshFile(path));
        return;
    }
    try {
        (void)loadMeshFile(path);
        FAIL() << "loaded";
    } catch (const MeshFileError& e) {
        const std::string what = e.what();
        EXPECT_EQ(what.rfind(path + ": ", 0), 0u) << what;
        EXPECT_NE(what.find(c.expected), std::string::npos) << what;
        EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
}

INSTANTIATE_TEST_SUITE_P(Cases, MalformedMesh, testing::ValuesIn(kBadCases),
                         [](const testing::TestParamInfo<BadCase>& i) { return std::string(i.param.name); });

// Through a preset: the file is relative to the preset, the error names preset, /mesh/file and the
// mesh file, and the camera frames the mesh unless the preset places it; a save keeps the file.
TEST(MeshPreset, LoadsRelativeFramesAndRoundTrips) {
    const auto dir = test::scratchDir("mesh_io", "preset");
    std::filesystem::create_directories(dir / "assets");
    test::writeGltf((dir / "assets" / "torus.glb").string(), test::torusMesh(16, 8, 10.0f, 4.0f),
                    {GltfLayout::Binary, false, {}});
    const std::string presetFile = (dir / "p.json").string();
    std::ofstream(presetFile) << R"({"plab_preset": 1, "mesh": {"file": "assets/torus.glb", "uv_scale": [2, 1]}})";
    const LoadedScene scene = loadScene(presetFile);
    ASSERT_TRUE(scene.preset.mesh.fileMesh);
    EXPECT_FALSE(scene.preset.camera.frameMesh);
    EXPECT_NEAR(glm::length(scene.preset.camera.target), 0.0f, 1e-4f);
    EXPECT_GT(scene.preset.camera.distance, 14.0f / std::sin(glm::radians(22.5f)));  // radius >= 14
    EXPECT_EQ(makeMesh(scene.preset.mesh).vertices.size(), scene.preset.mesh.fileMesh->vertices.size());

    const std::string saved = (dir / "saved.json").string();
    savePreset(scene.preset, saved);
    const Preset again = loadPreset(saved);
    ASSERT_TRUE(again.mesh.file);
    EXPECT_EQ(std::filesystem::canonical(*again.mesh.file), std::filesystem::canonical(dir / "assets" / "torus.glb"));
    EXPECT_FALSE(again.camera.frameMesh);  // the saved camera is explicit
    EXPECT_EQ(again.camera.distance, scene.preset.camera.distance);
    EXPECT_EQ(again.mesh.uvScale, glm::vec2(2, 1));

    std::ofstream(presetFile) << R"({"plab_preset": 1, "mesh": {"file": "assets/torus.glb"}, "camera": {"distance": 3}})";
    EXPECT_FALSE(loadPreset(presetFile).camera.frameMesh);
    EXPECT_EQ(loadScene(presetFile).preset.camera.distance, 3.0f);

    std::ofstream(dir / "assets" / "bad.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    std::ofstream(presetFile) << R"({"plab_preset": 1, "mesh": {"file": "assets/bad.obj"}})";
    try {
        (void)loadScene(presetFile);
        FAIL() << "loaded";
    } catch (const MeshFileError& e) {
        const std::string what = e.what();
        EXPECT_EQ(what.rfind(presetFile + ": /mesh/file: ", 0), 0u) << what;
        EXPECT_NE(what.find("bad.obj: "), std::string::npos) << what;
    }
}

// The reader's refusals for the mesh block.
TEST(MeshPreset, ReaderRefusals) {
    const auto dir = test::scratchDir("mesh_io", "refusals");
    std::ofstream(dir / "m.obj") << "v 0 0 0\n";
    for (const auto& [text, pointer] : {
             std::pair{R"({"plab_preset": 1, "mesh": {"file": "absent.glb"}})", "/mesh/file"},
             std::pair{R"({"plab_preset": 1, "mesh": {"file": "m.obj", "kind": "plane"}})", "/mesh/kind"},
             std::pair{R"({"plab_preset": 1, "mesh": {"file": "m.obj", "segments": 8}})", "/mesh/segments"},
             std::pair{R"({"plab_preset": 1, "mesh": {"file": 3}})", "/mesh/file"},
         }) {
        const std::string file = (dir / "p.json").string();
        std::ofstream(file) << text;
        try {
            (void)loadPreset(file);
            ADD_FAILURE() << text;
        } catch (const PresetError& e) {
            EXPECT_NE(std::string(e.what()).find(pointer), std::string::npos) << e.what();
        }
    }
}

}  // namespace
}  // namespace plab
