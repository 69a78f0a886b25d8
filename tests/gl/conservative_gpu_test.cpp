// The conservative techniques (core/technique_table.h) never answer a point past the first hit B,
// on the GPU and on the CPU twin at the GPU's own inputs: every covered pixel of a plane at 45, 20
// and 8 degrees, on each map of tests/conservative_cases.h and on a shipped texture-set preset
// (presets/normal_map_tiles.json: the height in a normal map's alpha) and four real ones fetched
// from Debian (scripts/fetch-textures: ufoai-textures), each conservative technique
// at its default and larger settings. Signed error against B along the ray's direction of travel
// (core/probe.h), > 0 = past B; the bound is kConservativeTolTexels. The CPU-only version, with
// random rays down to 3 degrees, is tests/core/conservative_test.cpp.
#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "conservative_cases.h"
#include "core/exact_hit.h"
#include "core/probe.h"
#include "gl_fixture.h"
#include "io/scene_io.h"

namespace plab::test {
namespace {

namespace fs = std::filesystem;

struct Scene {
    std::string name;
    HeightMap map;
    Image albedo, normalMap;
    Preset preset;
    bool textureSet = false;
};

std::vector<Scene> scenes() {
    std::vector<Scene> out;
    for (const ConservativeMap& m : conservativeMaps()) {
        Scene s;
        s.name = m.name;
        s.map = generateHeightMap(m.spec);
        s.albedo = deriveAlbedo(s.map);
        s.preset =
            makePreset(TechniqueKind::Maxmip, m.spec.name, MeshKind::Plane, 45.0f, 0.06f, 1.0f, {128, 128});
        s.preset.heightMap.generator = m.spec;
        out.push_back(std::move(s));
    }
    LoadedScene set = loadScene(std::string(PLAB_SOURCE_DIR) + "/presets/normal_map_tiles.json");
    Scene s;
    s.name = "normal_map_tiles";
    s.textureSet = true;
    s.map = std::move(set.heightMap);
    s.albedo = std::move(set.albedo);
    s.normalMap = std::move(set.normalMap);
    s.preset = set.preset;
    const Preset shape =
        makePreset(TechniqueKind::Maxmip, "constant", MeshKind::Plane, 45.0f, 0.06f, 1.0f, {128, 128});
    s.preset.mesh = shape.mesh;
    s.preset.camera = shape.camera;
    s.preset.renderSize = shape.renderSize;
    s.preset.technique.heightScale = 0.06f;
    out.push_back(std::move(s));
    // Real texture sets, fetched by CTest's textures.Fetch (scripts/fetch-textures), as they are.
    std::vector<std::string> sets;
    if (fs::is_directory(PLAB_TEXTURE_SETS_DIR))
        for (const auto& e : fs::directory_iterator(PLAB_TEXTURE_SETS_DIR))
            if (e.path().extension() == ".json") sets.push_back(e.path().string());
    std::sort(sets.begin(), sets.end());
    for (const std::string& path : sets) {
        LoadedScene loaded = loadScene(path);
        Scene t;
        t.name = fs::path(path).stem().string();
        t.map = std::move(loaded.heightMap);
        t.albedo = std::move(loaded.albedo);
        t.normalMap = std::move(loaded.normalMap);
        t.preset = loaded.preset;
        t.preset.mesh = shape.mesh;
        t.preset.camera = shape.camera;
        t.preset.renderSize = shape.renderSize;
        t.textureSet = true;
        out.push_back(std::move(t));
    }
    return out;
}

// scripts/fetch-textures writes four sets.
constexpr int kFetchedSets = 4;

TEST(ConservativeGpu, NoPixelPassesTheFirstHitOnGpuOrTwin) {
    Renderer& r = glRenderer();
    int checkedScenes = 0;
    for (Scene& scene : scenes()) {
        const ExactHitSolver exact(scene.map, scene.preset.wrap);
        for (const ConservativeSetting& setting : conservativeSettings(
                 scene.preset.technique.heightScale, scene.preset.technique.referencePlane)) {
            Preset p = scene.preset;
            p.technique = setting.settings;
            const TechniqueResources resources = techniqueResources(p.technique, scene.map, p.wrap);
            for (float elevation : {45.0f, 20.0f, 8.0f}) {
                long long pixels = 0, travelled = 0, image = 0, grazes = 0;
                double worstGpu = -1e300, worstCpu = -1e300;
                int reported = 0;
                // The generated maps at r = 1 are mostly plateau, where the ray hits at To: r = 0.5
                // as well, so that most rays travel.
                for (float plane : {p.technique.referencePlane, 0.5f}) {
                    if (scene.textureSet && plane != p.technique.referencePlane)
                        continue;  // the set keeps its own r
                    p.technique.referencePlane = plane;
                    p.camera.elevationDeg = elevation;
                    r.setScene(p, scene.map, scene.albedo, scene.normalMap);
                    r.setCountCost(true);  // the footprint target: what the footprint limits read
                    r.render();
                    const RenderTargets t = r.readback(true);
                    r.setCountCost(false);
                    ASSERT_FALSE(t.footprint.pixels.empty()) << "the footprint target was not read back";
                    image += t.uvTo.width * t.uvTo.height;
                    for (int y = 0; y < t.uvTo.height; ++y)
                        for (int x = 0; x < t.uvTo.width; ++x) {
                            if (!t.covered(x, y)) continue;
                            const glm::vec2 gpuUv(t.uvTo.at(x, y, 0), t.uvTo.at(x, y, 1));
                            const glm::vec2 To(t.uvTo.at(x, y, 2), t.uvTo.at(x, y, 3));
                            const glm::vec3 E(t.eyeSteps.at(x, y, 0), t.eyeSteps.at(x, y, 1),
                                              t.eyeSteps.at(x, y, 2));
                            const ExactHit b =
                                exact.intersect(glm::dvec2(To), glm::dvec3(E), p.technique.heightScale,
                                                p.technique.referencePlane);
                            if (!b.found()) continue;
                            ++pixels;
                            if (errorTexels(glm::dvec2(To), b.uv, scene.map.width(), scene.map.height()) >=
                                1.0)
                                ++travelled;
                            const TechniqueResult cpu =
                                runTechnique(p.technique, scene.map, p.wrap, To, E, resources,
                                             t.techniqueFootprint(x, y));
                            const double s = p.technique.heightScale, rp = p.technique.referencePlane;
                            // Past B by more than rounding, through relief deeper than a graze
                            // (kGrazeDepth)? A graze counts as at B.
                            auto error = [&](glm::vec2 uv, bool& passes) {
                                double e = signedErrorTexels(glm::dvec2(uv), b.uv, glm::dvec3(E),
                                                             scene.map.width(), scene.map.height());
                                passes = false;
                                if (e <= kConservativeTolTexels) return e;
                                const double zAnswer =
                                    rayHeightAt(glm::dvec2(To), glm::dvec3(E), glm::dvec2(uv));
                                if (deepestBetween(scene.map, p.wrap, glm::dvec2(To), glm::dvec3(E), s, rp,
                                                   b.z, zAnswer) > kGrazeDepth * s) {
                                    passes = true;
                                    return e;
                                }
                                ++grazes;
                                return 0.0;
                            };
                            bool gpuPasses = false, cpuPasses = false;
                            const double eg = error(gpuUv, gpuPasses), ec = error(cpu.uv, cpuPasses);
                            worstGpu = std::max(worstGpu, eg);
                            worstCpu = std::max(worstCpu, ec);
                            if ((gpuPasses || cpuPasses) && reported++ < 3)
                                ADD_FAILURE() << scene.name << " " << setting.name << " at " << elevation
                                              << " deg, pixel " << x << "," << y << ": GPU " << eg
                                              << ", twin " << ec << " texels past B";
                        }
                }
                p.technique.referencePlane = setting.settings.referencePlane;
                std::printf(
                    "[conservative-gpu] %-16s %-16s %4.0f deg  pixels %5lld (travelling %5lld)  max signed "
                    "error GPU %+.2e, twin %+.2e texels (grazes %lld)\n",
                    scene.name.c_str(), setting.name.c_str(), elevation, pixels, travelled, worstGpu,
                    worstCpu, grazes);
                EXPECT_EQ(reported, 0);
                EXPECT_GT(pixels, image / 8) << "the plane barely covers the image";
                EXPECT_GE(travelled, pixels / 20) << "too few rays travel for the check to mean anything";
            }
        }
        ++checkedScenes;
    }
    EXPECT_EQ(checkedScenes, int(conservativeMaps().size()) + 1 + kFetchedSets)
        << "the texture sets of scripts/fetch-textures are missing from " << PLAB_TEXTURE_SETS_DIR
        << " (CTest's textures.Fetch fetches them)";
}

}  // namespace
}  // namespace plab::test
