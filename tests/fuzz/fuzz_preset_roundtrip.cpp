// parse -> presetToJson -> parse -> presetToJson: a preset that reads once must write, read back
// and write the same text again (abort otherwise). PresetError on the first parse is a refusal;
// on the second it is a finding (the writer produced text its own reader rejects).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "io/preset_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    plab::Preset first;
    try {
        first = plab::parsePreset(text, "fuzz.json", /*checkFiles=*/false);
    } catch (const plab::PresetError&) {
        return 0;
    }
    const std::string once = plab::presetToJson(first, "fuzz.json");
    std::string twice;
    try {
        twice = plab::presetToJson(plab::parsePreset(once, "fuzz.json", /*checkFiles=*/false), "fuzz.json");
    } catch (const plab::PresetError& e) {
        std::fprintf(stderr, "plab fuzz: written preset does not read back: %s\n--- written:\n%s\n", e.what(),
                     once.c_str());
        std::abort();
    }
    if (once != twice) {
        std::fprintf(stderr, "plab fuzz: round trip differs\n--- first write:\n%s\n--- second write:\n%s\n",
                     once.c_str(), twice.c_str());
        std::abort();
    }
    return 0;
}
