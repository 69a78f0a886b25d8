// Runs a command line through the shell and captures its exit status and output (stdout and
// stderr together): how the cli and gui tiers drive the plab binary.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace plab::test {

// Prefix that runs a command on a fresh virtual X display (the gui tier's editor runs), with a
// configuration folder of its own (XDG_CONFIG_HOME: a new, empty folder under the build's test
// output), so that no run reads or writes the user's configuration (the editor's layout,
// ui/layout.h) or another run's. A test that needs two runs to share one sets it again after this.
inline constexpr const char* kXvfbRun =
    "env XDG_CONFIG_HOME=\"$(mkdir -p " PLAB_TEST_OUTPUT_DIR "/config && mktemp -d " PLAB_TEST_OUTPUT_DIR
    "/config/run.XXXXXX)\" xvfb-run -a -s \"-screen 0 1280x800x24\" ";

struct CommandOutput {
    int status = -1;  // exit status; -1 when it did not exit normally
    std::string out;
};

inline CommandOutput runCommand(const std::string& commandLine) {
    CommandOutput r;
    FILE* pipe = popen((commandLine + " 2>&1").c_str(), "r");
    if (!pipe) return r;
    std::array<char, 4096> buf{};
    size_t n;
    while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) r.out.append(buf.data(), n);
    const int status = pclose(pipe);
    r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

// `plab ARGS`.
inline CommandOutput runPlab(const std::string& args) { return runCommand(std::string(PLAB_EXE) + " " + args); }

}  // namespace plab::test
