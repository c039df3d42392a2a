// SPDX-License-Identifier: LGPL-2.1-or-later
// Warnings about refused property values, one scheme for every element. gst-launch-1.0 sets
// properties before it adds the element to a pipeline, so there may be no bus yet: then the
// warning goes to the log at once (g_warning, which gst-launch prints, "<element>: text
// (detail)") and is kept until the element has a bus, where it is posted at the next state
// change. With a bus it is posted at once as a GST_RESOURCE_ERROR_SETTINGS warning message.
#pragma once

#include <gst/gst.h>

#include <string>
#include <vector>

#include "chtmutex.h"

namespace chtgst
{

class SettingWarnings
{
public:
    // Called without the element's other locks held (it may post).
    void warn(GstElement *element, const std::string &text, const std::string &detail = {});
    // Posts the kept warnings once the element has a bus (call from change_state, or start).
    void postPending(GstElement *element);

private:
    struct Pending {
        std::string text, detail;
    };
    Mutex mutex_;
    std::vector<Pending> pending_ CHT_GUARDED_BY(mutex_);
};

} // namespace chtgst
