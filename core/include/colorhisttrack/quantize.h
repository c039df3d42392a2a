// SPDX-License-Identifier: LGPL-2.1-or-later
// Colour reduction f (paper eq. 3) and the colour index p (eq. 5), for every supported format.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include "colorhisttrack/image.h"
#include "colorhisttrack/types.h"

namespace cht
{

enum class ColorSpace { RGB, HSV, Lab, YUV };

const char *colorSpaceName(ColorSpace space);
std::optional<ColorSpace> colorSpaceFromName(std::string_view name);

// Colour bits k allowed for a channel count: 1..6 for three channels, 1..8 for grey.
constexpr int kMinColorBits = 1;
constexpr int maxColorBits(int channels)
{
    return channels == 1 ? 8 : 6;
}

// f for one channel value: c >> (8 - k), i.e. floor(c / 2^(8-k)) (eq. 3).
constexpr std::uint32_t reduceChannel(std::uint32_t value, int colorBits)
{
    return value >> (8 - colorBits);
}

// p (eq. 5): 2^(2k) c1 + 2^k c2 + c3 for reduced channel values.
constexpr std::uint32_t colorIndex(
    std::uint32_t c1, std::uint32_t c2, std::uint32_t c3, int colorBits)
{
    return (c1 << (2 * colorBits)) | (c2 << colorBits) | c3;
}

// A plane of colour indices p(f(i(x, y))) for a rectangle of the image, in image coordinates.
class IndexMap
{
public:
    const Box &region() const { return region_; }
    // Index at image position (x, y); (x, y) must lie inside region().
    std::uint16_t at(int x, int y) const
    {
        return data_[static_cast<std::size_t>(y - region_.y) * region_.width + (x - region_.x)];
    }
    // Pointer to the index of image position (x, y); consecutive x follow, rows are
    // region().width apart.
    const std::uint16_t *ptr(int x, int y) const
    {
        return data_.data() + static_cast<std::size_t>(y - region_.y) * region_.width
            + (x - region_.x);
    }
    int stride() const { return region_.width; }

private:
    friend class ColorQuantizer;
    Box region_;
    std::vector<std::uint16_t> data_;
};

// Maps pixels of one format to colour indices in one colour space with k bits per channel.
//
// When the colour space is the format's own (RGB for the RGB family, YUV for I420/NV12, and
// always for GRAY8) the reduction is eq. 3 exactly: a shift of each channel. Otherwise each
// channel is first reduced to 6 bits and a 2^18-entry table built once per (format family,
// space, k) gives the index of the converted colour (docs/algorithm.md states the formulas).
class ColorQuantizer
{
public:
    // Checks k against the format's channel count.
    static Status validate(PixelFormat format, int colorBits, ColorSpace space);
    // Precondition: validate() returned Ok.
    ColorQuantizer(PixelFormat format, int colorBits, ColorSpace space);

    PixelFormat format() const { return format_; }
    ColorSpace space() const { return space_; }
    int colorBits() const { return colorBits_; }
    int channels() const { return channels_; }
    // 2^(channels k): the number of histogram bins.
    std::uint32_t binCount() const { return 1u << (channels_ * colorBits_); }

    // Index of one native pixel (R,G,B for the RGB family, Y,U,V for YUV formats, grey in c1).
    std::uint16_t indexOf(std::uint8_t c1, std::uint8_t c2, std::uint8_t c3) const;

    // Fills `out` with the indices of `region` (clipped to the image). The image must have the
    // quantizer's format.
    void quantize(const ImageView &image, const Box &region, IndexMap *out) const;
    // The indices of every `step`-th pixel and row of `region` (clipped to the image), starting
    // at its top-left corner: `out` is in coarse coordinates, index (X, Y) is image pixel
    // (region.x + X step, region.y + Y step). The lost search looks at a wide area through it.
    void quantizeSubsampled(
        const ImageView &image, const Box &region, int step, IndexMap *out) const;

private:
    PixelFormat format_;
    ColorSpace space_;
    int colorBits_;
    int channels_;
    // Non-null when a conversion is needed: index of (c1>>2, c2>>2, c3>>2).
    std::shared_ptr<const std::vector<std::uint16_t>> table_;
};

// One frame's colour indices, shared by many trackers: the map of `frame` (the plane
// pointers it was made from) by a quantizer of format, k and colour space as recorded.
struct FrameIndexMap {
    IndexMap map;
    const std::uint8_t *frame = nullptr;
    PixelFormat format = PixelFormat::RGB;
    int colorBits = 0;
    ColorSpace space = ColorSpace::RGB;

    // Quantises the whole of `image` with `quantizer`.
    void make(const ImageView &image, const ColorQuantizer &quantizer);
    // Whether it holds `image`'s indices as `quantizer` would give them, for all of `region`.
    bool covers(const ImageView &image, const ColorQuantizer &quantizer, const Box &region) const;
};

} // namespace cht
