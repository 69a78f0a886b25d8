// Atomic file writes (io/atomic_file.h): temporary in the same folder, checked writes, fsync,
// rename, folder fsync; stale temporaries of dead processes cleaned up on the next write.
#include "io/atomic_file.h"

#include <atomic>
#include <cerrno>
#include <charconv>
#include <csignal>
#include <system_error>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>

namespace plab {
namespace fs = std::filesystem;
namespace {

std::string errnoText(int err) { return std::generic_category().message(err); }

[[noreturn]] void fail(const std::string& path, const std::string& what, int err) {
    throw WriteError(fmt::format("{}: cannot write: {}: {}", path, what, errnoText(err ? err : EIO)));
}

bool writeAll(int fd, std::string_view bytes) {
    size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            if (n == 0) errno = ENOSPC;  // a zero-length write of a non-empty buffer: no room
            return false;
        }
        done += size_t(n);
    }
    return true;
}

// The decimal number at the start of `s`, and what follows it.
bool leadingNumber(std::string_view s, long& value, std::string_view& rest) {
    const auto r = std::from_chars(s.data(), s.data() + s.size(), value);
    if (r.ec != std::errc() || r.ptr == s.data()) return false;
    rest = s.substr(size_t(r.ptr - s.data()));
    return true;
}

bool processIsGone(long pid) {
    if (pid <= 0) return false;
    return ::kill(pid_t(pid), 0) != 0 && errno == ESRCH;
}

// The pid of a temporary of `target` named `name`, or 0 if `name` is no temporary of it.
long temporaryOwner(const fs::path& target, std::string_view name) {
    const std::string file = target.filename().string();
    // Built by appending: GCC 12's -Wrestrict misfires on "literal" + std::string here.
    std::string current = ".";  // ".NAME.plab-tmp-PID-SERIAL"
    current.append(file).append(".plab-tmp-");
    std::string legacy = ".";   // ".STEM.tmp-PID.EXT" (image writer, until 2026-12)
    legacy.append(target.stem().string()).append(".tmp-");
    long pid = 0;
    std::string_view rest;
    if (name.rfind(current, 0) == 0 && leadingNumber(name.substr(current.size()), pid, rest) && rest.size() > 1 &&
        rest[0] == '-' && rest.find_first_not_of("0123456789", 1) == std::string_view::npos)
        return pid;
    if (name.rfind(legacy, 0) == 0 && leadingNumber(name.substr(legacy.size()), pid, rest) &&
        rest == target.extension().string())
        return pid;
    return 0;
}

}  // namespace

fs::path temporaryPathFor(const fs::path& target, unsigned serial) {
    const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
    return dir / fmt::format(".{}.plab-tmp-{}-{}", target.filename().string(), long(::getpid()), serial);
}

int removeStaleTemporaries(const fs::path& target) {
    const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
    std::error_code ec;
    fs::directory_iterator it(dir, ec), end;
    int removed = 0;
    for (; !ec && it != end; it.increment(ec)) {
        const std::string name = it->path().filename().string();
        const long pid = temporaryOwner(target, name);
        std::error_code rm;
        if (pid != 0 && pid != long(::getpid()) && processIsGone(pid) && fs::remove(it->path(), rm)) ++removed;
    }
    return removed;
}

void writeFileAtomically(const std::string& path, std::string_view bytes, AtomicWriteOptions options) {
    // Writing through a symbolic link replaces the file it points to and keeps the link.
    fs::path target(path);
    std::error_code ec;
    if (fs::is_symlink(target, ec)) {
        const fs::path resolved = fs::weakly_canonical(target, ec);
        if (!ec) target = resolved;
    }
    const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
    if (options.createParents && target.has_parent_path()) {
        fs::create_directories(dir, ec);
        if (ec) fail(path, fmt::format("cannot create the folder \"{}\"", dir.string()), ec.value());
    }
    removeStaleTemporaries(target);

    static std::atomic<unsigned> sSerial{0};
    fs::path tmp;
    int fd = -1;
    for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
        tmp = temporaryPathFor(target, sSerial++);
        fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (fd < 0 && errno != EEXIST) break;
    }
    if (fd < 0) fail(path, fmt::format("cannot create a temporary file in \"{}\"", dir.string()), errno);

    // Keep an existing file's permissions (a new one gets 0666 less the umask, as open gives).
    struct stat old {};
    if (::stat(target.c_str(), &old) == 0 && S_ISREG(old.st_mode)) (void)::fchmod(fd, old.st_mode & 07777);

    const auto abandon = [&](const std::string& what) {
        const int err = errno;
        if (fd >= 0) ::close(fd);
        ::unlink(tmp.c_str());
        fail(path, what, err);
    };
    if (!writeAll(fd, bytes)) abandon(fmt::format("writing \"{}\"", tmp.string()));
    if (::fsync(fd) != 0) abandon(fmt::format("flushing \"{}\"", tmp.string()));
    const int closed = ::close(fd);
    fd = -1;
    if (closed != 0) abandon(fmt::format("closing \"{}\"", tmp.string()));
    if (::rename(tmp.c_str(), target.c_str()) != 0) abandon("cannot replace the file");

    // Make the rename itself durable; failing here loses nothing, so it is not an error.
    const int dirFd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dirFd >= 0) {
        (void)::fsync(dirFd);
        ::close(dirFd);
    }
}

}  // namespace plab
