// SPDX-License-Identifier: LGPL-2.1-or-later
// The project's one JSON value writer (strings, numbers, null), used by chtmetapublish's lines
// and the benchmark's results file; each lays out its own objects. Standard C++ only, and
// independent of the locale: numbers are written as printf would in the "C" locale.
#pragma once

#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>
#include <string_view>

namespace chtjson
{

// Appends `s` (UTF-8) as a JSON string: the quote and the backslash escaped with a backslash,
// every other control character as \u00XX.
inline void appendString(std::string &out, std::string_view s)
{
    out += '"';
    for (const char ch : s) {
        const auto c = static_cast<unsigned char>(ch);
        if (c == '"' || c == '\\') {
            out += '\\';
            out += ch;
        } else if (c < 0x20) {
            char esc[8];
            std::snprintf(esc, sizeof esc, "\\u%04x", c);
            out += esc;
        } else {
            out += ch;
        }
    }
    out += '"';
}

// How a number is written: six decimals (printf's %.6f) or six significant digits (%.6g).
enum class Digits { Fixed6, Significant6 };

// Appends `v`, or null when it is not finite (JSON has no NaN or infinity).
inline void appendNumber(std::string &out, double v, Digits digits)
{
    if (!std::isfinite(v)) {
        out += "null";
        return;
    }
    char buf[400]; // %.6f of the largest double: 309 digits, the point and six decimals
    const auto r = digits == Digits::Fixed6
        ? std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, 6)
        : std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 6);
    out.append(buf, r.ptr);
}

} // namespace chtjson
