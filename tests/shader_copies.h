// Copies of the shader directory with one change, for tests of what a bad shader does: the march's
// linear search made endless (its index never advances and its cap is gone, so no fragment that
// has not hit the relief at its first sample ever leaves it: the frame never finishes), or a
// harmless comment appended.
#pragma once

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace plab::test {

// The loop header in shaders/techniques/march.glsl that the endless copy replaces.
inline constexpr const char* kMarchLoop = "for (int i = 0; i <= PLAB_MAX_STEPS_CAP; ++i) {";
inline constexpr const char* kEndlessMarchLoop = "for (int i = 0; i >= 0; i += 0) {";

inline std::string readFileText(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

// `text` with the march's loop made endless; throws when march.glsl no longer has that loop.
inline std::string endlessMarch(std::string text) {
    const size_t at = text.find(kMarchLoop);
    if (at == std::string::npos) throw std::runtime_error("march.glsl changed: update tests/shader_copies.h");
    return text.replace(at, std::char_traits<char>::length(kMarchLoop), kEndlessMarchLoop);
}

// `text` with the march's loop made endless only in the fragments right of window x = `x` (the
// index stops advancing there and the cap no longer ends it): a frame narrower than `x` finishes,
// a wider one never does. So a trial of a reduced frame alone cannot catch it.
inline std::string endlessMarchRightOf(std::string text, int x) {
    const size_t at = text.find(kMarchLoop);
    if (at == std::string::npos) throw std::runtime_error("march.glsl changed: update tests/shader_copies.h");
    const std::string right = "(gl_FragCoord.x > " + std::to_string(x) + ".0)";
    const std::string loop = "for (int i = 0; i <= PLAB_MAX_STEPS_CAP || " + right + "; i += " + right + " ? 0 : 1) {";
    return text.replace(at, std::char_traits<char>::length(kMarchLoop), loop);
}

// A fresh copy of the source tree's shaders/ at `dir` (replaced if there).
inline std::filesystem::path copyShaders(const std::filesystem::path& dir) {
    std::filesystem::remove_all(dir);
    std::filesystem::copy(std::filesystem::path(PLAB_SOURCE_DIR) / "shaders", dir,
                          std::filesystem::copy_options::recursive);
    return dir;
}

// A copy of shaders/ at `dir` whose march never ends.
inline std::filesystem::path copyShadersWithEndlessMarch(const std::filesystem::path& dir) {
    copyShaders(dir);
    const std::filesystem::path march = dir / "techniques" / "march.glsl";
    const std::string text = endlessMarch(readFileText(march));
    std::ofstream(march, std::ios::binary) << text;
    return dir;
}

}  // namespace plab::test
