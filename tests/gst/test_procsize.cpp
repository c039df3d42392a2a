// SPDX-License-Identifier: LGPL-2.1-or-later
// colorhisttrack's processing resolution (tracker-width / tracker-height) and normalised boxes:
// boxes go in and come out in the video's pixels, half-size tracking lands near full-size
// tracking, bad sizes are refused or clamped, and resolution changes still work.
#include <gst/video/navigation.h>

#include <cmath>

#include "chtcommand.h"
#include "chtinbox.h"
#include "colorhisttrack/boxlist.h"
#include "gstchtfingerprintmeta.h"
#include "gstchttrackmeta.h"
#include "gsttest.h"

using namespace gsttest;
using cht::Box;
using cht::PixelFormat;

namespace
{

GstHarness *makeHarness(const std::string &launch, PixelFormat f, int w, int h)
{
    GstHarness *h_ = gst_harness_new_parse(launch.c_str());
    gst_harness_set_src_caps_str(h_, capsString(f, w, h).c_str());
    return h_;
}

GstElement *trackerOf(GstHarness *h)
{
    return gst_bin_get_by_name(GST_BIN(h->element), "t");
}

std::vector<Box> boxesOf(GstBuffer *buf)
{
    std::vector<Box> out;
    for (const Roi &r : roisOf(buf))
        out.push_back(r.box);
    return out;
}

// The first target of the last "colorhisttrack" message on the bus.
struct Reported {
    Box box;
    double nx = -1, ny = -1, nw = -1, nh = -1;
};
bool lastReported(BusWatch &bus, Reported *out)
{
    bool found = false;
    for (GstMessage *m : bus.drain()) {
        const GstStructure *s = gst_message_get_structure(m);
        if (s && gst_structure_has_name(s, "colorhisttrack")) {
            const GValue *targets = gst_structure_get_value(s, "targets");
            if (gst_value_list_get_size(targets) > 0) {
                const GstStructure *t
                    = gst_value_get_structure(gst_value_list_get_value(targets, 0));
                gst_structure_get_int(t, "x", &out->box.x);
                gst_structure_get_int(t, "y", &out->box.y);
                gst_structure_get_int(t, "width", &out->box.width);
                gst_structure_get_int(t, "height", &out->box.height);
                const GstStructure *n
                    = gst_value_get_structure(gst_structure_get_value(t, "box-normalized"));
                found = n && gst_structure_get_double(n, "x", &out->nx)
                    && gst_structure_get_double(n, "y", &out->ny)
                    && gst_structure_get_double(n, "width", &out->nw)
                    && gst_structure_get_double(n, "height", &out->nh);
            }
        }
        gst_message_unref(m);
    }
    return found;
}

} // namespace

TEST(ProcessingSize, BoxesComeBackInVideoCoordinates)
{
    // A 640x480 video tracked at 320x240 (tracker-height follows the aspect ratio). A new
    // target is reported at its start box on its first frame: mapped to the tracker's pixels
    // and back, by hand: 100,50,40,30 -> 50,25,20,15 -> 100,50,40,30, and the odd
    // 201,101,41,31 -> 101,51,20,15 (100.5 and 121 rounded) -> 202,102,40,30.
    cht::synth::SequenceGenerator gen(cht::synth::defaultScene(640, 480, 10, 1, 11));
    GstHarness *h = makeHarness(
        "colorhisttrack name=t tracker-width=320 roi=\"100,50,40,30\"", PixelFormat::RGB, 640, 480);
    GstElement *t = trackerOf(h);
    BusWatch bus(t);
    GstBuffer *out = gst_harness_push_and_pull(h, frameBuffer(gen, 0, PixelFormat::RGB));
    EXPECT_EQ(boxesOf(out), (std::vector<Box>{Box{100, 50, 40, 30}}));
    const GstChtTrackMeta *tm = gst_buffer_get_cht_track_meta_nth(out, 0);
    ASSERT_NE(tm, nullptr);
    EXPECT_EQ((Box{tm->x, tm->y, tm->width, tm->height}), (Box{100, 50, 40, 30}));
    gst_buffer_unref(out);
    Reported r;
    ASSERT_TRUE(lastReported(bus, &r));
    EXPECT_EQ(r.box, (Box{100, 50, 40, 30}));
    EXPECT_DOUBLE_EQ(r.nx, 100.0 / 640);
    EXPECT_DOUBLE_EQ(r.ny, 50.0 / 480);
    EXPECT_DOUBLE_EQ(r.nw, 40.0 / 640);
    EXPECT_DOUBLE_EQ(r.nh, 30.0 / 480);
    // The roi property reads back as it was set.
    gchar *roi = nullptr;
    g_object_get(t, "roi", &roi, nullptr);
    EXPECT_STREQ(roi, "100,50,40,30");
    g_free(roi);

    // add-target in the video's pixels.
    guint id = 0;
    g_signal_emit_by_name(t, "add-target", 201, 101, 41, 31, &id);
    EXPECT_EQ(id, 2u);
    out = gst_harness_push_and_pull(h, frameBuffer(gen, 1, PixelFormat::RGB));
    const Roi *added = nullptr;
    const auto rois = roisOf(out);
    added = findRoi(rois, 2);
    ASSERT_NE(added, nullptr);
    EXPECT_EQ(added->box, (Box{202, 102, 40, 30}));
    gst_buffer_unref(out);

    // A mouse drag in the video's pixels starts target 3 at the dragged box.
    GstPad *src = gst_element_get_static_pad(t, "src");
    gst_pad_send_event(src,
        gst_navigation_event_new_mouse_button_press(1, 400, 300, GST_NAVIGATION_MODIFIER_NONE));
    gst_pad_send_event(src,
        gst_navigation_event_new_mouse_button_release(1, 460, 340, GST_NAVIGATION_MODIFIER_NONE));
    gst_object_unref(src);
    out = gst_harness_push_and_pull(h, frameBuffer(gen, 2, PixelFormat::RGB));
    const auto rois3 = roisOf(out);
    ASSERT_NE(findRoi(rois3, 3), nullptr);
    EXPECT_EQ(findRoi(rois3, 3)->box, (Box{400, 300, 60, 40}));
    gst_buffer_unref(out);

    // The colorhisttrack-command event, normalised and in pixels: 0.5,0.5,0.125,0.125 of 640x480
    // is 320,240,80,60 (exact at half size); 301,201,41,41 -> 151,101,20,20 -> 302,202,40,40.
    EXPECT_TRUE(gst_harness_push_upstream_event(
        h, gst_cht_command_event_new_add(0.5, 0.5, 0.125, 0.125, TRUE, nullptr)));
    EXPECT_TRUE(gst_harness_push_upstream_event(
        h, gst_cht_command_event_new_add(301, 201, 41, 41, FALSE, nullptr)));
    out = gst_harness_push_and_pull(h, frameBuffer(gen, 2, PixelFormat::RGB));
    const auto rois5 = roisOf(out);
    ASSERT_NE(findRoi(rois5, 4), nullptr);
    EXPECT_EQ(findRoi(rois5, 4)->box, (Box{320, 240, 80, 60}));
    ASSERT_NE(findRoi(rois5, 5), nullptr);
    EXPECT_EQ(findRoi(rois5, 5)->box, (Box{302, 202, 40, 40}));
    // The fingerprint meta's search radius is in video pixels too: 50 tracker pixels = 100.
    const GstChtFingerprintMeta *fp = gst_buffer_get_cht_fingerprint_meta_for_id(out, 4);
    ASSERT_NE(fp, nullptr);
    EXPECT_EQ(fp->search_radius, 100);
    EXPECT_EQ((Box{fp->x, fp->y, fp->width, fp->height}), (Box{320, 240, 80, 60}));
    gst_buffer_unref(out);

    // A right-click on target 3's box (video pixels) removes it.
    src = gst_element_get_static_pad(t, "src");
    gst_pad_send_event(src,
        gst_navigation_event_new_mouse_button_press(3, 430, 320, GST_NAVIGATION_MODIFIER_NONE));
    gst_object_unref(src);
    out = gst_harness_push_and_pull(h, frameBuffer(gen, 3, PixelFormat::RGB));
    const auto rois4 = roisOf(out);
    EXPECT_EQ(findRoi(rois4, 3), nullptr);
    gst_buffer_unref(out);
    gst_object_unref(t);
    gst_harness_teardown(h);
}

TEST(ProcessingSize, UpstreamSeedsAreMappedInAndTaggedInVideoCoordinates)
{
    cht::synth::SequenceGenerator gen(cht::synth::defaultScene(640, 480, 10, 1, 11));
    GstHarness *h = makeHarness(
        "colorhisttrack name=t tracker-width=160 seed-roi-type=person", PixelFormat::RGB, 640, 480);
    GstBuffer *in = frameBuffer(gen, 0, PixelFormat::RGB);
    gst_buffer_add_video_region_of_interest_meta(in, "person", 200, 100, 80, 120);
    GstBuffer *out = gst_harness_push_and_pull(h, in);
    const auto rois = roisOf(out);
    ASSERT_EQ(rois.size(), 1u);
    EXPECT_EQ(rois[0].id, 1);
    const GstChtTrackMeta *tm = gst_buffer_get_cht_track_meta_nth(out, 0);
    ASSERT_NE(tm, nullptr);
    // 200,100,80,120 at a quarter: 50,25,20,30, and back: exactly the detection.
    EXPECT_EQ((Box{tm->x, tm->y, tm->width, tm->height}), (Box{200, 100, 80, 120}));
    gst_buffer_unref(out);
    gst_harness_teardown(h);
}

// Frame by frame box centres of one target tracked through a generated sequence.
std::vector<std::pair<double, double>> trackCentres(
    const cht::synth::SequenceGenerator &gen, PixelFormat f, const std::string &props)
{
    const std::string launch = "colorhisttrack name=t " + props + " roi=\""
        + cht::formatBoxList({gen.truth(0, 0)}) + "\"";
    GstHarness *h = makeHarness(launch, f, gen.spec().width, gen.spec().height);
    std::vector<std::pair<double, double>> out;
    for (int n = 0; n < gen.spec().frames; ++n) {
        GstBuffer *buf = gst_harness_push_and_pull(h, frameBuffer(gen, n, f));
        const GstChtTrackMeta *tm = gst_buffer_get_cht_track_meta_nth(buf, 0);
        out.emplace_back(tm ? tm->x + tm->width / 2.0 : -1e9, tm ? tm->y + tm->height / 2.0 : -1e9);
        gst_buffer_unref(buf);
    }
    gst_harness_teardown(h);
    return out;
}

class HalfSize : public testing::TestWithParam<PixelFormat>
{
};

TEST_P(HalfSize, LandsWithinACoupleOfPixelsOfFullSize)
{
    // A 640x480 scene tracked at full size and at 320x240 (with the search radius halved, so it
    // covers the same motion). At half size each tracker pixel is two video pixels and box edges
    // round to them; the full-size tracker itself wobbles about two pixels around the truth
    // (its coarse-to-fine search). So: both stay within 5 pixels of the truth's centre, and the
    // half-size centre is on average within 3 pixels of the full-size one (7 at worst: the scale
    // step's colour check reads the ring at half the resolution, so the two may take a size
    // step on different frames; without the check the worst is below 6).
    cht::synth::SequenceGenerator gen(cht::synth::defaultScene(640, 480, 40, 1, 11));
    const auto full = trackCentres(gen, GetParam(), "search-radius=24");
    const auto half = trackCentres(gen, GetParam(), "search-radius=12 tracker-width=320");
    ASSERT_EQ(full.size(), half.size());
    double worst = 0, sum = 0;
    for (std::size_t n = 0; n < full.size(); ++n) {
        const Box truth = gen.truth(0, static_cast<int>(n));
        const double tx = truth.x + truth.width / 2.0, ty = truth.y + truth.height / 2.0;
        EXPECT_LT(std::hypot(full[n].first - tx, full[n].second - ty), 5.0) << "frame " << n;
        EXPECT_LT(std::hypot(half[n].first - tx, half[n].second - ty), 5.0) << "frame " << n;
        const double d = std::hypot(full[n].first - half[n].first, full[n].second - half[n].second);
        worst = std::max(worst, d);
        sum += d;
    }
    EXPECT_LE(sum / full.size(), 3.0);
    EXPECT_LE(worst, 7.0);
}

INSTANTIATE_TEST_SUITE_P(Formats, HalfSize,
    testing::Values(PixelFormat::RGB, PixelFormat::I420, PixelFormat::NV12), formatTestName);

TEST(ProcessingSize, OnlyOneSideKeepsTheAspectRatioAndTooLargeIsClamped)
{
    cht::synth::SequenceGenerator gen(cht::synth::defaultScene(320, 240, 6, 1, 11));
    // tracker-height=120 alone: 160x120. 40,40,20,20 -> 20,20,10,10 -> 40,40,20,20.
    GstHarness *h = makeHarness("colorhisttrack name=t tracker-height=120 roi=\"40,40,20,20\"",
        PixelFormat::GRAY8, 320, 240);
    GstElement *t = trackerOf(h);
    BusWatch bus(t);
    GstBuffer *out = gst_harness_push_and_pull(h, frameBuffer(gen, 0, PixelFormat::GRAY8));
    EXPECT_EQ(boxesOf(out), (std::vector<Box>{Box{40, 40, 20, 20}}));
    gst_buffer_unref(out);
    EXPECT_EQ(bus.warningsContaining("clamped"), 0);
    // Larger than the video: clamped to it, with one warning (not one per frame).
    g_object_set(t, "tracker-height", 1000u, nullptr);
    for (int n = 1; n < 4; ++n)
        gst_buffer_unref(gst_harness_push_and_pull(h, frameBuffer(gen, n, PixelFormat::GRAY8)));
    EXPECT_EQ(bus.warningsContaining("clamped to the video's size"), 1);
    out = gst_harness_push_and_pull(h, frameBuffer(gen, 4, PixelFormat::GRAY8));
    EXPECT_EQ(roisOf(out).size(), 1u); // still tracked, now at full size
    gst_buffer_unref(out);
    // A negative value is no guint: refused, the value in force stays.
    gst_util_set_object_arg(G_OBJECT(t), "tracker-width", "-5");
    guint width = 99;
    g_object_get(t, "tracker-width", &width, nullptr);
    EXPECT_EQ(width, 0u);
    gst_object_unref(t);
    gst_harness_teardown(h);
}

// Defect: tracker-height=1 tracked a 30x30 box as the whole 320x240 frame, and 2x2 started no
// target at all, both without a word. Now a side below 32 is raised to 32, with one warning.
TEST(ProcessingSize, TinyTrackerSizeIsRaisedToTheMinimumWithAWarning)
{
    for (const char *size : {"tracker-height=1", "tracker-width=2 tracker-height=2"}) {
        cht::synth::SequenceGenerator gen(cht::synth::defaultScene(320, 240, 6, 1, 11));
        const Box start = gen.truth(0, 0);
        GstHarness *h = makeHarness(std::string("colorhisttrack name=t ") + size + " roi=\""
                + cht::formatBoxList({start}) + "\"",
            PixelFormat::RGB, 320, 240);
        GstElement *t = trackerOf(h);
        BusWatch bus(t);
        for (int n = 0; n < 3; ++n) {
            GstBuffer *out = gst_harness_push_and_pull(h, frameBuffer(gen, n, PixelFormat::RGB));
            const std::vector<Box> boxes = boxesOf(out);
            ASSERT_EQ(boxes.size(), 1u) << size << ", frame " << n;
            // At 32 pixels a side a box is 10 video pixels a step: near its start, never the frame.
            EXPECT_LT(boxes[0].width, 3 * start.width) << size;
            EXPECT_LT(boxes[0].height, 3 * start.height) << size;
            gst_buffer_unref(out);
        }
        EXPECT_EQ(bus.warningsContaining("the minimum is 32 pixels a side"), 1) << size;
        gst_object_unref(t);
        gst_harness_teardown(h);
    }
}

TEST(ProcessingSize, ResolutionAndTrackerSizeChangeMidStream)
{
    cht::synth::SequenceGenerator gen(cht::synth::defaultScene(320, 240, 10, 1, 11));
    const Box start = gen.truth(0, 0);
    GstHarness *h = makeHarness(
        "colorhisttrack name=t tracker-width=160 roi=\"" + cht::formatBoxList({start}) + "\"",
        PixelFormat::RGB, 320, 240);
    GstElement *t = trackerOf(h);
    gst_buffer_unref(gst_harness_push_and_pull(h, frameBuffer(gen, 0, PixelFormat::RGB)));
    GstBuffer *out = gst_harness_push_and_pull(h, frameBuffer(gen, 1, PixelFormat::RGB));
    ASSERT_EQ(roisOf(out).size(), 1u);
    const Box before = roisOf(out)[0].box;
    gst_buffer_unref(out);

    // The video doubles; the tracker stays at 160x120, so the box doubles in video pixels.
    cht::synth::SequenceGenerator big(cht::synth::defaultScene(640, 480, 10, 1, 11));
    gst_harness_set_src_caps_str(h, capsString(PixelFormat::RGB, 640, 480).c_str());
    out = gst_harness_push_and_pull(h, frameBuffer(big, 2, PixelFormat::RGB));
    auto rois = roisOf(out);
    gst_buffer_unref(out);
    ASSERT_EQ(rois.size(), 1u);
    EXPECT_EQ(rois[0].id, 1);
    EXPECT_NEAR(rois[0].box.x, before.x * 2, 2);
    EXPECT_NEAR(rois[0].box.y, before.y * 2, 2);
    EXPECT_NEAR(rois[0].box.width, before.width * 2, 2);
    EXPECT_NEAR(rois[0].box.height, before.height * 2, 2);
    const Box atDouble = rois[0].box;

    // tracker-width changed while playing: the box is rescaled into the new tracker size and
    // comes out where it was (within the rounding of the coarser pixels).
    g_object_set(t, "tracker-width", 320u, nullptr);
    out = gst_harness_push_and_pull(h, frameBuffer(big, 2, PixelFormat::RGB));
    rois = roisOf(out);
    gst_buffer_unref(out);
    ASSERT_EQ(rois.size(), 1u);
    EXPECT_EQ(rois[0].id, 1);
    EXPECT_NEAR(rois[0].box.x, atDouble.x, 4);
    EXPECT_NEAR(rois[0].box.y, atDouble.y, 4);
    // And back to the video's size.
    g_object_set(t, "tracker-width", 0u, nullptr);
    for (int n = 3; n < 6; ++n) {
        out = gst_harness_push_and_pull(h, frameBuffer(big, n, PixelFormat::RGB));
        ASSERT_EQ(roisOf(out).size(), 1u) << "frame " << n;
        EXPECT_EQ(roisOf(out)[0].id, 1);
        gst_buffer_unref(out);
    }
    gst_object_unref(t);
    gst_harness_teardown(h);
}

TEST(ProcessingSize, RoiTakesNormalisedBoxes)
{
    cht::synth::SequenceGenerator gen(cht::synth::defaultScene(320, 240, 4, 1, 11));
    // 0.25,0.25,0.125,0.125 of 320x240: 80,60,40,30.
    GstHarness *h = makeHarness(
        "colorhisttrack name=t roi=\"0.25,0.25,0.125,0.125\"", PixelFormat::RGB, 320, 240);
    GstElement *t = trackerOf(h);
    BusWatch bus(t);
    GstBuffer *out = gst_harness_push_and_pull(h, frameBuffer(gen, 0, PixelFormat::RGB));
    EXPECT_EQ(boxesOf(out), (std::vector<Box>{Box{80, 60, 40, 30}}));
    gst_buffer_unref(out);
    // With tracker-width too: the same box.
    g_object_set(
        t, "tracker-width", 160u, "roi", "0.25,0.25,0.125,0.125;0.5,0.5,0.25,0.25", nullptr);
    out = gst_harness_push_and_pull(h, frameBuffer(gen, 1, PixelFormat::RGB));
    EXPECT_EQ(boxesOf(out), (std::vector<Box>{Box{80, 60, 40, 30}, Box{160, 120, 80, 60}}));
    gst_buffer_unref(out);
    bus.drain();
    // Malformed: each refused with a warning naming the problem; the good value stays.
    const std::pair<const char *, const char *> bad[] = {
        {"0.5,10,0.1,0.1", "cannot be mixed"},
        {"1.5,0.0,0.1,0.1", "outside 0..1"},
        {"0.9,0.0,0.2,0.1", "reaches past the frame"},
        {"0.1,0.1,0.0,0.1", "must be positive"},
        {"0.1,0.1,0.1", "does not have the form"},
        {"0.1,0.1,x.1,0.1", "not a number"},
        {"0.1,0.1,0.1,0.1;5,5,10,10", "cannot be mixed"},
    };
    for (const auto &[text, why] : bad) {
        g_object_set(t, "roi", text, nullptr);
        EXPECT_EQ(bus.warningsContaining(why), 1) << text;
    }
    gchar *roi = nullptr;
    g_object_get(t, "roi", &roi, nullptr);
    EXPECT_STREQ(roi, "0.25,0.25,0.125,0.125;0.5,0.5,0.25,0.25");
    g_free(roi);
    gst_object_unref(t);
    gst_harness_teardown(h);
}

TEST(ProcessingSize, ParseRoiByHand)
{
    std::string error;
    auto px = chtgst::parseRoi("10,20,30,40; 1,2,3,4;", &error);
    ASSERT_TRUE(px);
    ASSERT_EQ(px->size(), 2u);
    EXPECT_FALSE((*px)[0].normalized);
    EXPECT_EQ((*px)[1].toPixels(0, 0), (Box{1, 2, 3, 4}));
    auto n = chtgst::parseRoi(" 0.5 , 0.25,0.5,0.75 ;", &error);
    ASSERT_TRUE(n);
    ASSERT_EQ(n->size(), 1u);
    EXPECT_TRUE((*n)[0].normalized);
    EXPECT_EQ((*n)[0].toPixels(100, 200), (Box{50, 50, 50, 150}));
    EXPECT_FALSE(chtgst::parseRoi("0.1,0.1,0.1,0.1;;0.2,0.2,0.1,0.1", &error));
    EXPECT_NE(error.find("box 2"), std::string::npos) << error;
    EXPECT_TRUE(chtgst::parseRoi("", &error)->empty());
}

int main(int argc, char **argv)
{
    testing::InitGoogleTest(&argc, argv);
    testing::AddGlobalTestEnvironment(new GstEnvironment);
    testing::UnitTest::GetInstance()->listeners().Append(new Deadline(180));
    return RUN_ALL_TESTS();
}
