// translate/export_formats.h: the formats' table and the export in each.
#include "translate/export_formats.h"

#include <regex>

#include <fmt/format.h>

#include "core/technique.h"

namespace plab {

const ExportFormatInfo* findExportFormat(std::string_view name) {
    for (const ExportFormatInfo& f : kExportFormats)
        if (name == f.name) return &f;
    return nullptr;
}

std::string exportFormatNames() {
    std::string s;
    for (const ExportFormatInfo& f : kExportFormats) {
        if (!s.empty()) s += ", ";
        s += f.name;
    }
    return s;
}

namespace {

// A GLSL literal of the exporter ("vec3(0.5f, 1.0f, 2.0f)", "true", "16", "mat4(...)": column-major)
// as JSON: a bool, a number, or the constructor's numbers in order.
nlohmann::ordered_json literalJson(const std::string& literal) {
    if (literal == "true") return true;
    if (literal == "false") return false;
    static const std::regex number(R"([-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?)");
    const std::string args = literal.find('(') != std::string::npos ? literal.substr(literal.find('(')) : literal;
    nlohmann::ordered_json values = nlohmann::ordered_json::array();
    for (std::sregex_iterator it(args.begin(), args.end(), number), end; it != end; ++it) {
        const std::string n = it->str();
        if (n.find_first_of(".eE") == std::string::npos)
            values.push_back(std::stoll(n));
        else
            values.push_back(std::stod(n));
    }
    return values.size() == 1 ? values[0] : values;
}

// SPIR-V's words as the file holds them: little-endian (what every SPIR-V consumer here reads).
std::string spirvBytes(const std::vector<uint32_t>& words) {
    std::string bytes;
    bytes.reserve(words.size() * 4);
    for (uint32_t w : words)
        for (int b = 0; b < 4; ++b) bytes += char((w >> (8 * b)) & 0xffu);
    return bytes;
}

// A short header for SPIRV-Cross's text: what it is and where the interface is listed. GLSL ES
// needs #version first.
std::string withHeader(const std::string& text, const ExportInput& input, const ExportFormatInfo& format) {
    const std::string header = fmt::format(
        "// Parallax Lab export (plab export --format {}): {}, translated by SPIRV-Cross from the SPIR-V\n"
        "// of --format spirv. Preset: {}; technique: {}. Bindings, inputs, outputs and the members and values\n"
        "// of the uniform block PlabUniforms (instance `plab`{}): the side file (this file's name + .json).\n",
        format.name, format.description, input.source, techniqueName(input.preset.technique.sanitized().kind),
        format.format == ExportFormat::GlslEs ? "; here one struct uniform, set member by member" : "");
    if (text.rfind("#version", 0) == 0) {
        const size_t eol = text.find('\n');
        return text.substr(0, eol + 1) + header + text.substr(eol + 1);
    }
    return header + text;
}

// What a format has no equivalent of, by the GLSL name the variant would use. The exporter picks
// a variant without them where there is one (glsl-es: PLAB_STRUCTURES_2D); what is still there is
// refused, naming the feature, before any compiler runs (a shader directory of one's own can
// bring them back).
struct MissingFeature {
    ExportFormat format;
    const char* word;     // as a whole word in the variant's code (comments stripped)
    const char* feature;  // for the message
};
constexpr MissingFeature kMissingFeatures[] = {
    {ExportFormat::GlslEs, "samplerBuffer", "buffer textures (samplerBuffer)"},
    {ExportFormat::GlslEs, "textureGather", "textureGather"},
    {ExportFormat::GlslEs, "textureQueryLod", "textureQueryLod"},
    {ExportFormat::GlslEs, "imageLoad", "image load/store"},
};

std::string withoutComments(const std::string& text) {
    std::string out;
    out.reserve(text.size());
    for (size_t i = 0; i < text.size(); ++i) {
        if (text.compare(i, 2, "//") == 0) {
            i = text.find('\n', i);
            if (i == std::string::npos) break;
        } else if (text.compare(i, 2, "/*") == 0) {
            i = text.find("*/", i + 2);
            if (i == std::string::npos) break;
            ++i;
            out += ' ';
            continue;
        }
        out += text[i];
    }
    return out;
}

void refuseMissingFeatures(const std::string& text, const ExportInput& input, const ExportFormatInfo& format) {
    const std::string code = withoutComments(text);
    for (const MissingFeature& m : kMissingFeatures) {
        if (m.format != format.format) continue;
        if (std::regex_search(code, std::regex(std::string("\\b") + m.word + "\\b")))
            throw TranslateError(fmt::format("--format {}: the {} variant uses {}, which {} does not have", format.name,
                                             techniqueName(input.preset.technique.sanitized().kind), m.feature,
                                             format.description));
    }
}

// The header's name of each language (gl/shader_export.h functionHeader).
const char* functionLanguage(ExportFormat f) {
    switch (f) {
        case ExportFormat::Glsl: return "GLSL 4.50";
        case ExportFormat::GlslEs: return "GLSL ES 3.00: include it after your #version 300 es";
        case ExportFormat::Hlsl: return "HLSL Shader Model 5.0";
        case ExportFormat::Msl: return "MSL 2.1";
        case ExportFormat::Spirv: break;
    }
    return "?";
}

// The export of `input` in the format's flavour (its target and structures variant) and, for
// every format but glsl, its SPIR-V (after the check for features the format lacks).
struct Compiled {
    ExportedShader shader;
    std::vector<uint32_t> spirv;
};
Compiled compiledFor(const std::string& shaderDir, ExportInput& input, const ExportFormatInfo& format) {
    input.target = format.format == ExportFormat::Glsl ? ExportTarget::OpenGl : ExportTarget::Vulkan;
    input.structures2D = format.structures2D;
    Compiled c{exportShader(shaderDir, input), {}};
    if (format.format == ExportFormat::Glsl) return c;
    refuseMissingFeatures(c.shader.text, input, format);
    c.spirv = compileVulkanFragment(c.shader.text);
    return c;
}

}  // namespace

std::string removeHostEntryPoint(const std::string& text) {
    static const std::regex host(
        R"(plabHost|\b(SPIRV_Cross_Input|SPIRV_Cross_Output|frag_main|main0|main0_in|main0_out)\b|\bmain\s*\()");
    std::string out;
    size_t i = 0;
    const size_t n = text.size();
    while (i < n) {
        // One top-level item: a preprocessor line, or text up to a ';' at depth 0 or the '}' that
        // closes its outermost brace (with the ';' after it, if any).
        size_t start = i;
        size_t end = i;
        const size_t firstChar = text.find_first_not_of(" \t\r\n", i);
        if (firstChar == std::string::npos) break;
        if (text[firstChar] == '#') {
            end = text.find('\n', firstChar);
            end = end == std::string::npos ? n : end + 1;
        } else {
            int depth = 0;
            for (end = firstChar; end < n; ++end) {
                const char c = text[end];
                if (c == '{') ++depth;
                if (c == '}' && --depth == 0) {
                    const size_t next = text.find_first_not_of(" \t\r\n", end + 1);
                    end = next != std::string::npos && text[next] == ';' ? next + 1 : end + 1;
                    break;
                }
                if (c == ';' && depth == 0) {
                    ++end;
                    break;
                }
            }
            if (end < n && text[end] == '\n') ++end;
        }
        i = end;
        const std::string item = text.substr(start, end - start);
        if (std::regex_search(item, host) || item.find("#version") != std::string::npos) continue;
        out += item;
    }
    // Blank runs the removed items leave, to one blank line.
    static const std::regex blanks("\n{3,}");
    return std::regex_replace(out, blanks, "\n\n");
}

FormatOutput exportFunctionInFormat(const std::string& shaderDir, ExportInput input, const ExportFormatInfo& format) {
    if (format.format == ExportFormat::Spirv)
        throw TranslateError("--function --format spirv: SPIR-V has no free function (export the whole shader with "
                             "--format spirv, or the function as glsl, glsl-es, hlsl or msl)");
    input.function = true;
    const Compiled c = compiledFor(shaderDir, input, format);
    if (format.format == ExportFormat::Glsl) return {c.shader.text, std::nullopt};
    const std::string text = removeHostEntryPoint(crossCompile(c.spirv, *format.cross, {{"TechniqueParams", "uParams"}}));
    return {functionHeader(input, functionLanguage(format.format), text) + text, std::nullopt};
}

nlohmann::ordered_json layoutJson(const std::vector<uint32_t>& spirv, const ExportedShader& shader, const ExportInput& input,
                          const ExportFormatInfo& format) {
    nlohmann::ordered_json j;
    j["plab_export_layout"] = 1;
    j["format"] = format.name;
    j["preset"] = input.source;
    j["technique"] = techniqueName(input.preset.technique.sanitized().kind);
    j["stage"] = "fragment";
    j["entry_point"] = "main";
    j["spirv"] = {{"version", "1.0"}, {"client", "vulkan1.0"}};
    const nlohmann::ordered_json reflected = reflectInterface(spirv);
    for (const auto& [key, value] : reflected.items()) j[key] = value;
    for (auto& block : j["uniform_blocks"])
        for (auto& member : block["members"])
            for (const ExportedUniform& u : shader.uniforms)
                if (u.name == member["name"].get<std::string>()) member["default"] = literalJson(u.value);
    return j;
}

FormatOutput exportInFormat(const std::string& shaderDir, ExportInput input, const ExportFormatInfo& format) {
    const Compiled c = compiledFor(shaderDir, input, format);
    if (format.format == ExportFormat::Glsl) return {c.shader.text, std::nullopt};
    const std::vector<uint32_t>& spirv = c.spirv;
    const std::string layout = layoutJson(spirv, c.shader, input, format).dump(2) + "\n";
    if (format.format == ExportFormat::Spirv) return {spirvBytes(spirv), layout};
    // The baked parameter block keeps its name (gl/shader_export.cpp paramsConstant).
    return {withHeader(crossCompile(spirv, *format.cross, {{"TechniqueParams", "uParams"}}), input, format), layout};
}

}  // namespace plab
