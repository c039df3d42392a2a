// SPDX-License-Identifier: LGPL-2.1-or-later
// Registration, copy and scale transforms, and accessors of the tracking meta.
#include "gstchttrackmeta.h"

#include "chtmetascale.h"

#include <gst/video/video.h>

#include <algorithm>
#include <cmath>

/**
 * SECTION:gstchttrackmeta
 * @title: GstChtTrackMeta
 * @short_description: the id, box, confidence and state of a tracked target on a buffer
 *
 * colorhisttrack attaches one #GstChtTrackMeta per target and frame. Read it in C with
 * gst_buffer_get_cht_track_meta() or gst_buffer_iterate_cht_track_meta(), from Python
 * (`gi.require_version("GstCht", "1.0")`) with `GstCht.buffer_get_n_cht_track_metas()` and
 * `GstCht.buffer_get_cht_track_meta_nth()`.
 *
 * How GStreamer 1.22's `videoconvert` and `videoscale` (both GstVideoConvertScale) treat it:
 * a meta whose tags are all among `video`, `orientation` and `size` and that has the `size`
 * tag gets the scale transform (#GST_VIDEO_META_TRANSFORM_IS_SCALE) from the input to the
 * output video info; a meta without tags is copied. The tags are `video` and `size`, so the
 * box is rescaled by `videoscale` and kept as it is by `videoconvert` (both call the scale
 * transform and then do not copy the meta again: gst-plugins-base
 * gst/videoconvertscale/gstvideoconvertscale.c, transform_meta; newer GStreamer first offers a
 * matrix transform, which this meta refuses, and then falls back to the scale one). Any other
 * transform (a crop) drops the meta rather than carry a box in the wrong pixel space. The scale
 * transform knows only the two frame sizes: when `videoscale add-borders=true` letterboxes a
 * changed aspect ratio, the box is stretched over the borders (the ROI meta has the same limit);
 * keep the aspect ratio or set `add-borders=false`.
 */

static gboolean track_meta_init(GstMeta *meta, gpointer, GstBuffer *)
{
    auto *tm = reinterpret_cast<GstChtTrackMeta *>(meta);
    tm->id = 0;
    tm->label = 0;
    tm->x = tm->y = tm->width = tm->height = 0;
    tm->confidence = 0.0;
    tm->state = GST_CHT_TRACK_STATE_TRACKING;
    tm->first_seen = GST_CLOCK_TIME_NONE;
    tm->roi_id = -1;
    return TRUE;
}

static gboolean track_meta_transform(
    GstBuffer *dest, GstMeta *meta, GstBuffer *, GQuark type, gpointer data)
{
    const auto *src = reinterpret_cast<const GstChtTrackMeta *>(meta);
    gint x = src->x, y = src->y, w = src->width, h = src->height;
    if (!chtTransformBox(type, data, x, y, w, h))
        return FALSE;
    auto *dst = reinterpret_cast<GstChtTrackMeta *>(
        gst_buffer_add_meta(dest, GST_CHT_TRACK_META_INFO, nullptr));
    if (!dst)
        return FALSE;
    dst->id = src->id;
    dst->label = src->label;
    dst->x = x;
    dst->y = y;
    dst->width = w;
    dst->height = h;
    dst->confidence = src->confidence;
    dst->state = src->state;
    dst->first_seen = src->first_seen;
    dst->roi_id = src->roi_id;
    return TRUE;
}

/**
 * gst_cht_track_state_get_type:
 *
 * Returns: the #GType of #GstChtTrackState (nicks `tracking` and `lost`).
 */
GType gst_cht_track_state_get_type(void)
{
    static GType type = 0;
    static const GEnumValue values[] = {
        {GST_CHT_TRACK_STATE_TRACKING, "The target was found in this frame", "tracking"},
        {GST_CHT_TRACK_STATE_LOST, "The target is lost; the box is where it was last seen", "lost"},
        {0, nullptr, nullptr},
    };
    if (g_once_init_enter(&type)) {
        GType t = g_enum_register_static("GstChtTrackState", values);
        g_once_init_leave(&type, t);
    }
    return type;
}

/**
 * gst_cht_track_meta_api_get_type:
 *
 * Returns: the API type of #GstChtTrackMeta, tagged `video` and `size`.
 */
GType gst_cht_track_meta_api_get_type(void)
{
    static GType type = 0;
    static const gchar *tags[] = {GST_META_TAG_VIDEO_STR, GST_META_TAG_VIDEO_SIZE_STR, nullptr};
    if (g_once_init_enter(&type)) {
        GType t = gst_meta_api_type_register("GstChtTrackMetaAPI", tags);
        g_once_init_leave(&type, t);
    }
    return type;
}

/**
 * gst_cht_track_meta_get_info:
 *
 * Returns: (transfer none): the #GstMetaInfo of #GstChtTrackMeta (registered on first use).
 */
const GstMetaInfo *gst_cht_track_meta_get_info(void)
{
    static const GstMetaInfo *info = nullptr;
    if (g_once_init_enter(&info)) {
        const GstMetaInfo *mi = gst_meta_register(GST_CHT_TRACK_META_API_TYPE, "GstChtTrackMeta",
            sizeof(GstChtTrackMeta), track_meta_init, nullptr, track_meta_transform);
        g_once_init_leave(&info, mi);
    }
    return info;
}

/**
 * gst_buffer_add_cht_track_meta:
 * @buffer: a writable #GstBuffer
 * @id: the target's id
 * @label: (nullable): the target's class label, or %NULL for none
 * @x: left edge of the box in pixels
 * @y: top edge of the box in pixels
 * @width: box width in pixels
 * @height: box height in pixels
 * @confidence: confidence, 0..1
 * @state: tracking or lost
 * @first_seen: running time the target was first tracked, or GST_CLOCK_TIME_NONE
 *
 * Attaches a tracking meta to @buffer; its @roi_id starts at -1.
 *
 * Returns: (transfer none): the meta, owned by @buffer.
 */
GstChtTrackMeta *gst_buffer_add_cht_track_meta(GstBuffer *buffer, guint id, const gchar *label,
    gint x, gint y, gint width, gint height, gdouble confidence, GstChtTrackState state,
    GstClockTime first_seen)
{
    g_return_val_if_fail(GST_IS_BUFFER(buffer), nullptr);
    g_return_val_if_fail(gst_buffer_is_writable(buffer), nullptr);
    auto *meta = reinterpret_cast<GstChtTrackMeta *>(
        gst_buffer_add_meta(buffer, GST_CHT_TRACK_META_INFO, nullptr));
    meta->id = id;
    meta->label = label ? g_quark_from_string(label) : 0;
    meta->x = x;
    meta->y = y;
    meta->width = width;
    meta->height = height;
    meta->confidence = confidence;
    meta->state = state;
    meta->first_seen = first_seen;
    return meta;
}

/**
 * gst_buffer_get_cht_track_meta:
 * @buffer: a #GstBuffer
 * @id: a target id
 *
 * Returns: (transfer none) (nullable): the tracking meta of target @id on @buffer, or %NULL.
 */
GstChtTrackMeta *gst_buffer_get_cht_track_meta(GstBuffer *buffer, guint id)
{
    g_return_val_if_fail(GST_IS_BUFFER(buffer), nullptr);
    gpointer state = nullptr;
    GstChtTrackMeta *meta;
    while ((meta = gst_buffer_iterate_cht_track_meta(buffer, &state)))
        if (meta->id == id)
            return meta;
    return nullptr;
}

/**
 * gst_buffer_iterate_cht_track_meta:
 * @buffer: a #GstBuffer
 * @state: (inout) (transfer none) (not nullable): an opaque iteration state, %NULL to start
 *
 * Walks the tracking metas of @buffer in the order they were added:
 * |[<!-- language="C" -->
 * gpointer state = NULL;
 * GstChtTrackMeta *meta;
 * while ((meta = gst_buffer_iterate_cht_track_meta (buffer, &state)))
 *   g_print ("%u %s\n", meta->id, gst_cht_track_meta_get_label (meta));
 * ]|
 *
 * Returns: (transfer none) (nullable): the next tracking meta, or %NULL at the end.
 */
GstChtTrackMeta *gst_buffer_iterate_cht_track_meta(GstBuffer *buffer, gpointer *state)
{
    g_return_val_if_fail(GST_IS_BUFFER(buffer), nullptr);
    g_return_val_if_fail(state != nullptr, nullptr);
    return reinterpret_cast<GstChtTrackMeta *>(
        gst_buffer_iterate_meta_filtered(buffer, state, GST_CHT_TRACK_META_API_TYPE));
}

/**
 * gst_buffer_get_n_cht_track_metas:
 * @buffer: a #GstBuffer
 *
 * Returns: how many tracking metas @buffer has.
 */
guint gst_buffer_get_n_cht_track_metas(GstBuffer *buffer)
{
    g_return_val_if_fail(GST_IS_BUFFER(buffer), 0);
    gpointer state = nullptr;
    guint n = 0;
    while (gst_buffer_iterate_cht_track_meta(buffer, &state))
        ++n;
    return n;
}

/**
 * gst_buffer_get_cht_track_meta_nth:
 * @buffer: a #GstBuffer
 * @index: 0 .. gst_buffer_get_n_cht_track_metas() - 1
 *
 * The index-based walk for bindings that cannot keep an iteration state.
 *
 * Returns: (transfer none) (nullable): the @index-th tracking meta of @buffer, or %NULL.
 */
GstChtTrackMeta *gst_buffer_get_cht_track_meta_nth(GstBuffer *buffer, guint index)
{
    g_return_val_if_fail(GST_IS_BUFFER(buffer), nullptr);
    gpointer state = nullptr;
    GstChtTrackMeta *meta;
    guint n = 0;
    while ((meta = gst_buffer_iterate_cht_track_meta(buffer, &state)))
        if (n++ == index)
            return meta;
    return nullptr;
}

/**
 * gst_cht_track_meta_get_label:
 * @meta: a #GstChtTrackMeta
 *
 * Returns: (transfer none) (nullable): the target's class label, or %NULL when it has none.
 */
const gchar *gst_cht_track_meta_get_label(const GstChtTrackMeta *meta)
{
    g_return_val_if_fail(meta != nullptr, nullptr);
    return meta->label ? g_quark_to_string(meta->label) : nullptr;
}

/**
 * gst_cht_track_meta_set_label:
 * @meta: a #GstChtTrackMeta
 * @label: (nullable): the class label, or %NULL for none
 *
 * Sets the target's class label.
 */
void gst_cht_track_meta_set_label(GstChtTrackMeta *meta, const gchar *label)
{
    g_return_if_fail(meta != nullptr);
    meta->label = label ? g_quark_from_string(label) : 0;
}

/**
 * gst_cht_track_meta_get_id:
 * @meta: a #GstChtTrackMeta
 *
 * Returns: the target's id.
 */
guint gst_cht_track_meta_get_id(const GstChtTrackMeta *meta)
{
    g_return_val_if_fail(meta != nullptr, 0);
    return meta->id;
}

/**
 * gst_cht_track_meta_get_confidence:
 * @meta: a #GstChtTrackMeta
 *
 * Returns: the target's confidence in this frame, 0..1.
 */
gdouble gst_cht_track_meta_get_confidence(const GstChtTrackMeta *meta)
{
    g_return_val_if_fail(meta != nullptr, 0.0);
    return meta->confidence;
}

/**
 * gst_cht_track_meta_get_state:
 * @meta: a #GstChtTrackMeta
 *
 * Returns: whether the target is tracked or lost in this frame.
 */
GstChtTrackState gst_cht_track_meta_get_state(const GstChtTrackMeta *meta)
{
    g_return_val_if_fail(meta != nullptr, GST_CHT_TRACK_STATE_LOST);
    return meta->state;
}

/**
 * gst_cht_track_meta_get_box:
 * @meta: a #GstChtTrackMeta
 * @x: (out) (optional): left edge in pixels
 * @y: (out) (optional): top edge in pixels
 * @width: (out) (optional): width in pixels
 * @height: (out) (optional): height in pixels
 *
 * The box in the pixel space of the buffer the meta is on.
 */
void gst_cht_track_meta_get_box(
    const GstChtTrackMeta *meta, gint *x, gint *y, gint *width, gint *height)
{
    g_return_if_fail(meta != nullptr);
    if (x)
        *x = meta->x;
    if (y)
        *y = meta->y;
    if (width)
        *width = meta->width;
    if (height)
        *height = meta->height;
}

/**
 * gst_cht_track_meta_get_first_seen:
 * @meta: a #GstChtTrackMeta
 *
 * Returns: the running time the target was first tracked, or GST_CLOCK_TIME_NONE.
 */
GstClockTime gst_cht_track_meta_get_first_seen(const GstChtTrackMeta *meta)
{
    g_return_val_if_fail(meta != nullptr, GST_CLOCK_TIME_NONE);
    return meta->first_seen;
}

/**
 * gst_cht_track_meta_get_roi_id:
 * @meta: a #GstChtTrackMeta
 *
 * Returns: the id of this target's ROI meta on the buffer (its own or the detection it tagged),
 *   or -1 while it has none.
 */
gint gst_cht_track_meta_get_roi_id(const GstChtTrackMeta *meta)
{
    g_return_val_if_fail(meta != nullptr, -1);
    return meta->roi_id;
}
