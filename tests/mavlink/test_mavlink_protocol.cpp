// SPDX-License-Identifier: LGPL-2.1-or-later
// Unit tests of the MAVLink 2 framing: CRC-16/MCRF4XX, frames byte for byte against vectors made
// by node-mavlink (an implementation nobody here wrote), resynchronisation and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "chtmavlink.h"

using namespace chtmavlink;

namespace
{

std::vector<std::uint8_t> hex(const std::string &s)
{
    std::vector<std::uint8_t> out;
    for (std::size_t i = 0; i + 1 < s.size(); i += 2)
        out.push_back(static_cast<std::uint8_t>(std::stoi(s.substr(i, 2), nullptr, 16)));
    return out;
}

// Made with node-mavlink 2.3.0: MavLinkProtocolV2(sysid, compid).serialize(message, seq).
const std::string kHeartbeat = "fd090000070164000000000000001e08000403223a"; // seq 7, 1/100
const std::string
    kTrackRectangle // COMMAND_LONG 2005 (0.25,0.5)-(0.75,1), to 1/100, seq 42, 255/190
    = "fd2000002affbe4c00000000803e0000003f0000403f0000803f000000000000000000000000d50701647805";
const std::string kStatus // CAMERA_TRACKING_IMAGE_STATUS active rectangle, seq 200, 1/100
    = "fd1f0000c801641301000000c07f0000c07f0000c07f0000003e0000803e0000003f0000403f010204daf8";

std::vector<Frame> parseAll(Parser &p, const std::vector<std::uint8_t> &bytes)
{
    std::vector<Frame> frames;
    p.feed(bytes.data(), bytes.size(), [&](const Frame &f) { frames.push_back(f); });
    return frames;
}

} // namespace

TEST(MavlinkCrc, CheckValueOfMcrf4xx)
{
    // The catalogue check value of CRC-16/MCRF4XX over "123456789".
    const std::string s = "123456789";
    EXPECT_EQ(crc16(reinterpret_cast<const std::uint8_t *>(s.data()), s.size()), 0x6F91);
    EXPECT_EQ(crc16(nullptr, 0), 0xFFFF);
}

TEST(MavlinkCrc, KnownCrcExtras)
{
    EXPECT_EQ(messageInfo(kMsgHeartbeat)->crcExtra, 50);
    EXPECT_EQ(messageInfo(kMsgCommandLong)->crcExtra, 152);
    EXPECT_EQ(messageInfo(kMsgCommandAck)->crcExtra, 143);
    EXPECT_EQ(messageInfo(kMsgCameraInformation)->crcExtra, 92);
    EXPECT_EQ(messageInfo(kMsgCameraTrackingImageStatus)->crcExtra, 126);
    EXPECT_EQ(messageInfo(33), nullptr);
}

TEST(MavlinkFrame, EncodesLikeNodeMavlink)
{
    Heartbeat hb;
    EXPECT_EQ(encodeFrame(7, 1, kCompIdCamera, kMsgHeartbeat, pack(hb)), hex(kHeartbeat));

    CommandLong c;
    c.command = kCmdCameraTrackRectangle;
    c.param[0] = 0.25f;
    c.param[1] = 0.5f;
    c.param[2] = 0.75f;
    c.param[3] = 1.0f;
    c.targetSystem = 1;
    c.targetComponent = 100;
    // The trailing zero (confirmation) is trimmed, as MAVLink 2 asks.
    EXPECT_EQ(encodeFrame(42, 255, 190, kMsgCommandLong, pack(c)), hex(kTrackRectangle));

    CameraTrackingImageStatus s;
    s.pointX = s.pointY = s.radius = std::nanf("");
    s.recTopX = 0.125f;
    s.recTopY = 0.25f;
    s.recBottomX = 0.5f;
    s.recBottomY = 0.75f;
    s.trackingStatus = kTrackingActive;
    s.trackingMode = kTrackingModeRectangle;
    s.targetData = kTargetDataInStatus;
    EXPECT_EQ(encodeFrame(200, 1, 100, kMsgCameraTrackingImageStatus, pack(s)), hex(kStatus));
    EXPECT_TRUE(encodeFrame(0, 1, 1, 33, {1, 2, 3}).empty()) << "unknown message";
}

TEST(MavlinkFrame, DecodesNodeMavlinkFrames)
{
    Parser p;
    const auto frames = parseAll(p, hex(kTrackRectangle));
    ASSERT_EQ(frames.size(), 1u);
    EXPECT_EQ(frames[0].sequence, 42);
    EXPECT_EQ(frames[0].systemId, 255);
    EXPECT_EQ(frames[0].componentId, 190);
    ASSERT_EQ(frames[0].messageId, kMsgCommandLong);
    ASSERT_EQ(frames[0].payload.size(), 33u) << "zero-extended";
    const CommandLong c = unpackCommandLong(frames[0].payload);
    EXPECT_EQ(c.command, kCmdCameraTrackRectangle);
    EXPECT_FLOAT_EQ(c.param[0], 0.25f);
    EXPECT_FLOAT_EQ(c.param[3], 1.0f);
    EXPECT_EQ(c.targetSystem, 1);
    EXPECT_EQ(c.targetComponent, 100);
    EXPECT_EQ(c.confirmation, 0);

    const auto st = parseAll(p, hex(kStatus));
    ASSERT_EQ(st.size(), 1u);
    const CameraTrackingImageStatus s = unpackCameraTrackingImageStatus(st[0].payload);
    EXPECT_TRUE(std::isnan(s.pointX));
    EXPECT_FLOAT_EQ(s.recBottomY, 0.75f);
    EXPECT_EQ(s.trackingStatus, kTrackingActive);
    EXPECT_EQ(s.cameraDeviceId, 0);
    EXPECT_EQ(p.stats().frames, 2u);
    EXPECT_EQ(p.stats().badFrames, 0u);
}

TEST(MavlinkFrame, RoundTripsEveryMessage)
{
    CameraInformation info;
    info.flags = kCapTrackingPoint | kCapTrackingRectangle;
    info.vendorName = "colorhisttrack";
    info.modelName = std::string(40, 'm'); // longer than the field: cut to 32
    info.resolutionH = 320;
    info.resolutionV = 240;
    info.camDefinitionUri = "";
    CommandAck ack;
    ack.command = kCmdCameraStopTracking;
    ack.result = Result::Denied;
    ack.targetSystem = 255;
    ack.targetComponent = 190;
    std::vector<std::uint8_t> stream;
    for (const auto &f : {encodeFrame(1, 2, 3, kMsgCameraInformation, pack(info)),
             encodeFrame(2, 2, 3, kMsgCommandAck, pack(ack))})
        stream.insert(stream.end(), f.begin(), f.end());
    Parser p;
    const auto frames = parseAll(p, stream);
    ASSERT_EQ(frames.size(), 2u);
    const CameraInformation back = unpackCameraInformation(frames[0].payload);
    EXPECT_EQ(back.flags, 1536u);
    EXPECT_EQ(back.vendorName, "colorhisttrack");
    EXPECT_EQ(back.modelName, std::string(32, 'm'));
    EXPECT_EQ(back.resolutionH, 320);
    const CommandAck a = unpackCommandAck(frames[1].payload);
    EXPECT_EQ(a.command, kCmdCameraStopTracking);
    EXPECT_EQ(a.result, Result::Denied);
    EXPECT_EQ(a.targetComponent, 190);
}

TEST(MavlinkParser, SkipsGarbageBadCrcAndUnknownMessages)
{
    auto good = hex(kHeartbeat);
    auto bad = good;
    bad[12] ^= 0x40; // a payload bit flipped: CRC fails
    // An unknown message id (33, GLOBAL_POSITION_INT) whose CRC we cannot check.
    std::vector<std::uint8_t> unknown = {0xFD, 2, 0, 0, 0, 1, 1, 33, 0, 0, 9, 9, 0x12, 0x34};
    // A frame with an incompatibility flag we do not know.
    auto flagged = good;
    flagged[2] = 0x04;
    std::vector<std::uint8_t> stream = {0x00, 0x11, 0x22};
    for (const auto *part : {&bad, &good, &unknown, &flagged, &good})
        stream.insert(stream.end(), part->begin(), part->end());
    Parser p;
    const auto frames = parseAll(p, stream);
    EXPECT_EQ(frames.size(), 2u);
    EXPECT_EQ(p.stats().frames, 2u);
    EXPECT_GE(p.stats().badFrames, 2u);
    EXPECT_EQ(p.stats().unknownFrames, 1u);
    EXPECT_GE(p.stats().garbageBytes, 3u);
}

TEST(MavlinkParser, AssemblesAStreamByteByByte)
{
    const auto good = hex(kStatus);
    Parser p;
    int n = 0;
    for (int rep = 0; rep < 3; ++rep)
        for (std::uint8_t b : good)
            p.feed(&b, 1, [&](const Frame &f) {
                EXPECT_EQ(f.messageId, kMsgCameraTrackingImageStatus);
                ++n;
            });
    EXPECT_EQ(n, 3);
    EXPECT_EQ(p.stats().badFrames, 0u);
}

TEST(MavlinkParser, ADatagramCutShortIsBadAndForgotten)
{
    const auto good = hex(kHeartbeat);
    Parser p;
    int n = 0;
    auto count = [&](const Frame &) { ++n; };
    p.feedDatagram(good.data(), good.size() - 3, count);
    EXPECT_EQ(n, 0);
    EXPECT_EQ(p.stats().badFrames, 1u);
    p.feedDatagram(good.data(), good.size(), count);
    EXPECT_EQ(n, 1);
}

TEST(MavlinkParser, MavlinkOneFramesAreRead)
{
    // A MAVLink 1 HEARTBEAT: FE len seq sys comp msgid payload crc (CRC_EXTRA 50 as well).
    std::vector<std::uint8_t> f = {0xFE, 9, 5, 255, 190, 0, 0, 0, 0, 0, 6, 8, 0, 0, 3};
    std::uint16_t crc = crc16(f.data() + 1, f.size() - 1);
    crc = crcAccumulate(50, crc);
    f.push_back(static_cast<std::uint8_t>(crc & 0xFF));
    f.push_back(static_cast<std::uint8_t>(crc >> 8));
    Parser p;
    const auto frames = parseAll(p, f);
    ASSERT_EQ(frames.size(), 1u);
    EXPECT_EQ(frames[0].version, 1);
    EXPECT_EQ(frames[0].systemId, 255);
    EXPECT_EQ(unpackHeartbeat(frames[0].payload).type, 6);
}

TEST(MavlinkParser, RandomBytesNeverCrashAndNeverForgeFrames)
{
    std::mt19937 rng(5);
    Parser p;
    std::uint64_t frames = 0;
    for (int i = 0; i < 2000; ++i) {
        std::vector<std::uint8_t> junk(1 + rng() % 300);
        for (auto &b : junk)
            b = static_cast<std::uint8_t>(rng() % 4 == 0 ? kMagicV2 : rng());
        if (i % 2)
            p.feed(junk.data(), junk.size(), [&](const Frame &) { ++frames; });
        else
            p.feedDatagram(junk.data(), junk.size(), [&](const Frame &) { ++frames; });
    }
    // A random frame passes a 16-bit CRC about once in 65536 tries: a handful at most.
    EXPECT_LT(frames, 5u);
    // And a good frame after all that junk is still read.
    const auto good = hex(kHeartbeat);
    int n = 0;
    p.feedDatagram(good.data(), good.size(), [&](const Frame &) { ++n; });
    EXPECT_EQ(n, 1);
}

// --- issue 20: MAVLink 1 lengths, signing, the new messages, the checks of network input ---

namespace
{

const std::string kKeyHex = "000102030405060708090a0b0c0d0e0f101112131415161718191a1b1c1d1e1f";
// Made with node-mavlink 2.3.0: MavLinkProtocolV2(255, 190, IFLAG_SIGNED).serialize(
// REQUEST_MESSAGE(259) to 1/100, seq 5), then .sign(buffer, 3, key, Date.UTC(2026, 0, 1)).
const std::string kSignedRequest = "fd20010005ffbe4c00000080814300000000000000000000000000000000"
                                   "000000000000000000020164aecf0300e03cd6921f1bb46b9365a3";
constexpr std::uint64_t kSignedTimestamp = 34715520000000; // 2026-01-01 in 10 us since 2015
// COMMAND_INT 2005 (param1 0.25, x 100) to 1/100, seq 9, from 255/190.
const std::string kCommandInt
    = "fd20000009ffbe4b00000000803e000000000000000000000000640000000000000000000000d5070164429e";

std::vector<std::uint8_t> v1Frame(std::uint8_t msgid, std::vector<std::uint8_t> payload)
{
    std::vector<std::uint8_t> f(6 + payload.size());
    f[0] = 0xFE;
    f[1] = static_cast<std::uint8_t>(payload.size());
    f[2] = 1;
    f[3] = 255;
    f[4] = 190;
    f[5] = msgid;
    std::copy(payload.begin(), payload.end(), f.begin() + 6);
    std::uint16_t crc = crc16(f.data() + 1, f.size() - 1);
    crc = crcAccumulate(messageInfo(msgid)->crcExtra, crc);
    f.push_back(static_cast<std::uint8_t>(crc & 0xFF));
    f.push_back(static_cast<std::uint8_t>(crc >> 8));
    return f;
}

} // namespace

TEST(MavlinkParser, MavlinkOneLengthsAreFixed)
{
    Parser p;
    // Issue 20: a 5-byte MAVLink 1 COMMAND_LONG (with a valid CRC) was accepted.
    EXPECT_TRUE(parseAll(p, v1Frame(kMsgCommandLong, {1, 2, 3, 4, 5})).empty());
    EXPECT_GE(p.stats().badFrames, 1u);
    EXPECT_EQ(parseAll(p, v1Frame(kMsgCommandLong, std::vector<std::uint8_t>(33, 0))).size(), 1u);
    // MAVLink 1 has no extensions: COMMAND_ACK is 3 bytes there, 10 is too long.
    EXPECT_EQ(parseAll(p, v1Frame(kMsgCommandAck, {0x4d, 0x02, 0})).size(), 1u);
    EXPECT_TRUE(parseAll(p, v1Frame(kMsgCommandAck, std::vector<std::uint8_t>(10, 1))).empty());
}

TEST(MavlinkFrame, EncodesMavlinkOneAtTheFixedLength)
{
    CommandAck ack;
    ack.command = kCmdRequestCameraInformation;
    ack.result = Result::Accepted;
    ack.targetSystem = 255;
    const auto f = encodeFrameV1(4, 1, 100, kMsgCommandAck, pack(ack));
    ASSERT_EQ(f.size(), 6u + 3u + 2u);
    EXPECT_EQ(f[0], kMagicV1);
    EXPECT_EQ(f[1], 3);
    Parser p;
    const auto frames = parseAll(p, f);
    ASSERT_EQ(frames.size(), 1u);
    EXPECT_EQ(frames[0].version, 1);
    EXPECT_EQ(unpackCommandAck(frames[0].payload).command, kCmdRequestCameraInformation);
    EXPECT_TRUE(encodeFrameV1(0, 1, 100, kMsgCameraInformation, {}).empty()) << "id above 255";
}

TEST(MavlinkFrame, FindsAFrameAfterMuchGarbageInOneDatagram)
{
    std::vector<std::uint8_t> d(3000, 0x55);
    const auto f = hex(kCommandInt);
    d.insert(d.end(), f.begin(), f.end());
    Parser p;
    std::vector<Frame> frames;
    p.feedDatagram(d.data(), d.size(), [&](const Frame &fr) { frames.push_back(fr); });
    ASSERT_EQ(frames.size(), 1u);
    EXPECT_EQ(frames[0].messageId, kMsgCommandInt);
}

TEST(MavlinkSigning, ChecksNodeMavlinkSignaturesAndSignsLikeIt)
{
    const SigningKey key = *parseSigningKey(kKeyHex);
    Parser p;
    const auto frames = parseAll(p, hex(kSignedRequest));
    ASSERT_EQ(frames.size(), 1u);
    const Frame &f = frames[0];
    EXPECT_TRUE(f.isSigned);
    EXPECT_EQ(f.linkId, 3);
    EXPECT_EQ(f.timestamp, kSignedTimestamp);
    EXPECT_TRUE(checkSignature(f, key));
    SigningKey other = key;
    other[31] ^= 0x80;
    EXPECT_FALSE(checkSignature(f, other));
    // The same frame signed here, byte for byte.
    const Sign sign{key, 3, kSignedTimestamp};
    EXPECT_EQ(encodeFrame(5, 255, 190, kMsgCommandLong, f.payload, &sign), hex(kSignedRequest));
    EXPECT_FALSE(parseSigningKey("00"));
    EXPECT_FALSE(parseSigningKey(std::string(64, 'g')));
}

TEST(MavlinkSigning, SignerFollowsTheSpecsTimestampAndStreamRules)
{
    const SigningKey key = *parseSigningKey(kKeyHex);
    Signer signer(key);
    const std::uint64_t now = kSignedTimestamp + 100;
    auto frame = [&](std::uint8_t system, std::uint8_t link, std::uint64_t ts,
                     bool withKey = true) {
        SigningKey k = key;
        if (!withKey)
            k[0] ^= 1;
        const Sign s{k, link, ts};
        Parser p;
        return parseAll(p, encodeFrame(0, system, 190, kMsgHeartbeat, pack(Heartbeat{}), &s))[0];
    };
    using V = Signer::Verdict;
    Parser p;
    EXPECT_EQ(signer.check(
                  parseAll(p, encodeFrame(0, 255, 190, kMsgHeartbeat, pack(Heartbeat{})))[0], now),
        V::Unsigned);
    EXPECT_EQ(signer.check(frame(255, 0, now, false), now), V::BadSignature);
    EXPECT_EQ(signer.check(frame(255, 0, now), now), V::Accepted);
    EXPECT_EQ(signer.check(frame(255, 0, now), now), V::Replayed) << "the same timestamp";
    EXPECT_EQ(signer.check(frame(255, 0, now - 5), now), V::Replayed) << "an older one";
    EXPECT_EQ(signer.check(frame(255, 0, now + 1), now), V::Accepted);
    // Another link id (or system) is another stream with a timestamp of its own ...
    EXPECT_EQ(signer.check(frame(255, 1, now - 50), now), V::Accepted);
    // ... but a new stream may not start more than a minute behind the local timestamp.
    EXPECT_EQ(signer.check(frame(254, 0, now - 6000001), now), V::TooOld);
    EXPECT_EQ(signer.check(frame(254, 0, now - 5999000), now), V::Accepted);
    // Outgoing timestamps never go backwards, even if the clock does.
    const Sign a = signer.next(now + 10), b = signer.next(now);
    EXPECT_GT(b.timestamp, a.timestamp);
    EXPECT_GE(a.timestamp, now + 10);
    // The local timestamp follows the newest accepted one.
    EXPECT_EQ(signer.check(frame(253, 0, now + 1000000000), now), V::Accepted);
    EXPECT_EQ(signer.check(frame(252, 0, now + 10), now), V::TooOld);
    EXPECT_EQ(signingTimestamp(1420070400LL * 1000000 + 1000), 100u);
}

TEST(MavlinkFrame, NewMessagesRoundTripAndDecodeNodeMavlink)
{
    Parser p;
    auto frames = parseAll(p, hex(kCommandInt));
    ASSERT_EQ(frames.size(), 1u);
    const CommandInt ci = unpackCommandInt(frames[0].payload);
    EXPECT_EQ(ci.command, kCmdCameraTrackRectangle);
    EXPECT_FLOAT_EQ(ci.param1, 0.25f);
    EXPECT_EQ(ci.x, 100);
    EXPECT_EQ(ci.targetComponent, 100);
    const CommandLong cl = toCommandLong(ci);
    EXPECT_FLOAT_EQ(cl.param[4], 100.0f);
    EXPECT_EQ(cl.command, kCmdCameraTrackRectangle);

    VideoStreamInformation v;
    v.uri = "rtsp://10.0.0.1:8554/cam";
    v.resolutionH = 640;
    v.framerate = 30;
    v.flags = kVideoStreamRunning;
    ProtocolVersion pv;
    pv.specVersionHash[7] = 9;
    std::vector<std::uint8_t> stream;
    for (const auto &f : {encodeFrame(1, 1, 100, kMsgVideoStreamInformation, pack(v)),
             encodeFrame(2, 1, 100, kMsgProtocolVersion, pack(pv)),
             encodeFrame(3, 1, 100, kMsgMessageInterval, pack(MessageInterval{-1, 275}))})
        stream.insert(stream.end(), f.begin(), f.end());
    frames = parseAll(p, stream);
    ASSERT_EQ(frames.size(), 3u);
    const auto vb = unpackVideoStreamInformation(frames[0].payload);
    EXPECT_EQ(vb.uri, v.uri);
    EXPECT_EQ(vb.resolutionH, 640);
    EXPECT_FLOAT_EQ(vb.framerate, 30);
    EXPECT_EQ(unpackProtocolVersion(frames[1].payload).specVersionHash[7], 9);
    EXPECT_EQ(unpackProtocolVersion(frames[1].payload).version, 200);
    EXPECT_EQ(unpackMessageInterval(frames[2].payload).intervalUs, -1);
    EXPECT_EQ(unpackMessageInterval(frames[2].payload).messageId, 275);
}

TEST(MavlinkChecks, SystemListsAndAddressFilters)
{
    std::string error;
    EXPECT_EQ(*parseSystemList("", &error), std::vector<std::uint8_t>{});
    EXPECT_EQ(
        *parseSystemList("255, 250-252", &error), (std::vector<std::uint8_t>{255, 250, 251, 252}));
    for (const char *bad : {"0", "256", "a", "5-3", "1,,2", "-4", "1-"})
        EXPECT_FALSE(parseSystemList(bad, &error)) << bad;
    const auto any = *parseAddressFilter("", &error);
    EXPECT_TRUE(any.matches(0x01020304));
    const auto net = *parseAddressFilter("192.168.1.0/24", &error);
    EXPECT_TRUE(net.matches(0xC0A80107));
    EXPECT_FALSE(net.matches(0xC0A80207));
    const auto host = *parseAddressFilter("127.0.0.1", &error);
    EXPECT_TRUE(host.matches(0x7F000001));
    EXPECT_FALSE(host.matches(0x7F000002));
    for (const char *bad : {"1.2.3", "1.2.3.4/33", "1.2.3.256", "localhost", "1.2.3.4/"})
        EXPECT_FALSE(parseAddressFilter(bad, &error)) << bad;
}

TEST(MavlinkChecks, IntervalsAndPeriodsCannotOverflow)
{
    // Issue 20: 9.3e15 us and more were accepted and overflowed the clock's duration.
    for (float us :
        {9.3e15f, 1e30f, std::numeric_limits<float>::infinity(), std::nanf(""), -5.0f, 1000.0f})
        EXPECT_FALSE(rateFromInterval(us, 10, 1.0 / 3600, 100)) << us;
    EXPECT_DOUBLE_EQ(*rateFromInterval(-1, 10, 1.0 / 3600, 100), 0);
    EXPECT_DOUBLE_EQ(*rateFromInterval(0, 10, 1.0 / 3600, 100), 10);
    EXPECT_DOUBLE_EQ(*rateFromInterval(200000, 10, 1.0 / 3600, 100), 5);
    constexpr std::int64_t kHour = 3600LL * 1000000000LL;
    EXPECT_EQ(periodNanoseconds(1e-12, 100, kHour), kHour);
    EXPECT_EQ(periodNanoseconds(0, 100, kHour), kHour);
    EXPECT_EQ(periodNanoseconds(std::nan(""), 100, kHour), kHour);
    EXPECT_EQ(periodNanoseconds(1e9, 100, kHour), 10000000) << "never faster than 100 Hz";
    EXPECT_EQ(periodNanoseconds(10, 100, kHour), 100000000);
}
