// Mesh files end to end: `plab render` of a tangent-less glTF, an OBJ (both made here) and an FBX
// (Debian's assimp-testmodels) covers exactly the pixels whose ray hits the file's triangles on
// the CPU (the framed camera included), `plab probe --pixel` there reports the E and To of the CPU
// ray cast through the file's mesh within 1e-4, and a broken mesh is one line, exit 2.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/camera.h"
#include "core/mesh.h"
#include "io/image_io.h"
#include "io/scene_io.h"
#include "mesh_files.h"
#include "run_command.h"
#include "test_paths.h"

namespace plab {
namespace {

struct FileCase {
    const char* name;
    const char* meshFile;  // relative to the preset's folder, or absolute
    int (*make)(const std::filesystem::path& dir);  // writes the mesh file; null for testmodels
};

int makeGltf(const std::filesystem::path& dir) {
    test::writeGltf((dir / "torus.gltf").string(), test::torusMesh(), {test::GltfLayout::Embedded, false, {}});
    return 0;
}
int makeObj(const std::filesystem::path& dir) {
    test::writeObj((dir / "torus.obj").string(), test::torusMesh());
    return 0;
}

const FileCase kFiles[] = {
    {"gltf_without_tangents", "torus.gltf", makeGltf},
    {"obj", "torus.obj", makeObj},
    {"fbx", "/usr/share/assimp/models/FBX/phong_cube.fbx", nullptr},
};

class MeshFileRender : public testing::TestWithParam<FileCase> {};

// Coverage: a magenta background, which no lit surface pixel equals; a pixel counts only where its
// ray and its 8 neighbours' agree on hit or miss (silhouette pixels are a rasterisation call).
// Probe: the covered pixel nearest the centre whose neighbours are covered too; E and To against
// the CPU's ray cast (float interpolation on the GPU: a few 1e-6 measured, bound 1e-4).
TEST_P(MeshFileRender, CoverageAndProbeMatchTheCpuRayCast) {
    const FileCase& c = GetParam();
    const auto dir = test::scratchDir("mesh_file", c.name);
    if (c.make) c.make(dir);
    const std::string preset = (dir / "p.json").string();
    std::ofstream(preset) << nlohmann::json{
        {"plab_preset", 1},
        {"technique", {{"name", "pom"}, {"height_scale", 0.04}}},
        {"height_map", {{"generator", "bricks"}}},
        {"mesh", {{"file", c.meshFile}}},
        {"camera", {{"azimuth_deg", 20}, {"elevation_deg", 35}}},
        {"render", {{"size", {80, 64}}, {"background", {1, 0, 1}}}}}.dump();
    const std::string png = (dir / "out.png").string();
    const test::CommandOutput r = test::runPlab("render " + preset + " -o " + png);
    ASSERT_EQ(r.status, 0) << r.out;
    const Image image = readImage(png);

    const LoadedScene scene = loadScene(preset);
    const Mesh mesh = makeMesh(scene.preset.mesh);
    const glm::ivec2 size = scene.preset.renderSize;
    const CameraFrame frame = cameraFrame(scene.preset.camera, float(size.x) / float(size.y));
    std::vector<int> hit(size_t(size.x * size.y));
    for (int y = 0; y < size.y; ++y)
        for (int x = 0; x < size.x; ++x) {
            const WorldRay ray = pixelRay(frame, size, {x, y});
            hit[size_t(y * size.x + x)] = intersectMesh(mesh, ray.origin, ray.direction).has_value();
        }
    int checked = 0, covered = 0, best = -1;
    double bestDistance = 1e30;
    for (int y = 1; y + 1 < size.y; ++y)
        for (int x = 1; x + 1 < size.x; ++x) {
            const int h = hit[size_t(y * size.x + x)];
            bool same = true;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) same = same && hit[size_t((y + dy) * size.x + x + dx)] == h;
            if (!same) continue;
            const bool magenta = image.at(x, y, 0) > 0.99f && image.at(x, y, 1) < 0.01f && image.at(x, y, 2) > 0.99f;
            EXPECT_EQ(magenta, !h) << "pixel " << x << "," << y;
            ++checked;
            covered += h;
            const double d = std::hypot(x - size.x / 2.0, y - size.y / 2.0);
            if (h && d < bestDistance) {
                bestDistance = d;
                best = y * size.x + x;
            }
        }
    EXPECT_GT(checked, size.x * size.y / 2);
    EXPECT_GT(covered, size.x * size.y / 10) << "the framed mesh covers little of the view";
    ASSERT_GE(best, 0);

    const int px = best % size.x, py = best / size.x;
    const test::CommandOutput probe =
        test::runPlab("probe " + preset + " --technique flat --pixel " + std::to_string(px) + "," + std::to_string(py));
    ASSERT_EQ(probe.status, 0) << probe.out;
    const auto j = nlohmann::json::parse(probe.out);
    const WorldRay ray = pixelRay(frame, size, {px, py});
    const auto cast = intersectMesh(mesh, ray.origin, ray.direction);
    ASSERT_TRUE(cast);
    const glm::vec3 toEye = glm::normalize(glm::vec3(glm::dvec3(frame.eye) - cast->position));
    const glm::vec3 E = toTextureSpace(cast->dPdu, cast->dPdv, cast->normal, toEye);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(j["eye"][k].get<double>(), E[k], 1e-4) << "E[" << k << "]";
    for (int k = 0; k < 2; ++k) EXPECT_NEAR(j["to"][k].get<double>(), cast->uv[k], 1e-4) << "To[" << k << "]";
    std::printf("[mesh] %-22s covered %d of %d checked; probe (%d,%d) E (%.5f %.5f %.5f)\n", c.name, covered,
                checked, px, py, E.x, E.y, E.z);
}

INSTANTIATE_TEST_SUITE_P(Files, MeshFileRender, testing::ValuesIn(kFiles),
                         [](const testing::TestParamInfo<FileCase>& i) { return std::string(i.param.name); });

// A broken or missing mesh file: exit 2, one line naming the preset, /mesh/file and the mesh file.
TEST(MeshFileCli, BrokenMeshIsOneLineExit2) {
    const auto dir = test::scratchDir("mesh_file", "broken");
    for (const auto& [file, what] :
         {std::pair{std::string("/usr/share/assimp/models/glTF2/BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb"),
                    std::string("non-finite position")},
          std::pair{(dir / "absent.glb").string(), std::string("cannot read")}}) {
        const std::string preset = (dir / "p.json").string();
        std::ofstream(preset) << nlohmann::json{{"plab_preset", 1}, {"mesh", {{"file", file}}}}.dump();
        const test::CommandOutput r = test::runPlab("render " + preset + " -o " + (dir / "out.png").string());
        EXPECT_EQ(r.status, 2) << r.out;
        EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
        EXPECT_NE(r.out.find(preset), std::string::npos) << r.out;
        EXPECT_NE(r.out.find("/mesh/file"), std::string::npos) << r.out;
        EXPECT_NE(r.out.find(file), std::string::npos) << r.out;
        EXPECT_NE(r.out.find(what), std::string::npos) << r.out;
        EXPECT_FALSE(std::filesystem::exists(dir / "out.png"));
    }
}

}  // namespace
}  // namespace plab
