// SPDX-License-Identifier: LGPL-2.1-or-later
// GstHarness tests of the colorhisttrack element: formats, ids, properties and signals while
// playing, navigation, upstream seeds, bad input, resolution changes and flushes.
#include <gst/video/navigation.h>

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "colorhisttrack/boxlist.h"
#include "gstchtfingerprintmeta.h"
#include "gstchttrackmeta.h"
#include "gsttest.h"

using namespace gsttest;
using cht::Box;
using cht::PixelFormat;

namespace
{

cht::synth::SequenceGenerator scene(int targets = 1, int frames = 40, std::uint32_t seed = 11)
{
    cht::synth::SequenceSpec spec = cht::synth::defaultScene(320, 240, frames, targets, seed);
    return cht::synth::SequenceGenerator(spec);
}

GstHarness *makeHarness(const char *launch, PixelFormat format, int w = 320, int h = 240)
{
    GstHarness *h_ = gst_harness_new_parse(launch);
    gst_harness_set_src_caps_str(h_, capsString(format, w, h).c_str());
    return h_;
}

GstElement *trackerOf(GstHarness *h)
{
    // gst_harness_new_parse wraps the element in a bin; find colorhisttrack inside.
    if (GST_IS_BIN(h->element))
        return gst_bin_get_by_name(GST_BIN(h->element), "t");
    return GST_ELEMENT(gst_object_ref(h->element));
}

} // namespace

class Formats : public testing::TestWithParam<PixelFormat>
{
};

TEST_P(Formats, TracksTheGeneratedTarget)
{
    const PixelFormat format = GetParam();
    auto gen = scene();
    const Box start = gen.truth(0, 0);
    const std::string launch
        = "colorhisttrack name=t search-radius=16 roi=\"" + cht::formatBoxList({start}) + "\"";
    GstHarness *h = makeHarness(launch.c_str(), format);
    double sumOverlap = 0;
    for (int n = 0; n < 30; ++n) {
        GstBuffer *out = gst_harness_push_and_pull(h, frameBuffer(gen, n, format));
        ASSERT_NE(out, nullptr);
        const auto rois = roisOf(out);
        ASSERT_EQ(rois.size(), 1u) << "frame " << n;
        EXPECT_EQ(rois[0].id, 1);
        EXPECT_EQ(rois[0].type, "object");
        EXPECT_GE(rois[0].confidence, 0.0);
        EXPECT_LE(rois[0].confidence, 1.0);
        if (n == 0) {
            EXPECT_EQ(rois[0].box, start);
        }
        sumOverlap += cht::overlap(rois[0].box, gen.truth(0, n));
        gst_buffer_unref(out);
    }
    EXPECT_GT(sumOverlap / 30, 0.6) << cht::pixelFormatName(format);
    gst_harness_teardown(h);
}

INSTANTIATE_TEST_SUITE_P(Caps, Formats, kAllFormats, formatTestName);

TEST(ColorHistTrack, RefusesUnsupportedCaps)
{
    GstHarness *h = gst_harness_new("colorhisttrack");
    GstCaps *caps
        = gst_caps_from_string("video/x-raw,format=YUY2,width=320,height=240,framerate=25/1");
    GstPad *sink = gst_element_get_static_pad(h->element, "sink");
    EXPECT_FALSE(gst_pad_query_accept_caps(sink, caps));
    gst_object_unref(sink);
    gst_caps_unref(caps);
    gst_harness_teardown(h);
}

TEST(ColorHistTrack, SeveralTargetsKeepTheirIds)
{
    auto gen = scene(3);
    std::vector<Box> starts = {gen.truth(0, 0), gen.truth(1, 0), gen.truth(2, 0)};
    const std::string launch = "colorhisttrack name=t search-radius=16 threads=2 roi=\""
        + cht::formatBoxList(starts) + "\"";
    GstHarness *h = makeHarness(launch.c_str(), PixelFormat::RGB);
    for (int n = 0; n < 20; ++n) {
        GstBuffer *out = gst_harness_push_and_pull(h, frameBuffer(gen, n, PixelFormat::RGB));
        const auto rois = roisOf(out);
        ASSERT_EQ(rois.size(), 3u);
        for (int t = 0; t < 3; ++t) {
            const Roi *r = findRoi(rois, t + 1);
            ASSERT_NE(r, nullptr);
            EXPECT_GT(cht::overlap(r->box, gen.truth(t, n)), 0.3)
                << "target " << t << " frame " << n;
        }
        gst_buffer_unref(out);
    }
    gst_harness_teardown(h);
}

TEST(ColorHistTrack, PostsMessagesWithTimesAndTargets)
{
    auto gen = scene();
    const std::string launch
        = "colorhisttrack name=t roi=\"" + cht::formatBoxList({gen.truth(0, 0)}) + "\"";
    GstHarness *h = makeHarness(launch.c_str(), PixelFormat::RGB);
    GstElement *t = trackerOf(h);
    BusWatch bus(t);
    for (int n = 0; n < 3; ++n)
        gst_buffer_unref(gst_harness_push_and_pull(h, frameBuffer(gen, n, PixelFormat::RGB)));
    int seen = 0;
    for (GstMessage *m : bus.drain()) {
        const GstStructure *s = gst_message_get_structure(m);
        if (GST_MESSAGE_TYPE(m) == GST_MESSAGE_ELEMENT
            && gst_structure_has_name(s, "colorhisttrack")) {
            guint64 ts = 0, rt = 0, st = 0, dur = 0;
            EXPECT_TRUE(gst_structure_get_uint64(s, "timestamp", &ts));
            EXPECT_TRUE(gst_structure_get_uint64(s, "running-time", &rt));
            EXPECT_TRUE(gst_structure_get_uint64(s, "stream-time", &st));
            EXPECT_TRUE(gst_structure_get_uint64(s, "duration", &dur));
            EXPECT_EQ(ts, gst_util_uint64_scale(seen, GST_SECOND, 25));
            EXPECT_EQ(dur, GST_SECOND / 25);
            const GValue *targets = gst_structure_get_value(s, "targets");
            ASSERT_TRUE(GST_VALUE_HOLDS_LIST(targets));
            ASSERT_EQ(gst_value_list_get_size(targets), 1u);
            const GstStructure *target
                = gst_value_get_structure(gst_value_list_get_value(targets, 0));
            guint id = 0;
            gint x = 0, width = 0;
            double confidence = -1;
            EXPECT_TRUE(gst_structure_get_uint(target, "id", &id));
            EXPECT_TRUE(gst_structure_get_int(target, "x", &x));
            EXPECT_TRUE(gst_structure_get_int(target, "width", &width));
            EXPECT_TRUE(gst_structure_get_double(target, "confidence", &confidence));
            EXPECT_STREQ(gst_structure_get_string(target, "state"), "tracking");
            EXPECT_EQ(id, 1u);
            EXPECT_EQ(width, gen.truth(0, 0).width);
            ++seen;
        }
        gst_message_unref(m);
    }
    EXPECT_EQ(seen, 3);
    // updates=none silences them.
    g_object_set(t, "updates", 2, nullptr);
    gst_buffer_unref(gst_harness_push_and_pull(h, frameBuffer(gen, 3, PixelFormat::RGB)));
    for (GstMessage *m : bus.drain()) {
        EXPECT_FALSE(gst_structure_has_name(gst_message_get_structure(m), "colorhisttrack"));
        gst_message_unref(m);
    }
    gst_object_unref(t);
    gst_harness_teardown(h);
}

TEST(ColorHistTrack, SignalsAddAndRemoveTargets)
{
    auto gen = scene(2);
    GstHarness *h = makeHarness("colorhisttrack name=t search-radius=16", PixelFormat::RGB);
    GstElement *t = trackerOf(h);
    BusWatch bus(t);
    GstBuffer *out = gst_harness_push_and_pull(h, frameBuffer(gen, 0, PixelFormat::RGB));
    EXPECT_TRUE(roisOf(out).empty());
    gst_buffer_unref(out);

    const Box a = gen.truth(0, 1), b = gen.truth(1, 1);
    guint ida = 0, idb = 0, bad = 99;
    g_signal_emit_by_name(t, "add-target", a.x, a.y, a.width, a.height, &ida);
    g_signal_emit_by_name(t, "add-target", b.x, b.y, b.width, b.height, &idb);
    g_signal_emit_by_name(t, "add-target", 5000, 5000, 10, 10, &bad);
    EXPECT_EQ(ida, 1u);
    EXPECT_EQ(idb, 2u);
    EXPECT_EQ(bad, 0u);
    EXPECT_EQ(bus.warningsContaining("outside"), 1);

    out = gst_harness_push_and_pull(h, frameBuffer(gen, 1, PixelFormat::RGB));
    auto rois = roisOf(out);
    ASSERT_EQ(rois.size(), 2u);
    EXPECT_EQ(findRoi(rois, 1)->box, a);
    EXPECT_EQ(findRoi(rois, 2)->box, b);
    gst_buffer_unref(out);

    gboolean removed = FALSE;
    g_signal_emit_by_name(t, "remove-target", 1u, &removed);
    EXPECT_TRUE(removed);
    g_signal_emit_by_name(t, "remove-target", 42u, &removed);
    EXPECT_FALSE(removed);
    out = gst_harness_push_and_pull(h, frameBuffer(gen, 2, PixelFormat::RGB));
    rois = roisOf(out);
    ASSERT_EQ(rois.size(), 1u);
    EXPECT_EQ(rois[0].id, 2);
    gst_buffer_unref(out);

    // Ids are never reused: the next target is 3.
    guint idc = 0;
    g_signal_emit_by_name(t, "add-target", a.x, a.y, a.width, a.height, &idc);
    EXPECT_EQ(idc, 3u);
    g_signal_emit_by_name(t, "clear-targets");
    out = gst_harness_push_and_pull(h, frameBuffer(gen, 3, PixelFormat::RGB));
    EXPECT_TRUE(roisOf(out).empty());
    gst_buffer_unref(out);
    guint count = 99;
    g_object_get(t, "target-count", &count, nullptr);
    EXPECT_EQ(count, 0u);
    gst_object_unref(t);
    gst_harness_teardown(h);
}

TEST(ColorHistTrack, PropertyChangesWhilePlaying)
{
    auto gen = scene();
    const std::string launch = "colorhisttrack name=t search-radius=16 roi=\""
        + cht::formatBoxList({gen.truth(0, 0)}) + "\"";
    GstHarness *h = makeHarness(launch.c_str(), PixelFormat::RGB);
    GstElement *t = trackerOf(h);
    BusWatch bus(t);
    int n = 0;
    auto step = [&]() {
        GstBuffer *out = gst_harness_push_and_pull(h, frameBuffer(gen, n, PixelFormat::RGB));
        auto rois = roisOf(out);
        gst_buffer_unref(out);
        ++n;
        return rois;
    };
    for (int i = 0; i < 5; ++i)
        ASSERT_EQ(step().size(), 1u);
    // Model parameters: the target is relearned where it is and keeps its id.
    g_object_set(
        t, "color-bits", 5, "color-space", GST_CHT_COLOR_SPACE_HSV, "search-radius", 24, nullptr);
    for (int i = 0; i < 5; ++i) {
        auto rois = step();
        ASSERT_EQ(rois.size(), 1u);
        EXPECT_EQ(rois[0].id, 1);
        EXPECT_GT(cht::overlap(rois[0].box, gen.truth(0, n - 1)), 0.5);
    }
    // k = 7 is invalid for three channels: refused with one warning, tracking goes on.
    g_object_set(t, "color-bits", 7, nullptr);
    for (int i = 0; i < 3; ++i)
        ASSERT_EQ(step().size(), 1u);
    EXPECT_EQ(bus.warningsContaining("k = 7"), 1);
    // roi replaces the targets with new ones.
    const Box c = gen.truth(0, n);
    g_object_set(t, "roi", cht::formatBoxList({c}).c_str(), nullptr);
    auto rois = step();
    ASSERT_EQ(rois.size(), 1u);
    EXPECT_EQ(rois[0].id, 2);
    EXPECT_EQ(rois[0].box, c);
    // Another label.
    g_object_set(t, "label", "drone", nullptr);
    rois = step();
    ASSERT_EQ(rois.size(), 1u);
    EXPECT_EQ(rois[0].type, "drone");
    gst_object_unref(t);
    gst_harness_teardown(h);
}

TEST(ColorHistTrack, InvalidSettingAtStartWarnsOnceAndTrackingGoesOn)
{
    // k = 7 cannot be checked until the format is known (it is valid for GRAY8).
    auto gen = scene();
    const std::string launch = "colorhisttrack name=t color-bits=7 roi=\""
        + cht::formatBoxList({gen.truth(0, 0)}) + "\"";
    GstHarness *h = makeHarness(launch.c_str(), PixelFormat::RGB);
    GstElement *t = trackerOf(h);
    BusWatch bus(t);
    for (int n = 0; n < 3; ++n) {
        GstBuffer *out = gst_harness_push_and_pull(h, frameBuffer(gen, n, PixelFormat::RGB));
        EXPECT_EQ(roisOf(out).size(), 1u);
        gst_buffer_unref(out);
    }
    EXPECT_EQ(bus.warningsContaining("k = 7"), 1);
    gst_object_unref(t);
    gst_harness_teardown(h);
}

TEST(ColorHistTrack, MalformedRoiIsRefusedWithAWarning)
{
    auto gen = scene();
    const Box start = gen.truth(0, 0);
    const std::string launch = "colorhisttrack name=t roi=\"" + cht::formatBoxList({start}) + "\"";
    GstHarness *h = makeHarness(launch.c_str(), PixelFormat::RGB);
    GstElement *t = trackerOf(h);
    BusWatch bus(t);
    gst_buffer_unref(gst_harness_push_and_pull(h, frameBuffer(gen, 0, PixelFormat::RGB)));
    for (const char *bad : {"1,2,3", "a,b,c,d", "10,10,0,5", "1,2,3,4,5", "1,2,3,4;;x"}) {
        g_object_set(t, "roi", bad, nullptr);
        EXPECT_EQ(bus.warningsContaining("Ignoring roi"), 1) << bad;
    }
    gchar *roi = nullptr;
    g_object_get(t, "roi", &roi, nullptr);
    EXPECT_EQ(std::string(roi), cht::formatBoxList({start})); // the good value stays
    g_free(roi);
    // A well-formed box outside the frame: a warning at the next frame, the stream goes on.
    g_object_set(t, "roi", "1000,1000,20,20", nullptr);
    GstBuffer *out = gst_harness_push_and_pull(h, frameBuffer(gen, 1, PixelFormat::RGB));
    ASSERT_NE(out, nullptr);
    EXPECT_TRUE(roisOf(out).empty());
    gst_buffer_unref(out);
    EXPECT_EQ(bus.warningsContaining("outside"), 1);
    gst_object_unref(t);
    gst_harness_teardown(h);
}

// Defect: a malformed roi of a million boxes gave an 8 MB warning that echoed it whole.
TEST(ColorHistTrack, MalformedHugeRoiGivesAShortWarning)
{
    GstElement *t = gst_element_factory_make("colorhisttrack", nullptr);
    ASSERT_NE(t, nullptr);
    BusWatch bus(t);
    std::string roi;
    roi.reserve(9'000'000);
    for (int i = 0; i < 1'000'000; ++i)
        roi += "1,1,4,4;";
    roi += "1,1,4"; // box 1,000,001 is malformed
    g_object_set(t, "roi", roi.c_str(), nullptr);
    std::vector<std::string> texts;
    for (GstMessage *m : bus.drain()) {
        if (GST_MESSAGE_TYPE(m) == GST_MESSAGE_WARNING) {
            GError *err = nullptr;
            gchar *debug = nullptr;
            gst_message_parse_warning(m, &err, &debug);
            texts.emplace_back(err->message);
            g_error_free(err);
            g_free(debug);
        }
        gst_message_unref(m);
    }
    ASSERT_EQ(texts.size(), 1u);
    EXPECT_LT(texts[0].size(), 600u);
    EXPECT_NE(texts[0].find("box 1000001"), std::string::npos) << texts[0];
    EXPECT_NE(texts[0].find("more characters"), std::string::npos) << texts[0];
    gst_object_unref(t);
}

// Defect: nothing bounded the targets (10,000 cost 2.1 GB and 20 s a frame, with no warning).
// max-targets bounds every way in: roi, add-target and upstream seeds, one warning each.
TEST(ColorHistTrack, MaxTargetsBoundsEveryWayIn)
{
    auto gen = scene(2);
    GstHarness *h
        = makeHarness("colorhisttrack name=t max-targets=3 seed-roi-type=person search-radius=8",
            PixelFormat::RGB);
    GstElement *t = trackerOf(h);
    BusWatch bus(t);
    std::vector<Box> boxes;
    for (int i = 0; i < 5; ++i)
        boxes.push_back(Box{10 + 40 * i, 10, 20, 20});
    g_object_set(t, "roi", cht::formatBoxList(boxes).c_str(), nullptr);
    gst_buffer_unref(gst_harness_push_and_pull(h, frameBuffer(gen, 0, PixelFormat::RGB)));
    guint count = 0;
    g_object_get(t, "target-count", &count, nullptr);
    EXPECT_EQ(count, 3u);
    EXPECT_EQ(bus.warningsContaining("2 target(s) from roi not started: max-targets is 3"), 1);
    guint id = 99;
    g_signal_emit_by_name(t, "add-target", 10, 100, 20, 20, &id);
    EXPECT_EQ(id, 0u);
    EXPECT_EQ(bus.warningsContaining("max-targets"), 1);
    // A detector's boxes every frame: one warning, not one per frame.
    for (int n = 1; n < 4; ++n) {
        GstBuffer *in = frameBuffer(gen, n, PixelFormat::RGB);
        gst_buffer_add_video_region_of_interest_meta(in, "person", 200, 150, 30, 30);
        gst_buffer_unref(gst_harness_push_and_pull(h, in));
    }
    g_object_get(t, "target-count", &count, nullptr);
    EXPECT_EQ(count, 3u);
    EXPECT_EQ(bus.warningsContaining("start no more targets: max-targets is 3"), 1);
    // Room again: a removal lets the next add in.
    gboolean removed = FALSE;
    g_signal_emit_by_name(t, "remove-target", 1u, &removed);
    EXPECT_TRUE(removed);
    gst_buffer_unref(gst_harness_push_and_pull(h, frameBuffer(gen, 4, PixelFormat::RGB)));
    g_signal_emit_by_name(t, "add-target", 10, 100, 20, 20, &id);
    EXPECT_GT(id, 0u);
    gst_object_unref(t);
    gst_harness_teardown(h);
}

TEST(ColorHistTrack, MaxTargetsHasASafeDefault)
{
    GstElement *t = gst_element_factory_make("colorhisttrack", nullptr);
    ASSERT_NE(t, nullptr);
    guint max = 0;
    g_object_get(t, "max-targets", &max, nullptr);
    EXPECT_EQ(max, 256u);
    gst_object_unref(t);
    // 10,000 boxes in roi: 256 tracked, one warning.
    auto gen = scene();
    GstHarness *h
        = makeHarness("colorhisttrack name=t search-radius=2 updates=none", PixelFormat::RGB);
    t = trackerOf(h);
    BusWatch bus(t);
    std::vector<Box> boxes;
    for (int i = 0; i < 10000; ++i)
        boxes.push_back(Box{(i * 8) % 312, (i / 39 * 8) % 232, 8, 8});
    g_object_set(t, "roi", cht::formatBoxList(boxes).c_str(), nullptr);
    gst_buffer_unref(gst_harness_push_and_pull(h, frameBuffer(gen, 0, PixelFormat::RGB)));
    guint count = 0;
    g_object_get(t, "target-count", &count, nullptr);
    EXPECT_EQ(count, 256u);
    EXPECT_EQ(bus.warningsContaining("9744 target(s) from roi not started: max-targets is 256"), 1);
    gst_object_unref(t);
    gst_harness_teardown(h);
}

TEST(ColorHistTrack, MouseDragStartsAndRightClickRemoves)
{
    auto gen = scene();
    GstHarness *h = makeHarness("colorhisttrack name=t search-radius=16", PixelFormat::RGB);
    gst_buffer_unref(gst_harness_push_and_pull(h, frameBuffer(gen, 0, PixelFormat::RGB)));
    const Box b = gen.truth(0, 1);
    // A drag from one corner to the other, as a video sink sends it upstream.
    EXPECT_TRUE(gst_harness_push_upstream_event(h,
        gst_navigation_event_new_mouse_button_press(
            1, b.x + b.width, b.y + b.height, GST_NAVIGATION_MODIFIER_NONE)));
    EXPECT_TRUE(gst_harness_push_upstream_event(
        h, gst_navigation_event_new_mouse_move(b.x + 5, b.y + 5, GST_NAVIGATION_MODIFIER_NONE)));
    EXPECT_TRUE(gst_harness_push_upstream_event(h,
        gst_navigation_event_new_mouse_button_release(1, b.x, b.y, GST_NAVIGATION_MODIFIER_NONE)));
    // The event went on upstream.
    guint navigation = 0;
    while (GstEvent *e = gst_harness_try_pull_upstream_event(h)) {
        if (GST_EVENT_TYPE(e) == GST_EVENT_NAVIGATION)
            ++navigation;
        gst_event_unref(e);
    }
    EXPECT_EQ(navigation, 3u);
    GstBuffer *out = gst_harness_push_and_pull(h, frameBuffer(gen, 1, PixelFormat::RGB));
    auto rois = roisOf(out);
    gst_buffer_unref(out);
    ASSERT_EQ(rois.size(), 1u);
    EXPECT_EQ(rois[0].id, 1);
    EXPECT_EQ(rois[0].box, b);
    // A click (no drag) starts nothing.
    gst_harness_push_upstream_event(
        h, gst_navigation_event_new_mouse_button_press(1, 10, 10, GST_NAVIGATION_MODIFIER_NONE));
    gst_harness_push_upstream_event(
        h, gst_navigation_event_new_mouse_button_release(1, 11, 11, GST_NAVIGATION_MODIFIER_NONE));
    out = gst_harness_push_and_pull(h, frameBuffer(gen, 2, PixelFormat::RGB));
    rois = roisOf(out);
    gst_buffer_unref(out);
    ASSERT_EQ(rois.size(), 1u);
    // Right-click inside the target removes it.
    const Box now = rois[0].box;
    gst_harness_push_upstream_event(h,
        gst_navigation_event_new_mouse_button_press(
            3, now.x + now.width / 2.0, now.y + now.height / 2.0, GST_NAVIGATION_MODIFIER_NONE));
    out = gst_harness_push_and_pull(h, frameBuffer(gen, 3, PixelFormat::RGB));
    EXPECT_TRUE(roisOf(out).empty());
    gst_buffer_unref(out);
    gst_harness_teardown(h);
}

TEST(ColorHistTrack, UpstreamRoiSeedsTargets)
{
    auto gen = scene(2);
    GstHarness *h = makeHarness(
        "colorhisttrack name=t seed-roi-type=person search-radius=16", PixelFormat::RGB);
    for (int n = 0; n < 6; ++n) {
        GstBuffer *in = frameBuffer(gen, n, PixelFormat::RGB);
        // A "detector" reports target 0 on every frame, and target 1 from frame 3 on, plus
        // a box of another type that must be ignored.
        const Box d0 = gen.truth(0, n), d1 = gen.truth(1, n);
        gst_buffer_add_video_region_of_interest_meta(in, "person", d0.x, d0.y, d0.width, d0.height);
        if (n >= 3)
            gst_buffer_add_video_region_of_interest_meta(
                in, "person", d1.x, d1.y, d1.width, d1.height);
        gst_buffer_add_video_region_of_interest_meta(in, "car", 0, 0, 30, 30);
        GstBuffer *out = gst_harness_push_and_pull(h, in);
        std::vector<Roi> people, others;
        for (const Roi &r : roisOf(out))
            (r.type == "person" ? people : others).push_back(r);
        gst_buffer_unref(out);
        // The detections are tagged with their targets' ids; none gets a second ROI meta.
        ASSERT_EQ(people.size(), n >= 3 ? 2u : 1u) << "frame " << n;
        ASSERT_EQ(others.size(), 1u) << "frame " << n;
        EXPECT_EQ(others[0].type, "car");
        ASSERT_NE(findRoi(people, 1), nullptr); // the detection overlapping a target starts none
        EXPECT_EQ(findRoi(people, 1)->box, d0);
        if (n >= 3) {
            ASSERT_NE(findRoi(people, 2), nullptr);
            EXPECT_EQ(findRoi(people, 2)->box, d1);
        }
    }
    gst_harness_teardown(h);
}

TEST(ColorHistTrack, ResolutionChangeRescalesTargets)
{
    auto gen = scene();
    const Box start = gen.truth(0, 0);
    const std::string launch = "colorhisttrack name=t roi=\"" + cht::formatBoxList({start}) + "\"";
    GstHarness *h = makeHarness(launch.c_str(), PixelFormat::RGB);
    gst_buffer_unref(gst_harness_push_and_pull(h, frameBuffer(gen, 0, PixelFormat::RGB)));
    GstBuffer *out = gst_harness_push_and_pull(h, frameBuffer(gen, 1, PixelFormat::RGB));
    const Box before = roisOf(out).at(0).box;
    gst_buffer_unref(out);

    // Same scene at twice the size: the box doubles and the target goes on with its id.
    cht::synth::SequenceSpec big = cht::synth::defaultScene(640, 480, 40, 1, 11);
    cht::synth::SequenceGenerator bigGen(big);
    gst_harness_set_src_caps_str(h, capsString(PixelFormat::RGB, 640, 480).c_str());
    out = gst_harness_push_and_pull(h, frameBuffer(bigGen, 2, PixelFormat::RGB));
    auto rois = roisOf(out);
    gst_buffer_unref(out);
    ASSERT_EQ(rois.size(), 1u);
    EXPECT_EQ(rois[0].id, 1);
    EXPECT_EQ(rois[0].box, (Box{before.x * 2, before.y * 2, before.width * 2, before.height * 2}));
    // And down to a size where the box falls off: no crash, a warning, the stream goes on.
    gst_harness_set_src_caps_str(h, capsString(PixelFormat::GRAY8, 64, 48).c_str());
    cht::synth::SequenceGenerator tiny(cht::synth::defaultScene(64, 48, 5, 1, 2));
    for (int n = 0; n < 3; ++n) {
        out = gst_harness_push_and_pull(h, frameBuffer(tiny, n, PixelFormat::GRAY8));
        ASSERT_NE(out, nullptr);
        gst_buffer_unref(out);
    }
    gst_harness_teardown(h);
}

TEST(ColorHistTrack, FlushKeepsTargetsAndIds)
{
    auto gen = scene();
    const std::string launch = "colorhisttrack name=t search-radius=16 roi=\""
        + cht::formatBoxList({gen.truth(0, 0)}) + "\"";
    GstHarness *h = makeHarness(launch.c_str(), PixelFormat::RGB);
    for (int n = 0; n < 5; ++n)
        gst_buffer_unref(gst_harness_push_and_pull(h, frameBuffer(gen, n, PixelFormat::RGB)));
    EXPECT_TRUE(gst_harness_push_event(h, gst_event_new_flush_start()));
    EXPECT_TRUE(gst_harness_push_event(h, gst_event_new_flush_stop(TRUE)));
    GstSegment segment;
    gst_segment_init(&segment, GST_FORMAT_TIME);
    EXPECT_TRUE(gst_harness_push_event(h, gst_event_new_segment(&segment)));
    // After the flush the stream goes on a few frames later (a short seek forward).
    for (int n = 8; n < 14; ++n) {
        GstBuffer *out = gst_harness_push_and_pull(h, frameBuffer(gen, n, PixelFormat::RGB));
        auto rois = roisOf(out);
        gst_buffer_unref(out);
        ASSERT_EQ(rois.size(), 1u);
        EXPECT_EQ(rois[0].id, 1);
        EXPECT_GT(cht::overlap(rois[0].box, gen.truth(0, n)), 0.5) << "frame " << n;
    }
    gst_harness_teardown(h);
}

TEST(ColorHistTrack, RestartStartsClean)
{
    auto gen = scene();
    const std::string launch = "colorhisttrack name=t search-radius=16 roi=\""
        + cht::formatBoxList({gen.truth(0, 0)}) + "\"";
    GstHarness *h = makeHarness(launch.c_str(), PixelFormat::RGB);
    GstElement *t = trackerOf(h);
    guint id = 0;
    g_signal_emit_by_name(t, "add-target", 0, 0, 40, 40, &id);
    EXPECT_EQ(id, 2u);
    gst_buffer_unref(gst_harness_push_and_pull(h, frameBuffer(gen, 0, PixelFormat::RGB)));
    gst_element_set_state(h->element, GST_STATE_NULL);
    gst_harness_play(h);
    gst_harness_set_src_caps_str(h, capsString(PixelFormat::RGB, 320, 240).c_str());
    GstBuffer *out = gst_harness_push_and_pull(h, frameBuffer(gen, 0, PixelFormat::RGB));
    auto rois = roisOf(out);
    gst_buffer_unref(out);
    ASSERT_EQ(rois.size(), 1u); // the roi property again, the signal's target gone
    EXPECT_EQ(rois[0].id, 1);
    gst_object_unref(t);
    gst_harness_teardown(h);
}

TEST(ColorHistTrack, OccludedTargetIsLostAndReacquired)
{
    cht::synth::SequenceSpec spec = cht::synth::defaultScene(320, 240, 70, 1, 5);
    spec.targets[0].vx = 1.0;
    spec.targets[0].vy = 0.5;
    spec.targets[0].occludedFrom = 20;
    spec.targets[0].occludedTo = 40;
    cht::synth::SequenceGenerator gen(spec);
    const std::string launch = "colorhisttrack name=t search-radius=12 roi=\""
        + cht::formatBoxList({gen.truth(0, 0)}) + "\"";
    GstHarness *h = makeHarness(launch.c_str(), PixelFormat::RGB);
    GstElement *t = trackerOf(h);
    BusWatch bus(t);
    int lostAt = -1, backAt = -1;
    for (int n = 0; n < 70; ++n) {
        GstBuffer *out = gst_harness_push_and_pull(h, frameBuffer(gen, n, PixelFormat::RGB));
        const auto rois = roisOf(out);
        gst_buffer_unref(out);
        for (GstMessage *m : bus.drain()) {
            const GstStructure *s = gst_message_get_structure(m);
            if (s && gst_structure_has_name(s, "target-lost")) {
                lostAt = n;
                EXPECT_STREQ(gst_structure_get_string(s, "reason"), "low-confidence");
            }
            if (s && gst_structure_has_name(s, "target-reacquired"))
                backAt = n;
            gst_message_unref(m);
        }
        if (n < 20) {
            EXPECT_EQ(rois.size(), 1u) << n;
        }
        if (lostAt >= 0 && backAt < 0) {
            EXPECT_TRUE(rois.empty()) << "lost target has no ROI meta, frame " << n;
        }
        if (n >= 45) {
            ASSERT_EQ(rois.size(), 1u) << n;
            EXPECT_EQ(rois[0].id, 1);
            EXPECT_GT(cht::overlap(rois[0].box, gen.truth(0, n)), 0.5) << n;
        }
    }
    EXPECT_GE(lostAt, 20);
    EXPECT_LT(lostAt, 26);
    EXPECT_GE(backAt, 40);
    EXPECT_LT(backAt, 45);
    gst_object_unref(t);
    gst_harness_teardown(h);
}

// A target that walks out of the right edge is lost with reason "left-view", once, and has no
// ROI meta from then on.
TEST(ColorHistTrack, ATargetThatWalksOutIsLostWithReasonLeftView)
{
    cht::synth::SequenceSpec spec = cht::synth::defaultScene(320, 240, 60, 1, 6);
    cht::synth::TargetSpec &g = spec.targets[0];
    g.width = 30;
    g.height = 50;
    g.x0 = 220;
    g.y0 = 90;
    g.vx = 3;
    g.vy = 0;
    g.wobbleX = g.wobbleY = g.growthX = g.growthY = 0;
    g.bounce = false;
    cht::synth::SequenceGenerator gen(spec);
    const std::string launch
        = "colorhisttrack name=t roi=\"" + cht::formatBoxList({gen.truth(0, 0)}) + "\"";
    GstHarness *h = makeHarness(launch.c_str(), PixelFormat::RGB);
    GstElement *t = trackerOf(h);
    BusWatch bus(t);
    int lost = 0, roisWhileGone = 0;
    std::string reason;
    for (int n = 0; n < 60; ++n) {
        GstBuffer *out = gst_harness_push_and_pull(h, frameBuffer(gen, n, PixelFormat::RGB));
        if (gen.truth(0, n).empty())
            roisWhileGone += static_cast<int>(roisOf(out).size());
        gst_buffer_unref(out);
        for (GstMessage *m : bus.drain()) {
            const GstStructure *s = gst_message_get_structure(m);
            if (s && gst_structure_has_name(s, "target-lost")) {
                ++lost;
                reason = gst_structure_get_string(s, "reason");
            }
            gst_message_unref(m);
        }
    }
    EXPECT_EQ(lost, 1);
    EXPECT_EQ(reason, "left-view");
    EXPECT_EQ(roisWhileGone, 0);
    gst_object_unref(t);
    gst_harness_teardown(h);
}

TEST(ColorHistTrack, PropertiesAndSignalsFromAnotherThreadWhileStreaming)
{
    // An application changes settings and targets from its own thread while frames flow.
    auto gen = scene(3, 60);
    const std::string launch = "colorhisttrack name=t threads=2 search-radius=12 roi=\""
        + cht::formatBoxList({gen.truth(0, 0)}) + "\"";
    GstHarness *h = makeHarness(launch.c_str(), PixelFormat::RGB);
    GstElement *t = trackerOf(h);
    std::atomic<bool> stop{false};
    std::thread app([&] {
        int i = 0;
        while (!stop.load()) {
            g_object_set(t, "search-radius", 8 + (i % 3) * 8, "color-bits", 3 + (i % 3), "method",
                i % 3, "adapt-size", (i % 2) == 0, "threads", 1 + i % 2, nullptr);
            guint id = 0;
            const Box b = gen.truth(1 + i % 2, 0);
            g_signal_emit_by_name(t, "add-target", b.x, b.y, b.width, b.height, &id);
            gboolean removed = FALSE;
            g_signal_emit_by_name(t, "remove-target", id > 2 ? id - 1 : 1u, &removed);
            guint count = 0;
            g_object_get(t, "target-count", &count, nullptr);
            if (i % 7 == 0)
                g_object_set(t, "roi", cht::formatBoxList({gen.truth(0, 0)}).c_str(), nullptr);
            ++i;
            g_usleep(500);
        }
    });
    guint lastId = 0;
    for (int n = 0; n < 60; ++n) {
        GstBuffer *out = gst_harness_push_and_pull(h, frameBuffer(gen, n, PixelFormat::RGB));
        ASSERT_NE(out, nullptr);
        for (const Roi &r : roisOf(out)) {
            EXPECT_GE(r.confidence, 0.0);
            EXPECT_LE(r.confidence, 1.0);
            EXPECT_TRUE(cht::contains(Box{0, 0, 320, 240}, r.box));
        }
        // Ids from the tracking meta, which also lists targets that are lost: an added box is
        // the frame-0 place of another target and may well be lost at once, and whether it is
        // depends on how the two threads interleave (valgrind's runs differ from the others).
        for (guint i = 0; i < gst_buffer_get_n_cht_track_metas(out); ++i)
            lastId = std::max(lastId, gst_buffer_get_cht_track_meta_nth(out, i)->id);
        gst_buffer_unref(out);
    }
    stop = true;
    app.join();
    EXPECT_GT(lastId, 3u); // targets came and went while streaming
    gst_object_unref(t);
    gst_harness_teardown(h);
}

namespace
{

// Names of the element messages in `messages` (consumed).
std::vector<std::string> elementMessages(std::vector<GstMessage *> messages)
{
    std::vector<std::string> names;
    for (GstMessage *m : messages) {
        if (GST_MESSAGE_TYPE(m) == GST_MESSAGE_ELEMENT)
            names.push_back(gst_structure_get_name(gst_message_get_structure(m)));
        gst_message_unref(m);
    }
    return names;
}

} // namespace

// Defect: the element applied new settings only when !sameParams, and sameParams left out
// particle.autoMaxSpeed, so auto-max-speed changed while PLAYING did nothing.
TEST(ColorHistTrack, AutoMaxSpeedChangedWhilePlayingTakesEffect)
{
    cht::synth::SequenceSpec spec = cht::synth::defaultScene(320, 240, 30, 1, 6);
    spec.targets[0].vx = 1.0;
    cht::synth::SequenceGenerator gen(spec);
    // A few very noisy particles: once the filter is used, its boxes differ from the search's.
    const std::string launch = "colorhisttrack name=t method=auto auto-max-speed=0 particles=3 "
                               "motion-noise=25 search-radius=16 roi=\""
        + cht::formatBoxList({gen.truth(0, 0)}) + "\"";
    auto run = [&](bool change) {
        GstHarness *h = makeHarness(launch.c_str(), PixelFormat::RGB);
        GstElement *t = trackerOf(h);
        std::vector<Box> boxes;
        for (int n = 0; n < 30; ++n) {
            if (change && n == 10)
                g_object_set(t, "auto-max-speed", 1000.0, nullptr);
            GstBuffer *out = gst_harness_push_and_pull(h, frameBuffer(gen, n, PixelFormat::RGB));
            const auto rois = roisOf(out);
            boxes.push_back(rois.empty() ? Box{} : rois[0].box);
            gst_buffer_unref(out);
        }
        gst_object_unref(t);
        gst_harness_teardown(h);
        return boxes;
    };
    const std::vector<Box> unchanged = run(false), changed = run(true);
    for (int n = 0; n < 10; ++n)
        EXPECT_EQ(changed[n], unchanged[n]) << "frame " << n;
    int differing = 0;
    for (int n = 10; n < 30; ++n)
        differing += changed[n] != unchanged[n];
    EXPECT_GT(differing, 0) << "auto-max-speed=1000 set at frame 10 changed nothing";
}

// Defect: color-bits=8 (invalid on RGB) reset every setting to its default, search-radius=0
// included. Only the bad value is refused; the fingerprint meta shows what is in force.
TEST(ColorHistTrack, OneBadSettingIsRefusedAlone)
{
    auto gen = scene();
    const std::string launch
        = "colorhisttrack name=t search-radius=0 scale=false color-bits=8 roi=\""
        + cht::formatBoxList({gen.truth(0, 0)}) + "\"";
    GstHarness *h = makeHarness(launch.c_str(), PixelFormat::RGB);
    GstElement *t = trackerOf(h);
    BusWatch bus(t);
    for (int n = 0; n < 3; ++n) {
        GstBuffer *out = gst_harness_push_and_pull(h, frameBuffer(gen, n, PixelFormat::RGB));
        GstChtFingerprintMeta *fp = gst_buffer_get_cht_fingerprint_meta_for_id(out, 1);
        ASSERT_NE(fp, nullptr);
        EXPECT_EQ(fp->search_radius, 0); // kept
        EXPECT_EQ(fp->color_bits, 4u); // refused: the default stays
        // With m = 0 (and no scale estimation) the box cannot move.
        EXPECT_EQ(roisOf(out).at(0).box, gen.truth(0, 0));
        gst_buffer_unref(out);
    }
    EXPECT_EQ(bus.warningsContaining("k = 8"), 1);
    gst_object_unref(t);
    gst_harness_teardown(h);
}

// Defect: lost-threshold above reacquire-threshold was accepted, and the target was lost and
// regained every frame.
TEST(ColorHistTrack, ContradictoryThresholdsAreRefused)
{
    auto gen = scene();
    const std::string launch = "colorhisttrack name=t search-radius=16 lost-threshold=1 roi=\""
        + cht::formatBoxList({gen.truth(0, 0)}) + "\"";
    GstHarness *h = makeHarness(launch.c_str(), PixelFormat::RGB);
    GstElement *t = trackerOf(h);
    BusWatch bus(t);
    int lost = 0, warnings = 0;
    for (int n = 0; n < 12; ++n) {
        GstBuffer *out = gst_harness_push_and_pull(h, frameBuffer(gen, n, PixelFormat::RGB));
        EXPECT_EQ(roisOf(out).size(), 1u) << n;
        gst_buffer_unref(out);
        for (GstMessage *m : bus.drain()) {
            if (GST_MESSAGE_TYPE(m) == GST_MESSAGE_ELEMENT
                && gst_structure_has_name(gst_message_get_structure(m), "target-lost"))
                ++lost;
            if (GST_MESSAGE_TYPE(m) == GST_MESSAGE_WARNING) {
                GError *err = nullptr;
                gst_message_parse_warning(m, &err, nullptr);
                if (std::string(err->message)
                        .find("lost threshold 1 is above the reacquire "
                              "threshold 0.5")
                    != std::string::npos)
                    ++warnings;
                g_error_free(err);
            }
            gst_message_unref(m);
        }
    }
    EXPECT_EQ(lost, 0);
    EXPECT_EQ(warnings, 1);
    gst_object_unref(t);
    gst_harness_teardown(h);
}

// Defect: every queued roi was replayed on the next frame, each box learning a model, under
// the lock the application waited on. Only the latest roi counts, with ids from 1.
TEST(ColorHistTrack, RoiSetManyTimesBeforeAFrameStartsOnlyTheLast)
{
    auto gen = scene();
    GstHarness *h = makeHarness("colorhisttrack name=t search-radius=4", PixelFormat::RGB);
    GstElement *t = trackerOf(h);
    std::vector<Box> boxes;
    for (int i = 0; i < 100; ++i)
        boxes.push_back(Box{(i % 10) * 30, (i / 10) * 22, 20, 20});
    const std::string roi = cht::formatBoxList(boxes);
    for (int set = 0; set < 50; ++set)
        g_object_set(t, "roi", roi.c_str(), nullptr);
    GstBuffer *out = gst_harness_push_and_pull(h, frameBuffer(gen, 0, PixelFormat::RGB));
    const auto rois = roisOf(out);
    gst_buffer_unref(out);
    ASSERT_EQ(rois.size(), 100u);
    std::vector<int> ids;
    for (const Roi &r : rois)
        ids.push_back(r.id);
    std::sort(ids.begin(), ids.end());
    EXPECT_EQ(ids.front(), 1);
    EXPECT_EQ(ids.back(), 100);
    guint count = 0;
    g_object_get(t, "target-count", &count, nullptr);
    EXPECT_EQ(count, 100u);
    gst_object_unref(t);
    gst_harness_teardown(h);
}

// updates=on-change posts what facedetect's does: when targets appear, are lost, regained or
// dropped, not while they move (before, every move posted).
TEST(ColorHistTrack, UpdatesOnChangeIgnoresMotion)
{
    cht::synth::SequenceSpec spec = cht::synth::defaultScene(320, 240, 12, 1, 6);
    spec.targets[0].vx = 2.0;
    cht::synth::SequenceGenerator gen(spec);
    const std::string launch = "colorhisttrack name=t updates=on-change search-radius=16 roi=\""
        + cht::formatBoxList({gen.truth(0, 0)}) + "\"";
    GstHarness *h = makeHarness(launch.c_str(), PixelFormat::RGB);
    GstElement *t = trackerOf(h);
    BusWatch bus(t);
    std::vector<std::string> names;
    for (int n = 0; n < 12; ++n) {
        gst_buffer_unref(gst_harness_push_and_pull(h, frameBuffer(gen, n, PixelFormat::RGB)));
        for (const std::string &name : elementMessages(bus.drain()))
            names.push_back(name + "@" + std::to_string(n));
    }
    EXPECT_EQ(names, std::vector<std::string>{"colorhisttrack@0"});
    gst_object_unref(t);
    gst_harness_teardown(h);
}

// The lifecycle in one place (MultiTracker): lost, then dropped after max-lost-frames with
// the reason in the message.
TEST(ColorHistTrack, TargetLostTooLongIsDroppedWithAReason)
{
    cht::synth::SequenceSpec spec = cht::synth::defaultScene(320, 240, 40, 1, 5);
    spec.targets[0].occludedFrom = 10;
    spec.targets[0].occludedTo = 40;
    cht::synth::SequenceGenerator gen(spec);
    const std::string launch
        = "colorhisttrack name=t search-radius=12 max-lost-frames=4 updates=on-change roi=\""
        + cht::formatBoxList({gen.truth(0, 0)}) + "\"";
    GstHarness *h = makeHarness(launch.c_str(), PixelFormat::RGB);
    GstElement *t = trackerOf(h);
    BusWatch bus(t);
    std::string reason;
    int lostAt = -1, droppedAt = -1;
    for (int n = 0; n < 30; ++n) {
        GstBuffer *out = gst_harness_push_and_pull(h, frameBuffer(gen, n, PixelFormat::RGB));
        for (GstMessage *m : bus.drain()) {
            const GstStructure *s = gst_message_get_structure(m);
            if (s && gst_structure_has_name(s, "target-lost"))
                lostAt = n;
            if (s && gst_structure_has_name(s, "target-dropped")) {
                droppedAt = n;
                reason = gst_structure_get_string(s, "reason");
            }
            gst_message_unref(m);
        }
        if (droppedAt >= 0)
            EXPECT_EQ(gst_buffer_get_n_cht_track_metas(out), 0u) << n;
        else if (lostAt >= 0) {
            const GstChtTrackMeta *m = gst_buffer_get_cht_track_meta(out, 1);
            ASSERT_NE(m, nullptr) << "a lost target keeps its tracking meta, frame " << n;
            EXPECT_EQ(m->state, GST_CHT_TRACK_STATE_LOST);
        }
        gst_buffer_unref(out);
    }
    EXPECT_GE(lostAt, 10);
    EXPECT_EQ(droppedAt, lostAt + 4);
    EXPECT_EQ(reason, "lost-too-long");
    guint count = 99;
    g_object_get(t, "target-count", &count, nullptr);
    EXPECT_EQ(count, 0u);
    gst_object_unref(t);
    gst_harness_teardown(h);
}

// Memory whose map blocks until the test releases it: the streaming thread then sits inside
// colorhisttrack's transform (mapping the frame to track it) for as long as the test wants.
namespace
{

struct GateState {
    std::mutex mutex;
    std::condition_variable cond;
    bool entered = false;
    bool open = false;
};
GateState gate;

struct GateMemory {
    GstMemory mem;
    guint8 *data;
};

struct GateAllocator {
    GstAllocator parent;
};
struct GateAllocatorClass {
    GstAllocatorClass parent_class;
};

GType gate_allocator_get_type();
G_DEFINE_TYPE(GateAllocator, gate_allocator, GST_TYPE_ALLOCATOR)

gpointer gateMap(GstMemory *mem, gsize, GstMapFlags)
{
    std::unique_lock<std::mutex> lock(gate.mutex);
    gate.entered = true;
    gate.cond.notify_all();
    gate.cond.wait(lock, [] { return gate.open; });
    return reinterpret_cast<GateMemory *>(mem)->data;
}

void gateUnmap(GstMemory *) { }

void gateFree(GstAllocator *, GstMemory *mem)
{
    auto *m = reinterpret_cast<GateMemory *>(mem);
    g_free(m->data);
    g_slice_free(GateMemory, m);
}

void gate_allocator_class_init(GateAllocatorClass *klass)
{
    GST_ALLOCATOR_CLASS(klass)->free = gateFree;
}

void gate_allocator_init(GateAllocator *self)
{
    GstAllocator *a = GST_ALLOCATOR(self);
    a->mem_type = "GateMemory";
    a->mem_map = gateMap;
    a->mem_unmap = gateUnmap;
    GST_OBJECT_FLAG_SET(self, GST_ALLOCATOR_FLAG_CUSTOM_ALLOC);
}

// A copy of `frame` in gated memory.
GstBuffer *gatedCopy(GstBuffer *frame)
{
    static GstAllocator *allocator
        = GST_ALLOCATOR(g_object_new(gate_allocator_get_type(), nullptr));
    const gsize size = gst_buffer_get_size(frame);
    auto *m = g_slice_new0(GateMemory);
    m->data = static_cast<guint8 *>(g_malloc(size));
    gst_buffer_extract(frame, 0, m->data, size);
    gst_memory_init(
        GST_MEMORY_CAST(m), static_cast<GstMemoryFlags>(0), allocator, nullptr, size, 0, 0, size);
    GstBuffer *buf = gst_buffer_new();
    gst_buffer_append_memory(buf, GST_MEMORY_CAST(m));
    gst_buffer_copy_into(buf, frame, GST_BUFFER_COPY_METADATA, 0, 0);
    gst_buffer_unref(frame);
    return buf;
}

} // namespace

// Defect: add-target, navigation events and target-count waited for a whole frame's tracking,
// because the command queue shared the tracker's mutex. With the streaming thread held inside
// the transform, every command returns at once (before the fix this test hung until its
// deadline).
TEST(ColorHistTrack, CommandsNeverWaitForTracking)
{
    auto gen = scene();
    const std::string launch = "colorhisttrack name=t search-radius=8 roi=\""
        + cht::formatBoxList({gen.truth(0, 0)}) + "\"";
    GstHarness *h = makeHarness(launch.c_str(), PixelFormat::RGB);
    GstElement *t = trackerOf(h);
    gst_buffer_unref(gst_harness_push_and_pull(h, frameBuffer(gen, 0, PixelFormat::RGB)));
    {
        std::lock_guard<std::mutex> lock(gate.mutex);
        gate.entered = gate.open = false;
    }
    std::thread streaming(
        [&] { gst_harness_push(h, gatedCopy(frameBuffer(gen, 1, PixelFormat::RGB))); });
    {
        std::unique_lock<std::mutex> lock(gate.mutex);
        gate.cond.wait(lock, [] { return gate.entered; });
    }
    // The streaming thread is now inside colorhisttrack's transform.
    guint count = 0;
    g_object_get(t, "target-count", &count, nullptr);
    EXPECT_EQ(count, 1u);
    guint id = 0;
    g_signal_emit_by_name(t, "add-target", 10, 10, 30, 30, &id);
    EXPECT_EQ(id, 2u);
    g_object_set(t, "search-radius", 12, nullptr);
    EXPECT_TRUE(gst_harness_push_upstream_event(
        h, gst_navigation_event_new_mouse_button_press(3, 500, 500, GST_NAVIGATION_MODIFIER_NONE)));
    {
        std::lock_guard<std::mutex> lock(gate.mutex);
        gate.open = true;
    }
    gate.cond.notify_all();
    streaming.join();
    gst_buffer_unref(gst_harness_pull(h));
    GstBuffer *out = gst_harness_push_and_pull(h, frameBuffer(gen, 2, PixelFormat::RGB));
    EXPECT_EQ(roisOf(out).size(), 2u); // the command queued meanwhile took effect
    gst_buffer_unref(out);
    gst_object_unref(t);
    gst_harness_teardown(h);
}

int main(int argc, char **argv)
{
    testing::InitGoogleTest(&argc, argv);
    testing::AddGlobalTestEnvironment(new GstEnvironment);
    testing::UnitTest::GetInstance()->listeners().Append(new Deadline(120));
    return RUN_ALL_TESTS();
}
