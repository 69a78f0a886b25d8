// `plab schema [-o FILE]`: the JSON Schema (draft 2020-12) of the preset format, generated from the
// preset reader's key table (io/preset_keys.h); stdout, or FILE written atomically. The shipped
// docs/preset.schema.json is this command's output (tests/io checks it is current).
#include <fmt/format.h>

#include "cli/common.h"
#include "io/atomic_file.h"
#include "io/preset_keys.h"

namespace plab::cli {

void registerSchema(CLI::App& app, const GlobalOptions& /*global*/, int& exitCode) {
    auto out = std::make_shared<std::string>();
    CLI::App* sub = app.add_subcommand("schema", "Print (or -o write) the presets' JSON Schema, docs/preset.schema.json");
    sub->add_option("-o,--output", *out, "Write the schema to FILE instead of stdout");
    sub->callback([out, &exitCode] {
        const std::string text = presetSchemaText();
        if (out->empty())
            fmt::print("{}", text);
        else
            writeFileAtomically(*out, text);
        exitCode = kExitOk;
    });
}

}  // namespace plab::cli
