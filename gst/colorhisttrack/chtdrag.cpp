// SPDX-License-Identifier: LGPL-2.1-or-later
// Mouse drags and right-clicks turned into target commands.
#include "chtdrag.h"

#include <algorithm>

namespace chtgst
{

Drag::Action Drag::press(
    int button, double x, double y, const std::vector<std::pair<std::uint32_t, cht::Box>> &targets)
{
    Action action;
    if (button == 1) {
        active_ = true;
        x0_ = x;
        y0_ = y;
    } else if (button == 3) {
        long long hitArea = 0;
        for (const auto &[id, b] : targets)
            if (x >= b.x && x < b.x + b.width && y >= b.y && y < b.y + b.height
                && (action.id == 0 || b.area() < hitArea)) {
                action.id = id;
                hitArea = b.area();
            }
        if (action.id)
            action.kind = Action::Kind::Remove;
    }
    return action;
}

Drag::Action Drag::release(int button, double x, double y)
{
    Action action;
    if (button != 1 || !active_)
        return action;
    active_ = false;
    const double x0 = std::min(x0_, x), x1 = std::max(x0_, x);
    const double y0 = std::min(y0_, y), y1 = std::max(y0_, y);
    if (x1 - x0 >= kMinDrag && y1 - y0 >= kMinDrag) {
        action.kind = Action::Kind::Add;
        action.box = cht::Box{static_cast<int>(x0), static_cast<int>(y0), static_cast<int>(x1 - x0),
            static_cast<int>(y1 - y0)};
    }
    return action;
}

} // namespace chtgst
