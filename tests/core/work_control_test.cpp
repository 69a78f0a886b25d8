// The core builders' cancel and progress hooks (core/work_control.h): a set cancel flag ends a
// cone map, distance volume or max pyramid build early with WorkCancelled, having begun no row or
// layer, and its cache keeps nothing (the next call builds, reporting progress to the end); an
// uncancelled build reports 1 when done and equals one built without a control.
#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/cone_map.h"
#include "core/distance_volume.h"
#include "core/generators.h"
#include "core/max_pyramid.h"
#include "core/technique.h"
#include "core/work_control.h"

namespace plab {
namespace {

HeightMap testMap(int size, double seed) {
    GeneratorSpec spec;
    spec.name = "noise";
    spec.width = spec.height = size;
    spec.params["seed"] = seed;
    return generateHeightMap(spec);
}

struct BuilderCase {
    const char* name;
    // Builds through the cache with `control`; returns the structure's values.
    std::function<std::vector<float>(const HeightMap&, const WorkControl&)> build;
    std::function<std::vector<float>(const HeightMap&)> direct;  // the same without a control, uncached
};

std::vector<float> pyramidValues(const MaxPyramid& p) {
    std::vector<float> out;
    for (int k = 0; k < p.levelCount(); ++k)
        out.insert(out.end(), p.level(k).maxHeight.begin(), p.level(k).maxHeight.end());
    return out;
}
std::vector<float> volumeValues(const DistanceVolume& v) { return {v.distances().begin(), v.distances().end()}; }

const BuilderCase kBuilders[] = {
    {"cone_map",
     [](const HeightMap& m, const WorkControl& c) { return cachedConeMap(m, Wrap::Repeat, c)->ratios(); },
     [](const HeightMap& m) { return ConeMap(m, Wrap::Repeat, MaxPyramid(m, Wrap::Repeat)).ratios(); }},
    {"distance_volume",
     [](const HeightMap& m, const WorkControl& c) {
         return volumeValues(*cachedDistanceVolume(m, Wrap::Clamp, 8, 0.07f, c));
     },
     [](const HeightMap& m) { return volumeValues(DistanceVolume(m, Wrap::Clamp, 8, 0.07f)); }},
    {"max_pyramid",
     [](const HeightMap& m, const WorkControl& c) { return pyramidValues(*cachedMaxPyramid(m, Wrap::Repeat, c)); },
     [](const HeightMap& m) { return pyramidValues(MaxPyramid(m, Wrap::Repeat)); }},
};

class BuilderControl : public ::testing::TestWithParam<BuilderCase> {};

TEST_P(BuilderControl, ACancelledBuildEndsEarlyCachesNothingAndAFullOneReportsTheEnd) {
    const BuilderCase& c = GetParam();
    // A map no other test builds for (the caches are per process): seeded by the case's name.
    const HeightMap map = testMap(48, double(std::hash<std::string>{}(c.name) % 1000) + 17.0);
    std::atomic<bool> cancel{true};
    std::atomic<float> progress{0.0f};
    EXPECT_THROW(c.build(map, WorkControl{&cancel, &progress}), WorkCancelled);
    EXPECT_EQ(progress.load(), 0.0f) << "no row or layer was begun";
    // Not cached: the next call builds, and reports its progress up to the end.
    cancel = false;
    progress = 0.0f;
    const std::vector<float> built = c.build(map, WorkControl{&cancel, &progress});
    EXPECT_EQ(progress.load(), 1.0f);
    EXPECT_EQ(built, c.direct(map)) << "the control changes nothing in what is built";
    // Now cached: a third call with the flag set returns the kept structure without building.
    cancel = true;
    progress = 0.0f;
    EXPECT_EQ(c.build(map, WorkControl{&cancel, &progress}), built);
    EXPECT_EQ(progress.load(), 0.0f);
}

INSTANTIATE_TEST_SUITE_P(Builders, BuilderControl, ::testing::ValuesIn(kBuilders),
                         [](const auto& param) { return std::string(param.param.name); });

// techniqueResources passes the control to every builder it calls.
TEST(BuilderControl, TechniqueResourcesStopsAtTheCancelFlag) {
    const HeightMap map = testMap(40, 911.0);
    std::atomic<bool> cancel{true};
    for (TechniqueKind kind : {TechniqueKind::Cone, TechniqueKind::Distance, TechniqueKind::Maxmip}) {
        SCOPED_TRACE(techniqueName(kind));
        TechniqueSettings s;
        s.kind = kind;
        s.heightScale = 0.05f;
        EXPECT_THROW(techniqueResources(s, map, Wrap::Repeat, WorkControl{&cancel, nullptr}), WorkCancelled);
    }
    TechniqueSettings pom;
    pom.kind = TechniqueKind::Pom;  // needs nothing: nothing to stop
    EXPECT_NO_THROW(techniqueResources(pom, map, Wrap::Repeat, WorkControl{&cancel, nullptr}));
}

}  // namespace
}  // namespace plab
