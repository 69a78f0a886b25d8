// Hand-made PNG files for the hostile-input tests: a valid signature, an IHDR that claims any size
// (8-bit grey), an IDAT with any payload, IEND; chunk CRCs computed (PNG spec, ISO 15948 5.5).
#pragma once

#include <cstdint>
#include <string>

namespace plab::test {

inline std::string pngBytes(uint32_t width, uint32_t height, const std::string& idat) {
    const auto be32 = [](uint32_t v) {
        return std::string{char(v >> 24), char(v >> 16), char(v >> 8), char(v)};
    };
    const auto crc = [](const std::string& data) {
        uint32_t c = 0xFFFFFFFFu;
        for (unsigned char byte : data) {
            c ^= byte;
            for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
        }
        return c ^ 0xFFFFFFFFu;
    };
    const auto chunk = [&](const std::string& type, const std::string& data) {
        return be32(uint32_t(data.size())) + type + data + be32(crc(type + data));
    };
    const std::string ihdr = be32(width) + be32(height) + std::string{8, 0, 0, 0, 0};
    return std::string("\x89PNG\r\n\x1a\n", 8) + chunk("IHDR", ihdr) + chunk("IDAT", idat) + chunk("IEND", "");
}

}  // namespace plab::test
