// Texture-set discovery (io/texture_set.h) over temporary folders: the suffix table, depth maps
// inverted, the plain name as albedo, height in a normal map's alpha (a real RGBA file, since the
// header is read), folders with several sets, case and separators, refusals; and the preset a set
// gives. Also normal maps read through OpenImageIO (io/image_io.h loadNormalMap): linear whatever
// the bit depth or colour tag, 8- and 16-bit files decoding alike within quantisation.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <OpenImageIO/imageio.h>
#include <glm/glm.hpp>
#include <gtest/gtest.h>

#include "core/normal_map.h"
#include "io/image_io.h"
#include "io/texture_set.h"

namespace plab {
namespace {
namespace fs = std::filesystem;

enum class Content { Empty, Rgb, Rgba };

void writeImageFile(const fs::path& path, int channels, OIIO::TypeDesc type, const std::vector<float>& px, int w, int h,
                    bool srgbTag = false) {
    auto out = OIIO::ImageOutput::create(path.string());
    ASSERT_TRUE(out);
    OIIO::ImageSpec spec(w, h, channels, type);
    if (srgbTag) spec.attribute("oiio:ColorSpace", "sRGB");
    ASSERT_TRUE(out->open(path.string(), spec));
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, px.data()));
    out->close();
}

void makeFile(const fs::path& path, Content content) {
    fs::create_directories(path.parent_path());
    if (content == Content::Empty) {
        std::ofstream(path) << "not an image";
        return;
    }
    const int channels = content == Content::Rgb ? 3 : 4;
    writeImageFile(path, channels, OIIO::TypeDesc::UINT8, std::vector<float>(size_t(4 * channels), 0.5f), 2, 2);
}

struct SetCase {
    const char* name;
    std::vector<std::pair<const char*, Content>> files;  // relative to the case's folder
    const char* where;       // relative to the case's folder; "" = the folder itself
    const char* height;      // expected file name, "" = none
    int heightChannel;
    bool heightInvert;
    const char* normal;
    const char* albedo;
    const char* note;        // a substring of summary(), "" = none checked
    const char* error;       // a substring of the TextureSetError, "" = found
};

const SetCase kSetCases[] = {
    {"suffixes", {{"rock_height.png", Content::Empty}, {"rock_normal.png", Content::Empty}, {"rock_albedo.png", Content::Empty}},
     "rock", "rock_height.png", 0, false, "rock_normal.png", "rock_albedo.png", "suffix _height", ""},
    {"depth_is_inverted_plain_name_is_albedo",
     {{"rock_depth.png", Content::Empty}, {"rock_nrm.tga", Content::Empty}, {"rock.jpg", Content::Empty}},
     "rock_nrm.tga", "rock_depth.png", 0, true, "rock_nrm.tga", "rock.jpg", "a depth map, inverted", ""},
    {"case_and_other_suffixes",
     {{"Stone_Disp.PNG", Content::Empty}, {"Stone_Norm.png", Content::Empty}, {"Stone_BaseColor.png", Content::Empty}},
     "stone", "Stone_Disp.PNG", 0, false, "Stone_Norm.png", "Stone_BaseColor.png", "suffix _disp", ""},
    {"dash_separator_and_diffuse", {{"wall-height.exr", Content::Empty}, {"wall-diffuse.png", Content::Empty}},
     "wall-diffuse.png", "wall-height.exr", 0, false, "", "wall-diffuse.png", "normal none", ""},
    {"height_preferred_to_depth",
     {{"a_depth.png", Content::Empty}, {"a_height.png", Content::Empty}, {"a_albedo.png", Content::Empty}, {"a.png", Content::Empty}},
     "a", "a_height.png", 0, false, "", "a_albedo.png", "height a_depth.png passed over for a_height.png", ""},
    {"height_in_the_normal_maps_alpha", {{"tile_normal.png", Content::Rgba}, {"tile_albedo.png", Content::Empty}},
     "tile", "tile_normal.png", 3, false, "tile_normal.png", "tile_albedo.png", "the normal map's alpha", ""},
    {"rgb_normal_map_gives_no_height", {{"tile_normal.png", Content::Rgb}}, "tile", "", 0, false, "tile_normal.png", "",
     "height none", ""},
    {"a_folder_takes_its_fullest_set",
     {{"bricks/bricks_albedo.png", Content::Empty}, {"bricks/bricks_normal.png", Content::Empty}, {"bricks/preview.png", Content::Empty}},
     "bricks", "", 0, false, "bricks_normal.png", "bricks_albedo.png", "other sets too (preview)", ""},
    {"a_folder_ties_go_to_its_own_name",
     {{"moss/aaa_albedo.png", Content::Empty}, {"moss/moss_albedo.png", Content::Empty}},
     "moss", "", 0, false, "", "moss_albedo.png", "other sets too (aaa)", ""},
    {"other_sets_beside_are_left_alone", {{"rock_albedo.png", Content::Empty}, {"moss_height.png", Content::Empty}},
     "rock", "", 0, false, "", "rock_albedo.png", "", ""},
    {"non_images_are_not_looked_at", {{"rock_height.txt", Content::Empty}, {"rock_albedo.png", Content::Empty}},
     "rock", "", 0, false, "", "rock_albedo.png", "height none", ""},
    {"nothing_by_that_name", {{"rock_albedo.png", Content::Empty}}, "lava", "", 0, false, "", "", "",
     "lava: no texture set: no image named lava_height, lava_disp, lava_depth, lava_normal, lava_norm, lava_nrm, "
     "lava_albedo, lava_basecolor, lava_diffuse, lava (png"},
    {"missing_folder", {{"rock_albedo.png", Content::Empty}}, "nowhere/rock", "", 0, false, "", "", "",
     "nowhere/rock: no texture set: the folder"},
    {"empty_folder", {{"empty/readme.txt", Content::Empty}}, "empty", "", 0, false, "", "", "",
     "no texture set: the folder holds no image"},
};

class TextureSetFind : public testing::TestWithParam<SetCase> {};

TEST_P(TextureSetFind, FindsTheSetAndSaysWhy) {
    const SetCase& c = GetParam();
    const fs::path dir = fs::path(PLAB_TEST_OUTPUT_DIR) / "texture_set" / c.name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    for (const auto& [file, content] : c.files) makeFile(dir / file, content);
    const std::string where = std::string(c.where).empty() ? dir.string() : (dir / c.where).string();
    if (std::string(c.error).empty() == false) {
        try {
            findTextureSet(where);
            ADD_FAILURE() << "found a set; expected: " << c.error;
        } catch (const TextureSetError& e) {
            EXPECT_NE(std::string(e.what()).find(c.error), std::string::npos) << e.what();
            EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
        }
        return;
    }
    const TextureSet set = findTextureSet(where);
    auto name = [](const std::optional<FoundTexture>& t) { return t ? fs::path(t->path).filename().string() : ""; };
    EXPECT_EQ(name(set.height), c.height);
    EXPECT_EQ(set.heightChannel, c.heightChannel);
    EXPECT_EQ(set.heightInvert, c.heightInvert);
    EXPECT_EQ(name(set.normal), c.normal);
    EXPECT_EQ(name(set.albedo), c.albedo);
    EXPECT_NE(set.summary().find(c.note), std::string::npos) << set.summary();
    EXPECT_EQ(set.summary().find('\n'), std::string::npos) << set.summary();
}

INSTANTIATE_TEST_SUITE_P(Table, TextureSetFind, testing::ValuesIn(kSetCases),
                         [](const testing::TestParamInfo<SetCase>& i) { return std::string(i.param.name); });

TEST(TextureSet, AppliedToAPresetReplacesTheMaps) {
    TextureSet set;
    set.base = "rock";
    set.height = FoundTexture{"maps/./rock_depth.png", "suffix _depth"};
    set.heightInvert = true;
    set.normal = FoundTexture{"maps/rock_nrm.png", "suffix _nrm"};
    Preset p;
    p.albedo.file = "old_albedo.png";
    p.heightMap.normalize = true;
    applyTextureSet(set, p);
    EXPECT_EQ(p.heightMap.file, "maps/rock_depth.png");
    EXPECT_TRUE(p.heightMap.invert);
    EXPECT_FALSE(p.heightMap.normalize);
    ASSERT_TRUE(p.normalMap);
    EXPECT_EQ(p.normalMap->file, "maps/rock_nrm.png");
    EXPECT_EQ(p.normalMap->convention, NormalConvention::OpenGl);
    EXPECT_FALSE(p.albedo.file);  // the set has none: derived
    EXPECT_EQ(p.albedo.generator, "derived");
    // A set without a height or normal keeps the height map and drops the old normal map.
    TextureSet albedoOnly;
    albedoOnly.albedo = FoundTexture{"a.png", "the plain base name"};
    applyTextureSet(albedoOnly, p);
    EXPECT_EQ(p.heightMap.file, "maps/rock_depth.png");
    EXPECT_FALSE(p.normalMap);
    EXPECT_EQ(p.albedo.file, "a.png");
}

// A hemisphere of normals (and a few edge ones) written in one convention and bit depth.
std::vector<glm::vec3> someNormals() {
    std::vector<glm::vec3> out;
    for (int i = 0; i < 16; ++i)
        for (int j = 0; j < 16; ++j) {
            const float theta = 1.5f * float(i) / 15.0f, phi = 6.2831853f * float(j) / 16.0f;
            out.push_back({std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)});
        }
    return out;
}

Image decodedFile(const std::string& name, OIIO::TypeDesc type, NormalConvention c, bool srgbTag = false) {
    const std::vector<glm::vec3> normals = someNormals();
    std::vector<float> px;
    for (const glm::vec3& n : normals) {
        const glm::vec3 e = encodeNormal(n, c);
        px.insert(px.end(), {e.x, e.y, e.z});
    }
    const fs::path dir = fs::path(PLAB_TEST_OUTPUT_DIR) / "texture_set" / "normal_files";
    fs::create_directories(dir);
    writeImageFile(dir / name, 3, type, px, 16, 16, srgbTag);
    return loadNormalMap({(dir / name).string(), c});
}

// The angle between two directions, in double and by atan2: acos of a float dot product cannot
// resolve angles below about 3e-4 rad (the float next to 1 is 1 - 6e-8, acos of it 3.5e-4), and
// unit vectors normalised in float already have lengths off by ~1e-7, more than a 16-bit file's bound.
double angle(glm::vec3 a, glm::vec3 b) {
    const glm::dvec3 da(a), db(b);
    return std::atan2(glm::length(glm::cross(da, db)), glm::dot(da, db));
}

TEST(NormalMapFile, EightAndSixteenBitDecodeAlikeWithinQuantisationAndLinear) {
    // Rounding to N bits moves each channel by <= 0.5 / (2^N - 1), each decoded component by twice
    // that, the vector by sqrt(3) times it, and the direction by at most that over the length left.
    auto bound = [](double levels) {
        const double e = std::sqrt(3.0) / levels;
        return std::asin(std::min(1.0, e / (1.0 - e)));
    };
    const std::vector<glm::vec3> normals = someNormals();
    for (NormalConvention c : {NormalConvention::OpenGl, NormalConvention::DirectX}) {
        SCOPED_TRACE(normalConventionName(c));
        const Image n8 = decodedFile(std::string("n8_") + normalConventionName(c) + ".png", OIIO::TypeDesc::UINT8, c, true);
        const Image n16 = decodedFile(std::string("n16_") + normalConventionName(c) + ".png", OIIO::TypeDesc::UINT16, c);
        ASSERT_EQ(n8.channels, 3);
        double worst8 = 0.0, worst16 = 0.0, worstBetween = 0.0;
        for (size_t i = 0; i < normals.size(); ++i) {
            const int x = int(i % 16), y = int(i / 16);
            const glm::vec3 a(n8.at(x, y, 0), n8.at(x, y, 1), n8.at(x, y, 2));
            const glm::vec3 b(n16.at(x, y, 0), n16.at(x, y, 1), n16.at(x, y, 2));
            EXPECT_NEAR(glm::length(a), 1.0f, 1e-5f);
            worst8 = std::max(worst8, angle(a, normals[i]));
            worst16 = std::max(worst16, angle(b, normals[i]));
            worstBetween = std::max(worstBetween, angle(a, b));
        }
        std::printf("[normal map] %s: worst angle 8-bit %.2e, 16-bit %.2e, between %.2e rad\n",
                    normalConventionName(c), worst8, worst16, worstBetween);
        // The 8-bit file is sRGB-tagged and still read linear: decoding it as sRGB would move
        // mid-grey 0.5 to 0.21, tens of degrees, far outside the bound.
        EXPECT_LE(worst8, bound(255.0));
        EXPECT_LE(worst16, bound(65535.0));
        EXPECT_LE(worstBetween, bound(255.0) + bound(65535.0));
    }
}

TEST(NormalMapFile, FewerThanThreeChannelsIsRefusedNamingTheFile) {
    const fs::path dir = fs::path(PLAB_TEST_OUTPUT_DIR) / "texture_set" / "normal_files";
    fs::create_directories(dir);
    writeImageFile(dir / "gray.png", 1, OIIO::TypeDesc::UINT8, std::vector<float>(4, 0.5f), 2, 2);
    try {
        loadNormalMap({(dir / "gray.png").string(), NormalConvention::OpenGl});
        ADD_FAILURE() << "a one-channel normal map was accepted";
    } catch (const ImageError& e) {
        EXPECT_NE(std::string(e.what()).find((dir / "gray.png").string() + ": a normal map needs 3 channels"),
                  std::string::npos)
            << e.what();
    }
}

}  // namespace
}  // namespace plab
