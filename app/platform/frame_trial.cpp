// Frame trials: the plab binary as a child (posix_spawn, its own process group, output to a file in
// a private temporary directory), reaped with waitpid(WNOHANG), killed when superseded or dropped.
#include "platform/frame_trial.h"

#include "platform/trial_child.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace plab {
namespace fs = std::filesystem;

namespace {
using Clock = std::chrono::steady_clock;
using trial::formatSeconds;
}  // namespace

const char* frameTrialStateName(FrameTrial::State state) {
    switch (state) {
        case FrameTrial::State::Idle: return "idle";
        case FrameTrial::State::Running: return "running";
        case FrameTrial::State::Passed: return "passed";
        case FrameTrial::State::Failed: return "failed";
        case FrameTrial::State::TimedOut: return "timed out";
    }
    return "?";
}

FrameTrial::FrameTrial() : mDir(trial::makePrivateDir()) {}

FrameTrial::~FrameTrial() {
    killChild();
    std::error_code ec;
    fs::remove_all(mDir, ec);
}

void FrameTrial::killChild() {
    if (!mChildAlive) return;
    trial::killAndReap(mPid);
    mChildAlive = false;
}

void FrameTrial::cancel() {
    killChild();
    mState = State::Idle;
    mMessage.clear();
}

void FrameTrial::finish(State state, std::string message) {
    mState = state;
    mMessage = std::move(message);
    mEnd = Clock::now();
    std::error_code ec;  // the picture and the log are not needed once read
    fs::remove(mDir + "/frame.png", ec);
    fs::remove(mDir + "/trial.log", ec);
}

std::string FrameTrial::readLog() const {
    return trial::readTrimmed(mDir + "/trial.log", false);  // a compiler may be chatty; the start names the error
}

double FrameTrial::elapsedSeconds() const {
    if (mState == State::Idle) return 0.0;
    const Clock::time_point end = mState == State::Running ? Clock::now() : mEnd;
    return std::chrono::duration<double>(end - mStart).count();
}

void FrameTrial::start(const FrameTrialRequest& request) {
    killChild();  // a newer trial supersedes the running one
    mRequest = request;
    mMessage.clear();
    mSignal = 0;
    mStart = mEnd = Clock::now();
    std::error_code ec;
    fs::remove(mDir + "/frame.png", ec);
    const std::string log = mDir + "/trial.log";
    const std::string out = mDir + "/frame.png";
    const std::string size = std::to_string(request.width) + "x" + std::to_string(request.height);
    const std::string limit = formatSeconds(request.timeLimitSeconds);
    std::vector<std::string> args{"plab",  "--shaders",    request.shaderDir, "render", request.presetFile,
                                  "-o",    out,            "--size",          size,     "--time-limit",
                                  limit};
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
    pid_t pid = 0;
    const int rc = trial::spawn(request.executable, std::move(args), actions, pid);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) {
        mPid = 0;
        finish(State::Failed, request.executable + ": cannot start the frame trial: " + std::strerror(rc));
        return;
    }
    mPid = pid;
    mChildAlive = true;
    mState = State::Running;
}

FrameTrial::State FrameTrial::poll() {
    if (mState != State::Running) return mState;
    int status = 0;
    pid_t r;
    while ((r = ::waitpid(mPid, &status, WNOHANG)) < 0 && errno == EINTR) {
    }
    if (r == 0) {  // still running: past its frame limit and the start-up allowance, it is killed
        const double budget = mRequest.timeLimitSeconds + mRequest.startupAllowanceSeconds;
        if (mRequest.timeLimitSeconds > 0.0 && elapsedSeconds() > budget) {
            killChild();
            finish(State::TimedOut, "the frame trial did not exit within " + formatSeconds(budget) + " s; killed");
        }
        return mState;
    }
    mChildAlive = false;
    if (r < 0) {
        finish(State::Failed, std::string("frame trial: waitpid: ") + std::strerror(errno));
        return mState;
    }
    const std::string text = readLog();
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
        finish(State::Passed, text);
    } else if (WIFEXITED(status)) {
        if (std::string line = trial::deadlineLine(text); !line.empty()) {
            finish(State::TimedOut, std::move(line));
        } else {
            finish(State::Failed, text.empty() ? "the frame trial exited with status " +
                                                     std::to_string(WEXITSTATUS(status))
                                               : text);
        }
    } else {
        const int sig = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
        mSignal = sig;
        std::string what = "the frame trial died of signal " + std::to_string(sig);
        if (sig > 0) what += std::string(" (") + ::strsignal(sig) + ")";
        finish(State::Failed, text.empty() ? what : what + ": " + text);
    }
    return mState;
}

}  // namespace plab
