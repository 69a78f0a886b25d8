// The frame trials' child-process helpers (trial_child.h).
#include "platform/trial_child.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "platform/frame_trial.h"  // kFrameDeadlineMarker

extern char** environ;

namespace plab::trial {

std::string makePrivateDir() {
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/plab-trial-XXXXXX";
    std::vector<char> buf(pattern.begin(), pattern.end());
    buf.push_back('\0');
    if (!::mkdtemp(buf.data()))
        throw std::runtime_error(pattern + ": cannot make the frame trial's directory: " + std::strerror(errno));
    return buf.data();
}

int spawn(const std::string& executable, std::vector<std::string> args, const posix_spawn_file_actions_t& actions,
          pid_t& pid) {
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    sigset_t none, defaults;
    sigemptyset(&none);
    sigemptyset(&defaults);
    for (int s : {SIGINT, SIGTERM, SIGPIPE, SIGCHLD}) sigaddset(&defaults, s);
    posix_spawnattr_setsigmask(&attr, &none);
    posix_spawnattr_setsigdefault(&attr, &defaults);
    posix_spawnattr_setpgroup(&attr, 0);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
    const int rc = posix_spawn(&pid, executable.c_str(), &actions, &attr, argv.data(), environ);
    posix_spawnattr_destroy(&attr);
    return rc;
}

void killAndReap(pid_t pid) {
    ::kill(pid, SIGKILL);
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
}

std::string readTrimmed(const std::string& path, bool fromEnd, size_t maxBytes) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    std::string text = s.str();
    if (text.size() > maxBytes) fromEnd ? text.erase(0, text.size() - maxBytes) : text.erase(maxBytes);
    while (!text.empty() && (text.back() == '\n' || text.back() == '\r' || text.back() == ' ')) text.pop_back();
    size_t start = 0;
    while (start < text.size() && (text[start] == '\n' || text[start] == ' ')) ++start;
    return text.substr(start);
}

std::string deadlineLine(const std::string& text) {
    const size_t at = text.find(kFrameDeadlineMarker);
    if (at == std::string::npos) return "";
    const size_t newline = text.rfind('\n', at);
    const size_t begin = newline == std::string::npos ? 0 : newline + 1;
    const size_t end = std::min(text.find('\n', at), text.size());
    return text.substr(begin, end - begin);
}

std::string formatSeconds(double s) {
    std::ostringstream out;
    out << s;
    return out.str();
}

}  // namespace plab::trial
