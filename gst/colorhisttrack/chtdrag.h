// SPDX-License-Identifier: LGPL-2.1-or-later
// The mouse in the video window: a left-button drag draws a new target's box, a right-click
// on a target removes it. Plain logic, fed with navigation events' button and coordinates.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "colorhisttrack/types.h"

namespace chtgst
{

class Drag
{
public:
    // Smallest drag, in pixels each way, that starts a target (smaller ones are clicks).
    static constexpr double kMinDrag = 4.0;

    struct Action {
        enum class Kind { None, Add, Remove } kind = Kind::None;
        cht::Box box; // Add: the box drawn
        std::uint32_t id = 0; // Remove: the target clicked
    };

    // A button went down at (x, y). Button 1 starts a drag; button 3 removes the smallest
    // of `targets` under the pointer.
    Action press(int button, double x, double y,
        const std::vector<std::pair<std::uint32_t, cht::Box>> &targets);
    // A button came up at (x, y). Ends a drag of button 1: a box of at least kMinDrag each
    // way between the two corners, drawn in either direction, is a new target.
    Action release(int button, double x, double y);
    // Forgets a drag in progress (stream restarted).
    void reset() { active_ = false; }

private:
    bool active_ = false;
    double x0_ = 0.0, y0_ = 0.0;
};

} // namespace chtgst
