// SPDX-License-Identifier: LGPL-2.1-or-later
// GstHarness tests of mavlinkcamera behind colorhisttrack: a ground station on a loopback UDP
// socket (and a flight controller on a pty) starts, follows, loses and stops the target;
// capability answers, refusals, bad and foreign packets, a ground station that comes back.
#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <pty.h>
#include <sys/socket.h>
#include <unistd.h>

#include <termios.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <tuple>

#include "chtcommand.h"
#include "chtmavlink.h"
#include "chtserial.h"
#include "gsttest.h"

using namespace gsttest;
using cht::Box;
using cht::PixelFormat;
namespace mav = chtmavlink;

namespace
{

constexpr int kW = 320, kH = 240;

// A ground station: a UDP socket on loopback that sends commands and collects frames.
class GroundStation
{
public:
    GroundStation()
    {
        fd_ = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK, 0);
        sockaddr_in a{};
        a.sin_family = AF_INET;
        a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        bind(fd_, reinterpret_cast<sockaddr *>(&a), sizeof a);
        socklen_t l = sizeof a;
        getsockname(fd_, reinterpret_cast<sockaddr *>(&a), &l);
        port = ntohs(a.sin_port);
    }
    ~GroundStation() { close(fd_); }
    void sendRaw(const std::vector<std::uint8_t> &bytes, guint toPort)
    {
        sockaddr_in a{};
        a.sin_family = AF_INET;
        a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        a.sin_port = htons(static_cast<std::uint16_t>(toPort));
        sendto(fd_, bytes.data(), bytes.size(), 0, reinterpret_cast<sockaddr *>(&a), sizeof a);
    }
    void send(std::uint32_t id, const std::vector<std::uint8_t> &payload, guint toPort)
    {
        sendRaw(mav::encodeFrame(seq_++, 255, 190, id, payload), toPort);
    }
    // Waits up to `ms` for a frame that `want` accepts; returns it.
    std::optional<mav::Frame> waitFor(
        const std::function<bool(const mav::Frame &)> &want, int ms = 2000)
    {
        const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
        while (std::chrono::steady_clock::now() < end) {
            pollfd p{fd_, POLLIN, 0};
            poll(&p, 1, 20);
            std::uint8_t buf[2048];
            ssize_t n;
            while ((n = recv(fd_, buf, sizeof buf, 0)) > 0) {
                std::optional<mav::Frame> hit;
                parser_.feedDatagram(buf, static_cast<std::size_t>(n), [&](const mav::Frame &f) {
                    if (!hit && want(f))
                        hit = f;
                });
                if (hit)
                    return hit;
            }
        }
        return std::nullopt;
    }
    std::optional<mav::CommandAck> ack(std::uint16_t command)
    {
        auto f = waitFor([&](const mav::Frame &f) {
            return f.messageId == mav::kMsgCommandAck
                && mav::unpackCommandAck(f.payload).command == command;
        });
        if (!f)
            return std::nullopt;
        return mav::unpackCommandAck(f->payload);
    }
    // The freshest status after `ms` of listening.
    std::optional<mav::CameraTrackingImageStatus> latestStatus(int ms = 120)
    {
        std::optional<mav::CameraTrackingImageStatus> last;
        waitFor(
            [&](const mav::Frame &f) {
                if (f.messageId == mav::kMsgCameraTrackingImageStatus)
                    last = mav::unpackCameraTrackingImageStatus(f.payload);
                return false;
            },
            ms);
        return last;
    }
    void drain() { latestStatus(30); }
    guint port = 0;

private:
    int fd_ = -1;
    std::uint8_t seq_ = 0;
    mav::Parser parser_;
};

mav::CommandLong command(std::uint16_t id, std::initializer_list<float> params)
{
    mav::CommandLong c;
    c.command = id;
    c.targetSystem = 1;
    c.targetComponent = mav::kCompIdCamera;
    int i = 0;
    for (float p : params)
        c.param[i++] = p;
    return c;
}

struct Fixture {
    GstHarness *h = nullptr;
    GstElement *camera = nullptr;
    GstElement *tracker = nullptr;
    guint cameraPort = 0;
    explicit Fixture(const std::string &cameraArgs, bool withTracker = true, bool caps = true)
    {
        const std::string launch
            = std::string(withTracker ? "colorhisttrack name=t search-radius=16 ! " : "")
            + "mavlinkcamera name=m " + cameraArgs;
        h = gst_harness_new_parse(launch.c_str());
        if (caps)
            gst_harness_set_src_caps_str(h, capsString(PixelFormat::RGB, kW, kH).c_str());
        camera = gst_bin_get_by_name(GST_BIN(h->element), "m");
        tracker = withTracker ? gst_bin_get_by_name(GST_BIN(h->element), "t") : nullptr;
        g_object_get(camera, "bound-port", &cameraPort, nullptr);
    }
    ~Fixture()
    {
        gst_object_unref(camera);
        if (tracker)
            gst_object_unref(tracker);
        gst_harness_teardown(h);
    }
    void push(const cht::synth::SequenceGenerator &gen, int n)
    {
        gst_buffer_unref(gst_harness_push_and_pull(h, frameBuffer(gen, n, PixelFormat::RGB)));
    }
    guint64 counter(const char *name)
    {
        guint64 v = 0;
        g_object_get(camera, name, &v, nullptr);
        return v;
    }
};

double overlapNormalised(const mav::CameraTrackingImageStatus &s, const Box &truth)
{
    const Box b{static_cast<int>(std::lround(s.recTopX * kW)),
        static_cast<int>(std::lround(s.recTopY * kH)),
        static_cast<int>(std::lround((s.recBottomX - s.recTopX) * kW)),
        static_cast<int>(std::lround((s.recBottomY - s.recTopY) * kH))};
    return cht::overlap(b, truth);
}

std::string cameraArgsFor(const GroundStation &gcs, const std::string &extra = "")
{
    return "bind-port=0 bind-address=127.0.0.1 remote-host=127.0.0.1 remote-port="
        + std::to_string(gcs.port) + " status-rate=50 " + extra;
}

} // namespace

TEST(MavlinkCamera, TrackRectangleFollowsTheTargetThenCoastsThenStops)
{
    GroundStation gcs;
    Fixture f(cameraArgsFor(gcs, "system-id=1"));
    ASSERT_NE(f.cameraPort, 0u);
    // A heartbeat as a camera arrives without asking.
    auto hb = gcs.waitFor([](const mav::Frame &fr) { return fr.messageId == mav::kMsgHeartbeat; });
    ASSERT_TRUE(hb);
    EXPECT_EQ(hb->systemId, 1);
    EXPECT_EQ(hb->componentId, mav::kCompIdCamera);
    EXPECT_EQ(mav::unpackHeartbeat(hb->payload).type, mav::kTypeCamera);
    // IDLE before anything is tracked.
    auto idle = gcs.latestStatus();
    ASSERT_TRUE(idle);
    EXPECT_EQ(idle->trackingStatus, mav::kTrackingIdle);
    EXPECT_TRUE(std::isnan(idle->recTopX));

    cht::synth::SequenceSpec spec = cht::synth::defaultScene(kW, kH, 60, 1, 5);
    spec.targets[0].vx = 2.0;
    spec.targets[0].vy = 1.0;
    spec.targets[0].occludedFrom = 30;
    spec.targets[0].occludedTo = 60;
    cht::synth::SequenceGenerator gen(spec);
    f.push(gen, 0);
    const Box b = gen.truth(0, 1);
    gcs.send(mav::kMsgCommandLong,
        mav::pack(command(mav::kCmdCameraTrackRectangle,
            {float(b.x) / kW, float(b.y) / kH, float(b.x + b.width) / kW,
                float(b.y + b.height) / kH})),
        f.cameraPort);
    auto ack = gcs.ack(mav::kCmdCameraTrackRectangle);
    ASSERT_TRUE(ack);
    EXPECT_EQ(ack->result, mav::Result::Accepted);
    EXPECT_EQ(ack->targetSystem, 255);
    EXPECT_EQ(ack->targetComponent, 190);
    for (int n = 1; n < 30; ++n) {
        f.push(gen, n);
        if (n % 5 == 0) {
            auto s = gcs.latestStatus();
            ASSERT_TRUE(s);
            EXPECT_EQ(s->trackingStatus, mav::kTrackingActive) << n;
            EXPECT_EQ(s->trackingMode, mav::kTrackingModeRectangle);
            EXPECT_EQ(s->targetData, mav::kTargetDataInStatus);
            EXPECT_GT(overlapNormalised(*s, gen.truth(0, n)), 0.6) << "frame " << n;
        }
    }
    guint count = 0;
    g_object_get(f.tracker, "target-count", &count, nullptr);
    EXPECT_EQ(count, 1u);
    // Occluded: colorhisttrack loses it; the status says COASTING with the last box.
    for (int n = 30; n < 40; ++n)
        f.push(gen, n);
    auto lost = gcs.latestStatus();
    ASSERT_TRUE(lost);
    EXPECT_EQ(lost->trackingStatus, mav::kTrackingCoasting);
    EXPECT_GT(lost->recBottomX, lost->recTopX);

    gcs.send(
        mav::kMsgCommandLong, mav::pack(command(mav::kCmdCameraStopTracking, {})), f.cameraPort);
    ack = gcs.ack(mav::kCmdCameraStopTracking);
    ASSERT_TRUE(ack);
    EXPECT_EQ(ack->result, mav::Result::Accepted);
    gcs.drain();
    auto stopped = gcs.latestStatus();
    ASSERT_TRUE(stopped);
    EXPECT_EQ(stopped->trackingStatus, mav::kTrackingIdle);
    f.push(gen, 40);
    g_object_get(f.tracker, "target-count", &count, nullptr);
    EXPECT_EQ(count, 0u) << "stop removed the target from colorhisttrack";
}

TEST(MavlinkCamera, TrackPointStartsABoxAroundThePointAndReplacesTheTarget)
{
    GroundStation gcs;
    Fixture f(cameraArgsFor(gcs, "point-size=0.125"));
    cht::synth::SequenceGenerator gen(cht::synth::defaultScene(kW, kH, 20, 1, 3));
    f.push(gen, 0);
    gcs.send(mav::kMsgCommandLong, mav::pack(command(mav::kCmdCameraTrackPoint, {0.5f, 0.5f, 0})),
        f.cameraPort);
    auto ack = gcs.ack(mav::kCmdCameraTrackPoint);
    ASSERT_TRUE(ack);
    EXPECT_EQ(ack->result, mav::Result::Accepted);
    f.push(gen, 1);
    auto s = gcs.latestStatus();
    ASSERT_TRUE(s);
    EXPECT_EQ(s->trackingStatus, mav::kTrackingActive);
    EXPECT_EQ(s->trackingMode, mav::kTrackingModePoint);
    // 0.125 of 320 = 40 pixels square, centred on the point.
    EXPECT_NEAR((s->recBottomX - s->recTopX) * kW, 40, 1.5);
    EXPECT_NEAR((s->recBottomY - s->recTopY) * kH, 40, 1.5);
    EXPECT_NEAR(s->pointX, 0.5, 0.01);
    EXPECT_NEAR(s->pointY, 0.5, 0.01);
    // A second track command replaces the first target (one at a time, as MAVLink has it).
    const Box b = gen.truth(0, 2);
    gcs.send(mav::kMsgCommandLong,
        mav::pack(command(mav::kCmdCameraTrackPoint,
            {float(b.x + b.width / 2.0) / kW, float(b.y + b.height / 2.0) / kH, 0.05f})),
        f.cameraPort);
    ack = gcs.ack(mav::kCmdCameraTrackPoint);
    ASSERT_TRUE(ack);
    EXPECT_EQ(ack->result, mav::Result::Accepted);
    f.push(gen, 2);
    f.push(gen, 3);
    guint count = 0;
    g_object_get(f.tracker, "target-count", &count, nullptr);
    EXPECT_EQ(count, 1u);
    s = gcs.latestStatus();
    ASSERT_TRUE(s);
    EXPECT_NEAR((s->recBottomX - s->recTopX) * kW, 32, 1.5) << "radius 0.05 of the width";
}

TEST(MavlinkCamera, AnswersCameraInformationAndRefusesBadCommands)
{
    GroundStation gcs;
    Fixture f(cameraArgsFor(gcs));
    BusWatch bus(f.camera);
    cht::synth::SequenceGenerator gen(cht::synth::defaultScene(kW, kH, 5, 1, 3));
    f.push(gen, 0);

    for (std::uint16_t cmd : {mav::kCmdRequestMessage, mav::kCmdRequestCameraInformation}) {
        gcs.send(mav::kMsgCommandLong,
            mav::pack(command(
                cmd, {cmd == mav::kCmdRequestMessage ? float(mav::kMsgCameraInformation) : 1.0f})),
            f.cameraPort);
        auto ack = gcs.ack(cmd);
        ASSERT_TRUE(ack) << cmd;
        EXPECT_EQ(ack->result, mav::Result::Accepted);
        auto info = gcs.waitFor(
            [](const mav::Frame &fr) { return fr.messageId == mav::kMsgCameraInformation; });
        ASSERT_TRUE(info) << cmd;
        const mav::CameraInformation ci = mav::unpackCameraInformation(info->payload);
        EXPECT_EQ(ci.flags & (mav::kCapTrackingPoint | mav::kCapTrackingRectangle),
            mav::kCapTrackingPoint | mav::kCapTrackingRectangle);
        EXPECT_EQ(ci.resolutionH, kW);
        EXPECT_EQ(ci.resolutionV, kH);
        EXPECT_EQ(ci.vendorName, "colorhisttrack");
    }
    const std::vector<std::pair<mav::CommandLong, mav::Result>> refusals = {
        {command(mav::kCmdCameraTrackRectangle, {0.5f, 0.5f, 0.4f, 0.9f}), mav::Result::Denied},
        {command(mav::kCmdCameraTrackRectangle, {0.1f, 0.1f, 1.5f, 0.9f}), mav::Result::Denied},
        {command(mav::kCmdCameraTrackRectangle, {std::nanf(""), 0.1f, 0.5f, 0.9f}),
            mav::Result::Denied},
        {command(mav::kCmdCameraTrackPoint, {-0.1f, 0.5f, 0}), mav::Result::Denied},
        {command(mav::kCmdRequestMessage, {33}), mav::Result::Unsupported},
        {command(400, {1}), mav::Result::Unsupported}, // ARM_DISARM: not a camera's business
    };
    for (const auto &[c, want] : refusals) {
        gcs.send(mav::kMsgCommandLong, mav::pack(c), f.cameraPort);
        auto ack = gcs.ack(c.command);
        ASSERT_TRUE(ack) << c.command;
        EXPECT_EQ(ack->result, want) << c.command << " " << c.param[0];
    }
    f.push(gen, 1);
    guint count = 9;
    g_object_get(f.tracker, "target-count", &count, nullptr);
    EXPECT_EQ(count, 0u) << "nothing refused reached colorhisttrack";
    // Each command handled is an element message for the application, posted before its ack is
    // sent: with every ack in hand, every message is already on the bus (no waiting here).
    std::vector<std::string> results;
    for (GstMessage *m : bus.drain()) {
        const GstStructure *st = gst_message_get_structure(m);
        guint system = 0;
        if (st && gst_structure_has_name(st, "mavlinkcamera-command")
            && gst_structure_get_uint(st, "source-system", &system) && system == 255)
            results.push_back(gst_structure_get_string(st, "result"));
        gst_message_unref(m);
    }
    const std::vector<std::string> want = {"accepted", "accepted", "denied", "denied", "denied",
        "denied", "unsupported", "unsupported"};
    EXPECT_EQ(results, want);
}

TEST(MavlinkCamera, SetMessageIntervalChangesTheStatusRate)
{
    GroundStation gcs;
    Fixture f(cameraArgsFor(gcs));
    constexpr std::uint16_t kSetMessageInterval = 511;
    auto rate = [&] {
        double r = -1;
        g_object_get(f.camera, "status-rate", &r, nullptr);
        return r;
    };
    const std::vector<std::tuple<float, float, mav::Result, double>> cases = {
        {275, 200000, mav::Result::Accepted, 5.0}, // every 200 ms
        {275, -1, mav::Result::Accepted, 0.0}, // off
        {275, 0, mav::Result::Accepted, 10.0}, // the default
        {275, 1000, mav::Result::Denied, 10.0}, // 1000 Hz: more than the element sends
        {275, -5, mav::Result::Denied, 10.0},
        {0, 1000000, mav::Result::Unsupported, 10.0}, // the heartbeat's rate is fixed
    };
    for (const auto &[id, interval, result, want] : cases) {
        gcs.send(mav::kMsgCommandLong, mav::pack(command(kSetMessageInterval, {id, interval})),
            f.cameraPort);
        auto ack = gcs.ack(kSetMessageInterval);
        ASSERT_TRUE(ack);
        EXPECT_EQ(ack->result, result) << id << " " << interval;
        EXPECT_DOUBLE_EQ(rate(), want) << id << " " << interval;
    }
}

TEST(MavlinkCamera, BadAndForeignPacketsAreIgnoredAndCounted)
{
    GroundStation gcs;
    Fixture f(cameraArgsFor(gcs));
    cht::synth::SequenceGenerator gen(cht::synth::defaultScene(kW, kH, 5, 1, 3));
    f.push(gen, 0);
    auto good = mav::encodeFrame(0, 255, 190, mav::kMsgCommandLong,
        mav::pack(command(mav::kCmdRequestCameraInformation, {1})));
    auto corrupted = good;
    corrupted[14] ^= 0x10;
    gcs.sendRaw({0x01, 0x02, 0x03}, f.cameraPort); // garbage
    gcs.sendRaw(corrupted, f.cameraPort); // bad CRC
    gcs.sendRaw(std::vector<std::uint8_t>(good.begin(), good.begin() + 12), f.cameraPort); // cut
    mav::CommandLong other = command(mav::kCmdCameraTrackRectangle, {0.1f, 0.1f, 0.2f, 0.2f});
    other.targetComponent = 1; // the autopilot's: not for us
    gcs.send(mav::kMsgCommandLong, mav::pack(other), f.cameraPort);
    gcs.sendRaw({0xFD, 2, 0, 0, 0, 1, 1, 33, 0, 0, 9, 9, 0x12, 0x34}, f.cameraPort); // unknown
    // Then a good one: still answered.
    gcs.sendRaw(good, f.cameraPort);
    auto ack = gcs.ack(mav::kCmdRequestCameraInformation);
    ASSERT_TRUE(ack);
    EXPECT_FALSE(gcs.ack(mav::kCmdCameraTrackRectangle).has_value()) << "no answer for others";
    EXPECT_GE(f.counter("bad-packets"), 3u);
    EXPECT_EQ(f.counter("foreign-packets"), 2u);
    EXPECT_EQ(f.counter("packets-received"), 2u);
    EXPECT_GT(f.counter("packets-sent"), 2u);
    guint count = 9;
    f.push(gen, 1);
    g_object_get(f.tracker, "target-count", &count, nullptr);
    EXPECT_EQ(count, 0u);
}

TEST(MavlinkCamera, AGroundStationThatComesBackOnAnotherPortIsServedAgain)
{
    Fixture f("bind-port=0 bind-address=127.0.0.1 status-rate=50");
    cht::synth::SequenceGenerator gen(cht::synth::defaultScene(kW, kH, 5, 1, 3));
    f.push(gen, 0);
    auto isStatus
        = [](const mav::Frame &fr) { return fr.messageId == mav::kMsgCameraTrackingImageStatus; };
    {
        GroundStation first;
        EXPECT_FALSE(first.waitFor(isStatus, 200)) << "nobody asked yet: nothing is sent";
        first.send(mav::kMsgHeartbeat, mav::pack(mav::Heartbeat{}), f.cameraPort);
        EXPECT_TRUE(first.waitFor(isStatus));
    }
    GroundStation second; // the first one's socket is gone; a new one on a new port
    second.send(mav::kMsgHeartbeat, mav::pack(mav::Heartbeat{}), f.cameraPort);
    EXPECT_TRUE(second.waitFor(isStatus));
    EXPECT_TRUE(second.waitFor(
        [](const mav::Frame &fr) { return fr.messageId == mav::kMsgHeartbeat; }, 2500));
}

TEST(MavlinkCamera, AloneItSendsTheCommandEventUpstream)
{
    GroundStation gcs;
    Fixture f(cameraArgsFor(gcs), false);
    cht::synth::SequenceGenerator gen(cht::synth::defaultScene(kW, kH, 5, 1, 3));
    f.push(gen, 0);
    gcs.send(mav::kMsgCommandLong,
        mav::pack(command(mav::kCmdCameraTrackRectangle, {0.25f, 0.5f, 0.5f, 0.75f})),
        f.cameraPort);
    ASSERT_TRUE(gcs.ack(mav::kCmdCameraTrackRectangle));
    GstChtCommand c{};
    bool found = false;
    while (GstEvent *e = gst_harness_try_pull_upstream_event(f.h)) {
        if (gst_cht_command_event_is(e) && gst_cht_command_event_parse(e, &c, nullptr)
            && c.action == GST_CHT_COMMAND_ADD)
            found = true;
        gst_event_unref(e);
        if (found)
            break;
    }
    ASSERT_TRUE(found);
    EXPECT_TRUE(c.normalized);
    EXPECT_DOUBLE_EQ(c.x, 0.25);
    EXPECT_DOUBLE_EQ(c.y, 0.5);
    EXPECT_DOUBLE_EQ(c.width, 0.25);
    EXPECT_DOUBLE_EQ(c.height, 0.25);
}

TEST(MavlinkCamera, BeforeCapsATrackCommandIsTemporarilyRejected)
{
    GroundStation gcs;
    Fixture f(cameraArgsFor(gcs), true, false);
    gcs.send(mav::kMsgCommandLong,
        mav::pack(command(mav::kCmdCameraTrackRectangle, {0.1f, 0.1f, 0.2f, 0.2f})), f.cameraPort);
    auto ack = gcs.ack(mav::kCmdCameraTrackRectangle);
    ASSERT_TRUE(ack);
    EXPECT_EQ(ack->result, mav::Result::TemporarilyRejected) << "no frame size to place it in";
    gcs.send(mav::kMsgCommandLong, mav::pack(command(mav::kCmdCameraTrackPoint, {0.5f, 0.5f, 0})),
        f.cameraPort);
    ack = gcs.ack(mav::kCmdCameraTrackPoint);
    ASSERT_TRUE(ack);
    EXPECT_EQ(ack->result, mav::Result::TemporarilyRejected);
}

// A pseudo-terminal standing for a serial adapter.
struct PtyLine {
    int master = -1, slave = -1;
    std::string name;
    mav::Parser parser;
    PtyLine()
    {
        char buf[128];
        if (openpty(&master, &slave, buf, nullptr, nullptr) == 0) {
            name = buf;
            fcntl(master, F_SETFL, fcntl(master, F_GETFL) | O_NONBLOCK);
        }
    }
    ~PtyLine()
    {
        close(master);
        close(slave);
    }
    // Whether a frame of message `id` arrives on the master side within about `ms`.
    bool waitFor(std::uint32_t id, int ms = 2000)
    {
        bool got = false;
        for (int i = 0; i < ms / 10 && !got; ++i) {
            std::uint8_t buf[1024];
            const ssize_t n = read(master, buf, sizeof buf);
            if (n > 0)
                parser.feed(buf, static_cast<std::size_t>(n),
                    [&](const mav::Frame &fr) { got = got || fr.messageId == id; });
            else
                g_usleep(10000);
        }
        return got;
    }
};

TEST(MavlinkCamera, SerialDeviceThatVanishesIsReopened)
{
    // A udev-style symlink names the adapter; it is pulled and a new one appears there.
    const std::filesystem::path dir
        = std::filesystem::temp_directory_path() / ("mavlinkcamera-" + std::to_string(getpid()));
    std::filesystem::create_directories(dir);
    const std::filesystem::path link = dir / "ttyUSB0";
    std::filesystem::remove(link);
    auto first = std::make_unique<PtyLine>();
    std::filesystem::create_symlink(first->name, link);
    Fixture f("transport=serial device=" + link.string());
    BusWatch bus(f.camera);
    EXPECT_TRUE(first->waitFor(mav::kMsgHeartbeat));
    first.reset();
    std::filesystem::remove(link);
    int warnings = 0;
    for (int i = 0; i < 100 && warnings == 0; ++i) {
        g_usleep(20000);
        warnings += bus.warningsContaining("vanished");
    }
    EXPECT_EQ(warnings, 1);
    PtyLine second;
    std::filesystem::create_symlink(second.name, link);
    EXPECT_TRUE(second.waitFor(mav::kMsgHeartbeat, 3000)) << "reopened under the same name";
    std::filesystem::remove_all(dir);
}

TEST(ChtSerial, RefusesNonStandardRatesAndSetsRaw8N1)
{
    EXPECT_FALSE(chtserial::isStandardRate(12345));
    EXPECT_TRUE(chtserial::isStandardRate(57600));
    PtyLine line;
    const char *call = nullptr;
    errno = 0;
    EXPECT_EQ(chtserial::openSerial(line.name, O_RDWR, 12345, &call), -1);
    EXPECT_EQ(errno, EINVAL);
    EXPECT_EQ(chtserial::openSerial("/nonexistent/ttyUSB9", O_RDWR, 57600, &call), -1);
    EXPECT_EQ(errno, ENOENT);
    EXPECT_STREQ(call, "open()");
    const int fd = chtserial::openSerial(line.name, O_RDWR, 57600, &call);
    ASSERT_GE(fd, 0);
    termios tio{};
    ASSERT_EQ(tcgetattr(fd, &tio), 0);
    EXPECT_EQ(cfgetospeed(&tio), B57600);
    EXPECT_EQ(cfgetispeed(&tio), B57600);
    EXPECT_EQ(tio.c_cflag & CSIZE, static_cast<tcflag_t>(CS8));
    EXPECT_TRUE(tio.c_cflag & CREAD);
    EXPECT_FALSE(tio.c_cflag & (PARENB | CSTOPB | CRTSCTS));
    EXPECT_FALSE(tio.c_lflag & (ICANON | ECHO));
    EXPECT_FALSE(tio.c_iflag & (IXON | IXOFF));
    EXPECT_TRUE(fcntl(fd, F_GETFL) & O_NONBLOCK);
    close(fd);
}

TEST(MavlinkCamera, SerialLineOnAPty)
{
    int master = -1, slave = -1;
    char name[128];
    ASSERT_EQ(openpty(&master, &slave, name, nullptr, nullptr), 0);
    fcntl(master, F_SETFL, fcntl(master, F_GETFL) | O_NONBLOCK);
    Fixture f(std::string("transport=serial baud-rate=57600 device=") + name);
    cht::synth::SequenceGenerator gen(cht::synth::defaultScene(kW, kH, 5, 1, 3));
    f.push(gen, 0);
    mav::Parser parser;
    auto waitFor = [&](std::uint32_t id) {
        bool got = false;
        for (int i = 0; i < 200 && !got; ++i) {
            std::uint8_t buf[1024];
            const ssize_t n = read(master, buf, sizeof buf);
            if (n > 0)
                parser.feed(buf, static_cast<std::size_t>(n),
                    [&](const mav::Frame &fr) { got = got || fr.messageId == id; });
            else
                g_usleep(10000);
        }
        return got;
    };
    EXPECT_TRUE(waitFor(mav::kMsgHeartbeat));
    // A command split over two writes, as a slow line delivers it.
    const auto frame = mav::encodeFrame(
        3, 1, 1, mav::kMsgCommandLong, mav::pack(command(mav::kCmdRequestCameraInformation, {1})));
    ASSERT_EQ(write(master, frame.data(), 7), 7);
    g_usleep(20000);
    ASSERT_EQ(
        write(master, frame.data() + 7, frame.size() - 7), static_cast<ssize_t>(frame.size() - 7));
    EXPECT_TRUE(waitFor(mav::kMsgCameraInformation));
    EXPECT_EQ(f.counter("packets-received"), 1u);
    close(master);
    close(slave);
}

TEST(MavlinkCamera, RefusesWhatItCannotUse)
{
    GstElement *camera = gst_element_factory_make("mavlinkcamera", nullptr);
    BusWatch bus(camera);
    g_object_set(camera, "baud-rate", 12345u, nullptr);
    guint rate = 0;
    g_object_get(camera, "baud-rate", &rate, nullptr);
    EXPECT_EQ(rate, 57600u);
    EXPECT_EQ(bus.warningsContaining("12345"), 1);
    // A serial transport without a device, or a port taken, is an error at start.
    g_object_set(camera, "transport", 1, nullptr);
    EXPECT_EQ(gst_element_set_state(camera, GST_STATE_PAUSED), GST_STATE_CHANGE_FAILURE);
    gst_element_set_state(camera, GST_STATE_NULL);
    gst_object_unref(camera);

    GroundStation taken;
    GstElement *second = gst_element_factory_make("mavlinkcamera", nullptr);
    g_object_set(second, "bind-address", "127.0.0.1", "bind-port", taken.port, nullptr);
    BusWatch bus2(second);
    EXPECT_EQ(gst_element_set_state(second, GST_STATE_PAUSED), GST_STATE_CHANGE_FAILURE);
    bool named = false;
    for (GstMessage *m : bus2.drain()) {
        if (GST_MESSAGE_TYPE(m) == GST_MESSAGE_ERROR) {
            GError *err = nullptr;
            gchar *debug = nullptr;
            gst_message_parse_error(m, &err, &debug);
            named = std::string(err->message).find(std::to_string(taken.port)) != std::string::npos;
            g_error_free(err);
            g_free(debug);
        }
        gst_message_unref(m);
    }
    EXPECT_TRUE(named) << "the error names the port";
    gst_element_set_state(second, GST_STATE_NULL);
    gst_object_unref(second);
}

namespace
{

std::vector<std::string> loggedWarnings;

void keepWarning(const gchar *, GLogLevelFlags level, const gchar *message, gpointer)
{
    if (level & G_LOG_LEVEL_WARNING)
        loggedWarnings.emplace_back(message);
}

} // namespace

TEST(ChtSerial, ARefusedBaudRateReachesGstLaunchUsers)
{
    // gst-launch-1.0 sets properties before the element has a bus: the refusal must also go
    // to the log, which gst-launch prints, for both elements that share the serial code.
    for (const char *factory : {"tileservo", "mavlinkcamera"}) {
        loggedWarnings.clear();
        const GLogFunc old = g_log_set_default_handler(keepWarning, nullptr);
        GstElement *e = gst_element_factory_make(factory, nullptr);
        ASSERT_NE(e, nullptr) << factory;
        g_object_set(e, "baud-rate", 12345u, nullptr);
        g_log_set_default_handler(old, nullptr);
        ASSERT_EQ(loggedWarnings.size(), 1u) << factory;
        EXPECT_NE(loggedWarnings[0].find(std::string(factory) + ": baud-rate 12345 refused"),
            std::string::npos)
            << loggedWarnings[0];
        EXPECT_NE(loggedWarnings[0].find("57600"), std::string::npos) << "names the choices";
        gst_object_unref(e);
    }
}

int main(int argc, char **argv)
{
    testing::InitGoogleTest(&argc, argv);
    testing::AddGlobalTestEnvironment(new GstEnvironment);
    return RUN_ALL_TESTS();
}
