// A frame trial: a newly built program is tried in a child process before it may replace the last
// good one, because on llvmpipe a draw cannot be interrupted (a shader loop that does not end would
// hold the caller forever). The child is the plab binary itself rendering one frame:
// `plab --shaders DIR render PRESET -o TMP.png --size WxH --time-limit T`. Non-blocking: start(),
// then poll() each frame. Only processes and files; no GL here.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <string>

namespace plab {

// What `plab render --time-limit` prints when the frame did not finish in time (one line on
// stderr, exit 3); the trial tells a time-out from other failures by it.
inline constexpr const char* kFrameDeadlineMarker = "the frame did not finish within";

struct FrameTrialRequest {
    std::string presetFile;  // a preset file (FrameTrial::presetPath() is a private place for it)
    std::string shaderDir;   // the shaders to try
    int width = 0, height = 0;
    double timeLimitSeconds = 2.0;  // the frame's limit (the child's --time-limit)
    // Start-up (context, maps, structures) is not the frame's time, but a child that has not
    // exited by timeLimitSeconds + this is killed and reported as timed out all the same.
    double startupAllowanceSeconds = 60.0;
    std::string executable = "/proc/self/exe";  // the plab binary (tests name it)
};

class FrameTrial {
public:
    enum class State { Idle, Running, Passed, Failed, TimedOut };

    // Makes a private temporary directory (mkdtemp under $TMPDIR or /tmp). Throws
    // std::runtime_error when it cannot.
    FrameTrial();
    // Kills a running child, reaps it and removes the directory.
    ~FrameTrial();
    FrameTrial(const FrameTrial&) = delete;
    FrameTrial& operator=(const FrameTrial&) = delete;

    // Where a caller may write the preset to try (inside the private directory).
    std::string presetPath() const { return mDir + "/preset.json"; }

    // Starts a child for `request`; a trial still running is superseded (killed and reaped first).
    // The child's stdout and stderr go to a file in the private directory, never to the caller's
    // terminal. A child that cannot be started ends the trial as Failed at once.
    void start(const FrameTrialRequest& request);
    // Reaps the child without blocking (waitpid WNOHANG) and says where the trial stands:
    // Running; Passed (exit 0); Failed (another exit or a signal: message() holds the child's
    // output, e.g. the compiler's lines); TimedOut (the child's time-limit line, or killed past
    // the start-up allowance). Idle before the first start and after cancel().
    State poll();
    // Kills a running child and reaps it; the state becomes Idle.
    void cancel();

    State state() const { return mState; }
    // The child's output, trimmed (Failed, TimedOut); for TimedOut its time-limit line.
    const std::string& message() const { return mMessage; }
    // The child's pid while Running, else the last child's (it has been reaped by then).
    pid_t pid() const { return mPid; }
    // The signal that ended the last child (a crash in the driver), 0 when it exited or was
    // killed here (superseded, dropped, past its allowance).
    int signal() const { return mSignal; }
    const FrameTrialRequest& request() const { return mRequest; }
    // Seconds since start() (while running) or the trial's duration (once ended).
    double elapsedSeconds() const;

private:
    void killChild();
    void finish(State state, std::string message);
    std::string readLog() const;

    std::string mDir;
    FrameTrialRequest mRequest;
    State mState = State::Idle;
    std::string mMessage;
    pid_t mPid = 0;
    int mSignal = 0;
    bool mChildAlive = false;
    std::chrono::steady_clock::time_point mStart, mEnd;
};

const char* frameTrialStateName(FrameTrial::State state);

}  // namespace plab
