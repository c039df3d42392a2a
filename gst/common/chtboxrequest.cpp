// SPDX-License-Identifier: LGPL-2.1-or-later
#include "chtboxrequest.h"

#include <cmath>

namespace chtgst
{

cht::Box BoxRequest::toPixels(int frameWidth, int frameHeight) const
{
    if (!normalized)
        return cht::Box{static_cast<int>(std::lround(x)), static_cast<int>(std::lround(y)),
            static_cast<int>(std::lround(width)), static_cast<int>(std::lround(height))};
    const long x0 = std::lround(x * frameWidth), y0 = std::lround(y * frameHeight);
    const long x1 = std::lround((x + width) * frameWidth);
    const long y1 = std::lround((y + height) * frameHeight);
    return cht::Box{static_cast<int>(x0), static_cast<int>(y0), static_cast<int>(x1 - x0),
        static_cast<int>(y1 - y0)};
}

} // namespace chtgst
