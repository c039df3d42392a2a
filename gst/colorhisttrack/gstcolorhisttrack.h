/* SPDX-License-Identifier: LGPL-2.1-or-later */
/* The colorhisttrack element: colour-histogram tracking of many targets, in place. */
#pragma once

#include <gst/base/gstbasetransform.h>
#include <gst/gst.h>

#include "chtenums.h"

G_BEGIN_DECLS

#define GST_TYPE_COLOR_HIST_TRACK (gst_color_hist_track_get_type())
G_DECLARE_FINAL_TYPE(
    GstColorHistTrack, gst_color_hist_track, GST, COLOR_HIST_TRACK, GstBaseTransform)

GST_ELEMENT_REGISTER_DECLARE(colorhisttrack);

G_END_DECLS
