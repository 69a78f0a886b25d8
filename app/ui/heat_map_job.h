// The error heat map's exact hits (core/heat_map.h ErrorHeatMapBands, ~2.5 us a sample) computed
// on a worker thread, a band of rows at a time, so the editor's UI thread only reads the frame's
// targets back a band a frame (supplyRows) and uploads the rows that are done: the heat map fills
// in from the top while the window stays live. The worker waits for the rows it needs. A new
// frame's request cancels the one in flight (the solver polls the flag at every sample, the wait
// every millisecond) and joins it. Pure std + core; reading back and uploading belong to the editor.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>

#include "core/exact_hit.h"
#include "core/heat_map.h"
#include "core/heightmap.h"
#include "core/image.h"
#include "ui/worker.h"

namespace plab::ui {

// A height map and its exact-hit solver, owned together so a worker can hold both while the
// document moves on to another map (the solver keeps a pointer to its map).
struct SolverScene {
    SolverScene(HeightMap heightMap, Wrap wrap) : map(std::move(heightMap)), solver(map, wrap) {}
    SolverScene(const SolverScene&) = delete;
    SolverScene& operator=(const SolverScene&) = delete;
    const HeightMap map;
    const ExactHitSolver solver;
};

struct HeatMapRequest {
    std::shared_ptr<const SolverScene> scene;
    int width = 0, height = 0;  // of the frame's float targets (gl RenderTargets), supplied later
    double heightScale = 0.0, referencePlane = 1.0;
    int stride = 1;
    HeatMapOptions options;  // kind is Error
    uint64_t frame = 0;      // the caller's name for the frame (its render generation)
};

class HeatMapJob {
public:
    // `onRows` (may be empty) runs on the worker after each band (the editor wakes its loop).
    explicit HeatMapJob(std::function<void()> onRows = {}, int gridRowsPerBand = 4);
    ~HeatMapJob() = default;  // the worker is cancelled and joined

    // Cancels and joins the one in flight, then starts this one: its worker waits for rows.
    void start(HeatMapRequest request);
    // The targets' next rows, in order from the top: images of the targets' width holding rows
    // [rowsSupplied(), rowsSupplied() + uvToRows.height).
    void supplyRows(const Image& uvToRows, const Image& eyeStepsRows);
    int rowsSupplied() const { return mRowsSupplied.load(std::memory_order_relaxed); }
    int height() const { return mHeight; }
    // The worker allocates the job's buffers first (~50 MB at 1280x720, whose page faults cost
    // ~0.2 s in this VM): rows are wanted once it has.
    bool wantsRows() const { return running() && ready() && rowsSupplied() < mHeight; }
    void cancel();  // cancels and joins; nothing is in flight after it
    bool active() const { return bool(mWorker); }  // started and not yet taken as finished
    bool running() const { return mWorker && !mWorker->done(); }
    uint64_t frame() const { return mFrame; }
    float progress() const { return mWorker ? mWorker->progress() : 1.0f; }

    // The pixel rows that became final since the last call: [begin, end) of bands()->image().rgba,
    // no longer written by the worker. `finished` once every row is (then the image's counts and
    // legend are final too); `error` when the work failed (the worker's message).
    struct Rows {
        int begin = 0, end = 0;
        bool finished = false;
        std::string error;
    };
    Rows takeRows();
    // The job's bands (its image, errors, exact field); only the rows takeRows() handed out (all of
    // them once finished) may be read while it runs.
    const ErrorHeatMapBands* bands() const { return ready() ? mBands.get() : nullptr; }

private:
    std::function<void()> mOnRows;
    int mGridRowsPerBand;
    std::shared_ptr<const SolverScene> mScene;
    std::unique_ptr<ErrorHeatMapBands> mBands;
    std::atomic<int> mRowsFinal{0};     // published by the worker after each band
    std::atomic<int> mRowsSupplied{0};  // published by supplyRows
    std::atomic<bool> mReady{false};    // mBands made by the worker (release), readable after (acquire)
    bool ready() const { return mReady.load(std::memory_order_acquire); }
    int mHeight = 0;
    int mRowsTaken = 0;
    uint64_t mFrame = 0;
    std::unique_ptr<Worker> mWorker;  // last: destroyed (cancelled, joined) first
};

}  // namespace plab::ui
