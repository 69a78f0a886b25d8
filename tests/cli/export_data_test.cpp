// `plab export ... --data DIR` (io/export_data.h): the files a variant reads, read back and checked
// against the core's own maps and structures, the manifest's entries, and the folder rules (a
// folder of anything else is refused in one line and left as it is; an earlier export's is reused).
#include <filesystem>
#include <cstring>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/distance_volume.h"
#include "core/generators.h"
#include "core/max_pyramid.h"
#include "core/mesh.h"
#include "core/technique.h"
#include "io/image_io.h"
#include "io/scene_io.h"
#include "run_command.h"
#include "test_paths.h"

namespace plab::test {
namespace {
namespace fs = std::filesystem;

nlohmann::json manifestOf(const fs::path& dir) { return nlohmann::json::parse(readFile(dir / "manifest.json")); }

const nlohmann::json* entry(const nlohmann::json& manifest, const std::string& name) {
    for (const auto& t : manifest["textures"])
        if (t["name"] == name) return &t;
    return nullptr;
}

std::string exportArgs(const std::string& preset, const fs::path& out, const std::string& format, const fs::path& data,
                       const std::string& extra = {}) {
    std::string a = "export ";
    a += presetPath(preset);
    a += " -o " + out.string() + " --format " + format + " --data " + data.string() + extra;
    return a;
}

// The lit bricks (height gradient), whole shader: height, albedo and gradient as EXR equal to the
// core's, the mesh's bytes as makeMesh's, the camera's size; nothing of another technique.
TEST(CliExportData, ShaderDataIsTheCoresMapsMeshAndCamera) {
    const fs::path dir = scratchDir("export-data", "pom");
    const auto r = runPlab(exportArgs("default.json", dir / "pom.frag", "glsl", dir / "data"));
    ASSERT_EQ(r.status, 0) << r.out;
    EXPECT_NE(r.out.find("its data in"), std::string::npos) << r.out;
    const nlohmann::json m = manifestOf(dir / "data");
    EXPECT_EQ(m["plab_export_data"], 1);
    EXPECT_EQ(m["technique"], "pom");
    EXPECT_EQ(m["for"], "shader");
    const LoadedScene scene = loadScene(presetPath("default.json"));

    const nlohmann::json* h = entry(m, "uHeightMap");
    ASSERT_TRUE(h);
    EXPECT_EQ((*h)["binding"], 0);
    EXPECT_EQ((*h)["format"], "R32F");
    EXPECT_EQ((*h)["wrap"][0], "repeat");
    const Image height = readImage((dir / "data" / (*h)["file"].get<std::string>()).string());
    ASSERT_EQ(height.channels, 1);
    ASSERT_EQ(height.width, scene.heightMap.width());
    for (int y = 0; y < height.height; y += 17)
        for (int x = 0; x < height.width; x += 13)  // scanline 0 is v = 0: row y of the map
            ASSERT_EQ(height.at(x, y, 0), scene.heightMap.texel(x, y, Wrap::Clamp)) << x << "," << y;

    const nlohmann::json* g = entry(m, "uHeightGradient");
    ASSERT_TRUE(g);
    EXPECT_EQ((*g)["binding"], 2);
    EXPECT_EQ((*g)["format"], "RG32F");
    const Image gradient = readImage((dir / "data" / "height_gradient.exr").string());
    const Image expected = heightGradient(scene.heightMap, scene.preset.wrap);
    ASSERT_EQ(gradient.channels, 3);  // R, G and a zero B
    for (int y = 0; y < gradient.height; y += 11)
        for (int x = 0; x < gradient.width; x += 7) {
            ASSERT_EQ(gradient.at(x, y, 0), expected.at(x, y, 0));
            ASSERT_EQ(gradient.at(x, y, 1), expected.at(x, y, 1));
            ASSERT_EQ(gradient.at(x, y, 2), 0.0f);
        }
    ASSERT_TRUE(entry(m, "uAlbedo"));
    EXPECT_EQ(readImage((dir / "data" / "albedo.exr").string()).pixels, scene.albedo.pixels);
    for (const char* none : {"uMaxPyramid", "uConeMap", "uDistanceMap", "uNormalMap"}) EXPECT_FALSE(entry(m, none)) << none;

    const Mesh mesh = makeMesh(scene.preset.mesh);
    EXPECT_EQ(m["mesh"]["vertex_count"], mesh.vertices.size());
    EXPECT_EQ(fs::file_size(dir / "data" / "mesh_vertices.bin"), mesh.vertices.size() * 56);
    EXPECT_EQ(fs::file_size(dir / "data" / "mesh_indices.bin"), mesh.indices.size() * 4);
    std::ifstream v(dir / "data" / "mesh_vertices.bin", std::ios::binary);
    float first[14];
    v.read(reinterpret_cast<char*>(first), sizeof first);
    EXPECT_EQ(first[0], mesh.vertices[0].position.x);
    EXPECT_EQ(first[8], mesh.vertices[0].tangent.x);   // dP/du
    EXPECT_EQ(first[13], mesh.vertices[0].bitangent.z);  // dP/dv
    EXPECT_EQ(m["camera"]["render_size"][0], scene.preset.renderSize.x);
    EXPECT_EQ(m["camera"]["view_projection"].size(), 16u);
}

// maxmip: the buffer (raw RG32F, the core's flat array) for glsl, the 2D texture for glsl-es.
TEST(CliExportData, PyramidIsTheFlatArrayAsBufferOr2DTexture) {
    const fs::path dir = scratchDir("export-data", "maxmip");
    const LoadedScene scene = loadScene(presetPath("maxmip_pillars.json"));
    const std::vector<float> flat = flatMaxMinTexels(*techniqueResources(scene.preset.technique, scene.heightMap,
                                                                         scene.preset.wrap).pyramid);
    ASSERT_EQ(runPlab(exportArgs("maxmip_pillars.json", dir / "m.frag", "glsl", dir / "buffer")).status, 0);
    const nlohmann::json bufferManifest = manifestOf(dir / "buffer");
    const nlohmann::json* b = entry(bufferManifest, "uMaxPyramid");
    ASSERT_TRUE(b);
    EXPECT_EQ((*b)["target"], "buffer");
    EXPECT_EQ((*b)["texels"], flat.size() / 2);
    std::string bytes = readFile(dir / "buffer" / "max_pyramid.bin");
    ASSERT_EQ(bytes.size(), flat.size() * 4);
    EXPECT_EQ(std::memcmp(bytes.data(), flat.data(), bytes.size()), 0);

    ASSERT_EQ(runPlab(exportArgs("maxmip_pillars.json", dir / "m.es", "glsl-es", dir / "es")).status, 0);
    const nlohmann::json esManifest = manifestOf(dir / "es");
    const nlohmann::json* t = entry(esManifest, "uMaxPyramid");
    ASSERT_TRUE(t);
    EXPECT_EQ((*t)["target"], "2d");
    const Image img = readImage((dir / "es" / "max_pyramid.exr").string());
    EXPECT_EQ(img.width, std::min<int>(int(flat.size() / 2), kPyramidRowTexels));
    for (size_t i = 0; i < flat.size() / 2; i += 97) {
        const int x = int(i % size_t(kPyramidRowTexels)), y = int(i / size_t(kPyramidRowTexels));
        ASSERT_EQ(img.at(x, y, 0), flat[2 * i]) << i;
        ASSERT_EQ(img.at(x, y, 1), flat[2 * i + 1]) << i;
    }
}

// distance: the volume raw, x fastest, as the core's; --function writes the technique's alone.
TEST(CliExportData, DistanceVolumeRawAndFunctionDataAlone) {
    const fs::path dir = scratchDir("export-data", "distance");
    ASSERT_EQ(runPlab(exportArgs("distance_bumps.json", dir / "d.hlsl", "hlsl", dir / "data", " --function")).status, 0);
    const nlohmann::json m = manifestOf(dir / "data");
    EXPECT_EQ(m["for"], "function");
    EXPECT_FALSE(m.contains("mesh"));
    EXPECT_FALSE(entry(m, "uAlbedo"));
    const nlohmann::json* d = entry(m, "uDistanceMap");
    ASSERT_TRUE(d);
    const LoadedScene scene = loadScene(presetPath("distance_bumps.json"));
    const DistanceVolume& vol =
        *techniqueResources(scene.preset.technique, scene.heightMap, scene.preset.wrap).distanceVolume;
    EXPECT_EQ((*d)["width"], vol.size().x);
    EXPECT_EQ((*d)["depth"], vol.size().z);
    EXPECT_EQ((*d)["wrap"][2], "clamp_to_edge");
    const std::string bytes = readFile(dir / "data" / "distance_volume.bin");
    ASSERT_EQ(bytes.size(), vol.distances().size() * 4);
    EXPECT_EQ(std::memcmp(bytes.data(), vol.distances().data(), bytes.size()), 0);
}

// A folder holding anything but an earlier export is refused in one line, untouched, and no shader
// is written; so is one that cannot be made; an earlier export's folder is written again.
TEST(CliExportData, AForeignFolderIsRefusedAndAnEarlierExportReused) {
    const fs::path dir = scratchDir("export-data", "folders");
    fs::create_directories(dir / "mine");
    std::ofstream(dir / "mine" / "height.exr") << "my own file";
    const auto r = runPlab(exportArgs("default.json", dir / "s.frag", "glsl", dir / "mine"));
    EXPECT_EQ(r.status, 2) << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
    EXPECT_NE(r.out.find("--data " + (dir / "mine").string()), std::string::npos) << r.out;
    EXPECT_EQ(readFile(dir / "mine" / "height.exr"), "my own file");
    EXPECT_FALSE(fs::exists(dir / "s.frag"));

    // A folder that cannot be made (its parent is a file): one line, exit 3, no shader.
    const auto unmade = runPlab(exportArgs("default.json", dir / "s.frag", "glsl", dir / "mine" / "height.exr" / "sub"));
    EXPECT_EQ(unmade.status, 3) << unmade.out;
    EXPECT_EQ(std::count(unmade.out.begin(), unmade.out.end(), '\n'), 1) << unmade.out;
    EXPECT_NE(unmade.out.find("cannot create the folder"), std::string::npos) << unmade.out;
    EXPECT_FALSE(fs::exists(dir / "s.frag"));

    ASSERT_EQ(runPlab(exportArgs("default.json", dir / "s.frag", "glsl", dir / "again")).status, 0);
    const auto second = runPlab(exportArgs("cone_bricks.json", dir / "c.frag", "glsl", dir / "again"));
    EXPECT_EQ(second.status, 0) << second.out;
    EXPECT_EQ(manifestOf(dir / "again")["technique"], "cone");
}

}  // namespace
}  // namespace plab::test
