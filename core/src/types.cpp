// SPDX-License-Identifier: LGPL-2.1-or-later
// Box arithmetic and status names.
#include "colorhisttrack/types.h"

#include <algorithm>

namespace cht
{

namespace
{
// The far edges in 64 bits: x + width of a box near 2^31 does not fit an int.
long long rightEnd(const Box &b)
{
    return static_cast<long long>(b.x) + b.width;
}
long long bottomEnd(const Box &b)
{
    return static_cast<long long>(b.y) + b.height;
}
} // namespace

Box intersect(const Box &a, const Box &b)
{
    const int x0 = std::max(a.x, b.x);
    const int y0 = std::max(a.y, b.y);
    const long long x1 = std::min(rightEnd(a), rightEnd(b));
    const long long y1 = std::min(bottomEnd(a), bottomEnd(b));
    if (x1 <= x0 || y1 <= y0)
        return Box{x0, y0, 0, 0};
    // x1 - x0 is at most the narrower width, so it fits an int.
    return Box{x0, y0, static_cast<int>(x1 - x0), static_cast<int>(y1 - y0)};
}

Box expand(const Box &box, int by)
{
    const long long grow = 2LL * by;
    return Box{Box::saturate(static_cast<long long>(box.x) - by),
        Box::saturate(static_cast<long long>(box.y) - by),
        Box::saturate(static_cast<long long>(box.width) + grow),
        Box::saturate(static_cast<long long>(box.height) + grow)};
}

bool contains(const Box &outer, const Box &inner)
{
    return inner.x >= outer.x && inner.y >= outer.y && rightEnd(inner) <= rightEnd(outer)
        && bottomEnd(inner) <= bottomEnd(outer);
}

double overlap(const Box &a, const Box &b)
{
    if (a.empty() || b.empty())
        return 0.0;
    const double inter = static_cast<double>(intersect(a, b).area());
    const double uni = static_cast<double>(a.area()) + static_cast<double>(b.area()) - inter;
    return uni > 0 ? inter / uni : 0.0;
}

} // namespace cht
