// Normal-map decoding (core/normal_map.h).
#include "core/normal_map.h"

#include <cmath>
#include <stdexcept>

#include <glm/geometric.hpp>

namespace plab {

namespace {
// The image's green axis in texture space: up the image is -v (v grows down the file).
float greenToV(NormalConvention convention) { return convention == NormalConvention::OpenGl ? -1.0f : 1.0f; }
}  // namespace

glm::vec3 decodeNormal(glm::vec3 encoded, NormalConvention convention) {
    const glm::vec3 image = 2.0f * encoded - 1.0f;
    const glm::vec3 n(image.x, greenToV(convention) * image.y, image.z);
    const float len = glm::length(n);
    // Not `len > 0` alone: a NaN fails it, an infinity passes it and would divide to NaN.
    if (!(len > 1e-6f && len < 1e30f)) return {0.0f, 0.0f, 1.0f};
    return n / len;
}

Image decodeNormalMap(const Image& encoded, NormalConvention convention) {
    if (encoded.channels < 3) throw std::invalid_argument("a normal map needs 3 channels (RGB)");
    Image out(encoded.width, encoded.height, 3);
    for (int y = 0; y < encoded.height; ++y)
        for (int x = 0; x < encoded.width; ++x) {
            const glm::vec3 n =
                decodeNormal({encoded.at(x, y, 0), encoded.at(x, y, 1), encoded.at(x, y, 2)}, convention);
            for (int c = 0; c < 3; ++c) out.at(x, y, c) = n[c];
        }
    return out;
}

glm::vec3 encodeNormal(glm::vec3 normal, NormalConvention convention) {
    const glm::vec3 image(normal.x, greenToV(convention) * normal.y, normal.z);
    return 0.5f * image + 0.5f;
}

}  // namespace plab
