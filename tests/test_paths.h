// Where the tests write and what they read: a fresh scratch directory per test under the build's
// test-output folder (PLAB_TEST_OUTPUT_DIR), and the repository's presets (PLAB_SOURCE_DIR).
#pragma once

#include <filesystem>
#include <string>

namespace plab::test {

// PLAB_TEST_OUTPUT_DIR/<group>/<name>, emptied and created.
inline std::filesystem::path scratchDir(const std::string& group, const std::string& name) {
    const std::filesystem::path dir = std::filesystem::path(PLAB_TEST_OUTPUT_DIR) / group / name;
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

// presets/<file> of the source tree.
inline std::string presetPath(const std::string& file) { return std::string(PLAB_SOURCE_DIR) + "/presets/" + file; }

}  // namespace plab::test
