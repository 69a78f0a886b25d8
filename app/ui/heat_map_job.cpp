// ui::HeatMapJob (ui/heat_map_job.h): ErrorHeatMapBands stepped on a ui::Worker.
#include "ui/heat_map_job.h"

#include <algorithm>
#include <chrono>
#include <thread>
#include <utility>

namespace plab::ui {

HeatMapJob::HeatMapJob(std::function<void()> onRows, int gridRowsPerBand)
    : mOnRows(std::move(onRows)), mGridRowsPerBand(std::max(gridRowsPerBand, 1)) {}

void HeatMapJob::cancel() {
    mWorker.reset();  // sets the flag and joins: the solver polls it at every sample
    mBands.reset();
    mScene.reset();
    mRowsFinal.store(0, std::memory_order_relaxed);
    mRowsSupplied.store(0, std::memory_order_relaxed);
    mReady.store(false, std::memory_order_relaxed);
    mRowsTaken = 0;
    mHeight = 0;
}

void HeatMapJob::start(HeatMapRequest r) {
    cancel();
    mScene = std::move(r.scene);
    mFrame = r.frame;
    if (r.options.kind == HeatMapKind::Steps) r.options.kind = HeatMapKind::Error;  // texels or px
    const int mapWidth = mScene->map.width(), mapHeight = mScene->map.height();
    mHeight = std::max(r.height, 0);
    const ExactHitSolver* solver = &mScene->solver;
    mWorker = std::make_unique<Worker>([this, r, mapWidth, mapHeight, solver](const WorkControl& control) {
        const int width = std::max(r.width, 0);
        mBands = std::make_unique<ErrorHeatMapBands>(Image(width, mHeight, 4), Image(width, mHeight, 4), r.heightScale,
                                                     r.referencePlane, r.stride, mapWidth, mapHeight, r.options);
        ErrorHeatMapBands* bands = mBands.get();
        mReady.store(true, std::memory_order_release);  // the UI thread reads mBands only after this
        while (!bands->done()) {
            // The rows this band reads, supplied by the UI thread (acquire: their texels are visible).
            const int needed = bands->rowsNeeded(mGridRowsPerBand);
            while (mRowsSupplied.load(std::memory_order_acquire) < needed) {
                control.throwIfCancelled();
                std::this_thread::sleep_for(std::chrono::milliseconds(1));
            }
            const int rows = bands->step(*solver, mGridRowsPerBand, control);
            mRowsFinal.store(rows, std::memory_order_release);  // those rows are not written again
            if (mOnRows) mOnRows();
        }
    });
}

void HeatMapJob::supplyRows(const Image& uvToRows, const Image& eyeStepsRows) {
    if (!ready()) return;
    const int begin = mRowsSupplied.load(std::memory_order_relaxed);
    const int rows = std::min(uvToRows.height, mHeight - begin);
    if (rows <= 0) return;
    mBands->setRows(begin, uvToRows, eyeStepsRows);  // rows the worker has not read: it waits for them
    mRowsSupplied.store(begin + rows, std::memory_order_release);
}

HeatMapJob::Rows HeatMapJob::takeRows() {
    Rows r;
    if (!mWorker) return r;
    const bool done = mWorker->done();  // acquire: everything the worker wrote is visible
    r.begin = mRowsTaken;
    r.end = std::max(mRowsTaken, mRowsFinal.load(std::memory_order_acquire));
    mRowsTaken = r.end;
    if (done) {
        if (mWorker->failed()) r.error = mWorker->error();
        r.finished = r.error.empty() && ready() && mBands->done();
        mWorker.reset();  // joined; bands() stays readable until the next start or cancel
    }
    return r;
}

}  // namespace plab::ui
