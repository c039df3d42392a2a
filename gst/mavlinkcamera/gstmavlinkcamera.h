/* SPDX-License-Identifier: LGPL-2.1-or-later */
/* The mavlinkcamera element: the pipeline as a MAVLink camera component with visual tracking. */
#pragma once

#include <gst/base/gstbasetransform.h>
#include <gst/gst.h>

G_BEGIN_DECLS

#define GST_TYPE_MAVLINK_CAMERA (gst_mavlink_camera_get_type())
G_DECLARE_FINAL_TYPE(GstMavlinkCamera, gst_mavlink_camera, GST, MAVLINK_CAMERA, GstBaseTransform)

typedef enum {
    GST_MAVLINK_CAMERA_TRANSPORT_UDP = 0,
    GST_MAVLINK_CAMERA_TRANSPORT_SERIAL = 1,
} GstMavlinkCameraTransport;

GType gst_mavlink_camera_transport_get_type(void);

GST_ELEMENT_REGISTER_DECLARE(mavlinkcamera);

G_END_DECLS
