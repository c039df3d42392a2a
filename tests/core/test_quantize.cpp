// SPDX-License-Identifier: LGPL-2.1-or-later
// Colour reduction (eq. 3), colour index (eq. 5) and the quantizer for every format.
#include <gtest/gtest.h>

#include <vector>

#include "colorhisttrack/quantize.h"
#include "synth.h"

using namespace cht;

TEST(Reduction, ShiftsByEightMinusK)
{
    EXPECT_EQ(reduceChannel(255, 4), 15u);
    EXPECT_EQ(reduceChannel(16, 4), 1u);
    EXPECT_EQ(reduceChannel(15, 4), 0u);
    EXPECT_EQ(reduceChannel(200, 1), 1u);
    EXPECT_EQ(reduceChannel(127, 1), 0u);
    EXPECT_EQ(reduceChannel(200, 8), 200u);
}

TEST(Reduction, IndexIsEquationFive)
{
    // p(c1, c2, c3) = 2^(2k) c1 + 2^k c2 + c3
    EXPECT_EQ(colorIndex(1, 2, 3, 4), 256u + 32u + 3u);
    EXPECT_EQ(colorIndex(15, 15, 15, 4), 4095u);
    EXPECT_EQ(colorIndex(1, 0, 1, 1), 5u);
}

TEST(Quantizer, ValidatesColorBits)
{
    EXPECT_FALSE(ColorQuantizer::validate(PixelFormat::RGB, 0, ColorSpace::RGB));
    EXPECT_FALSE(ColorQuantizer::validate(PixelFormat::RGB, 7, ColorSpace::RGB));
    EXPECT_TRUE(ColorQuantizer::validate(PixelFormat::RGB, 6, ColorSpace::RGB));
    EXPECT_TRUE(ColorQuantizer::validate(PixelFormat::GRAY8, 8, ColorSpace::RGB));
    EXPECT_FALSE(ColorQuantizer::validate(PixelFormat::GRAY8, 9, ColorSpace::RGB));
    const Status s = ColorQuantizer::validate(PixelFormat::I420, 7, ColorSpace::YUV);
    EXPECT_NE(s.message().find("k = 7"), std::string::npos) << s.message();
}

TEST(Quantizer, TinyRgbImage)
{
    // 2x2 RGB: (0,0,0) (255,255,255) / (16,32,48) (200,100,50); k = 4.
    const std::uint8_t px[] = {0, 0, 0, 255, 255, 255, 16, 32, 48, 200, 100, 50};
    const ImageView view = ImageView::packed(PixelFormat::RGB, px, 6, 2, 2);
    ColorQuantizer q(PixelFormat::RGB, 4, ColorSpace::RGB);
    IndexMap map;
    q.quantize(view, view.bounds(), &map);
    EXPECT_EQ(map.at(0, 0), 0);
    EXPECT_EQ(map.at(1, 0), 4095);
    EXPECT_EQ(map.at(0, 1), colorIndex(1, 2, 3, 4));
    EXPECT_EQ(map.at(1, 1), colorIndex(12, 6, 3, 4));
}

TEST(Quantizer, EveryPackedLayoutGivesTheSameIndices)
{
    synth::SequenceGenerator gen(synth::defaultScene(37, 23, 2, 2, 5));
    std::vector<std::uint8_t> rgb;
    gen.render(0, rgb);
    ColorQuantizer ref(PixelFormat::RGB, 4, ColorSpace::RGB);
    IndexMap expected;
    ref.quantize(ImageView::packed(PixelFormat::RGB, rgb.data(), 37 * 3, 37, 23), Box{0, 0, 37, 23},
        &expected);
    // RGB itself against eq. 3 and 5 pixel by pixel.
    for (int y = 0; y < 23; ++y)
        for (int x = 0; x < 37; ++x) {
            const std::uint8_t *p = &rgb[(static_cast<std::size_t>(y) * 37 + x) * 3];
            ASSERT_EQ(expected.at(x, y),
                colorIndex(
                    reduceChannel(p[0], 4), reduceChannel(p[1], 4), reduceChannel(p[2], 4), 4));
        }
    for (PixelFormat f : {PixelFormat::BGR, PixelFormat::RGBx, PixelFormat::BGRx, PixelFormat::xRGB,
             PixelFormat::xBGR, PixelFormat::RGBA, PixelFormat::BGRA, PixelFormat::ARGB,
             PixelFormat::ABGR}) {
        std::vector<std::uint8_t> data;
        synth::convertFrame(rgb, 37, 23, f, data);
        ColorQuantizer q(f, 4, ColorSpace::RGB);
        IndexMap map;
        q.quantize(synth::viewFrame(data, 37, 23, f), Box{3, 2, 30, 20}, &map);
        for (int y = 2; y < 22; ++y)
            for (int x = 3; x < 33; ++x)
                ASSERT_EQ(map.at(x, y), expected.at(x, y))
                    << pixelFormatName(f) << " " << x << "," << y;
    }
}

TEST(Quantizer, GrayAndNativeYuvAreDirectShifts)
{
    const std::uint8_t grey[] = {0, 17, 128, 255};
    ColorQuantizer g(PixelFormat::GRAY8, 3, ColorSpace::RGB);
    IndexMap map;
    g.quantize(ImageView::packed(PixelFormat::GRAY8, grey, 4, 4, 1), Box{0, 0, 4, 1}, &map);
    EXPECT_EQ(map.at(0, 0), 0);
    EXPECT_EQ(map.at(1, 0), 0);
    EXPECT_EQ(map.at(2, 0), 4);
    EXPECT_EQ(map.at(3, 0), 7);

    // 2x2 I420 with one chroma sample, and the same in NV12.
    const std::uint8_t y[] = {16, 235, 100, 50};
    const std::uint8_t u[] = {90};
    const std::uint8_t v[] = {240};
    const std::uint8_t uv[] = {90, 240};
    ColorQuantizer qi(PixelFormat::I420, 4, ColorSpace::YUV);
    ColorQuantizer qn(PixelFormat::NV12, 4, ColorSpace::YUV);
    IndexMap mi, mn;
    qi.quantize(ImageView::i420(y, 2, u, 1, v, 1, 2, 2), Box{0, 0, 2, 2}, &mi);
    qn.quantize(ImageView::nv12(y, 2, uv, 2, 2, 2), Box{0, 0, 2, 2}, &mn);
    EXPECT_EQ(mi.at(0, 0), colorIndex(1, 5, 15, 4));
    EXPECT_EQ(mi.at(1, 0), colorIndex(14, 5, 15, 4));
    EXPECT_EQ(mi.at(0, 1), colorIndex(6, 5, 15, 4));
    for (int yy = 0; yy < 2; ++yy)
        for (int xx = 0; xx < 2; ++xx)
            EXPECT_EQ(mi.at(xx, yy), mn.at(xx, yy));
}

TEST(Quantizer, ConvertedSpaces)
{
    // HSV: pure red is hue 0, full saturation and value.
    ColorQuantizer hsv(PixelFormat::RGB, 4, ColorSpace::HSV);
    EXPECT_EQ(hsv.indexOf(255, 0, 0), colorIndex(0, 15, 15, 4));
    // Pure blue: hue 240 deg -> 240 * 256 / 360 = 170 -> 10.
    EXPECT_EQ(hsv.indexOf(0, 0, 255), colorIndex(10, 15, 15, 4));
    // Lab: white is L = 100, a = b = 0 -> (255, 128, 128).
    ColorQuantizer lab(PixelFormat::BGRx, 4, ColorSpace::Lab);
    EXPECT_EQ(lab.indexOf(255, 255, 255), colorIndex(15, 8, 8, 4));
    // RGB from YUV input: limited-range white and black.
    ColorQuantizer rgbFromYuv(PixelFormat::NV12, 4, ColorSpace::RGB);
    EXPECT_EQ(rgbFromYuv.indexOf(235, 128, 128), colorIndex(15, 15, 15, 4));
    EXPECT_EQ(rgbFromYuv.indexOf(16, 128, 128), colorIndex(0, 0, 0, 4));
    // YUV from RGB input: grey 128 (table cell centre 130) -> Y = 128, U = V = 128.
    ColorQuantizer yuvFromRgb(PixelFormat::RGB, 4, ColorSpace::YUV);
    EXPECT_EQ(yuvFromRgb.indexOf(128, 128, 128), colorIndex(8, 8, 8, 4));
}

TEST(Quantizer, RegionIsClippedToTheImage)
{
    const std::uint8_t grey[9] = {1, 2, 3, 4, 5, 6, 7, 8, 9};
    ColorQuantizer g(PixelFormat::GRAY8, 8, ColorSpace::RGB);
    IndexMap map;
    g.quantize(ImageView::packed(PixelFormat::GRAY8, grey, 3, 3, 3), Box{-5, 1, 20, 20}, &map);
    EXPECT_EQ(map.region(), (Box{0, 1, 3, 2}));
    EXPECT_EQ(map.at(2, 2), 9);
}
