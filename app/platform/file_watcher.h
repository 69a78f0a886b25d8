// Watches a set of files (the shaders a program was built from) on its own thread: inotify on their
// directories (close-write, moved-to, create; matched by file name, so editors that save by
// writing a temporary file and renaming it are seen), debounced, confirmed by a content hash; a
// polling fallback on nanosecond mtime + size. It only reports; reloading is the caller's job.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace plab {

using SteadyTime = std::chrono::steady_clock::time_point;

struct FileWatcherOptions {
    std::chrono::milliseconds debounce{10};   // quiet time after the last event of a burst
    std::chrono::milliseconds maxWait{250};   // a burst that never goes quiet is reported this late
    std::chrono::milliseconds pollInterval{100};
    bool forcePolling = false;                // skip inotify (tests; file systems without it)
};

struct FileChange {
    std::string path;
    SteadyTime firstEvent;  // first event (or poll detection) of the burst
    SteadyTime confirmed;   // debounce over and the content hash differs from the last one seen
};

// FNV-1a, 64 bit: the content hash that tells a real change from a touch or an identical rewrite.
uint64_t hashBytes(std::string_view bytes);
std::optional<uint64_t> hashFile(const std::string& path);  // nullopt when unreadable

// What the polling fallback compares.
struct FileStamp {
    bool exists = false;
    int64_t mtimeNs = 0;
    int64_t size = 0;
    bool operator==(const FileStamp&) const = default;
};
FileStamp stampOf(const std::string& path);

// Trailing-edge debounce per path: a path is due once `quiet` has passed since its last event,
// or `maxWait` since its first. Pure; the watcher thread drives it.
class Debouncer {
public:
    Debouncer(std::chrono::milliseconds quiet, std::chrono::milliseconds maxWait);
    void touch(const std::string& path, SteadyTime now);
    // Paths due at `now` (removed from the pending set) with the time of their first event.
    std::vector<std::pair<std::string, SteadyTime>> takeDue(SteadyTime now);
    std::optional<SteadyTime> nextDeadline() const;
    bool empty() const { return mPending.empty(); }

private:
    struct Burst {
        SteadyTime first, last;
    };
    std::chrono::milliseconds mQuiet, mMaxWait;
    std::map<std::string, Burst> mPending;
};

class FileWatcher {
public:
    // `notify` runs on the watcher thread after changes were queued (e.g. glfwPostEmptyEvent).
    FileWatcher(std::vector<std::string> files, std::function<void()> notify, FileWatcherOptions options = {});
    ~FileWatcher();
    FileWatcher(const FileWatcher&) = delete;
    FileWatcher& operator=(const FileWatcher&) = delete;

    void setFiles(std::vector<std::string> files);  // thread-safe; the new set's hashes are the baseline
    std::vector<FileChange> takeChanges();          // thread-safe
    bool polling() const;                           // true when inotify is not in use
    // Blocks until the watcher thread has taken the baseline (hashes, stamps, inotify watches) of
    // the file set last given (constructor or setFiles), so that a write after it is seen as a
    // change; false if `timeout` passed first. Tests wait on this, not on a sleep.
    bool waitForBaseline(std::chrono::milliseconds timeout);

private:
    struct Impl;
    std::unique_ptr<Impl> mImpl;
};

}  // namespace plab
