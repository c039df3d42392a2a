// SPDX-License-Identifier: LGPL-2.1-or-later
// Parsing and printing the "x,y,w,h;x,y,w,h" box lists that properties take.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "colorhisttrack/types.h"

namespace cht
{

// Parses boxes separated by ';', each four integers separated by ','. Spaces around numbers
// are allowed, an empty string (or one of spaces) is an empty list. Width and height must be
// positive. On failure returns nullopt and says in `error` which box and which field is wrong.
std::optional<std::vector<Box>> parseBoxList(std::string_view text, std::string *error);
std::string formatBoxList(const std::vector<Box> &boxes);

} // namespace cht
