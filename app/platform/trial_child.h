// What both frame trials (frame_trial.h: a `plab render` per save; warm_trial.h: one
// `plab trial-server` for the session) do with their child process, written once: the private
// directory, the spawn attributes, killing and reaping, and reading its output. Platform-internal.
#pragma once

#include <spawn.h>
#include <sys/types.h>

#include <string>
#include <vector>

namespace plab::trial {

// A private temporary directory, mkdtemp under $TMPDIR or /tmp; std::runtime_error when it cannot.
std::string makePrivateDir();

// posix_spawn with the trials' attributes: the child in its own process group (a Ctrl+C in the
// terminal is the editor's), no blocked signals, the default action for those the editor handles.
// `actions` sets up its standard streams. Returns 0 and the pid, or the error number.
int spawn(const std::string& executable, std::vector<std::string> args, const posix_spawn_file_actions_t& actions,
          pid_t& pid);

// SIGKILL, then waitpid until it is reaped.
void killAndReap(pid_t pid);

// A file's text, at most `maxBytes` of it (its start, or with `fromEnd` its end), blank lines and
// spaces trimmed at both ends.
std::string readTrimmed(const std::string& path, bool fromEnd, size_t maxBytes = 64 * 1024);

// The line of `text` holding FrameDeadline's marker (kFrameDeadlineMarker), or "" when none does.
std::string deadlineLine(const std::string& text);

std::string formatSeconds(double s);  // 2, 0.5, 1e-06: as `<<` writes it

}  // namespace plab::trial
