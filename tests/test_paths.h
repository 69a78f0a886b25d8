// Where the tests write and what they read: a fresh scratch directory per test under the build's
// test-output folder (PLAB_TEST_OUTPUT_DIR), and the repository's presets (PLAB_SOURCE_DIR).
#pragma once

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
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

// The whole file as bytes ("" when it cannot be read).
inline std::string readFile(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// The names in a folder (hidden ones included): what a test expects to be left there.
inline std::set<std::string> entries(const std::filesystem::path& dir) {
    std::set<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(dir)) names.insert(e.path().filename().string());
    return names;
}

}  // namespace plab::test
