// SPDX-License-Identifier: LGPL-2.1-or-later
// Tests of the colorhisttrack-command upstream event: builder and parser (every refusal names
// what is wrong), and colorhisttrack starting, removing and clearing targets from it.
#include <cmath>
#include <limits>

#include "chtcommand.h"
#include "gsttest.h"

using namespace gsttest;
using cht::Box;
using cht::PixelFormat;

namespace
{

// Parses `event` (taking it) and returns the error, or "" on success.
std::string parseError(GstEvent *event, GstChtCommand *out = nullptr)
{
    GstChtCommand c;
    gchar *error = nullptr;
    const gboolean ok = gst_cht_command_event_parse(event, &c, &error);
    std::string text = error ? error : "";
    g_free(error);
    gst_event_unref(event);
    if (ok && out)
        *out = c;
    EXPECT_EQ(ok, text.empty());
    return ok ? "" : (text.empty() ? "(no message)" : text);
}

GstEvent *customEvent(GstStructure *s)
{
    return gst_event_new_custom(GST_EVENT_CUSTOM_UPSTREAM, s);
}

} // namespace

TEST(ChtCommand, BuildsAndParsesEachAction)
{
    GstEvent *add = gst_cht_command_event_new_add(0.25, 0.5, 0.125, 0.25, TRUE, "car");
    EXPECT_EQ(GST_EVENT_TYPE(add), GST_EVENT_CUSTOM_UPSTREAM);
    EXPECT_TRUE(gst_cht_command_event_is(add));
    GstChtCommand c;
    ASSERT_TRUE(gst_cht_command_event_parse(add, &c, nullptr));
    EXPECT_EQ(c.action, GST_CHT_COMMAND_ADD);
    EXPECT_DOUBLE_EQ(c.x, 0.25);
    EXPECT_DOUBLE_EQ(c.y, 0.5);
    EXPECT_DOUBLE_EQ(c.width, 0.125);
    EXPECT_DOUBLE_EQ(c.height, 0.25);
    EXPECT_TRUE(c.normalized);
    EXPECT_STREQ(c.label, "car");
    gst_event_unref(add);

    ASSERT_EQ(parseError(gst_cht_command_event_new_add(10, 20, 30, 40, FALSE, nullptr), &c), "");
    EXPECT_FALSE(c.normalized);
    EXPECT_EQ(c.label, nullptr);
    EXPECT_DOUBLE_EQ(c.width, 30);

    ASSERT_EQ(parseError(gst_cht_command_event_new_remove(7), &c), "");
    EXPECT_EQ(c.action, GST_CHT_COMMAND_REMOVE);
    EXPECT_EQ(c.id, 7u);
    ASSERT_EQ(parseError(gst_cht_command_event_new_clear(), &c), "");
    EXPECT_EQ(c.action, GST_CHT_COMMAND_CLEAR);
}

TEST(ChtCommand, RefusesBadEventsWithAClearMessage)
{
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    EXPECT_NE(parseError(gst_cht_command_event_new_add(nan, 0, 1, 1, FALSE, nullptr))
                  .find("\"x\" is not a finite number"),
        std::string::npos);
    EXPECT_NE(parseError(gst_cht_command_event_new_add(0, 0, inf, 1, FALSE, nullptr))
                  .find("\"width\" is not a finite"),
        std::string::npos);
    EXPECT_NE(
        parseError(gst_cht_command_event_new_add(0, 0, 0, 1, FALSE, nullptr)).find("not positive"),
        std::string::npos);
    EXPECT_NE(
        parseError(gst_cht_command_event_new_add(0, 0, 5, -1, FALSE, nullptr)).find("not positive"),
        std::string::npos);
    EXPECT_NE(parseError(gst_cht_command_event_new_add(0.9, 0.1, 0.2, 0.1, TRUE, nullptr))
                  .find("not inside 0..1"),
        std::string::npos);
    EXPECT_NE(parseError(gst_cht_command_event_new_add(-0.1, 0.1, 0.2, 0.1, TRUE, nullptr))
                  .find("not inside 0..1"),
        std::string::npos);
    // Pixels may be anywhere (the element checks them against the frame).
    EXPECT_EQ(parseError(gst_cht_command_event_new_add(900, 0.1, 2, 1, FALSE, nullptr)), "");
    EXPECT_NE(parseError(gst_cht_command_event_new_remove(0)).find("id 0"), std::string::npos);

    EXPECT_NE(parseError(customEvent(gst_structure_new_empty(GST_CHT_COMMAND_EVENT_NAME)))
                  .find("\"action\""),
        std::string::npos);
    EXPECT_NE(parseError(customEvent(gst_structure_new(
                             GST_CHT_COMMAND_EVENT_NAME, "action", G_TYPE_STRING, "jump", nullptr)))
                  .find("unknown action \"jump\""),
        std::string::npos);
    EXPECT_NE(parseError(customEvent(gst_structure_new(GST_CHT_COMMAND_EVENT_NAME, "action",
                             G_TYPE_STRING, "add", "x", G_TYPE_DOUBLE, 1.0, "y", G_TYPE_DOUBLE, 1.0,
                             "width", G_TYPE_INT, 3, "height", G_TYPE_DOUBLE, 1.0, "normalized",
                             G_TYPE_BOOLEAN, FALSE, nullptr)))
                  .find("\"width\" must be a double"),
        std::string::npos);
    EXPECT_NE(parseError(customEvent(gst_structure_new(GST_CHT_COMMAND_EVENT_NAME, "action",
                             G_TYPE_STRING, "add", "x", G_TYPE_DOUBLE, 1.0, "y", G_TYPE_DOUBLE, 1.0,
                             "height", G_TYPE_DOUBLE, 1.0, nullptr)))
                  .find("\"width\" is missing"),
        std::string::npos);
    EXPECT_NE(parseError(customEvent(gst_structure_new(GST_CHT_COMMAND_EVENT_NAME, "action",
                             G_TYPE_STRING, "add", "x", G_TYPE_DOUBLE, 1.0, "y", G_TYPE_DOUBLE, 1.0,
                             "width", G_TYPE_DOUBLE, 1.0, "height", G_TYPE_DOUBLE, 1.0, nullptr)))
                  .find("\"normalized\""),
        std::string::npos);
    EXPECT_NE(parseError(customEvent(gst_structure_new(GST_CHT_COMMAND_EVENT_NAME, "action",
                             G_TYPE_STRING, "remove", "id", G_TYPE_STRING, "3", nullptr)))
                  .find("\"id\""),
        std::string::npos);

    // Another custom event or another name is not ours.
    GstEvent *other = customEvent(gst_structure_new_empty("something-else"));
    EXPECT_FALSE(gst_cht_command_event_is(other));
    EXPECT_NE(parseError(other).find("not a custom upstream event"), std::string::npos);
    GstEvent *downstream = gst_event_new_custom(GST_EVENT_CUSTOM_DOWNSTREAM,
        gst_structure_new(GST_CHT_COMMAND_EVENT_NAME, "action", G_TYPE_STRING, "clear", nullptr));
    EXPECT_FALSE(gst_cht_command_event_is(downstream));
    gst_event_unref(downstream);
}

TEST(ChtCommand, ColorHistTrackObeysTheEvent)
{
    cht::synth::SequenceGenerator gen(cht::synth::defaultScene(320, 240, 20, 2, 11));
    GstHarness *h = gst_harness_new("colorhisttrack");
    gst_harness_set_src_caps_str(h, capsString(PixelFormat::RGB, 320, 240).c_str());
    BusWatch bus(h->element);
    GstBuffer *out = gst_harness_push_and_pull(h, frameBuffer(gen, 0, PixelFormat::RGB));
    EXPECT_TRUE(roisOf(out).empty());
    gst_buffer_unref(out);

    const Box a = gen.truth(0, 1), b = gen.truth(1, 1);
    EXPECT_TRUE(gst_harness_push_upstream_event(
        h, gst_cht_command_event_new_add(a.x, a.y, a.width, a.height, FALSE, "first")));
    EXPECT_TRUE(gst_harness_push_upstream_event(h,
        gst_cht_command_event_new_add(
            b.x / 320.0, b.y / 240.0, b.width / 320.0, b.height / 240.0, TRUE, nullptr)));
    // Refused: outside the frame, an unknown id, a malformed event.
    EXPECT_FALSE(gst_harness_push_upstream_event(
        h, gst_cht_command_event_new_add(900, 900, 5, 5, FALSE, nullptr)));
    EXPECT_FALSE(gst_harness_push_upstream_event(h, gst_cht_command_event_new_remove(42)));
    EXPECT_FALSE(gst_harness_push_upstream_event(h,
        customEvent(gst_structure_new(
            GST_CHT_COMMAND_EVENT_NAME, "action", G_TYPE_STRING, "jump", nullptr))));
    // Consumed: none of the commands travels further upstream.
    int commandsUpstream = 0;
    while (GstEvent *e = gst_harness_try_pull_upstream_event(h)) {
        commandsUpstream += gst_cht_command_event_is(e);
        gst_event_unref(e);
    }
    EXPECT_EQ(commandsUpstream, 0);
    EXPECT_EQ(bus.warningsContaining("outside"), 1);

    out = gst_harness_push_and_pull(h, frameBuffer(gen, 1, PixelFormat::RGB));
    auto rois = roisOf(out);
    gst_buffer_unref(out);
    ASSERT_EQ(rois.size(), 2u);
    EXPECT_EQ(findRoi(rois, 1)->box, a);
    ASSERT_NE(findRoi(rois, 2), nullptr);
    EXPECT_LE(std::abs(findRoi(rois, 2)->box.x - b.x), 1);
    EXPECT_LE(std::abs(findRoi(rois, 2)->box.width - b.width), 1);

    EXPECT_TRUE(gst_harness_push_upstream_event(h, gst_cht_command_event_new_remove(1)));
    out = gst_harness_push_and_pull(h, frameBuffer(gen, 2, PixelFormat::RGB));
    rois = roisOf(out);
    gst_buffer_unref(out);
    ASSERT_EQ(rois.size(), 1u);
    EXPECT_EQ(rois[0].id, 2);

    EXPECT_TRUE(gst_harness_push_upstream_event(h, gst_cht_command_event_new_clear()));
    out = gst_harness_push_and_pull(h, frameBuffer(gen, 3, PixelFormat::RGB));
    EXPECT_TRUE(roisOf(out).empty());
    gst_buffer_unref(out);
    gst_harness_teardown(h);
}

// A ground station may send its rectangle before the first frame: the normalised box waits in
// the inbox and is converted with the first frame's size.
// Issue 20: a sender knows its own target by the request id colorhisttrack echoes back, not by
// guessing boxes (mavlinkcamera adopted an application's target that way).
TEST(ChtCommand, ColorHistTrackEchoesTheRequestIdOfAnAdd)
{
    GstChtCommand c{};
    ASSERT_EQ(
        parseError(gst_cht_command_event_new_add_request(0.1, 0.1, 0.2, 0.2, TRUE, "m", 77), &c),
        "");
    EXPECT_EQ(c.request_id, 77u);
    ASSERT_EQ(parseError(gst_cht_command_event_new_add(0.1, 0.1, 0.2, 0.2, TRUE, nullptr), &c), "");
    EXPECT_EQ(c.request_id, 0u);

    // tracker-width=64: a one-pixel box is empty where the tracker works, so it is refused.
    GstHarness *h = gst_harness_new_parse("colorhisttrack tracker-width=64");
    gst_harness_set_src_caps_str(h, capsString(PixelFormat::RGB, 320, 240).c_str());
    cht::synth::SequenceGenerator gen(cht::synth::defaultScene(320, 240, 5, 1, 3));
    gst_buffer_unref(gst_harness_push_and_pull(h, frameBuffer(gen, 0, PixelFormat::RGB)));
    while (GstEvent *e = gst_harness_try_pull_event(h))
        gst_event_unref(e);
    EXPECT_TRUE(gst_harness_push_upstream_event(
        h, gst_cht_command_event_new_add_request(0.25, 0.25, 0.25, 0.25, TRUE, "m", 5)));
    EXPECT_TRUE(gst_harness_push_upstream_event(
        h, gst_cht_command_event_new_add_request(0.5, 0.5, 1.0 / 320, 1.0 / 240, TRUE, "m", 6)));
    EXPECT_TRUE(gst_harness_push_upstream_event(
        h, gst_cht_command_event_new_add(0.1, 0.1, 0.2, 0.2, TRUE, nullptr))); // no request id
    gst_buffer_unref(gst_harness_push_and_pull(h, frameBuffer(gen, 1, PixelFormat::RGB)));
    std::vector<GstChtCommandResult> results;
    while (GstEvent *e = gst_harness_try_pull_event(h)) {
        GstChtCommandResult r;
        if (gst_cht_command_result_event_parse(e, &r)) {
            EXPECT_EQ(GST_EVENT_TYPE(e), GST_EVENT_CUSTOM_DOWNSTREAM);
            results.push_back(r);
        }
        gst_event_unref(e);
    }
    ASSERT_EQ(results.size(), 2u) << "one result per add with a request id";
    EXPECT_EQ(results[0].request_id, 5u);
    EXPECT_EQ(results[0].outcome, GST_CHT_COMMAND_STARTED);
    EXPECT_EQ(results[0].id, 1u);
    EXPECT_EQ(results[1].request_id, 6u);
    EXPECT_EQ(results[1].outcome, GST_CHT_COMMAND_REFUSED);
    EXPECT_EQ(results[1].id, 0u);
    gst_harness_teardown(h);

    GstEvent *bad = gst_cht_command_result_event_new(0, GST_CHT_COMMAND_STARTED, 3, nullptr);
    GstChtCommandResult r;
    EXPECT_FALSE(gst_cht_command_result_event_parse(bad, &r)) << "request id 0";
    gst_event_unref(bad);
    bad = gst_cht_command_result_event_new(4, GST_CHT_COMMAND_STARTED, 0, nullptr);
    EXPECT_FALSE(gst_cht_command_result_event_parse(bad, &r)) << "started without an id";
    gst_event_unref(bad);
}

TEST(ChtCommand, NormalisedAddBeforeCapsStartsOnTheFirstFrame)
{
    cht::synth::SequenceGenerator gen(cht::synth::defaultScene(320, 240, 4, 1, 11));
    GstHarness *h = gst_harness_new("colorhisttrack");
    const Box a = gen.truth(0, 0);
    EXPECT_TRUE(gst_harness_push_upstream_event(h,
        gst_cht_command_event_new_add(
            a.x / 320.0, a.y / 240.0, a.width / 320.0, a.height / 240.0, TRUE, nullptr)));
    gst_harness_set_src_caps_str(h, capsString(PixelFormat::RGB, 320, 240).c_str());
    GstBuffer *out = gst_harness_push_and_pull(h, frameBuffer(gen, 0, PixelFormat::RGB));
    const auto rois = roisOf(out);
    gst_buffer_unref(out);
    ASSERT_EQ(rois.size(), 1u);
    EXPECT_LE(std::abs(rois[0].box.x - a.x), 1);
    EXPECT_LE(std::abs(rois[0].box.width - a.width), 1);
    gst_harness_teardown(h);
}

// The label of an add names its sender where colorhisttrack speaks of the command: an add
// mavlinkcamera sends (label "mavlink") is logged and warned about as mavlink's, an unlabelled
// one as an event's. Here max-targets refuses both when they arrive.
TEST(ChtCommand, TheLabelNamesTheSenderInTheWarning)
{
    cht::synth::SequenceGenerator gen(cht::synth::defaultScene(320, 240, 4, 2, 11));
    GstHarness *h = gst_harness_new("colorhisttrack");
    g_object_set(h->element, "max-targets", 1u, nullptr);
    BusWatch bus(h->element);
    gst_harness_set_src_caps_str(h, capsString(PixelFormat::RGB, 320, 240).c_str());
    const Box a = gen.truth(0, 0), b = gen.truth(1, 0);
    EXPECT_TRUE(gst_harness_push_upstream_event(
        h, gst_cht_command_event_new_add(a.x, a.y, a.width, a.height, FALSE, "first")));
    gst_buffer_unref(gst_harness_push_and_pull(h, frameBuffer(gen, 0, PixelFormat::RGB)));
    EXPECT_EQ(bus.warningsContaining("refused"), 0);
    gst_harness_push_upstream_event(
        h, gst_cht_command_event_new_add(b.x, b.y, b.width, b.height, FALSE, "mavlink"));
    EXPECT_EQ(
        bus.warningsContaining("colorhisttrack-command from mavlink refused: max-targets"), 1);
    gst_harness_push_upstream_event(
        h, gst_cht_command_event_new_add(b.x, b.y, b.width, b.height, FALSE, nullptr));
    EXPECT_EQ(bus.warningsContaining("colorhisttrack-command from event refused: max-targets"), 1);
    gst_harness_teardown(h);
}

int main(int argc, char **argv)
{
    testing::InitGoogleTest(&argc, argv);
    testing::AddGlobalTestEnvironment(new GstEnvironment);
    return RUN_ALL_TESTS();
}
