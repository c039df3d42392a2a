// SPDX-License-Identifier: LGPL-2.1-or-later
// Prints, for check-layouts.cjs, every message chtmavlink knows: its CRC_EXTRA and lengths, a
// frame packed here with distinct field values, and those values by node-mavlink's field
// names; with "decode HEX..." it prints what unpack reads from frames node-mavlink packed.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "chtmavlink.h"

using namespace chtmavlink;

namespace
{

std::string hexOf(const std::vector<std::uint8_t> &v)
{
    std::string s;
    char b[3];
    for (std::uint8_t x : v) {
        std::snprintf(b, sizeof b, "%02x", x);
        s += b;
    }
    return s;
}

std::vector<std::uint8_t> bytesOf(const std::string &h)
{
    std::vector<std::uint8_t> out;
    for (std::size_t i = 0; i + 1 < h.size(); i += 2)
        out.push_back(static_cast<std::uint8_t>(std::stoi(h.substr(i, 2), nullptr, 16)));
    return out;
}

std::string num(double v)
{
    char b[64];
    std::snprintf(b, sizeof b, "%.9g", v);
    return b;
}

std::string str(const std::string &s)
{
    return "\"" + s + "\""; // the sample strings need no escaping
}

struct Sample {
    std::uint32_t id;
    std::vector<std::uint8_t> payload;
    std::string fields; // JSON members
};

// The fields of a payload of message `id`, read with unpack, as JSON members.
std::string fieldsOf(std::uint32_t id, const std::vector<std::uint8_t> &p)
{
    auto kv = [](const char *k, const std::string &v) { return std::string("\"") + k + "\":" + v; };
    switch (id) {
    case kMsgHeartbeat: {
        const Heartbeat m = unpackHeartbeat(p);
        return kv("customMode", num(m.customMode)) + "," + kv("type", num(m.type)) + ","
            + kv("autopilot", num(m.autopilot)) + "," + kv("baseMode", num(m.baseMode)) + ","
            + kv("systemStatus", num(m.systemStatus)) + ","
            + kv("mavlinkVersion", num(m.mavlinkVersion));
    }
    case kMsgCommandInt: {
        const CommandInt m = unpackCommandInt(p);
        return kv("_param1", num(m.param1)) + "," + kv("_param2", num(m.param2)) + ","
            + kv("_param3", num(m.param3)) + "," + kv("_param4", num(m.param4)) + ","
            + kv("_param5", num(m.x)) + "," + kv("_param6", num(m.y)) + ","
            + kv("_param7", num(m.z)) + "," + kv("command", num(m.command)) + ","
            + kv("targetSystem", num(m.targetSystem)) + ","
            + kv("targetComponent", num(m.targetComponent)) + "," + kv("frame", num(m.frame)) + ","
            + kv("current", num(m.current)) + "," + kv("autocontinue", num(m.autocontinue));
    }
    case kMsgCommandLong: {
        const CommandLong m = unpackCommandLong(p);
        std::string s;
        for (int i = 0; i < 7; ++i)
            s += kv(("_param" + std::to_string(i + 1)).c_str(), num(m.param[i])) + ",";
        return s + kv("command", num(m.command)) + "," + kv("targetSystem", num(m.targetSystem))
            + "," + kv("targetComponent", num(m.targetComponent)) + ","
            + kv("confirmation", num(m.confirmation));
    }
    case kMsgCommandAck: {
        const CommandAck m = unpackCommandAck(p);
        return kv("command", num(m.command)) + "," + kv("result", num(static_cast<int>(m.result)))
            + "," + kv("progress", num(m.progress)) + "," + kv("resultParam2", num(m.resultParam2))
            + "," + kv("targetSystem", num(m.targetSystem)) + ","
            + kv("targetComponent", num(m.targetComponent));
    }
    case kMsgMessageInterval: {
        const MessageInterval m = unpackMessageInterval(p);
        return kv("intervalUs", num(m.intervalUs)) + "," + kv("messageId", num(m.messageId));
    }
    case kMsgCameraInformation: {
        const CameraInformation m = unpackCameraInformation(p);
        return kv("timeBootMs", num(m.timeBootMs)) + ","
            + kv("firmwareVersion", num(m.firmwareVersion)) + ","
            + kv("focalLength", num(m.focalLength)) + "," + kv("sensorSizeH", num(m.sensorSizeH))
            + "," + kv("sensorSizeV", num(m.sensorSizeV)) + "," + kv("flags", num(m.flags)) + ","
            + kv("resolutionH", num(m.resolutionH)) + "," + kv("resolutionV", num(m.resolutionV))
            + "," + kv("camDefinitionVersion", num(m.camDefinitionVersion)) + ","
            + kv("vendorName", str(m.vendorName)) + "," + kv("modelName", str(m.modelName)) + ","
            + kv("lensId", num(m.lensId)) + "," + kv("camDefinitionUri", str(m.camDefinitionUri))
            + "," + kv("gimbalDeviceId", num(m.gimbalDeviceId)) + ","
            + kv("cameraDeviceId", num(m.cameraDeviceId));
    }
    case kMsgVideoStreamInformation: {
        const VideoStreamInformation m = unpackVideoStreamInformation(p);
        return kv("framerate", num(m.framerate)) + "," + kv("bitrate", num(m.bitrate)) + ","
            + kv("flags", num(m.flags)) + "," + kv("resolutionH", num(m.resolutionH)) + ","
            + kv("resolutionV", num(m.resolutionV)) + "," + kv("rotation", num(m.rotation)) + ","
            + kv("hfov", num(m.hfov)) + "," + kv("streamId", num(m.streamId)) + ","
            + kv("count", num(m.count)) + "," + kv("type", num(m.type)) + ","
            + kv("name", str(m.name)) + "," + kv("uri", str(m.uri)) + ","
            + kv("encoding", num(m.encoding)) + "," + kv("cameraDeviceId", num(m.cameraDeviceId));
    }
    case kMsgCameraTrackingImageStatus: {
        const CameraTrackingImageStatus m = unpackCameraTrackingImageStatus(p);
        return kv("pointX", num(m.pointX)) + "," + kv("pointY", num(m.pointY)) + ","
            + kv("radius", num(m.radius)) + "," + kv("recTopX", num(m.recTopX)) + ","
            + kv("recTopY", num(m.recTopY)) + "," + kv("recBottomX", num(m.recBottomX)) + ","
            + kv("recBottomY", num(m.recBottomY)) + ","
            + kv("trackingStatus", num(m.trackingStatus)) + ","
            + kv("trackingMode", num(m.trackingMode)) + "," + kv("targetData", num(m.targetData))
            + "," + kv("cameraDeviceId", num(m.cameraDeviceId));
    }
    default: // PROTOCOL_VERSION: not in mavlink-mappings
        return "";
    }
}

std::vector<Sample> samples()
{
    std::vector<Sample> out;
    auto add = [&](std::uint32_t id, std::vector<std::uint8_t> p) {
        out.push_back({id, p, fieldsOf(id, p)});
    };
    add(kMsgHeartbeat, pack(Heartbeat{0x01020304, 30, 8, 0x81, 4, 3}));
    CommandInt ci{0.5f, 1.5f, 2.5f, 3.5f, -100000, 200000, 4.5f, 2005, 7, 100, 6, 1, 1};
    add(kMsgCommandInt, pack(ci));
    CommandLong cl;
    for (int i = 0; i < 7; ++i)
        cl.param[i] = 0.25f * static_cast<float>(i + 1);
    cl.command = 2004;
    cl.targetSystem = 3;
    cl.targetComponent = 101;
    cl.confirmation = 2;
    add(kMsgCommandLong, pack(cl));
    add(kMsgCommandAck, pack(CommandAck{512, Result::Denied, 42, -77, 255, 190}));
    add(kMsgMessageInterval, pack(MessageInterval{-123456, 275}));
    CameraInformation info;
    info.timeBootMs = 123456;
    info.firmwareVersion = 0x00000201;
    info.focalLength = 4.5f;
    info.sensorSizeH = 6.25f;
    info.sensorSizeV = 4.75f;
    info.flags = 256 | 512 | 1024;
    info.resolutionH = 1920;
    info.resolutionV = 1080;
    info.camDefinitionVersion = 3;
    info.vendorName = "vendor";
    info.modelName = "model";
    info.lensId = 9;
    info.camDefinitionUri = "http://x/y.xml";
    info.gimbalDeviceId = 5;
    info.cameraDeviceId = 6;
    add(kMsgCameraInformation, pack(info));
    VideoStreamInformation v;
    v.framerate = 29.5f;
    v.bitrate = 4000000;
    v.flags = 1;
    v.resolutionH = 1280;
    v.resolutionV = 720;
    v.rotation = 90;
    v.hfov = 70;
    v.streamId = 2;
    v.count = 3;
    v.type = 1;
    v.name = "stream";
    v.uri = "rtsp://10.0.0.1:8554/cam";
    v.encoding = 2;
    v.cameraDeviceId = 4;
    add(kMsgVideoStreamInformation, pack(v));
    CameraTrackingImageStatus s;
    s.pointX = 0.125f;
    s.pointY = 0.25f;
    s.radius = 0.375f;
    s.recTopX = 0.5f;
    s.recTopY = 0.625f;
    s.recBottomX = 0.75f;
    s.recBottomY = 0.875f;
    s.trackingStatus = 8;
    s.trackingMode = 2;
    s.targetData = 4;
    s.cameraDeviceId = 7;
    add(kMsgCameraTrackingImageStatus, pack(s));
    add(kMsgProtocolVersion, pack(ProtocolVersion{}));
    return out;
}

} // namespace

int main(int argc, char **argv)
{
    if (argc > 1 && std::string(argv[1]) == "decode") {
        for (int i = 2; i < argc; ++i) {
            const auto bytes = bytesOf(argv[i]);
            Parser p;
            bool any = false;
            p.feed(bytes.data(), bytes.size(), [&](const Frame &f) {
                any = true;
                std::printf("{\"id\":%u,\"fields\":{%s}}\n", f.messageId,
                    fieldsOf(f.messageId, f.payload).c_str());
            });
            if (!any)
                std::printf("{\"error\":\"no frame in %s\"}\n", argv[i]);
        }
        return 0;
    }
    for (const Sample &s : samples()) {
        const MessageInfo *info = messageInfo(s.id);
        std::printf("{\"id\":%u,\"name\":\"%s\",\"crcExtra\":%u,\"length\":%u,\"baseLength\":%u,"
                    "\"frame\":\"%s\",\"fields\":{%s}}\n",
            s.id, info->name, info->crcExtra, info->length, info->baseLength,
            hexOf(encodeFrame(1, 1, 100, s.id, s.payload)).c_str(), s.fields.c_str());
    }
    return 0;
}
