// Mesh files made by the tests (io and cli tiers): a torus with known positions, normals, uv and
// tangents, written as glTF 2.0 (embedded or external buffer, or .glb) or OBJ. Written by hand
// from the glTF 2.0 specification (accessors, bufferViews, the GLB header and chunks) so the
// importer is tested against files it did not write. Test fixtures only: plain std::ofstream.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <nlohmann/json.hpp>

namespace plab::test {

struct TestMesh {
    std::vector<glm::vec3> positions, normals;
    std::vector<glm::vec2> uvs;       // glTF convention: v grows down the image (plab's too)
    // glTF TANGENT: unit dP/du and w, with bitangent = cross(n, t) * w pointing up the image (the
    // green of a glTF normal map), i.e. toward decreasing v: w = -sign(dot(cross(n, t), dP/dv)).
    std::vector<glm::vec4> tangents;
    std::vector<glm::vec3> dPdv;      // unit, toward increasing v (plab's bitangent direction)
    std::vector<uint32_t> indices;    // counter-clockwise seen from outside
};

// Torus about +Z, ring radius R, tube radius r; u = 2 * (ring angle / 2pi) (two repeats around),
// v = tube angle / 2pi, seams duplicated. dP/du points along the ring, dP/dv along the tube.
inline TestMesh torusMesh(int ring = 32, int tube = 16, float R = 1.0f, float r = 0.4f) {
    TestMesh m;
    const double pi = 3.14159265358979323846;
    for (int j = 0; j <= tube; ++j)
        for (int i = 0; i <= ring; ++i) {
            const double a = 2 * pi * i / ring, b = 2 * pi * j / tube;
            const glm::dvec3 radial(std::cos(a), std::sin(a), 0.0);
            const glm::dvec3 n = std::cos(b) * radial + std::sin(b) * glm::dvec3(0, 0, 1);
            m.positions.push_back(glm::vec3(double(R) * radial + double(r) * n));
            m.normals.push_back(glm::vec3(n));
            m.uvs.push_back(glm::vec2(2.0 * i / ring, double(j) / tube));
            const glm::dvec3 t(-std::sin(a), std::cos(a), 0.0);  // d/da, along +u
            const glm::dvec3 bt = -std::sin(b) * radial + std::cos(b) * glm::dvec3(0, 0, 1);  // d/db, along +v
            m.tangents.push_back(glm::vec4(glm::vec3(t), glm::dot(glm::cross(n, t), bt) < 0 ? 1.0f : -1.0f));
            m.dPdv.push_back(glm::vec3(bt));
        }
    const auto at = [&](int i, int j) { return uint32_t(j * (ring + 1) + i); };
    for (int j = 0; j < tube; ++j)
        for (int i = 0; i < ring; ++i) {
            // dP/du x dP/dv is along +n (t = along a, bt = along b: t x bt = n), so (i,j) -> (i+1,j)
            // -> (i+1,j+1) is counter-clockwise seen from outside.
            m.indices.insert(m.indices.end(), {at(i, j), at(i + 1, j), at(i + 1, j + 1)});
            m.indices.insert(m.indices.end(), {at(i, j), at(i + 1, j + 1), at(i, j + 1)});
        }
    return m;
}

enum class GltfLayout { Embedded, External, Binary };

struct GltfOptions {
    GltfLayout layout = GltfLayout::Embedded;
    bool tangents = false;
    std::vector<float> nodeMatrix;  // column-major 4x4, empty = none
};

namespace detail {
inline std::string base64(const std::string& bytes) {
    static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    size_t i = 0;
    for (; i + 2 < bytes.size(); i += 3) {
        const uint32_t n = uint32_t(uint8_t(bytes[i])) << 16 | uint32_t(uint8_t(bytes[i + 1])) << 8 | uint8_t(bytes[i + 2]);
        for (int s = 18; s >= 0; s -= 6) out += k[(n >> s) & 63];
    }
    if (i < bytes.size()) {
        uint32_t n = uint32_t(uint8_t(bytes[i])) << 16;
        if (i + 1 < bytes.size()) n |= uint32_t(uint8_t(bytes[i + 1])) << 8;
        out += k[(n >> 18) & 63];
        out += k[(n >> 12) & 63];
        out += i + 1 < bytes.size() ? k[(n >> 6) & 63] : '=';
        out += '=';
    }
    return out;
}
template <class T>
void append(std::string& buffer, const std::vector<T>& v) {
    buffer.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}
}  // namespace detail

// Writes `path` (.gltf or .glb; External also writes PATH's stem + ".bin" beside it).
inline void writeGltf(const std::string& path, const TestMesh& m, const GltfOptions& o = {}) {
    std::string bin;
    nlohmann::json views = nlohmann::json::array(), accessors = nlohmann::json::array();
    const auto add = [&](const auto& data, int components, const char* type, bool index) {
        const size_t offset = bin.size();
        detail::append(bin, data);
        while (bin.size() % 4) bin.push_back('\0');
        views.push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", data.size() * sizeof(data[0])},
                         {"target", index ? 34963 : 34962}});
        nlohmann::json a = {{"bufferView", views.size() - 1}, {"componentType", index ? 5125 : 5126},
                            {"count", data.size() * sizeof(data[0]) / (4 * components)}, {"type", type}};
        if (std::string(type) == "VEC3" && !index) {  // POSITION needs min and max
            glm::vec3 lo(1e30f), hi(-1e30f);
            for (size_t i = 0; i + 2 < data.size() * sizeof(data[0]) / 4; i += 3) {
                const float* f = reinterpret_cast<const float*>(data.data()) + i;
                lo = glm::min(lo, glm::vec3(f[0], f[1], f[2]));
                hi = glm::max(hi, glm::vec3(f[0], f[1], f[2]));
            }
            a["min"] = {lo.x, lo.y, lo.z};
            a["max"] = {hi.x, hi.y, hi.z};
        }
        accessors.push_back(a);
        return int(accessors.size() - 1);
    };
    nlohmann::json attributes;
    attributes["POSITION"] = add(m.positions, 3, "VEC3", false);
    attributes["NORMAL"] = add(m.normals, 3, "VEC3", false);
    attributes["TEXCOORD_0"] = add(m.uvs, 2, "VEC2", false);
    if (o.tangents) attributes["TANGENT"] = add(m.tangents, 4, "VEC4", false);
    const int indices = add(m.indices, 1, "SCALAR", true);
    nlohmann::json node = {{"mesh", 0}};
    if (!o.nodeMatrix.empty()) node["matrix"] = o.nodeMatrix;
    nlohmann::json buffer = {{"byteLength", bin.size()}};
    const std::string stem = path.substr(0, path.rfind('.'));
    if (o.layout == GltfLayout::Embedded) buffer["uri"] = "data:application/octet-stream;base64," + detail::base64(bin);
    if (o.layout == GltfLayout::External) buffer["uri"] = stem.substr(stem.rfind('/') + 1) + ".bin";
    const nlohmann::json doc = {
        {"asset", {{"version", "2.0"}, {"generator", "plab tests"}}},
        {"scene", 0},
        {"scenes", {{{"nodes", {0}}}}},
        {"nodes", {node}},
        {"meshes", {{{"primitives", {{{"attributes", attributes}, {"indices", indices}, {"mode", 4}}}}}}},
        {"buffers", {buffer}},
        {"bufferViews", views},
        {"accessors", accessors},
    };
    std::ofstream out(path, std::ios::binary);
    if (o.layout != GltfLayout::Binary) {
        out << doc.dump();
        if (o.layout == GltfLayout::External) std::ofstream(stem + ".bin", std::ios::binary) << bin;
        return;
    }
    std::string json = doc.dump();
    while (json.size() % 4) json.push_back(' ');
    const auto u32 = [&](uint32_t v) { out.write(reinterpret_cast<const char*>(&v), 4); };
    u32(0x46546C67);  // "glTF"
    u32(2);
    u32(uint32_t(12 + 8 + json.size() + 8 + bin.size()));
    u32(uint32_t(json.size()));
    u32(0x4E4F534A);  // "JSON"
    out << json;
    u32(uint32_t(bin.size()));
    u32(0x004E4942);  // "BIN\0"
    out << bin;
}

// OBJ: v, vt (v up, as OBJ has it: 1 - our v), vn, f with 1-based v/vt/vn.
inline void writeObj(const std::string& path, const TestMesh& m) {
    std::ofstream out(path);
    for (const glm::vec3& p : m.positions) out << "v " << p.x << ' ' << p.y << ' ' << p.z << '\n';
    for (const glm::vec2& t : m.uvs) out << "vt " << t.x << ' ' << 1.0f - t.y << '\n';
    for (const glm::vec3& n : m.normals) out << "vn " << n.x << ' ' << n.y << ' ' << n.z << '\n';
    for (size_t i = 0; i < m.indices.size(); i += 3) {
        out << 'f';
        for (size_t k = 0; k < 3; ++k) {
            const uint32_t v = m.indices[i + k] + 1;
            out << ' ' << v << '/' << v << '/' << v;
        }
        out << '\n';
    }
}

}  // namespace plab::test
