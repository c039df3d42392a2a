// SPDX-License-Identifier: LGPL-2.1-or-later
// Colour reduction of whole regions into index maps, for every format and colour space.
#include "colorhisttrack/quantize.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <string>
#include <tuple>

namespace cht
{

namespace
{

struct Rgb {
    double r, g, b;
};

std::uint8_t clampByte(double v)
{
    return static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L));
}

// BT.601 limited range, the convention of SD cameras and of GStreamer's videoconvert for SD.
void rgbToYuv(const Rgb &c, std::uint8_t out[3])
{
    out[0] = clampByte(16.0 + (65.481 * c.r + 128.553 * c.g + 24.966 * c.b) / 255.0);
    out[1] = clampByte(128.0 + (-37.797 * c.r - 74.203 * c.g + 112.0 * c.b) / 255.0);
    out[2] = clampByte(128.0 + (112.0 * c.r - 93.786 * c.g - 18.214 * c.b) / 255.0);
}

Rgb yuvToRgb(double y, double u, double v)
{
    const double luma = 1.164383 * (y - 16.0);
    return Rgb{std::clamp(luma + 1.596027 * (v - 128.0), 0.0, 255.0),
        std::clamp(luma - 0.391762 * (u - 128.0) - 0.812968 * (v - 128.0), 0.0, 255.0),
        std::clamp(luma + 2.017232 * (u - 128.0), 0.0, 255.0)};
}

// Hue scaled to 0..255 over the full circle, saturation and value 0..255.
void rgbToHsv(const Rgb &c, std::uint8_t out[3])
{
    const double mx = std::max({c.r, c.g, c.b});
    const double mn = std::min({c.r, c.g, c.b});
    const double delta = mx - mn;
    double hue = 0.0;
    if (delta > 0.0) {
        if (mx == c.r)
            hue = 60.0 * std::fmod((c.g - c.b) / delta + 6.0, 6.0);
        else if (mx == c.g)
            hue = 60.0 * ((c.b - c.r) / delta + 2.0);
        else
            hue = 60.0 * ((c.r - c.g) / delta + 4.0);
    }
    out[0] = static_cast<std::uint8_t>(std::min(255.0, std::floor(hue * 256.0 / 360.0)));
    out[1] = clampByte(mx > 0.0 ? 255.0 * delta / mx : 0.0);
    out[2] = clampByte(mx);
}

// CIE L*a*b* of sRGB under D65, scaled as OpenCV's 8-bit Lab: L*255/100, a+128, b+128.
void rgbToLab(const Rgb &c, std::uint8_t out[3])
{
    auto linear = [](double v) {
        v /= 255.0;
        return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
    };
    const double r = linear(c.r), g = linear(c.g), b = linear(c.b);
    const double x = (0.412453 * r + 0.357580 * g + 0.180423 * b) / 0.950456;
    const double y = 0.212671 * r + 0.715160 * g + 0.072169 * b;
    const double z = (0.019334 * r + 0.119193 * g + 0.950227 * b) / 1.088754;
    auto f = [](double t) { return t > 0.008856 ? std::cbrt(t) : 7.787 * t + 16.0 / 116.0; };
    const double fx = f(x), fy = f(y), fz = f(z);
    const double lightness = y > 0.008856 ? 116.0 * fy - 16.0 : 903.3 * y;
    out[0] = clampByte(lightness * 255.0 / 100.0);
    out[1] = clampByte(500.0 * (fx - fy) + 128.0);
    out[2] = clampByte(200.0 * (fy - fz) + 128.0);
}

// Converts one native colour to the target space's three bytes.
void convertColor(NativeSpace native, ColorSpace space, std::uint8_t c1, std::uint8_t c2,
    std::uint8_t c3, std::uint8_t out[3])
{
    const Rgb rgb = native == NativeSpace::Yuv ? yuvToRgb(c1, c2, c3)
                                               : Rgb{double(c1), double(c2), double(c3)};
    switch (space) {
    case ColorSpace::RGB:
        out[0] = clampByte(rgb.r);
        out[1] = clampByte(rgb.g);
        out[2] = clampByte(rgb.b);
        return;
    case ColorSpace::YUV:
        rgbToYuv(rgb, out);
        return;
    case ColorSpace::HSV:
        rgbToHsv(rgb, out);
        return;
    case ColorSpace::Lab:
        rgbToLab(rgb, out);
        return;
    }
}

constexpr int kTableBits = 6;

std::shared_ptr<const std::vector<std::uint16_t>> conversionTable(
    NativeSpace native, ColorSpace space, int k)
{
    static std::mutex mutex;
    static std::map<std::tuple<int, int, int>, std::shared_ptr<const std::vector<std::uint16_t>>>
        cache;
    const auto key = std::make_tuple(static_cast<int>(native), static_cast<int>(space), k);
    std::lock_guard<std::mutex> lock(mutex);
    auto it = cache.find(key);
    if (it != cache.end())
        return it->second;
    auto table = std::make_shared<std::vector<std::uint16_t>>(1u << (3 * kTableBits));
    constexpr int shift = 8 - kTableBits;
    for (std::uint32_t a = 0; a < (1u << kTableBits); ++a)
        for (std::uint32_t b = 0; b < (1u << kTableBits); ++b)
            for (std::uint32_t c = 0; c < (1u << kTableBits); ++c) {
                // The centre of each 6-bit cell stands for the cell.
                const auto mid = [](std::uint32_t v) {
                    return static_cast<std::uint8_t>((v << shift) | (1u << (shift - 1)));
                };
                std::uint8_t out[3] = {0, 0, 0};
                convertColor(native, space, mid(a), mid(b), mid(c), out);
                (*table)[(a << (2 * kTableBits)) | (b << kTableBits) | c]
                    = static_cast<std::uint16_t>(colorIndex(reduceChannel(out[0], k),
                        reduceChannel(out[1], k), reduceChannel(out[2], k), k));
            }
    cache.emplace(key, table);
    return table;
}

// Index computation shared by all formats with three channels.
struct DirectIndex {
    int shift;
    int k;
    std::uint16_t operator()(std::uint32_t a, std::uint32_t b, std::uint32_t c) const
    {
        return static_cast<std::uint16_t>(
            ((a >> shift) << (2 * k)) | ((b >> shift) << k) | (c >> shift));
    }
};

// DirectIndex for one k known at compile time (the default k = 4): constant shifts.
template <int K> struct DirectIndexK {
    std::uint16_t operator()(std::uint32_t a, std::uint32_t b, std::uint32_t c) const
    {
        return static_cast<std::uint16_t>(
            ((a >> (8 - K)) << (2 * K)) | ((b >> (8 - K)) << K) | (c >> (8 - K)));
    }
};

struct TableIndex {
    const std::uint16_t *table;
    std::uint16_t operator()(std::uint32_t a, std::uint32_t b, std::uint32_t c) const
    {
        constexpr int s = 8 - kTableBits;
        return table[((a >> s) << (2 * kTableBits)) | ((b >> s) << kTableBits) | (c >> s)];
    }
};

// The layout as compile-time constants, so that the compiler can vectorise the row loop (the
// same indices as the runtime layout; the quantisation runs over every search area).
template <int Bytes, int Red, int Green, int Blue, typename Index>
void quantizePackedFixed(const ImageView &image, const Box &region, Index index, std::uint16_t *out)
{
    for (int y = region.y; y < region.y + region.height; ++y) {
        const std::uint8_t *p = image.planes[0] + static_cast<std::size_t>(y) * image.strides[0]
            + static_cast<std::size_t>(region.x) * Bytes;
        for (int i = 0; i < region.width; ++i)
            out[i] = index(p[i * Bytes + Red], p[i * Bytes + Green], p[i * Bytes + Blue]);
        out += region.width;
    }
}

template <typename Index>
void quantizePacked(const ImageView &image, const Box &region, const PackedLayout &layout,
    Index index, std::uint16_t *out)
{
    const auto is = [&](int bytes, int r, int g, int b) {
        return layout.bytesPerPixel == bytes && layout.red == r && layout.green == g
            && layout.blue == b;
    };
    if (is(3, 0, 1, 2))
        return quantizePackedFixed<3, 0, 1, 2>(image, region, index, out);
    if (is(3, 2, 1, 0))
        return quantizePackedFixed<3, 2, 1, 0>(image, region, index, out);
    if (is(4, 0, 1, 2))
        return quantizePackedFixed<4, 0, 1, 2>(image, region, index, out);
    if (is(4, 2, 1, 0))
        return quantizePackedFixed<4, 2, 1, 0>(image, region, index, out);
    for (int y = region.y; y < region.y + region.height; ++y) {
        const std::uint8_t *p = image.planes[0] + static_cast<std::size_t>(y) * image.strides[0]
            + static_cast<std::size_t>(region.x) * layout.bytesPerPixel;
        for (int i = 0; i < region.width; ++i, p += layout.bytesPerPixel)
            *out++ = index(p[layout.red], p[layout.green], p[layout.blue]);
    }
}

template <typename Index>
void quantizeYuv(const ImageView &image, const Box &region, Index index, std::uint16_t *out)
{
    const bool nv12 = image.format == PixelFormat::NV12;
    for (int y = region.y; y < region.y + region.height; ++y) {
        const std::uint8_t *luma = image.planes[0] + static_cast<std::size_t>(y) * image.strides[0];
        const std::uint8_t *u
            = image.planes[1] + static_cast<std::size_t>(y / 2) * image.strides[1];
        if (nv12) {
            for (int x = region.x; x < region.x + region.width; ++x) {
                const int c = (x >> 1) * 2;
                *out++ = index(luma[x], u[c], u[c + 1]);
            }
        } else {
            const std::uint8_t *v
                = image.planes[2] + static_cast<std::size_t>(y / 2) * image.strides[2];
            for (int x = region.x; x < region.x + region.width; ++x)
                *out++ = index(luma[x], u[x >> 1], v[x >> 1]);
        }
    }
}

} // namespace

const char *colorSpaceName(ColorSpace space)
{
    switch (space) {
    case ColorSpace::RGB:
        return "rgb";
    case ColorSpace::HSV:
        return "hsv";
    case ColorSpace::Lab:
        return "lab";
    case ColorSpace::YUV:
        return "yuv";
    }
    return "unknown";
}

std::optional<ColorSpace> colorSpaceFromName(std::string_view name)
{
    for (ColorSpace s : {ColorSpace::RGB, ColorSpace::HSV, ColorSpace::Lab, ColorSpace::YUV})
        if (name == colorSpaceName(s))
            return s;
    return std::nullopt;
}

Status ColorQuantizer::validate(PixelFormat format, int colorBits, ColorSpace space)
{
    (void)space;
    const int channels = channelCount(format);
    if (colorBits < kMinColorBits || colorBits > maxColorBits(channels))
        return {StatusCode::InvalidArgument,
            "color bits k = " + std::to_string(colorBits) + " is outside "
                + std::to_string(kMinColorBits) + ".." + std::to_string(maxColorBits(channels))
                + " for " + std::to_string(channels) + "-channel format "
                + pixelFormatName(format)};
    return Status::ok();
}

ColorQuantizer::ColorQuantizer(PixelFormat format, int colorBits, ColorSpace space)
    : format_(format)
    , space_(space)
    , colorBits_(colorBits)
    , channels_(channelCount(format))
{
    const NativeSpace native = nativeSpace(format);
    const bool direct = native == NativeSpace::Gray
        || (native == NativeSpace::Rgb && space == ColorSpace::RGB)
        || (native == NativeSpace::Yuv && space == ColorSpace::YUV);
    if (!direct)
        table_ = conversionTable(native, space, colorBits);
}

std::uint16_t ColorQuantizer::indexOf(std::uint8_t c1, std::uint8_t c2, std::uint8_t c3) const
{
    if (channels_ == 1)
        return static_cast<std::uint16_t>(reduceChannel(c1, colorBits_));
    if (table_)
        return TableIndex{table_->data()}(c1, c2, c3);
    return DirectIndex{8 - colorBits_, colorBits_}(c1, c2, c3);
}

void ColorQuantizer::quantize(const ImageView &image, const Box &region, IndexMap *out) const
{
    const Box clipped = intersect(region, image.bounds());
    out->region_ = clipped;
    out->data_.resize(static_cast<std::size_t>(std::max(0LL, clipped.area())));
    if (clipped.empty())
        return;
    std::uint16_t *dst = out->data_.data();
    if (channels_ == 1) {
        const int shift = 8 - colorBits_;
        for (int y = clipped.y; y < clipped.bottom() + 1; ++y) {
            const std::uint8_t *p
                = image.planes[0] + static_cast<std::size_t>(y) * image.strides[0] + clipped.x;
            for (int i = 0; i < clipped.width; ++i)
                *dst++ = static_cast<std::uint16_t>(p[i] >> shift);
        }
        return;
    }
    const auto layout = packedLayout(format_);
    if (table_) {
        const TableIndex index{table_->data()};
        if (layout)
            quantizePacked(image, clipped, *layout, index, dst);
        else
            quantizeYuv(image, clipped, index, dst);
    } else if (colorBits_ == 4) {
        if (layout)
            quantizePacked(image, clipped, *layout, DirectIndexK<4>{}, dst);
        else
            quantizeYuv(image, clipped, DirectIndexK<4>{}, dst);
    } else {
        const DirectIndex index{8 - colorBits_, colorBits_};
        if (layout)
            quantizePacked(image, clipped, *layout, index, dst);
        else
            quantizeYuv(image, clipped, index, dst);
    }
}

void ColorQuantizer::quantizeSubsampled(
    const ImageView &image, const Box &region, int step, IndexMap *out) const
{
    const Box clipped = intersect(region, image.bounds());
    step = std::max(step, 1);
    const int cw = clipped.empty() ? 0 : (clipped.width + step - 1) / step;
    const int ch = clipped.empty() ? 0 : (clipped.height + step - 1) / step;
    out->region_ = Box{0, 0, cw, ch};
    out->data_.resize(static_cast<std::size_t>(cw) * ch);
    const auto layout = packedLayout(format_);
    std::uint16_t *dst = out->data_.data();
    for (int row = 0; row < ch; ++row) {
        const int y = clipped.y + row * step;
        const std::uint8_t *line = image.planes[0] + static_cast<std::size_t>(y) * image.strides[0];
        for (int col = 0; col < cw; ++col) {
            const int x = clipped.x + col * step;
            std::uint8_t c1 = 0, c2 = 0, c3 = 0;
            if (layout) {
                const std::uint8_t *p = line + static_cast<std::size_t>(x) * layout->bytesPerPixel;
                c1 = p[layout->red];
                c2 = p[layout->green];
                c3 = p[layout->blue];
            } else if (format_ == PixelFormat::GRAY8) {
                c1 = line[x];
            } else if (format_ == PixelFormat::I420) {
                c1 = line[x];
                c2 = image.planes[1][static_cast<std::size_t>(y / 2) * image.strides[1] + x / 2];
                c3 = image.planes[2][static_cast<std::size_t>(y / 2) * image.strides[2] + x / 2];
            } else { // NV12
                const std::uint8_t *uv
                    = image.planes[1] + static_cast<std::size_t>(y / 2) * image.strides[1];
                c1 = line[x];
                c2 = uv[(x / 2) * 2];
                c3 = uv[(x / 2) * 2 + 1];
            }
            *dst++ = indexOf(c1, c2, c3);
        }
    }
}

void FrameIndexMap::make(const ImageView &image, const ColorQuantizer &quantizer)
{
    quantizer.quantize(image, image.bounds(), &map);
    frame = image.planes[0];
    format = quantizer.format();
    colorBits = quantizer.colorBits();
    space = quantizer.space();
}

bool FrameIndexMap::covers(
    const ImageView &image, const ColorQuantizer &quantizer, const Box &region) const
{
    if (frame != image.planes[0] || format != quantizer.format()
        || colorBits != quantizer.colorBits() || space != quantizer.space())
        return false;
    const Box &r = map.region();
    return region.x >= r.x && region.y >= r.y && region.x + region.width <= r.x + r.width
        && region.y + region.height <= r.y + r.height;
}

} // namespace cht
