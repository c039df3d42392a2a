/* SPDX-License-Identifier: LGPL-2.1-or-later */
/* The tileservo sink: the target's tile as one byte per frame on a serial line. */
#pragma once

#include <gst/base/gstbasesink.h>
#include <gst/gst.h>

G_BEGIN_DECLS

#define GST_TYPE_TILE_SERVO (gst_tile_servo_get_type())
G_DECLARE_FINAL_TYPE(GstTileServo, gst_tile_servo, GST, TILE_SERVO, GstBaseSink)

typedef enum {
    GST_TILE_SERVO_ENCODING_TWOS_COMPLEMENT = 0,
    GST_TILE_SERVO_ENCODING_SIGN_MAGNITUDE = 1,
    GST_TILE_SERVO_ENCODING_OFFSET = 2,
} GstTileServoEncoding;

typedef enum {
    GST_TILE_SERVO_LOST_CENTRE = 0,
    GST_TILE_SERVO_LOST_VALUE = 1,
    GST_TILE_SERVO_LOST_NOTHING = 2,
} GstTileServoLostAction;

GType gst_tile_servo_encoding_get_type(void);
GType gst_tile_servo_lost_action_get_type(void);

GST_ELEMENT_REGISTER_DECLARE(tileservo);

G_END_DECLS
