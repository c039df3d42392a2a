// SPDX-License-Identifier: LGPL-2.1-or-later
// Shape and size adaptation of the box from the significant colours around its borders.
#include "colorhisttrack/adapt.h"

#include <algorithm>

namespace cht
{

namespace
{

// Significant pixels in the column x (rows y0..y1-1) or the row y (columns x0..x1-1).
int columnCount(const IndexMap &map, const std::vector<char> &significant, int x, int y0, int y1)
{
    int n = 0;
    for (int y = y0; y < y1; ++y)
        n += significant[map.at(x, y)];
    return n;
}

int rowCount(const IndexMap &map, const std::vector<char> &significant, int y, int x0, int x1)
{
    int n = 0;
    for (int x = x0; x < x1; ++x)
        n += significant[map.at(x, y)];
    return n;
}

// How far one border moves: positive = outwards. `outside(k)` and `inside(k)` give the
// significant share of the k-th line outside (k = 1..) and inside (k = 0..) the border.
template <typename Outside, typename Inside>
int borderMove(Outside outside, Inside inside, int maxOut, int maxIn, double density)
{
    int out = 0;
    while (out < maxOut && outside(out + 1) >= kGrowDensity * density)
        ++out;
    if (out > 0)
        return out;
    int in = 0;
    while (in < maxIn && inside(in) < kShrinkDensity * density)
        ++in;
    return -in;
}

} // namespace

double ringObjectShare(const IndexMap &map, const Box &outer, const Box &inner,
    const Histogram &target, const Histogram &background)
{
    double targetTotal = 0, backgroundTotal = 0;
    for (std::uint32_t v : target)
        targetTotal += v;
    for (std::uint32_t v : background)
        backgroundTotal += v;
    const Box ring = intersect(outer, map.region());
    double sum = 0;
    long long n = 0;
    for (int y = ring.y; y < ring.y + ring.height; ++y)
        for (int x = ring.x; x < ring.x + ring.width; ++x) {
            if (x >= inner.x && x < inner.x + inner.width && y >= inner.y
                && y < inner.y + inner.height)
                continue;
            const std::uint32_t c = map.at(x, y);
            const double t = targetTotal > 0 ? target[c] / targetTotal : 0.0;
            const double b = backgroundTotal > 0 ? background[c] / backgroundTotal : 0.0;
            sum += t + b > 0 ? t / (t + b) : 0.5;
            ++n;
        }
    return n > 0 ? sum / static_cast<double>(n) : 0.5;
}

double significantDensity(
    const IndexMap &map, const Box &box, const std::vector<double> &weights, double weightThreshold)
{
    const Box inner = intersect(box, map.region());
    if (inner.empty())
        return 0.0;
    long long n = 0;
    for (int y = inner.y; y < inner.y + inner.height; ++y)
        for (int x = inner.x; x < inner.x + inner.width; ++x)
            n += weights[map.at(x, y)] >= weightThreshold ? 1 : 0;
    return static_cast<double>(n) / static_cast<double>(inner.area());
}

Box adaptBorders(const IndexMap &map, const Box &box, const std::vector<double> &weights,
    const AdaptParams &params, const Box &bounds, double referenceDensity)
{
    if (!params.enabled || box.empty())
        return box;
    std::vector<char> significant(weights.size());
    for (std::size_t i = 0; i < weights.size(); ++i)
        significant[i] = weights[i] >= params.weightThreshold ? 1 : 0;
    const Box area = intersect(map.region(), bounds);
    const Box inner = intersect(box, area);
    if (inner.empty())
        return box;

    long long inside = 0;
    for (int y = inner.y; y < inner.y + inner.height; ++y)
        inside += rowCount(map, significant, y, inner.x, inner.x + inner.width);
    if (inside == 0)
        return box;
    const double density = referenceDensity > 0.0
        ? referenceDensity
        : static_cast<double>(inside) / static_cast<double>(inner.area());

    const int l = inner.x, r = inner.x + inner.width; // columns l..r-1
    const int u = inner.y, d = inner.y + inner.height; // rows u..d-1
    const int step = std::max(0, params.maxStep);
    const int shrinkW = std::max(0, (inner.width - params.minSize) / 2);
    const int shrinkH = std::max(0, (inner.height - params.minSize) / 2);
    const double h = inner.height, w = inner.width;

    const int left
        = borderMove([&](int k) { return columnCount(map, significant, l - k, u, d) / h; },
            [&](int k) { return columnCount(map, significant, l + k, u, d) / h; },
            std::min(step, l - area.x), std::min(step, shrinkW), density);
    const int right
        = borderMove([&](int k) { return columnCount(map, significant, r - 1 + k, u, d) / h; },
            [&](int k) { return columnCount(map, significant, r - 1 - k, u, d) / h; },
            std::min(step, area.x + area.width - r), std::min(step, shrinkW), density);
    const int top = borderMove([&](int k) { return rowCount(map, significant, u - k, l, r) / w; },
        [&](int k) { return rowCount(map, significant, u + k, l, r) / w; },
        std::min(step, u - area.y), std::min(step, shrinkH), density);
    const int bottom
        = borderMove([&](int k) { return rowCount(map, significant, d - 1 + k, l, r) / w; },
            [&](int k) { return rowCount(map, significant, d - 1 - k, l, r) / w; },
            std::min(step, area.y + area.height - d), std::min(step, shrinkH), density);

    Box out{l - left, u - top, inner.width + left + right, inner.height + top + bottom};
    if (out.width < params.minSize || out.height < params.minSize)
        return box;
    return out;
}

} // namespace cht
