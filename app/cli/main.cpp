// plab: the command line. The only place that wires core, io, gl and platform together; each
// command lives in its own cmd_*.cpp. Errors: one line on stderr; exit 2 for bad input.
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "cli/common.h"
#include "core/error.h"

int main(int argc, char** argv) {
    using namespace plab::cli;
    CLI::App app{"Parallax Lab: a shader playground and reference for parallax mapping techniques", "plab"};
    app.require_subcommand(0, 1);
    GlobalOptions global;
    app.add_option("--shaders", global.shaders, "Shader directory (default: $PLAB_SHADERS, the source tree's)");
    app.add_option_function<std::string>(
           "--gl", [&global](const std::string& name) { global.gl = *plab::glBackendFromName(name); },
           "Headless GL for render, replay, probe, bench, tune: osmesa (default, Mesa's llvmpipe: the same "
           "results on any machine) or egl (no window; a GPU's driver where there is one)")
        ->check(CLI::IsMember({"osmesa", "egl"}))
        ->type_name("osmesa|egl");
    int exitCode = kExitOk;
    registerEdit(app, global, exitCode);
    registerRender(app, global, exitCode);
    registerReplay(app, global, exitCode);
    registerProbe(app, global, exitCode);
    registerBench(app, global, exitCode);
    registerVariants(app, global, exitCode);
    registerTune(app, global, exitCode);
    registerSchema(app, global, exitCode);
    registerExport(app, global, exitCode);
    registerTrialServer(app, global, exitCode);
    app.footer(techniqueHelp());  // after the commands, which would otherwise inherit it
    try {
        // `plab [PRESET] [options]` is `plab edit [PRESET] [options]`.
        std::vector<std::string> args(argv + 1, argv + argc);
        const bool help = !args.empty() && (args[0] == "-h" || args[0] == "--help");
        const std::vector<std::string> commands{"edit", "render", "replay", "probe", "bench", "variants", "tune", "schema", "export", "trial-server"};
        const bool named = !args.empty() && std::find(commands.begin(), commands.end(), args[0]) != commands.end();
        const bool global = !args.empty() && (args[0].rfind("--shaders", 0) == 0 || args[0].rfind("--gl", 0) == 0);
        if (!help && !named && !global) args.insert(args.begin(), "edit");
        std::reverse(args.begin(), args.end());  // CLI11 takes the vector last-argument-first
        app.parse(args);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        fmt::print(stderr, "plab: {}\n", e.what());
        return kExitBadInput;
    } catch (const plab::Error& e) {
        // Every layer's error (core/error.h): its kind is the exit code; a message that does not
        // name its file or option gets the program's name.
        fmt::print(stderr, "{}{}\n", e.namesItsSubject ? "" : "plab: ", e.what());
        return e.kind == plab::ErrorKind::BadInput ? kExitBadInput : kExitFailure;
    } catch (const std::exception& e) {
        // Anything else, the platform layer's ContextError among them (it stays outside core):
        // a failure, named by the program.
        fmt::print(stderr, "plab: {}\n", e.what());
        return kExitFailure;
    }
    return exitCode;
}
