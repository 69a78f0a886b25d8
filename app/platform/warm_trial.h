// The warm frame trial: one `plab trial-server` child (app/cli/cmd_trial_server.cpp) kept running
// for the editor's whole session, so trying a rebuilt program costs a compile and the frames tried,
// not a process start, a scene load and llvmpipe's start-up (platform/frame_trial.h is the spawn-
// per-save trial it replaces, kept for comparison: `plab edit --trial spawn`).
//
// Why a child at all: on llvmpipe a draw cannot be interrupted, so a shader loop that never ends
// would hold the editor forever. The child draws first; one that passes its frames has drawn
// exactly what the editor will (the same view, program and size); one whose frame misses the limit
// ends itself (FrameDeadline) and is started again for the next request. Several sizes may be asked
// for in one request (the editor's reduced frame first, then the full one): poll() says how many
// have passed, so the caller may draw the first while the second is tried.
//
// Non-blocking: start(), then poll() each frame. Only processes, a socket and files; no GL here.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <string>
#include <utility>
#include <vector>

#include "platform/frame_trial.h"

namespace plab {

struct WarmTrialRequest {
    // The editor's scene generation: when it differs from the last request's, the child loads the
    // preset's maps, mesh and structures again; else it changes only the view (no structure is
    // rebuilt for a shader change).
    unsigned long long scene = 0;
    std::vector<std::pair<int, int>> sizes;  // the frames to try, in order (none: only load the scene)
    double timeLimitSeconds = 2.0;           // each frame's limit
    // Loading the scene and building the program are not a frame's time, but a request that has
    // not produced its frames by timeLimitSeconds + this is killed and reported as timed out.
    double startupAllowanceSeconds = 60.0;
};

class WarmTrial {
public:
    using State = FrameTrial::State;  // the same states as the spawn trial's (frameTrialStateName)

    // Makes a private temporary directory (mkdtemp under $TMPDIR or /tmp); the child starts with
    // the first request. Throws std::runtime_error when the directory cannot be made.
    WarmTrial(std::string shaderDir, std::string executable = "/proc/self/exe");
    // Kills the child, reaps it and removes the directory.
    ~WarmTrial();
    WarmTrial(const WarmTrial&) = delete;
    WarmTrial& operator=(const WarmTrial&) = delete;

    // Where the caller writes the preset (the view) before each start().
    std::string presetPath() const { return mDir + "/preset.json"; }

    // Sends the request (starting the child first when none is running); a request still running
    // is superseded: its answers are ignored. A child that cannot be started ends it as Failed.
    void start(const WarmTrialRequest& request);
    // Reads the child's answers without blocking and says where the request stands: Running (see
    // passedFrames()); Passed (every frame finished); Failed (the program or scene did not build:
    // message() holds why; or the child died of a signal: signal()); TimedOut (a frame missed the
    // limit: message() is the child's line; or the child was killed past its allowance).
    State poll();
    // Frames of the current request that have finished (in the request's order).
    int passedFrames() const { return mPassed; }
    // Whether the child has rebuilt the program and is drawing (for the caller's log).
    bool built() const { return mBuilt; }

    State state() const { return mState; }
    const std::string& message() const { return mMessage; }
    // The child's pid (while alive; else the last child's, which has been reaped).
    pid_t pid() const { return mPid; }
    int signal() const { return mSignal; }
    // Children started since construction: one for a session of good saves, one more after each
    // frame that missed its limit (tests count them).
    int spawnCount() const { return mSpawns; }
    double elapsedSeconds() const;

private:
    bool spawn();
    void send();
    void readAnswers();
    void handleLine(const std::string& line);
    void childEnded(int status);
    void killChild();
    void finish(State state, std::string message);

    std::string mShaderDir, mExecutable, mDir;
    WarmTrialRequest mRequest;
    unsigned long long mId = 0;         // the current request's id
    unsigned long long mExecuting = 0;  // the request the child said it began last
    State mState = State::Idle;
    std::string mMessage;
    pid_t mPid = 0;
    int mSocket = -1;  // our end of the child's stdin and stdout
    std::string mInput;  // answers read but not yet a whole line
    bool mAlive = false;
    bool mBuilt = false;
    int mPassed = 0;
    int mSignal = 0;
    int mSpawns = 0;
    unsigned long long mRespawnedFor = 0;  // the request a new child was started for after a death
    std::chrono::steady_clock::time_point mStart, mPhaseStart, mEnd;
};


}  // namespace plab
