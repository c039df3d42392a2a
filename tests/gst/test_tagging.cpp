// SPDX-License-Identifier: LGPL-2.1-or-later
// colorhisttrack driven by a detector (seed-roi-type): a detection matched with a target is
// tagged with the target's id, state and confidence instead of getting a second ROI meta; a
// detection that matches no target starts one; matching is one-to-one, best IoU first.
#include "chtinbox.h"
#include "chtroiwalk.h"
#include "colorhisttrack/boxlist.h"
#include "gstchttrackmeta.h"
#include "gsttest.h"

using namespace gsttest;
using cht::Box;
using cht::PixelFormat;

namespace
{

GstHarness *makeHarness(const char *launch, int w = 320, int h = 240)
{
    GstHarness *h_ = gst_harness_new_parse(launch);
    gst_harness_set_src_caps_str(h_, capsString(PixelFormat::RGB, w, h).c_str());
    return h_;
}

GstElement *trackerOf(GstHarness *h)
{
    return gst_bin_get_by_name(GST_BIN(h->element), "t");
}

// A detector's box: roi_type "person", its own id, and DL Streamer's "detection" parameters.
GstVideoRegionOfInterestMeta *addDetection(
    GstBuffer *buf, const Box &b, gint id, const char *label = "pedestrian")
{
    GstVideoRegionOfInterestMeta *roi
        = gst_buffer_add_video_region_of_interest_meta(buf, "person", b.x, b.y, b.width, b.height);
    roi->id = id;
    gst_video_region_of_interest_meta_add_param(roi,
        gst_structure_new(
            "detection", "label", G_TYPE_STRING, label, "confidence", G_TYPE_DOUBLE, 0.9, nullptr));
    return roi;
}

// What colorhisttrack wrote on one ROI meta.
struct Tag {
    GQuark type = 0;
    int roiId = 0;
    Box box;
    guint id = 0;
    std::string state, label;
    double confidence = -1;
    gint detectionId = -1;
    bool tagged = false; // has the "colorhisttrack" parameters
    gint objectId = 0; // DL Streamer's "object_id" parameter (a gint "id"), 0 when absent
    int objectIdParams = 0; // how many "object_id" structures the ROI meta has
    double xMin = -1; // x_min of DL Streamer's "detection" parameters, -1 when absent
    int detectionParams = 0; // how many "detection" structures the ROI meta has
};

std::vector<Tag> tagsOf(GstBuffer *buf)
{
    std::vector<Tag> out;
    for (const chtgst::RoiEntry &e : chtgst::roisOf(buf)) {
        Tag t;
        t.type = e.type;
        t.roiId = e.id;
        t.box = e.box;
        if (GstStructure *p
            = gst_video_region_of_interest_meta_get_param(e.meta, "colorhisttrack")) {
            t.tagged = true;
            gst_structure_get_uint(p, "id", &t.id);
            gst_structure_get_double(p, "confidence", &t.confidence);
            gst_structure_get_int(p, "detection-id", &t.detectionId);
            if (const char *s = gst_structure_get_string(p, "state"))
                t.state = s;
            if (const char *s = gst_structure_get_string(p, "label"))
                t.label = s;
        }
        for (GList *l = e.meta->params; l; l = l->next) {
            const auto *s = static_cast<const GstStructure *>(l->data);
            if (gst_structure_has_name(s, "object_id")) {
                ++t.objectIdParams;
                // DL Streamer reads it with gst_structure_get_int: a guint would not do.
                EXPECT_EQ(gst_structure_get_field_type(s, "id"), G_TYPE_INT);
                gst_structure_get_int(s, "id", &t.objectId);
            }
            if (gst_structure_has_name(s, "detection")) {
                ++t.detectionParams;
                gst_structure_get_double(s, "x_min", &t.xMin);
            }
        }
        out.push_back(t);
    }
    return out;
}

const GstChtTrackMeta *trackMeta(GstBuffer *buf, guint id)
{
    for (guint i = 0; i < gst_buffer_get_n_cht_track_metas(buf); ++i)
        if (const GstChtTrackMeta *m = gst_buffer_get_cht_track_meta_nth(buf, i); m->id == id)
            return m;
    return nullptr;
}

const GQuark kPerson = g_quark_from_static_string("person");
const GQuark kObject = g_quark_from_static_string("object");

} // namespace

TEST(Tagging, DetectionCarriesTheTrackAndNoSecondRoiIsAdded)
{
    cht::synth::SequenceGenerator gen(cht::synth::defaultScene(320, 240, 10, 1, 11));
    GstHarness *h = makeHarness("colorhisttrack name=t seed-roi-type=person");
    GstElement *t = trackerOf(h);
    BusWatch bus(t);

    // Frame 0: the detection starts target 1 and is tagged with it.
    GstBuffer *in = frameBuffer(gen, 0, PixelFormat::RGB);
    addDetection(in, gen.truth(0, 0), 77);
    GstBuffer *out = gst_harness_push_and_pull(h, in);
    std::vector<Tag> tags = tagsOf(out);
    ASSERT_EQ(tags.size(), 1u);
    EXPECT_EQ(tags[0].type, kPerson);
    EXPECT_EQ(tags[0].box, gen.truth(0, 0)); // the detector's box is left as it was
    EXPECT_EQ(tags[0].roiId, 1); // the ROI meta's id is the track's (gvatrack's object_id)
    EXPECT_TRUE(tags[0].tagged);
    EXPECT_EQ(tags[0].id, 1u);
    EXPECT_EQ(tags[0].state, "tracking");
    EXPECT_EQ(tags[0].label, "pedestrian");
    EXPECT_GE(tags[0].confidence, 0.0);
    EXPECT_LE(tags[0].confidence, 1.0);
    EXPECT_EQ(tags[0].detectionId, 77);
    EXPECT_EQ(tags[0].objectId, 1); // what DL Streamer's RegionOfInterest.object_id() reads
    EXPECT_EQ(tags[0].objectIdParams, 1);
    EXPECT_EQ(tags[0].detectionParams, 1); // the detector's own, not a second one
    EXPECT_EQ(tags[0].xMin, -1.0);
    const GstChtTrackMeta *tm = trackMeta(out, 1);
    ASSERT_NE(tm, nullptr);
    EXPECT_EQ(gst_buffer_get_n_cht_track_metas(out), 1u);
    EXPECT_EQ(tm->roi_id, 1);
    EXPECT_STREQ(gst_cht_track_meta_get_label(tm), "pedestrian");
    gst_buffer_unref(out);

    // Frame 1, no detection: the element's own ROI meta, with the same parameters.
    out = gst_harness_push_and_pull(h, frameBuffer(gen, 1, PixelFormat::RGB));
    tags = tagsOf(out);
    ASSERT_EQ(tags.size(), 1u);
    EXPECT_EQ(tags[0].type, kObject);
    EXPECT_EQ(tags[0].roiId, 1);
    EXPECT_EQ(tags[0].id, 1u);
    EXPECT_EQ(tags[0].state, "tracking");
    EXPECT_EQ(tags[0].label, "pedestrian");
    EXPECT_EQ(tags[0].detectionId, -1);
    EXPECT_EQ(tags[0].objectId, 1);
    EXPECT_EQ(tags[0].objectIdParams, 1);
    // The tracker's own ROI meta has DL Streamer's detection parameters, corners normalised.
    EXPECT_EQ(tags[0].detectionParams, 1);
    EXPECT_DOUBLE_EQ(tags[0].xMin, tags[0].box.x / 320.0);
    ASSERT_NE(trackMeta(out, 1), nullptr);
    EXPECT_STREQ(gst_cht_track_meta_get_label(trackMeta(out, 1)), "pedestrian");
    gst_buffer_unref(out);

    // Frame 2, the detector again (a new label, e.g. a better class), behind another tracker
    // that gave it an object_id already: tagged, still id 1, the object_id set in place.
    in = frameBuffer(gen, 2, PixelFormat::RGB);
    gst_video_region_of_interest_meta_add_param(addDetection(in, gen.truth(0, 2), 5, "runner"),
        gst_structure_new("object_id", "id", G_TYPE_INT, 42, nullptr));
    out = gst_harness_push_and_pull(h, in);
    tags = tagsOf(out);
    ASSERT_EQ(tags.size(), 1u);
    EXPECT_EQ(tags[0].type, kPerson);
    EXPECT_EQ(tags[0].roiId, 1);
    EXPECT_EQ(tags[0].objectId, 1);
    EXPECT_EQ(tags[0].objectIdParams, 1);
    EXPECT_EQ(tags[0].detectionId, 5);
    EXPECT_EQ(tags[0].label, "runner");
    EXPECT_STREQ(gst_cht_track_meta_get_label(trackMeta(out, 1)), "runner");
    gst_buffer_unref(out);

    // The bus messages say which targets were tagged, with label and normalised box.
    std::vector<bool> tagged;
    for (GstMessage *m : bus.drain()) {
        const GstStructure *s = gst_message_get_structure(m);
        if (s && gst_structure_has_name(s, "colorhisttrack")) {
            const GValue *targets = gst_structure_get_value(s, "targets");
            const GstStructure *target
                = gst_value_get_structure(gst_value_list_get_value(targets, 0));
            gboolean flag = FALSE;
            EXPECT_TRUE(gst_structure_get_boolean(target, "tagged", &flag));
            tagged.push_back(flag != FALSE);
            EXPECT_NE(gst_structure_get_string(target, "label"), nullptr);
        }
        gst_message_unref(m);
    }
    EXPECT_EQ(tagged, (std::vector<bool>{true, false, true}));
    gst_object_unref(t);
    gst_harness_teardown(h);
}

TEST(Tagging, TwoDetectionsAndTwoTargetsMatchOneToOne)
{
    // Two targets far apart, each box given by hand; the detections come in either order.
    cht::synth::SequenceGenerator gen(cht::synth::defaultScene(320, 240, 12, 2, 11));
    ASSERT_EQ(cht::overlap(gen.truth(0, 0), gen.truth(1, 0)), 0.0);
    GstHarness *h = makeHarness("colorhisttrack name=t seed-roi-type=person search-radius=16");
    for (int n = 0; n < 8; ++n) {
        GstBuffer *in = frameBuffer(gen, n, PixelFormat::RGB);
        const bool reversed = n % 2 == 1;
        addDetection(in, gen.truth(reversed ? 1 : 0, n), 100);
        addDetection(in, gen.truth(reversed ? 0 : 1, n), 101);
        GstBuffer *out = gst_harness_push_and_pull(h, in);
        const std::vector<Tag> tags = tagsOf(out);
        ASSERT_EQ(tags.size(), 2u) << "frame " << n;
        for (const Tag &tag : tags) {
            EXPECT_EQ(tag.type, kPerson) << "frame " << n;
            // Target 1 started at object 0's detection, target 2 at object 1's.
            const guint want = tag.box == gen.truth(0, n) ? 1u : 2u;
            EXPECT_EQ(tag.id, want) << "frame " << n;
            EXPECT_EQ(tag.roiId, static_cast<int>(want)) << "frame " << n;
        }
        EXPECT_NE(tags[0].id, tags[1].id);
        EXPECT_EQ(gst_buffer_get_n_cht_track_metas(out), 2u);
        gst_buffer_unref(out);
    }
    gst_harness_teardown(h);
}

TEST(Tagging, DetectionMatchingNoTargetStartsOne)
{
    cht::synth::SequenceGenerator gen(cht::synth::defaultScene(320, 240, 12, 2, 11));
    const std::string launch = "colorhisttrack name=t seed-roi-type=person search-radius=16 roi=\""
        + cht::formatBoxList({gen.truth(0, 0)}) + "\"";
    GstHarness *h = makeHarness(launch.c_str());
    for (int n = 0; n < 3; ++n)
        gst_buffer_unref(gst_harness_push_and_pull(h, frameBuffer(gen, n, PixelFormat::RGB)));
    // A detection of the other object: no target there, so it starts target 2.
    GstBuffer *in = frameBuffer(gen, 3, PixelFormat::RGB);
    addDetection(in, gen.truth(1, 3), 9);
    GstBuffer *out = gst_harness_push_and_pull(h, in);
    std::vector<Tag> tags = tagsOf(out);
    ASSERT_EQ(tags.size(), 2u);
    const Tag *person = tags[0].type == kPerson ? &tags[0] : &tags[1];
    const Tag *own = tags[0].type == kPerson ? &tags[1] : &tags[0];
    EXPECT_EQ(person->id, 2u);
    EXPECT_EQ(person->roiId, 2);
    EXPECT_EQ(person->detectionId, 9);
    EXPECT_EQ(own->type, kObject); // target 1 had no detection this frame
    EXPECT_EQ(own->id, 1u);
    EXPECT_EQ(own->label, "object"); // started from roi: the label property
    gst_buffer_unref(out);
    // Next frame without detections: both are the element's own ROI meta.
    out = gst_harness_push_and_pull(h, frameBuffer(gen, 4, PixelFormat::RGB));
    tags = tagsOf(out);
    ASSERT_EQ(tags.size(), 2u);
    for (const Tag &tag : tags)
        EXPECT_EQ(tag.type, kObject);
    EXPECT_STREQ(gst_cht_track_meta_get_label(trackMeta(out, 2)), "pedestrian");
    gst_buffer_unref(out);
    gst_harness_teardown(h);
}

// A detector's ROI meta is unsigned: x or width near 2^31 must neither overflow (UBSan: intersect
// from seedTargets) nor start a target off the frame; a box reaching far past the frame's edge
// starts one clipped to the frame. Defect: the wide box was refused and no target started.
TEST(Tagging, DetectionNearTheEndsOfIntIsClippedOrIgnored)
{
    cht::synth::SequenceGenerator gen(cht::synth::defaultScene(320, 240, 12, 2, 11));
    const std::string launch = "colorhisttrack name=t seed-roi-type=person search-radius=16 roi=\""
        + cht::formatBoxList({gen.truth(0, 0)}) + "\"";
    GstHarness *h = makeHarness(launch.c_str());
    GstElement *tracker = trackerOf(h);
    gst_buffer_unref(gst_harness_push_and_pull(h, frameBuffer(gen, 0, PixelFormat::RGB)));
    GstBuffer *in = frameBuffer(gen, 1, PixelFormat::RGB);
    gst_buffer_add_video_region_of_interest_meta(in, "person", 2147483600u, 10, 100, 20);
    gst_buffer_add_video_region_of_interest_meta(in, "person", 10, 2147483600u, 20, 100);
    gst_buffer_add_video_region_of_interest_meta(in, "person", 4294967200u, 10, 200, 20);
    gst_buffer_unref(gst_harness_push_and_pull(h, in));
    guint count = 0;
    g_object_get(tracker, "target-count", &count, nullptr);
    EXPECT_EQ(count, 1u); // nothing started off the frame
    const Box other = gen.truth(1, 2);
    in = frameBuffer(gen, 2, PixelFormat::RGB);
    gst_buffer_add_video_region_of_interest_meta(in, "person", static_cast<guint>(other.x),
        static_cast<guint>(other.y), 2147483647u, static_cast<guint>(other.height));
    GstBuffer *out = gst_harness_push_and_pull(h, in);
    g_object_get(tracker, "target-count", &count, nullptr);
    EXPECT_EQ(count, 2u);
    const GstChtTrackMeta *seeded = trackMeta(out, 2);
    ASSERT_NE(seeded, nullptr);
    EXPECT_EQ(seeded->x, other.x);
    EXPECT_EQ(seeded->x + seeded->width, 320);
    gst_buffer_unref(out);
    gst_object_unref(tracker);
    gst_harness_teardown(h);
}

TEST(Tagging, WeakOverlapBelowMatchIouIsNotTaggedAndStartsATarget)
{
    cht::synth::SequenceGenerator gen(cht::synth::defaultScene(320, 240, 12, 1, 11));
    const Box b = gen.truth(0, 0);
    const std::string launch = "colorhisttrack name=t seed-roi-type=person match-iou=0.5 roi=\""
        + cht::formatBoxList({b}) + "\"";
    GstHarness *h = makeHarness(launch.c_str());
    gst_buffer_unref(gst_harness_push_and_pull(h, frameBuffer(gen, 0, PixelFormat::RGB)));
    // Shifted by half its width: IoU 1/3, below 0.5.
    GstBuffer *in = frameBuffer(gen, 1, PixelFormat::RGB);
    const Box shifted{b.x + b.width / 2, b.y, b.width, b.height};
    ASSERT_LT(cht::overlap(shifted, gen.truth(0, 1)), 0.5);
    addDetection(in, shifted, 3);
    GstBuffer *out = gst_harness_push_and_pull(h, in);
    const std::vector<Tag> tags = tagsOf(out);
    // Target 1 keeps its own ROI; the detection started (and is tagged with) target 2.
    ASSERT_EQ(tags.size(), 2u);
    int own = 0, tagged = 0;
    for (const Tag &tag : tags) {
        if (tag.type == kObject) {
            ++own;
            EXPECT_EQ(tag.id, 1u);
        } else {
            ++tagged;
            EXPECT_EQ(tag.id, 2u);
        }
    }
    EXPECT_EQ(own, 1);
    EXPECT_EQ(tagged, 1);
    gst_buffer_unref(out);
    gst_harness_teardown(h);
}

TEST(Tagging, DetectionOnALostTargetNeitherTagsNorStartsASecond)
{
    cht::synth::SequenceSpec spec = cht::synth::defaultScene(320, 240, 60, 1, 5);
    spec.targets[0].vx = 1.0;
    spec.targets[0].vy = 0.5;
    spec.targets[0].occludedFrom = 20;
    spec.targets[0].occludedTo = 40;
    cht::synth::SequenceGenerator gen(spec);
    const std::string launch = "colorhisttrack name=t seed-roi-type=person search-radius=12 roi=\""
        + cht::formatBoxList({gen.truth(0, 0)}) + "\"";
    GstHarness *h = makeHarness(launch.c_str());
    Box lastBox;
    bool lost = false;
    int lostDetections = 0, taggedAfter = 0;
    for (int n = 0; n < 55; ++n) {
        GstBuffer *in = frameBuffer(gen, n, PixelFormat::RGB);
        // While lost, a "detector" reports the target where the tracker last saw it; from frame
        // 45 on (reacquired), where it is.
        const bool detect = (lost && n < 40) || n >= 45;
        if (detect)
            addDetection(in, n >= 45 ? gen.truth(0, n) : lastBox, 50 + n);
        GstBuffer *out = gst_harness_push_and_pull(h, in);
        ASSERT_EQ(gst_buffer_get_n_cht_track_metas(out), 1u) << "frame " << n; // never a second
        const GstChtTrackMeta *tm = gst_buffer_get_cht_track_meta_nth(out, 0);
        EXPECT_EQ(tm->id, 1u);
        const std::vector<Tag> tags = tagsOf(out);
        if (detect && tm->state == GST_CHT_TRACK_STATE_LOST) {
            ASSERT_EQ(tags.size(), 1u) << "frame " << n;
            EXPECT_FALSE(tags[0].tagged) << "frame " << n; // left as the detector made it
            EXPECT_EQ(tags[0].roiId, 50 + n);
            EXPECT_EQ(tm->roi_id, -1);
            ++lostDetections;
        }
        if (n >= 45) {
            ASSERT_EQ(tags.size(), 1u) << "frame " << n;
            if (tags[0].tagged && tags[0].id == 1u && tags[0].type == kPerson)
                ++taggedAfter;
        }
        lost = tm->state == GST_CHT_TRACK_STATE_LOST;
        lastBox = Box{tm->x, tm->y, tm->width, tm->height};
        gst_buffer_unref(out);
    }
    EXPECT_GT(lostDetections, 5); // the scene really lost it
    EXPECT_EQ(taggedAfter, 10);
    gst_harness_teardown(h);
}

TEST(Tagging, MatchingIsOneToOneBestFirstAndDeterministic)
{
    using Targets = std::vector<std::pair<std::uint32_t, Box>>;
    // IoU by hand: {0,0,10,10} and {0,0,10,5}: 50 / 100 = 0.5; {0,5,10,5}: 0.5 too.
    EXPECT_DOUBLE_EQ(cht::overlap(Box{0, 0, 10, 10}, Box{0, 0, 10, 5}), 0.5);
    EXPECT_DOUBLE_EQ(cht::overlap(Box{0, 0, 10, 10}, Box{5, 0, 10, 10}), 50.0 / 150.0);
    EXPECT_EQ(cht::overlap(Box{0, 0, 10, 10}, Box{20, 0, 10, 10}), 0.0);
    EXPECT_EQ(cht::overlap(Box{0, 0, 0, 10}, Box{0, 0, 10, 10}), 0.0);
    // Target 1 overlaps both detections; target 2 only the second, better: 2 takes it, 1 the
    // first.
    const Targets targets = {{1, Box{0, 0, 10, 10}}, {2, Box{4, 0, 10, 10}}};
    const std::vector<Box> detections = {Box{0, 0, 10, 10}, Box{4, 0, 10, 10}};
    auto m = chtgst::matchBoxes(targets, detections, 0.3);
    ASSERT_EQ(m.size(), 2u);
    EXPECT_EQ(m[0], (std::pair<std::uint32_t, std::size_t>{1, 0}));
    EXPECT_EQ(m[1], (std::pair<std::uint32_t, std::size_t>{2, 1}));
    // A tie (both detections at IoU 0.5 with one target): the earlier detection wins.
    m = chtgst::matchBoxes({{7, Box{0, 0, 10, 10}}}, {Box{0, 5, 10, 5}, Box{0, 0, 10, 5}}, 0.3);
    ASSERT_EQ(m.size(), 1u);
    EXPECT_EQ(m[0].second, 0u);
    // Two targets tied on one detection: the lower id wins, the other stays unmatched.
    m = chtgst::matchBoxes(
        {{9, Box{0, 0, 10, 10}}, {4, Box{0, 0, 10, 10}}}, {Box{0, 0, 10, 10}}, 0.3);
    ASSERT_EQ(m.size(), 1u);
    EXPECT_EQ(m[0].first, 4u);
    // Below the threshold: nothing.
    EXPECT_TRUE(chtgst::matchBoxes(targets, {Box{8, 8, 10, 10}}, 0.3).empty());
}

TEST(Tagging, ClassLabelComesFromTheDetectionOrItsType)
{
    GstBuffer *buf = gst_buffer_new();
    GstVideoRegionOfInterestMeta *plain
        = gst_buffer_add_video_region_of_interest_meta(buf, "car", 0, 0, 4, 4);
    EXPECT_EQ(chtgst::classLabelOf(plain), "car");
    GstVideoRegionOfInterestMeta *labelled
        = gst_buffer_add_video_region_of_interest_meta(buf, "car", 0, 0, 4, 4);
    gst_video_region_of_interest_meta_add_param(labelled, gst_structure_new_empty("other"));
    gst_video_region_of_interest_meta_add_param(
        labelled, gst_structure_new("detection", "label", G_TYPE_STRING, "truck", nullptr));
    EXPECT_EQ(chtgst::classLabelOf(labelled), "truck");
    gst_buffer_unref(buf);
}

int main(int argc, char **argv)
{
    testing::InitGoogleTest(&argc, argv);
    testing::AddGlobalTestEnvironment(new GstEnvironment);
    testing::UnitTest::GetInstance()->listeners().Append(new Deadline(120));
    return RUN_ALL_TESTS();
}
