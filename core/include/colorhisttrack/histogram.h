// SPDX-License-Identifier: LGPL-2.1-or-later
// Colour histograms H_M (paper eq. 4) of the target box T and the background ring B (eq. 6).
#pragma once

#include <cstdint>
#include <vector>

#include "colorhisttrack/quantize.h"
#include "colorhisttrack/types.h"

namespace cht
{

using Histogram = std::vector<std::uint32_t>;

// Adds the indices of `rect` (which must lie inside map.region()) to `histogram`.
void accumulateHistogram(const IndexMap &map, const Box &rect, Histogram &histogram);

// H_T and H_B for target box `target` and ring width b inside an image of size `bounds`:
// B = (expand(T, b) minus T) intersected with D. `map` must cover expand(T, b) clipped to D.
struct ModelHistograms {
    Histogram target; // H_T
    Histogram background; // H_B
};
ModelHistograms computeModelHistograms(
    const IndexMap &map, const Box &target, int border, const Box &bounds, std::uint32_t binCount);

} // namespace cht
