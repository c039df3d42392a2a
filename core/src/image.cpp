// SPDX-License-Identifier: LGPL-2.1-or-later
// Pixel format names, layouts and image view validation.
#include "colorhisttrack/image.h"

#include <string>

namespace cht
{

namespace
{

struct FormatInfo {
    PixelFormat format;
    const char *name;
};

constexpr FormatInfo kFormats[] = {
    {PixelFormat::RGB, "RGB"},
    {PixelFormat::BGR, "BGR"},
    {PixelFormat::RGBx, "RGBx"},
    {PixelFormat::BGRx, "BGRx"},
    {PixelFormat::xRGB, "xRGB"},
    {PixelFormat::xBGR, "xBGR"},
    {PixelFormat::RGBA, "RGBA"},
    {PixelFormat::BGRA, "BGRA"},
    {PixelFormat::ARGB, "ARGB"},
    {PixelFormat::ABGR, "ABGR"},
    {PixelFormat::GRAY8, "GRAY8"},
    {PixelFormat::I420, "I420"},
    {PixelFormat::NV12, "NV12"},
};

} // namespace

const char *pixelFormatName(PixelFormat format)
{
    for (const auto &info : kFormats)
        if (info.format == format)
            return info.name;
    return "unknown";
}

std::optional<PixelFormat> pixelFormatFromName(std::string_view name)
{
    for (const auto &info : kFormats)
        if (name == info.name)
            return info.format;
    return std::nullopt;
}

NativeSpace nativeSpace(PixelFormat format)
{
    switch (format) {
    case PixelFormat::GRAY8:
        return NativeSpace::Gray;
    case PixelFormat::I420:
    case PixelFormat::NV12:
        return NativeSpace::Yuv;
    default:
        return NativeSpace::Rgb;
    }
}

int channelCount(PixelFormat format)
{
    return format == PixelFormat::GRAY8 ? 1 : 3;
}

std::optional<PackedLayout> packedLayout(PixelFormat format)
{
    switch (format) {
    case PixelFormat::RGB:
        return PackedLayout{3, 0, 1, 2};
    case PixelFormat::BGR:
        return PackedLayout{3, 2, 1, 0};
    case PixelFormat::RGBx:
    case PixelFormat::RGBA:
        return PackedLayout{4, 0, 1, 2};
    case PixelFormat::BGRx:
    case PixelFormat::BGRA:
        return PackedLayout{4, 2, 1, 0};
    case PixelFormat::xRGB:
    case PixelFormat::ARGB:
        return PackedLayout{4, 1, 2, 3};
    case PixelFormat::xBGR:
    case PixelFormat::ABGR:
        return PackedLayout{4, 3, 2, 1};
    default:
        return std::nullopt;
    }
}

ImageView ImageView::packed(
    PixelFormat format, const std::uint8_t *data, int stride, int width, int height)
{
    ImageView view;
    view.format = format;
    view.width = width;
    view.height = height;
    view.planes[0] = data;
    view.strides[0] = stride;
    return view;
}

ImageView ImageView::i420(const std::uint8_t *y, int yStride, const std::uint8_t *u, int uStride,
    const std::uint8_t *v, int vStride, int width, int height)
{
    ImageView view;
    view.format = PixelFormat::I420;
    view.width = width;
    view.height = height;
    view.planes = {y, u, v};
    view.strides = {yStride, uStride, vStride};
    return view;
}

ImageView ImageView::nv12(
    const std::uint8_t *y, int yStride, const std::uint8_t *uv, int uvStride, int width, int height)
{
    ImageView view;
    view.format = PixelFormat::NV12;
    view.width = width;
    view.height = height;
    view.planes = {y, uv, nullptr};
    view.strides = {yStride, uvStride, 0};
    return view;
}

Status validateImage(const ImageView &image)
{
    if (image.width <= 0 || image.height <= 0)
        return {StatusCode::InvalidArgument,
            "image size " + std::to_string(image.width) + "x" + std::to_string(image.height)
                + " is empty"};
    const int chromaWidth = (image.width + 1) / 2;
    int planes = 1;
    int minStride[3] = {image.width, 0, 0};
    if (auto layout = packedLayout(image.format)) {
        minStride[0] = image.width * layout->bytesPerPixel;
    } else if (image.format == PixelFormat::I420) {
        planes = 3;
        minStride[1] = minStride[2] = chromaWidth;
    } else if (image.format == PixelFormat::NV12) {
        planes = 2;
        minStride[1] = chromaWidth * 2;
    } else if (image.format != PixelFormat::GRAY8) {
        return {StatusCode::UnsupportedFormat, "unknown pixel format"};
    }
    for (int p = 0; p < planes; ++p) {
        if (!image.planes[p])
            return {StatusCode::InvalidArgument,
                std::string(pixelFormatName(image.format)) + " image lacks plane "
                    + std::to_string(p)};
        if (image.strides[p] < minStride[p])
            return {StatusCode::InvalidArgument,
                "plane " + std::to_string(p) + " stride " + std::to_string(image.strides[p])
                    + " is below the " + std::to_string(minStride[p]) + " bytes a row needs"};
    }
    return Status::ok();
}

} // namespace cht
