// SPDX-License-Identifier: LGPL-2.1-or-later
// tileservo with real parts: a pseudo-terminal (openpty) read on its master side, a FIFO, a
// device that does not exist and one that vanishes and returns.
#include <gst/video/gstvideometa.h>

#include <fcntl.h>
#include <pty.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "colorhisttrack/boxlist.h"
#include "colorhisttrack/tiles.h"
#include "gsttest.h"
#include "gsttileservo.h"

using namespace gsttest;
using cht::Box;

namespace
{

struct Pty {
    int master = -1;
    int slave = -1;
    std::string name;
    Pty()
    {
        char buf[128];
        if (openpty(&master, &slave, buf, nullptr, nullptr) == 0) {
            name = buf;
            fcntl(master, F_SETFL, fcntl(master, F_GETFL) | O_NONBLOCK);
        }
    }
    ~Pty() { closeAll(); }
    void closeAll()
    {
        if (master >= 0)
            close(master);
        if (slave >= 0)
            close(slave);
        master = slave = -1;
    }
    std::vector<std::uint8_t> read()
    {
        std::vector<std::uint8_t> out;
        std::uint8_t buf[4096];
        for (int tries = 0; tries < 50; ++tries) {
            const ssize_t n = ::read(master, buf, sizeof buf);
            if (n > 0) {
                out.insert(out.end(), buf, buf + n);
                tries = 0;
            } else {
                g_usleep(2000);
            }
            if (n <= 0 && !out.empty())
                break;
        }
        return out;
    }
};

GstBuffer *roiBuffer(const std::vector<std::pair<int, Box>> &rois, int n)
{
    GstBuffer *buf = gst_buffer_new_allocate(nullptr, 16, nullptr);
    for (const auto &[id, b] : rois) {
        GstVideoRegionOfInterestMeta *m = gst_buffer_add_video_region_of_interest_meta(
            buf, "object", b.x, b.y, b.width, b.height);
        m->id = id;
    }
    GST_BUFFER_PTS(buf) = gst_util_uint64_scale(n, GST_SECOND, 50);
    return buf;
}

GstHarness *servoHarness(const std::string &props)
{
    GstHarness *h = gst_harness_new_parse(("tileservo " + props).c_str());
    gst_harness_set_src_caps_str(h, capsString(cht::PixelFormat::I420, 360, 288, 50).c_str());
    return h;
}

GstElement *servoOf(GstHarness *h)
{
    GstIterator *it = gst_bin_iterate_sinks(GST_BIN(h->element));
    GValue v = G_VALUE_INIT;
    GstElement *e = nullptr;
    if (gst_iterator_next(it, &v) == GST_ITERATOR_OK) {
        e = GST_ELEMENT(g_value_dup_object(&v));
        g_value_unset(&v);
    }
    gst_iterator_free(it);
    return e;
}

} // namespace

class PtyRates : public testing::TestWithParam<guint>
{
};

TEST_P(PtyRates, ExactByteStreamForGroundTruth)
{
    Pty pty;
    ASSERT_GE(pty.master, 0);
    const guint rate = GetParam();
    GstHarness *h = servoHarness("device=" + pty.name + " baud-rate=" + std::to_string(rate));
    // The slave is now raw 8N1 at the rate.
    termios tio{};
    ASSERT_EQ(tcgetattr(pty.slave, &tio), 0);
    EXPECT_EQ(cfgetospeed(&tio), rate == 9600 ? B9600 : B115200);
    EXPECT_EQ(tio.c_cflag & CSIZE, static_cast<tcflag_t>(CS8));
    EXPECT_FALSE(tio.c_cflag & PARENB);
    EXPECT_FALSE(tio.c_cflag & CSTOPB);
    EXPECT_FALSE(tio.c_oflag & OPOST);

    cht::synth::SequenceSpec spec = cht::synth::defaultScene(360, 288, 100, 1, 9);
    spec.targets[0].vx = 5.0;
    spec.targets[0].vy = 4.0;
    cht::synth::SequenceGenerator gen(spec);
    std::vector<std::uint8_t> expected;
    const cht::ServoConfig config;
    for (int n = 0; n < 100; ++n) {
        const Box b = gen.truth(0, n);
        expected.push_back(cht::tileByte(
            cht::tileOf(b.x + b.width / 2.0, b.y + b.height / 2.0, 360, 288, config.grid), config));
        ASSERT_EQ(gst_harness_push(h, roiBuffer({{1, b}}, n)), GST_FLOW_OK);
    }
    EXPECT_EQ(pty.read(), expected);
    // The sequence visits many tiles, not one.
    std::sort(expected.begin(), expected.end());
    EXPECT_GT(std::unique(expected.begin(), expected.end()) - expected.begin(), 10);
    GstElement *servo = servoOf(h);
    guint64 written = 0, dropped = 0;
    g_object_get(servo, "bytes-written", &written, "bytes-dropped", &dropped, nullptr);
    EXPECT_EQ(written, 100u);
    EXPECT_EQ(dropped, 0u);
    gst_object_unref(servo);
    gst_harness_teardown(h);
}

INSTANTIATE_TEST_SUITE_P(Baud, PtyRates, testing::Values(9600u, 115200u));

TEST(TileServo, ChoosesTheTargetAndSendsTheLostByte)
{
    Pty pty;
    GstHarness *h = servoHarness("device=" + pty.name + " target-id=2 post-messages=true");
    GstElement *servo = servoOf(h);
    BusWatch bus(servo);
    const Box left{0, 130, 20, 20}, right{340, 130, 20, 20};
    gst_harness_push(h, roiBuffer({{1, left}, {2, right}}, 0)); // id 2: far right, middle row
    gst_harness_push(h, roiBuffer({{1, left}}, 1)); // id 2 absent: centre byte
    g_object_set(servo, "target-id", 0u, nullptr);
    gst_harness_push(h, roiBuffer({{2, right}, {1, left}}, 2)); // lowest id: 1, far left
    gint tx = 0, ty = 0, last = 0;
    g_object_get(servo, "last-tile-x", &tx, "last-tile-y", &ty, "last-byte", &last, nullptr);
    EXPECT_EQ(tx, 0);
    EXPECT_EQ(ty, 7);
    EXPECT_EQ(last, 0x09);
    g_object_set(servo, "lost-action", GST_TILE_SERVO_LOST_VALUE, "lost-value", 0xAAu, nullptr);
    gst_harness_push(h, roiBuffer({}, 3));
    g_object_set(servo, "lost-action", 2 /* nothing */, nullptr);
    gst_harness_push(h, roiBuffer({}, 4));
    g_object_set(servo, "encoding", 2 /* offset */, "invert-x", TRUE, "lost-action", 0, nullptr);
    gst_harness_push(h, roiBuffer({{1, left}}, 5)); // column 0 -> -7, inverted +7 -> 14; row 7
    gst_harness_push(h, roiBuffer({}, 6)); // centre in offset encoding
    EXPECT_EQ(pty.read(), (std::vector<std::uint8_t>{0x07, 0x00, 0x09, 0xAA, 0x7E, 0x77}));
    // One tileservo message per byte written, with the byte and the tile.
    std::vector<int> posted;
    for (GstMessage *m : bus.drain()) {
        const GstStructure *st = gst_message_get_structure(m);
        if (st && gst_structure_has_name(st, "tileservo")) {
            int b = -1;
            gst_structure_get_int(st, "byte", &b);
            posted.push_back(b);
        }
        gst_message_unref(m);
    }
    EXPECT_EQ(posted, (std::vector<int>{0x07, 0x00, 0x09, 0xAA, 0x7E, 0x77}));
    g_object_get(servo, "last-tile-x", &tx, nullptr);
    EXPECT_EQ(tx, -1); // no target in the last frame
    gst_object_unref(servo);
    gst_harness_teardown(h);
}

TEST(TileServo, MissingDeviceIsAClearError)
{
    GstElement *servo = gst_element_factory_make("tileservo", nullptr);
    ASSERT_NE(servo, nullptr);
    g_object_set(servo, "device", "/nonexistent/ttyUSB7", nullptr);
    BusWatch bus(servo);
    EXPECT_EQ(gst_element_set_state(servo, GST_STATE_PAUSED), GST_STATE_CHANGE_FAILURE);
    bool found = false;
    for (GstMessage *m : bus.drain()) {
        if (GST_MESSAGE_TYPE(m) == GST_MESSAGE_ERROR) {
            GError *err = nullptr;
            gchar *debug = nullptr;
            gst_message_parse_error(m, &err, &debug);
            if (std::string(err->message).find("/nonexistent/ttyUSB7") != std::string::npos
                && std::string(debug).find("No such file") != std::string::npos)
                found = true;
            g_error_free(err);
            g_free(debug);
        }
        gst_message_unref(m);
    }
    EXPECT_TRUE(found);
    gst_element_set_state(servo, GST_STATE_NULL);
    gst_object_unref(servo);
}

TEST(TileServo, RefusesNonStandardBaudRate)
{
    GstElement *servo = gst_element_factory_make("tileservo", nullptr);
    BusWatch bus(servo);
    g_object_set(servo, "baud-rate", 12345u, nullptr);
    guint rate = 0;
    g_object_get(servo, "baud-rate", &rate, nullptr);
    EXPECT_EQ(rate, 115200u);
    EXPECT_EQ(bus.warningsContaining("12345"), 1);
    gst_object_unref(servo);
}

// Defect: gst-launch sets properties before the element has a bus, so the refusal was
// silent. It is now warned about when the element starts.
TEST(TileServo, BaudRateRefusedBeforeThereIsABusWarnsAtStart)
{
    const std::string file
        = (std::filesystem::temp_directory_path() / ("tileservo-baud-" + std::to_string(getpid())))
              .string();
    std::fclose(std::fopen(file.c_str(), "w")); // a plain file stands in for the device
    GstElement *servo = gst_element_factory_make("tileservo", nullptr);
    g_object_set(servo, "baud-rate", 12345u, "device", file.c_str(), nullptr); // no bus yet
    BusWatch bus(servo);
    EXPECT_EQ(bus.warningsContaining("12345"), 0);
    ASSERT_NE(gst_element_set_state(servo, GST_STATE_PAUSED), GST_STATE_CHANGE_FAILURE);
    EXPECT_EQ(
        bus.warningsContaining("baud-rate 12345 refused: not a standard rate; keeping 115200"), 1);
    gst_element_set_state(servo, GST_STATE_NULL);
    gst_object_unref(servo);
    std::filesystem::remove(file);
}

TEST(TileServo, VanishedDeviceWarnsAndIsReopened)
{
    // A udev-style symlink names the device; the "adapter" is pulled (the pty closes) and a
    // new one appears under the same name.
    const std::filesystem::path dir
        = std::filesystem::temp_directory_path() / ("tileservo-" + std::to_string(getpid()));
    std::filesystem::create_directories(dir);
    const std::filesystem::path link = dir / "ttyUSB0";
    std::filesystem::remove(link);
    auto first = std::make_unique<Pty>();
    std::filesystem::create_symlink(first->name, link);
    GstHarness *h = servoHarness("device=" + link.string());
    GstElement *servo = servoOf(h);
    BusWatch bus(servo);
    const Box centre{170, 134, 20, 20};
    for (int n = 0; n < 3; ++n)
        EXPECT_EQ(gst_harness_push(h, roiBuffer({{1, centre}}, n)), GST_FLOW_OK);
    EXPECT_EQ(first->read().size(), 3u);

    // Pulled: the writes fail, one warning, the stream goes on.
    first.reset();
    std::filesystem::remove(link);
    for (int n = 3; n < 8; ++n)
        EXPECT_EQ(gst_harness_push(h, roiBuffer({{1, centre}}, n)), GST_FLOW_OK);
    EXPECT_EQ(bus.warningsContaining("vanished"), 1);

    // Plugged in again: the element finds it within its reopen interval.
    Pty second;
    std::filesystem::create_symlink(second.name, link);
    g_usleep(250 * 1000);
    for (int n = 8; n < 12; ++n)
        EXPECT_EQ(gst_harness_push(h, roiBuffer({{1, centre}}, n)), GST_FLOW_OK);
    EXPECT_EQ(second.read(), std::vector<std::uint8_t>(4, 0x00));
    guint64 written = 0, dropped = 0;
    g_object_get(servo, "bytes-written", &written, "bytes-dropped", &dropped, nullptr);
    EXPECT_EQ(written, 7u);
    EXPECT_EQ(dropped, 5u);
    gst_object_unref(servo);
    gst_harness_teardown(h);
    std::filesystem::remove_all(dir);
}

// /dev/full opens every time and fails every write (ENOSPC). Defect: one "vanished ...
// reopening" warning per reopen interval (14 in 3 s); now the first, then at most one per
// interval of warnings saying how many failures it stands for, and no "is back" before a write
// works.
TEST(TileServo, DeviceThatKeepsFailingWarnsOnceNotEveryReopen)
{
    GstHarness *h = servoHarness("device=/dev/full");
    GstElement *servo = servoOf(h);
    BusWatch bus(servo);
    const Box centre{170, 134, 20, 20};
    for (int n = 0; n < 8; ++n) {
        EXPECT_EQ(gst_harness_push(h, roiBuffer({{1, centre}}, n)), GST_FLOW_OK);
        g_usleep(210 * 1000); // past the 200 ms reopen interval: every push reopens
    }
    int vanished = 0, back = 0;
    for (GstMessage *m : bus.drain()) {
        GError *err = nullptr;
        gchar *debug = nullptr;
        if (GST_MESSAGE_TYPE(m) == GST_MESSAGE_WARNING)
            gst_message_parse_warning(m, &err, &debug);
        else if (GST_MESSAGE_TYPE(m) == GST_MESSAGE_INFO)
            gst_message_parse_info(m, &err, &debug);
        if (err) {
            vanished += std::string(err->message).find("vanished") != std::string::npos;
            back += std::string(err->message).find("is back") != std::string::npos;
            g_error_free(err);
            g_free(debug);
        }
        gst_message_unref(m);
    }
    EXPECT_EQ(vanished, 1);
    EXPECT_EQ(back, 0);
    guint64 written = 0, dropped = 0;
    g_object_get(servo, "bytes-written", &written, "bytes-dropped", &dropped, nullptr);
    EXPECT_EQ(written, 0u);
    EXPECT_EQ(dropped, 8u);
    gst_object_unref(servo);
    gst_harness_teardown(h);
}

TEST(TileServo, FullLineDropsAndCountsInsteadOfBlocking)
{
    const std::string fifo
        = (std::filesystem::temp_directory_path() / ("tileservo-fifo-" + std::to_string(getpid())))
              .string();
    ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
    const int reader = open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
    ASSERT_GE(reader, 0);
    fcntl(reader, F_SETPIPE_SZ, 4096); // a small line: 4096 bytes fill it
    GstHarness *h = servoHarness("device=" + fifo);
    GstElement *servo = servoOf(h);
    for (int n = 0; n < 5000; ++n)
        ASSERT_EQ(gst_harness_push(h, roiBuffer({{1, Box{0, 0, 10, 10}}}, n)), GST_FLOW_OK);
    guint64 written = 0, dropped = 0;
    g_object_get(servo, "bytes-written", &written, "bytes-dropped", &dropped, nullptr);
    EXPECT_EQ(written + dropped, 5000u);
    EXPECT_GT(dropped, 0u);
    EXPECT_LE(written, 4096u);
    // The reader leaves: EPIPE, not SIGPIPE; a warning and the stream goes on.
    BusWatch bus(servo);
    close(reader);
    EXPECT_EQ(gst_harness_push(h, roiBuffer({{1, Box{0, 0, 10, 10}}}, 5000)), GST_FLOW_OK);
    EXPECT_EQ(bus.warningsContaining("vanished"), 1);
    gst_object_unref(servo);
    gst_harness_teardown(h);
    unlink(fifo.c_str());
}

int main(int argc, char **argv)
{
    testing::InitGoogleTest(&argc, argv);
    testing::AddGlobalTestEnvironment(new GstEnvironment);
    return RUN_ALL_TESTS();
}
