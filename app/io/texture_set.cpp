// Texture-set discovery (io/texture_set.h): directory listing, suffix table, the choice and its reasons.
#include "io/texture_set.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>
#include <system_error>

#include <fmt/format.h>

#include "io/image_io.h"

namespace plab {
namespace fs = std::filesystem;

const std::vector<TextureSuffix> kTextureSuffixes = {
    {"height", TextureRole::Height, false}, {"disp", TextureRole::Height, false},
    {"depth", TextureRole::Height, true},   {"normal", TextureRole::Normal, false},
    {"norm", TextureRole::Normal, false},   {"nrm", TextureRole::Normal, false},
    {"albedo", TextureRole::Albedo, false}, {"basecolor", TextureRole::Albedo, false},
    {"diffuse", TextureRole::Albedo, false}, {"", TextureRole::Albedo, false},
};

const std::vector<std::string> kTextureExtensions = {"png", "tga", "tif", "tiff", "exr", "jpg", "jpeg", "bmp", "webp"};

namespace {

std::string lower(std::string s) {
    for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

const char* roleName(TextureRole role) {
    switch (role) {
        case TextureRole::Height: return "height";
        case TextureRole::Normal: return "normal";
        case TextureRole::Albedo: return "albedo";
    }
    return "?";
}

// Index in kTextureExtensions, or -1 when the file is not an image plab looks at.
int extensionRank(const fs::path& file) {
    std::string ext = lower(file.extension().string());
    if (!ext.empty() && ext[0] == '.') ext.erase(0, 1);
    const auto it = std::find(kTextureExtensions.begin(), kTextureExtensions.end(), ext);
    return it == kTextureExtensions.end() ? -1 : int(it - kTextureExtensions.begin());
}

struct Classified {
    std::string base;  // the stem less the suffix and its separator, as written
    size_t suffix;     // index in kTextureSuffixes
};

// The longest known suffix after `_` or `-` ("rock_nrm" -> rock, nrm); none: the plain name.
Classified classify(const std::string& stem) {
    const std::string l = lower(stem);
    Classified best{stem, kTextureSuffixes.size() - 1};
    size_t bestLength = 0;
    for (size_t k = 0; k < kTextureSuffixes.size(); ++k) {
        const std::string suffix = kTextureSuffixes[k].suffix;
        if (suffix.empty() || suffix.size() <= bestLength || l.size() < suffix.size() + 2) continue;
        const size_t at = l.size() - suffix.size();
        if (l.compare(at, suffix.size(), suffix) != 0 || (l[at - 1] != '_' && l[at - 1] != '-')) continue;
        best = {stem.substr(0, at - 1), k};
        bestLength = suffix.size();
    }
    return best;
}

struct Candidate {
    fs::path path;
    size_t suffix;
    int extension;
};

std::string suffixWhy(const TextureSuffix& s) {
    if (s.suffix[0] == '\0') return "the plain base name";
    std::string why = "suffix _";
    why += s.suffix;
    if (s.invert) why += ": a depth map, inverted";
    return why;
}

}  // namespace

TextureSet findTextureSet(const std::string& where) {
    std::error_code ec;
    const fs::path w(where);
    TextureSet set;
    fs::path folder;
    std::optional<std::string> base;
    if (fs::is_directory(w, ec)) {
        folder = w;
    } else {
        folder = w.has_parent_path() ? w.parent_path() : fs::path(".");
        if (!fs::is_directory(folder, ec))
            throw TextureSetError(fmt::format("{}: no texture set: the folder \"{}\" does not exist", where, folder.string()));
        // An image of the set, or a bare base name ("rock", also "rock.png" not there).
        const fs::path name = w.filename();
        base = classify(extensionRank(name) >= 0 ? name.stem().string() : name.string()).base;
    }
    set.folder = folder.string();

    // Every image in the folder, grouped by base name (case-insensitively), in name order.
    std::vector<fs::path> files;
    fs::directory_iterator it(folder, ec), end;
    if (ec) throw TextureSetError(fmt::format("{}: cannot list the folder \"{}\": {}", where, folder.string(), ec.message()));
    for (; it != end; it.increment(ec)) {
        if (ec) throw TextureSetError(fmt::format("{}: cannot list the folder \"{}\": {}", where, folder.string(), ec.message()));
        std::error_code fileEc;
        if (it->is_regular_file(fileEc) && extensionRank(it->path()) >= 0) files.push_back(it->path());
    }
    std::sort(files.begin(), files.end());
    std::map<std::string, std::vector<Candidate>> groups;  // lower-case base -> its files
    std::map<std::string, std::string> spelled;            // lower-case base -> as first written
    for (const fs::path& f : files) {
        const Classified c = classify(f.stem().string());
        const std::string key = lower(c.base);
        groups[key].push_back({f, c.suffix, extensionRank(f)});
        spelled.emplace(key, c.base);
    }
    auto rolesOf = [](const std::vector<Candidate>& g) {
        bool seen[3] = {false, false, false};
        for (const Candidate& c : g) seen[int(kTextureSuffixes[c.suffix].role)] = true;
        return int(seen[0]) + int(seen[1]) + int(seen[2]);
    };
    if (!base) {
        if (groups.empty())
            throw TextureSetError(fmt::format("{}: no texture set: the folder holds no image ({})", where,
                                              fmt::join(kTextureExtensions, ", ")));
        const std::string folderName = lower(fs::absolute(folder, ec).lexically_normal().filename().string());
        std::string chosen;
        for (const auto& [key, g] : groups) {  // name order: the first of equals wins
            if (chosen.empty()) {
                chosen = key;
                continue;
            }
            const int roles = rolesOf(g), best = rolesOf(groups[chosen]);
            if (roles > best || (roles == best && key == folderName && chosen != folderName)) chosen = key;
        }
        if (groups.size() > 1) {
            std::vector<std::string> others;
            for (const auto& [key, g] : groups)
                if (key != chosen) others.push_back(spelled[key]);
            set.notes.push_back(fmt::format("the folder holds other sets too ({}); took \"{}\", the one with the "
                                            "most maps",
                                            fmt::join(others, ", "), spelled[chosen]));
        }
        base = spelled[chosen];
    }
    set.base = *base;

    std::vector<Candidate> group = groups[lower(*base)];
    std::stable_sort(group.begin(), group.end(), [](const Candidate& a, const Candidate& b) {
        return a.suffix != b.suffix ? a.suffix < b.suffix : a.extension < b.extension;
    });
    for (TextureRole role : {TextureRole::Height, TextureRole::Normal, TextureRole::Albedo}) {
        std::optional<FoundTexture>& slot =
            role == TextureRole::Height ? set.height : role == TextureRole::Normal ? set.normal : set.albedo;
        for (const Candidate& c : group) {
            const TextureSuffix& s = kTextureSuffixes[c.suffix];
            if (s.role != role) continue;
            if (!slot) {
                slot = FoundTexture{c.path.string(), suffixWhy(s)};
                if (role == TextureRole::Height) set.heightInvert = s.invert;
            } else {
                set.notes.push_back(fmt::format("{} {} passed over for {}", roleName(role), c.path.filename().string(),
                                                fs::path(slot->path).filename().string()));
            }
        }
    }
    // No height file: a normal map with four channels carries the height in its alpha (a common
    // game-asset packing), read as stored (1 = high).
    if (!set.height && set.normal) {
        try {
            if (imageChannelCount(set.normal->path) >= 4) {
                set.height = FoundTexture{set.normal->path, "no height file; the normal map's alpha channel"};
                set.heightChannel = 3;
            }
        } catch (const ImageError& e) {
            set.notes.push_back(fmt::format("the normal map's header could not be read: {}", e.what()));
        }
    }
    if (set.empty()) {
        std::vector<std::string> names;
        for (const TextureSuffix& s : kTextureSuffixes)
            names.push_back(s.suffix[0] ? *base + "_" + s.suffix : *base);
        throw TextureSetError(fmt::format("{}: no texture set: no image named {} ({}) in \"{}\"", where,
                                          fmt::join(names, ", "), fmt::join(kTextureExtensions, ", "), folder.string()));
    }
    return set;
}

std::string TextureSet::summary() const {
    std::string s = base;
    s += ":";
    auto part = [&](const char* role, const std::optional<FoundTexture>& t, const std::string& extra) {
        s += " ";
        s += role;
        if (!t) {
            s += " none";
        } else {
            s += " ";
            s += fs::path(t->path).filename().string();
            s += " (";
            s += t->why;
            s += extra;
            s += ")";
        }
    };
    part("height", height, "");
    s += ",";
    part("normal", normal, "; convention opengl assumed");
    s += ",";
    part("albedo", albedo, "");
    for (const std::string& n : notes) {
        s += "; ";
        s += n;
    }
    return s;
}

void applyTextureSet(const TextureSet& set, Preset& preset) {
    if (set.height) {
        preset.heightMap.file = fs::path(set.height->path).lexically_normal().string();
        preset.heightMap.channel = set.heightChannel;
        preset.heightMap.invert = set.heightInvert;
        preset.heightMap.normalize = false;
    }
    if (set.normal)
        preset.normalMap = NormalMapSource{fs::path(set.normal->path).lexically_normal().string(), NormalConvention::OpenGl};
    else
        preset.normalMap.reset();
    if (set.albedo) {
        preset.albedo.file = fs::path(set.albedo->path).lexically_normal().string();
    } else {
        preset.albedo.file.reset();
        preset.albedo.generator = kAlbedoGenerators[0];  // derived
    }
}

}  // namespace plab
