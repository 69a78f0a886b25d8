// One piece of CPU work on its own thread, with the two hooks of core/work_control.h: a cancel
// flag the work polls and a progress fraction it publishes. The editor's heat map and its
// sweeps' exact hits run on these, so the UI thread never waits for them. Pure std + core; GL-free.
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <thread>

#include "core/work_control.h"

namespace plab::ui {

class Worker {
public:
    using Task = std::function<void(const WorkControl&)>;
    // Starts `task` on a new thread; `onEnd` (may be empty) runs on that thread when it ends (the
    // editor wakes its event loop).
    explicit Worker(Task task, std::function<void()> onEnd = {});
    // Cancels and joins: the work polls the flag, so this waits for one poll interval at most.
    ~Worker();
    Worker(const Worker&) = delete;
    Worker& operator=(const Worker&) = delete;

    void cancel() { mCancel.store(true, std::memory_order_relaxed); }
    bool done() const { return mDone.load(std::memory_order_acquire); }
    float progress() const { return mProgress.load(std::memory_order_relaxed); }
    // Once done(): the task ended by WorkCancelled; or it threw something else (error()).
    bool cancelled() const { return done() && mCancelled; }
    bool failed() const { return done() && !mError.empty(); }
    const std::string& error() const { return mError; }

    // Runs first on every worker thread of the ui layer (these and StructureJob's), if set: the
    // editor lowers their priority there (platform/thread_priority.h). Set it before any starts.
    static void setThreadStart(std::function<void()> hook);
    static void runThreadStart();

private:
    std::atomic<bool> mCancel{false};
    std::atomic<float> mProgress{0.0f};
    std::atomic<bool> mDone{false};
    bool mCancelled = false;  // written by the worker before mDone
    std::string mError;       // likewise
    std::thread mThread;
};

}  // namespace plab::ui
