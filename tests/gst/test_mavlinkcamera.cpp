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
#include <fstream>
#include <functional>
#include <limits>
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
        sendRaw(mav::encodeFrame(seq_++, systemId, 190, id, payload), toPort);
    }
    // The frame as sent, signed with `sign`.
    std::vector<std::uint8_t> sendSigned(std::uint32_t id, const std::vector<std::uint8_t> &payload,
        guint toPort, const mav::Sign &sign)
    {
        auto frame = mav::encodeFrame(seq_++, systemId, 190, id, payload, &sign);
        sendRaw(frame, toPort);
        return frame;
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
    std::optional<mav::CommandAck> ack(std::uint16_t command, int ms = 2000)
    {
        auto f = ackFrame(command, ms);
        if (!f)
            return std::nullopt;
        return mav::unpackCommandAck(f->payload);
    }
    std::optional<mav::Frame> ackFrame(std::uint16_t command, int ms = 2000)
    {
        return waitFor(
            [&](const mav::Frame &f) {
                return f.messageId == mav::kMsgCommandAck
                    && mav::unpackCommandAck(f.payload).command == command;
            },
            ms);
    }
    // Frames of message `id` within `ms`.
    int count(std::uint32_t id, int ms)
    {
        int n = 0;
        waitFor(
            [&](const mav::Frame &f) {
                n += f.messageId == id;
                return false;
            },
            ms);
        return n;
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
    std::uint8_t systemId = 255;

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
    // Sends `c` and waits for its ACK, pushing frame `n` of `gen` meanwhile: a track command
    // is answered once colorhisttrack has applied it to a frame.
    std::optional<mav::CommandAck> commandWhilePushing(GroundStation &gcs,
        const mav::CommandLong &c, const cht::synth::SequenceGenerator &gen, int n, int ms = 3000)
    {
        gcs.send(mav::kMsgCommandLong, mav::pack(c), cameraPort);
        for (int waited = 0; waited < ms; waited += 30) {
            push(gen, n);
            if (auto a = gcs.ack(c.command, 30))
                return a;
        }
        return std::nullopt;
    }
    guint targetCount()
    {
        guint count = 0;
        g_object_get(tracker, "target-count", &count, nullptr);
        return count;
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
    // No status while idle ("sent while in active tracking"), until a ground station asks.
    EXPECT_FALSE(gcs.latestStatus(300)) << "a status stream while idle, unasked";

    cht::synth::SequenceSpec spec = cht::synth::defaultScene(kW, kH, 60, 1, 5);
    spec.targets[0].vx = 2.0;
    spec.targets[0].vy = 1.0;
    spec.targets[0].occludedFrom = 30;
    spec.targets[0].occludedTo = 60;
    cht::synth::SequenceGenerator gen(spec);
    f.push(gen, 0);
    const Box b = gen.truth(0, 0);
    auto ack = f.commandWhilePushing(gcs,
        command(mav::kCmdCameraTrackRectangle,
            {float(b.x) / kW, float(b.y) / kH, float(b.x + b.width) / kW,
                float(b.y + b.height) / kH}),
        gen, 0);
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
    // One IDLE status says that tracking ended; then nothing while idle.
    auto stopped = gcs.waitFor(
        [](const mav::Frame &fr) {
            return fr.messageId == mav::kMsgCameraTrackingImageStatus
                && mav::unpackCameraTrackingImageStatus(fr.payload).trackingStatus
                == mav::kTrackingIdle;
        },
        1000);
    ASSERT_TRUE(stopped);
    EXPECT_TRUE(std::isnan(mav::unpackCameraTrackingImageStatus(stopped->payload).recTopX));
    EXPECT_EQ(gcs.count(mav::kMsgCameraTrackingImageStatus, 300), 0);
    f.push(gen, 40);
    g_object_get(f.tracker, "target-count", &count, nullptr);
    EXPECT_EQ(count, 0u) << "stop removed the target from colorhisttrack";
}

TEST(MavlinkCamera, TrackPointStartsABoxAroundThePointAndReplacesTheTarget)
{
    GroundStation gcs;
    Fixture f(cameraArgsFor(gcs));
    cht::synth::SequenceGenerator gen(cht::synth::defaultScene(kW, kH, 20, 1, 3));
    f.push(gen, 0);
    // Radius 0.0625 of the width: a 40-pixel square centred on the point.
    auto ack = f.commandWhilePushing(
        gcs, command(mav::kCmdCameraTrackPoint, {0.5f, 0.5f, 0.0625f}), gen, 0);
    ASSERT_TRUE(ack);
    EXPECT_EQ(ack->result, mav::Result::Accepted);
    f.push(gen, 1);
    auto s = gcs.latestStatus();
    ASSERT_TRUE(s);
    EXPECT_EQ(s->trackingStatus, mav::kTrackingActive);
    EXPECT_EQ(s->trackingMode, mav::kTrackingModePoint);
    EXPECT_NEAR((s->recBottomX - s->recTopX) * kW, 40, 1.5);
    EXPECT_NEAR((s->recBottomY - s->recTopY) * kH, 40, 1.5);
    EXPECT_NEAR(s->pointX, 0.5, 0.01);
    EXPECT_NEAR(s->pointY, 0.5, 0.01);
    // A second track command replaces the first target (one at a time, as MAVLink has it).
    const Box b = gen.truth(0, 2);
    ack = f.commandWhilePushing(gcs,
        command(mav::kCmdCameraTrackPoint,
            {float(b.x + b.width / 2.0) / kW, float(b.y + b.height / 2.0) / kH, 0.05f}),
        gen, 2);
    ASSERT_TRUE(ack);
    EXPECT_EQ(ack->result, mav::Result::Accepted);
    f.push(gen, 3);
    f.push(gen, 4);
    EXPECT_EQ(f.targetCount(), 1u);
    s = gcs.latestStatus();
    ASSERT_TRUE(s);
    EXPECT_NEAR((s->recBottomX - s->recTopX) * kW, 32, 1.5) << "radius 0.05 of the width";
}

// Issue 20: "a radius of 0.7 or 1.0 is DENIED (the range is 0..1, 0 is one pixel, 1 is full
// image width), and 0 is taken as point-size instead of one pixel".
TEST(MavlinkCamera, TrackPointRadiusIsZeroToOneAndZeroIsOnePixel)
{
    GroundStation gcs;
    Fixture f(cameraArgsFor(gcs, "point-size=0.125"), false);
    cht::synth::SequenceGenerator gen(cht::synth::defaultScene(kW, kH, 5, 1, 3));
    f.push(gen, 0);
    auto addOf = [&](float radius) -> std::optional<GstChtCommand> {
        gcs.send(mav::kMsgCommandLong,
            mav::pack(command(mav::kCmdCameraTrackPoint, {0.5f, 0.5f, radius})), f.cameraPort);
        // Without colorhisttrack no answer comes: the ACK follows the request timeout.
        auto ack = gcs.ack(mav::kCmdCameraTrackPoint, 3000);
        EXPECT_TRUE(ack) << radius;
        if (ack) {
            EXPECT_NE(ack->result, mav::Result::Denied) << radius;
        }
        GstChtCommand c{};
        while (GstEvent *e = gst_harness_try_pull_upstream_event(f.h)) {
            const bool add = gst_cht_command_event_is(e)
                && gst_cht_command_event_parse(e, &c, nullptr) && c.action == GST_CHT_COMMAND_ADD;
            gst_event_unref(e);
            if (add)
                return c;
        }
        return std::nullopt;
    };
    auto one = addOf(0.0f);
    ASSERT_TRUE(one);
    EXPECT_NEAR(one->width * kW, 1.0, 1e-6) << "radius 0 is one pixel";
    EXPECT_NEAR(one->height * kH, 1.0, 1e-6);
    for (float r : {0.7f, 1.0f}) {
        auto big = addOf(r);
        ASSERT_TRUE(big) << r;
        EXPECT_DOUBLE_EQ(big->width, 1.0) << "2 * " << r << " of the width, clipped to the frame";
        EXPECT_DOUBLE_EQ(big->height, 1.0);
    }
    gcs.send(mav::kMsgCommandLong,
        mav::pack(command(mav::kCmdCameraTrackPoint, {0.5f, 0.5f, 1.01f})), f.cameraPort);
    auto ack = gcs.ack(mav::kCmdCameraTrackPoint);
    ASSERT_TRUE(ack);
    EXPECT_EQ(ack->result, mav::Result::Denied);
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
        // "Use NaN if not known".
        EXPECT_TRUE(std::isnan(ci.focalLength));
        EXPECT_TRUE(std::isnan(ci.sensorSizeH));
        EXPECT_TRUE(std::isnan(ci.sensorSizeV));
        EXPECT_EQ(ci.flags & mav::kCapVideoStream, 0u) << "no video-uri: no video stream";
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
    constexpr std::uint16_t kSetMessageInterval = mav::kCmdSetMessageInterval;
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
        // Issue 20: once ACCEPTED, these overflowed the period and flooded the link.
        {275, 9.3e15f, mav::Result::Denied, 10.0}, {275, 1e30f, mav::Result::Denied, 10.0},
        {275, std::numeric_limits<float>::infinity(), mav::Result::Denied, 10.0},
        {275, 3.7e9f, mav::Result::Denied, 10.0}, // slower than one an hour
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
        first.send(mav::kMsgCommandLong,
            mav::pack(command(mav::kCmdSetMessageInterval, {275, 20000})), f.cameraPort);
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
    // No colorhisttrack answers: the ACK comes when the request times out.
    ASSERT_TRUE(gcs.ack(mav::kCmdCameraTrackRectangle, 3000));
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
    EXPECT_NE(c.request_id, 0u) << "the add carries a request id to be echoed back";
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

// --- issue 20: safe on a network, and to the letter of the camera protocol ---

namespace
{

bool isStatusFrame(const mav::Frame &fr)
{
    return fr.messageId == mav::kMsgCameraTrackingImageStatus;
}

const std::string kKeyHex = "000102030405060708090a0b0c0d0e0f101112131415161718191a1b1c1d1e1f";

mav::SigningKey testKey()
{
    return *mav::parseSigningKey(kKeyHex);
}

} // namespace

// Defect 1: a huge interval was ACCEPTED and its period overflowed into a busy loop; a tiny
// status-rate did the same.
TEST(MavlinkCamera, ATinyStatusRateDoesNotFlood)
{
    GroundStation gcs;
    Fixture f(cameraArgsFor(gcs));
    gcs.send(mav::kMsgCommandLong, mav::pack(command(mav::kCmdSetMessageInterval, {275, 100000})),
        f.cameraPort);
    ASSERT_TRUE(gcs.ack(mav::kCmdSetMessageInterval));
    g_object_set(f.camera, "status-rate", 1e-12, nullptr);
    gcs.drain();
    const guint64 before = f.counter("packets-sent");
    const int statuses = gcs.count(mav::kMsgCameraTrackingImageStatus, 1000);
    const guint64 sent = f.counter("packets-sent") - before;
    EXPECT_LE(statuses, 1);
    EXPECT_LE(sent, 4u) << "about a heartbeat a second, not a flood";
}

// Defect 1: interval 1e9 us then a short one: the short one counts at once, not after the
// old 1,000 s slot.
TEST(MavlinkCamera, ALongIntervalThenAShortOneTakesEffectAtOnce)
{
    GroundStation gcs;
    Fixture f(cameraArgsFor(gcs));
    for (float us : {20000.0f, 1e9f, 100000.0f}) {
        gcs.send(mav::kMsgCommandLong, mav::pack(command(mav::kCmdSetMessageInterval, {275, us})),
            f.cameraPort);
        auto ack = gcs.ack(mav::kCmdSetMessageInterval);
        ASSERT_TRUE(ack);
        EXPECT_EQ(ack->result, mav::Result::Accepted) << us;
        gcs.drain(); // a status goes out at each rate before the next one is set
        gcs.latestStatus(200);
    }
    double rate = 0;
    g_object_get(f.camera, "status-rate", &rate, nullptr);
    EXPECT_DOUBLE_EQ(rate, 10.0);
    EXPECT_GE(gcs.count(mav::kMsgCameraTrackingImageStatus, 600), 3);
}

// Deviation: CAMERA_TRACKING_IMAGE_STATUS is "sent while in active tracking. Use
// MAV_CMD_SET_MESSAGE_INTERVAL to define message interval"; GET_MESSAGE_INTERVAL answers.
TEST(MavlinkCamera, IdleStatusOnlyWhenAskedAndMessageIntervalBothWays)
{
    GroundStation gcs;
    Fixture f(cameraArgsFor(gcs)); // status-rate=50
    EXPECT_EQ(gcs.count(mav::kMsgCameraTrackingImageStatus, 400), 0);
    auto interval = [&](std::uint16_t cmd, std::initializer_list<float> params) {
        gcs.send(mav::kMsgCommandLong, mav::pack(command(cmd, params)), f.cameraPort);
        auto ack = gcs.ack(cmd);
        EXPECT_TRUE(ack);
        EXPECT_EQ(ack ? ack->result : mav::Result::Failed, mav::Result::Accepted);
        auto m = gcs.waitFor(
            [](const mav::Frame &fr) { return fr.messageId == mav::kMsgMessageInterval; }, 1000);
        EXPECT_TRUE(m);
        return m ? mav::unpackMessageInterval(m->payload) : mav::MessageInterval{};
    };
    auto got = interval(mav::kCmdGetMessageInterval, {275});
    EXPECT_EQ(got.messageId, 275);
    EXPECT_EQ(got.intervalUs, 20000);
    got = interval(mav::kCmdGetMessageInterval, {0});
    EXPECT_EQ(got.intervalUs, 1000000) << "the heartbeat";
    got = interval(mav::kCmdRequestMessage, {float(mav::kMsgMessageInterval), 275});
    EXPECT_EQ(got.intervalUs, 20000);
    got = interval(mav::kCmdSetMessageInterval, {275, 250000});
    EXPECT_EQ(got.intervalUs, 250000);
    const int n = gcs.count(mav::kMsgCameraTrackingImageStatus, 1100);
    EXPECT_GE(n, 3);
    EXPECT_LE(n, 6) << "4 a second";
    gcs.send(
        mav::kMsgCommandLong, mav::pack(command(mav::kCmdGetMessageInterval, {33})), f.cameraPort);
    auto ack = gcs.ack(mav::kCmdGetMessageInterval);
    ASSERT_TRUE(ack);
    EXPECT_EQ(ack->result, mav::Result::Unsupported) << "a message it never sends";
}

// Defect 2: a burst of track commands gave colorhisttrack a target each.
TEST(MavlinkCamera, ABurstOfTrackCommandsStartsOneTargetAtATime)
{
    GroundStation gcs;
    Fixture f(cameraArgsFor(gcs));
    cht::synth::SequenceGenerator gen(cht::synth::defaultScene(kW, kH, 10, 1, 3));
    f.push(gen, 0);
    constexpr int kBurst = 300;
    for (int i = 0; i < kBurst; ++i) {
        const float x = 0.1f + 0.001f * static_cast<float>(i);
        gcs.send(mav::kMsgCommandLong,
            mav::pack(command(mav::kCmdCameraTrackRectangle, {x, 0.2f, x + 0.2f, 0.5f})),
            f.cameraPort);
    }
    // Loopback drops some of a burst this size; what arrives is answered, one at a time.
    int accepted = 0, busy = 0;
    double slowestFrame = 0;
    for (int round = 0; round < 40; ++round) {
        const auto t0 = std::chrono::steady_clock::now();
        f.push(gen, 0);
        slowestFrame = std::max(slowestFrame,
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        gcs.waitFor(
            [&](const mav::Frame &fr) {
                if (fr.messageId == mav::kMsgCommandAck) {
                    const auto a = mav::unpackCommandAck(fr.payload);
                    accepted += a.result == mav::Result::Accepted;
                    busy += a.result == mav::Result::TemporarilyRejected;
                }
                return false;
            },
            30);
    }
    f.push(gen, 1);
    EXPECT_GE(busy, kBurst / 2) << "refused while one was in flight";
    EXPECT_LE(accepted, 10);
    EXPECT_LE(f.targetCount(), 1u) << "the replaced targets did not pile up";
    EXPECT_LT(slowestFrame, 0.5) << "frames kept flowing";
    // Once the burst is over, a ground station's command is taken as usual.
    auto ack = f.commandWhilePushing(
        gcs, command(mav::kCmdCameraTrackRectangle, {0.2f, 0.2f, 0.4f, 0.5f}), gen, 2);
    ASSERT_TRUE(ack);
    EXPECT_EQ(ack->result, mav::Result::Accepted);
    f.push(gen, 3);
    EXPECT_EQ(f.targetCount(), 1u);
}

// Defect 4: its own add never started, yet it acked ACCEPTED and later adopted the
// application's target, which a STOP then removed.
TEST(MavlinkCamera, ItNeverAdoptsATargetItDidNotStart)
{
    GroundStation gcs;
    // At a fifth of the size, a one-pixel box is empty for the tracker.
    const std::string launch
        = "colorhisttrack name=t tracker-width=64 ! mavlinkcamera name=m " + cameraArgsFor(gcs);
    GstHarness *h = gst_harness_new_parse(launch.c_str());
    gst_harness_set_src_caps_str(h, capsString(PixelFormat::RGB, kW, kH).c_str());
    GstElement *camera = gst_bin_get_by_name(GST_BIN(h->element), "m");
    GstElement *tracker = gst_bin_get_by_name(GST_BIN(h->element), "t");
    guint port = 0;
    g_object_get(camera, "bound-port", &port, nullptr);
    cht::synth::SequenceGenerator gen(cht::synth::defaultScene(kW, kH, 20, 1, 3));
    auto push = [&](int n) {
        gst_buffer_unref(gst_harness_push_and_pull(h, frameBuffer(gen, n, PixelFormat::RGB)));
    };
    push(0);
    gcs.send(mav::kMsgCommandLong,
        mav::pack(command(mav::kCmdCameraTrackRectangle, {0.5f, 0.5f, 0.503f, 0.505f})), port);
    std::optional<mav::CommandAck> ack;
    for (int i = 0; i < 100 && !ack; ++i) {
        push(0);
        ack = gcs.ack(mav::kCmdCameraTrackRectangle, 30);
    }
    ASSERT_TRUE(ack);
    EXPECT_EQ(ack->result, mav::Result::Denied) << "colorhisttrack refused the box";
    // The application starts a target of its own.
    const Box b = gen.truth(0, 1);
    guint appId = 0;
    g_signal_emit_by_name(tracker, "add-target", b.x, b.y, b.width, b.height, &appId);
    ASSERT_NE(appId, 0u);
    for (int n = 1; n < 8; ++n)
        push(n);
    gcs.send(mav::kMsgCommandLong, mav::pack(command(mav::kCmdRequestMessage, {275})), port);
    auto s = gcs.waitFor(isStatusFrame);
    ASSERT_TRUE(s);
    EXPECT_EQ(mav::unpackCameraTrackingImageStatus(s->payload).trackingStatus, mav::kTrackingIdle)
        << "the application's target is not ours";
    gcs.send(mav::kMsgCommandLong, mav::pack(command(mav::kCmdCameraStopTracking, {})), port);
    ASSERT_TRUE(gcs.ack(mav::kCmdCameraStopTracking));
    push(8);
    push(9);
    guint count = 0;
    g_object_get(tracker, "target-count", &count, nullptr);
    EXPECT_EQ(count, 1u) << "STOP left the application's target alone";
    gst_object_unref(camera);
    gst_object_unref(tracker);
    gst_harness_teardown(h);
}

// Defect 5: a failed TRACK_RECTANGLE removed the current target, and was FAILED, not DENIED.
TEST(MavlinkCamera, ARefusedTrackCommandKeepsTheCurrentTarget)
{
    GroundStation gcs;
    Fixture f(cameraArgsFor(gcs));
    cht::synth::SequenceGenerator gen(cht::synth::defaultScene(kW, kH, 20, 1, 3));
    f.push(gen, 0);
    const Box b = gen.truth(0, 0);
    auto ack = f.commandWhilePushing(gcs,
        command(mav::kCmdCameraTrackRectangle,
            {float(b.x) / kW, float(b.y) / kH, float(b.x + b.width) / kW,
                float(b.y + b.height) / kH}),
        gen, 0);
    ASSERT_TRUE(ack);
    ASSERT_EQ(ack->result, mav::Result::Accepted);
    f.push(gen, 1);
    EXPECT_EQ(f.targetCount(), 1u);
    ack = f.commandWhilePushing(
        gcs, command(mav::kCmdCameraTrackRectangle, {0.5f, 0.5f, 0.5001f, 0.5001f}), gen, 2);
    ASSERT_TRUE(ack);
    EXPECT_EQ(ack->result, mav::Result::Denied) << "a box under a pixel is invalid";
    f.push(gen, 3);
    EXPECT_EQ(f.targetCount(), 1u) << "the current target is still there";
    auto s = gcs.latestStatus();
    ASSERT_TRUE(s);
    EXPECT_EQ(s->trackingStatus, mav::kTrackingActive);
}

// Defect 6: the ACK of a new sender's first command went to the previous sender.
TEST(MavlinkCamera, TheAckGoesToTheSenderOfTheCommand)
{
    Fixture f("bind-port=0 bind-address=127.0.0.1");
    GroundStation first, second;
    first.send(mav::kMsgHeartbeat, mav::pack(mav::Heartbeat{}), f.cameraPort);
    ASSERT_TRUE(first.waitFor(
        [](const mav::Frame &fr) { return fr.messageId == mav::kMsgHeartbeat; }, 2500));
    second.systemId = 250;
    second.send(mav::kMsgCommandLong, mav::pack(command(mav::kCmdRequestCameraInformation, {0})),
        f.cameraPort);
    auto ack = second.ack(mav::kCmdRequestCameraInformation);
    ASSERT_TRUE(ack);
    EXPECT_EQ(ack->targetSystem, 250);
    EXPECT_FALSE(first.ack(mav::kCmdRequestCameraInformation, 300)) << "not to the other one";
}

// Defect 3: with two ground stations and no remote-host one got nothing; a heartbeat from
// anyone else, or a command for another system, moved the whole stream away.
TEST(MavlinkCamera, SeveralGroundStationsAreServedAndNoneTakesTheStream)
{
    Fixture f("bind-port=0 bind-address=127.0.0.1 status-rate=20");
    GroundStation a, b, stranger;
    b.systemId = 250;
    for (GroundStation *g : {&a, &b})
        g->send(mav::kMsgHeartbeat, mav::pack(mav::Heartbeat{}), f.cameraPort);
    a.send(mav::kMsgCommandLong, mav::pack(command(mav::kCmdSetMessageInterval, {275, 50000})),
        f.cameraPort);
    ASSERT_TRUE(a.ack(mav::kCmdSetMessageInterval));
    stranger.systemId = 77;
    mav::CommandLong other = command(mav::kCmdCameraStopTracking, {});
    other.targetSystem = 9;
    stranger.send(mav::kMsgCommandLong, mav::pack(other), f.cameraPort);
    EXPECT_EQ(stranger.count(mav::kMsgCameraTrackingImageStatus, 300), 0)
        << "a command for another system does not make a ground station";
    stranger.send(mav::kMsgHeartbeat, mav::pack(mav::Heartbeat{}), f.cameraPort);
    for (GroundStation *g : {&a, &b}) {
        EXPECT_GE(g->count(mav::kMsgCameraTrackingImageStatus, 1000), 10);
        EXPECT_TRUE(g->waitFor(
            [](const mav::Frame &fr) { return fr.messageId == mav::kMsgHeartbeat; }, 1500));
    }
}

// Defect 3: message signing. Unsigned frames, a bad signature, a replayed or stale timestamp
// are refused; what it sends is signed.
TEST(MavlinkCamera, SigningKeyAdmitsOnlyFreshFramesSignedWithIt)
{
    GroundStation gcs;
    Fixture f(cameraArgsFor(gcs, "signing-key=" + kKeyHex));
    auto hb = gcs.waitFor([](const mav::Frame &fr) { return fr.messageId == mav::kMsgHeartbeat; });
    ASSERT_TRUE(hb);
    EXPECT_TRUE(hb->isSigned);
    EXPECT_TRUE(mav::checkSignature(*hb, testKey()));
    const auto request = mav::pack(command(mav::kCmdRequestCameraInformation, {0}));
    const std::uint64_t now = mav::signingTimestamp(g_get_real_time());
    gcs.send(mav::kMsgCommandLong, request, f.cameraPort); // unsigned
    mav::Sign wrong{testKey(), 0, now};
    wrong.key[0] ^= 1;
    gcs.sendSigned(mav::kMsgCommandLong, request, f.cameraPort, wrong);
    mav::Sign stale{testKey(), 1, now - 6000000 * 2}; // a new stream two minutes behind
    gcs.sendSigned(mav::kMsgCommandLong, request, f.cameraPort, stale);
    EXPECT_FALSE(gcs.ack(mav::kCmdRequestCameraInformation, 400));
    EXPECT_EQ(f.counter("refused-packets"), 3u);
    const auto good
        = gcs.sendSigned(mav::kMsgCommandLong, request, f.cameraPort, mav::Sign{testKey(), 0, now});
    auto ack = gcs.ackFrame(mav::kCmdRequestCameraInformation);
    ASSERT_TRUE(ack);
    EXPECT_TRUE(mav::checkSignature(*ack, testKey()));
    gcs.sendRaw(good, f.cameraPort); // the same frame again: a replay
    EXPECT_FALSE(gcs.ack(mav::kCmdRequestCameraInformation, 400));
    EXPECT_EQ(f.counter("refused-packets"), 4u);
    gcs.sendSigned(mav::kMsgCommandLong, request, f.cameraPort, mav::Sign{testKey(), 0, now + 1});
    EXPECT_TRUE(gcs.ack(mav::kCmdRequestCameraInformation));
}

// Defect 3: a way to restrict who may command it.
TEST(MavlinkCamera, AllowedSystemsAndAddressRestrictTheSenders)
{
    {
        GroundStation gcs;
        Fixture f(cameraArgsFor(gcs, "allowed-systems=250-252,255"));
        const auto request = mav::pack(command(mav::kCmdRequestCameraInformation, {0}));
        gcs.systemId = 200;
        gcs.send(mav::kMsgCommandLong, request, f.cameraPort);
        EXPECT_FALSE(gcs.ack(mav::kCmdRequestCameraInformation, 300));
        EXPECT_EQ(f.counter("refused-packets"), 1u);
        gcs.systemId = 251;
        gcs.send(mav::kMsgCommandLong, request, f.cameraPort);
        EXPECT_TRUE(gcs.ack(mav::kCmdRequestCameraInformation));
    }
    for (const char *address : {"127.0.0.2", "10.0.0.0/8"}) {
        GroundStation gcs;
        Fixture f(cameraArgsFor(gcs, std::string("allowed-address=") + address));
        gcs.send(mav::kMsgCommandLong, mav::pack(command(mav::kCmdRequestCameraInformation, {0})),
            f.cameraPort);
        EXPECT_FALSE(gcs.ack(mav::kCmdRequestCameraInformation, 300)) << address;
        EXPECT_EQ(f.counter("refused-packets"), 1u) << address;
    }
    GroundStation gcs;
    Fixture f(cameraArgsFor(gcs, "allowed-address=127.0.0.0/8"));
    gcs.send(mav::kMsgCommandLong, mav::pack(command(mav::kCmdRequestCameraInformation, {0})),
        f.cameraPort);
    EXPECT_TRUE(gcs.ack(mav::kCmdRequestCameraInformation));
    // Malformed values are refused alone, with a warning.
    GstElement *e = gst_element_factory_make("mavlinkcamera", nullptr);
    BusWatch bus(e);
    g_object_set(e, "allowed-systems", "0,300", "allowed-address", "10.0.0/33", "signing-key",
        "abc", nullptr);
    gchar *systems = nullptr, *addr = nullptr;
    g_object_get(e, "allowed-systems", &systems, "allowed-address", &addr, nullptr);
    EXPECT_STREQ(systems, "");
    EXPECT_STREQ(addr, "");
    g_free(systems);
    g_free(addr);
    EXPECT_EQ(bus.warningsContaining("refused"), 3);
    gst_object_unref(e);
}

// Defect 7: a serial "device" that is not a terminal spun the I/O thread.
TEST(MavlinkCamera, SerialOnDevNullOrAPlainFileIsRefused)
{
    const std::string file = (std::filesystem::temp_directory_path()
        / ("mavlinkcamera-file-" + std::to_string(getpid())))
                                 .string();
    std::ofstream(file) << "not a tty";
    for (const std::string &device : {std::string("/dev/null"), file}) {
        GstElement *e = gst_element_factory_make("mavlinkcamera", nullptr);
        g_object_set(e, "transport", 1, "device", device.c_str(), nullptr);
        BusWatch bus(e);
        EXPECT_EQ(gst_element_set_state(e, GST_STATE_PAUSED), GST_STATE_CHANGE_FAILURE) << device;
        bool named = false;
        for (GstMessage *m : bus.drain()) {
            if (GST_MESSAGE_TYPE(m) == GST_MESSAGE_ERROR) {
                GError *err = nullptr;
                gchar *debug = nullptr;
                gst_message_parse_error(m, &err, &debug);
                named = std::string(debug ? debug : "").find("not a terminal") != std::string::npos;
                g_error_free(err);
                g_free(debug);
            }
            gst_message_unref(m);
        }
        EXPECT_TRUE(named) << device;
        gst_element_set_state(e, GST_STATE_NULL);
        gst_object_unref(e);
    }
    std::filesystem::remove(file);
}

// Defect 8: a valid frame after 3,000 bytes of garbage in one datagram was lost.
TEST(MavlinkCamera, AFrameAfterGarbageInOneDatagramIsFound)
{
    GroundStation gcs;
    Fixture f(cameraArgsFor(gcs));
    std::vector<std::uint8_t> datagram(3000, 0x55);
    const auto frame = mav::encodeFrame(0, 255, 190, mav::kMsgCommandLong,
        mav::pack(command(mav::kCmdRequestCameraInformation, {0})));
    datagram.insert(datagram.end(), frame.begin(), frame.end());
    gcs.sendRaw(datagram, f.cameraPort);
    EXPECT_TRUE(gcs.ack(mav::kCmdRequestCameraInformation));
}

// Defect 8 and deviation: a MAVLink 1 COMMAND_LONG must have its fixed length, and a MAVLink 1
// request is answered in MAVLink 1.
TEST(MavlinkCamera, MavlinkOneRequestsAreAnsweredInMavlinkOne)
{
    GroundStation gcs;
    Fixture f(cameraArgsFor(gcs));
    const auto payload = mav::pack(command(mav::kCmdRequestCameraInformation, {0}));
    auto v1 = mav::encodeFrameV1(0, 255, 190, mav::kMsgCommandLong, payload);
    ASSERT_FALSE(v1.empty());
    gcs.sendRaw(v1, f.cameraPort);
    auto ack = gcs.ackFrame(mav::kCmdRequestCameraInformation);
    ASSERT_TRUE(ack);
    EXPECT_EQ(ack->version, 1);
    EXPECT_EQ(mav::unpackCommandAck(ack->payload).result, mav::Result::Accepted);
    // A MAVLink 1 COMMAND_LONG cut to 5 bytes (a valid CRC over the short frame) is bad.
    std::vector<std::uint8_t> shortFrame = {0xFE, 5, 1, 255, 190, 76, 1, 2, 3, 4, 5};
    std::uint16_t crc = mav::crc16(shortFrame.data() + 1, shortFrame.size() - 1);
    crc = mav::crcAccumulate(mav::messageInfo(76)->crcExtra, crc);
    shortFrame.push_back(static_cast<std::uint8_t>(crc & 0xFF));
    shortFrame.push_back(static_cast<std::uint8_t>(crc >> 8));
    const guint64 bad = f.counter("bad-packets");
    gcs.sendRaw(shortFrame, f.cameraPort);
    EXPECT_FALSE(gcs.ack(0, 300));
    EXPECT_GT(f.counter("bad-packets"), bad);
}

// Defect 8: baud-rate=1234 set before there is a bus was only a g_warning on stderr.
TEST(MavlinkCamera, ARefusedValueSetBeforeThereIsABusReachesTheBus)
{
    GstElement *camera = gst_element_factory_make("mavlinkcamera", nullptr);
    const GLogFunc old = g_log_set_default_handler(
        [](const gchar *, GLogLevelFlags, const gchar *, gpointer) {}, nullptr);
    g_object_set(camera, "baud-rate", 1234u, nullptr);
    g_log_set_default_handler(old, nullptr);
    GstElement *pipeline = gst_pipeline_new(nullptr);
    gst_bin_add(GST_BIN(pipeline), camera);
    GstBus *bus = gst_element_get_bus(pipeline);
    gst_element_set_state(pipeline, GST_STATE_READY);
    bool found = false;
    while (GstMessage *m = gst_bus_pop_filtered(bus, GST_MESSAGE_WARNING)) {
        GError *err = nullptr;
        gst_message_parse_warning(m, &err, nullptr);
        found = found || std::string(err->message).find("1234") != std::string::npos;
        g_error_free(err);
        gst_message_unref(m);
    }
    EXPECT_TRUE(found);
    gst_element_set_state(pipeline, GST_STATE_NULL);
    gst_object_unref(bus);
    gst_object_unref(pipeline);
}

// Deviations: COMMAND_INT is answered; REQUEST_PROTOCOL_VERSION gives PROTOCOL_VERSION; a
// target camera id that is not ours is refused; component ids 1-6 are refused.
TEST(MavlinkCamera, CommandIntProtocolVersionAndCameraIds)
{
    GroundStation gcs;
    Fixture f(cameraArgsFor(gcs));
    cht::synth::SequenceGenerator gen(cht::synth::defaultScene(kW, kH, 10, 1, 3));
    f.push(gen, 0);
    mav::CommandInt ci;
    ci.command = mav::kCmdRequestMessage;
    ci.targetSystem = 1;
    ci.targetComponent = mav::kCompIdCamera;
    ci.param1 = float(mav::kMsgCameraInformation);
    gcs.send(mav::kMsgCommandInt, mav::pack(ci), f.cameraPort);
    auto ack = gcs.ack(mav::kCmdRequestMessage);
    ASSERT_TRUE(ack);
    EXPECT_EQ(ack->result, mav::Result::Accepted);
    EXPECT_TRUE(gcs.waitFor(
        [](const mav::Frame &fr) { return fr.messageId == mav::kMsgCameraInformation; }));
    // TRACK_RECTANGLE in COMMAND_INT: param 5 (the target camera id) is x.
    const Box b = gen.truth(0, 0);
    ci = mav::CommandInt{};
    ci.command = mav::kCmdCameraTrackRectangle;
    ci.targetSystem = 1;
    ci.targetComponent = mav::kCompIdCamera;
    ci.param1 = float(b.x) / kW;
    ci.param2 = float(b.y) / kH;
    ci.param3 = float(b.x + b.width) / kW;
    ci.param4 = float(b.y + b.height) / kH;
    ci.x = 3; // an autopilot camera: not this one
    gcs.send(mav::kMsgCommandInt, mav::pack(ci), f.cameraPort);
    ack = gcs.ack(mav::kCmdCameraTrackRectangle);
    ASSERT_TRUE(ack);
    EXPECT_EQ(ack->result, mav::Result::Denied) << "target camera id 3";
    ci.x = mav::kCompIdCamera; // ours
    gcs.send(mav::kMsgCommandInt, mav::pack(ci), f.cameraPort);
    for (int i = 0; i < 100 && !(ack = gcs.ack(mav::kCmdCameraTrackRectangle, 30)); ++i)
        f.push(gen, 0);
    ASSERT_TRUE(ack);
    EXPECT_EQ(ack->result, mav::Result::Accepted);
    for (float id : {3.0f, 101.0f}) {
        gcs.send(mav::kMsgCommandLong, mav::pack(command(mav::kCmdCameraStopTracking, {id})),
            f.cameraPort);
        ack = gcs.ack(mav::kCmdCameraStopTracking);
        ASSERT_TRUE(ack);
        EXPECT_EQ(ack->result, mav::Result::Denied) << id;
    }
    f.push(gen, 1);
    EXPECT_EQ(f.targetCount(), 1u);

    gcs.send(mav::kMsgCommandLong, mav::pack(command(mav::kCmdRequestProtocolVersion, {1})),
        f.cameraPort);
    ack = gcs.ack(mav::kCmdRequestProtocolVersion);
    ASSERT_TRUE(ack);
    EXPECT_EQ(ack->result, mav::Result::Accepted);
    auto pv = gcs.waitFor(
        [](const mav::Frame &fr) { return fr.messageId == mav::kMsgProtocolVersion; });
    ASSERT_TRUE(pv);
    EXPECT_EQ(mav::unpackProtocolVersion(pv->payload).version, 200);
    EXPECT_EQ(mav::unpackProtocolVersion(pv->payload).maxVersion, 200);

    GstElement *e = gst_element_factory_make("mavlinkcamera", nullptr);
    const GLogFunc old = g_log_set_default_handler(
        [](const gchar *, GLogLevelFlags, const gchar *, gpointer) {}, nullptr);
    g_object_set(e, "component-id", 1u, nullptr);
    g_log_set_default_handler(old, nullptr);
    guint component = 0;
    g_object_get(e, "component-id", &component, nullptr);
    EXPECT_EQ(component, 100u) << "component ids 1-6 are not for MAVLink cameras";
    gst_object_unref(e);
}

// Deviation: the video stream is advertised (CAMERA_CAP_FLAGS_HAS_VIDEO_STREAM and
// VIDEO_STREAM_INFORMATION from video-uri).
TEST(MavlinkCamera, AdvertisesTheVideoStream)
{
    GroundStation gcs;
    Fixture f(cameraArgsFor(gcs, "video-uri=rtsp://127.0.0.1:8554/cam"));
    cht::synth::SequenceGenerator gen(cht::synth::defaultScene(kW, kH, 5, 1, 3));
    f.push(gen, 0);
    gcs.send(mav::kMsgCommandLong, mav::pack(command(mav::kCmdRequestCameraInformation, {1})),
        f.cameraPort);
    auto info = gcs.waitFor(
        [](const mav::Frame &fr) { return fr.messageId == mav::kMsgCameraInformation; });
    ASSERT_TRUE(info);
    EXPECT_TRUE(mav::unpackCameraInformation(info->payload).flags & mav::kCapVideoStream);
    for (std::uint16_t cmd : {mav::kCmdRequestMessage, mav::kCmdRequestVideoStreamInformation}) {
        gcs.send(mav::kMsgCommandLong,
            mav::pack(command(cmd,
                {cmd == mav::kCmdRequestMessage ? float(mav::kMsgVideoStreamInformation) : 0.0f})),
            f.cameraPort);
        auto ack = gcs.ack(cmd);
        ASSERT_TRUE(ack) << cmd;
        EXPECT_EQ(ack->result, mav::Result::Accepted) << cmd;
        auto v = gcs.waitFor(
            [](const mav::Frame &fr) { return fr.messageId == mav::kMsgVideoStreamInformation; });
        ASSERT_TRUE(v) << cmd;
        const auto vs = mav::unpackVideoStreamInformation(v->payload);
        EXPECT_EQ(vs.uri, "rtsp://127.0.0.1:8554/cam");
        EXPECT_EQ(vs.type, mav::kVideoStreamTypeRtsp);
        EXPECT_EQ(vs.resolutionH, kW);
        EXPECT_EQ(vs.resolutionV, kH);
        EXPECT_EQ(vs.streamId, 1);
        EXPECT_EQ(vs.count, 1);
        EXPECT_TRUE(vs.flags & mav::kVideoStreamRunning);
    }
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
