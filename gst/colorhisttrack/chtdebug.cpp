// SPDX-License-Identifier: LGPL-2.1-or-later
#include "chtdebug.h"

GST_DEBUG_CATEGORY(cht_debug);

namespace chtgst
{

void initDebugCategory()
{
    static gsize done = 0;
    if (g_once_init_enter(&done)) {
        GST_DEBUG_CATEGORY_INIT(cht_debug, "colorhisttrack", 0, "colour-histogram tracker");
        g_once_init_leave(&done, 1);
    }
}

} // namespace chtgst
