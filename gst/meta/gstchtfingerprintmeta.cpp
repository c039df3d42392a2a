// SPDX-License-Identifier: LGPL-2.1-or-later
// Registration, copy and scale transforms of the fingerprint meta.
#include "gstchtfingerprintmeta.h"

#include "chtmetascale.h"

#include <gst/video/video.h>

#include <cmath>

static gboolean fingerprint_meta_init(GstMeta *meta, gpointer, GstBuffer *)
{
    auto *fp = reinterpret_cast<GstChtFingerprintMeta *>(meta);
    fp->target_id = 0;
    fp->x = fp->y = fp->width = fp->height = 0;
    fp->search_radius = 0;
    fp->color_bits = 0;
    fp->channels = 0;
    fp->color_space = GST_CHT_COLOR_SPACE_RGB;
    fp->w_max = 0.0;
    fp->confidence = 0.0;
    fp->weights = nullptr;
    return TRUE;
}

static void fingerprint_meta_free(GstMeta *meta, GstBuffer *)
{
    auto *fp = reinterpret_cast<GstChtFingerprintMeta *>(meta);
    g_clear_pointer(&fp->weights, g_bytes_unref);
}

static gboolean fingerprint_meta_transform(
    GstBuffer *dest, GstMeta *meta, GstBuffer *, GQuark type, gpointer data)
{
    auto *src = reinterpret_cast<GstChtFingerprintMeta *>(meta);
    gint x = src->x, y = src->y, w = src->width, h = src->height;
    if (!chtTransformBox(type, data, x, y, w, h))
        return FALSE;
    GstChtFingerprintMeta *dst
        = gst_buffer_add_cht_fingerprint_meta(dest, src->target_id, x, y, w, h, src->weights);
    dst->search_radius = src->search_radius;
    dst->color_bits = src->color_bits;
    dst->channels = src->channels;
    dst->color_space = src->color_space;
    dst->w_max = src->w_max;
    dst->confidence = src->confidence;
    return TRUE;
}

/**
 * gst_cht_fingerprint_meta_api_get_type:
 *
 * Returns: the API type of #GstChtFingerprintMeta, tagged `video` and `size`.
 */
GType gst_cht_fingerprint_meta_api_get_type(void)
{
    static GType type = 0;
    static const gchar *tags[] = {GST_META_TAG_VIDEO_STR, GST_META_TAG_VIDEO_SIZE_STR, nullptr};
    if (g_once_init_enter(&type)) {
        GType t = gst_meta_api_type_register("GstChtFingerprintMetaAPI", tags);
        g_once_init_leave(&type, t);
    }
    return type;
}

/**
 * gst_cht_fingerprint_meta_get_info:
 *
 * Returns: (transfer none): the #GstMetaInfo of #GstChtFingerprintMeta.
 */
const GstMetaInfo *gst_cht_fingerprint_meta_get_info(void)
{
    static const GstMetaInfo *info = nullptr;
    if (g_once_init_enter(&info)) {
        const GstMetaInfo *mi = gst_meta_register(GST_CHT_FINGERPRINT_META_API_TYPE,
            "GstChtFingerprintMeta", sizeof(GstChtFingerprintMeta), fingerprint_meta_init,
            fingerprint_meta_free, fingerprint_meta_transform);
        g_once_init_leave(&info, mi);
    }
    return info;
}

/**
 * gst_buffer_add_cht_fingerprint_meta:
 * @buffer: a writable #GstBuffer
 * @target_id: the target's id
 * @x: left edge of the box in pixels
 * @y: top edge of the box in pixels
 * @width: box width in pixels
 * @height: box height in pixels
 * @weights: (nullable): the weights (native-endian gdouble); a reference is taken
 *
 * Attaches a fingerprint meta to @buffer.
 *
 * Returns: (transfer none): the meta, owned by @buffer.
 */
GstChtFingerprintMeta *gst_buffer_add_cht_fingerprint_meta(
    GstBuffer *buffer, guint target_id, gint x, gint y, gint width, gint height, GBytes *weights)
{
    g_return_val_if_fail(GST_IS_BUFFER(buffer), nullptr);
    auto *meta = reinterpret_cast<GstChtFingerprintMeta *>(
        gst_buffer_add_meta(buffer, GST_CHT_FINGERPRINT_META_INFO, nullptr));
    meta->target_id = target_id;
    meta->x = x;
    meta->y = y;
    meta->width = width;
    meta->height = height;
    meta->weights = weights ? g_bytes_ref(weights) : nullptr;
    return meta;
}

/**
 * gst_buffer_get_cht_fingerprint_meta_for_id:
 * @buffer: a #GstBuffer
 * @target_id: a target id
 *
 * Returns: (transfer none) (nullable): the fingerprint meta of @target_id, or %NULL.
 */
GstChtFingerprintMeta *gst_buffer_get_cht_fingerprint_meta_for_id(
    GstBuffer *buffer, guint target_id)
{
    gpointer state = nullptr;
    GstMeta *meta;
    while ((meta
        = gst_buffer_iterate_meta_filtered(buffer, &state, GST_CHT_FINGERPRINT_META_API_TYPE))) {
        auto *fp = reinterpret_cast<GstChtFingerprintMeta *>(meta);
        if (fp->target_id == target_id)
            return fp;
    }
    return nullptr;
}

/**
 * gst_cht_fingerprint_meta_weight:
 * @meta: (nullable): a #GstChtFingerprintMeta
 * @index: a colour index, see #GstChtFingerprintMeta
 *
 * Returns: the weight of @index, or 0 when out of range.
 */
gdouble gst_cht_fingerprint_meta_weight(const GstChtFingerprintMeta *meta, guint index)
{
    if (!meta || !meta->weights)
        return 0.0;
    gsize size = 0;
    const auto *w = static_cast<const gdouble *>(g_bytes_get_data(meta->weights, &size));
    return index < size / sizeof(gdouble) ? w[index] : 0.0;
}
