/* SPDX-License-Identifier: LGPL-2.1-or-later */
/* The colour-fingerprint metadata colorhisttrack attaches per target and frame (public API). */
#pragma once

#include <gst/gst.h>

G_BEGIN_DECLS

/**
 * GstChtColorSpace:
 * The colour space a fingerprint's colour indices refer to (the `color-space` property).
 */
typedef enum {
    GST_CHT_COLOR_SPACE_RGB = 0,
    GST_CHT_COLOR_SPACE_HSV = 1,
    GST_CHT_COLOR_SPACE_LAB = 2,
    GST_CHT_COLOR_SPACE_YUV = 3,
} GstChtColorSpace;

/**
 * GstChtFingerprintMeta:
 * @meta: parent
 * @target_id: the id the target has in the ROI meta
 * @x, @y, @width, @height: the target box in this buffer's pixel space
 * @search_radius: the search radius m used for this frame (pixels)
 * @color_bits: k, bits per channel
 * @channels: 3 for colour formats, 1 for GRAY8
 * @color_space: what the colour index means
 * @w_max: the cap of the weights
 * @confidence: the target's confidence in this frame, 0..1
 * @weights: 2^(channels*k) weights as native-endian gdouble, index p(f(colour)) of eq. 5;
 *   shared between buffers (never copied when the meta is copied).
 *
 * How to map a pixel to its weight: reduce each channel of the pixel in @color_space with
 * `c >> (8 - k)` and index @weights with `c1 << 2k | c2 << k | c3` (grey: `c >> (8 - k)`).
 */
typedef struct {
    GstMeta meta;
    guint target_id;
    gint x, y, width, height;
    gint search_radius;
    guint color_bits;
    guint channels;
    GstChtColorSpace color_space;
    gdouble w_max;
    gdouble confidence;
    GBytes *weights;
} GstChtFingerprintMeta;

GType gst_cht_fingerprint_meta_api_get_type(void);
#define GST_CHT_FINGERPRINT_META_API_TYPE (gst_cht_fingerprint_meta_api_get_type())

const GstMetaInfo *gst_cht_fingerprint_meta_get_info(void);
#define GST_CHT_FINGERPRINT_META_INFO (gst_cht_fingerprint_meta_get_info())

/* Adds a fingerprint meta; takes a reference to @weights. */
GstChtFingerprintMeta *gst_buffer_add_cht_fingerprint_meta(
    GstBuffer *buffer, guint target_id, gint x, gint y, gint width, gint height, GBytes *weights);

/* The fingerprint meta of @target_id on @buffer, or NULL. */
GstChtFingerprintMeta *gst_buffer_get_cht_fingerprint_meta_for_id(
    GstBuffer *buffer, guint target_id);

/* The weight of @index, or 0 when out of range. */
gdouble gst_cht_fingerprint_meta_weight(const GstChtFingerprintMeta *meta, guint index);

G_END_DECLS
