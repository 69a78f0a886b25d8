// Bytes -> plab::parsePreset (files need not exist). A PresetError is the documented refusal;
// any other exception escaping, or a sanitizer report, is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "io/preset_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        (void)plab::parsePreset(text, "fuzz.json", /*checkFiles=*/false);
    } catch (const plab::PresetError&) {
    }
    return 0;
}
