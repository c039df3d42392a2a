// SPDX-License-Identifier: LGPL-2.1-or-later
// Box arithmetic and status names.
#include "colorhisttrack/types.h"

#include <algorithm>

namespace cht
{

Box intersect(const Box &a, const Box &b)
{
    const int x0 = std::max(a.x, b.x);
    const int y0 = std::max(a.y, b.y);
    const int x1 = std::min(a.x + a.width, b.x + b.width);
    const int y1 = std::min(a.y + a.height, b.y + b.height);
    if (x1 <= x0 || y1 <= y0)
        return Box{x0, y0, 0, 0};
    return Box{x0, y0, x1 - x0, y1 - y0};
}

Box expand(const Box &box, int by)
{
    return Box{box.x - by, box.y - by, box.width + 2 * by, box.height + 2 * by};
}

bool contains(const Box &outer, const Box &inner)
{
    return inner.x >= outer.x && inner.y >= outer.y
        && inner.x + inner.width <= outer.x + outer.width
        && inner.y + inner.height <= outer.y + outer.height;
}

double overlap(const Box &a, const Box &b)
{
    if (a.empty() || b.empty())
        return 0.0;
    const double inter = static_cast<double>(intersect(a, b).area());
    const double uni = static_cast<double>(a.area()) + static_cast<double>(b.area()) - inter;
    return uni > 0 ? inter / uni : 0.0;
}

const char *statusCodeName(StatusCode code)
{
    switch (code) {
    case StatusCode::Ok:
        return "ok";
    case StatusCode::InvalidArgument:
        return "invalid argument";
    case StatusCode::EmptyBox:
        return "empty box";
    case StatusCode::BoxOutsideImage:
        return "box outside image";
    case StatusCode::UnsupportedFormat:
        return "unsupported format";
    case StatusCode::ImageMismatch:
        return "image mismatch";
    case StatusCode::NotInitialized:
        return "not initialized";
    }
    return "unknown";
}

} // namespace cht
