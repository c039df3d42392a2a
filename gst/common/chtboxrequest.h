// SPDX-License-Identifier: LGPL-2.1-or-later
// A box as a client asks for it: in pixels, or normalised to the frame. One rounding to whole
// pixels for every element that turns a request into a box (colorhisttrack's inbox, and
// mavlinkcamera checking a ground station's box before it sends it upstream).
#pragma once

#include "colorhisttrack/types.h"

namespace chtgst
{

// A box in pixels, or normalised to the frame (0..1 each way), as a client sends it.
struct BoxRequest {
    double x = 0.0, y = 0.0, width = 0.0, height = 0.0;
    bool normalized = false;

    static BoxRequest pixels(const cht::Box &b)
    {
        return {static_cast<double>(b.x), static_cast<double>(b.y), static_cast<double>(b.width),
            static_cast<double>(b.height), false};
    }
    // The box in pixels of a width x height frame: each edge rounded to the nearest pixel
    // (so a normalised box's width is x1 - x0 of its rounded edges, not its rounded width).
    cht::Box toPixels(int frameWidth, int frameHeight) const;
};

} // namespace chtgst
