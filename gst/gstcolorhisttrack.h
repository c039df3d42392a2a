/* SPDX-License-Identifier: LGPL-2.1-or-later */
/* The colorhisttrack element: colour-histogram tracking of many targets, in place. */
#pragma once

#include <gst/base/gstbasetransform.h>
#include <gst/gst.h>

G_BEGIN_DECLS

#define GST_TYPE_COLOR_HIST_TRACK (gst_color_hist_track_get_type())
G_DECLARE_FINAL_TYPE(
    GstColorHistTrack, gst_color_hist_track, GST, COLOR_HIST_TRACK, GstBaseTransform)

typedef enum {
    GST_COLOR_HIST_TRACK_METHOD_EXHAUSTIVE = 0,
    GST_COLOR_HIST_TRACK_METHOD_PARTICLE = 1,
    GST_COLOR_HIST_TRACK_METHOD_AUTO = 2,
} GstColorHistTrackMethod;

typedef enum {
    GST_COLOR_HIST_TRACK_UPDATES_EVERY_FRAME = 0,
    GST_COLOR_HIST_TRACK_UPDATES_ON_CHANGE = 1,
    GST_COLOR_HIST_TRACK_UPDATES_NONE = 2,
} GstColorHistTrackUpdates;

GType gst_color_hist_track_method_get_type(void);
GType gst_color_hist_track_updates_get_type(void);
GType gst_cht_color_space_get_type(void);

GST_ELEMENT_REGISTER_DECLARE(colorhisttrack);

G_END_DECLS
