// SPDX-License-Identifier: LGPL-2.1-or-later
// colorhisttrack's one debug category, "colorhisttrack", shared by the element and its parts
// (GST_DEBUG=colorhisttrack:5 shows both).
#pragma once

#include <gst/gst.h>

GST_DEBUG_CATEGORY_EXTERN(cht_debug);

namespace chtgst
{

// Creates the category once; any thread, any number of times.
void initDebugCategory();

} // namespace chtgst
