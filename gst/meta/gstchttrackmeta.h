/* SPDX-License-Identifier: LGPL-2.1-or-later */
/* The tracking metadata colorhisttrack attaches per target and frame (public API, C and GI). */
#pragma once

#include <gst/gst.h>

G_BEGIN_DECLS

/**
 * GstChtTrackState:
 * @GST_CHT_TRACK_STATE_TRACKING: the target was found in this frame
 * @GST_CHT_TRACK_STATE_LOST: the target is lost: the box is where it was last seen
 *
 * The state of a tracked target in one frame. The nicks (`tracking`, `lost`) are stable.
 */
typedef enum {
    GST_CHT_TRACK_STATE_TRACKING = 0,
    GST_CHT_TRACK_STATE_LOST = 1,
} GstChtTrackState;

GType gst_cht_track_state_get_type(void);
#define GST_TYPE_CHT_TRACK_STATE (gst_cht_track_state_get_type())

typedef struct _GstChtTrackMeta GstChtTrackMeta;

/**
 * GstChtTrackMeta:
 * @meta: parent
 * @id: the target's id (stable while the target lives; the ROI meta's id)
 * @label: the target's class label as a quark (0: none), see gst_cht_track_meta_get_label()
 * @x: left edge of the box in this buffer's pixel space
 * @y: top edge of the box
 * @width: box width in pixels
 * @height: box height in pixels
 * @confidence: the target's confidence in this frame, 0..1
 * @state: tracking or lost
 * @first_seen: running time at which the target was first tracked (GST_CLOCK_TIME_NONE:
 *   unknown)
 * @roi_id: the id of this target's #GstVideoRegionOfInterestMeta on the same buffer: the one
 *   colorhisttrack attaches for it, or the detector's box it tagged (whose id it set to the
 *   target's); -1 while it has none (lost)
 *
 * One tracked target on one buffer. Unlike the parameters of a #GstVideoRegionOfInterestMeta,
 * which GStreamer 1.22's converters drop, this meta survives `videoconvert` (copied) and
 * `videoscale` (tagged `video` and `size`: the box is scaled with the frame).
 */
struct _GstChtTrackMeta {
    GstMeta meta;
    guint id;
    GQuark label;
    gint x, y, width, height;
    gdouble confidence;
    GstChtTrackState state;
    GstClockTime first_seen;
    gint roi_id;
};

GType gst_cht_track_meta_api_get_type(void);
#define GST_CHT_TRACK_META_API_TYPE (gst_cht_track_meta_api_get_type())

const GstMetaInfo *gst_cht_track_meta_get_info(void);
#define GST_CHT_TRACK_META_INFO (gst_cht_track_meta_get_info())

GstChtTrackMeta *gst_buffer_add_cht_track_meta(GstBuffer *buffer, guint id, const gchar *label,
    gint x, gint y, gint width, gint height, gdouble confidence, GstChtTrackState state,
    GstClockTime first_seen);

GstChtTrackMeta *gst_buffer_get_cht_track_meta(GstBuffer *buffer, guint id);

GstChtTrackMeta *gst_buffer_iterate_cht_track_meta(GstBuffer *buffer, gpointer *state);

guint gst_buffer_get_n_cht_track_metas(GstBuffer *buffer);

GstChtTrackMeta *gst_buffer_get_cht_track_meta_nth(GstBuffer *buffer, guint index);

const gchar *gst_cht_track_meta_get_label(const GstChtTrackMeta *meta);

void gst_cht_track_meta_set_label(GstChtTrackMeta *meta, const gchar *label);

guint gst_cht_track_meta_get_id(const GstChtTrackMeta *meta);

gdouble gst_cht_track_meta_get_confidence(const GstChtTrackMeta *meta);

GstChtTrackState gst_cht_track_meta_get_state(const GstChtTrackMeta *meta);

void gst_cht_track_meta_get_box(
    const GstChtTrackMeta *meta, gint *x, gint *y, gint *width, gint *height);

GstClockTime gst_cht_track_meta_get_first_seen(const GstChtTrackMeta *meta);

gint gst_cht_track_meta_get_roi_id(const GstChtTrackMeta *meta);

G_END_DECLS
