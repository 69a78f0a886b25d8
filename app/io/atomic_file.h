// The one way plab writes a file (presets, images, plots, bench JSON and Markdown, shaders saved
// from the editor): the bytes go to a temporary file in the target's folder, every write, the
// fsync and the close are checked, then the temporary is renamed over the target. On any failure
// the previous file is untouched, the temporary removed, and WriteError names the file and why
// (docs/design.md "Files plab writes"). It does not encode anything: callers pass finished bytes.
#pragma once

#include "core/error.h"

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace plab {

struct WriteError : ErrorOf<ErrorKind::Failure, true> {  // core/error.h
    using ErrorOf::ErrorOf;
};

struct AtomicWriteOptions {
    bool createParents = false;  // create missing folders above the file (output folders)
};

// Writes `bytes` to `path`, replacing any file there only once the new one is complete on disk.
// Through a symbolic link the file it points to is replaced and the link kept; an existing file's
// permission bits are kept. Temporaries of dead processes for the same name are removed first.
// Throws WriteError: "PATH: cannot write: WHAT: REASON".
void writeFileAtomically(const std::string& path, std::string_view bytes, AtomicWriteOptions options = {});

// The temporary's name for `target` in this process: ".NAME.plab-tmp-PID-SERIAL", hidden, in the
// same folder (so the rename stays on one file system).
std::filesystem::path temporaryPathFor(const std::filesystem::path& target, unsigned serial);

// Removes temporaries left beside `target` by processes that no longer run (this naming, and the
// ".STEM.tmp-PID.EXT" of plab's image writer before it); returns how many. A live process's
// temporary is never touched.
int removeStaleTemporaries(const std::filesystem::path& target);

}  // namespace plab
