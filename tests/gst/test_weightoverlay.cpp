// SPDX-License-Identifier: LGPL-2.1-or-later
// weightoverlay: golden checks without golden files. Each output pixel of the weight view is
// predicted from the input pixel and the fingerprint meta; everything outside the drawn region
// must be untouched, byte for byte.
#include <cmath>

#include "colorhisttrack/boxlist.h"
#include "colorhisttrack/quantize.h"
#include "gstchtfingerprintmeta.h"
#include "gsttest.h"
#include "gstweightoverlay.h"

using namespace gsttest;
using cht::Box;
using cht::PixelFormat;

namespace
{

struct Frame {
    std::vector<std::uint8_t> bytes;
};

std::vector<std::uint8_t> bytesOf(GstBuffer *buf)
{
    GstMapInfo map;
    gst_buffer_map(buf, &map, GST_MAP_READ);
    std::vector<std::uint8_t> out(map.data, map.data + map.size);
    gst_buffer_unmap(buf, &map);
    return out;
}

// Pushes frame n through "colorhisttrack ! weightoverlay <props>"; returns input and output.
struct OverlayRun {
    GstHarness *h;
    cht::synth::SequenceGenerator gen;
    PixelFormat format;
    OverlayRun(const std::string &overlayProps, PixelFormat f, std::vector<Box> starts,
        cht::synth::SequenceSpec spec, const std::string &trackerProps = "")
        : gen(spec)
        , format(f)
    {
        if (starts.empty())
            starts.push_back(gen.truth(0, 0));
        const std::string launch = "colorhisttrack search-radius=8 " + trackerProps + " roi=\""
            + cht::formatBoxList(starts) + "\" ! weightoverlay " + overlayProps;
        h = gst_harness_new_parse(launch.c_str());
        gst_harness_set_src_caps_str(h, capsString(f, spec.width, spec.height).c_str());
    }
    ~OverlayRun() { gst_harness_teardown(h); }
    // Returns the output buffer (owned by the caller) and the input bytes.
    GstBuffer *step(int n, std::vector<std::uint8_t> *input)
    {
        GstBuffer *in = frameBuffer(gen, n, format);
        *input = bytesOf(in);
        return gst_harness_push_and_pull(h, in);
    }
};

cht::synth::SequenceSpec smallScene(int targets = 1)
{
    cht::synth::SequenceSpec spec = cht::synth::defaultScene(160, 120, 10, targets, 3);
    spec.noise = 2;
    return spec;
}

std::uint8_t expectedGrey(double w, double wMax, bool log)
{
    const double v = log ? std::log1p(w) / std::log1p(wMax) : w / wMax;
    return static_cast<std::uint8_t>(std::lround(255.0 * std::clamp(v, 0.0, 1.0)));
}

} // namespace

TEST(WeightOverlay, BoxShowsEachPixelsWeightAndNothingElseChanges)
{
    // A start box larger than the target, so it holds object and background colours.
    auto spec = smallScene();
    cht::synth::SequenceGenerator probe(spec);
    const Box start = cht::expand(probe.truth(0, 0), 6);
    OverlayRun run("draw-boxes=false", PixelFormat::RGB, {start}, spec);
    std::vector<std::uint8_t> in;
    GstBuffer *out = run.step(0, &in);
    const std::vector<std::uint8_t> result = bytesOf(out);
    GstChtFingerprintMeta *fp = gst_buffer_get_cht_fingerprint_meta_for_id(out, 1);
    ASSERT_NE(fp, nullptr);
    EXPECT_EQ(fp->color_bits, 4u);
    EXPECT_EQ(fp->channels, 3u);
    EXPECT_DOUBLE_EQ(fp->w_max, 20.0);
    const Box box{fp->x, fp->y, fp->width, fp->height};
    EXPECT_EQ(box, start);

    const int stride = GST_ROUND_UP_4(160 * 3);
    const Box object = probe.truth(0, 0);
    double objectSum = 0, backgroundSum = 0;
    int objectCount = 0, backgroundCount = 0;
    for (int y = 0; y < 120; ++y)
        for (int x = 0; x < 160; ++x) {
            const std::size_t o = static_cast<std::size_t>(y) * stride + x * 3;
            const bool inside
                = x >= box.x && x < box.x + box.width && y >= box.y && y < box.y + box.height;
            if (!inside) {
                ASSERT_EQ(result[o], in[o]);
                ASSERT_EQ(result[o + 1], in[o + 1]);
                ASSERT_EQ(result[o + 2], in[o + 2]);
                continue;
            }
            const std::uint32_t index
                = cht::colorIndex(in[o] >> 4, in[o + 1] >> 4, in[o + 2] >> 4, 4);
            const std::uint8_t grey
                = expectedGrey(gst_cht_fingerprint_meta_weight(fp, index), 20.0, false);
            ASSERT_EQ(result[o], grey) << x << "," << y;
            ASSERT_EQ(result[o + 1], grey);
            ASSERT_EQ(result[o + 2], grey);
            const bool onObject = x >= object.x && x < object.x + object.width && y >= object.y
                && y < object.y + object.height;
            (onObject ? objectSum : backgroundSum) += grey;
            (onObject ? objectCount : backgroundCount) += 1;
        }
    ASSERT_GT(objectCount, 0);
    ASSERT_GT(backgroundCount, 0);
    // Object colours are bright, background colours dark: by far more than a factor of 4.
    EXPECT_GT(objectSum / objectCount, 4 * (backgroundSum / backgroundCount + 1));
    gst_buffer_unref(out);
}

TEST(WeightOverlay, LogScaleAndAlpha)
{
    auto spec = smallScene();
    OverlayRun run("draw-boxes=false weight-scale=log alpha=0.5", PixelFormat::RGB, {}, spec);
    std::vector<std::uint8_t> in;
    GstBuffer *out = run.step(0, &in);
    const std::vector<std::uint8_t> result = bytesOf(out);
    GstChtFingerprintMeta *fp = gst_buffer_get_cht_fingerprint_meta_for_id(out, 1);
    ASSERT_NE(fp, nullptr);
    const int stride = GST_ROUND_UP_4(160 * 3);
    for (int y = fp->y; y < fp->y + fp->height; ++y)
        for (int x = fp->x; x < fp->x + fp->width; ++x) {
            const std::size_t o = static_cast<std::size_t>(y) * stride + x * 3;
            const std::uint32_t index
                = cht::colorIndex(in[o] >> 4, in[o + 1] >> 4, in[o + 2] >> 4, 4);
            const double grey
                = expectedGrey(gst_cht_fingerprint_meta_weight(fp, index), 20.0, true);
            ASSERT_EQ(
                result[o], static_cast<std::uint8_t>(std::lround(in[o] + 0.5 * (grey - in[o]))));
        }
    gst_buffer_unref(out);
}

class Regions : public testing::TestWithParam<PixelFormat>
{
};

TEST_P(Regions, OnlyTheChosenRegionChanges)
{
    const PixelFormat format = GetParam();
    auto spec = smallScene();
    for (const char *region : {"box", "search-area", "frame", "none"}) {
        OverlayRun run(std::string("draw-boxes=false weight-region=") + region, format, {}, spec);
        std::vector<std::uint8_t> in;
        GstBuffer *out = run.step(0, &in);
        const std::vector<std::uint8_t> result = bytesOf(out);
        GstChtFingerprintMeta *fp = gst_buffer_get_cht_fingerprint_meta_for_id(out, 1);
        ASSERT_NE(fp, nullptr);
        Box changedRegion{fp->x, fp->y, fp->width, fp->height};
        if (std::string(region) == "search-area")
            changedRegion = cht::intersect(cht::expand(changedRegion, 8), Box{0, 0, 160, 120});
        if (std::string(region) == "frame")
            changedRegion = Box{0, 0, 160, 120};
        GstVideoInfo info;
        gst_video_info_set_format(
            &info, gst_video_format_from_string(cht::pixelFormatName(format)), 160, 120);
        // Plane 0 bytes outside the region (chroma of 4:2:0 straddles region edges).
        const int stride = GST_VIDEO_INFO_PLANE_STRIDE(&info, 0);
        const int pixelBytes = GST_VIDEO_INFO_COMP_PSTRIDE(&info, 0);
        int changedInside = 0, changedOutside = 0;
        for (int y = 0; y < 120; ++y)
            for (int x = 0; x < 160; ++x) {
                const bool inside = std::string(region) != "none" && x >= changedRegion.x
                    && x < changedRegion.x + changedRegion.width && y >= changedRegion.y
                    && y < changedRegion.y + changedRegion.height;
                for (int c = 0; c < pixelBytes; ++c) {
                    const std::size_t o = static_cast<std::size_t>(y) * stride + x * pixelBytes + c;
                    if (result[o] != in[o])
                        ++(inside ? changedInside : changedOutside);
                }
            }
        EXPECT_EQ(changedOutside, 0) << region << " " << cht::pixelFormatName(format);
        if (std::string(region) != "none") {
            EXPECT_GT(changedInside, changedRegion.area() / 4)
                << region << " " << cht::pixelFormatName(format);
        }
        gst_buffer_unref(out);
    }
}

INSTANTIATE_TEST_SUITE_P(Formats, Regions, kAllFormats, formatTestName);

// weight-region=frame draws the grid target's weights over the frame: with grid-target set to
// an id that is not present it draws nothing (it once showed the lowest id's weights, a target
// nobody asked for); with the id present, or grid-target=0, it draws.
TEST(WeightOverlay, FrameRegionShowsOnlyTheGridTargetsWeights)
{
    auto spec = smallScene(2);
    cht::synth::SequenceGenerator probe(spec);
    const std::vector<Box> starts{probe.truth(0, 0), probe.truth(1, 0)};
    for (const auto &[target, draws] :
        {std::pair{"0", true}, std::pair{"2", true}, std::pair{"7", false}}) {
        OverlayRun run(std::string("draw-boxes=false weight-region=frame grid-target=") + target,
            PixelFormat::RGB, starts, spec);
        std::vector<std::uint8_t> in;
        GstBuffer *out = run.step(0, &in);
        ASSERT_NE(gst_buffer_get_cht_fingerprint_meta_for_id(out, 1), nullptr);
        ASSERT_NE(gst_buffer_get_cht_fingerprint_meta_for_id(out, 2), nullptr);
        EXPECT_EQ(bytesOf(out) != in, draws) << "grid-target=" << target;
        gst_buffer_unref(out);
    }
}

TEST(WeightOverlay, BoxesFromRoiMetaAloneWithStableIdColours)
{
    // As behind cvtracker: ROI meta, no fingerprint. Boxes are drawn in the id's colour.
    GstHarness *h = gst_harness_new("weightoverlay");
    gst_harness_set_src_caps_str(h, capsString(PixelFormat::RGB, 160, 120).c_str());
    for (int n = 0; n < 3; ++n) {
        GstBuffer *in = gst_buffer_new_allocate(nullptr, GST_ROUND_UP_4(160 * 3) * 120, nullptr);
        gst_buffer_memset(in, 0, 40, gst_buffer_get_size(in));
        GstVideoRegionOfInterestMeta *a
            = gst_buffer_add_video_region_of_interest_meta(in, "object", 20 + n, 60, 30, 30);
        a->id = 1;
        GstVideoRegionOfInterestMeta *b
            = gst_buffer_add_video_region_of_interest_meta(in, "object", 100, 60, 30, 30);
        b->id = 2;
        GstBuffer *out = gst_harness_push_and_pull(h, in);
        const std::vector<std::uint8_t> px = bytesOf(out);
        const int stride = GST_ROUND_UP_4(160 * 3);
        auto at = [&](int x, int y) { return &px[static_cast<std::size_t>(y) * stride + x * 3]; };
        // Left edge, mid height: id 1 is (255, 64, 64), id 2 (64, 200, 255), every frame.
        EXPECT_EQ(at(20 + n, 80)[0], 255);
        EXPECT_EQ(at(20 + n, 80)[1], 64);
        EXPECT_EQ(at(100, 80)[0], 64);
        EXPECT_EQ(at(100, 80)[2], 255);
        // Inside and far away: untouched.
        EXPECT_EQ(at(110, 85)[0], 40);
        EXPECT_EQ(at(5, 5)[0], 40);
        gst_buffer_unref(out);
    }
    gst_harness_teardown(h);
}

// Upstream ROI meta is unsigned; x or width near 2^31 must draw nothing for a box off the frame.
// Defect: b.x + b.width - 1 overflowed int (UBSan), the wrapped right edge made cv::rectangle
// draw the box's top and bottom edges across the whole frame, and the label was pushed in.
TEST(WeightOverlay, RoiMetaNearTheEndsOfIntDrawsNothingOffTheFrame)
{
    GstHarness *h = gst_harness_new("weightoverlay");
    gst_harness_set_src_caps_str(h, capsString(PixelFormat::RGB, 160, 120).c_str());
    struct Hostile {
        guint x, y, w, h;
    };
    for (const Hostile &r : {Hostile{2147483600u, 10, 100, 20}, Hostile{10, 2147483600u, 20, 100},
             Hostile{4294967200u, 10, 200, 20}, Hostile{200, 10, 2147483647u, 20}}) {
        GstBuffer *in = gst_buffer_new_allocate(nullptr, GST_ROUND_UP_4(160 * 3) * 120, nullptr);
        gst_buffer_memset(in, 0, 40, gst_buffer_get_size(in));
        const std::vector<std::uint8_t> before = bytesOf(in);
        GstVideoRegionOfInterestMeta *m
            = gst_buffer_add_video_region_of_interest_meta(in, "object", r.x, r.y, r.w, r.h);
        m->id = 1;
        GstBuffer *out = gst_harness_push_and_pull(h, in);
        EXPECT_EQ(bytesOf(out) == before, true) << r.x << "," << r.y << "," << r.w << "," << r.h;
        gst_buffer_unref(out);
    }
    // A box that starts in the frame and is 2^31 - 1 wide is drawn, clipped to the frame.
    GstBuffer *in = gst_buffer_new_allocate(nullptr, GST_ROUND_UP_4(160 * 3) * 120, nullptr);
    gst_buffer_memset(in, 0, 40, gst_buffer_get_size(in));
    GstVideoRegionOfInterestMeta *m
        = gst_buffer_add_video_region_of_interest_meta(in, "object", 20, 60, 2147483647u, 30);
    m->id = 1;
    GstBuffer *out = gst_harness_push_and_pull(h, in);
    const std::vector<std::uint8_t> px = bytesOf(out);
    const int stride = GST_ROUND_UP_4(160 * 3);
    EXPECT_EQ(px[static_cast<std::size_t>(75) * stride + 20 * 3], 255); // left edge, id 1's red
    EXPECT_EQ(px[static_cast<std::size_t>(75) * stride + 100 * 3], 40); // inside: untouched
    gst_buffer_unref(out);
    gst_harness_teardown(h);
}

TEST(WeightOverlay, GridHighlightsTheTargetsTile)
{
    auto spec = smallScene();
    OverlayRun run(
        "draw-boxes=false weight-region=none draw-grid=true", PixelFormat::RGB, {}, spec);
    std::vector<std::uint8_t> in;
    GstBuffer *out = run.step(0, &in);
    const std::vector<std::uint8_t> px = bytesOf(out);
    const int stride = GST_ROUND_UP_4(160 * 3);
    // Grid lines every 160/15 px: column 10 is on the first line, grey 160.
    EXPECT_EQ(px[static_cast<std::size_t>(3) * stride + 10 * 3], 160);
    gst_buffer_unref(out);
}

TEST(WeightOverlay, ManyTargets)
{
    cht::synth::SequenceSpec spec = cht::synth::defaultScene(640, 480, 5, 40, 12);
    std::vector<Box> starts;
    cht::synth::SequenceGenerator probe(spec);
    for (int t = 0; t < 40; ++t)
        starts.push_back(probe.truth(t, 0));
    // The scene's 40 targets overlap one another; exclusion (which loses one of two targets on
    // one place) is off so that every target draws on every frame.
    OverlayRun run("", PixelFormat::I420, starts, spec, "exclusion-iou=0");
    for (int n = 0; n < 5; ++n) {
        std::vector<std::uint8_t> in;
        GstBuffer *out = run.step(n, &in);
        int prints = 0;
        gpointer state = nullptr;
        while (gst_buffer_iterate_meta_filtered(out, &state, GST_CHT_FINGERPRINT_META_API_TYPE))
            ++prints;
        EXPECT_EQ(prints, 40);
        EXPECT_EQ(roisOf(out).size(), 40u);
        gst_buffer_unref(out);
    }
}

TEST(FingerprintMeta, CopiesShareTheWeights)
{
    GstBuffer *buf = gst_buffer_new();
    double w[4] = {0.0, 1.5, 20.0, 0.25};
    GBytes *bytes = g_bytes_new(w, sizeof w);
    GstChtFingerprintMeta *fp = gst_buffer_add_cht_fingerprint_meta(buf, 7, 1, 2, 3, 4, bytes);
    fp->color_bits = 1;
    GstBuffer *copy = gst_buffer_copy(buf);
    GstChtFingerprintMeta *c = gst_buffer_get_cht_fingerprint_meta_for_id(copy, 7);
    ASSERT_NE(c, nullptr);
    EXPECT_EQ(c->weights, bytes); // the same bytes, not a copy
    EXPECT_EQ(c->color_bits, 1u);
    EXPECT_DOUBLE_EQ(gst_cht_fingerprint_meta_weight(c, 2), 20.0);
    EXPECT_DOUBLE_EQ(gst_cht_fingerprint_meta_weight(c, 99), 0.0);
    EXPECT_EQ(gst_buffer_get_cht_fingerprint_meta_for_id(copy, 8), nullptr);
    g_bytes_unref(bytes);
    gst_buffer_unref(buf);
    gst_buffer_unref(copy);
}

int main(int argc, char **argv)
{
    testing::InitGoogleTest(&argc, argv);
    testing::AddGlobalTestEnvironment(new GstEnvironment);
    return RUN_ALL_TESTS();
}
