// Texture-set discovery: from a folder, an image of the set or a base name ("rock", "rock_albedo.png"),
// find the height, normal and albedo images by the usual suffixes, and say what was found and why.
// Reads only directory listings and image headers (channel counts); loading the maps is scene_io's.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/preset.h"

namespace plab {

// What a file name's stem ends with, and the role that gives it (one table: the discovery, the docs
// and the tests read it). Matched case-insensitively after `_` or `-`; the plain base name is albedo.
enum class TextureRole { Height, Normal, Albedo };
struct TextureSuffix {
    const char* suffix;  // "height"; "" = the plain base name
    TextureRole role;
    bool invert;         // a depth map (1 = deep): the height is 1 minus the value
};
extern const std::vector<TextureSuffix> kTextureSuffixes;  // in order of preference within a role
extern const std::vector<std::string> kTextureExtensions;  // image extensions looked at, lower case

struct FoundTexture {
    std::string path;  // as found (the folder joined with the file name)
    std::string why;   // "suffix _depth: a depth map, inverted"
};

struct TextureSet {
    std::string folder;
    std::string base;  // the base name the files share ("rock")
    std::optional<FoundTexture> height;
    int heightChannel = 0;       // 3 when the height is the normal map's alpha
    bool heightInvert = false;
    std::optional<FoundTexture> normal;
    std::optional<FoundTexture> albedo;
    std::vector<std::string> notes;  // other candidates passed over, other sets in the folder
    bool empty() const { return !height && !normal && !albedo; }
    // One line: "rock: height rock_depth.png (suffix _depth: ...), normal ..., albedo ...; notes".
    std::string summary() const;
};

struct TextureSetError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// `where` is a folder (the set in it: the base name with the most roles found, ties to the folder's
// own name, then the first in name order), an image of the set (its base name is its stem less a
// known suffix), or a base name whose folder exists ("maps/rock"). A height is looked for as a file
// first (_height, _disp, _depth); without one, a normal map with 4 channels gives its alpha.
// Throws TextureSetError (one line naming `where`) when the folder cannot be listed or nothing of
// a set is found.
TextureSet findTextureSet(const std::string& where);

// The preset with the set in place: height map file (channel, invert; normalize off), normal map
// (convention opengl, or none when the set has none), albedo file (or derived when none). A set
// with no height keeps the preset's height map.
void applyTextureSet(const TextureSet& set, Preset& preset);

}  // namespace plab
