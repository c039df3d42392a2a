/* SPDX-License-Identifier: LGPL-2.1-or-later */
/* The chtmetapublish element: each frame's targets as one JSON line to a file, stdout or UDP. */
#pragma once

#include <gst/base/gstbasetransform.h>
#include <gst/gst.h>

G_BEGIN_DECLS

#define GST_TYPE_CHT_META_PUBLISH (gst_cht_meta_publish_get_type())
G_DECLARE_FINAL_TYPE(
    GstChtMetaPublish, gst_cht_meta_publish, GST, CHT_META_PUBLISH, GstBaseTransform)

typedef enum {
    GST_CHT_META_PUBLISH_METHOD_FILE = 0,
    GST_CHT_META_PUBLISH_METHOD_STDOUT = 1,
    GST_CHT_META_PUBLISH_METHOD_UDP = 2,
} GstChtMetaPublishMethod;

GType gst_cht_meta_publish_method_get_type(void);

typedef enum {
    GST_CHT_META_PUBLISH_FORMAT_COLORHISTTRACK = 0,
    GST_CHT_META_PUBLISH_FORMAT_GVA = 1,
} GstChtMetaPublishFormat;

GType gst_cht_meta_publish_format_get_type(void);

GST_ELEMENT_REGISTER_DECLARE(chtmetapublish);

G_END_DECLS
