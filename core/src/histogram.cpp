// SPDX-License-Identifier: LGPL-2.1-or-later
// Histograms of index-map rectangles and of the target box and its background ring.
#include "colorhisttrack/histogram.h"

namespace cht
{

void accumulateHistogram(const IndexMap &map, const Box &rect, Histogram &histogram)
{
    for (int y = rect.y; y < rect.y + rect.height; ++y) {
        const std::uint16_t *p = map.ptr(rect.x, y);
        for (int i = 0; i < rect.width; ++i)
            ++histogram[p[i]];
    }
}

ModelHistograms computeModelHistograms(
    const IndexMap &map, const Box &target, int border, const Box &bounds, std::uint32_t binCount)
{
    ModelHistograms result;
    result.target.assign(binCount, 0);
    result.background.assign(binCount, 0);
    const Box inner = intersect(target, bounds);
    accumulateHistogram(map, inner, result.target);
    // B = (outer rectangle minus T) within D, accumulated from the ring's own pixels: the rows
    // of the outer rectangle above and below T, and on T's rows the parts left and right of it
    // (the same counts as the outer rectangle's histogram minus T's, with fewer pixels read).
    const Box outer = intersect(expand(target, border), bounds);
    if (inner.empty()) {
        accumulateHistogram(map, outer, result.background);
        return result;
    }
    accumulateHistogram(
        map, Box{outer.x, outer.y, outer.width, inner.y - outer.y}, result.background);
    accumulateHistogram(
        map, Box{outer.x, inner.y, inner.x - outer.x, inner.height}, result.background);
    accumulateHistogram(map,
        Box{inner.x + inner.width, inner.y, outer.x + outer.width - (inner.x + inner.width),
            inner.height},
        result.background);
    accumulateHistogram(map,
        Box{outer.x, inner.y + inner.height, outer.width,
            outer.y + outer.height - (inner.y + inner.height)},
        result.background);
    return result;
}

} // namespace cht
