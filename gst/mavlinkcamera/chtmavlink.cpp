// SPDX-License-Identifier: LGPL-2.1-or-later
// MAVLink 2 framing, CRC and the camera tracking messages (see chtmavlink.h).

#include "chtmavlink.h"

#include <glib.h>

#include <algorithm>
#include <cmath>
#include <cstring>

namespace chtmavlink
{

namespace
{

// CRC_EXTRA and payload lengths (with and without extensions) from common.xml / minimal.xml;
// tests/mavlink/check-layouts.cjs compares them with mavlink-mappings (PROTOCOL_VERSION, which
// mavlink-mappings lacks, with c_library_v2's MAVLINK_MSG_ID_300_CRC / _LEN).
constexpr MessageInfo kMessages[] = {
    {kMsgHeartbeat, "HEARTBEAT", 50, 9, 9},
    {kMsgCommandInt, "COMMAND_INT", 158, 35, 35},
    {kMsgCommandLong, "COMMAND_LONG", 152, 33, 33},
    {kMsgCommandAck, "COMMAND_ACK", 143, 10, 3},
    {kMsgMessageInterval, "MESSAGE_INTERVAL", 95, 6, 6},
    {kMsgCameraInformation, "CAMERA_INFORMATION", 92, 237, 235},
    {kMsgVideoStreamInformation, "VIDEO_STREAM_INFORMATION", 109, 215, 213},
    {kMsgCameraTrackingImageStatus, "CAMERA_TRACKING_IMAGE_STATUS", 126, 32, 31},
    {kMsgProtocolVersion, "PROTOCOL_VERSION", 217, 22, 22},
};

std::vector<std::uint8_t> zeroExtended(const std::uint8_t *p, std::size_t n, std::size_t length)
{
    std::vector<std::uint8_t> out(std::max(n, length), 0);
    std::copy(p, p + n, out.begin());
    out.resize(length);
    return out;
}

std::string readText(const std::vector<std::uint8_t> &p, std::size_t offset, std::size_t capacity)
{
    std::string s;
    for (std::size_t i = 0; i < capacity; ++i) {
        const std::uint8_t c = readU8(p, offset + i);
        if (c == 0)
            break;
        s.push_back(static_cast<char>(c));
    }
    return s;
}

} // namespace

const MessageInfo *messageInfo(std::uint32_t id)
{
    for (const MessageInfo &m : kMessages)
        if (m.id == id)
            return &m;
    return nullptr;
}

std::uint16_t crcAccumulate(std::uint8_t byte, std::uint16_t crc)
{
    std::uint8_t tmp = byte ^ static_cast<std::uint8_t>(crc & 0xFF);
    tmp ^= static_cast<std::uint8_t>(tmp << 4);
    return static_cast<std::uint16_t>((crc >> 8) ^ (static_cast<std::uint16_t>(tmp) << 8)
        ^ (static_cast<std::uint16_t>(tmp) << 3) ^ (tmp >> 4));
}

std::uint16_t crc16(const std::uint8_t *data, std::size_t size, std::uint16_t crc)
{
    for (std::size_t i = 0; i < size; ++i)
        crc = crcAccumulate(data[i], crc);
    return crc;
}

std::array<std::uint8_t, 6> signature(const SigningKey &key, const std::uint8_t *frame,
    std::size_t size, std::uint8_t linkId, std::uint64_t timestamp)
{
    std::uint8_t tail[7] = {linkId};
    for (int i = 0; i < 6; ++i)
        tail[1 + i] = static_cast<std::uint8_t>(timestamp >> (8 * i));
    GChecksum *sha = g_checksum_new(G_CHECKSUM_SHA256);
    g_checksum_update(sha, key.data(), key.size());
    g_checksum_update(sha, frame, static_cast<gssize>(size));
    g_checksum_update(sha, tail, sizeof tail);
    std::uint8_t digest[32];
    gsize digestLength = sizeof digest;
    g_checksum_get_digest(sha, digest, &digestLength);
    g_checksum_free(sha);
    std::array<std::uint8_t, 6> out;
    std::copy(digest, digest + 6, out.begin());
    return out;
}

bool checkSignature(const Frame &f, const SigningKey &key)
{
    if (!f.isSigned || f.raw.size() < kHeaderV2 + kChecksum + kSignature)
        return false;
    const std::size_t signedPart = f.raw.size() - kSignature;
    const std::array<std::uint8_t, 6> want
        = signature(key, f.raw.data(), signedPart, f.linkId, f.timestamp);
    // Constant time, so that the comparison does not tell how many bytes matched.
    std::uint8_t diff = 0;
    for (std::size_t i = 0; i < want.size(); ++i)
        diff |= static_cast<std::uint8_t>(want[i] ^ f.raw[signedPart + 7 + i]);
    return diff == 0;
}

std::vector<std::uint8_t> encodeFrameV1(std::uint8_t sequence, std::uint8_t systemId,
    std::uint8_t componentId, std::uint32_t messageId, const std::vector<std::uint8_t> &payload)
{
    const MessageInfo *info = messageInfo(messageId);
    if (!info || messageId > 255 || payload.size() > info->length)
        return {};
    std::vector<std::uint8_t> f = {kMagicV1, info->baseLength, sequence, systemId, componentId,
        static_cast<std::uint8_t>(messageId)};
    f.insert(f.end(), payload.begin(),
        payload.begin()
            + static_cast<std::ptrdiff_t>(std::min<std::size_t>(payload.size(), info->baseLength)));
    f.resize(kHeaderV1 + info->baseLength, 0);
    std::uint16_t crc = crc16(f.data() + 1, f.size() - 1);
    crc = crcAccumulate(info->crcExtra, crc);
    f.push_back(static_cast<std::uint8_t>(crc & 0xFF));
    f.push_back(static_cast<std::uint8_t>(crc >> 8));
    return f;
}

std::vector<std::uint8_t> encodeFrame(std::uint8_t sequence, std::uint8_t systemId,
    std::uint8_t componentId, std::uint32_t messageId, const std::vector<std::uint8_t> &payload,
    const Sign *sign)
{
    const MessageInfo *info = messageInfo(messageId);
    if (!info || payload.size() > info->length)
        return {};
    // MAVLink 2 drops trailing zero bytes of the payload, keeping at least one.
    std::size_t length = payload.size();
    while (length > 1 && payload[length - 1] == 0)
        --length;
    std::vector<std::uint8_t> f;
    f.reserve(kHeaderV2 + length + kChecksum);
    f.push_back(kMagicV2);
    f.push_back(static_cast<std::uint8_t>(length));
    f.push_back(sign ? kIncompatSigned : 0); // incompat flags
    f.push_back(0); // compat flags
    f.push_back(sequence);
    f.push_back(systemId);
    f.push_back(componentId);
    f.push_back(static_cast<std::uint8_t>(messageId & 0xFF));
    f.push_back(static_cast<std::uint8_t>((messageId >> 8) & 0xFF));
    f.push_back(static_cast<std::uint8_t>((messageId >> 16) & 0xFF));
    f.insert(f.end(), payload.begin(), payload.begin() + static_cast<std::ptrdiff_t>(length));
    std::uint16_t crc = crc16(f.data() + 1, f.size() - 1);
    crc = crcAccumulate(info->crcExtra, crc);
    f.push_back(static_cast<std::uint8_t>(crc & 0xFF));
    f.push_back(static_cast<std::uint8_t>(crc >> 8));
    if (sign) {
        const auto sig = signature(sign->key, f.data(), f.size(), sign->linkId, sign->timestamp);
        f.push_back(sign->linkId);
        for (int i = 0; i < 6; ++i)
            f.push_back(static_cast<std::uint8_t>(sign->timestamp >> (8 * i)));
        f.insert(f.end(), sig.begin(), sig.end());
    }
    return f;
}

ParseOutcome parseFrame(
    const std::uint8_t *data, std::size_t size, Frame &out, std::size_t &consumed)
{
    consumed = 0;
    if (size == 0)
        return ParseOutcome::NeedMore;
    if (data[0] != kMagicV2 && data[0] != kMagicV1) {
        const std::uint8_t *end = data + size;
        const std::uint8_t *next = std::find_if(
            data, end, [](std::uint8_t b) { return b == kMagicV2 || b == kMagicV1; });
        consumed = static_cast<std::size_t>(next - data);
        return ParseOutcome::Garbage;
    }
    const bool v2 = data[0] == kMagicV2;
    const std::size_t header = v2 ? kHeaderV2 : kHeaderV1;
    if (size < header)
        return ParseOutcome::NeedMore;
    const std::size_t length = data[1];
    std::uint8_t incompat = 0;
    if (v2) {
        incompat = data[2];
        if (incompat & ~kIncompatSigned) {
            consumed = 1; // a flag we do not understand: the spec says drop the frame
            return ParseOutcome::BadFrame;
        }
    }
    const std::size_t total
        = header + length + kChecksum + ((incompat & kIncompatSigned) ? kSignature : 0);
    const std::uint32_t messageId = v2
        ? static_cast<std::uint32_t>(data[7]) | (static_cast<std::uint32_t>(data[8]) << 8)
            | (static_cast<std::uint32_t>(data[9]) << 16)
        : data[5];
    const MessageInfo *info = messageInfo(messageId);
    // MAVLink 2 may trim trailing zeros and add extensions; MAVLink 1 lengths are fixed.
    if (info && (length > info->length || (!v2 && length != info->baseLength))) {
        consumed = 1;
        return ParseOutcome::BadFrame;
    }
    if (size < total)
        return ParseOutcome::NeedMore;
    if (!info) {
        consumed = total;
        return ParseOutcome::Unknown;
    }
    std::uint16_t crc = crc16(data + 1, header - 1 + length);
    crc = crcAccumulate(info->crcExtra, crc);
    const std::uint16_t sent = static_cast<std::uint16_t>(
        data[header + length] | (static_cast<std::uint16_t>(data[header + length + 1]) << 8));
    if (crc != sent) {
        consumed = 1; // resynchronise on the next start marker
        return ParseOutcome::BadFrame;
    }
    out.version = v2 ? 2 : 1;
    out.sequence = v2 ? data[4] : data[2];
    out.systemId = v2 ? data[5] : data[3];
    out.componentId = v2 ? data[6] : data[4];
    out.messageId = messageId;
    out.payload = zeroExtended(data + header, length, info->length);
    out.isSigned = (incompat & kIncompatSigned) != 0;
    out.linkId = 0;
    out.timestamp = 0;
    if (out.isSigned) {
        const std::uint8_t *sig = data + header + length + kChecksum;
        out.linkId = sig[0];
        for (int i = 0; i < 6; ++i)
            out.timestamp |= static_cast<std::uint64_t>(sig[1 + i]) << (8 * i);
    }
    out.raw.assign(data, data + total);
    consumed = total;
    return ParseOutcome::Frame;
}

void Parser::feed(const std::uint8_t *data, std::size_t size, const Callback &onFrame)
{
    buffer_.insert(buffer_.end(), data, data + size);
    std::size_t start = 0;
    Frame frame;
    while (start < buffer_.size()) {
        std::size_t consumed = 0;
        const ParseOutcome o
            = parseFrame(buffer_.data() + start, buffer_.size() - start, frame, consumed);
        if (o == ParseOutcome::NeedMore)
            break;
        switch (o) {
        case ParseOutcome::Frame:
            ++stats_.frames;
            onFrame(frame);
            break;
        case ParseOutcome::Garbage:
            stats_.garbageBytes += consumed;
            break;
        case ParseOutcome::BadFrame:
            ++stats_.badFrames;
            break;
        case ParseOutcome::Unknown:
            ++stats_.unknownFrames;
            break;
        case ParseOutcome::NeedMore:
            break;
        }
        start += consumed;
    }
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(start));
    // A stream never needs more than one whole frame buffered.
    constexpr std::size_t kMaxFrame = kHeaderV2 + 255 + kChecksum + kSignature;
    if (buffer_.size() > kMaxFrame) {
        ++stats_.badFrames;
        buffer_.clear();
    }
}

void Parser::feedDatagram(const std::uint8_t *data, std::size_t size, const Callback &onFrame)
{
    buffer_.clear();
    feed(data, size, onFrame);
    // What is left is a frame cut short: try the bytes after its start marker, then drop it.
    while (!buffer_.empty()) {
        ++stats_.badFrames;
        std::vector<std::uint8_t> rest(buffer_.begin() + 1, buffer_.end());
        buffer_.clear();
        feed(rest.data(), rest.size(), onFrame);
    }
}

void Parser::reset()
{
    buffer_.clear();
    stats_ = ParserStats{};
}

Writer &Writer::u8(std::size_t offset, std::uint8_t v)
{
    data_.at(offset) = v;
    return *this;
}

Writer &Writer::u16(std::size_t offset, std::uint16_t v)
{
    data_.at(offset) = static_cast<std::uint8_t>(v & 0xFF);
    data_.at(offset + 1) = static_cast<std::uint8_t>(v >> 8);
    return *this;
}

Writer &Writer::u32(std::size_t offset, std::uint32_t v)
{
    for (int i = 0; i < 4; ++i)
        data_.at(offset + static_cast<std::size_t>(i)) = static_cast<std::uint8_t>(v >> (8 * i));
    return *this;
}

Writer &Writer::i32(std::size_t offset, std::int32_t v)
{
    return u32(offset, static_cast<std::uint32_t>(v));
}

Writer &Writer::f32(std::size_t offset, float v)
{
    std::uint32_t bits;
    static_assert(sizeof bits == sizeof v);
    std::memcpy(&bits, &v, sizeof bits);
    return u32(offset, bits);
}

Writer &Writer::text(std::size_t offset, std::size_t capacity, const std::string &s)
{
    for (std::size_t i = 0; i < std::min(capacity, s.size()); ++i)
        data_.at(offset + i) = static_cast<std::uint8_t>(s[i]);
    return *this;
}

std::uint8_t readU8(const std::vector<std::uint8_t> &p, std::size_t offset)
{
    return offset < p.size() ? p[offset] : 0;
}

std::uint16_t readU16(const std::vector<std::uint8_t> &p, std::size_t offset)
{
    return static_cast<std::uint16_t>(readU8(p, offset) | (readU8(p, offset + 1) << 8));
}

std::uint32_t readU32(const std::vector<std::uint8_t> &p, std::size_t offset)
{
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i)
        v |= static_cast<std::uint32_t>(readU8(p, offset + static_cast<std::size_t>(i))) << (8 * i);
    return v;
}

float readF32(const std::vector<std::uint8_t> &p, std::size_t offset)
{
    const std::uint32_t bits = readU32(p, offset);
    float v;
    std::memcpy(&v, &bits, sizeof v);
    return v;
}

std::vector<std::uint8_t> pack(const Heartbeat &m)
{
    return Writer(9)
        .u32(0, m.customMode)
        .u8(4, m.type)
        .u8(5, m.autopilot)
        .u8(6, m.baseMode)
        .u8(7, m.systemStatus)
        .u8(8, m.mavlinkVersion)
        .take();
}

Heartbeat unpackHeartbeat(const std::vector<std::uint8_t> &p)
{
    Heartbeat m;
    m.customMode = readU32(p, 0);
    m.type = readU8(p, 4);
    m.autopilot = readU8(p, 5);
    m.baseMode = readU8(p, 6);
    m.systemStatus = readU8(p, 7);
    m.mavlinkVersion = readU8(p, 8);
    return m;
}

std::vector<std::uint8_t> pack(const CommandLong &m)
{
    Writer w(33);
    for (int i = 0; i < 7; ++i)
        w.f32(static_cast<std::size_t>(4 * i), m.param[i]);
    return w.u16(28, m.command)
        .u8(30, m.targetSystem)
        .u8(31, m.targetComponent)
        .u8(32, m.confirmation)
        .take();
}

CommandLong unpackCommandLong(const std::vector<std::uint8_t> &p)
{
    CommandLong m;
    for (int i = 0; i < 7; ++i)
        m.param[i] = readF32(p, static_cast<std::size_t>(4 * i));
    m.command = readU16(p, 28);
    m.targetSystem = readU8(p, 30);
    m.targetComponent = readU8(p, 31);
    m.confirmation = readU8(p, 32);
    return m;
}

std::vector<std::uint8_t> pack(const CommandAck &m)
{
    return Writer(10)
        .u16(0, m.command)
        .u8(2, static_cast<std::uint8_t>(m.result))
        .u8(3, m.progress)
        .i32(4, m.resultParam2)
        .u8(8, m.targetSystem)
        .u8(9, m.targetComponent)
        .take();
}

CommandAck unpackCommandAck(const std::vector<std::uint8_t> &p)
{
    CommandAck m;
    m.command = readU16(p, 0);
    m.result = static_cast<Result>(readU8(p, 2));
    m.progress = readU8(p, 3);
    m.resultParam2 = static_cast<std::int32_t>(readU32(p, 4));
    m.targetSystem = readU8(p, 8);
    m.targetComponent = readU8(p, 9);
    return m;
}

std::vector<std::uint8_t> pack(const CameraInformation &m)
{
    return Writer(237)
        .u32(0, m.timeBootMs)
        .u32(4, m.firmwareVersion)
        .f32(8, m.focalLength)
        .f32(12, m.sensorSizeH)
        .f32(16, m.sensorSizeV)
        .u32(20, m.flags)
        .u16(24, m.resolutionH)
        .u16(26, m.resolutionV)
        .u16(28, m.camDefinitionVersion)
        .text(30, 32, m.vendorName)
        .text(62, 32, m.modelName)
        .u8(94, m.lensId)
        .text(95, 140, m.camDefinitionUri)
        .u8(235, m.gimbalDeviceId)
        .u8(236, m.cameraDeviceId)
        .take();
}

CameraInformation unpackCameraInformation(const std::vector<std::uint8_t> &p)
{
    CameraInformation m;
    m.timeBootMs = readU32(p, 0);
    m.firmwareVersion = readU32(p, 4);
    m.focalLength = readF32(p, 8);
    m.sensorSizeH = readF32(p, 12);
    m.sensorSizeV = readF32(p, 16);
    m.flags = readU32(p, 20);
    m.resolutionH = readU16(p, 24);
    m.resolutionV = readU16(p, 26);
    m.camDefinitionVersion = readU16(p, 28);
    m.vendorName = readText(p, 30, 32);
    m.modelName = readText(p, 62, 32);
    m.lensId = readU8(p, 94);
    m.camDefinitionUri = readText(p, 95, 140);
    m.gimbalDeviceId = readU8(p, 235);
    m.cameraDeviceId = readU8(p, 236);
    return m;
}

std::vector<std::uint8_t> pack(const CameraTrackingImageStatus &m)
{
    return Writer(32)
        .f32(0, m.pointX)
        .f32(4, m.pointY)
        .f32(8, m.radius)
        .f32(12, m.recTopX)
        .f32(16, m.recTopY)
        .f32(20, m.recBottomX)
        .f32(24, m.recBottomY)
        .u8(28, m.trackingStatus)
        .u8(29, m.trackingMode)
        .u8(30, m.targetData)
        .u8(31, m.cameraDeviceId)
        .take();
}

CameraTrackingImageStatus unpackCameraTrackingImageStatus(const std::vector<std::uint8_t> &p)
{
    CameraTrackingImageStatus m;
    m.pointX = readF32(p, 0);
    m.pointY = readF32(p, 4);
    m.radius = readF32(p, 8);
    m.recTopX = readF32(p, 12);
    m.recTopY = readF32(p, 16);
    m.recBottomX = readF32(p, 20);
    m.recBottomY = readF32(p, 24);
    m.trackingStatus = readU8(p, 28);
    m.trackingMode = readU8(p, 29);
    m.targetData = readU8(p, 30);
    m.cameraDeviceId = readU8(p, 31);
    return m;
}

std::vector<std::uint8_t> pack(const CommandInt &m)
{
    return Writer(35)
        .f32(0, m.param1)
        .f32(4, m.param2)
        .f32(8, m.param3)
        .f32(12, m.param4)
        .i32(16, m.x)
        .i32(20, m.y)
        .f32(24, m.z)
        .u16(28, m.command)
        .u8(30, m.targetSystem)
        .u8(31, m.targetComponent)
        .u8(32, m.frame)
        .u8(33, m.current)
        .u8(34, m.autocontinue)
        .take();
}

CommandInt unpackCommandInt(const std::vector<std::uint8_t> &p)
{
    CommandInt m;
    m.param1 = readF32(p, 0);
    m.param2 = readF32(p, 4);
    m.param3 = readF32(p, 8);
    m.param4 = readF32(p, 12);
    m.x = static_cast<std::int32_t>(readU32(p, 16));
    m.y = static_cast<std::int32_t>(readU32(p, 20));
    m.z = readF32(p, 24);
    m.command = readU16(p, 28);
    m.targetSystem = readU8(p, 30);
    m.targetComponent = readU8(p, 31);
    m.frame = readU8(p, 32);
    m.current = readU8(p, 33);
    m.autocontinue = readU8(p, 34);
    return m;
}

CommandLong toCommandLong(const CommandInt &m)
{
    CommandLong c;
    c.param[0] = m.param1;
    c.param[1] = m.param2;
    c.param[2] = m.param3;
    c.param[3] = m.param4;
    c.param[4] = static_cast<float>(m.x);
    c.param[5] = static_cast<float>(m.y);
    c.param[6] = m.z;
    c.command = m.command;
    c.targetSystem = m.targetSystem;
    c.targetComponent = m.targetComponent;
    return c;
}

std::vector<std::uint8_t> pack(const MessageInterval &m)
{
    return Writer(6).i32(0, m.intervalUs).u16(4, m.messageId).take();
}

MessageInterval unpackMessageInterval(const std::vector<std::uint8_t> &p)
{
    MessageInterval m;
    m.intervalUs = static_cast<std::int32_t>(readU32(p, 0));
    m.messageId = readU16(p, 4);
    return m;
}

std::vector<std::uint8_t> pack(const ProtocolVersion &m)
{
    Writer w(22);
    w.u16(0, m.version).u16(2, m.minVersion).u16(4, m.maxVersion);
    for (std::size_t i = 0; i < 8; ++i) {
        w.u8(6 + i, m.specVersionHash[i]);
        w.u8(14 + i, m.libraryVersionHash[i]);
    }
    return w.take();
}

ProtocolVersion unpackProtocolVersion(const std::vector<std::uint8_t> &p)
{
    ProtocolVersion m;
    m.version = readU16(p, 0);
    m.minVersion = readU16(p, 2);
    m.maxVersion = readU16(p, 4);
    for (std::size_t i = 0; i < 8; ++i) {
        m.specVersionHash[i] = readU8(p, 6 + i);
        m.libraryVersionHash[i] = readU8(p, 14 + i);
    }
    return m;
}

std::vector<std::uint8_t> pack(const VideoStreamInformation &m)
{
    return Writer(215)
        .f32(0, m.framerate)
        .u32(4, m.bitrate)
        .u16(8, m.flags)
        .u16(10, m.resolutionH)
        .u16(12, m.resolutionV)
        .u16(14, m.rotation)
        .u16(16, m.hfov)
        .u8(18, m.streamId)
        .u8(19, m.count)
        .u8(20, m.type)
        .text(21, 32, m.name)
        .text(53, 160, m.uri)
        .u8(213, m.encoding)
        .u8(214, m.cameraDeviceId)
        .take();
}

VideoStreamInformation unpackVideoStreamInformation(const std::vector<std::uint8_t> &p)
{
    VideoStreamInformation m;
    m.framerate = readF32(p, 0);
    m.bitrate = readU32(p, 4);
    m.flags = readU16(p, 8);
    m.resolutionH = readU16(p, 10);
    m.resolutionV = readU16(p, 12);
    m.rotation = readU16(p, 14);
    m.hfov = readU16(p, 16);
    m.streamId = readU8(p, 18);
    m.count = readU8(p, 19);
    m.type = readU8(p, 20);
    m.name = readText(p, 21, 32);
    m.uri = readText(p, 53, 160);
    m.encoding = readU8(p, 213);
    m.cameraDeviceId = readU8(p, 214);
    return m;
}

// --- checks of what the network sends ---

std::optional<SigningKey> parseSigningKey(const std::string &hex)
{
    if (hex.size() != 64)
        return std::nullopt;
    SigningKey key{};
    for (std::size_t i = 0; i < 32; ++i) {
        const int hi = g_ascii_xdigit_value(hex[2 * i]), lo = g_ascii_xdigit_value(hex[2 * i + 1]);
        if (hi < 0 || lo < 0)
            return std::nullopt;
        key[i] = static_cast<std::uint8_t>(hi * 16 + lo);
    }
    return key;
}

std::uint64_t signingTimestamp(std::int64_t unixMicroseconds)
{
    constexpr std::int64_t kEpoch2015 = 1420070400LL * 1000000; // 2015-01-01 00:00:00 GMT
    return unixMicroseconds > kEpoch2015
        ? static_cast<std::uint64_t>((unixMicroseconds - kEpoch2015) / 10)
        : 0;
}

Signer::Verdict Signer::check(const Frame &f, std::uint64_t now)
{
    timestamp_ = std::max(timestamp_, now);
    if (!f.isSigned)
        return Verdict::Unsigned;
    if (!checkSignature(f, key_))
        return Verdict::BadSignature;
    const auto stream = std::make_tuple(f.systemId, f.componentId, f.linkId);
    const auto it = streams_.find(stream);
    if (it != streams_.end()) {
        if (f.timestamp <= it->second)
            return Verdict::Replayed;
        it->second = f.timestamp;
    } else {
        if (f.timestamp + kNewStreamSlack < timestamp_)
            return Verdict::TooOld;
        if (streams_.size() >= kMaxStreams) {
            auto oldest = std::min_element(streams_.begin(), streams_.end(),
                [](const auto &a, const auto &b) { return a.second < b.second; });
            streams_.erase(oldest);
        }
        streams_.emplace(stream, f.timestamp);
    }
    timestamp_ = std::max(timestamp_, f.timestamp);
    return Verdict::Accepted;
}

Sign Signer::next(std::uint64_t now)
{
    timestamp_ = std::max(timestamp_ + 1, now);
    return Sign{key_, linkId_, timestamp_};
}

const char *Signer::name(Verdict v)
{
    switch (v) {
    case Verdict::Accepted:
        return "accepted";
    case Verdict::Unsigned:
        return "unsigned";
    case Verdict::BadSignature:
        return "bad signature";
    case Verdict::Replayed:
        return "replayed timestamp";
    default:
        return "timestamp more than a minute old";
    }
}

std::optional<std::vector<std::uint8_t>> parseSystemList(
    const std::string &text, std::string *error)
{
    std::vector<std::uint8_t> out;
    gchar **parts = g_strsplit(text.c_str(), ",", -1);
    bool ok = true;
    for (gchar **p = parts; *p && ok; ++p) {
        std::string item = g_strstrip(*p);
        if (item.empty() && text.find_first_not_of(" ") == std::string::npos)
            continue;
        unsigned long first = 0, last = 0;
        char *end = nullptr;
        first = std::strtoul(item.c_str(), &end, 10);
        last = first;
        if (end && *end == '-')
            last = std::strtoul(end + 1, &end, 10);
        if (item.empty() || !end || *end != '\0' || !g_ascii_isdigit(item[0]) || first < 1
            || last > 255 || first > last) {
            if (error)
                *error = "\"" + item + "\" is not a system id 1..255 or a range of them";
            ok = false;
            break;
        }
        for (unsigned long id = first; id <= last; ++id)
            out.push_back(static_cast<std::uint8_t>(id));
    }
    g_strfreev(parts);
    if (!ok)
        return std::nullopt;
    return out;
}

std::optional<AddressFilter> parseAddressFilter(const std::string &text, std::string *error)
{
    if (text.empty())
        return AddressFilter{};
    const std::size_t slash = text.find('/');
    const std::string address = text.substr(0, slash);
    int bits = 32;
    if (slash != std::string::npos) {
        const std::string b = text.substr(slash + 1);
        char *end = nullptr;
        const long v = std::strtol(b.c_str(), &end, 10);
        if (b.empty() || *end != '\0' || v < 0 || v > 32) {
            if (error)
                *error = "\"" + text + "\": the prefix length must be 0..32";
            return std::nullopt;
        }
        bits = static_cast<int>(v);
    }
    unsigned a[4];
    char extra;
    if (std::sscanf(address.c_str(), "%u.%u.%u.%u%c", &a[0], &a[1], &a[2], &a[3], &extra) != 4
        || a[0] > 255 || a[1] > 255 || a[2] > 255 || a[3] > 255) {
        if (error)
            *error = "\"" + text + "\" is not an IPv4 address or network (a.b.c.d[/bits])";
        return std::nullopt;
    }
    AddressFilter f;
    f.mask = bits == 0 ? 0 : ~std::uint32_t{0} << (32 - bits);
    f.network = ((a[0] << 24) | (a[1] << 16) | (a[2] << 8) | a[3]) & f.mask;
    return f;
}

std::optional<double> rateFromInterval(
    float intervalUs, double defaultRate, double minRate, double maxRate)
{
    if (!std::isfinite(intervalUs) || (intervalUs < 0 && intervalUs != -1.0f))
        return std::nullopt;
    if (intervalUs == -1.0f)
        return 0.0;
    if (intervalUs == 0.0f)
        return defaultRate;
    const double rate = 1e6 / static_cast<double>(intervalUs);
    if (rate > maxRate || rate < minRate)
        return std::nullopt;
    return rate;
}

std::int64_t periodNanoseconds(double rate, double maxRate, std::int64_t maxPeriodNs)
{
    const auto minPeriod = static_cast<std::int64_t>(1e9 / maxRate);
    if (!(rate > 0)) // 0, negative or NaN: as slow as allowed
        return maxPeriodNs;
    const double ns = 1e9 / rate;
    if (!(ns < static_cast<double>(maxPeriodNs)))
        return maxPeriodNs;
    return std::max(minPeriod, static_cast<std::int64_t>(ns));
}

} // namespace chtmavlink
