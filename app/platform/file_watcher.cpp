// The watcher thread: poll(2) on an inotify descriptor and an eventfd (to wake it for new file
// sets and shutdown), a Debouncer, and a content hash per file.
// [SECTION] hashing and stamps   [SECTION] Debouncer   [SECTION] watcher thread
#include "platform/file_watcher.h"

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <condition_variable>
#include <mutex>
#include <set>
#include <thread>

#include <poll.h>
#include <sys/eventfd.h>
#include <sys/inotify.h>
#include <sys/stat.h>
#include <unistd.h>

namespace plab {

// [SECTION] hashing and stamps -------------------------------------------------------------------
uint64_t hashBytes(std::string_view bytes) {
    uint64_t h = 14695981039346656037ull;
    for (unsigned char c : bytes) {
        h ^= c;
        h *= 1099511628211ull;
    }
    return h;
}

std::optional<uint64_t> hashFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return std::nullopt;
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in.bad()) return std::nullopt;
    return hashBytes(bytes);
}

FileStamp stampOf(const std::string& path) {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) return {};
    return {true, int64_t(st.st_mtim.tv_sec) * 1000000000 + int64_t(st.st_mtim.tv_nsec), int64_t(st.st_size)};
}

// [SECTION] Debouncer ----------------------------------------------------------------------------
Debouncer::Debouncer(std::chrono::milliseconds quiet, std::chrono::milliseconds maxWait)
    : mQuiet(quiet), mMaxWait(maxWait) {}

void Debouncer::touch(const std::string& path, SteadyTime now) {
    auto [it, added] = mPending.try_emplace(path, Burst{now, now});
    if (!added) it->second.last = now;
}

std::vector<std::pair<std::string, SteadyTime>> Debouncer::takeDue(SteadyTime now) {
    std::vector<std::pair<std::string, SteadyTime>> due;
    for (auto it = mPending.begin(); it != mPending.end();) {
        if (now - it->second.last >= mQuiet || now - it->second.first >= mMaxWait) {
            due.emplace_back(it->first, it->second.first);
            it = mPending.erase(it);
        } else {
            ++it;
        }
    }
    return due;
}

std::optional<SteadyTime> Debouncer::nextDeadline() const {
    std::optional<SteadyTime> next;
    for (const auto& [path, burst] : mPending) {
        const SteadyTime t = std::min(burst.last + mQuiet, burst.first + mMaxWait);
        if (!next || t < *next) next = t;
    }
    return next;
}

// [SECTION] watcher thread -----------------------------------------------------------------------
struct FileWatcher::Impl {
    FileWatcherOptions options;
    std::function<void()> notify;
    int inotifyFd = -1;
    int wakeFd = -1;
    std::atomic<bool> stop{false};

    std::mutex mutex;  // guards the five below
    std::vector<std::string> requestedFiles;
    bool filesChanged = true;
    std::vector<FileChange> changes;
    uint64_t requested = 1;  // file sets asked for (the constructor's is the first)
    uint64_t baselined = 0;  // file sets whose hashes, stamps and watches are taken
    std::condition_variable baselineTaken;

    // Thread-only state.
    std::vector<std::string> files;                       // normalised absolute paths
    std::map<int, std::string> watchDirs;                 // inotify wd -> directory
    std::map<std::string, uint64_t> hashes;               // last content seen per file
    std::map<std::string, FileStamp> stamps;              // polling fallback
    std::thread thread;

    bool polling() const { return inotifyFd < 0; }

    void rewatch() {
        for (const auto& [wd, dir] : watchDirs) inotify_rm_watch(inotifyFd, wd);
        watchDirs.clear();
        std::set<std::string> dirs;
        for (const auto& f : files) dirs.insert(std::filesystem::path(f).parent_path().string());
        for (const auto& dir : dirs) {
            const int wd = inotify_add_watch(inotifyFd, dir.c_str(), IN_CLOSE_WRITE | IN_MOVED_TO | IN_CREATE);
            if (wd >= 0) watchDirs[wd] = dir;
        }
    }

    void takeNewFiles() {
        std::lock_guard lock(mutex);
        if (!filesChanged) return;
        filesChanged = false;
        const uint64_t generation = requested;
        files.clear();
        for (const auto& f : requestedFiles)
            files.push_back(std::filesystem::absolute(f).lexically_normal().string());
        hashes.clear();
        stamps.clear();
        for (const auto& f : files) {
            if (auto h = hashFile(f)) hashes[f] = *h;
            stamps[f] = stampOf(f);
        }
        if (!polling()) rewatch();
        baselined = generation;
        baselineTaken.notify_all();
    }

    void readInotify(Debouncer& debouncer) {
        alignas(inotify_event) char buffer[16384];
        for (;;) {
            const ssize_t n = ::read(inotifyFd, buffer, sizeof buffer);
            if (n <= 0) return;
            const SteadyTime now = std::chrono::steady_clock::now();
            for (ssize_t at = 0; at < n;) {
                const auto* e = reinterpret_cast<const inotify_event*>(buffer + at);
                at += ssize_t(sizeof(inotify_event) + e->len);
                if (e->mask & IN_IGNORED) {
                    // A watch rewatch() removed itself is no longer in watchDirs: nothing to do (taking
                    // the baseline again for it would loop, each rewatch queueing more of these, and
                    // absorb real writes into the baseline). One that is: its directory went away;
                    // try to watch it again later, unless a new file set is already pending.
                    if (watchDirs.erase(e->wd) == 0) continue;
                    std::lock_guard lock(mutex);
                    if (!filesChanged) {
                        filesChanged = true;
                        requestedFiles = files;
                    }
                    continue;
                }
                auto dir = watchDirs.find(e->wd);
                if (dir == watchDirs.end() || e->len == 0) continue;
                const std::string path = (std::filesystem::path(dir->second) / e->name).string();
                if (std::find(files.begin(), files.end(), path) != files.end()) debouncer.touch(path, now);
            }
        }
    }

    void pollStamps(Debouncer& debouncer) {
        const SteadyTime now = std::chrono::steady_clock::now();
        for (const auto& f : files) {
            const FileStamp s = stampOf(f);
            if (s != stamps[f]) {
                stamps[f] = s;
                debouncer.touch(f, now);
            }
        }
    }

    void run() {
        Debouncer debouncer(options.debounce, options.maxWait);
        SteadyTime nextPoll = std::chrono::steady_clock::now();
        while (!stop.load()) {
            takeNewFiles();
            SteadyTime now = std::chrono::steady_clock::now();
            SteadyTime wakeAt = now + std::chrono::seconds(1);  // re-check IN_IGNORED directories
            if (polling()) wakeAt = std::min(wakeAt, nextPoll);
            if (auto d = debouncer.nextDeadline()) wakeAt = std::min(wakeAt, *d);
            const auto waitMs = std::chrono::ceil<std::chrono::milliseconds>(std::max(wakeAt - now, SteadyTime::duration(0)));
            pollfd fds[2] = {{wakeFd, POLLIN, 0}, {inotifyFd, POLLIN, 0}};
            ::poll(fds, polling() ? 1 : 2, int(waitMs.count()));
            if (fds[0].revents & POLLIN) {
                uint64_t v = 0;
                [[maybe_unused]] ssize_t r = ::read(wakeFd, &v, sizeof v);
            }
            if (stop.load()) break;
            if (!polling() && (fds[1].revents & POLLIN)) readInotify(debouncer);
            now = std::chrono::steady_clock::now();
            if (polling() && now >= nextPoll) {
                pollStamps(debouncer);
                nextPoll = now + options.pollInterval;
            }
            std::vector<FileChange> confirmed;
            for (auto& [path, first] : debouncer.takeDue(std::chrono::steady_clock::now())) {
                const auto h = hashFile(path);  // unreadable mid-rename: the rename's event follows
                if (!h) continue;
                auto known = hashes.find(path);
                if (known != hashes.end() && known->second == *h) continue;  // touched, not changed
                hashes[path] = *h;
                confirmed.push_back({path, first, std::chrono::steady_clock::now()});
            }
            if (!confirmed.empty()) {
                {
                    std::lock_guard lock(mutex);
                    changes.insert(changes.end(), confirmed.begin(), confirmed.end());
                }
                if (notify) notify();
            }
        }
    }
};

FileWatcher::FileWatcher(std::vector<std::string> files, std::function<void()> notify, FileWatcherOptions options)
    : mImpl(std::make_unique<Impl>()) {
    mImpl->options = options;
    mImpl->notify = std::move(notify);
    mImpl->requestedFiles = std::move(files);
    mImpl->wakeFd = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
    if (!options.forcePolling) mImpl->inotifyFd = ::inotify_init1(IN_NONBLOCK | IN_CLOEXEC);
    mImpl->thread = std::thread([impl = mImpl.get()] { impl->run(); });
}

FileWatcher::~FileWatcher() {
    mImpl->stop.store(true);
    const uint64_t one = 1;
    [[maybe_unused]] ssize_t r = ::write(mImpl->wakeFd, &one, sizeof one);
    mImpl->thread.join();
    if (mImpl->inotifyFd >= 0) ::close(mImpl->inotifyFd);
    ::close(mImpl->wakeFd);
}

void FileWatcher::setFiles(std::vector<std::string> files) {
    {
        std::lock_guard lock(mImpl->mutex);
        mImpl->requestedFiles = std::move(files);
        mImpl->filesChanged = true;
        ++mImpl->requested;
    }
    const uint64_t one = 1;
    [[maybe_unused]] ssize_t r = ::write(mImpl->wakeFd, &one, sizeof one);
}

std::vector<FileChange> FileWatcher::takeChanges() {
    std::lock_guard lock(mImpl->mutex);
    std::vector<FileChange> out;
    out.swap(mImpl->changes);
    return out;
}

bool FileWatcher::polling() const { return mImpl->polling(); }

bool FileWatcher::waitForBaseline(std::chrono::milliseconds timeout) {
    std::unique_lock lock(mImpl->mutex);
    const uint64_t wanted = mImpl->requested;
    return mImpl->baselineTaken.wait_for(lock, timeout, [&] { return mImpl->baselined >= wanted; });
}

}  // namespace plab
