// io/export_data.h: the textures, structures, mesh and camera of an export, and their manifest.
#include "io/export_data.h"

#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "core/camera.h"
#include "core/cone_map.h"
#include "core/distance_volume.h"
#include "core/effects.h"
#include "core/generators.h"
#include "core/max_pyramid.h"
#include "core/mesh.h"
#include "core/technique.h"
#include "core/technique_table.h"
#include "core/variant.h"
#include "io/atomic_file.h"
#include "io/image_io.h"

namespace plab {
namespace {
namespace fs = std::filesystem;

constexpr const char* kManifest = "manifest.json";

// The manifest's wrap names: GL's, lower case (the preset's "clamp" is GL_CLAMP_TO_EDGE).
std::string glWrapName(Wrap w) { return w == Wrap::Repeat ? "repeat" : "clamp_to_edge"; }

// Little-endian float32 or uint32 words as bytes (every machine plab builds on is little-endian;
// the manifest says so, and the bytes are written as they are in memory).
template <class T>
std::string_view rawBytes(const T* data, size_t count) {
    static_assert(sizeof(T) == 4);
    return {reinterpret_cast<const char*>(data), count * 4};
}

Image singleChannel(int w, int h, const std::vector<float>& values) {
    Image img(w, h, 1);
    std::copy(values.begin(), values.end(), img.pixels.begin());
    return img;
}

struct Writer {
    fs::path dir;
    nlohmann::ordered_json textures = nlohmann::ordered_json::array();

    // One channel is named Y (OpenEXR's grey), two or three R, G, B: the names every EXR reader
    // takes (three.js's EXRLoader takes no other). Two channels get a zero B, since readers want
    // R, G and B together; the manifest's format says which channels the shader reads.
    void exr(const Image& image, const std::string& file) const {
        if (image.channels == 1) return writeImage(image, (dir / file).string(), {"Y"});
        if (image.channels == 3) return writeImage(image, (dir / file).string(), {"R", "G", "B"});
        Image rgb(image.width, image.height, 3);
        for (size_t i = 0; i < size_t(image.width) * size_t(image.height); ++i)
            for (int c = 0; c < 2; ++c) rgb.pixels[i * 3 + size_t(c)] = image.pixels[i * 2 + size_t(c)];
        writeImage(rgb, (dir / file).string(), {"R", "G", "B"});
    }
    void raw(std::string_view bytes, const std::string& file) const {
        writeFileAtomically((dir / file).string(), bytes, {.createParents = true});
    }
    // One 2D texture entry.
    void texture2D(const std::string& name, int binding, const std::string& file, const std::string& format, int w,
                   int h, const std::string& filter, const std::string& mipmaps, const std::string& wrap,
                   const std::string& note) {
        nlohmann::ordered_json t;
        t["name"] = name;
        t["binding"] = binding;
        t["file"] = file;
        t["target"] = "2d";
        t["format"] = format;
        t["width"] = w;
        t["height"] = h;
        t["filter"] = filter;
        t["mipmaps"] = mipmaps;
        t["wrap"] = {wrap, wrap};
        t["contents"] = note;
        textures.push_back(t);
    }
};

}  // namespace

void checkExportDataDir(const std::string& dir, const std::string& presetPath) {
    std::error_code ec;
    const fs::path d(dir);
    if (!fs::exists(d, ec)) return;
    if (!fs::is_directory(d, ec)) throw ImageError(fmt::format("--data {}: exists and is not a folder", dir));
    const fs::path preset = fs::absolute(presetPath).lexically_normal();
    bool empty = true;
    for (const auto& e : fs::directory_iterator(d, ec)) {
        empty = false;
        if (fs::absolute(e.path()).lexically_normal() == preset)
            throw ImageError(fmt::format("--data {}: holds the preset itself; export its data to another folder", dir));
    }
    if (empty) return;
    std::ifstream in(d / kManifest);
    nlohmann::json manifest;
    try {
        if (in) manifest = nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception&) {
    }
    if (!manifest.is_object() || !manifest.contains("plab_export_data"))
        throw ImageError(fmt::format(
            "--data {}: a folder that is not empty and holds no manifest.json of plab export; name a new or empty folder",
            dir));
}

nlohmann::ordered_json writeExportData(const LoadedScene& scene, const ExportDataRequest& request, const std::string& dir) {
    const Preset& p = scene.preset;
    const TechniqueSettings t = p.technique.sanitized();
    ShaderVariant variant = variantForPreset(p);
    variant.structures2D = request.structures2D;
    const HeightMap& map = scene.heightMap;
    variant.pow2Repeat = pow2RepeatWalk(t.kind, p.wrap, map.width(), map.height());  // as the shader's header
    const std::string wrap = glWrapName(p.wrap);
    Writer w{fs::path(dir)};
    std::error_code ec;
    fs::create_directories(w.dir, ec);
    if (ec) throw WriteError(fmt::format("--data {}: cannot create the folder: {}", dir, ec.message()));

    // Every variant reads the height map (the technique, and the effects that read it again), but
    // flat's function without depth_offset, which reads no texture.
    if (!(request.function && t.kind == TechniqueKind::Flat && !variant.has(Effect::DepthOffset))) {
        w.exr(singleChannel(map.width(), map.height(), map.texels()), "height.exr");
        w.texture2D("uHeightMap", 0, "height.exr", "R32F", map.width(), map.height(), "linear", "none", wrap,
                    "h(u, v) in [0, 1], 1 = highest; relief z = height_scale * (h - reference_plane)");
    }
    if (variant.filteredReads) {
        const std::vector<HeightMap> chain = heightMipChain(map);
        nlohmann::ordered_json levels = nlohmann::ordered_json::array();
        levels.push_back("height.exr");
        for (size_t k = 0; k < chain.size(); ++k) {
            const std::string file = fmt::format("height_mip{}.exr", k + 1);
            w.exr(singleChannel(chain[k].width(), chain[k].height(), chain[k].texels()), file);
            levels.push_back(file);
        }
        w.texture2D("uHeightMips", 8, "height.exr", "R32F", map.width(), map.height(), "linear_mipmap_linear",
                    "files", wrap, "the height map with its box-filtered mip chain (core/heightmap.h heightMipChain)");
        w.textures.back()["levels"] = levels;
    }
    if (!request.function) {
        w.exr(scene.albedo, "albedo.exr");
        w.texture2D("uAlbedo", 1, "albedo.exr", "RGB32F", scene.albedo.width, scene.albedo.height,
                    "linear_mipmap_linear", "generate", wrap, "linear colour; read with textureGrad");
        if (variant.has(Effect::Lighting) && variant.normalMap) {
            w.exr(scene.normalMap, "normal_map.exr");
            w.texture2D("uNormalMap", 6, "normal_map.exr", "RGB32F", scene.normalMap.width, scene.normalMap.height,
                        "linear", "none", wrap, "unit texture-space normals (u, v, z), decoded (core/normal_map.h)");
        } else if (variant.has(Effect::Lighting)) {
            const Image g = heightGradient(map, p.wrap);
            w.exr(g, "height_gradient.exr");
            w.texture2D("uHeightGradient", 2, "height_gradient.exr", "RG32F", g.width, g.height, "linear", "none", wrap,
                        "(dh/du, dh/dv) per uv unit at each texel centre, central differences");
        }
    }
    const TechniqueResources r = techniqueResources(t, map, p.wrap);
    if (r.pyramid && t.kind == TechniqueKind::Maxmip) {
        std::vector<float> texels = flatMaxMinTexels(*r.pyramid);
        const int64_t count = int64_t(texels.size() / 2);
        const std::string layout =
            "each node's (max, min), level 0 first, each level row-major, one level after another; level k is "
            "ceil(cells / 2^k) a side, level 0's cells as core/max_pyramid.h";
        if (request.structures2D) {
            const int width = int(std::min<int64_t>(count, kPyramidRowTexels));
            const int rows = int((count + kPyramidRowTexels - 1) / kPyramidRowTexels);
            texels.resize(size_t(width) * size_t(rows) * 2, 0.0f);
            Image img(width, rows, 2);
            std::copy(texels.begin(), texels.end(), img.pixels.begin());
            w.exr(img, "max_pyramid.exr");
            w.texture2D("uMaxPyramid", 3, "max_pyramid.exr", "RG32F", width, rows, "nearest", "none", "clamp_to_edge",
                        fmt::format("the flat array, node i at texel (i % {0}, i / {0}), the last row padded: {1}",
                                    kPyramidRowTexels, layout));
            w.textures.back()["nodes"] = count;
        } else {
            w.raw(rawBytes(texels.data(), texels.size()), "max_pyramid.bin");
            nlohmann::ordered_json e;
            e["name"] = "uMaxPyramid";
            e["binding"] = 3;
            e["file"] = "max_pyramid.bin";
            e["target"] = "buffer";
            e["format"] = "RG32F";
            e["texels"] = count;
            e["bytes"] = texels.size() * 4;
            e["encoding"] = "float32 little-endian, 2 per texel";
            e["contents"] = layout;
            w.textures.push_back(e);
        }
    }
    if (r.coneMap && t.kind == TechniqueKind::Cone) {
        const ConeMap& c = *r.coneMap;
        w.exr(singleChannel(c.width(), c.height(), c.ratios()), "cone_map.exr");
        w.texture2D("uConeMap", 4, "cone_map.exr", "R32F", c.width(), c.height(), "nearest", "none", "clamp_to_edge",
                    "one cone ratio per patch cell (core/cone_map.h), read with texelFetch");
    }
    if (r.distanceVolume && t.kind == TechniqueKind::Distance) {
        const DistanceVolume& v = *r.distanceVolume;
        const glm::ivec3 n = v.size();
        w.raw(rawBytes(v.distances().data(), v.distances().size()), "distance_volume.bin");
        nlohmann::ordered_json e;
        e["name"] = "uDistanceMap";
        e["binding"] = 5;
        e["file"] = "distance_volume.bin";
        e["target"] = "3d";
        e["format"] = "R32F";
        e["width"] = n.x;
        e["height"] = n.y;
        e["depth"] = n.z;
        e["bytes"] = v.distances().size() * 4;
        e["encoding"] = "float32 little-endian, x fastest, then y, then z (the height level)";
        e["filter"] = "linear";
        e["mipmaps"] = "none";
        e["wrap"] = {wrap, wrap, "clamp_to_edge"};
        e["contents"] = "distance to the relief per voxel (core/distance_volume.h), u, v and height level";
        w.textures.push_back(e);
    }

    nlohmann::ordered_json m;
    m["plab_export_data"] = 1;
    m["preset"] = request.source;
    m["technique"] = techniqueName(t.kind);
    m["format"] = request.format;
    m["for"] = request.function ? "function" : "shader";
    m["variant_key"] = fmt::format("{:#07x}", variant.key());
    m["images"] =
        "OpenEXR, 32-bit float; one channel is named Y, two or three R, G, B (a two-channel format's B is zero); "
        "scanline 0 (the top of the file) is v = 0: upload it as the texture's first row";
    m["textures"] = w.textures;
    if (!request.function) {
        // What the shader's varyings come from, as the renderer draws it (core/mesh.h Vertex).
        const Mesh mesh = makeMesh(p.mesh);
        std::vector<float> vertices;
        vertices.reserve(mesh.vertices.size() * 14);
        for (const Vertex& v : mesh.vertices)
            for (float f : {v.position.x, v.position.y, v.position.z, v.normal.x, v.normal.y, v.normal.z, v.uv.x, v.uv.y,
                            v.tangent.x, v.tangent.y, v.tangent.z, v.bitangent.x, v.bitangent.y, v.bitangent.z})
                vertices.push_back(f);
        w.raw(rawBytes(vertices.data(), vertices.size()), "mesh_vertices.bin");
        w.raw(rawBytes(mesh.indices.data(), mesh.indices.size()), "mesh_indices.bin");
        nlohmann::ordered_json attrs = nlohmann::ordered_json::array();
        const std::tuple<const char*, int, int, const char*> list[] = {
            {"position", 0, 3, "vWorldPos (world space)"},
            {"normal", 12, 3, "vNormal (unit)"},
            {"uv", 24, 2, "vUv"},
            {"dpdu", 32, 3, "vDpdu: dP/du, not normalised"},
            {"dpdv", 44, 3, "vDpdv: dP/dv, not normalised"}};
        for (const auto& [name, offset, components, varying] : list)
            attrs.push_back({{"name", name}, {"offset", offset}, {"components", components}, {"varying", varying}});
        m["mesh"] = {{"vertices", "mesh_vertices.bin"},
                     {"indices", "mesh_indices.bin"},
                     {"vertex_count", mesh.vertices.size()},
                     {"index_count", mesh.indices.size()},
                     {"stride", 56},
                     {"encoding", "float32 little-endian vertices, uint32 little-endian indices"},
                     {"primitive", "triangles, counter-clockwise front faces, back faces culled"},
                     {"attributes", attrs}};
        const CameraFrame cam = cameraFrame(p.camera, float(p.renderSize.x) / float(p.renderSize.y));
        std::vector<float> vp(16);
        for (int c = 0; c < 4; ++c)
            for (int r2 = 0; r2 < 4; ++r2) vp[size_t(c * 4 + r2)] = cam.viewProjection[c][r2];
        m["camera"] = {{"render_size", {p.renderSize.x, p.renderSize.y}},
                       {"view_projection", vp},
                       {"view_projection_order", "column-major, clip = M * (position, 1); OpenGL clip space (z / w in -1..1, window depth 0..1)"},
                       {"eye", {cam.eye.x, cam.eye.y, cam.eye.z}},
                       {"orthographic", p.camera.projection == Projection::Orthographic},
                       {"view_to_eye", {-cam.forward.x, -cam.forward.y, -cam.forward.z}},
                       {"background", {p.background.x, p.background.y, p.background.z}},
                       {"background_encoding", "sRGB-encoded, as the colour target stores it"}};
    }
    writeFileAtomically((w.dir / kManifest).string(), m.dump(2) + "\n");
    return m;
}

}  // namespace plab
