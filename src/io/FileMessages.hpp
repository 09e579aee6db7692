// What the particle-file readers say about a bad file: an InputError naming it, text of the
// file quoted safely in the message, numbers in their shortest exact form.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <string_view>

#include "core/error/InputError.hpp"

namespace pcisph::io {

[[noreturn]] inline void fileError(const std::filesystem::path& file, const std::string& what)
{
    throw InputError(file.string(), 0, what);
}

/// Text of the file quoted in a message: at most 40 characters, anything unprintable (a NUL
/// above all, which would end what()) shown as '?'.
inline std::string shown(std::string_view text)
{
    std::string out(text.substr(0, 40));
    for (char& c : out)
        if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
    return out;
}

/// The shortest decimal that reads back as exactly `v` (0.05, never 0.050000000000000003).
inline std::string shortestDecimal(double v)
{
    char buf[40];
    for (int precision = 1; precision <= 17; ++precision) {
        std::snprintf(buf, sizeof buf, "%.*g", precision, v);
        if (std::strtod(buf, nullptr) == v) break;
    }
    return buf;
}

} // namespace pcisph::io
