// `plab export`'s shader (gl/shader_export.h): the renderer's variant of parallax.frag, expanded with
// the parameter block replaced by a constant, then rewritten line by line into plain GLSL 4.50 (or
// its Vulkan flavour, ExportTarget::Vulkan: set 0 bindings, one uniform block, varying locations).
//
// [SECTION] Literals
// [SECTION] Rewriting: #line markers, the variant's #if blocks, uniform defaults
// [SECTION] Header and assembly
#include "gl/shader_export.h"

#include <cctype>
#include <charconv>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <vector>

#include <fmt/format.h>
#include <glm/gtc/type_ptr.hpp>

#include "core/camera.h"
#include "core/effects.h"
#include "core/limits.h"
#include "core/max_pyramid.h"
#include "core/technique.h"
#include "core/technique_table.h"
#include "core/variant.h"
#include "gl/shader_source.h"

namespace plab {
namespace {

// ----------------------------------------------------------------------------------------------
// [SECTION] Literals
// ----------------------------------------------------------------------------------------------

// The shortest decimal that reads back as the same float, as a GLSL float literal ("0.08f", "1.0f",
// "1e-05f"): the exported constants are the renderer's values bit for bit.
std::string floatLiteral(float f) {
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, f);
    std::string s(buf, r.ptr);
    if (s.find_first_of(".e") == std::string::npos) s += ".0";
    return s + "f";
}
std::string vecLiteral(const glm::vec3& v) {
    return fmt::format("vec3({}, {}, {})", floatLiteral(v.x), floatLiteral(v.y), floatLiteral(v.z));
}
std::string matLiteral(const glm::mat4& m) {
    std::string s = "mat4(";
    const float* p = glm::value_ptr(m);  // column-major, as GLSL's constructor takes them
    for (int i = 0; i < 16; ++i) {
        if (i) s += ", ";
        s += floatLiteral(p[i]);
    }
    return s + ")";
}

// TechniqueParams' members by name (shaders/techniques/params.glsl); the constructor's argument
// order is read from the struct's declaration in the source, so a reordered or new member cannot
// be filled silently wrong: one without a value here is an error.
std::map<std::string, std::string> paramValues(const TechniqueParams& p) {
    return {{"heightScale", floatLiteral(p.heightScale)},
            {"referencePlane", floatLiteral(p.referencePlane)},
            {"minSteps", std::to_string(p.minSteps)},
            {"maxSteps", std::to_string(p.maxSteps)},
            {"refineSteps", std::to_string(p.refineSteps)},
            {"coneSteps", std::to_string(p.coneSteps)},
            {"distanceSteps", std::to_string(p.distanceSteps)},
            {"maxmipSteps", std::to_string(p.maxmipSteps)},
            {"mapWidth", std::to_string(p.mapWidth)},
            {"mapHeight", std::to_string(p.mapHeight)},
            {"wrapRepeat", std::to_string(p.wrapRepeat)},
            {"pyramidLevels", std::to_string(p.pyramidLevels)},
            {"distanceVoxel", vecLiteral(p.distanceVoxel)},
            {"distanceScale", floatLiteral(p.distanceScale)},
            {"pyramidMax", floatLiteral(p.pyramidMax)},
            {"stepCap", std::to_string(p.stepCap)},
            {"layersPerPx", std::to_string(p.layersPerPx)},
            {"maxmipLodPx", std::to_string(p.maxmipLodPx)},
            {"filterReads", std::to_string(p.filterReads)},
            {"heightLevels", std::to_string(p.heightLevels)},
            {"reserved1", std::to_string(p.reserved1)},
            {"reserved2", std::to_string(p.reserved2)}};
}

// The default of every plain uniform the fragment sources may declare: what Renderer::render sets
// for this preset (app/gl/renderer.cpp). A uniform not listed here is an export error.
std::map<std::string, std::string> uniformDefaults(const Preset& preset) {
    const glm::ivec2 size = preset.renderSize;
    const CameraFrame cam = cameraFrame(preset.camera, float(size.x) / float(size.y));
    const Light light = preset.light.value_or(Light{});
    const glm::vec3 lightDir =
        glm::length(light.direction) > 0.0f ? glm::normalize(light.direction) : glm::vec3(0.0f, 0.0f, 1.0f);
    return {{"uEyePosition", vecLiteral(cam.eye)},
            {"uViewToEye", vecLiteral(-cam.forward)},
            {"uOrthographic", preset.camera.projection == Projection::Orthographic ? "true" : "false"},
            {"uViewProjection", matLiteral(cam.viewProjection)},
            {"uLightDirection", vecLiteral(lightDir)},
            {"uLightColor", vecLiteral(light.color * light.intensity)},
            {"uAmbient", floatLiteral(light.ambient)},
            {"uShadowSteps", std::to_string(kShadowSteps)},
            {"uShadowSoftening", floatLiteral(kShadowSoftening)},
            {"uLodFadeStart", floatLiteral(kLodFadeStartMip)}};
}

// common/params_block.glsl's stand-in: the struct, then one constant of it.
constexpr std::string_view kParamsFile = "common/params_block.glsl";
constexpr std::string_view kParamsStructFile = "techniques/params.glsl";

// ----------------------------------------------------------------------------------------------
// [SECTION] Rewriting: #line markers, the variant's #if blocks, uniform defaults
// ----------------------------------------------------------------------------------------------

// Evaluates `#if NAME`, `#if NAME != N` and `#if NAME == N` over the variant's integer defines, so
// the exported text holds only the variant's branches (the renderer's compiler drops the same ones).
// A condition of any other form, or on another name, is kept as written with its whole block.
struct ConditionalResolver {
    std::map<std::string, long> values;
    struct Level {
        bool resolved;  // false: kept verbatim
        bool taken;     // resolved: whether the current branch is live
        bool parentLive;
    };
    std::vector<Level> stack;

    bool live() const { return stack.empty() || (stack.back().parentLive && (!stack.back().resolved || stack.back().taken)); }

    // One term: NAME, !NAME, NAME == N, NAME != N, defined(NAME), !defined(NAME), over the variant's
    // names.
    std::optional<bool> term(const std::string& cond) const {
        static const std::regex re(R"(^\s*([A-Za-z_][A-Za-z0-9_]*)\s*(?:(==|!=)\s*(-?\d+|[A-Za-z_][A-Za-z0-9_]*))?\s*$)");
        static const std::regex definedRe(R"(^\s*(!?)\s*defined\s*\(\s*([A-Za-z_][A-Za-z0-9_]*)\s*\)\s*$)");
        static const std::regex notRe(R"(^\s*!\s*([A-Za-z_][A-Za-z0-9_]*)\s*$)");
        std::smatch m;
        if (std::regex_match(cond, m, notRe)) {
            const auto it = values.find(m[1].str());
            if (it == values.end()) return std::nullopt;
            return it->second == 0;
        }
        if (std::regex_match(cond, m, definedRe)) {
            if (!values.count(m[2].str())) return std::nullopt;  // perhaps #defined in the source
            return m[1].str().empty();
        }
        if (!std::regex_match(cond, m, re)) return std::nullopt;
        const auto it = values.find(m[1].str());
        if (it == values.end()) return std::nullopt;
        if (!m[2].matched) return it->second != 0;
        long n = 0;
        if (!std::isalpha(static_cast<unsigned char>(m[3].str().front())) && m[3].str().front() != '_') {
            n = std::stol(m[3].str());
        } else {
            const auto named = values.find(m[3].str());  // a name #defined to a number above
            if (named == values.end()) return std::nullopt;
            n = named->second;
        }
        return m[2].str() == "==" ? it->second == n : it->second != n;
    }
    // Whether every enclosing block was resolved (nothing kept verbatim around this line).
    bool certain() const {
        for (const Level& l : stack)
            if (!l.resolved) return false;
        return true;
    }
    // `#define NAME N` on a line that certainly survives: NAME becomes a value conditions may name
    // (shaders/techniques/common.glsl's PLAB_TECH_*); the variant's own defines come first.
    // `#undef NAME` anywhere it may survive: NAME is no longer known (conditions on it are kept as
    // written), as is a name #defined again to anything but a number.
    void define(const std::string& line) {
        static const std::regex re(R"(^\s*#\s*define\s+([A-Za-z_][A-Za-z0-9_]*)\s+(-?\d+)\s*(//.*)?$)");
        static const std::regex other(R"(^\s*#\s*(?:define|undef)\s+([A-Za-z_][A-Za-z0-9_]*).*$)");
        std::smatch m;
        if (!live()) return;
        if (std::regex_match(line, m, re)) {
            if (certain() && !values.count(m[1].str())) values[m[1].str()] = std::stol(m[2].str());
            else if (!certain()) values.erase(m[1].str());
        } else if (std::regex_match(line, m, other)) {
            values.erase(m[1].str());
        }
    }
    // A term, or terms joined by || (shaders/techniques/dispatch.glsl); a trailing // comment.
    std::optional<bool> evaluate(std::string cond) const {
        if (const size_t c = cond.find("//"); c != std::string::npos) cond.resize(c);
        bool any = false;
        for (size_t start = 0;;) {
            const size_t bar = cond.find("||", start);
            const std::optional<bool> v = term(cond.substr(start, bar == std::string::npos ? std::string::npos : bar - start));
            if (!v) return std::nullopt;
            any = any || *v;
            if (bar == std::string::npos) return any;
            start = bar + 2;
        }
    }

    // Whether `line` is a directive this resolver consumed; `emit` is set to whether to keep it.
    bool directive(const std::string& line, bool& emit) {
        static const std::regex ifRe(R"(^\s*#\s*if\s+(.*)$)");
        static const std::regex otherIfRe(R"(^\s*#\s*if(n?def)\s+([A-Za-z_][A-Za-z0-9_]*).*$)");
        static const std::regex anyIfdefRe(R"(^\s*#\s*ifn?def\b.*$)");
        static const std::regex elseRe(R"(^\s*#\s*else\b.*$)");
        static const std::regex elifRe(R"(^\s*#\s*elif\b.*$)");
        static const std::regex endifRe(R"(^\s*#\s*endif\b.*$)");
        std::smatch m;
        const bool parent = live();
        if (std::regex_match(line, m, ifRe)) {
            const std::optional<bool> v = evaluate(m[1].str());
            stack.push_back({v.has_value(), v.value_or(true), parent});
            emit = parent && !v;
            return true;
        }
        if (std::regex_match(line, m, otherIfRe)) {
            // #ifdef / #ifndef NAME: resolved for a name known here (the variant's, or #defined to a
            // number above), kept as written otherwise.
            const bool known = values.count(m[2].str()) > 0;
            stack.push_back({known, known ? m[1].str() == "def" : true, parent});
            emit = parent && !known;
            return true;
        }
        if (std::regex_match(line, anyIfdefRe)) {  // an #ifdef of another form: kept as written
            stack.push_back({false, true, parent});
            emit = parent;
            return true;
        }
        if (stack.empty()) return false;
        Level& top = stack.back();
        if (std::regex_match(line, elseRe)) {
            if (top.resolved) top.taken = !top.taken;
            emit = top.parentLive && !top.resolved;
            return true;
        }
        if (std::regex_match(line, elifRe)) {
            if (top.resolved)
                throw ShaderSourceError("plab export: #elif after a variant condition is not supported: " + line);
            emit = top.parentLive;
            return true;
        }
        if (std::regex_match(line, endifRe)) {
            emit = top.parentLive && !top.resolved;
            stack.pop_back();
            return true;
        }
        return false;
    }
};

struct Rewritten {
    std::string text;
    std::vector<ExportedUniform> uniforms;  // in declaration order, for the header and the block
};

// The Vulkan flavour's one uniform block of the plain uniforms, at the first one's place (every
// later declaration follows it, so each use still comes after its declaration).
std::string uniformBlock(const std::vector<std::string>& members) {
    std::string b = fmt::format("layout(std140, set = 0, binding = {}) uniform PlabUniforms {{\n", kUniformBlockBinding);
    for (const auto& m : members) b += "    " + m + "\n";
    return b + "};\n";
}

Rewritten rewrite(const ExpandedSource& src, const std::map<std::string, long>& defineValues,
                  const std::map<std::string, std::string>& defaults, ExportTarget target) {
    static const std::regex lineRe(R"(^\s*#\s*line\s+(\d+)\s+(\d+)\s*$)");
    static const std::regex uniformRe(
        R"(^(\s*)uniform\s+(bool|int|uint|float|vec[234]|ivec[234]|mat[234])\s+([A-Za-z_][A-Za-z0-9_]*)\s*;(.*)$)");
    static const std::regex anyUniformRe(R"(^\s*(layout\s*\([^)]*\)\s*)?uniform\s+([A-Za-z_][A-Za-z0-9_]*)\b.*$)");
    static const std::regex uniformBlockRe(R"(^\s*(layout\s*\([^)]*\)\s*)?uniform\s+[A-Za-z_][A-Za-z0-9_]*\s*\{.*$)");
    static const std::regex bindingRe(R"(^(\s*)layout\s*\(\s*binding\s*=)");
    static const std::regex varyingRe(R"(^(\s*)in\s+(vec[234]|float)\s+([A-Za-z_][A-Za-z0-9_]*)\s*;(.*)$)");
    const bool vulkan = target == ExportTarget::Vulkan;
    std::vector<std::string> blockMembers;
    size_t blockAt = std::string::npos;  // where in out.text the block goes
    int nextLocation = 0;
    ConditionalResolver cond;
    cond.values = defineValues;
    Rewritten out;
    std::istringstream lines(src.text);
    std::string line;
    std::smatch m;
    bool blank = false;  // collapse the blank runs dropped blocks leave
    auto put = [&](const std::string& l) {
        const bool isBlank = l.find_first_not_of(" \t") == std::string::npos;
        if (isBlank && blank) return;
        blank = isBlank;
        out.text += l;
        out.text += '\n';
    };
    while (std::getline(lines, line)) {
        if (std::regex_match(line, m, lineRe)) {
            // plab's source-index markers: a file's first line becomes a comment naming it.
            const size_t index = std::stoul(m[2].str());
            if (m[1].str() == "1" && cond.live() && index < src.files.size() && index > 0)
                put("// ---- shaders/" + src.files[index] + " ----");
            continue;
        }
        bool emit = false;
        if (cond.directive(line, emit)) {
            if (emit) put(line);
            continue;
        }
        if (!cond.live()) continue;
        cond.define(line);
        if (std::regex_match(line, m, uniformRe)) {
            const auto it = defaults.find(m[3].str());
            if (it == defaults.end())
                throw ShaderSourceError(fmt::format(
                    "plab export: uniform {} {} has no default (add it to uniformDefaults in app/gl/shader_export.cpp)",
                    m[2].str(), m[3].str()));
            out.uniforms.push_back({m[2].str(), m[3].str(), it->second});
            if (vulkan) {
                if (blockAt == std::string::npos) blockAt = out.text.size();
                blockMembers.push_back(fmt::format("{} {};{}", m[2].str(), m[3].str(), m[4].str()));
                continue;
            }
            put(fmt::format("{}uniform {} {} = {};{}", m[1].str(), m[2].str(), m[3].str(), it->second, m[4].str()));
            continue;
        }
        if (vulkan && std::regex_match(line, m, varyingRe)) {
            put(fmt::format("{}layout(location = {}) in {} {};{}", m[1].str(), nextLocation++, m[2].str(), m[3].str(),
                            m[4].str()));
            continue;
        }
        if (std::regex_match(line, m, anyUniformRe)) {
            // Samplers and uniform blocks stay: the header lists their
            // bindings, the host binds them. Any other uniform needs a default.
            const std::string type = m[2].str();
            if (type.find("sampler") == std::string::npos && !std::regex_match(line, uniformBlockRe))
                throw ShaderSourceError("plab export: cannot give a default to: " + line);
            if (vulkan) {
                if (!std::regex_search(line, bindingRe))
                    throw ShaderSourceError("plab export: a Vulkan resource needs layout(binding = N): " + line);
                put(std::regex_replace(line, bindingRe, "$1layout(set = 0, binding =", std::regex_constants::format_first_only));
                continue;
            }
        }
        put(line);
    }
    if (!cond.stack.empty()) throw ShaderSourceError("plab export: unterminated #if in the expanded source");
    if (blockAt != std::string::npos) out.text.insert(blockAt, uniformBlock(blockMembers));
    return out;
}

// `const TechniqueParams uParams = TechniqueParams(...)`, the arguments in the struct's member order.
std::string paramsConstant(const std::string& structSource, const TechniqueParams& params) {
    static const std::regex memberRe(R"(^\s*(float|int|vec3)\s+([A-Za-z_][A-Za-z0-9_]*)\s*;.*$)");
    const std::map<std::string, std::string> values = paramValues(params);
    std::istringstream lines(structSource);
    std::string line, args, listing;
    std::smatch m;
    bool inStruct = false;
    while (std::getline(lines, line)) {
        if (line.find("struct TechniqueParams") != std::string::npos) inStruct = true;
        if (!inStruct) continue;
        if (line.find("};") != std::string::npos) break;
        if (!std::regex_match(line, m, memberRe)) continue;
        const auto it = values.find(m[2].str());
        if (it == values.end())
            throw ShaderSourceError("plab export: TechniqueParams member " + m[2].str() +
                                    " has no value (add it to paramValues in app/gl/shader_export.cpp)");
        if (!args.empty()) args += ",\n    ";
        args += it->second;
        listing += fmt::format("//   {} = {}\n", m[2].str(), it->second);
    }
    if (args.empty()) throw ShaderSourceError("plab export: no struct TechniqueParams in " + std::string(kParamsStructFile));
    return "// The technique parameters, baked in (the renderer's uniform block TechniqueParamsBlock):\n" + listing +
           "const TechniqueParams uParams = TechniqueParams(\n    " + args + ");\n";
}

std::string readStructSource(const std::string& shaderDir) {
    const ExpandedSource s = expandShader(shaderDir, std::string(kParamsStructFile), {});
    std::string text;
    std::istringstream lines(s.text);
    std::string line;
    while (std::getline(lines, line))
        if (line.rfind("#", 0) != 0) text += line + "\n";
    return text;
}

// ----------------------------------------------------------------------------------------------
// [SECTION] The function export: samplers as parameters
// ----------------------------------------------------------------------------------------------

// GLSL source as top-level function definitions: each one's name, where its parameter list's
// parentheses and its body's braces are. Comments and preprocessor lines are skipped.
struct FunctionSpan {
    std::string name;
    size_t paramOpen, paramClose, bodyOpen, bodyClose;  // body: npos for a prototype
    bool prototype() const { return bodyOpen == std::string::npos; }
};

bool identChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

// Past the comment or preprocessor line at `i`, or `i` itself when there is none.
size_t skipNonCode(const std::string& t, size_t i) {
    for (;;) {
        if (t.compare(i, 2, "//") == 0) {
            i = t.find('\n', i);
            if (i == std::string::npos) return t.size();
        } else if (t.compare(i, 2, "/*") == 0) {
            i = t.find("*/", i + 2);
            if (i == std::string::npos) return t.size();
            i += 2;
        } else if (i < t.size() && t[i] == '#' && (i == 0 || t.find_last_not_of(" \t", i - 1) == std::string::npos ||
                                                    t[t.find_last_not_of(" \t", i - 1)] == '\n')) {
            i = t.find('\n', i);
            if (i == std::string::npos) return t.size();
        } else {
            return i;
        }
    }
}

// The index of the bracket closing the one at `open` (same kind), comments skipped.
size_t matching(const std::string& t, size_t open) {
    const char o = t[open], c = o == '(' ? ')' : '}';
    int depth = 0;
    for (size_t i = open; i < t.size(); ++i) {
        i = skipNonCode(t, i);
        if (i >= t.size()) break;
        if (t[i] == o) ++depth;
        if (t[i] == c && --depth == 0) return i;
    }
    throw ShaderSourceError(std::string("plab export --function: unbalanced '") + o + "' in the expanded source");
}

std::vector<FunctionSpan> functionSpans(const std::string& t) {
    std::vector<FunctionSpan> out;
    size_t i = 0;
    std::string lastIdent;
    bool assignment = false;  // an '=' since the statement began (then `name(...)` is a call)
    while (i < t.size()) {
        i = skipNonCode(t, i);
        if (i >= t.size()) break;
        const char c = t[i];
        if (identChar(c)) {
            const size_t start = i;
            while (i < t.size() && identChar(t[i])) ++i;
            lastIdent = t.substr(start, i - start);
            continue;
        }
        if (c == '(') {
            const size_t close = matching(t, i);
            size_t next = close + 1;
            for (size_t before = std::string::npos; before != next;) {  // spaces, comments, # lines
                before = next;
                while (next < t.size() && std::isspace(static_cast<unsigned char>(t[next]))) ++next;
                next = skipNonCode(t, next);
            }
            if (next < t.size() && t[next] == '{') {
                const size_t end = matching(t, next);
                out.push_back({lastIdent, i, close, next, end});
                i = end + 1;
            } else {
                // `type name(...);` with no '=' before it in the statement: a prototype, which
                // gets the same parameters as its definition.
                if (next < t.size() && t[next] == ';' && !assignment && !lastIdent.empty())
                    out.push_back({lastIdent, i, close, std::string::npos, std::string::npos});
                i = close + 1;
            }
            lastIdent.clear();
            continue;
        }
        if (c == '{') {
            i = matching(t, i) + 1;  // a struct's or an initialiser's braces
            continue;
        }
        if (c == '=') assignment = true;
        if (c == ';') assignment = false;
        if (!std::isspace(static_cast<unsigned char>(c))) lastIdent.clear();
        ++i;
    }
    return out;
}

struct SamplerDecl {
    std::string type;
    std::string name;
    int binding;
};

// `plab export --function`: every function that reads a sampler, itself or through the functions
// it calls, takes that sampler as a parameter of the same name, first in its list, in binding
// order; every call passes it on; functions the export does not reach are dropped. The file-scope declarations go (OpenGl: the caller has its own
// textures and passes them), or are renamed plabHost_NAME for the host entry point of the Vulkan
// text, whose calls pass those (translate/export_formats.h removes the host again). GLSL into the
// same GLSL, by the definitions and calls found in the expanded source; the tests compile and run
// the result (tests/gl/export_test.cpp, tests/cli/export_formats_test.cpp).
std::string samplersAsParameters(const std::string& text, bool keepHost) {
    static const std::regex declRe(
        R"((^|\n)[ \t]*layout\s*\(\s*(?:set\s*=\s*\d+\s*,\s*)?binding\s*=\s*(\d+)\s*\)\s*uniform\s+((?:lowp|mediump|highp)\s+)?(\w*sampler\w+)\s+(\w+)\s*;[^\n]*)");
    std::vector<SamplerDecl> samplers;
    std::string t;
    {
        // Declarations out (or renamed for the host), noted with their bindings.
        size_t last = 0;
        for (std::sregex_iterator it(text.begin(), text.end(), declRe), end; it != end; ++it) {
            const std::smatch& m = *it;
            samplers.push_back({m[4].str(), m[5].str(), std::stoi(m[2].str())});
            t += text.substr(last, size_t(m.position(0)) - last);
            t += m[1].str();
            if (keepHost) {
                std::string line = m[0].str().substr(m[1].length());
                std::string spaced = " ";  // appended, not "literal" + string (GCC 12's -Wrestrict false positive)
                spaced += m[5].str();
                std::string renamed = "plabHost_";
                renamed += m[5].str();
                line.replace(line.find(spaced) + 1, m[5].length(), renamed);
                t += line;
            }  // else dropped: a parameter of the functions that read it
            last = size_t(m.position(0) + m.length(0));
        }
        t += text.substr(last);
    }
    std::sort(samplers.begin(), samplers.end(), [](const SamplerDecl& a, const SamplerDecl& b) { return a.binding < b.binding; });
    std::vector<FunctionSpan> fns, prototypes;
    for (const FunctionSpan& f : functionSpans(t)) (f.prototype() ? prototypes : fns).push_back(f);
    std::map<std::string, size_t> index;
    for (size_t k = 0; k < fns.size(); ++k) index[fns[k].name] = k;
    if (index.size() != fns.size()) throw ShaderSourceError("plab export --function: overloaded functions are not supported");

    // What each body names: samplers (whole words) and calls of defined functions, comments skipped.
    std::vector<std::set<size_t>> reads(fns.size()), calls(fns.size());
    std::vector<std::vector<std::pair<size_t, size_t>>> callSites(fns.size());  // (position after '(', callee)
    for (size_t k = 0; k < fns.size(); ++k) {
        for (size_t i = fns[k].bodyOpen; i < fns[k].bodyClose;) {
            i = skipNonCode(t, i);
            if (i >= fns[k].bodyClose) break;
            if (!identChar(t[i]) || (i > 0 && identChar(t[i - 1]))) {
                ++i;
                continue;
            }
            const size_t start = i;
            while (i < t.size() && identChar(t[i])) ++i;
            const std::string word = t.substr(start, i - start);
            for (size_t s = 0; s < samplers.size(); ++s)
                if (word == samplers[s].name) reads[k].insert(s);
            size_t j = i;
            while (j < t.size() && std::isspace(static_cast<unsigned char>(t[j]))) ++j;
            const auto callee = index.find(word);
            if (j < t.size() && t[j] == '(' && callee != index.end()) {
                calls[k].insert(callee->second);
                callSites[k].emplace_back(j + 1, callee->second);
            }
        }
    }
    for (bool changed = true; changed;) {  // reads through calls, to a fixed point
        changed = false;
        for (size_t k = 0; k < fns.size(); ++k)
            for (size_t c : calls[k])
                for (size_t s : reads[c]) changed = reads[k].insert(s).second || changed;
    }

    // What the export holds: the function, plabToTextureSpace (for the caller's E) and the host's
    // main, with what they call. The rest is dropped with the comment lines right above it.
    std::vector<bool> kept(fns.size(), false);
    std::vector<size_t> todo;
    for (const char* root : {"plabShiftedUv", "plabToTextureSpace", "main"})
        if (index.count(root)) todo.push_back(index.at(root));
    while (!todo.empty()) {
        const size_t k = todo.back();
        todo.pop_back();
        if (kept[k]) continue;
        kept[k] = true;
        for (size_t c : calls[k]) todo.push_back(c);
    }

    // Edits, applied from the end so earlier positions hold: erase `erase` characters at `at`, then
    // insert `text` there.
    struct Edit {
        size_t at;
        size_t erase;
        std::string text;
    };
    std::vector<Edit> edits;
    for (size_t k = 0; k < fns.size(); ++k) {
        if (kept[k]) continue;
        size_t start = t.rfind('\n', fns[k].paramOpen);
        start = start == std::string::npos ? 0 : start + 1;
        while (start > 0) {  // the comment lines above it (not a file's marker)
            const size_t prev = t.rfind('\n', start - 2);
            const size_t lineStart = prev == std::string::npos ? 0 : prev + 1;
            const size_t first = t.find_first_not_of(" \t", lineStart);
            if (t.compare(first, 2, "//") != 0 || t.compare(first, 15, "// ---- shaders") == 0) break;
            start = lineStart;
        }
        size_t end = fns[k].bodyClose + 1;
        if (end < t.size() && t[end] == '\n') ++end;
        edits.push_back({start, end - start, ""});
    }
    // The samplers first in a parameter list: `()` and `(void)` take them alone.
    auto addParams = [&](const FunctionSpan& f, const std::set<size_t>& which) {
        std::string params;
        for (size_t s : which) params += samplers[s].type + " " + samplers[s].name + ", ";
        const std::string inside = t.substr(f.paramOpen + 1, f.paramClose - f.paramOpen - 1);
        const size_t a = inside.find_first_not_of(" \t\n"), b = inside.find_last_not_of(" \t\n");
        const bool none = a == std::string::npos || inside.substr(a, b - a + 1) == "void";
        if (none) params.resize(params.size() - 2);
        edits.push_back({f.paramOpen + 1, none ? inside.size() : 0, params});
    };
    for (const FunctionSpan& p : prototypes) {
        const auto def = index.find(p.name);
        if (def != index.end() && kept[def->second] && !reads[def->second].empty()) addParams(p, reads[def->second]);
    }
    for (size_t k = 0; k < fns.size(); ++k) {
        if (!kept[k]) continue;
        const bool isMain = fns[k].name == "main";
        if (!reads[k].empty() && !isMain) addParams(fns[k], reads[k]);
        for (const auto& [at, callee] : callSites[k]) {
            if (reads[callee].empty()) continue;
            std::string args;
            for (size_t s : reads[callee]) args += (isMain ? "plabHost_" : "") + samplers[s].name + ", ";
            const size_t close = matching(t, at - 1);
            if (t.find_first_not_of(" \t\n", at) == close) args.resize(args.size() - 2);
            edits.push_back({at, 0, args});
        }
    }
    std::sort(edits.begin(), edits.end(), [](const Edit& a, const Edit& b) { return a.at > b.at; });
    for (const Edit& e : edits) t.replace(e.at, e.erase, e.text);
    return t;
}

// ----------------------------------------------------------------------------------------------
// [SECTION] Header and assembly
// ----------------------------------------------------------------------------------------------

// The textures a variant's technique reads, one comment line each (both headers).
std::string textureLines(const ExportInput& in, const ShaderVariant& variant) {
    const unsigned structures = findTechnique(variant.technique) ? findTechnique(variant.technique)->structures : 0u;
    std::string h;
    if ((structures & kNeedsMaxPyramid) && in.structures2D)
        h += fmt::format(
            "//   3 uMaxPyramid     sampler2D RG32F, {} texels wide (fewer when the pyramid has fewer nodes), nearest:\n"
            "//                     every level of the max pyramid\n"
            "//                     (core/max_pyramid.h; each node's (max, min)) as one flat array, level 0 first,\n"
            "//                     each level row-major, node i at texel (i % {}, i / {}), the last row padded\n",
            kPyramidRowTexels, kPyramidRowTexels, kPyramidRowTexels);
    else if (structures & kNeedsMaxPyramid)
        h += "//   3 uMaxPyramid     samplerBuffer: a GL_TEXTURE_BUFFER of RG32F holding every level of the max pyramid\n"
             "//                     (core/max_pyramid.h; each node's (max, min)) row-major, level 0 first, one level\n"
             "//                     after another (level k is ceil(cells / 2^k) a side; the shader derives the layout)\n";
    if (structures & kNeedsConeMap)
        h += "//   4 uConeMap        R32F, one cone ratio per patch cell, nearest (core/cone_map.h)\n";
    if (structures & kNeedsDistanceVolume)
        h += "//   5 uDistanceMap    R32F 3D, trilinear, s and t wrapped as the map, r clamped (core/distance_volume.h)\n";
    if (variant.filteredReads)
        h += "//   8 uHeightMips     R32F, the height map with its box-filtered mip chain (Parallax Lab core/heightmap.h\n"
             "//                     heightMipChain), trilinear: filter_reads reads it at the footprint's LOD\n";
    return h;
}

std::string header(const ExportInput& in, const ShaderVariant& variant, const EffectSelection& selection,
                   const std::vector<ExportedUniform>& uniforms) {
    const bool vulkan = in.target == ExportTarget::Vulkan;
    const Preset& p = in.preset;
    std::vector<std::string> kept;
    for (const EffectInfo& info : kEffectTable)
        if (selection.has(info.effect)) kept.emplace_back(info.name);
    if (selection.debug != DebugView::None) kept.emplace_back(debugViewName(selection.debug));
    std::string keptList;
    for (const auto& k : kept) keptList += (keptList.empty() ? "" : ", ") + k;
    const char* wrap = p.wrap == Wrap::Repeat ? "GL_REPEAT" : "GL_CLAMP_TO_EDGE";
    std::string h;
    h += vulkan ? "// Parallax Lab export (plab export, Vulkan GLSL 4.50: the source of --format spirv, hlsl, msl, glsl-es):\n"
                  "// one fragment shader, self-contained.\n"
                : "// Parallax Lab export (plab export, GLSL 4.50 core): one fragment shader, self-contained.\n";
    h += fmt::format("// Preset: {}\n// Technique: {}; effects kept: {} (variant key {:#07x}).\n", in.source,
                     techniqueName(variant.technique), keptList.empty() ? "none" : keptList, variant.key());
    h += "//\n// Conventions (Parallax Lab docs/design.md \"Units and spaces\"): texture space has u, v in texture\n"
         "// units (1.0 = one repeat of the map) and z out of the surface in the same units; the height map\n"
         "// h(u, v) is in [0, 1], 1 = highest, row 0 of the image is v = 0 (uploaded top row first); the\n"
         "// relief is z = heightScale * (h - referencePlane). The eye vector is taken to texture space by\n"
         "// M = [dP/du, dP/dv, n * sqrt(|dP/du| |dP/dv|)], so dP/du and dP/dv must be the unnormalised\n"
         "// derivatives of the world position along u and v.\n";
    h += "//\n// Inputs (varyings from your vertex stage, world space):\n"
         "//   in vec3 vWorldPos;  in vec3 vNormal;  in vec2 vUv;  in vec3 vDpdu;  in vec3 vDpdv;\n";
    h += "//\n// Outputs: location 0 vec4 oColor (sRGB-encoded: write to an RGBA8 target without GL_FRAMEBUFFER_SRGB,\n"
         "//   or a debug view's raw value); locations 1-3 are plab's float targets (technique uv and To, E and\n"
         "//   steps, fetches and iterations), which may be left unattached.\n";
    if (variant.has(Effect::DepthOffset)) h += "//   gl_FragDepth: the relief's depth (depth_offset), for a depth test GL_LESS.\n";
    h += fmt::format(
        "//\n// Texture bindings{} (2D and 3D textures {} in s and t, linear filtering unless noted):\n"
        "//   0 uHeightMap      R32F {}x{}, no mipmaps (the technique reads LOD 0)\n"
        "//   1 uAlbedo         RGB, linear colour, mipmapped (GL_LINEAR_MIPMAP_LINEAR; read with textureGrad)\n",
        vulkan ? " (descriptor set 0, combined image samplers)" : "", wrap, in.mapWidth, in.mapHeight);
    if (variant.has(Effect::Lighting) && variant.normalMap)
        h += fmt::format(
            "//   6 uNormalMap      RGB32F, the normal map decoded to unit texture-space normals (u, v, z) by its\n"
            "//                     convention (Parallax Lab core/normal_map.h decodeNormalMap; this preset's: {}),\n"
            "//                     no mipmaps (lighting reads LOD 0 at the technique's uv)\n",
            in.preset.normalMap ? normalConventionName(in.preset.normalMap->convention) : "opengl");
    else if (variant.has(Effect::Lighting))
        h += "//   2 uHeightGradient RG32F, the same size: (dh/du, dh/dv) per uv unit at each texel centre, central\n"
             "//                     differences (Parallax Lab core/generators.h heightGradient), no mipmaps\n";
    h += textureLines(in, variant);
    h += "//   Samplers the variant does not read (other bindings) need nothing bound.\n";
    if (vulkan)
        h += fmt::format(
            "//\n// Uniforms: the technique parameters are the constant uParams below (baked in); the others are the\n"
            "// std140 block PlabUniforms at set 0, binding {} (offsets: the export's JSON side file), to be filled\n"
            "// with these values, the preset's (camera at the preset's render size):\n",
            kUniformBlockBinding);
    else
        h += "//\n// Uniforms: none need setting. The technique parameters are the constant uParams below (baked in);\n"
             "// every other uniform has the preset's value as its default (camera at the preset's render size):\n";
    for (const auto& u : uniforms) h += fmt::format("//   {} {} = {}\n", u.type, u.name, u.value);
    h += "// Set uEyePosition / uViewToEye (and uViewProjection with depth_offset) when the camera moves.\n";
    return h;
}

// The export's variant: the preset's technique and kept effects, in the input's structures flavour.
struct ExportVariant {
    EffectSelection selection;
    ShaderVariant variant;
};
ExportVariant exportVariant(const ExportInput& in) {
    ExportVariant v{selectEffects(in.preset), {}};
    v.variant = variantFor(in.preset.technique, v.selection);
    v.variant.structures2D = in.structures2D;
    v.variant.pow2Repeat = pow2RepeatWalk(in.preset.technique.kind, in.params);
    return v;
}

}  // namespace

std::string functionHeader(const ExportInput& in, const std::string& language, const std::string& code) {
    // The definition's line: the first line not a comment that names plabShiftedUv( and whose
    // parameter list a '{' follows (on that line in plab's source, on the next in SPIRV-Cross's).
    static const std::regex definition(R"((^|\n)([^\n/][^\n]*\bplabShiftedUv\([^\n]*\))\s*\{)");
    std::smatch m;
    if (!std::regex_search(code, m, definition))
        throw ShaderSourceError("plab export --function: no definition of plabShiftedUv in the " + language + " text");
    const std::string signature = m[2].str();
    const auto [selection, variant] = exportVariant(in);
    const bool depth = variant.has(Effect::DepthOffset);
    const char* wrap = in.preset.wrap == Wrap::Repeat ? "repeat" : "clamp to edge";
    std::string h = fmt::format(
        "// Parallax Lab export (plab export --function, {}): the preset's technique as one function for\n"
        "// your own material. Preset: {}; technique: {} (variant key {:#07x}); parameters baked in (uParams).\n",
        language, in.source, techniqueName(variant.technique), variant.key());
    h += "//\n//   " + signature + "\n";
    if (language.rfind("MSL", 0) == 0)
        h += "//\n// MSL has no mutable globals: SPIRV-Cross passes plab's three private variables (plabFetchCount,\n"
             "// plabIterationCount: counters; plabHeightLod: set inside) as thread references: pass locals.\n";
    h += "//\n// returns the uv to shade with (read albedo, normals, roughness there), where the eye ray meets the relief.\n"
         "//   To         the interpolated uv, texture units (1.0 = one repeat of the height map).\n"
         "//   E          the vector toward the eye in texture space: (u, v, z), u and v along the uv axes, z out of\n"
         "//              the surface in uv units; any length (normalised inside). From world space with\n"
         "//              E = plabToTextureSpace(dPdu, dPdv, normal, toEye) (in this file): dPdu, dPdv the\n"
         "//              unnormalised derivatives of the world position along u and v (not a unit tangent frame).\n"
         "//   footprint  (dFdx(To), dFdy(To)) (HLSL/MSL: ddx/ddy, dfdx/dfdy), uv per screen pixel, taken in uniform\n"
         "//              control flow; read only by the footprint limits (layers_per_px, maxmip_lod_px,\n"
         "//              filter_reads); pass zero to turn them off.\n";
    if (depth)
        h += "//   hitHeight  the hit's height z = heightScale * (h(uv) - referencePlane) above the polygon, uv units.\n"
             "//              For depth: the hit's world position is P + toEyeT * (hitHeight / E.z) with toEyeT =\n"
             "//              dPdu * E.x + dPdv * E.y + normalize(n) * sqrt(|dPdu| |dPdv|) * E.z; project it.\n";
    if (variant.technique == TechniqueKind::Flat && !depth) {
        h += "//\n// Textures it reads: none (flat returns To).\n";
    } else {
        h += fmt::format(
            "//\n// Textures it reads, its first parameters{} (plab's binding, for --data's manifest):\n"
            "//   0 uHeightMap      R32F {}x{}, {} in u and v, bilinear, no mipmaps (read at LOD 0); h in [0, 1],\n"
            "//                     1 = highest, image row 0 at v = 0\n",
            language.rfind("HLSL", 0) == 0 ? " (each a Texture and its SamplerState)" : "", in.mapWidth, in.mapHeight, wrap);
        h += textureLines(in, variant);
        h += "// plab export --data DIR writes each of them, with a manifest of bindings, formats and sizes.\n";
    }
    std::vector<std::string> others;
    for (const EffectInfo& info : kEffectTable)
        if (selection.has(info.effect) && info.effect != Effect::DepthOffset) others.emplace_back(info.name);
    if (!others.empty()) {
        std::string list;
        for (const auto& o : others) list += (list.empty() ? "" : ", ") + o;
        h += fmt::format("// The preset's other effects ({}) are your material's: this function is the technique only.\n", list);
    }
    return h;
}

ExportInput exportInputFor(const Preset& preset, const HeightMap& heightMap, std::string source) {
    ExportInput in;
    in.preset = preset;
    const TechniqueSettings& t = preset.technique;
    in.params = techniqueParams(t, heightMap, preset.wrap, techniqueResources(t, heightMap, preset.wrap));
    in.mapWidth = heightMap.width();
    in.mapHeight = heightMap.height();
    in.source = std::move(source);
    return in;
}

std::string exportFragmentShader(const std::string& shaderDir, const ExportInput& input) {
    return exportShader(shaderDir, input).text;
}

ExportedShader exportShader(const std::string& shaderDir, const ExportInput& input) {
    const auto [selection, variant] = exportVariant(input);
    // The block's file becomes the struct (included as before) and one constant of it.
    const SourceOverrides overrides{
        {std::string(kParamsFile), "#include \"" + std::string(kParamsStructFile) + "\"\n\n" +
                                       paramsConstant(readStructSource(shaderDir), input.params)}};
    std::vector<std::pair<std::string, std::string>> defines = variant.defines();
    if (input.function) defines.emplace_back("PLAB_EXPORT_HOST", input.target == ExportTarget::Vulkan ? "1" : "0");
    const ExpandedSource src =
        expandShader(shaderDir, input.function ? "export_function.frag" : "parallax.frag", defines, overrides);

    std::map<std::string, long> values;
    for (const auto& [name, value] : defines) {
        long n = 0;
        const auto r = std::from_chars(value.data(), value.data() + value.size(), n);
        if (r.ec == std::errc() && r.ptr == value.data() + value.size()) values[name] = n;
    }
    Rewritten body = rewrite(src, values, uniformDefaults(input.preset), input.target);
    if (input.function) body.text = samplersAsParameters(body.text, input.target == ExportTarget::Vulkan);

    // #version first, then the header, then the rest (the define preamble included). A GLSL
    // function export is a chunk for the includer's shader: no #version of its own.
    const size_t firstLine = body.text.find('\n');
    if (input.function && input.target == ExportTarget::OpenGl) {
        const std::string chunk = body.text.substr(firstLine + 1);
        return {functionHeader(input, "GLSL 4.50: include it after your #version 450", chunk) + chunk, body.uniforms};
    }
    if (input.function) return {body.text, body.uniforms};  // compiled, translated, then given its header
    return {body.text.substr(0, firstLine + 1) + header(input, variant, selection, body.uniforms) +
                body.text.substr(firstLine + 1),
            body.uniforms};
}

}  // namespace plab
