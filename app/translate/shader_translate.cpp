// translate/shader_translate.h: glslang (GLSL -> SPIR-V, and the GLSL ES / HLSL front-end checks)
// and SPIRV-Cross (SPIR-V -> GLSL ES, HLSL, MSL; reflection), through their C++ APIs.
//
// [SECTION] glslang
// [SECTION] SPIRV-Cross: targets
// [SECTION] SPIRV-Cross: reflection
#include "translate/shader_translate.h"

#include <mutex>
#include <sstream>

#include <fmt/format.h>
#include <glslang/Public/ResourceLimits.h>
#include <glslang/Public/ShaderLang.h>
#include <glslang/SPIRV/GlslangToSpv.h>
#include <spirv_cross/spirv_glsl.hpp>
#include <spirv_cross/spirv_hlsl.hpp>
#include <spirv_cross/spirv_msl.hpp>
#include <spirv_cross/spirv_parser.hpp>

namespace plab {
namespace {

// ----------------------------------------------------------------------------------------------
// [SECTION] glslang
// ----------------------------------------------------------------------------------------------

// glslang's process-wide tables; its parser is not re-entrant, so calls are serialised.
std::mutex& glslangMutex() {
    static std::mutex m;
    static const bool initialised = glslang::InitializeProcess();
    (void)initialised;
    return m;
}

// The log's first "ERROR:" line (a one-line message), else its first non-empty line.
std::string firstError(const std::string& log) {
    std::istringstream lines(log);
    std::string line, first;
    while (std::getline(lines, line)) {
        if (line.rfind("ERROR:", 0) == 0) return line;
        if (first.empty() && line.find_first_not_of(" \t") != std::string::npos) first = line;
    }
    return first.empty() ? "unknown error" : first;
}

struct Parsed {
    std::unique_ptr<glslang::TShader> shader;
    std::unique_ptr<glslang::TProgram> program;
    std::string log;  // empty when it parsed and linked
};

Parsed parse(const std::string& text, glslang::EShSource source, bool vulkan) {
    Parsed p;
    p.shader = std::make_unique<glslang::TShader>(EShLangFragment);
    const char* str = text.c_str();
    p.shader->setStrings(&str, 1);
    p.shader->setEntryPoint("main");
    int messages = EShMsgDefault;
    if (vulkan) {
        p.shader->setEnvInput(source, EShLangFragment, glslang::EShClientVulkan, 100);
        p.shader->setEnvClient(glslang::EShClientVulkan, glslang::EShTargetVulkan_1_0);
        p.shader->setEnvTarget(glslang::EShTargetSpv, glslang::EShTargetSpv_1_0);
        messages |= EShMsgSpvRules | EShMsgVulkanRules;
    }
    if (source == glslang::EShSourceHlsl) messages |= EShMsgReadHlsl;
    if (!p.shader->parse(GetDefaultResources(), 100, false, EShMessages(messages))) {
        p.log = p.shader->getInfoLog();
        return p;
    }
    p.program = std::make_unique<glslang::TProgram>();
    p.program->addShader(p.shader.get());
    if (!p.program->link(EShMessages(messages))) p.log = std::string(p.program->getInfoLog()) + p.shader->getInfoLog();
    return p;
}

std::vector<uint32_t> toSpirv(const Parsed& p) {
    std::vector<unsigned int> words;
    spv::SpvBuildLogger logger;
    glslang::SpvOptions options;
    options.generateDebugInfo = false;
    options.disableOptimizer = true;  // keeps every OpName: the names the other targets show
    options.validate = false;         // spirv-val checks it (tests/cli/export_formats_test.cpp)
    glslang::GlslangToSpv(*p.program->getIntermediate(EShLangFragment), words, &logger, &options);
    const std::string messages = logger.getAllMessages();
    if (words.empty() || messages.find("error") != std::string::npos)
        throw TranslateError("spirv: glslang: " + firstError(messages));
    return {words.begin(), words.end()};
}

// ----------------------------------------------------------------------------------------------
// [SECTION] SPIRV-Cross: targets
// ----------------------------------------------------------------------------------------------

const char* targetName(CrossTarget t) {
    switch (t) {
        case CrossTarget::GlslEs300: return "glsl-es";
        case CrossTarget::Hlsl50: return "hlsl";
        case CrossTarget::Msl21: return "msl";
    }
    return "?";
}

// The one unnamed variable of the source, the uniform block's instance, gets a readable name in
// place of SPIRV-Cross's `_ID`.
void nameBlocks(spirv_cross::Compiler& c) {
    const spirv_cross::ShaderResources r = c.get_shader_resources();
    for (const auto& list : {r.uniform_buffers, r.push_constant_buffers})
        for (const spirv_cross::Resource& b : list)
            if (c.get_name(b.id).empty()) c.set_name(b.id, "plab");
}

// The parsed module with the named constants' names set (crossCompile).
spirv_cross::ParsedIR parsedWithNames(const std::vector<uint32_t>& spirv,
                                      const std::map<std::string, std::string>& constantNames) {
    spirv_cross::Parser parser(spirv);
    parser.parse();
    spirv_cross::ParsedIR ir = std::move(parser.get_parsed_ir());
    std::vector<std::pair<uint32_t, std::string>> names;
    ir.for_each_typed_id<spirv_cross::SPIRConstant>([&](uint32_t id, const spirv_cross::SPIRConstant& k) {
        if (!ir.get_name(id).empty()) return;
        const auto it = constantNames.find(ir.get_name(k.constant_type));
        if (it != constantNames.end()) names.emplace_back(id, it->second);
    });
    for (const auto& [id, name] : names) ir.set_name(id, name);
    return ir;
}

}  // namespace

std::vector<uint32_t> compileVulkanFragment(const std::string& glsl) {
    const std::lock_guard<std::mutex> lock(glslangMutex());
    const Parsed p = parse(glsl, glslang::EShSourceGlsl, true);
    if (!p.log.empty()) throw TranslateError("spirv: glslang: " + firstError(p.log));
    return toSpirv(p);
}

std::string crossCompile(const std::vector<uint32_t>& spirv, CrossTarget target,
                         const std::map<std::string, std::string>& constantNames) {
    auto restrict = [](spirv_cross::Compiler& c) { c.set_enabled_interface_variables(c.get_active_interface_variables()); };
    try {
        switch (target) {
            case CrossTarget::GlslEs300: {
                spirv_cross::CompilerGLSL c(parsedWithNames(spirv, constantNames));
                spirv_cross::CompilerGLSL::Options o = c.get_common_options();
                o.version = 300;
                o.es = true;
                o.vulkan_semantics = false;
                o.fragment.default_float_precision = spirv_cross::CompilerGLSL::Options::Highp;
                o.fragment.default_int_precision = spirv_cross::CompilerGLSL::Options::Highp;
                // WebGL2 clients (three.js among them) set plain uniforms by name and have no
                // std140 block of their own layout: the block becomes one struct uniform, `plab`.
                o.emit_uniform_buffer_as_plain_uniforms = true;
                c.set_common_options(o);
                nameBlocks(c);
                restrict(c);
                return c.compile();
            }
            case CrossTarget::Hlsl50: {
                spirv_cross::CompilerHLSL c(parsedWithNames(spirv, constantNames));
                spirv_cross::CompilerHLSL::Options o = c.get_hlsl_options();
                o.shader_model = 50;
                c.set_hlsl_options(o);
                nameBlocks(c);
                restrict(c);
                return c.compile();
            }
            case CrossTarget::Msl21: {
                spirv_cross::CompilerMSL c(parsedWithNames(spirv, constantNames));
                spirv_cross::CompilerMSL::Options o = c.get_msl_options();
                o.set_msl_version(2, 1);
                o.texture_buffer_native = true;  // samplerBuffer as texture_buffer (MSL 2.1)
                c.set_msl_options(o);
                nameBlocks(c);
                restrict(c);
                return c.compile();
            }
        }
    } catch (const spirv_cross::CompilerError& e) {
        throw TranslateError(fmt::format("{}: SPIRV-Cross: {}", targetName(target), firstError(e.what())));
    }
    throw TranslateError("unknown target");
}

// ----------------------------------------------------------------------------------------------
// [SECTION] SPIRV-Cross: reflection
// ----------------------------------------------------------------------------------------------

namespace {

std::string typeName(const spirv_cross::Compiler& c, const spirv_cross::SPIRType& t) {
    using BT = spirv_cross::SPIRType::BaseType;
    std::string name;
    if (t.basetype == BT::SampledImage || t.basetype == BT::Image) {
        const char* prefix = t.basetype == BT::SampledImage ? "sampler" : "texture";
        switch (t.image.dim) {
            case spv::Dim1D: name = std::string(prefix) + "1D"; break;
            case spv::Dim2D: name = std::string(prefix) + "2D"; break;
            case spv::Dim3D: name = std::string(prefix) + "3D"; break;
            case spv::DimCube: name = std::string(prefix) + "Cube"; break;
            case spv::DimBuffer: name = std::string(prefix) + "Buffer"; break;
            default: name = std::string(prefix) + "?"; break;
        }
    } else if (t.basetype == BT::Struct) {
        name = c.get_name(t.self);
    } else {
        const char* scalar = "?";
        const char* vecPrefix = "?";
        switch (t.basetype) {
            case BT::Float: scalar = "float", vecPrefix = "vec"; break;
            case BT::Int: scalar = "int", vecPrefix = "ivec"; break;
            case BT::UInt: scalar = "uint", vecPrefix = "uvec"; break;
            case BT::Boolean: scalar = "bool", vecPrefix = "bvec"; break;
            default: break;
        }
        if (t.columns > 1)
            name = t.columns == t.vecsize ? fmt::format("mat{}", t.columns) : fmt::format("mat{}x{}", t.columns, t.vecsize);
        else if (t.vecsize > 1)
            name = fmt::format("{}{}", vecPrefix, t.vecsize);
        else
            name = scalar;
    }
    for (size_t i = t.array.size(); i-- > 0;) name += fmt::format("[{}]", t.array[i]);
    return name;
}

nlohmann::ordered_json blockJson(const spirv_cross::Compiler& c, const spirv_cross::Resource& r, bool bound) {
    const spirv_cross::SPIRType& type = c.get_type(r.base_type_id);
    nlohmann::ordered_json b;
    b["name"] = c.get_name(r.base_type_id);
    if (bound) {
        b["set"] = c.get_decoration(r.id, spv::DecorationDescriptorSet);
        b["binding"] = c.get_decoration(r.id, spv::DecorationBinding);
    }
    b["size"] = c.get_declared_struct_size(type);
    nlohmann::ordered_json members = nlohmann::ordered_json::array();
    for (uint32_t i = 0; i < uint32_t(type.member_types.size()); ++i)
        members.push_back({{"name", c.get_member_name(r.base_type_id, i)},
                           {"offset", c.type_struct_member_offset(type, i)},
                           {"type", typeName(c, c.get_type(type.member_types[i]))},
                           {"size", c.get_declared_struct_member_size(type, i)}});
    b["members"] = members;
    return b;
}

}  // namespace

nlohmann::ordered_json reflectInterface(const std::vector<uint32_t>& spirv) {
    try {
        const spirv_cross::Compiler c(spirv);
        const spirv_cross::ShaderResources r = c.get_shader_resources(c.get_active_interface_variables());
        nlohmann::ordered_json out;
        nlohmann::ordered_json bindings = nlohmann::ordered_json::array();
        auto binding = [&](const spirv_cross::Resource& res, const std::string& descriptorType) {
            const spirv_cross::SPIRType& t = c.get_type(res.type_id);
            std::string kind = descriptorType;
            if (t.basetype == spirv_cross::SPIRType::SampledImage && t.image.dim == spv::DimBuffer)
                kind = "uniform_texel_buffer";
            bindings.push_back({{"name", res.name.empty() ? c.get_name(res.base_type_id) : res.name},
                                {"set", c.get_decoration(res.id, spv::DecorationDescriptorSet)},
                                {"binding", c.get_decoration(res.id, spv::DecorationBinding)},
                                {"type", res.name.empty() || t.basetype == spirv_cross::SPIRType::Struct
                                             ? typeName(c, c.get_type(res.base_type_id))
                                             : typeName(c, t)},
                                {"descriptor_type", kind}});
        };
        for (const auto& s : r.sampled_images) binding(s, "combined_image_sampler");
        for (const auto& s : r.separate_images) binding(s, "sampled_image");
        for (const auto& s : r.separate_samplers) binding(s, "sampler");
        for (const auto& s : r.storage_images) binding(s, "storage_image");
        for (const auto& s : r.storage_buffers) binding(s, "storage_buffer");
        nlohmann::ordered_json blocks = nlohmann::ordered_json::array();
        for (const auto& s : r.uniform_buffers) {
            binding(s, "uniform_buffer");
            bindings.back()["name"] = c.get_name(s.base_type_id);
            bindings.back()["type"] = "uniform block";
            blocks.push_back(blockJson(c, s, true));
        }
        std::sort(bindings.begin(), bindings.end(), [](const nlohmann::ordered_json& a, const nlohmann::ordered_json& b) {
            return std::pair(a["set"].get<uint32_t>(), a["binding"].get<uint32_t>()) <
                   std::pair(b["set"].get<uint32_t>(), b["binding"].get<uint32_t>());
        });
        out["descriptor_bindings"] = bindings;
        out["uniform_blocks"] = blocks;
        nlohmann::ordered_json push = nlohmann::ordered_json::array();
        for (const auto& s : r.push_constant_buffers) push.push_back(blockJson(c, s, false));
        out["push_constants"] = push;
        auto stage = [&](const spirv_cross::SmallVector<spirv_cross::Resource>& list) {
            nlohmann::ordered_json a = nlohmann::ordered_json::array();
            for (const auto& s : list)
                a.push_back({{"name", s.name},
                             {"location", c.get_decoration(s.id, spv::DecorationLocation)},
                             {"type", typeName(c, c.get_type(s.type_id))}});
            std::sort(a.begin(), a.end(), [](const nlohmann::ordered_json& x, const nlohmann::ordered_json& y) {
                return x["location"].get<uint32_t>() < y["location"].get<uint32_t>();
            });
            return a;
        };
        out["inputs"] = stage(r.stage_inputs);
        out["outputs"] = stage(r.stage_outputs);
        return out;
    } catch (const spirv_cross::CompilerError& e) {
        throw TranslateError(fmt::format("spirv: SPIRV-Cross reflection: {}", firstError(e.what())));
    }
}

std::optional<std::string> frontEndErrors(const std::string& text, FrontEnd language) {
    const std::lock_guard<std::mutex> lock(glslangMutex());
    const bool hlsl = language == FrontEnd::Hlsl;
    const Parsed p = parse(text, hlsl ? glslang::EShSourceHlsl : glslang::EShSourceGlsl, hlsl);
    if (!p.log.empty()) return p.log;
    if (hlsl) {
        try {
            (void)toSpirv(p);  // and through glslang's SPIR-V back end
        } catch (const TranslateError& e) {
            return std::string(e.what());
        }
    }
    return std::nullopt;
}

}  // namespace plab
