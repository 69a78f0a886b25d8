// The frame watchdog of render and replay (frame_deadline.h).
#include "cli/frame_deadline.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>

#include <fmt/format.h>

#include "cli/common.h"
#include "platform/frame_trial.h"

namespace plab::cli {

FrameDeadline::FrameDeadline(double seconds, std::string what) {
    if (!(seconds > 0.0)) return;
    mWatchdog = std::thread([this, seconds, what = std::move(what)] {
        std::unique_lock lock(mMutex);
        if (mDone.wait_for(lock, std::chrono::duration<double>(seconds), [this] { return mFinished; })) return;
        // What the command printed before (replay's earlier presets) is kept: the main thread is
        // inside the driver, not in stdio, while armed. The line itself is one write(2).
        std::fflush(stdout);
        const std::string line = fmt::format("plab: {}: {} {:g} s (a shader loop that does not end?); stopped\n",
                                             what, kFrameDeadlineMarker, seconds);
        [[maybe_unused]] const ssize_t n = ::write(STDERR_FILENO, line.data(), line.size());
        ::_exit(kExitFailure);
    });
}

FrameDeadline::~FrameDeadline() {
    if (!mWatchdog.joinable()) return;
    {
        std::lock_guard lock(mMutex);
        mFinished = true;
    }
    mDone.notify_one();
    mWatchdog.join();
}

void addTimeLimitOption(CLI::App* command, double& seconds, double defaultSeconds) {
    seconds = defaultSeconds;
    command
        ->add_option("--time-limit", seconds,
                     fmt::format("Seconds a frame may take before the command stops with exit 3 (a shader loop "
                                 "that does not end); 0 = no limit (default {:g})",
                                 defaultSeconds))
        ->check(CLI::Range(0.0, 86400.0));
}

}  // namespace plab::cli
