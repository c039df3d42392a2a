// SPDX-License-Identifier: LGPL-2.1-or-later
// chtmetapublish in a GstHarness: the exact JSON line for known metas (tracking meta, ROI meta,
// neither), to a file and over real UDP on loopback, and every bad output refused by name.
#include <fcntl.h>
#include <gio/gio.h>
#include <gst/check/gstharness.h>
#include <gst/gst.h>
#include <gst/video/gstvideometa.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "gstchttrackmeta.h"

namespace
{

class GstEnvironment : public testing::Environment
{
public:
    void SetUp() override { gst_init(nullptr, nullptr); }
};

std::string tempPath(const std::string &name)
{
    return (std::filesystem::temp_directory_path()
        / ("cht-publish-" + std::to_string(getpid()) + "-" + name))
        .string();
}

std::vector<std::string> readLines(const std::string &path)
{
    std::ifstream in(path);
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);)
        lines.push_back(line);
    return lines;
}

GstBuffer *frame(GstClockTime pts)
{
    GstBuffer *buf = gst_buffer_new_allocate(nullptr, 320 * 240 * 3, nullptr);
    GST_BUFFER_PTS(buf) = pts;
    GST_BUFFER_DURATION(buf) = 40 * GST_MSECOND;
    return buf;
}

GstHarness *publisher(const std::string &description)
{
    GstHarness *h = gst_harness_new_parse(description.c_str());
    gst_harness_set_src_caps_str(h, "video/x-raw,format=RGB,width=320,height=240,framerate=25/1");
    return h;
}

// The line of a frame at 40 ms (the harness's default segment: running time = PTS).
const char *kTrackLine = "{\"frame\":0,\"pts\":40000000,\"running_time\":40000000,"
                         "\"stream_time\":40000000,\"width\":320,\"height\":240,\"source\":"
                         "\"track\",\"targets\":["
                         "{\"id\":3,\"label\":\"per\\\"son\\\\\",\"box\":{\"x\":32,\"y\":24,"
                         "\"width\":64,\"height\":48},\"box_normalized\":{\"x\":0.100000,\"y\":"
                         "0.100000,\"width\":0.200000,\"height\":0.200000},\"confidence\":"
                         "0.750000,\"state\":\"tracking\",\"first_seen\":2000000000,\"roi_id\":"
                         "null},"
                         "{\"id\":5,\"label\":null,\"box\":{\"x\":-16,\"y\":0,\"width\":8,"
                         "\"height\":240},\"box_normalized\":{\"x\":-0.050000,\"y\":0.000000,"
                         "\"width\":0.025000,\"height\":1.000000},\"confidence\":0.125000,"
                         "\"state\":\"lost\",\"first_seen\":null,\"roi_id\":12}]}";

GstBuffer *frameWithTracks()
{
    GstBuffer *buf = frame(40 * GST_MSECOND);
    gst_buffer_add_cht_track_meta(
        buf, 3, "per\"son\\", 32, 24, 64, 48, 0.75, GST_CHT_TRACK_STATE_TRACKING, 2 * GST_SECOND);
    GstChtTrackMeta *lost = gst_buffer_add_cht_track_meta(
        buf, 5, nullptr, -16, 0, 8, 240, 0.125, GST_CHT_TRACK_STATE_LOST, GST_CLOCK_TIME_NONE);
    lost->roi_id = 12;
    // ROI meta on the same buffer is ignored: the tracking meta is the richer source.
    gst_buffer_add_video_region_of_interest_meta(buf, "object", 1, 2, 3, 4);
    return buf;
}

TEST(ChtMetaPublish, TrackMetaToFileExactly)
{
    const std::string path = tempPath("track.jsonl");
    GstHarness *h = publisher("chtmetapublish method=file location=" + path);
    GstBuffer *out = gst_harness_push_and_pull(h, frameWithTracks());
    ASSERT_NE(out, nullptr);
    EXPECT_EQ(gst_buffer_get_n_cht_track_metas(out), 2u); // passed through untouched
    gst_buffer_unref(out);
    // A frame without any meta still gets its line, with no targets; no PTS gives nulls.
    GstBuffer *empty = frame(GST_CLOCK_TIME_NONE);
    gst_buffer_unref(gst_harness_push_and_pull(h, empty));
    guint64 published = 0;
    GstElement *e = gst_harness_find_element(h, "chtmetapublish");
    g_object_get(e, "frames-published", &published, nullptr);
    gst_object_unref(e);
    EXPECT_EQ(published, 2u);
    gst_harness_teardown(h);

    const auto lines = readLines(path);
    ASSERT_EQ(lines.size(), 2u);
    EXPECT_EQ(lines[0], kTrackLine);
    EXPECT_EQ(lines[1],
        "{\"frame\":1,\"pts\":null,\"running_time\":null,\"stream_time\":null,\"width\":320,"
        "\"height\":240,\"source\":\"none\",\"targets\":[]}");
    std::filesystem::remove(path);
}

TEST(ChtMetaPublish, RoiMetaWhenThereIsNoTrackMeta)
{
    const std::string path = tempPath("roi.jsonl");
    GstHarness *h = publisher("chtmetapublish method=file location=" + path);
    GstBuffer *buf = frame(80 * GST_MSECOND);
    // colorhisttrack's own ROI meta carries its confidence; another tracker's has none.
    GstVideoRegionOfInterestMeta *ours
        = gst_buffer_add_video_region_of_interest_meta(buf, "object", 160, 120, 32, 24);
    ours->id = 1;
    gst_video_region_of_interest_meta_add_param(
        ours, gst_structure_new("colorhisttrack", "confidence", G_TYPE_DOUBLE, 0.5, nullptr));
    GstVideoRegionOfInterestMeta *theirs
        = gst_buffer_add_video_region_of_interest_meta(buf, "car", 0, 0, 320, 240);
    theirs->id = 0;
    gst_buffer_unref(gst_harness_push_and_pull(h, buf));
    gst_harness_teardown(h);
    const auto lines = readLines(path);
    ASSERT_EQ(lines.size(), 1u);
    EXPECT_EQ(lines[0],
        "{\"frame\":0,\"pts\":80000000,\"running_time\":80000000,\"stream_time\":80000000,"
        "\"width\":320,\"height\":240,\"source\":\"roi\",\"targets\":["
        "{\"id\":1,\"label\":\"object\",\"box\":{\"x\":160,\"y\":120,\"width\":32,\"height\":24},"
        "\"box_normalized\":{\"x\":0.500000,\"y\":0.500000,\"width\":0.100000,\"height\":"
        "0.100000},\"confidence\":0.500000,\"state\":\"tracking\",\"first_seen\":null,"
        "\"roi_id\":1},"
        "{\"id\":0,\"label\":\"car\",\"box\":{\"x\":0,\"y\":0,\"width\":320,\"height\":240},"
        "\"box_normalized\":{\"x\":0.000000,\"y\":0.000000,\"width\":1.000000,\"height\":"
        "1.000000},\"confidence\":null,\"state\":null,\"first_seen\":null,\"roi_id\":0}]}");
    std::filesystem::remove(path);
}

TEST(ChtMetaPublish, GvaLayoutExactly)
{
    // DL Streamer gvametaconvert's frame: the tracked target only (the lost one has no box to
    // show), corners normalised, the track id as "id"; no PTS: no timestamp; no targets: no
    // "objects". ROI meta without tracking meta: the id from DL Streamer's object_id parameter.
    const std::string path = tempPath("gva.jsonl");
    GstHarness *h
        = publisher("chtmetapublish format=gva source=rtsp://cam/1 method=file location=" + path);
    gst_buffer_unref(gst_harness_push_and_pull(h, frameWithTracks()));
    gst_buffer_unref(gst_harness_push_and_pull(h, frame(GST_CLOCK_TIME_NONE)));
    GstBuffer *buf = frame(80 * GST_MSECOND);
    GstVideoRegionOfInterestMeta *roi
        = gst_buffer_add_video_region_of_interest_meta(buf, "car", 160, 120, 32, 24);
    roi->id = 4;
    gst_video_region_of_interest_meta_add_param(
        roi, gst_structure_new("object_id", "id", G_TYPE_INT, 9, nullptr));
    gst_video_region_of_interest_meta_add_param(
        roi, gst_structure_new("detection", "confidence", G_TYPE_DOUBLE, 0.25, nullptr));
    gst_buffer_unref(gst_harness_push_and_pull(h, buf));
    gst_harness_teardown(h);
    const auto lines = readLines(path);
    ASSERT_EQ(lines.size(), 3u);
    EXPECT_EQ(lines[0],
        "{\"resolution\":{\"width\":320,\"height\":240},\"source\":\"rtsp://cam/1\","
        "\"timestamp\":40000000,\"objects\":[{\"x\":32,\"y\":24,\"w\":64,\"h\":48,"
        "\"region_id\":3,\"id\":3,\"roi_type\":\"per\\\"son\\\\\",\"detection\":{"
        "\"bounding_box\":{\"x_min\":0.100000,\"x_max\":0.300000,\"y_min\":0.100000,"
        "\"y_max\":0.300000},\"confidence\":0.750000,\"label\":\"per\\\"son\\\\\"}}]}");
    EXPECT_EQ(
        lines[1], "{\"resolution\":{\"width\":320,\"height\":240},\"source\":\"rtsp://cam/1\"}");
    EXPECT_EQ(lines[2],
        "{\"resolution\":{\"width\":320,\"height\":240},\"source\":\"rtsp://cam/1\","
        "\"timestamp\":80000000,\"objects\":[{\"x\":160,\"y\":120,\"w\":32,\"h\":24,"
        "\"region_id\":4,\"id\":9,\"roi_type\":\"car\",\"detection\":{\"bounding_box\":{"
        "\"x_min\":0.500000,\"x_max\":0.600000,\"y_min\":0.500000,\"y_max\":0.600000},"
        "\"confidence\":0.250000,\"label\":\"car\"}}]}");
    std::filesystem::remove(path);
}

TEST(ChtMetaPublish, RunningTimeFollowsTheSegment)
{
    const std::string path = tempPath("segment.jsonl");
    GstHarness *h = publisher("chtmetapublish method=file location=" + path);
    GstSegment segment;
    gst_segment_init(&segment, GST_FORMAT_TIME);
    segment.start = GST_SECOND; // a seek to 1 s: running time starts again at 0
    segment.time = GST_SECOND;
    ASSERT_TRUE(gst_harness_push_event(h, gst_event_new_segment(&segment)));
    gst_buffer_unref(gst_harness_push_and_pull(h, frame(GST_SECOND + 40 * GST_MSECOND)));
    gst_harness_teardown(h);
    const auto lines = readLines(path);
    ASSERT_EQ(lines.size(), 1u);
    EXPECT_NE(lines[0].find("\"pts\":1040000000,\"running_time\":40000000,\"stream_time\":"
                            "1040000000,"),
        std::string::npos)
        << lines[0];
    std::filesystem::remove(path);
}

TEST(ChtMetaPublish, UdpDatagramPerFrame)
{
    GError *error = nullptr;
    GSocket *receiver
        = g_socket_new(G_SOCKET_FAMILY_IPV4, G_SOCKET_TYPE_DATAGRAM, G_SOCKET_PROTOCOL_UDP, &error);
    ASSERT_NE(receiver, nullptr);
    GInetAddress *loopback = g_inet_address_new_loopback(G_SOCKET_FAMILY_IPV4);
    GSocketAddress *any = g_inet_socket_address_new(loopback, 0);
    ASSERT_TRUE(g_socket_bind(receiver, any, TRUE, &error)) << error->message;
    GSocketAddress *bound = g_socket_get_local_address(receiver, &error);
    const guint16 port = g_inet_socket_address_get_port(G_INET_SOCKET_ADDRESS(bound));
    g_socket_set_timeout(receiver, 5);

    GstHarness *h
        = publisher("chtmetapublish method=udp host=127.0.0.1 port=" + std::to_string(port));
    gst_buffer_unref(gst_harness_push_and_pull(h, frameWithTracks()));
    gst_buffer_unref(gst_harness_push_and_pull(h, frameWithTracks()));
    std::vector<std::string> got;
    for (int i = 0; i < 2; ++i) {
        char data[65536];
        const gssize n = g_socket_receive(receiver, data, sizeof data, nullptr, &error);
        ASSERT_GT(n, 0) << (error ? error->message : "");
        got.emplace_back(data, static_cast<size_t>(n));
    }
    EXPECT_EQ(got[0], std::string(kTrackLine) + "\n");
    EXPECT_NE(got[1].find("{\"frame\":1,"), std::string::npos);
    guint64 dropped = 1;
    GstElement *e = gst_harness_find_element(h, "chtmetapublish");
    g_object_get(e, "frames-dropped", &dropped, nullptr);
    gst_object_unref(e);
    EXPECT_EQ(dropped, 0u);
    gst_harness_teardown(h);
    g_object_unref(bound);
    g_object_unref(any);
    g_object_unref(loopback);
    g_object_unref(receiver);
}

// Starts chtmetapublish alone in a pipeline; returns the error message's text and debug.
std::string startFails(const std::string &properties, GQuark domain, gint code)
{
    const std::string launch = "chtmetapublish " + properties;
    GError *error = nullptr;
    GstElement *pipeline = gst_pipeline_new(nullptr);
    GstElement *element = gst_parse_launch(launch.c_str(), &error);
    EXPECT_EQ(error, nullptr);
    gst_bin_add(GST_BIN(pipeline), element);
    EXPECT_EQ(gst_element_set_state(pipeline, GST_STATE_PAUSED), GST_STATE_CHANGE_FAILURE)
        << properties;
    GstBus *bus = gst_element_get_bus(pipeline);
    GstMessage *msg = gst_bus_timed_pop_filtered(bus, 5 * GST_SECOND, GST_MESSAGE_ERROR);
    std::string text;
    if (msg) {
        GError *err = nullptr;
        gchar *debug = nullptr;
        gst_message_parse_error(msg, &err, &debug);
        EXPECT_TRUE(g_error_matches(err, domain, code)) << err->message;
        text = std::string(err->message) + " / " + (debug ? debug : "");
        g_error_free(err);
        g_free(debug);
        gst_message_unref(msg);
    } else {
        ADD_FAILURE() << properties << ": no error message";
    }
    gst_object_unref(bus);
    gst_element_set_state(pipeline, GST_STATE_NULL);
    gst_object_unref(pipeline);
    return text;
}

TEST(ChtMetaPublish, BadOutputsAreRefusedByName)
{
    std::string text = startFails("method=file location=/nonexistent-dir/out.jsonl",
        GST_RESOURCE_ERROR, GST_RESOURCE_ERROR_OPEN_WRITE);
    EXPECT_NE(text.find("\"/nonexistent-dir/out.jsonl\""), std::string::npos) << text;
    EXPECT_NE(text.find("No such file or directory"), std::string::npos) << text;

    text = startFails("method=file", GST_RESOURCE_ERROR, GST_RESOURCE_ERROR_NOT_FOUND);
    EXPECT_NE(text.find("location"), std::string::npos) << text;

    text = startFails("method=udp", GST_RESOURCE_ERROR, GST_RESOURCE_ERROR_SETTINGS);
    EXPECT_NE(text.find("port"), std::string::npos) << text;

    text = startFails("method=udp host=no-such-host.invalid port=5000", GST_RESOURCE_ERROR,
        GST_RESOURCE_ERROR_NOT_FOUND);
    EXPECT_NE(text.find("no-such-host.invalid"), std::string::npos) << text;
}

TEST(ChtMetaPublish, OutOfRangePortIsRejectedAndTheStartFails)
{
    GstElement *e = gst_element_factory_make("chtmetapublish", nullptr);
    ASSERT_NE(e, nullptr);
    GParamSpec *spec = g_object_class_find_property(G_OBJECT_GET_CLASS(e), "port");
    GValue v = G_VALUE_INIT;
    g_value_init(&v, G_TYPE_INT);
    g_value_set_int(&v, 70000);
    EXPECT_TRUE(g_param_value_validate(spec, &v)); // GObject refuses (and warns about) it
    g_value_unset(&v);
    gint port = -1;
    g_object_get(e, "port", &port, nullptr);
    EXPECT_EQ(port, 0); // still not set, so method=udp fails to start (see above)
    gst_object_unref(e);
}

TEST(ChtMetaPublish, WriteFailureIsAnError)
{
    // /dev/full opens but every write fails with ENOSPC.
    GstHarness *h = publisher("chtmetapublish method=file location=/dev/full");
    GstBus *bus = gst_bus_new();
    gst_element_set_bus(h->element, bus);
    EXPECT_EQ(gst_harness_push(h, frameWithTracks()), GST_FLOW_ERROR);
    GstMessage *msg = gst_bus_pop_filtered(bus, GST_MESSAGE_ERROR);
    ASSERT_NE(msg, nullptr);
    GError *err = nullptr;
    gchar *debug = nullptr;
    gst_message_parse_error(msg, &err, &debug);
    EXPECT_TRUE(g_error_matches(err, GST_RESOURCE_ERROR, GST_RESOURCE_ERROR_WRITE));
    EXPECT_NE(std::string(err->message).find("/dev/full"), std::string::npos) << err->message;
    EXPECT_NE(std::string(debug).find(g_strerror(ENOSPC)), std::string::npos) << debug;
    g_error_free(err);
    g_free(debug);
    gst_message_unref(msg);
    gst_harness_teardown(h);
    gst_object_unref(bus);
}

// Defect: fopen() of a FIFO with no reader blocks until one comes, so start() and the
// application's set_state never returned. The watchdog opens a reader after 5 s to unblock a
// hanging open, so the test fails instead of hanging.
TEST(ChtMetaPublish, FifoWithoutReaderFailsTheStartAtOnce)
{
    const std::string fifo = tempPath("fifo");
    ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
    std::mutex mutex;
    std::condition_variable done;
    bool finished = false;
    std::atomic<bool> rescued{false};
    int rescuer = -1;
    std::thread watchdog([&] {
        std::unique_lock<std::mutex> lock(mutex);
        if (!done.wait_for(lock, std::chrono::seconds(5), [&] { return finished; })) {
            rescued = true;
            rescuer = open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
        }
    });
    const auto t0 = std::chrono::steady_clock::now();
    const std::string text = startFails(
        "method=file location=" + fifo, GST_RESOURCE_ERROR, GST_RESOURCE_ERROR_OPEN_WRITE);
    const double seconds
        = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    {
        std::lock_guard<std::mutex> lock(mutex);
        finished = true;
    }
    done.notify_all();
    watchdog.join();
    if (rescuer >= 0)
        close(rescuer);
    EXPECT_FALSE(rescued) << "start() blocked in open() until the watchdog opened a reader";
    EXPECT_LT(seconds, 2.0);
    EXPECT_NE(text.find("\"" + fifo + "\""), std::string::npos) << text;
    EXPECT_NE(text.find("no reader"), std::string::npos) << text;
    unlink(fifo.c_str());
}

// A FIFO that has a reader gets every line; when the reader leaves, an error, not SIGPIPE.
TEST(ChtMetaPublish, FifoWithAReaderGetsTheLines)
{
    const std::string fifo = tempPath("fifo-read");
    ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
    const int reader = open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
    ASSERT_GE(reader, 0);
    GstHarness *h = publisher("chtmetapublish method=file location=" + fifo);
    EXPECT_EQ(gst_harness_push(h, frameWithTracks()), GST_FLOW_OK);
    char buf[4096];
    const ssize_t n = read(reader, buf, sizeof buf);
    ASSERT_GT(n, 0);
    EXPECT_EQ(std::string(buf, static_cast<std::size_t>(n)), std::string(kTrackLine) + "\n");
    // The reader leaves. Defect: the next write raised SIGPIPE and killed the process; now it
    // is an error naming the file and EPIPE, and the process lives on.
    close(reader);
    GstBus *bus = gst_bus_new();
    gst_element_set_bus(h->element, bus);
    EXPECT_EQ(gst_harness_push(h, frameWithTracks()), GST_FLOW_ERROR);
    GstMessage *msg = gst_bus_pop_filtered(bus, GST_MESSAGE_ERROR);
    ASSERT_NE(msg, nullptr);
    GError *err = nullptr;
    gchar *debug = nullptr;
    gst_message_parse_error(msg, &err, &debug);
    EXPECT_NE(std::string(err->message).find(fifo), std::string::npos) << err->message;
    EXPECT_NE(std::string(debug).find(g_strerror(EPIPE)), std::string::npos) << debug;
    g_error_free(err);
    g_free(debug);
    gst_message_unref(msg);
    gst_harness_teardown(h);
    gst_object_unref(bus);
    unlink(fifo.c_str());
}

// Defect: with fd 1 closed, method=stdout started, and its lines went to whatever the process
// opened next under fd 1 (a socket, the bus's eventfd) with exit status 0.
TEST(ChtMetaPublish, ClosedStdoutFailsTheStart)
{
    GstElement *pipeline = gst_pipeline_new(nullptr);
    GstElement *element = gst_element_factory_make("chtmetapublish", nullptr);
    ASSERT_NE(element, nullptr);
    gst_util_set_object_arg(G_OBJECT(element), "method", "stdout");
    gst_bin_add(GST_BIN(pipeline), element);
    GstBus *bus = gst_element_get_bus(pipeline);
    fflush(stdout);
    const int saved = dup(STDOUT_FILENO);
    ASSERT_GE(saved, 0);
    close(STDOUT_FILENO);
    const GstStateChangeReturn ret = gst_element_set_state(pipeline, GST_STATE_PAUSED);
    // Nothing may print before fd 1 is back: gtest writes its failures there.
    dup2(saved, STDOUT_FILENO);
    close(saved);
    EXPECT_EQ(ret, GST_STATE_CHANGE_FAILURE);
    GstMessage *msg = gst_bus_timed_pop_filtered(bus, 5 * GST_SECOND, GST_MESSAGE_ERROR);
    ASSERT_NE(msg, nullptr);
    GError *err = nullptr;
    gchar *debug = nullptr;
    gst_message_parse_error(msg, &err, &debug);
    EXPECT_TRUE(g_error_matches(err, GST_RESOURCE_ERROR, GST_RESOURCE_ERROR_OPEN_WRITE))
        << err->message;
    EXPECT_NE(std::string(err->message).find("standard output"), std::string::npos) << err->message;
    EXPECT_NE(std::string(debug ? debug : "").find(g_strerror(EBADF)), std::string::npos) << debug;
    g_error_free(err);
    g_free(debug);
    gst_message_unref(msg);
    gst_object_unref(bus);
    gst_element_set_state(pipeline, GST_STATE_NULL);
    gst_object_unref(pipeline);
}

} // namespace

int main(int argc, char **argv)
{
    testing::InitGoogleTest(&argc, argv);
    testing::AddGlobalTestEnvironment(new GstEnvironment);
    return RUN_ALL_TESTS();
}
