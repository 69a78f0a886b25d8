// `plab [edit] [PRESET] [--frames N] [--screenshot FILE]`: the live editor. This build has no
// editor yet (issue 7): it says so, and what to run instead, and exits non-zero.
#include <cstdlib>

#include <fmt/format.h>

#include "cli/common.h"

namespace plab::cli {

namespace {
struct EditOptions {
    std::string preset;
    int frames = 0;
    std::string screenshot;
};
}  // namespace

void registerEdit(CLI::App& app, const GlobalOptions&, int& exitCode) {
    auto opts = std::make_shared<EditOptions>();
    CLI::App* sub = app.add_subcommand("edit", "The live editor (GLFW window; needs a display)");
    sub->add_option("preset", opts->preset, "Preset to open (default: presets/default.json)");
    sub->add_option("--frames", opts->frames, "Exit after N frames");
    sub->add_option("--screenshot", opts->screenshot, "Save the last frame to this PNG");
    sub->callback([opts, &exitCode] {
        const char* display = std::getenv("DISPLAY");
        if (!display || !*display)
            fmt::print(stderr, "plab edit: no display (DISPLAY is unset); use `plab render PRESET -o OUT.png`\n");
        else
            fmt::print(stderr, "plab edit: the live editor is not part of this build yet; use `plab render`\n");
        exitCode = kExitFailure;
    });
}

}  // namespace plab::cli
