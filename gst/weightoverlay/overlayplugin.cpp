// SPDX-License-Identifier: LGPL-2.1-or-later
// The chtoverlay plugin: weightoverlay, the one element that draws (with OpenCV), kept apart so
// that colorhisttrack and tileservo run without OpenCV installed.
#include <gst/gst.h>

#include "gstweightoverlay.h"

static gboolean plugin_init(GstPlugin *plugin)
{
    return GST_ELEMENT_REGISTER(weightoverlay, plugin);
}

GST_PLUGIN_DEFINE(GST_VERSION_MAJOR, GST_VERSION_MINOR, chtoverlay,
    "Draws colorhisttrack's fingerprint view, boxes and servo tile grid", plugin_init,
    PACKAGE_VERSION, "LGPL", "colorhisttrack", PACKAGE_ORIGIN)
