// SPDX-License-Identifier: LGPL-2.1-or-later
// Border adjustment for shape and size (paper section 5).
#pragma once

#include <vector>

#include "colorhisttrack/quantize.h"
#include "colorhisttrack/tracker.h"

namespace cht
{

// Counts, per line perpendicular to each border, the pixels whose colour weight reaches
// params.weightThreshold ("significant"), on the border and on both sides of it, and moves
// each border so that the significant colours end up inside a box as small as possible:
// out by up to maxStep lines while the lines outside hold significant pixels at least at
// half the box's own density, in while the lines inside hold them below 15 % of it. A box
// with no significant pixel, or a move below minSize, is left as it is. `map` must cover
// expand(box, maxStep) within bounds.
Box adaptBorders(const IndexMap &map, const Box &box, const std::vector<double> &weights,
    const AdaptParams &params, const Box &bounds);

// The share of a line's pixels that are significant, relative to which borders move.
constexpr double kGrowDensity = 0.5;
constexpr double kShrinkDensity = 0.15;

} // namespace cht
