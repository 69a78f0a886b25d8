// `plab variants PRESET [--source]`: which effects the preset's scene keeps and which it drops (with
// the rule's reason), the normal map lighting reads (if any), the variant's define preamble and
// packed key; `--source` prints the expanded
// fragment shader instead of the defines. Needs no GL context (maxmip's presets load their map:
// the variant's walk depends on its size).
#include <fmt/format.h>

#include "cli/common.h"
#include "core/variant.h"
#include "gl/shader_source.h"
#include "io/preset_io.h"
#include "io/scene_io.h"

namespace plab::cli {

namespace {
struct VariantsOptions {
    std::string preset;
    bool source = false;
};

std::string joinedOrNone(const std::vector<std::string>& names) {
    std::string s;
    for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
    return s.empty() ? "(none)" : s;
}

int runVariants(const VariantsOptions& o, const GlobalOptions& global) {
    const Preset preset = loadPreset(o.preset);
    const EffectSelection selection = selectEffects(preset);
    ShaderVariant variant = variantFor(preset.technique, selection);
    // maxmip's walk depends on the map's size (PLAB_POW2_REPEAT, core/variant.h bit 20): load it,
    // so the key printed is the one the renderer draws with.
    if (variant.technique == TechniqueKind::Maxmip) {
        const LoadedScene scene = loadScene(o.preset);
        variant.pow2Repeat =
            pow2RepeatWalk(variant.technique, scene.preset.wrap, scene.heightMap.width(), scene.heightMap.height());
    }
    if (o.source) {
        fmt::print("{}", expandShader(findShaderDir(global.shaders), "parallax.frag", variant.defines()).text);
        return kExitOk;
    }
    std::vector<std::string> kept;
    for (const EffectInfo& info : kEffectTable)
        if (selection.has(info.effect)) kept.emplace_back(info.name);
    if (selection.debug != DebugView::None) kept.emplace_back(debugViewName(selection.debug));
    fmt::print("preset: {}\n", o.preset);
    fmt::print("technique: {}\n", techniqueName(variant.technique));
    fmt::print("requested: {}\n", joinedOrNone(preset.effects));
    fmt::print("kept: {}\n", joinedOrNone(kept));
    if (selection.dropped.empty()) fmt::print("dropped: (none)\n");
    for (const DroppedEffect& d : selection.dropped) fmt::print("dropped: {}: {}\n", d.name, d.reason);
    if (!preset.normalMap)
        fmt::print("normal_map: (none): lighting uses the height gradient\n");
    else if (variant.normalMap)
        fmt::print("normal_map: {} ({}): read by lighting\n", preset.normalMap->file,
                   normalConventionName(preset.normalMap->convention));
    fmt::print("defines:\n");
    for (const auto& [name, value] : variant.defines()) fmt::print("  #define {} {}\n", name, value);
    fmt::print("key: {:#07x}\n", variant.key());
    return kExitOk;
}
}  // namespace

void registerVariants(CLI::App& app, const GlobalOptions& global, int& exitCode) {
    auto opts = std::make_shared<VariantsOptions>();
    CLI::App* sub = app.add_subcommand("variants", "Effects a preset keeps and drops (and why), its defines and variant key");
    sub->add_option("preset", opts->preset, "Preset JSON file")->required();
    sub->add_flag("--source", opts->source, "Print the expanded fragment shader source of the variant");
    sub->callback([opts, &global, &exitCode] { exitCode = runVariants(*opts, global); });
}

}  // namespace plab::cli
