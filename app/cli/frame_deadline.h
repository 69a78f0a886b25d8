// The time limit of `plab render` and `plab replay` (--time-limit): a watchdog thread over one
// frame, because on llvmpipe a draw cannot be interrupted and a shader loop that does not end would
// otherwise hang the command. It ends the process; it does not (cannot) stop the draw.
#pragma once

#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>

namespace plab::cli {

inline constexpr double kDefaultFrameTimeLimitSeconds = 60.0;

// Armed for `seconds` around the draw and readback (0 = none); if the scope has not been left by
// then, prints one line to stderr, "plab: <what>: the frame did not finish within N s (a shader
// loop that does not end?); stopped", and ends the process with _exit(kExitFailure): no
// destructors, the GL thread is stuck inside the driver. Leaving the scope in time disarms it.
class FrameDeadline {
public:
    FrameDeadline(double seconds, std::string what);
    ~FrameDeadline();
    FrameDeadline(const FrameDeadline&) = delete;
    FrameDeadline& operator=(const FrameDeadline&) = delete;

private:
    std::mutex mMutex;
    std::condition_variable mDone;
    bool mFinished = false;
    std::thread mWatchdog;
};

// Adds `--time-limit SECONDS` ([0, 86400], 0 = none) to a command.
void addTimeLimitOption(CLI::App* command, double& seconds, double defaultSeconds);

}  // namespace plab::cli
