// SPDX-License-Identifier: LGPL-2.1-or-later
// The tracking meta: its fields and accessors, its copy and scale transforms called directly,
// and that it survives real `videoconvert ! videoscale` pipelines with every field intact.
#include <gst/app/gstappsink.h>
#include <gst/app/gstappsrc.h>
#include <gst/video/video.h>
#include <gtest/gtest.h>

#include <string>
#include <tuple>
#include <utility>

#include "gstchtfingerprintmeta.h"
#include "gstchttrackmeta.h"

namespace
{

class GstEnvironment : public testing::Environment
{
public:
    void SetUp() override { gst_init(nullptr, nullptr); }
};

auto boxOf(const GstChtTrackMeta *m)
{
    return std::make_tuple(m->x, m->y, m->width, m->height);
}

GstBuffer *bufferWithTwoTargets()
{
    GstBuffer *buf = gst_buffer_new_allocate(nullptr, 16, nullptr);
    gst_buffer_add_cht_track_meta(
        buf, 3, "person", 10, 20, 30, 40, 0.75, GST_CHT_TRACK_STATE_TRACKING, 2 * GST_SECOND);
    GstChtTrackMeta *lost = gst_buffer_add_cht_track_meta(
        buf, 5, nullptr, 101, 51, 7, 9, 0.125, GST_CHT_TRACK_STATE_LOST, GST_CLOCK_TIME_NONE);
    lost->roi_id = 12;
    return buf;
}

TEST(TrackMeta, FieldsAndAccessors)
{
    GstBuffer *buf = bufferWithTwoTargets();
    ASSERT_EQ(gst_buffer_get_n_cht_track_metas(buf), 2u);
    GstChtTrackMeta *a = gst_buffer_get_cht_track_meta(buf, 3);
    ASSERT_NE(a, nullptr);
    EXPECT_EQ(a->id, 3u);
    EXPECT_STREQ(gst_cht_track_meta_get_label(a), "person");
    EXPECT_EQ(a->label, g_quark_from_string("person"));
    EXPECT_EQ(boxOf(a), std::make_tuple(10, 20, 30, 40));
    EXPECT_DOUBLE_EQ(gst_cht_track_meta_get_confidence(a), 0.75);
    EXPECT_EQ(gst_cht_track_meta_get_state(a), GST_CHT_TRACK_STATE_TRACKING);
    EXPECT_EQ(gst_cht_track_meta_get_first_seen(a), 2 * GST_SECOND);
    EXPECT_EQ(gst_cht_track_meta_get_roi_id(a), -1); // starts unset
    gint x = 0, y = 0, w = 0, h = 0;
    gst_cht_track_meta_get_box(a, &x, &y, &w, &h);
    EXPECT_EQ(std::make_tuple(x, y, w, h), std::make_tuple(10, 20, 30, 40));
    gst_cht_track_meta_get_box(a, nullptr, nullptr, &w, nullptr); // outs are optional
    EXPECT_EQ(w, 30);

    GstChtTrackMeta *b = gst_buffer_get_cht_track_meta_nth(buf, 1);
    ASSERT_NE(b, nullptr);
    EXPECT_EQ(gst_cht_track_meta_get_id(b), 5u);
    EXPECT_EQ(gst_cht_track_meta_get_label(b), nullptr);
    EXPECT_EQ(b->state, GST_CHT_TRACK_STATE_LOST);
    EXPECT_EQ(b->roi_id, 12);
    gst_cht_track_meta_set_label(b, "car");
    EXPECT_STREQ(gst_cht_track_meta_get_label(b), "car");
    EXPECT_EQ(gst_buffer_get_cht_track_meta_nth(buf, 2), nullptr);
    EXPECT_EQ(gst_buffer_get_cht_track_meta(buf, 4), nullptr);

    gpointer state = nullptr;
    std::string order;
    while (GstChtTrackMeta *m = gst_buffer_iterate_cht_track_meta(buf, &state))
        order += std::to_string(m->id) + ";";
    EXPECT_EQ(order, "3;5;");
    gst_buffer_unref(buf);
}

TEST(TrackMeta, StateIsARegisteredEnum)
{
    GEnumClass *klass = static_cast<GEnumClass *>(g_type_class_ref(GST_TYPE_CHT_TRACK_STATE));
    ASSERT_NE(klass, nullptr);
    EXPECT_STREQ(g_enum_get_value(klass, GST_CHT_TRACK_STATE_TRACKING)->value_nick, "tracking");
    EXPECT_STREQ(g_enum_get_value(klass, GST_CHT_TRACK_STATE_LOST)->value_nick, "lost");
    EXPECT_EQ(klass->n_values, 2u);
    g_type_class_unref(klass);
    EXPECT_TRUE(gst_meta_api_type_has_tag(
        GST_CHT_TRACK_META_API_TYPE, g_quark_from_string(GST_META_TAG_VIDEO_SIZE_STR)));
    EXPECT_TRUE(gst_meta_api_type_has_tag(
        GST_CHT_TRACK_META_API_TYPE, g_quark_from_string(GST_META_TAG_VIDEO_STR)));
}

TEST(TrackMeta, BufferCopyCarriesEveryField)
{
    GstBuffer *buf = bufferWithTwoTargets();
    GstBuffer *copy = gst_buffer_copy(buf);
    ASSERT_EQ(gst_buffer_get_n_cht_track_metas(copy), 2u);
    for (guint i = 0; i < 2; ++i) {
        const GstChtTrackMeta *s = gst_buffer_get_cht_track_meta_nth(buf, i);
        const GstChtTrackMeta *c = gst_buffer_get_cht_track_meta_nth(copy, i);
        EXPECT_EQ(std::tie(s->id, s->label, s->x, s->y, s->width, s->height, s->confidence,
                      s->state, s->first_seen, s->roi_id),
            std::tie(c->id, c->label, c->x, c->y, c->width, c->height, c->confidence, c->state,
                c->first_seen, c->roi_id));
    }
    gst_buffer_unref(copy);
    gst_buffer_unref(buf);
}

// Calls the scale transform as videoscale does, from in_w x in_h to out_w x out_h.
GstChtTrackMeta *scaled(
    GstBuffer *src, guint id, int inW, int inH, int outW, int outH, GstBuffer *dest, gboolean *ok)
{
    GstVideoInfo in, out;
    gst_video_info_set_format(&in, GST_VIDEO_FORMAT_RGB, inW, inH);
    gst_video_info_set_format(&out, GST_VIDEO_FORMAT_RGB, outW, outH);
    GstVideoMetaTransform trans = {&in, &out};
    GstChtTrackMeta *meta = gst_buffer_get_cht_track_meta(src, id);
    *ok = meta->meta.info->transform_func(
        dest, &meta->meta, src, gst_video_meta_transform_scale_get_quark(), &trans);
    return gst_buffer_get_cht_track_meta(dest, id);
}

TEST(TrackMeta, ScaleTransformScalesTheBoxAndKeepsTheRest)
{
    GstBuffer *buf = bufferWithTwoTargets();
    GstBuffer *dest = gst_buffer_new();
    gboolean ok = FALSE;
    GstChtTrackMeta *d = scaled(buf, 3, 320, 240, 640, 480, dest, &ok);
    ASSERT_TRUE(ok);
    ASSERT_NE(d, nullptr);
    EXPECT_EQ(boxOf(d), std::make_tuple(20, 40, 60, 80));
    EXPECT_STREQ(gst_cht_track_meta_get_label(d), "person");
    EXPECT_DOUBLE_EQ(d->confidence, 0.75);
    EXPECT_EQ(d->first_seen, 2 * GST_SECOND);
    EXPECT_EQ(d->roi_id, -1);
    // Down by 1/3 horizontally and 1/2 vertically: 101/3 = 33.67 -> 34, 7/3 = 2.33 -> 2,
    // 51/2 = 25.5 -> 26 (lround rounds halves away from zero), 9/2 = 4.5 -> 5.
    GstChtTrackMeta *e = scaled(buf, 5, 300, 200, 100, 100, dest, &ok);
    ASSERT_TRUE(ok);
    EXPECT_EQ(boxOf(e), std::make_tuple(34, 26, 2, 5));
    EXPECT_EQ(e->state, GST_CHT_TRACK_STATE_LOST);
    EXPECT_EQ(e->roi_id, 12);
    // A box never shrinks below one pixel.
    gst_buffer_unref(dest);
    dest = gst_buffer_new();
    GstChtTrackMeta *tiny = scaled(buf, 5, 1000, 1000, 10, 10, dest, &ok);
    ASSERT_TRUE(ok);
    EXPECT_EQ(tiny->width, 1);
    EXPECT_EQ(tiny->height, 1);
    gst_buffer_unref(dest);
    gst_buffer_unref(buf);
}

// Both metas scale through the one transform: a frame without size (width or height 0, as a
// bad GstVideoInfo would give) drops them instead of dividing by zero, and a real scale gives
// the two metas of a target the same box. (The fingerprint meta's copy of the transform once
// lacked the zero-size guard.)
TEST(TrackMeta, BothMetasShareTheScaleTransformAndItsZeroSizeGuard)
{
    GstBuffer *buf = bufferWithTwoTargets();
    GBytes *weights = g_bytes_new_static("\1\2\3\4", 4);
    gst_buffer_add_cht_fingerprint_meta(buf, 3, 10, 20, 30, 40, weights);
    g_bytes_unref(weights);
    auto transform = [&](GstMeta *meta, int inW, int inH, GstBuffer *dest) {
        GstVideoInfo in, out;
        gst_video_info_init(&in);
        gst_video_info_set_format(&out, GST_VIDEO_FORMAT_RGB, 640, 480);
        in.width = inW; // set_format refuses a zero size: write it as a broken caps would
        in.height = inH;
        GstVideoMetaTransform trans = {&in, &out};
        return meta->info->transform_func(
            dest, meta, buf, gst_video_meta_transform_scale_get_quark(), &trans);
    };
    GstMeta *track = &gst_buffer_get_cht_track_meta(buf, 3)->meta;
    GstMeta *fingerprint = &gst_buffer_get_cht_fingerprint_meta_for_id(buf, 3)->meta;
    for (auto [w, h] : {std::pair{0, 240}, std::pair{320, 0}}) {
        GstBuffer *dest = gst_buffer_new();
        EXPECT_FALSE(transform(track, w, h, dest)) << w << "x" << h;
        EXPECT_FALSE(transform(fingerprint, w, h, dest)) << w << "x" << h;
        EXPECT_EQ(gst_buffer_get_n_cht_track_metas(dest), 0u);
        EXPECT_EQ(gst_buffer_get_cht_fingerprint_meta_for_id(dest, 3), nullptr);
        gst_buffer_unref(dest);
    }
    GstBuffer *dest = gst_buffer_new();
    ASSERT_TRUE(transform(track, 300, 200, dest));
    ASSERT_TRUE(transform(fingerprint, 300, 200, dest));
    const GstChtTrackMeta *t = gst_buffer_get_cht_track_meta(dest, 3);
    const GstChtFingerprintMeta *f = gst_buffer_get_cht_fingerprint_meta_for_id(dest, 3);
    ASSERT_NE(t, nullptr);
    ASSERT_NE(f, nullptr);
    // 640/300 and 480/200: 10 -> 21, 20 -> 48, 30 -> 64, 40 -> 96.
    EXPECT_EQ(boxOf(t), std::make_tuple(21, 48, 64, 96));
    EXPECT_EQ(std::make_tuple(f->x, f->y, f->width, f->height), boxOf(t));
    gst_buffer_unref(dest);
    gst_buffer_unref(buf);
}

TEST(TrackMeta, UnknownTransformDropsTheMeta)
{
    GstBuffer *buf = bufferWithTwoTargets();
    GstBuffer *dest = gst_buffer_new();
    GstChtTrackMeta *m = gst_buffer_get_cht_track_meta(buf, 3);
    EXPECT_FALSE(m->meta.info->transform_func(
        dest, &m->meta, buf, g_quark_from_string("some-crop"), nullptr));
    EXPECT_EQ(gst_buffer_get_n_cht_track_metas(dest), 0u);
    gst_buffer_unref(dest);
    gst_buffer_unref(buf);
}

// Pushes one 320x240 RGB frame carrying two track metas through `chain` and returns the
// buffer that reaches the appsink (a ref in *sample). Fails on an error or after 10 s.
GstSample *throughPipeline(const std::string &chain)
{
    const std::string launch
        = "appsrc name=src format=time ! " + chain + " ! appsink name=sink sync=false";
    GError *error = nullptr;
    GstElement *pipeline = gst_parse_launch(launch.c_str(), &error);
    EXPECT_EQ(error, nullptr) << (error ? error->message : "");
    if (!pipeline)
        return nullptr;
    GstElement *src = gst_bin_get_by_name(GST_BIN(pipeline), "src");
    GstElement *sink = gst_bin_get_by_name(GST_BIN(pipeline), "sink");
    GstCaps *caps = gst_caps_from_string("video/x-raw,format=RGB,width=320,height=240,"
                                         "framerate=25/1");
    gst_app_src_set_caps(GST_APP_SRC(src), caps);
    gst_caps_unref(caps);
    EXPECT_NE(gst_element_set_state(pipeline, GST_STATE_PLAYING), GST_STATE_CHANGE_FAILURE);
    GstBuffer *buf = gst_buffer_new_allocate(nullptr, 320 * 240 * 3, nullptr);
    gst_buffer_memset(buf, 0, 0x80, 320 * 240 * 3);
    GST_BUFFER_PTS(buf) = 0;
    GST_BUFFER_DURATION(buf) = GST_SECOND / 25;
    gst_buffer_add_cht_track_meta(
        buf, 3, "person", 10, 20, 30, 40, 0.75, GST_CHT_TRACK_STATE_TRACKING, 2 * GST_SECOND);
    GstChtTrackMeta *lost = gst_buffer_add_cht_track_meta(
        buf, 5, nullptr, 100, 50, 8, 10, 0.125, GST_CHT_TRACK_STATE_LOST, 0);
    lost->roi_id = 12;
    gst_app_src_push_buffer(GST_APP_SRC(src), buf);
    gst_app_src_end_of_stream(GST_APP_SRC(src));
    GstSample *sample = gst_app_sink_try_pull_sample(GST_APP_SINK(sink), 10 * GST_SECOND);
    GstBus *bus = gst_element_get_bus(pipeline);
    if (GstMessage *msg = gst_bus_pop_filtered(bus, GST_MESSAGE_ERROR)) {
        GError *err = nullptr;
        gst_message_parse_error(msg, &err, nullptr);
        ADD_FAILURE() << chain << ": " << err->message;
        g_error_free(err);
        gst_message_unref(msg);
    }
    gst_object_unref(bus);
    EXPECT_NE(sample, nullptr) << chain << ": no buffer within 10 s";
    gst_element_set_state(pipeline, GST_STATE_NULL);
    gst_object_unref(src);
    gst_object_unref(sink);
    gst_object_unref(pipeline);
    return sample;
}

void expectBothTargets(GstBuffer *buf, int scale, const std::string &chain)
{
    // Exactly two: a converter that both transforms and copies would leave duplicates.
    ASSERT_EQ(gst_buffer_get_n_cht_track_metas(buf), 2u) << chain;
    const GstChtTrackMeta *a = gst_buffer_get_cht_track_meta(buf, 3);
    const GstChtTrackMeta *b = gst_buffer_get_cht_track_meta(buf, 5);
    ASSERT_NE(a, nullptr) << chain;
    ASSERT_NE(b, nullptr) << chain;
    EXPECT_EQ(boxOf(a), std::make_tuple(10 * scale, 20 * scale, 30 * scale, 40 * scale)) << chain;
    EXPECT_EQ(boxOf(b), std::make_tuple(100 * scale, 50 * scale, 8 * scale, 10 * scale)) << chain;
    EXPECT_STREQ(gst_cht_track_meta_get_label(a), "person") << chain;
    EXPECT_DOUBLE_EQ(a->confidence, 0.75) << chain;
    EXPECT_EQ(a->state, GST_CHT_TRACK_STATE_TRACKING) << chain;
    EXPECT_EQ(a->first_seen, 2 * GST_SECOND) << chain;
    EXPECT_EQ(a->roi_id, -1) << chain;
    EXPECT_DOUBLE_EQ(b->confidence, 0.125) << chain;
    EXPECT_EQ(b->state, GST_CHT_TRACK_STATE_LOST) << chain;
    EXPECT_EQ(b->first_seen, 0u) << chain;
    EXPECT_EQ(b->roi_id, 12) << chain;
}

class TrackMetaPipeline : public testing::TestWithParam<std::tuple<const char *, int>>
{
};

TEST_P(TrackMetaPipeline, SurvivesConverters)
{
    const std::string chain = std::get<0>(GetParam());
    GstSample *sample = throughPipeline(chain);
    ASSERT_NE(sample, nullptr);
    expectBothTargets(gst_sample_get_buffer(sample), std::get<1>(GetParam()), chain);
    gst_sample_unref(sample);
}

INSTANTIATE_TEST_SUITE_P(Converters, TrackMetaPipeline,
    testing::Values(std::make_tuple("videoconvert ! video/x-raw,format=I420", 1),
        std::make_tuple("videoconvert ! video/x-raw,format=NV12 ! videoscale ! "
                        "video/x-raw,width=640,height=480",
            2),
        std::make_tuple(
            "videoconvert ! videoscale ! video/x-raw,format=BGRx,width=640,height=480", 2),
        std::make_tuple("videoconvertscale ! video/x-raw,format=I420,width=640,height=480", 2),
        std::make_tuple("queue ! videoconvert ! videoscale", 1)));

} // namespace

int main(int argc, char **argv)
{
    testing::InitGoogleTest(&argc, argv);
    testing::AddGlobalTestEnvironment(new GstEnvironment);
    return RUN_ALL_TESTS();
}
