// ui::Worker (ui/worker.h): a thread, a cancel flag, a progress fraction, the error it threw.
#include "ui/worker.h"

#include <exception>
#include <utility>

namespace plab::ui {

namespace {
std::function<void()>& threadStartHook() {
    static std::function<void()> hook;
    return hook;
}
}  // namespace

void Worker::setThreadStart(std::function<void()> hook) { threadStartHook() = std::move(hook); }

void Worker::runThreadStart() {
    if (threadStartHook()) threadStartHook()();
}

Worker::Worker(Task task, std::function<void()> onEnd) {
    mThread = std::thread([this, task = std::move(task), onEnd = std::move(onEnd)] {
        runThreadStart();
        try {
            task(WorkControl{&mCancel, &mProgress});
        } catch (const WorkCancelled&) {
            mCancelled = true;
        } catch (const std::exception& e) {
            mError = e.what();
            if (mError.empty()) mError = "unknown error";
        } catch (...) {
            mError = "unknown error";
        }
        mDone.store(true, std::memory_order_release);
        if (onEnd) onEnd();
    });
}

Worker::~Worker() {
    cancel();
    if (mThread.joinable()) mThread.join();
}

}  // namespace plab::ui
