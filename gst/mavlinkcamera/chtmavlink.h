// SPDX-License-Identifier: LGPL-2.1-or-later
// MAVLink 2 framing and the few messages of the camera tracking protocol, without GStreamer:
// CRC-16/MCRF4XX with each message's CRC_EXTRA, a resynchronising stream parser, pack/unpack,
// MAVLink 2 message signing, and the checks a camera applies to what the network sends.
// Every layout and CRC_EXTRA here is checked against npm mavlink-mappings by
// tests/mavlink/check-layouts.cjs.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

namespace chtmavlink
{

constexpr std::uint8_t kMagicV2 = 0xFD;
constexpr std::uint8_t kMagicV1 = 0xFE;
constexpr std::size_t kHeaderV2 = 10; // magic .. msgid
constexpr std::size_t kHeaderV1 = 6;
constexpr std::size_t kChecksum = 2;
constexpr std::size_t kSignature = 13;
constexpr std::uint8_t kIncompatSigned = 0x01;

// Message ids (common.xml).
constexpr std::uint32_t kMsgHeartbeat = 0;
constexpr std::uint32_t kMsgCommandInt = 75;
constexpr std::uint32_t kMsgCommandLong = 76;
constexpr std::uint32_t kMsgCommandAck = 77;
constexpr std::uint32_t kMsgMessageInterval = 244;
constexpr std::uint32_t kMsgCameraInformation = 259;
constexpr std::uint32_t kMsgVideoStreamInformation = 269;
constexpr std::uint32_t kMsgCameraTrackingImageStatus = 275;
constexpr std::uint32_t kMsgProtocolVersion = 300;

// Commands (MAV_CMD).
constexpr std::uint16_t kCmdGetMessageInterval = 510;
constexpr std::uint16_t kCmdSetMessageInterval = 511;
constexpr std::uint16_t kCmdRequestMessage = 512;
constexpr std::uint16_t kCmdRequestProtocolVersion = 519;
constexpr std::uint16_t kCmdRequestCameraInformation = 521;
constexpr std::uint16_t kCmdRequestVideoStreamInformation = 2504;
constexpr std::uint16_t kCmdCameraTrackPoint = 2004;
constexpr std::uint16_t kCmdCameraTrackRectangle = 2005;
constexpr std::uint16_t kCmdCameraStopTracking = 2010;

// MAV_RESULT.
enum class Result : std::uint8_t {
    Accepted = 0,
    TemporarilyRejected = 1,
    Denied = 2,
    Unsupported = 3,
    Failed = 4,
};

// Other enums used here.
constexpr std::uint8_t kTypeCamera = 30; // MAV_TYPE_CAMERA
constexpr std::uint8_t kAutopilotInvalid = 8; // MAV_AUTOPILOT_INVALID
constexpr std::uint8_t kStateActive = 4; // MAV_STATE_ACTIVE
constexpr std::uint8_t kCompIdCamera = 100; // MAV_COMP_ID_CAMERA
constexpr std::uint32_t kCapVideoStream = 256; // CAMERA_CAP_FLAGS_HAS_VIDEO_STREAM
constexpr std::uint32_t kCapTrackingPoint = 512; // CAMERA_CAP_FLAGS_HAS_TRACKING_POINT
constexpr std::uint32_t kCapTrackingRectangle = 1024; // CAMERA_CAP_FLAGS_HAS_TRACKING_RECTANGLE
// CAMERA_TRACKING_STATUS_FLAGS (a bitmask).
constexpr std::uint8_t kTrackingIdle = 0;
constexpr std::uint8_t kTrackingActive = 1;
constexpr std::uint8_t kTrackingCoasting = 8;
// CAMERA_TRACKING_MODE and CAMERA_TRACKING_TARGET_DATA.
constexpr std::uint8_t kTrackingModeNone = 0;
constexpr std::uint8_t kTrackingModePoint = 1;
constexpr std::uint8_t kTrackingModeRectangle = 2;
constexpr std::uint8_t kTargetDataInStatus = 4;
constexpr std::uint8_t kVideoStreamTypeRtsp = 0; // VIDEO_STREAM_TYPE_RTSP
constexpr std::uint16_t kVideoStreamRunning = 1; // VIDEO_STREAM_STATUS_FLAGS_RUNNING

// What the parser needs to know of a message: its CRC_EXTRA and payload length.
struct MessageInfo {
    std::uint32_t id;
    const char *name;
    std::uint8_t crcExtra;
    std::uint8_t length; // with extension fields: the most a sender may send
    std::uint8_t baseLength; // without them: the MAVLink 1 length (fixed there)
};

// The known messages, or nullptr.
const MessageInfo *messageInfo(std::uint32_t id);

// CRC-16/MCRF4XX (X.25 polynomial 0x1021 reflected, init 0xFFFF, no final xor), as MAVLink uses.
std::uint16_t crcAccumulate(std::uint8_t byte, std::uint16_t crc);
std::uint16_t crc16(const std::uint8_t *data, std::size_t size, std::uint16_t crc = 0xFFFF);

using SigningKey = std::array<std::uint8_t, 32>;

struct Frame {
    int version = 2;
    std::uint8_t sequence = 0;
    std::uint8_t systemId = 0;
    std::uint8_t componentId = 0;
    std::uint32_t messageId = 0;
    // The payload zero-extended to the message's full length (MAVLink 2 trims trailing zeros).
    std::vector<std::uint8_t> payload;
    // MAVLink 2 signing: whether the frame carries a signature, its link id and timestamp (in
    // 10 us since 2015-01-01), and the frame's bytes as received (for checkSignature).
    bool isSigned = false;
    std::uint8_t linkId = 0;
    std::uint64_t timestamp = 0;
    std::vector<std::uint8_t> raw;
};

// The signature of a MAVLink 2 frame, as the signing spec defines it: the first 6 bytes of
// SHA-256(key, header and payload and CRC, link id, timestamp). `frame` is the whole frame up
// to and including the CRC.
std::array<std::uint8_t, 6> signature(const SigningKey &key, const std::uint8_t *frame,
    std::size_t size, std::uint8_t linkId, std::uint64_t timestamp);
// Whether a signed frame's signature matches `key`.
bool checkSignature(const Frame &f, const SigningKey &key);

// How to sign a frame being encoded.
struct Sign {
    SigningKey key{};
    std::uint8_t linkId = 0;
    std::uint64_t timestamp = 0;
};

// A MAVLink 2 frame of `payload` (trailing zero bytes trimmed, as the protocol asks), signed
// when `sign` is given. The message must be known (its CRC_EXTRA is needed); returns an empty
// vector otherwise.
std::vector<std::uint8_t> encodeFrame(std::uint8_t sequence, std::uint8_t systemId,
    std::uint8_t componentId, std::uint32_t messageId, const std::vector<std::uint8_t> &payload,
    const Sign *sign = nullptr);
// A MAVLink 1 frame: the base payload at its fixed length. Empty for messages above id 255.
std::vector<std::uint8_t> encodeFrameV1(std::uint8_t sequence, std::uint8_t systemId,
    std::uint8_t componentId, std::uint32_t messageId, const std::vector<std::uint8_t> &payload);

// What parseFrame found at the start of the input.
enum class ParseOutcome {
    Frame, // a valid frame of a known message: `out` is filled
    NeedMore, // a frame starts here but is not complete
    Garbage, // bytes before a start marker: skip `consumed` bytes
    BadFrame, // a start marker, but bad CRC, bad length or unknown flags: skip `consumed` (1)
    Unknown, // a frame of a message we do not know (CRC cannot be checked): skip it whole
};

// Parses at most one frame from the start of `data` (a pure function, safe for any input:
// the fuzz target calls it). Sets `consumed` to the bytes to drop before the next call.
ParseOutcome parseFrame(
    const std::uint8_t *data, std::size_t size, Frame &out, std::size_t &consumed);

// Counts of what a Parser saw.
struct ParserStats {
    std::uint64_t frames = 0;
    std::uint64_t badFrames = 0; // CRC failures, bad lengths, unknown flags, truncated datagrams
    std::uint64_t garbageBytes = 0;
    std::uint64_t unknownFrames = 0;
};

// A byte-stream parser (serial lines) that also takes whole datagrams (UDP: a frame cut short
// at the end of a datagram is bad, not kept for the next one).
class Parser
{
public:
    using Callback = std::function<void(const Frame &)>;
    void feed(const std::uint8_t *data, std::size_t size, const Callback &onFrame);
    void feedDatagram(const std::uint8_t *data, std::size_t size, const Callback &onFrame);
    const ParserStats &stats() const { return stats_; }
    void reset();

private:
    std::vector<std::uint8_t> buffer_;
    ParserStats stats_;
};

// Little-endian payload writer and reader.
class Writer
{
public:
    explicit Writer(std::size_t length)
        : data_(length, 0)
    {
    }
    Writer &u8(std::size_t offset, std::uint8_t v);
    Writer &u16(std::size_t offset, std::uint16_t v);
    Writer &u32(std::size_t offset, std::uint32_t v);
    Writer &i32(std::size_t offset, std::int32_t v);
    Writer &f32(std::size_t offset, float v);
    Writer &text(std::size_t offset, std::size_t capacity, const std::string &s);
    std::vector<std::uint8_t> take() { return std::move(data_); }

private:
    std::vector<std::uint8_t> data_;
};

// Readers of a zero-extended payload (offsets past the end read 0).
std::uint8_t readU8(const std::vector<std::uint8_t> &p, std::size_t offset);
std::uint16_t readU16(const std::vector<std::uint8_t> &p, std::size_t offset);
std::uint32_t readU32(const std::vector<std::uint8_t> &p, std::size_t offset);
float readF32(const std::vector<std::uint8_t> &p, std::size_t offset);

struct Heartbeat {
    std::uint32_t customMode = 0;
    std::uint8_t type = kTypeCamera;
    std::uint8_t autopilot = kAutopilotInvalid;
    std::uint8_t baseMode = 0;
    std::uint8_t systemStatus = kStateActive;
    std::uint8_t mavlinkVersion = 3;
};
std::vector<std::uint8_t> pack(const Heartbeat &m);
Heartbeat unpackHeartbeat(const std::vector<std::uint8_t> &payload);

struct CommandLong {
    float param[7] = {0, 0, 0, 0, 0, 0, 0};
    std::uint16_t command = 0;
    std::uint8_t targetSystem = 0;
    std::uint8_t targetComponent = 0;
    std::uint8_t confirmation = 0;
};
std::vector<std::uint8_t> pack(const CommandLong &m);
CommandLong unpackCommandLong(const std::vector<std::uint8_t> &payload);

struct CommandInt {
    float param1 = 0, param2 = 0, param3 = 0, param4 = 0;
    std::int32_t x = 0, y = 0;
    float z = 0;
    std::uint16_t command = 0;
    std::uint8_t targetSystem = 0, targetComponent = 0;
    std::uint8_t frame = 0, current = 0, autocontinue = 0;
};
std::vector<std::uint8_t> pack(const CommandInt &m);
CommandInt unpackCommandInt(const std::vector<std::uint8_t> &payload);
// COMMAND_INT as the equivalent COMMAND_LONG (x, y and z are params 5 to 7: the camera commands
// carry no position).
CommandLong toCommandLong(const CommandInt &m);

struct MessageInterval {
    std::int32_t intervalUs = 0; // -1: not sent; 0: not available
    std::uint16_t messageId = 0;
};
std::vector<std::uint8_t> pack(const MessageInterval &m);
MessageInterval unpackMessageInterval(const std::vector<std::uint8_t> &payload);

struct ProtocolVersion {
    std::uint16_t version = 200, minVersion = 100, maxVersion = 200;
    std::array<std::uint8_t, 8> specVersionHash{}, libraryVersionHash{};
};
std::vector<std::uint8_t> pack(const ProtocolVersion &m);
ProtocolVersion unpackProtocolVersion(const std::vector<std::uint8_t> &payload);

struct VideoStreamInformation {
    float framerate = 0;
    std::uint32_t bitrate = 0;
    std::uint16_t flags = 0, resolutionH = 0, resolutionV = 0, rotation = 0, hfov = 0;
    std::uint8_t streamId = 1, count = 1, type = kVideoStreamTypeRtsp;
    std::string name; // at most 32 bytes
    std::string uri; // at most 160 bytes
    std::uint8_t encoding = 0; // VIDEO_STREAM_ENCODING; 0 = unknown
    std::uint8_t cameraDeviceId = 0;
};
std::vector<std::uint8_t> pack(const VideoStreamInformation &m);
VideoStreamInformation unpackVideoStreamInformation(const std::vector<std::uint8_t> &payload);

struct CommandAck {
    std::uint16_t command = 0;
    Result result = Result::Accepted;
    std::uint8_t progress = 0;
    std::int32_t resultParam2 = 0;
    std::uint8_t targetSystem = 0;
    std::uint8_t targetComponent = 0;
};
std::vector<std::uint8_t> pack(const CommandAck &m);
CommandAck unpackCommandAck(const std::vector<std::uint8_t> &payload);

struct CameraInformation {
    std::uint32_t timeBootMs = 0;
    std::uint32_t firmwareVersion = 0;
    float focalLength = 0, sensorSizeH = 0, sensorSizeV = 0;
    std::uint32_t flags = 0;
    std::uint16_t resolutionH = 0, resolutionV = 0;
    std::uint16_t camDefinitionVersion = 0;
    std::string vendorName, modelName; // at most 32 bytes each
    std::uint8_t lensId = 0;
    std::string camDefinitionUri; // at most 140 bytes
    std::uint8_t gimbalDeviceId = 0;
    std::uint8_t cameraDeviceId = 0;
};
std::vector<std::uint8_t> pack(const CameraInformation &m);
CameraInformation unpackCameraInformation(const std::vector<std::uint8_t> &payload);

struct CameraTrackingImageStatus {
    float pointX = 0, pointY = 0, radius = 0; // NaN when unknown
    float recTopX = 0, recTopY = 0, recBottomX = 0, recBottomY = 0;
    std::uint8_t trackingStatus = kTrackingIdle;
    std::uint8_t trackingMode = kTrackingModeNone;
    std::uint8_t targetData = 0;
    std::uint8_t cameraDeviceId = 0;
};
std::vector<std::uint8_t> pack(const CameraTrackingImageStatus &m);
CameraTrackingImageStatus unpackCameraTrackingImageStatus(const std::vector<std::uint8_t> &payload);

// --- what a camera checks of what the network sends ---

// A signing key from 64 hex digits; nullopt for anything else.
std::optional<SigningKey> parseSigningKey(const std::string &hex);

// Microseconds since the Unix epoch -> the signing timestamp (10 us since 2015-01-01 GMT).
std::uint64_t signingTimestamp(std::int64_t unixMicroseconds);

// MAVLink 2 signing as the spec (guide/message_signing.md) has it: an incoming frame is
// accepted only when signed with the key, with a timestamp newer than the last one of the
// same stream (system id, component id, link id), and for a new stream not more than a minute
// behind the local timestamp; the local timestamp follows the wall clock and the newest
// accepted timestamp. Outgoing frames get a timestamp that never goes backwards.
class Signer
{
public:
    enum class Verdict { Accepted, Unsigned, BadSignature, Replayed, TooOld };
    explicit Signer(const SigningKey &key, std::uint8_t linkId = 0)
        : key_(key)
        , linkId_(linkId)
    {
    }
    // `now`: the local wall clock as a signing timestamp.
    Verdict check(const Frame &f, std::uint64_t now);
    // The signing parameters for the next outgoing frame.
    Sign next(std::uint64_t now);
    static const char *name(Verdict v);

private:
    static constexpr std::size_t kMaxStreams = 256; // the oldest stream is forgotten past it
    static constexpr std::uint64_t kNewStreamSlack = 6000000; // one minute in 10 us
    SigningKey key_;
    std::uint8_t linkId_;
    std::uint64_t timestamp_ = 0; // the local timestamp: never goes backwards
    std::map<std::tuple<std::uint8_t, std::uint8_t, std::uint8_t>, std::uint64_t> streams_;
};

// A list of system ids, "255,250" or ranges "240-255"; empty = every system. nullopt with
// `error` set on a malformed list.
std::optional<std::vector<std::uint8_t>> parseSystemList(
    const std::string &text, std::string *error);

// An IPv4 address or network, "192.168.1.10" or "10.0.0.0/8"; empty = every address.
struct AddressFilter {
    std::uint32_t network = 0, mask = 0; // host order
    bool matches(std::uint32_t address) const { return (address & mask) == network; }
};
std::optional<AddressFilter> parseAddressFilter(const std::string &text, std::string *error);

// SET_MESSAGE_INTERVAL's interval (us; -1 = off, 0 = the default) as a rate in Hz: nullopt
// when it is not a number, negative other than -1, faster than `maxRate` or slower than
// `minRate` (so that no later arithmetic overflows).
std::optional<double> rateFromInterval(
    float intervalUs, double defaultRate, double minRate, double maxRate);

// A status period in nanoseconds for `rate` Hz, bounded to [1/maxRate s, maxPeriodNs] for any
// rate (0, tiny, NaN) so that it fits the clock and never makes a zero poll timeout.
std::int64_t periodNanoseconds(double rate, double maxRate, std::int64_t maxPeriodNs);

} // namespace chtmavlink
