/* SPDX-License-Identifier: LGPL-2.1-or-later */
/* The weightoverlay element: the fingerprint view, boxes, ids and the tile grid. */
#pragma once

#include <gst/gst.h>
#include <gst/video/gstvideofilter.h>

G_BEGIN_DECLS

#define GST_TYPE_WEIGHT_OVERLAY (gst_weight_overlay_get_type())
G_DECLARE_FINAL_TYPE(GstWeightOverlay, gst_weight_overlay, GST, WEIGHT_OVERLAY, GstVideoFilter)

typedef enum {
    GST_WEIGHT_OVERLAY_REGION_NONE = 0,
    GST_WEIGHT_OVERLAY_REGION_BOX = 1,
    GST_WEIGHT_OVERLAY_REGION_SEARCH = 2,
    GST_WEIGHT_OVERLAY_REGION_FRAME = 3,
} GstWeightOverlayRegion;

typedef enum {
    GST_WEIGHT_OVERLAY_SCALE_LINEAR = 0,
    GST_WEIGHT_OVERLAY_SCALE_LOG = 1,
} GstWeightOverlayScale;

GType gst_weight_overlay_region_get_type(void);
GType gst_weight_overlay_scale_get_type(void);

GST_ELEMENT_REGISTER_DECLARE(weightoverlay);

G_END_DECLS
