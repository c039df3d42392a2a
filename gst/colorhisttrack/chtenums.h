/* SPDX-License-Identifier: LGPL-2.1-or-later */
/* colorhisttrack's enum properties: a part of their own, so that the property table (a part)
 * and the element header both include them and no part includes the element's header. */
#pragma once

#include <glib-object.h>

G_BEGIN_DECLS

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
/* GstChtColorSpace itself is the fingerprint meta's (gstchtfingerprintmeta.h); its GType is the
 * plugin's, registered here for the color-space property. */
GType gst_cht_color_space_get_type(void);

G_END_DECLS
