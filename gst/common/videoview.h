// SPDX-License-Identifier: LGPL-2.1-or-later
// Bridges GStreamer video frames and the core's image views (shared by the plugin's elements).
#pragma once

#include <gst/video/video.h>

#include <optional>

#include "colorhisttrack/image.h"
#include "colorhisttrack/quantize.h"
#include "gstchtfingerprintmeta.h"

namespace chtgst
{

// The core format for a GStreamer video format, or nullopt if the core cannot read it.
std::optional<cht::PixelFormat> toPixelFormat(GstVideoFormat format);
// A non-owning view of a mapped frame.
cht::ImageView viewOf(const GstVideoFrame &frame);

// The caps string listing every format the core reads.
// Native YUV first: decoders and cameras then hand their own format over without converting.
#define CHT_VIDEO_FORMATS                                                                          \
    "{ I420, NV12, RGB, BGR, RGBx, BGRx, xRGB, xBGR, RGBA, BGRA, ARGB, ABGR, GRAY8 }"

// The colour-space enum of the properties and the meta, and the core's.
cht::ColorSpace toCoreSpace(GstChtColorSpace space);
GstChtColorSpace toGstSpace(cht::ColorSpace space);

// Adds "sink" and "src" always pads for every format the core reads (the in-place filters).
void addVideoPadTemplates(GstElementClass *klass);

} // namespace chtgst
