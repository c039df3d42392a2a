// SPDX-License-Identifier: LGPL-2.1-or-later
// GstVideoFrame to cht::ImageView.
#include "videoview.h"

namespace chtgst
{

std::optional<cht::PixelFormat> toPixelFormat(GstVideoFormat format)
{
    using cht::PixelFormat;
    switch (format) {
    case GST_VIDEO_FORMAT_RGB:
        return PixelFormat::RGB;
    case GST_VIDEO_FORMAT_BGR:
        return PixelFormat::BGR;
    case GST_VIDEO_FORMAT_RGBx:
        return PixelFormat::RGBx;
    case GST_VIDEO_FORMAT_BGRx:
        return PixelFormat::BGRx;
    case GST_VIDEO_FORMAT_xRGB:
        return PixelFormat::xRGB;
    case GST_VIDEO_FORMAT_xBGR:
        return PixelFormat::xBGR;
    case GST_VIDEO_FORMAT_RGBA:
        return PixelFormat::RGBA;
    case GST_VIDEO_FORMAT_BGRA:
        return PixelFormat::BGRA;
    case GST_VIDEO_FORMAT_ARGB:
        return PixelFormat::ARGB;
    case GST_VIDEO_FORMAT_ABGR:
        return PixelFormat::ABGR;
    case GST_VIDEO_FORMAT_GRAY8:
        return PixelFormat::GRAY8;
    case GST_VIDEO_FORMAT_I420:
        return PixelFormat::I420;
    case GST_VIDEO_FORMAT_NV12:
        return PixelFormat::NV12;
    default:
        return std::nullopt;
    }
}

cht::ImageView viewOf(const GstVideoFrame &frame)
{
    cht::ImageView view;
    view.format = toPixelFormat(GST_VIDEO_FRAME_FORMAT(&frame)).value_or(cht::PixelFormat::RGB);
    view.width = GST_VIDEO_FRAME_WIDTH(&frame);
    view.height = GST_VIDEO_FRAME_HEIGHT(&frame);
    const guint planes = GST_VIDEO_FRAME_N_PLANES(&frame);
    for (guint p = 0; p < planes && p < 3; ++p) {
        view.planes[p] = static_cast<const std::uint8_t *>(GST_VIDEO_FRAME_PLANE_DATA(&frame, p));
        view.strides[p] = GST_VIDEO_FRAME_PLANE_STRIDE(&frame, p);
    }
    return view;
}

cht::ColorSpace toCoreSpace(GstChtColorSpace space)
{
    switch (space) {
    case GST_CHT_COLOR_SPACE_HSV:
        return cht::ColorSpace::HSV;
    case GST_CHT_COLOR_SPACE_LAB:
        return cht::ColorSpace::Lab;
    case GST_CHT_COLOR_SPACE_YUV:
        return cht::ColorSpace::YUV;
    default:
        return cht::ColorSpace::RGB;
    }
}

GstChtColorSpace toGstSpace(cht::ColorSpace space)
{
    switch (space) {
    case cht::ColorSpace::HSV:
        return GST_CHT_COLOR_SPACE_HSV;
    case cht::ColorSpace::Lab:
        return GST_CHT_COLOR_SPACE_LAB;
    case cht::ColorSpace::YUV:
        return GST_CHT_COLOR_SPACE_YUV;
    default:
        return GST_CHT_COLOR_SPACE_RGB;
    }
}

void addVideoPadTemplates(GstElementClass *klass)
{
    GstCaps *caps = gst_caps_from_string(GST_VIDEO_CAPS_MAKE(CHT_VIDEO_FORMATS));
    gst_element_class_add_pad_template(
        klass, gst_pad_template_new("sink", GST_PAD_SINK, GST_PAD_ALWAYS, caps));
    gst_element_class_add_pad_template(
        klass, gst_pad_template_new("src", GST_PAD_SRC, GST_PAD_ALWAYS, caps));
    gst_caps_unref(caps);
}

} // namespace chtgst
