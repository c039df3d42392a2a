// SPDX-License-Identifier: LGPL-2.1-or-later
// Border adjustment for shape and size (paper section 5).
#pragma once

#include <vector>

#include "colorhisttrack/histogram.h"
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
// `referenceDensity` > 0 replaces the box's own density as the yardstick (the tracker passes
// the density of the first, user-given box, so that a box cannot ratchet itself smaller or
// larger); 0 uses the current box's.
Box adaptBorders(const IndexMap &map, const Box &box, const std::vector<double> &weights,
    const AdaptParams &params, const Box &bounds, double referenceDensity = 0.0);

// The mean over the pixels of `outer` outside `inner` of P(object | colour) = p_T / (p_T + p_B),
// p_T and p_B the colour's shares of `target` (H_T) and `background` (H_B); a colour that
// neither holds counts 1/2. `inner` need not lie inside `outer`; map must cover `outer`. An empty
// ring gives 1/2.
double ringObjectShare(const IndexMap &map, const Box &outer, const Box &inner,
    const Histogram &target, const Histogram &background);

// The share of significant pixels in `box` (map must cover it).
double significantDensity(const IndexMap &map, const Box &box, const std::vector<double> &weights,
    double weightThreshold);

// Shares of significant pixels, relative to the yardstick density, at which borders move
// (0.5 out, 0.15 in: chosen on the benchmark; see docs/benchmarks.md).
constexpr double kGrowDensity = 0.5;
constexpr double kShrinkDensity = 0.15;

} // namespace cht
