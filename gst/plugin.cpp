// SPDX-License-Identifier: LGPL-2.1-or-later
// The colorhisttrack plugin: registers the elements that need no OpenCV (weightoverlay, which
// draws with OpenCV, is the chtoverlay plugin in overlayplugin.cpp).
#include <gst/gst.h>

#include "gstchtmetapublish.h"
#include "gstcolorhisttrack.h"
#include "gstmavlinkcamera.h"
#include "gsttileservo.h"

static gboolean plugin_init(GstPlugin *plugin)
{
    gboolean ok = FALSE;
    ok |= GST_ELEMENT_REGISTER(colorhisttrack, plugin);
    ok |= GST_ELEMENT_REGISTER(chtmetapublish, plugin);
    ok |= GST_ELEMENT_REGISTER(mavlinkcamera, plugin);
    ok |= GST_ELEMENT_REGISTER(tileservo, plugin);
    return ok;
}

GST_PLUGIN_DEFINE(GST_VERSION_MAJOR, GST_VERSION_MINOR, colorhisttrack,
    "Colour-histogram object tracking (Mueller & Mueller) with servo and metadata "
    "elements",
    plugin_init, PACKAGE_VERSION, "LGPL", "colorhisttrack", PACKAGE_ORIGIN)
