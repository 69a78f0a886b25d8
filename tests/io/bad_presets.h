// The table of bad presets (tests/io/preset_io_test.cpp): each case's text and the one-line message
// the reader must give. tests/io/preset_schema_test.cpp checks the generated schema refuses them too.
#pragma once

#include <string>
#include <vector>

namespace plab {

struct BadCase {
    std::string name;
    std::string json;
    std::string expected;  // part of the message; "@DIR@" stands for the test's folder
};

std::vector<BadCase> badCases();

}  // namespace plab
