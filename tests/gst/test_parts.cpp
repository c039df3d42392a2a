// SPDX-License-Identifier: LGPL-2.1-or-later
// colorhisttrack's parts on their own, without a harness: the command inbox, the drag logic,
// the reporter and the shared ROI-meta walker; and every element's property table, read
// through the elements themselves (the test links no copy of a table: one registration of
// each enum type per process, the plugin's).
#include <gst/base/gstbasetransform.h>
#include <gst/gst.h>
#include <gst/video/gstvideometa.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "chtdrag.h"
#include "chtinbox.h"
#include "chtreporter.h"
#include "chtroiwalk.h"
#include "gstchttrackmeta.h"
#include "gsttest.h"

using cht::Box;
using chtgst::BoxRequest;
using chtgst::Command;
using chtgst::CommandInbox;
using chtgst::Drag;
using chtgst::Settings;

namespace
{

// Every element of the project: the property tests run over each (weightoverlay only where it
// is built: with OpenCV, -Dopencv).
const char *const kElements[] = {"colorhisttrack", "tileservo", "chtmetapublish", "mavlinkcamera",
#if CHT_HAVE_WEIGHTOVERLAY
    "weightoverlay"
#endif
};

// The element's own properties (not its base classes'), readable and writable, that are
// settings: roi is a command (it starts targets, it does not read back what it was given).
std::vector<GParamSpec *> settingProperties(GstElement *e)
{
    guint n = 0;
    GParamSpec **all = g_object_class_list_properties(G_OBJECT_GET_CLASS(e), &n);
    std::vector<GParamSpec *> out;
    for (guint i = 0; i < n; ++i) {
        GParamSpec *p = all[i];
        if (p->owner_type == G_OBJECT_TYPE(e) && (p->flags & G_PARAM_READWRITE) == G_PARAM_READWRITE
            && std::string(p->name) != "roi")
            out.push_back(p);
    }
    g_free(all);
    return out;
}

// A value other than the default (within its range, and one the element takes: a standard
// baud rate, a valid system list or network).
void otherValue(GParamSpec *spec, GValue *v)
{
    g_value_init(v, G_PARAM_SPEC_VALUE_TYPE(spec));
    g_param_value_set_default(spec, v);
    const std::string name = spec->name;
    const GType t = G_PARAM_SPEC_VALUE_TYPE(spec);
    if (name == "baud-rate") {
        g_value_set_uint(v, g_value_get_uint(v) == 9600 ? 19200 : 9600);
    } else if (name == "allowed-systems") {
        g_value_set_string(v, "240-255,190");
    } else if (name == "allowed-address") {
        g_value_set_string(v, "10.0.0.0/8");
    } else if (t == G_TYPE_INT) {
        auto *p = G_PARAM_SPEC_INT(spec);
        g_value_set_int(v, p->default_value < p->maximum ? p->default_value + 1 : p->minimum);
    } else if (t == G_TYPE_UINT) {
        auto *p = G_PARAM_SPEC_UINT(spec);
        g_value_set_uint(v, p->default_value < p->maximum ? p->default_value + 1 : p->minimum);
    } else if (t == G_TYPE_DOUBLE) {
        auto *p = G_PARAM_SPEC_DOUBLE(spec);
        g_value_set_double(v, (p->default_value + p->maximum) / 2.0);
    } else if (t == G_TYPE_BOOLEAN) {
        g_value_set_boolean(v, !g_value_get_boolean(v));
    } else if (t == G_TYPE_STRING) {
        g_value_set_string(v, "something-else");
    } else if (G_TYPE_IS_ENUM(t)) {
        GEnumClass *klass = G_PARAM_SPEC_ENUM(spec)->enum_class;
        const gint last = klass->values[klass->n_values - 1].value;
        g_value_set_enum(v, last != g_value_get_enum(v) ? last : klass->values[0].value);
    } else {
        ADD_FAILURE() << "no other value for " << name;
    }
}

std::string show(const GValue *v)
{
    gchar *text = g_strdup_value_contents(v);
    std::string out = text;
    g_free(text);
    return out;
}

} // namespace

// A new element reads what gst-inspect-1.0 says its defaults are, for every element's every
// property (read-only counters included): the settings an element starts with and the
// defaults its table advertises cannot drift apart.
TEST(PropertyTable, NewElementsReadTheirAdvertisedDefaults)
{
    for (const char *name : kElements) {
        GstElement *e = gst_element_factory_make(name, nullptr);
        ASSERT_NE(e, nullptr) << name;
        guint n = 0;
        GParamSpec **all = g_object_class_list_properties(G_OBJECT_GET_CLASS(e), &n);
        guint checked = 0;
        for (guint i = 0; i < n; ++i) {
            GParamSpec *p = all[i];
            if (p->owner_type != G_OBJECT_TYPE(e) || !(p->flags & G_PARAM_READABLE))
                continue;
            GValue got = G_VALUE_INIT, def = G_VALUE_INIT;
            g_value_init(&got, G_PARAM_SPEC_VALUE_TYPE(p));
            g_value_init(&def, G_PARAM_SPEC_VALUE_TYPE(p));
            g_object_get_property(G_OBJECT(e), p->name, &got);
            g_param_value_set_default(p, &def);
            EXPECT_EQ(g_param_values_cmp(p, &got, &def), 0)
                << name << " " << p->name << ": reads " << show(&got) << ", advertises "
                << show(&def);
            g_value_unset(&got);
            g_value_unset(&def);
            ++checked;
        }
        g_free(all);
        EXPECT_GT(checked, 5u) << name;
        gst_object_unref(e);
    }
}

// Set then get gives the value back, and changes no other property: each row writes its own
// field and only that (a row pointing at the wrong field fails here), on every element.
TEST(PropertyTable, SetAndGetRoundTripOneFieldEach)
{
    for (const char *name : kElements) {
        GstElement *reference = gst_element_factory_make(name, nullptr);
        ASSERT_NE(reference, nullptr) << name;
        const std::vector<GParamSpec *> props = settingProperties(reference);
        EXPECT_GT(props.size(), 5u) << name;
        for (GParamSpec *spec : props) {
            GstElement *e = gst_element_factory_make(name, nullptr);
            GValue set = G_VALUE_INIT, got = G_VALUE_INIT;
            otherValue(spec, &set);
            g_object_set_property(G_OBJECT(e), spec->name, &set);
            g_value_init(&got, G_PARAM_SPEC_VALUE_TYPE(spec));
            g_object_get_property(G_OBJECT(e), spec->name, &got);
            EXPECT_EQ(g_param_values_cmp(spec, &set, &got), 0)
                << name << " " << spec->name << ": set " << show(&set) << ", read " << show(&got);
            for (GParamSpec *other : props) {
                if (other == spec)
                    continue;
                GValue a = G_VALUE_INIT, b = G_VALUE_INIT;
                g_value_init(&a, G_PARAM_SPEC_VALUE_TYPE(other));
                g_value_init(&b, G_PARAM_SPEC_VALUE_TYPE(other));
                g_object_get_property(G_OBJECT(e), other->name, &a);
                g_object_get_property(G_OBJECT(reference), other->name, &b);
                EXPECT_EQ(g_param_values_cmp(other, &a, &b), 0)
                    << name << ": setting " << spec->name << " changed " << other->name;
                g_value_unset(&a);
                g_value_unset(&b);
            }
            g_value_unset(&set);
            g_value_unset(&got);
            gst_object_unref(e);
        }
        gst_object_unref(reference);
    }
}

// Defect: five properties had set/get cases and defaults but were never installed, so
// `colorhisttrack learn-threshold=0.1` failed with `no property "learn-threshold"`.
TEST(PropertyTable, EveryRowIsInstalledOnTheElement)
{
    GstElement *e = gst_element_factory_make("colorhisttrack", nullptr);
    ASSERT_NE(e, nullptr);
    GObjectClass *klass = G_OBJECT_GET_CLASS(e);
    for (const char *name : {"adapt-threshold", "adapt-max-step", "adapt-min-size",
             "learn-threshold", "particle-sharpness", "roi", "target-count"})
        EXPECT_NE(g_object_class_find_property(klass, name), nullptr) << name;
    g_object_set(
        e, "learn-threshold", 0.1, "particle-sharpness", 3.0, "adapt-min-size", 12, nullptr);
    gdouble learn = 0, sharpness = 0;
    gint minSize = 0;
    g_object_get(e, "learn-threshold", &learn, "particle-sharpness", &sharpness, "adapt-min-size",
        &minSize, nullptr);
    EXPECT_DOUBLE_EQ(learn, 0.1);
    EXPECT_DOUBLE_EQ(sharpness, 3.0);
    EXPECT_EQ(minSize, 12);
    gst_object_unref(e);
    // And from a launch line, as the docs use them.
    GError *error = nullptr;
    GstElement *bin = gst_parse_launch(
        "colorhisttrack learn-threshold=0.1 adapt-threshold=2 adapt-max-step=3", &error);
    EXPECT_EQ(error, nullptr) << (error ? error->message : "");
    if (error)
        g_error_free(error);
    if (bin)
        gst_object_unref(bin);
}

// What gst-inspect-1.0 shows must be readable without the paper (issue 22, item 4): qos says
// that it follows a live source (the README's "QoS on by default"), the description names
// add-target's arguments and return, paper notation has plain words beside it, and w-max and
// adapt-threshold say what a weight of 1 means.
TEST(PropertyTable, InspectTextsSayWhatTheyMean)
{
    GstElement *e = gst_element_factory_make("colorhisttrack", nullptr);
    ASSERT_NE(e, nullptr);
    GObjectClass *klass = G_OBJECT_GET_CLASS(e);
    auto blurb = [&](const char *name) {
        GParamSpec *p = g_object_class_find_property(klass, name);
        return std::string(p ? g_param_spec_get_blurb(p) : "");
    };
    GParamSpec *qos = g_object_class_find_property(klass, "qos");
    ASSERT_NE(qos, nullptr);
    EXPECT_EQ(qos->owner_type, G_OBJECT_TYPE(e)) << "basetransform's blurb says nothing of live";
    EXPECT_NE(blurb("qos").find("live"), std::string::npos);
    const std::string description = gst_element_class_get_metadata(
        GST_ELEMENT_GET_CLASS(e), GST_ELEMENT_METADATA_DESCRIPTION);
    EXPECT_NE(description.find("add-target (x, y, width, height"), std::string::npos)
        << description;
    EXPECT_NE(description.find("id"), std::string::npos);
    struct Plain {
        const char *property, *notation, *words;
    };
    for (const Plain &p : {Plain{"gauss-sigma", "eq. 13", "near shades"},
             Plain{"color-learning-rate", "H_T and H_B", "background ring"},
             Plain{"particle-sharpness", "merit", "match"}, Plain{"template", "merit", "match"},
             Plain{"template-color-floor", "merit", "match"}, Plain{"w-max", "w_max", "no unit"},
             Plain{"adapt-threshold", "weight", "no unit"}}) {
        const std::string b = blurb(p.property);
        EXPECT_NE(b.find(p.notation), std::string::npos) << p.property << ": " << b;
        EXPECT_NE(b.find(p.words), std::string::npos) << p.property << ": " << b;
    }
    // Setting the shadowed qos still reaches basetransform.
    g_object_set(e, "qos", TRUE, nullptr);
    EXPECT_TRUE(gst_base_transform_is_qos_enabled(GST_BASE_TRANSFORM(e)));
    gst_object_unref(e);
}

TEST(Inbox, OnlyTheLatestRoiCounts)
{
    CommandInbox inbox;
    std::vector<Box> boxes;
    for (int i = 0; i < 1000; ++i)
        boxes.push_back(Box{i % 300, i / 300, 10, 10});
    // Defect: 200 sets of 1,000 boxes were all replayed on the next frame, each box learning a
    // model. Now the inbox holds one replacement, with ids 1..1000.
    for (int set = 0; set < 200; ++set)
        inbox.replace(boxes);
    const std::vector<Command> commands = inbox.take();
    ASSERT_EQ(commands.size(), 1001u);
    EXPECT_EQ(commands[0].kind, Command::Kind::Clear);
    EXPECT_EQ(commands[1].id, 1u);
    EXPECT_EQ(commands[1000].id, 1000u);
    EXPECT_EQ(commands[1000].box.toPixels(0, 0), boxes[999]);
    EXPECT_TRUE(inbox.take().empty());
}

TEST(Inbox, ReplacementDropsEarlierCommandsButNeverReusesHandedOutIds)
{
    CommandInbox inbox;
    std::string problem;
    inbox.replace({Box{0, 0, 10, 10}}); // id 1
    const auto added = inbox.add(BoxRequest::pixels(Box{20, 20, 10, 10}), "signal", &problem);
    EXPECT_EQ(added, 2u);
    inbox.replace({Box{5, 5, 10, 10}, Box{40, 40, 10, 10}}); // 2 was handed out: ids 3 and 4
    const auto commands = inbox.take();
    ASSERT_EQ(commands.size(), 3u);
    EXPECT_EQ(commands[1].id, 3u);
    EXPECT_EQ(commands[2].id, 4u);
    // The signal's target is gone with the queue it was in.
    EXPECT_EQ(
        std::count_if(commands.begin(), commands.end(), [](const Command &c) { return c.id == 2; }),
        0);
}

TEST(Inbox, AddChecksTheBoxAgainstThePublishedFrame)
{
    CommandInbox inbox;
    std::string problem;
    EXPECT_EQ(inbox.add(BoxRequest::pixels(Box{0, 0, 0, 5}), "signal", &problem), 0u);
    EXPECT_NE(problem.find("empty"), std::string::npos) << problem;
    // Before any frame, a box far away cannot be judged and is queued.
    EXPECT_EQ(inbox.add(BoxRequest::pixels(Box{5000, 5000, 10, 10}), "signal", &problem), 1u);
    inbox.publish({}, 320, 240);
    EXPECT_EQ(inbox.add(BoxRequest::pixels(Box{5000, 5000, 10, 10}), "signal", &problem), 0u);
    EXPECT_NE(problem.find("outside the 320x240 frame"), std::string::npos) << problem;
    EXPECT_EQ(inbox.add(BoxRequest{1e300, 0, 10, 10, false}, "event", &problem), 0u);
    EXPECT_NE(problem.find("out of range"), std::string::npos) << problem;
    // Normalised boxes (an upstream command event) become pixels of the frame.
    const auto id = inbox.add(BoxRequest{0.25, 0.5, 0.5, 0.25, true}, "event", &problem);
    ASSERT_NE(id, 0u);
    const auto commands = inbox.take();
    ASSERT_EQ(commands.size(), 2u);
    EXPECT_EQ(commands[1].box.toPixels(320, 240), (Box{80, 120, 160, 60}));
}

TEST(Inbox, RemoveKnowsPublishedAndWaitingTargets)
{
    CommandInbox inbox;
    std::string problem;
    EXPECT_FALSE(inbox.remove(7, "signal"));
    inbox.publish({{7, Box{0, 0, 10, 10}}}, 100, 100);
    EXPECT_EQ(inbox.targetCount(), 1u);
    EXPECT_TRUE(inbox.remove(7, "signal"));
    const auto waiting = inbox.add(BoxRequest::pixels(Box{1, 1, 10, 10}), "signal", &problem);
    EXPECT_TRUE(inbox.remove(waiting, "signal"));
    const auto commands = inbox.take();
    // Remove 7, and for the waiting target only a Remove (its Add was taken out).
    ASSERT_EQ(commands.size(), 2u);
    EXPECT_EQ(commands[0].kind, Command::Kind::Remove);
    EXPECT_EQ(commands[0].id, 7u);
    EXPECT_EQ(commands[1].kind, Command::Kind::Remove);
    EXPECT_EQ(commands[1].id, waiting);
    inbox.reset();
    EXPECT_EQ(inbox.targetCount(), 0u);
    EXPECT_EQ(inbox.newId(), 1u);
}

TEST(Drag, DragInEitherDirectionDrawsABox)
{
    Drag drag;
    EXPECT_EQ(drag.press(1, 60, 50, {}).kind, Drag::Action::Kind::None);
    const Drag::Action a = drag.release(1, 20, 30);
    ASSERT_EQ(a.kind, Drag::Action::Kind::Add);
    EXPECT_EQ(a.box, (Box{20, 30, 40, 20}));
    // A click is not a drag; a release without a press does nothing.
    drag.press(1, 10, 10, {});
    EXPECT_EQ(drag.release(1, 12, 11).kind, Drag::Action::Kind::None);
    EXPECT_EQ(drag.release(1, 100, 100).kind, Drag::Action::Kind::None);
    // Another button's release does not end a drag.
    drag.press(1, 0, 0, {});
    EXPECT_EQ(drag.release(2, 50, 50).kind, Drag::Action::Kind::None);
    EXPECT_EQ(drag.release(1, 50, 50).kind, Drag::Action::Kind::Add);
}

TEST(Drag, RightClickRemovesTheSmallestTargetUnderThePointer)
{
    Drag drag;
    const chtgst::TargetBoxes targets{{1, Box{0, 0, 100, 100}}, {2, Box{40, 40, 20, 20}}};
    Drag::Action a = drag.press(3, 45, 45, targets);
    EXPECT_EQ(a.kind, Drag::Action::Kind::Remove);
    EXPECT_EQ(a.id, 2u);
    EXPECT_EQ(drag.press(3, 10, 10, targets).id, 1u);
    EXPECT_EQ(drag.press(3, 500, 500, targets).kind, Drag::Action::Kind::None);
}

namespace
{

cht::TargetReport report(std::uint32_t id, Box box, cht::TargetState state,
    cht::TargetEvent event = cht::TargetEvent::None)
{
    cht::TargetReport r;
    r.id = id;
    r.box = box;
    r.confidence = state == cht::TargetState::Tracking ? 0.9 : 0.1;
    r.state = state;
    r.event = event;
    return r;
}

struct ReporterRun {
    chtgst::Reporter reporter;
    GstObject *source = GST_OBJECT(gst_object_ref_sink(gst_bin_new("source")));
    Settings settings;

    ~ReporterRun() { gst_object_unref(source); }

    // Reports one frame; returns the names of the messages it produced.
    std::vector<std::string> frame(const std::vector<cht::TargetReport> &reports,
        GstBuffer **keep = nullptr, GstClockTime runningTime = 0)
    {
        GstBuffer *buf = gst_buffer_new();
        chtgst::FrameTimes times;
        times.runningTime = runningTime;
        chtgst::Outbox out;
        reporter.report(source, buf, times, reports, settings, settings.params, nullptr, &out);
        std::vector<std::string> names;
        for (GstMessage *m : out.messages)
            names.push_back(gst_structure_get_name(gst_message_get_structure(m)));
        if (keep)
            *keep = buf;
        else
            gst_buffer_unref(buf);
        return names;
    }
};

using Names = std::vector<std::string>;

} // namespace

// updates=on-change means what facedetect's does: a message when the set of targets changes
// (one appears, is lost, regained or dropped), not while they merely move.
TEST(Reporter, OnChangePostsWhenTargetsAppearAreLostRegainedOrDropped)
{
    using cht::TargetEvent;
    using cht::TargetState;
    ReporterRun run;
    run.settings.updates = GST_COLOR_HIST_TRACK_UPDATES_ON_CHANGE;
    EXPECT_EQ(run.frame({}), Names{}); // no target, nothing to say
    EXPECT_EQ(
        run.frame({report(1, Box{0, 0, 10, 10}, TargetState::Tracking)}), Names{"colorhisttrack"});
    EXPECT_EQ(run.frame({report(1, Box{3, 0, 10, 10}, TargetState::Tracking)}), Names{});
    EXPECT_EQ(run.frame({report(1, Box{3, 0, 10, 10}, TargetState::Lost, TargetEvent::Lost)}),
        (Names{"target-lost", "colorhisttrack"}));
    EXPECT_EQ(run.frame({report(1, Box{3, 0, 10, 10}, TargetState::Lost)}), Names{});
    EXPECT_EQ(
        run.frame({report(1, Box{9, 0, 10, 10}, TargetState::Tracking, TargetEvent::Reacquired)}),
        (Names{"target-reacquired", "colorhisttrack"}));
    EXPECT_EQ(run.frame({report(1, Box{9, 0, 10, 10}, TargetState::Tracking),
                  report(2, Box{50, 50, 10, 10}, TargetState::Tracking)}),
        Names{"colorhisttrack"});
    cht::TargetReport dropped
        = report(2, Box{50, 50, 10, 10}, TargetState::Lost, TargetEvent::Dropped);
    dropped.dropReason = cht::DropReason::LostTooLong;
    EXPECT_EQ(run.frame({report(1, Box{9, 0, 10, 10}, TargetState::Tracking), dropped}),
        (Names{"target-dropped", "colorhisttrack"}));
    // every-frame posts every frame; none never posts the per-frame message.
    run.settings.updates = GST_COLOR_HIST_TRACK_UPDATES_EVERY_FRAME;
    EXPECT_EQ(
        run.frame({report(1, Box{9, 0, 10, 10}, TargetState::Tracking)}), Names{"colorhisttrack"});
    run.settings.updates = GST_COLOR_HIST_TRACK_UPDATES_NONE;
    EXPECT_EQ(run.frame({report(1, Box{9, 0, 10, 10}, TargetState::Lost, TargetEvent::Lost)}),
        Names{"target-lost"});
}

TEST(Reporter, TrackingTargetsGetRoiMetaEveryTargetGetsTrackingMeta)
{
    ReporterRun run;
    run.settings.label = "drone";
    GstBuffer *first = nullptr;
    run.frame({report(4, Box{10, 20, 30, 40}, cht::TargetState::Tracking)}, &first, 5 * GST_SECOND);
    gst_buffer_unref(first);
    GstBuffer *buf = nullptr;
    run.frame({report(4, Box{11, 20, 30, 40}, cht::TargetState::Tracking),
                  report(6, Box{50, 60, 10, 10}, cht::TargetState::Lost)},
        &buf, 6 * GST_SECOND);
    const auto rois = chtgst::roisOf(buf);
    ASSERT_EQ(rois.size(), 1u); // the lost target has no box to show
    EXPECT_EQ(rois[0].id, 4);
    EXPECT_STREQ(g_quark_to_string(rois[0].type), "drone");
    EXPECT_DOUBLE_EQ(rois[0].confidence, 0.9);
    ASSERT_EQ(gst_buffer_get_n_cht_track_metas(buf), 2u);
    const GstChtTrackMeta *a = gst_buffer_get_cht_track_meta(buf, 4);
    const GstChtTrackMeta *b = gst_buffer_get_cht_track_meta(buf, 6);
    ASSERT_TRUE(a && b);
    EXPECT_EQ(a->state, GST_CHT_TRACK_STATE_TRACKING);
    EXPECT_EQ(a->first_seen, 5 * GST_SECOND); // its first frame, not this one
    EXPECT_EQ(a->roi_id, 4);
    EXPECT_EQ(a->x, 11);
    EXPECT_EQ(b->state, GST_CHT_TRACK_STATE_LOST);
    EXPECT_EQ(b->roi_id, -1);
    EXPECT_DOUBLE_EQ(b->confidence, 0.1);
    EXPECT_STREQ(gst_cht_track_meta_get_label(b), "drone");
    gst_buffer_unref(buf);
}

TEST(Reporter, FailedTargetsBecomeWarnings)
{
    ReporterRun run;
    cht::TargetReport bad = report(3, Box{0, 0, 5, 5}, cht::TargetState::Tracking);
    bad.ok = false;
    bad.error = "frame is RGB 10x10";
    GstBuffer *buf = gst_buffer_new();
    chtgst::Outbox out;
    run.reporter.report(
        run.source, buf, {}, {bad}, run.settings, run.settings.params, nullptr, &out);
    ASSERT_EQ(out.warnings.size(), 1u);
    EXPECT_EQ(out.warnings[0], "target 3: frame is RGB 10x10");
    EXPECT_TRUE(chtgst::roisOf(buf).empty());
    gst_buffer_unref(buf);
}

TEST(RoiWalk, FiltersByTypeAndReadsTheConfidence)
{
    GstBuffer *buf = gst_buffer_new();
    GstVideoRegionOfInterestMeta *a
        = gst_buffer_add_video_region_of_interest_meta(buf, "person", 1, 2, 3, 4);
    a->id = 9;
    gst_video_region_of_interest_meta_add_param(
        a, gst_structure_new(chtgst::kRoiParamName, "confidence", G_TYPE_DOUBLE, 0.5, nullptr));
    gst_buffer_add_video_region_of_interest_meta(buf, "car", 5, 6, 7, 8);
    const auto all = chtgst::roisOf(buf);
    ASSERT_EQ(all.size(), 2u);
    EXPECT_EQ(all[0].id, 9);
    EXPECT_EQ(all[0].box, (Box{1, 2, 3, 4}));
    EXPECT_DOUBLE_EQ(all[0].confidence, 0.5);
    EXPECT_DOUBLE_EQ(all[1].confidence, -1.0);
    const auto cars = chtgst::roisOf(buf, g_quark_from_string("car"));
    ASSERT_EQ(cars.size(), 1u);
    EXPECT_EQ(cars[0].box, (Box{5, 6, 7, 8}));
    gst_buffer_unref(buf);
}

int main(int argc, char **argv)
{
    testing::InitGoogleTest(&argc, argv);
    testing::AddGlobalTestEnvironment(new gsttest::GstEnvironment);
    testing::UnitTest::GetInstance()->listeners().Append(new gsttest::Deadline(60));
    return RUN_ALL_TESTS();
}
