// The editor's work off the UI thread, without a window: a ui::Worker's cancel flag reaches its
// task; a dropped structure build is cancelled (the builder's flag is set, so it ends early); the
// heat map job's rows, once all handed out, are the synchronous error heat map, and a new request
// cancels the one in flight. Work functions here wait on flags the test sets, so no outcome depends
// on timing; waits are bounded only so a broken job fails instead of hanging.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "core/generators.h"
#include "core/heat_map.h"
#include "ui/heat_map_job.h"
#include "ui/structure_job.h"
#include "ui/worker.h"

namespace {
using namespace std::chrono_literals;

template <class Done>
bool waitFor(Done done) {
    for (int k = 0; k < 20000; ++k) {
        if (done()) return true;
        std::this_thread::sleep_for(1ms);
    }
    return false;
}

TEST(Worker, CancelReachesTheTaskWhichEndsAsCancelled) {
    std::atomic<bool> started{false};
    plab::ui::Worker w([&](const plab::WorkControl& control) {
        started = true;
        control.report(0.25);
        for (int k = 0; k < 200000 && !control.cancelled(); ++k) std::this_thread::sleep_for(100us);
        control.throwIfCancelled();
        throw std::runtime_error("never cancelled");
    });
    ASSERT_TRUE(waitFor([&] { return started.load(); }));
    EXPECT_FALSE(w.done());
    w.cancel();
    ASSERT_TRUE(waitFor([&] { return w.done(); }));
    EXPECT_TRUE(w.cancelled());
    EXPECT_FALSE(w.failed()) << w.error();
    EXPECT_FLOAT_EQ(w.progress(), 0.25f);
}

TEST(Worker, AFailureIsReportedWithItsMessage) {
    plab::ui::Worker w([](const plab::WorkControl&) { throw std::runtime_error("no memory"); });
    ASSERT_TRUE(waitFor([&] { return w.done(); }));
    EXPECT_TRUE(w.failed());
    EXPECT_FALSE(w.cancelled());
    EXPECT_EQ(w.error(), "no memory");
}

plab::ui::StructureKey key(uint64_t hash) {
    plab::ui::StructureKey k;
    k.mapHash = hash;
    k.width = k.height = 4;
    k.needs = 2;  // any non-zero structure bit
    return k;
}

// A new request sets the dropped worker's cancel flag: a work that polls it (as the core builders
// do) ends without being released, counted as cancelled, not failed.
TEST(StructureJob, ADroppedBuildIsCancelledAndEndsEarly) {
    std::atomic<bool> release{false};
    std::atomic<int> finished{0};
    plab::ui::StructureJob j({}, [&](const plab::TechniqueSettings&, const plab::HeightMap&, plab::Wrap,
                                     const plab::WorkControl& control) {
        control.report(0.5);
        while (!release) {
            control.throwIfCancelled();
            std::this_thread::yield();
        }
        ++finished;
    });
    const plab::HeightMap map(4, 4, std::vector<float>(16, 0.5f));
    EXPECT_FALSE(j.ready(key(1), {}, map, plab::Wrap::Repeat));
    ASSERT_TRUE(waitFor([&] { return j.progress() == 0.5f; }));
    EXPECT_FALSE(j.ready(key(2), {}, map, plab::Wrap::Repeat));  // drops key 1's build
    ASSERT_TRUE(waitFor([&] {
        j.poll();
        return j.droppedWorkers() == 0;
    }));
    EXPECT_EQ(j.cancelledWorkers(), 1u);
    EXPECT_EQ(finished, 0) << "the dropped build was not run to its end";
    EXPECT_TRUE(j.error().empty());
    release = true;
    plab::ui::StructureJob::Poll p = plab::ui::StructureJob::Poll::Running;
    ASSERT_TRUE(waitFor([&] { return (p = j.poll()) != plab::ui::StructureJob::Poll::Running; }));
    EXPECT_EQ(p, plab::ui::StructureJob::Poll::Finished);
    EXPECT_EQ(finished, 1);
    EXPECT_TRUE(j.ready(key(2), {}, map, plab::Wrap::Repeat));
}

// Targets of a tilted plane over a noise map: B varies from pixel to pixel.
struct Frame {
    static constexpr int kW = 45, kH = 31;
    plab::Image uvTo{kW, kH, 4}, eyeSteps{kW, kH, 4};
    explicit Frame(float tilt) {
        for (int y = 0; y < kH; ++y)
            for (int x = 0; x < kW; ++x) {
                const glm::vec3 E = glm::normalize(glm::vec3(tilt + 0.01f * x, 0.3f, 0.4f + 0.01f * y));
                const glm::vec2 To(0.03f * x, 0.04f * y);
                const glm::vec2 uv = To - 0.03f * glm::vec2(E.x, E.y);
                const float v[8] = {uv.x, uv.y, To.x, To.y, E.x, E.y, E.z, 8.0f};
                for (int c = 0; c < 4; ++c) {
                    uvTo.at(x, y, c) = v[c];
                    eyeSteps.at(x, y, c) = v[4 + c];
                }
            }
    }
};

std::shared_ptr<const plab::ui::SolverScene> noiseScene() {
    plab::GeneratorSpec spec;
    spec.name = "noise";
    spec.width = spec.height = 32;
    return std::make_shared<const plab::ui::SolverScene>(plab::generateHeightMap(spec), plab::Wrap::Repeat);
}

plab::ui::HeatMapRequest request(const std::shared_ptr<const plab::ui::SolverScene>& scene, const Frame& f,
                                 uint64_t frame) {
    plab::ui::HeatMapRequest r;
    r.scene = scene;
    r.width = f.uvTo.width;
    r.height = f.uvTo.height;
    r.heightScale = 0.08;
    r.referencePlane = 1.0;
    r.stride = 2;
    r.options = {plab::HeatMapKind::Error, 4.0, 0.85f};
    r.frame = frame;
    return r;
}

plab::HeatMapImage synchronous(const plab::ui::SolverScene& scene, const Frame& f) {
    const plab::ExactField exact = plab::exactField(f.uvTo, f.eyeSteps, scene.solver, 0.08, 1.0, 2);
    const plab::ErrorField errors = plab::errorField(f.uvTo, f.eyeSteps, exact, 32, 32);
    return plab::buildHeatMap(f.eyeSteps, &errors, {plab::HeatMapKind::Error, 4.0, 0.85f});
}

// Rows `[begin, begin + n)` of a frame's targets, as the editor reads them back a band at a time.
std::pair<plab::Image, plab::Image> band(const Frame& f, int begin, int n) {
    std::pair<plab::Image, plab::Image> out{plab::Image(Frame::kW, n, 4), plab::Image(Frame::kW, n, 4)};
    const size_t floats = size_t(Frame::kW) * 4;
    std::copy_n(f.uvTo.pixels.begin() + ptrdiff_t(begin * floats), n * floats, out.first.pixels.begin());
    std::copy_n(f.eyeSteps.pixels.begin() + ptrdiff_t(begin * floats), n * floats, out.second.pixels.begin());
    return out;
}

// The targets supplied a band at a time, the rows taken until the job finishes: they cover the
// image once, in order, never beyond the rows supplied, and the image then is the synchronous heat
// map. A second request made while the first waits for rows replaces it.
TEST(HeatMapJob, RowsArriveInOrderAndTheFinishedImageIsTheSynchronousOne) {
    const auto scene = noiseScene();
    const Frame first(0.2f), second(0.6f);
    plab::ui::HeatMapJob job({}, 1);
    job.start(request(scene, first, 1));
    ASSERT_TRUE(waitFor([&] { return job.wantsRows(); }));  // its worker has made its buffers
    const auto firstBand = band(first, 0, 5);
    job.supplyRows(firstBand.first, firstBand.second);
    EXPECT_EQ(job.rowsSupplied(), 5);
    EXPECT_TRUE(job.wantsRows());
    job.start(request(scene, second, 2));  // the frame changed: the first is cancelled and joined
    EXPECT_EQ(job.frame(), 2u);
    EXPECT_EQ(job.rowsSupplied(), 0);
    int covered = 0;
    plab::ui::HeatMapJob::Rows rows;
    ASSERT_TRUE(waitFor([&] {
        if (job.wantsRows()) {  // 7 rows at a time, as the editor reads them back
            const int begin = job.rowsSupplied();
            const auto b = band(second, begin, std::min(7, Frame::kH - begin));
            job.supplyRows(b.first, b.second);
        }
        rows = job.takeRows();
        EXPECT_LE(rows.end, job.active() ? job.rowsSupplied() : Frame::kH);
        EXPECT_EQ(rows.begin, covered);
        covered = rows.end;
        return rows.finished || !rows.error.empty();
    }));
    EXPECT_TRUE(rows.error.empty()) << rows.error;
    EXPECT_EQ(covered, Frame::kH);
    EXPECT_FALSE(job.active());
    ASSERT_NE(job.bands(), nullptr);
    const plab::HeatMapImage want = synchronous(*scene, second);
    EXPECT_EQ(job.bands()->image().rgba.pixels, want.rgba.pixels);
    EXPECT_EQ(job.bands()->image().pixels, want.pixels);
    EXPECT_NE(want.rgba.pixels, synchronous(*scene, first).rgba.pixels) << "the two frames differ";
    job.cancel();
    EXPECT_EQ(job.bands(), nullptr);
}

}  // namespace
