// Normal-map decoding (core/normal_map.h) with no files: the conventions' green axis in plab's
// texture space (v down the image), renormalisation, the finite answer for zero / NaN / infinite
// texels, and encode as decode's inverse.
#include <cmath>
#include <limits>

#include <glm/glm.hpp>
#include <gtest/gtest.h>

#include "core/normal_map.h"

namespace plab::test {
namespace {

constexpr float kNan = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

struct DecodeCase {
    const char* name;
    glm::vec3 encoded;
    NormalConvention convention;
    glm::vec3 expected;  // unit, texture space (u, v, z)
};

// Green "up" (opengl) points toward the image's top row, which is -v; directx's green is +v.
const DecodeCase kDecodeCases[] = {
    {"flat", {0.5f, 0.5f, 1.0f}, NormalConvention::OpenGl, {0.0f, 0.0f, 1.0f}},
    {"flat_directx", {0.5f, 0.5f, 1.0f}, NormalConvention::DirectX, {0.0f, 0.0f, 1.0f}},
    {"red_is_plus_u", {1.0f, 0.5f, 0.5f}, NormalConvention::OpenGl, {1.0f, 0.0f, 0.0f}},
    {"red_is_plus_u_directx", {1.0f, 0.5f, 0.5f}, NormalConvention::DirectX, {1.0f, 0.0f, 0.0f}},
    {"opengl_green_is_minus_v", {0.5f, 1.0f, 0.5f}, NormalConvention::OpenGl, {0.0f, -1.0f, 0.0f}},
    {"directx_green_is_plus_v", {0.5f, 1.0f, 0.5f}, NormalConvention::DirectX, {0.0f, 1.0f, 0.0f}},
    {"renormalised", {0.75f, 0.5f, 0.75f}, NormalConvention::OpenGl, {0.70710678f, 0.0f, 0.70710678f}},
    {"short_vector_renormalised", {0.5f, 0.5f, 0.6f}, NormalConvention::OpenGl, {0.0f, 0.0f, 1.0f}},
    {"zero_is_flat", {0.5f, 0.5f, 0.5f}, NormalConvention::OpenGl, {0.0f, 0.0f, 1.0f}},
    {"black_texel", {0.0f, 0.0f, 0.0f}, NormalConvention::OpenGl, {-0.57735027f, 0.57735027f, -0.57735027f}},
    {"nan_is_flat", {kNan, 0.5f, 1.0f}, NormalConvention::OpenGl, {0.0f, 0.0f, 1.0f}},
    {"infinity_is_flat", {0.5f, kInf, 1.0f}, NormalConvention::DirectX, {0.0f, 0.0f, 1.0f}},
};

class NormalDecode : public testing::TestWithParam<DecodeCase> {};

TEST_P(NormalDecode, GivesTheUnitTextureSpaceNormal) {
    const DecodeCase& c = GetParam();
    const glm::vec3 n = decodeNormal(c.encoded, c.convention);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(n[k], c.expected[k], 1e-6f) << "component " << k;
    EXPECT_NEAR(glm::length(n), 1.0f, 1e-6f);
}

INSTANTIATE_TEST_SUITE_P(Table, NormalDecode, testing::ValuesIn(kDecodeCases),
                         [](const testing::TestParamInfo<DecodeCase>& i) { return std::string(i.param.name); });

TEST(NormalMap, EncodeInvertsDecodeInBothConventions) {
    for (NormalConvention c : {NormalConvention::OpenGl, NormalConvention::DirectX})
        for (glm::vec3 n : {glm::vec3(0.3f, -0.4f, 0.866f), glm::vec3(-0.6f, 0.0f, 0.8f), glm::vec3(0.0f, 0.6f, 0.8f)}) {
            n = glm::normalize(n);
            const glm::vec3 back = decodeNormal(encodeNormal(n, c), c);
            for (int k = 0; k < 3; ++k) EXPECT_NEAR(back[k], n[k], 1e-6f) << normalConventionName(c);
        }
    // The two conventions store the same normal with green mirrored about 0.5.
    const glm::vec3 n = glm::normalize(glm::vec3(0.2f, 0.5f, 0.8f));
    EXPECT_NEAR(encodeNormal(n, NormalConvention::OpenGl).y, 1.0f - encodeNormal(n, NormalConvention::DirectX).y, 1e-6f);
}

TEST(NormalMap, DecodesEveryTexelAndIgnoresAlpha) {
    Image rgba(2, 1, 4);
    const float texels[] = {1.0f, 0.5f, 0.5f, 0.25f, kNan, kNan, kNan, 0.75f};
    for (int i = 0; i < 8; ++i) rgba.pixels[size_t(i)] = texels[i];
    const Image n = decodeNormalMap(rgba, NormalConvention::OpenGl);
    ASSERT_EQ(n.channels, 3);
    ASSERT_EQ(n.width, 2);
    EXPECT_EQ(glm::vec3(n.at(0, 0, 0), n.at(0, 0, 1), n.at(0, 0, 2)), glm::vec3(1.0f, 0.0f, 0.0f));
    EXPECT_EQ(glm::vec3(n.at(1, 0, 0), n.at(1, 0, 1), n.at(1, 0, 2)), glm::vec3(0.0f, 0.0f, 1.0f));
    EXPECT_THROW(decodeNormalMap(Image(1, 1, 2), NormalConvention::OpenGl), std::invalid_argument);
}

}  // namespace
}  // namespace plab::test
