// The bench's measuring layer (app/measure): the sweep is the one `plab bench` has always run (every
// setting, in order), and the per-pixel accuracy agrees with the heat maps' error field
// (core/heat_map.h), which the editor's accuracy panel computed before it used this layer. tune's
// sweep taken a step at a time (as the editor runs it) chooses what tunePreset chooses.
// Nothing about time is asserted.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "core/generators.h"
#include "core/heat_map.h"
#include "gl_fixture.h"
#include "measure/measure.h"
#include "measure/tune.h"

namespace plab::test {
namespace {

std::vector<std::string> labels(const std::vector<BenchSetting>& sweep) {
    std::vector<std::string> out;
    for (const BenchSetting& s : sweep) out.push_back(s.label());
    return out;
}

TEST(Measure, SweepIsTheBenchsSettingsInOrder) {
    // The footprint limits vary fastest (the last axis), off first; a limit that is off is not named.
    std::vector<std::string> full = {"flat ", "parallax ", "offset_limited "};
    for (int n : {4, 8, 16, 32, 64, 128, 256})
        for (const char* l : {"", ",layers_per_px=4"}) full.push_back("steep max_steps=" + std::to_string(n) + l);
    for (int n : {8, 16, 32, 64, 128, 256})
        for (const char* l : {"", ",layers_per_px=2", ",layers_per_px=4", ",layers_per_px=8"})
            for (const char* f : {"", ",filter_reads=1"})
                full.push_back("pom max_steps=" + std::to_string(n) + ",min_steps=" + std::to_string(std::max(4, n / 4)) + l +
                               f);
    for (int n : {4, 8, 16, 32, 64})
        for (int r : {3, 6})
            for (const char* l : {"", ",layers_per_px=4"})
                full.push_back("relief max_steps=" + std::to_string(n) + ",refine_steps=" + std::to_string(r) + l);
    for (int n : {4, 8, 16, 32, 64})
        for (int r : {2, 4})
            for (const char* l : {"", ",layers_per_px=4"})
                full.push_back("secant max_steps=" + std::to_string(n) + ",refine_steps=" + std::to_string(r) + l);
    for (int n : {8, 16, 32, 64, 128}) full.push_back("cone cone_steps=" + std::to_string(n) + ",refine_steps=6");
    for (int n : {8, 16, 32, 64, 128}) full.push_back("distance distance_steps=" + std::to_string(n) + ",refine_steps=6");
    for (int n : {64, 256, 1024})
        for (const char* l : {"", ",maxmip_lod_px=1", ",maxmip_lod_px=2"})
            full.push_back("maxmip maxmip_steps=" + std::to_string(n) + l);
    EXPECT_EQ(labels(benchSweep(false)), full);
    const std::vector<std::string> quick = {"flat ",
                                            "parallax ",
                                            "offset_limited ",
                                            "steep max_steps=8",
                                            "steep max_steps=32",
                                            "pom max_steps=8,min_steps=4",
                                            "pom max_steps=8,min_steps=4,layers_per_px=4",
                                            "pom max_steps=32,min_steps=8",
                                            "pom max_steps=32,min_steps=8,layers_per_px=4",
                                            "relief max_steps=8,refine_steps=4",
                                            "secant max_steps=8,refine_steps=2",
                                            "cone cone_steps=16,refine_steps=6",
                                            "distance distance_steps=16,refine_steps=6",
                                            "maxmip maxmip_steps=1024",
                                            "maxmip maxmip_steps=1024,maxmip_lod_px=1"};
    EXPECT_EQ(labels(benchSweep(true)), quick);
    // apply() sets exactly the listed values and leaves the rest at the preset's.
    TechniqueSettings base;
    base.heightScale = 0.07f;
    base.coneSteps = 5;
    const std::vector<BenchSetting> sweep = benchSweep(false);
    const auto it = std::find_if(sweep.begin(), sweep.end(),
                                 [](const BenchSetting& s) { return s.label() == "pom max_steps=32,min_steps=8"; });
    ASSERT_NE(it, sweep.end());
    EXPECT_EQ(it->value("max_steps"), 32);
    EXPECT_EQ(it->value("cone_steps"), -1);
    const TechniqueSettings pom = it->apply(base);
    EXPECT_EQ(pom.kind, TechniqueKind::Pom);
    EXPECT_EQ(pom.maxSteps, 32);
    EXPECT_EQ(pom.minSteps, 8);
    EXPECT_EQ(pom.heightScale, 0.07f);
    EXPECT_EQ(pom.coneSteps, 5);
}

TEST(Measure, AccuracyAgreesWithTheErrorField) {
    Preset p = makePreset(TechniqueKind::Pom, "noise", MeshKind::Plane, 35.0f, 0.08f, 1.0f, {80, 64});
    p = benchView(p, 25.0f, {80, 64});
    const HeightMap map = generateHeightMap(p.heightMap.generator);
    Renderer& r = glRenderer();
    r.setScene(p, map, deriveAlbedo(map));
    const ExactHitSolver solver(map, p.wrap);
    ExactHits exact(solver, p.technique.heightScale, p.technique.referencePlane);
    for (TechniqueKind kind : {TechniqueKind::Flat, TechniqueKind::Pom, TechniqueKind::Maxmip}) {
        SCOPED_TRACE(techniqueName(kind));
        p.technique.kind = kind;
        r.setView(p);
        r.render(true);
        const RenderTargets t = r.readback(true);
        const Accuracy a = measureAccuracy(t, exact, {map.width(), map.height()}, stepCap(p.technique), true);
        const ExactField field = exactField(t.uvTo, t.eyeSteps, solver, p.technique.heightScale, p.technique.referencePlane);
        const ErrorField f = errorField(t.uvTo, t.eyeSteps, field, map.width(), map.height());
        std::vector<double> errors, signedErrors;
        for (size_t i = 0; i < f.error.size(); ++i)
            if (std::isfinite(f.error[i])) {
                errors.push_back(f.error[i]);
                signedErrors.push_back(f.signedError[i]);
            }
        const ErrorSummary e = summarizeErrors(errors, signedErrors, f.undefined);
        EXPECT_EQ(a.coveredPixels, 80 * 64);  // the bench view covers the image
        EXPECT_EQ(a.errors.pixels, e.pixels);
        EXPECT_EQ(a.errors.undefinedPixels, e.undefinedPixels);
        // The field keeps errors as float; the measure keeps double.
        for (const auto& [x, y] : {std::pair{a.errors.p50, e.p50}, {a.errors.p99, e.p99}, {a.errors.max, e.max}})
            EXPECT_NEAR(x, y, 1e-6 * (1.0 + y));
        EXPECT_EQ(a.errors.missFraction, e.missFraction);
        EXPECT_EQ(a.samples.size(), 3u);
        if (kind == TechniqueKind::Flat) {
            EXPECT_GT(a.errors.p99, 1.0);
        }
        if (kind == TechniqueKind::Maxmip) {
            EXPECT_LT(a.errors.p99, 1e-2);
        }
    }
}

}  // namespace
}  // namespace plab::test

namespace plab::test {
namespace {

// The editor's cheapest button runs tune's sweep a step at a time, the exact hits on another
// thread (measure/tune.h TuneSweep): its result is tunePreset's, candidate for candidate, with two
// elevations so a second view's exact hits are computed again.
TEST(Measure, TuneSweepInStepsWithExactHitsOnAThreadIsTunePreset) {
    const Preset p = makePreset(TechniqueKind::Pom, "noise", MeshKind::Plane, 35.0f, 0.08f, 1.0f, {56, 40});
    const HeightMap map = generateHeightMap(p.heightMap.generator);
    const Image albedo = deriveAlbedo(map);
    const std::vector<float> elevations = {30.0f, 50.0f};
    Renderer& r = glRenderer();
    const TuneResult blocking = tunePreset(r, p, map, albedo, 0.5, elevations, {56, 40});
    TuneSweep sweep(p, map, albedo, 0.5, elevations, {56, 40});
    int exactViews = 0;
    while (!sweep.finished()) {
        sweep.render(r);
        if (sweep.needsExactHits()) {
            ++exactViews;
            std::thread worker([&] { sweep.exactHits(); });
            worker.join();
            EXPECT_FALSE(sweep.needsExactHits());
        }
        sweep.measure();
    }
    EXPECT_EQ(exactViews, 2) << "B is computed once per view, not once per setting";
    const TuneResult stepped = sweep.result();
    ASSERT_EQ(stepped.candidates.size(), blocking.candidates.size());
    for (size_t i = 0; i < stepped.candidates.size(); ++i) {
        SCOPED_TRACE(stepped.candidates[i].setting.label());
        EXPECT_EQ(stepped.candidates[i].worstP99, blocking.candidates[i].worstP99);
        EXPECT_EQ(stepped.candidates[i].fetches, blocking.candidates[i].fetches);
        EXPECT_EQ(stepped.candidates[i].iterations, blocking.candidates[i].iterations);
        EXPECT_EQ(stepped.candidates[i].meets, blocking.candidates[i].meets);
    }
    EXPECT_EQ(stepped.chosen, blocking.chosen);
    EXPECT_EQ(stepped.mostAccurate, blocking.mostAccurate);
    EXPECT_GE(blocking.chosen, 0) << "the budget is met by some setting, so the choice is tested";
}

// ExactHits::fill stops at a set cancel flag (WorkCancelled) before the raster is done, and what
// it had not done is still to do.
TEST(Measure, ACancelledExactHitsFillStopsAndIsStillNeeded) {
    Preset p = makePreset(TechniqueKind::Pom, "noise", MeshKind::Plane, 35.0f, 0.08f, 1.0f, {48, 32});
    p = benchView(p, 25.0f, {48, 32});
    const HeightMap map = generateHeightMap(p.heightMap.generator);
    Renderer& r = glRenderer();
    r.setScene(p, map, deriveAlbedo(map));
    r.render(true);
    const RenderTargets t = r.readback(true);
    const ExactHitSolver solver(map, p.wrap);
    ExactHits exact(solver, p.technique.heightScale, p.technique.referencePlane);
    std::atomic<bool> cancel{true};
    std::atomic<float> progress{0.0f};
    EXPECT_THROW(exact.fill(t, WorkControl{&cancel, &progress}), WorkCancelled);
    EXPECT_LT(progress.load(), 1.0f);
    EXPECT_TRUE(exact.needsFill(t));
    cancel = false;
    exact.fill(t, WorkControl{&cancel, &progress});
    EXPECT_EQ(progress.load(), 1.0f);
    EXPECT_FALSE(exact.needsFill(t));
}

}  // namespace
}  // namespace plab::test
