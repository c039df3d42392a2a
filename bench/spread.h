// SPDX-License-Identifier: LGPL-2.1-or-later
// The speed table's crowd: `count` boxes of bw x bh on a jittered grid over the frame,
// deterministic. Shared by chtbench (through the element) and chtcost (the core alone), so
// that both count the same crowd.
#pragma once

#include "colorhisttrack/types.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace chtbench
{

inline std::vector<cht::Box> spreadBoxes(int count, int width, int height, int bw, int bh)
{
    std::vector<cht::Box> out;
    const int cols
        = std::max(1, static_cast<int>(std::ceil(std::sqrt(count * double(width) / height))));
    const int rows = (count + cols - 1) / cols;
    for (int i = 0; i < count; ++i) {
        const int c = i % cols, r = i / cols;
        const double cx = (c + 0.5) * width / cols + ((i * 37) % 11 - 5);
        const double cy = (r + 0.5) * height / rows + ((i * 53) % 9 - 4);
        const int x = std::clamp(static_cast<int>(cx - bw / 2.0), 0, width - bw);
        const int y = std::clamp(static_cast<int>(cy - bh / 2.0), 0, height - bh);
        out.push_back(cht::Box{x, y, bw, bh});
    }
    return out;
}

} // namespace chtbench
