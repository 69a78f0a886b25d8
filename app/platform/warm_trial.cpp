// The warm frame trial (warm_trial.h): `plab trial-server` as a child (posix_spawn, its own process
// group, stdin and stdout one end of a socket pair, stderr a file in a private directory), read
// without blocking, reaped with waitpid(WNOHANG), started again after a frame missed its limit.
#include "platform/warm_trial.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "platform/trial_child.h"

namespace plab {
namespace fs = std::filesystem;

namespace {
using Clock = std::chrono::steady_clock;
using trial::formatSeconds;
}  // namespace

WarmTrial::WarmTrial(std::string shaderDir, std::string executable)
    : mShaderDir(std::move(shaderDir)), mExecutable(std::move(executable)), mDir(trial::makePrivateDir()) {}

WarmTrial::~WarmTrial() {
    killChild();
    std::error_code ec;
    fs::remove_all(mDir, ec);
}

void WarmTrial::killChild() {
    if (mSocket >= 0) ::close(mSocket);
    mSocket = -1;
    mInput.clear();
    if (!mAlive) return;
    trial::killAndReap(mPid);
    mAlive = false;
}

bool WarmTrial::spawn() {
    int fds[2];
    if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, fds) != 0) {
        finish(State::Failed, std::string("frame trial: socketpair: ") + std::strerror(errno));
        return false;
    }
    const std::string log = mDir + "/server.log";
    std::vector<std::string> args{"plab", "--shaders", mShaderDir, "trial-server", presetPath(), mDir};
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fds[1], STDIN_FILENO);  // dup2 clears CLOEXEC
    posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    pid_t pid = 0;
    const int rc = trial::spawn(mExecutable, std::move(args), actions, pid);
    posix_spawn_file_actions_destroy(&actions);
    ::close(fds[1]);
    if (rc != 0) {
        ::close(fds[0]);
        finish(State::Failed, mExecutable + ": cannot start the frame trial: " + std::strerror(rc));
        return false;
    }
    ::fcntl(fds[0], F_SETFL, ::fcntl(fds[0], F_GETFL) | O_NONBLOCK);
    mSocket = fds[0];
    mPid = pid;
    mAlive = true;
    mExecuting = 0;
    ++mSpawns;
    return true;
}

void WarmTrial::send() {
    std::ostringstream text;
    text << "try " << mId << ' ' << mRequest.scene << ' ' << formatSeconds(mRequest.timeLimitSeconds);
    for (const auto& [w, h] : mRequest.sizes) text << ' ' << w << ' ' << h;
    text << '\n';
    const std::string line = text.str();
    size_t sent = 0;
    while (sent < line.size()) {  // a line is far below the socket's buffer; MSG_NOSIGNAL: no SIGPIPE
        const ssize_t n = ::send(mSocket, line.data() + sent, line.size() - sent, MSG_NOSIGNAL);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) break;  // the child is gone: poll() reaps it and starts another
        sent += size_t(n);
    }
}

void WarmTrial::start(const WarmTrialRequest& request) {
    mRequest = request;
    ++mId;
    mMessage.clear();
    mSignal = 0;
    mPassed = 0;
    mBuilt = false;
    mStart = mPhaseStart = mEnd = Clock::now();
    mState = State::Running;
    std::error_code ec;
    fs::remove(mDir + "/failed.txt", ec);
    if (!mAlive && !spawn()) return;
    send();
}

double WarmTrial::elapsedSeconds() const {
    if (mState == State::Idle) return 0.0;
    const Clock::time_point end = mState == State::Running ? Clock::now() : mEnd;
    return std::chrono::duration<double>(end - mStart).count();
}

void WarmTrial::finish(State state, std::string message) {
    mState = state;
    mMessage = std::move(message);
    mEnd = Clock::now();
}

void WarmTrial::handleLine(const std::string& line) {
    std::istringstream in(line);
    std::string verb;
    unsigned long long id = 0;
    if (!(in >> verb >> id)) return;
    if (verb == "begin") mExecuting = id;
    if (id != mId || mState != State::Running) return;  // a superseded request's answer
    if (verb == "begin" || verb == "built") {
        mPhaseStart = Clock::now();
        mBuilt = verb == "built";
    } else if (verb == "passed") {
        int index = -1;
        if (in >> index) mPassed = std::max(mPassed, index + 1);
        mPhaseStart = Clock::now();
    } else if (verb == "done") {
        finish(State::Passed, "");
    } else if (verb == "failed") {
        std::string why = trial::readTrimmed(mDir + "/failed.txt", false);
        finish(State::Failed, why.empty() ? "the frame trial failed" : why);
    }
}

void WarmTrial::readAnswers() {
    char buf[4096];
    for (;;) {
        const ssize_t n = ::recv(mSocket, buf, sizeof buf, 0);
        if (n > 0) {
            mInput.append(buf, size_t(n));
            continue;
        }
        if (n < 0 && errno == EINTR) continue;
        break;  // EAGAIN (nothing more now) or end of file (the child is gone: waitpid says how)
    }
    size_t newline;
    while ((newline = mInput.find('\n')) != std::string::npos) {
        const std::string line = mInput.substr(0, newline);
        mInput.erase(0, newline + 1);
        handleLine(line);
    }
}

// The child is gone. If it died on the current request, that request ends; if on an older one (a
// superseded save whose frame missed the limit), a new child takes the current request.
void WarmTrial::childEnded(int status) {
    mAlive = false;
    if (mSocket >= 0) ::close(mSocket);
    mSocket = -1;
    mInput.clear();
    if (mState != State::Running) return;
    // The child died working on an older, superseded request (its frame missed the limit): the
    // current one goes to a new child, once. A child that died before it began any request (it
    // could not start: no context, bad arguments) or on the current one ends the request.
    if (mExecuting != 0 && mExecuting != mId && mRespawnedFor != mId) {
        mRespawnedFor = mId;
        if (spawn()) send();
        return;
    }
    const std::string text = trial::readTrimmed(mDir + "/server.log", true);
    if (WIFSIGNALED(status)) {
        mSignal = WTERMSIG(status);
        std::string what = "the frame trial died of signal " + std::to_string(mSignal) + " (" +
                           ::strsignal(mSignal) + ")";
        finish(State::Failed, text.empty() ? what : what + ": " + text);
        return;
    }
    if (std::string line = trial::deadlineLine(text); !line.empty()) {
        finish(State::TimedOut, std::move(line));
        return;
    }
    finish(State::Failed, text.empty() ? "the frame trial exited with status " +
                                             std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1)
                                       : text);
}

WarmTrial::State WarmTrial::poll() {
    if (mSocket >= 0) readAnswers();
    if (mAlive) {
        int status = 0;
        pid_t r;
        while ((r = ::waitpid(mPid, &status, WNOHANG)) < 0 && errno == EINTR) {
        }
        if (r == mPid) {
            if (mSocket >= 0) readAnswers();  // what it said before it went
            childEnded(status);
        } else if (r < 0) {
            mAlive = false;
            if (mSocket >= 0) ::close(mSocket);
            mSocket = -1;
            finish(State::Failed, std::string("frame trial: waitpid: ") + std::strerror(errno));
        }
    }
    if (mState == State::Running) {  // the backstop: no answer for far longer than a frame may take
        const double since = std::chrono::duration<double>(Clock::now() - mPhaseStart).count();
        const double budget = mRequest.startupAllowanceSeconds + (mBuilt ? mRequest.timeLimitSeconds : 0.0);
        if (mRequest.timeLimitSeconds > 0.0 && since > budget) {
            killChild();
            finish(State::TimedOut, "the frame trial did not answer within " + formatSeconds(budget) + " s; killed");
        }
    }
    return mState;
}

}  // namespace plab
