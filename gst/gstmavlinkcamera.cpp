// SPDX-License-Identifier: LGPL-2.1-or-later
// The mavlinkcamera element: a MAVLink camera component over UDP or a serial line that starts
// and stops the upstream colorhisttrack's target and streams CAMERA_TRACKING_IMAGE_STATUS.

/**
 * SECTION:element-mavlinkcamera
 * @title: mavlinkcamera
 *
 * Makes the pipeline a MAVLink 2 camera component (MAV_TYPE_CAMERA) with visual tracking, for
 * ground stations and autopilots that speak the MAVLink camera protocol. Place it after
 * `colorhisttrack`; frames pass unchanged. It sends HEARTBEAT once a second, answers
 * `MAV_CMD_REQUEST_MESSAGE` (CAMERA_INFORMATION) and `MAV_CMD_REQUEST_CAMERA_INFORMATION` with
 * the tracking capability flags, and accepts `MAV_CMD_CAMERA_TRACK_RECTANGLE`,
 * `MAV_CMD_CAMERA_TRACK_POINT` (a box of `point-size` around the point unless the command
 * gives a radius) and `MAV_CMD_CAMERA_STOP_TRACKING`, each answered with `COMMAND_ACK`. A
 * track command starts a target in the upstream `colorhisttrack` with a
 * `colorhisttrack-command` upstream event (and removes the one it started before); stop
 * removes it. `CAMERA_TRACKING_IMAGE_STATUS` goes out `status-rate` times a second with the
 * box in 0..1 coordinates: ACTIVE while the target is tracked, COASTING (with the last box)
 * while it is lost, IDLE when nothing is tracked. `MAV_CMD_SET_MESSAGE_INTERVAL` for the
 * status changes the rate.
 *
 * Over UDP the element binds `bind-port` and sends to `remote-host`:`remote-port` when set,
 * and to the last address a valid MAVLink packet came from, so a ground station that goes
 * away and comes back (on any port) is served again. Over a serial line (`device`,
 * `baud-rate`, raw 8N1) it reads and writes the same frames; a device that vanishes is
 * reopened. Packets with a bad checksum or framing are ignored and counted in
 * `bad-packets`; packets for another component or of messages it does not use are ignored
 * and counted in `foreign-packets`. All I/O runs in a thread of its own, never in the
 * streaming thread.
 *
 * ## Example launch line
 * |[
 * gst-launch-1.0 videotestsrc pattern=ball is-live=true num-buffers=100 !
 * video/x-raw,width=320,height=240 !
 * colorhisttrack ! mavlinkcamera bind-port=14560 remote-host=127.0.0.1 remote-port=14550 !
 * fakesink
 * ]|
 *
 * Since: 0.1
 */

#include "gstmavlinkcamera.h"

#include <gst/video/gstvideometa.h>
#include <gst/video/video.h>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "chtcommand.h"
#include "chtmavlink.h"
#include "chtserial.h"

GST_DEBUG_CATEGORY_STATIC(gst_mavlink_camera_debug);
#define GST_CAT_DEFAULT gst_mavlink_camera_debug

namespace mav = chtmavlink;

namespace
{

constexpr GstMavlinkCameraTransport kDefaultTransport = GST_MAVLINK_CAMERA_TRANSPORT_UDP;
constexpr const char *kDefaultBindAddress = "0.0.0.0";
constexpr guint kDefaultBindPort = 14560;
constexpr guint kDefaultRemotePort = 14550;
constexpr guint kDefaultBaudRate = 57600;
constexpr guint kDefaultSystemId = 1;
constexpr guint kDefaultComponentId = mav::kCompIdCamera;
constexpr double kDefaultStatusRate = 10.0;
constexpr double kMaxStatusRate = 100.0;
constexpr double kDefaultPointSize = 0.1;
constexpr auto kHeartbeatInterval = std::chrono::seconds(1);
constexpr auto kReopenInterval = std::chrono::milliseconds(500);

enum {
    PROP_0,
    PROP_TRANSPORT,
    PROP_BIND_ADDRESS,
    PROP_BIND_PORT,
    PROP_REMOTE_HOST,
    PROP_REMOTE_PORT,
    PROP_DEVICE,
    PROP_BAUD_RATE,
    PROP_SYSTEM_ID,
    PROP_COMPONENT_ID,
    PROP_STATUS_RATE,
    PROP_POINT_SIZE,
    PROP_BOUND_PORT,
    PROP_PACKETS_RECEIVED,
    PROP_PACKETS_SENT,
    PROP_BAD_PACKETS,
    PROP_FOREIGN_PACKETS,
};

using Clock = std::chrono::steady_clock;

struct Settings {
    GstMavlinkCameraTransport transport = kDefaultTransport;
    std::string bindAddress = kDefaultBindAddress;
    guint bindPort = kDefaultBindPort;
    std::string remoteHost;
    guint remotePort = kDefaultRemotePort;
    std::string device;
    guint baudRate = kDefaultBaudRate;
    guint systemId = kDefaultSystemId;
    guint componentId = kDefaultComponentId;
    double statusRate = kDefaultStatusRate;
    double pointSize = kDefaultPointSize;
};

// An add pushed upstream whose target has not shown up yet: colorhisttrack gives it an id
// above `afterId` and, on its first frame, exactly this pixel box.
struct PendingAdd {
    guint afterId = 0;
    long x = 0, y = 0, width = 0, height = 0;
    bool wanted = true; // false: stopped or replaced before it showed up; remove it then
    int framesWaited = 0;
};

// What the ground station asked for and what the frames show of it. Guarded by trackMutex.
struct Track {
    enum class Phase { Idle, Requested, Tracking, Lost } phase = Phase::Idle;
    std::uint8_t mode = mav::kTrackingModeNone;
    guint id = 0; // colorhisttrack's id of our target once seen
    double x0 = 0, y0 = 0, x1 = 0, y1 = 0; // normalised box
    std::vector<PendingAdd> pending;
};

struct Counters {
    std::atomic<guint64> received{0};
    std::atomic<guint64> sent{0};
    std::atomic<guint64> bad{0};
    std::atomic<guint64> foreign{0};
};

// The link, touched only by start/stop and the I/O thread between them.
struct Link {
    int fd = -1;
    bool udp = true;
    std::optional<sockaddr_storage> remote;
    socklen_t remoteLength = 0;
    std::optional<sockaddr_storage> peer; // the last sender
    socklen_t peerLength = 0;
    mav::Parser parser;
    std::uint8_t sequence = 0;
    bool vanished = false;
    Clock::time_point lastReopen;
};

std::string addressString(const sockaddr_storage &a)
{
    char host[INET6_ADDRSTRLEN] = "?";
    guint port = 0;
    if (a.ss_family == AF_INET) {
        const auto *in = reinterpret_cast<const sockaddr_in *>(&a);
        inet_ntop(AF_INET, &in->sin_addr, host, sizeof host);
        port = ntohs(in->sin_port);
    } else if (a.ss_family == AF_INET6) {
        const auto *in = reinterpret_cast<const sockaddr_in6 *>(&a);
        inet_ntop(AF_INET6, &in->sin6_addr, host, sizeof host);
        port = ntohs(in->sin6_port);
    }
    return std::string(host) + ":" + std::to_string(port);
}

bool sameAddress(const sockaddr_storage &a, socklen_t al, const sockaddr_storage &b, socklen_t bl)
{
    return al == bl && std::memcmp(&a, &b, al) == 0;
}

const char *resultName(mav::Result r)
{
    switch (r) {
    case mav::Result::Accepted:
        return "accepted";
    case mav::Result::TemporarilyRejected:
        return "temporarily-rejected";
    case mav::Result::Denied:
        return "denied";
    case mav::Result::Unsupported:
        return "unsupported";
    default:
        return "failed";
    }
}

bool unitInterval(float v)
{
    return std::isfinite(v) && v >= 0.0f && v <= 1.0f;
}

} // namespace

struct GstMavlinkCameraPrivate {
    // Lock order: settingsMutex and trackMutex are never held together, nor while posting a
    // message or pushing an event.
    std::mutex settingsMutex;
    Settings settings;
    std::mutex trackMutex;
    Track track;
    int width = 0, height = 0; // of the negotiated caps (trackMutex)
    guint maxIdSeen = 0; // trackMutex
    Counters counters;
    std::atomic<guint> boundPort{0};
    // The I/O thread and its link.
    std::thread io;
    std::atomic<bool> quit{false};
    int wakeFd = -1;
    Link link;
    Settings active; // settings copied at start (the I/O thread's own)
    Clock::time_point started;
};

struct _GstMavlinkCamera {
    GstBaseTransform parent;
    GstMavlinkCameraPrivate *priv;
};

G_DEFINE_TYPE(GstMavlinkCamera, gst_mavlink_camera, GST_TYPE_BASE_TRANSFORM)
GST_ELEMENT_REGISTER_DEFINE(mavlinkcamera, "mavlinkcamera", GST_RANK_NONE, GST_TYPE_MAVLINK_CAMERA)

GType gst_mavlink_camera_transport_get_type(void)
{
    static GType type = 0;
    static const GEnumValue values[]
        = {{GST_MAVLINK_CAMERA_TRANSPORT_UDP, "UDP datagrams (bind-port, remote-host)", "udp"},
            {GST_MAVLINK_CAMERA_TRANSPORT_SERIAL, "A serial line (device, baud-rate)", "serial"},
            {0, nullptr, nullptr}};
    if (g_once_init_enter(&type))
        g_once_init_leave(&type, g_enum_register_static("GstMavlinkCameraTransport", values));
    return type;
}

namespace
{

// --- sending (I/O thread) ---

void sendMessage(GstMavlinkCamera *self, std::uint32_t id, const std::vector<std::uint8_t> &payload)
{
    GstMavlinkCameraPrivate *priv = self->priv;
    Link &link = priv->link;
    if (link.fd < 0)
        return;
    const std::vector<std::uint8_t> frame
        = mav::encodeFrame(link.sequence++, static_cast<std::uint8_t>(priv->active.systemId),
            static_cast<std::uint8_t>(priv->active.componentId), id, payload);
    if (link.udp) {
        auto sendTo = [&](const sockaddr_storage &a, socklen_t l) {
            if (::sendto(link.fd, frame.data(), frame.size(), MSG_NOSIGNAL,
                    reinterpret_cast<const sockaddr *>(&a), l)
                == static_cast<ssize_t>(frame.size()))
                ++priv->counters.sent;
        };
        if (link.remote)
            sendTo(*link.remote, link.remoteLength);
        if (link.peer
            && !(link.remote
                && sameAddress(*link.peer, link.peerLength, *link.remote, link.remoteLength)))
            sendTo(*link.peer, link.peerLength);
    } else {
        // Non-blocking: a frame the line cannot take now is dropped whole or cut; the
        // receiver's parser resynchronises on the next frame.
        if (::write(link.fd, frame.data(), frame.size()) == static_cast<ssize_t>(frame.size()))
            ++priv->counters.sent;
    }
}

void sendStatus(GstMavlinkCamera *self)
{
    mav::CameraTrackingImageStatus s;
    const float nan = std::nanf("");
    s.pointX = s.pointY = s.radius = nan;
    s.recTopX = s.recTopY = s.recBottomX = s.recBottomY = nan;
    {
        std::lock_guard<std::mutex> lock(self->priv->trackMutex);
        const Track &t = self->priv->track;
        if (t.phase != Track::Phase::Idle) {
            s.trackingStatus
                = t.phase == Track::Phase::Lost ? mav::kTrackingCoasting : mav::kTrackingActive;
            s.trackingMode = t.mode;
            s.targetData = mav::kTargetDataInStatus;
            s.recTopX = static_cast<float>(t.x0);
            s.recTopY = static_cast<float>(t.y0);
            s.recBottomX = static_cast<float>(t.x1);
            s.recBottomY = static_cast<float>(t.y1);
            if (t.mode == mav::kTrackingModePoint) {
                s.pointX = static_cast<float>((t.x0 + t.x1) / 2);
                s.pointY = static_cast<float>((t.y0 + t.y1) / 2);
                s.radius = static_cast<float>((t.x1 - t.x0) / 2);
            }
        }
    }
    sendMessage(self, mav::kMsgCameraTrackingImageStatus, mav::pack(s));
}

void sendCameraInformation(GstMavlinkCamera *self)
{
    mav::CameraInformation info;
    info.timeBootMs = static_cast<std::uint32_t>(
        std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - self->priv->started)
            .count());
    info.firmwareVersion = 1u << 8; // 0.1.0: (dev << 24) | (patch << 16) | (minor << 8) | major
    info.flags = mav::kCapTrackingPoint | mav::kCapTrackingRectangle;
    info.vendorName = "colorhisttrack";
    info.modelName = "mavlinkcamera";
    {
        std::lock_guard<std::mutex> lock(self->priv->trackMutex);
        info.resolutionH = static_cast<std::uint16_t>(self->priv->width);
        info.resolutionV = static_cast<std::uint16_t>(self->priv->height);
    }
    sendMessage(self, mav::kMsgCameraInformation, mav::pack(info));
}

// --- commands (I/O thread) ---

gboolean pushUpstream(GstMavlinkCamera *self, GstEvent *event)
{
    return gst_pad_push_event(GST_BASE_TRANSFORM_SINK_PAD(self), event);
}

// Starts tracking the normalised box (x0,y0)-(x1,y1) in the upstream colorhisttrack.
mav::Result startTracking(
    GstMavlinkCamera *self, double x0, double y0, double x1, double y1, std::uint8_t mode)
{
    GstMavlinkCameraPrivate *priv = self->priv;
    guint previous = 0;
    PendingAdd add;
    {
        std::lock_guard<std::mutex> lock(priv->trackMutex);
        if (priv->width <= 0)
            return mav::Result::TemporarilyRejected; // no frame size yet
        Track &t = priv->track;
        if (t.phase == Track::Phase::Tracking || t.phase == Track::Phase::Lost)
            previous = t.id;
        for (PendingAdd &p : t.pending)
            p.wanted = false;
        // The box as colorhisttrack rounds it (see its command event handler).
        const double w = priv->width, h = priv->height;
        add.afterId = priv->maxIdSeen;
        add.x = std::lround(x0 * w);
        add.y = std::lround(y0 * h);
        add.width = std::max(1L, std::lround((x1 - x0) * w));
        add.height = std::max(1L, std::lround((y1 - y0) * h));
        t.phase = Track::Phase::Idle;
        t.id = 0;
    }
    if (previous)
        pushUpstream(self, gst_cht_command_event_new_remove(previous));
    if (!pushUpstream(
            self, gst_cht_command_event_new_add(x0, y0, x1 - x0, y1 - y0, TRUE, "mavlink"))) {
        GST_WARNING_OBJECT(self, "no colorhisttrack upstream took the target");
        return mav::Result::Failed;
    }
    std::lock_guard<std::mutex> lock(priv->trackMutex);
    Track &t = priv->track;
    t.phase = Track::Phase::Requested;
    t.mode = mode;
    t.x0 = x0;
    t.y0 = y0;
    t.x1 = x1;
    t.y1 = y1;
    t.pending.push_back(add);
    return mav::Result::Accepted;
}

mav::Result stopTracking(GstMavlinkCamera *self)
{
    GstMavlinkCameraPrivate *priv = self->priv;
    guint id = 0;
    {
        std::lock_guard<std::mutex> lock(priv->trackMutex);
        Track &t = priv->track;
        if (t.phase == Track::Phase::Tracking || t.phase == Track::Phase::Lost)
            id = t.id;
        for (PendingAdd &p : t.pending)
            p.wanted = false;
        t.phase = Track::Phase::Idle;
        t.mode = mav::kTrackingModeNone;
        t.id = 0;
    }
    if (id)
        pushUpstream(self, gst_cht_command_event_new_remove(id));
    return mav::Result::Accepted;
}

// Handles one COMMAND_LONG; returns the ACK's result and whether CAMERA_INFORMATION follows.
mav::Result handleCommand(
    GstMavlinkCamera *self, const mav::CommandLong &c, bool &sendInfo, bool &sendStatusNow)
{
    GstMavlinkCameraPrivate *priv = self->priv;
    switch (c.command) {
    case mav::kCmdRequestMessage: {
        const float id = c.param[0];
        if (id == static_cast<float>(mav::kMsgCameraInformation)) {
            sendInfo = true;
            return mav::Result::Accepted;
        }
        if (id == static_cast<float>(mav::kMsgCameraTrackingImageStatus)) {
            sendStatusNow = true;
            return mav::Result::Accepted;
        }
        return mav::Result::Unsupported;
    }
    case mav::kCmdRequestCameraInformation:
        if (c.param[0] < 0.5f)
            return mav::Result::Accepted; // "0: no action"
        sendInfo = true;
        return mav::Result::Accepted;
    case 511: { // MAV_CMD_SET_MESSAGE_INTERVAL
        if (c.param[0] != static_cast<float>(mav::kMsgCameraTrackingImageStatus))
            return mav::Result::Unsupported;
        const float us = c.param[1];
        if (!std::isfinite(us) || (us < 0 && us != -1.0f))
            return mav::Result::Denied;
        const double rate = us == -1.0f ? 0.0 : us == 0.0f ? kDefaultStatusRate : 1e6 / us;
        if (rate > kMaxStatusRate)
            return mav::Result::Denied;
        {
            std::lock_guard<std::mutex> lock(priv->settingsMutex);
            priv->settings.statusRate = rate;
        }
        g_object_notify(G_OBJECT(self), "status-rate");
        return mav::Result::Accepted;
    }
    case mav::kCmdCameraTrackRectangle: {
        const float x0 = c.param[0], y0 = c.param[1], x1 = c.param[2], y1 = c.param[3];
        if (!unitInterval(x0) || !unitInterval(y0) || !unitInterval(x1) || !unitInterval(y1)
            || x1 <= x0 || y1 <= y0) {
            GST_WARNING_OBJECT(
                self, "TRACK_RECTANGLE %g,%g-%g,%g denied: not a box inside 0..1", x0, y0, x1, y1);
            return mav::Result::Denied;
        }
        return startTracking(self, x0, y0, x1, y1, mav::kTrackingModeRectangle);
    }
    case mav::kCmdCameraTrackPoint: {
        const float x = c.param[0], y = c.param[1], radius = c.param[2];
        if (!unitInterval(x) || !unitInterval(y) || !(std::isfinite(radius) && radius >= 0)
            || radius > 0.5f) {
            GST_WARNING_OBJECT(
                self, "TRACK_POINT %g,%g radius %g denied: outside 0..1", x, y, radius);
            return mav::Result::Denied;
        }
        double side;
        {
            std::lock_guard<std::mutex> lock(priv->settingsMutex);
            side = priv->settings.pointSize;
        }
        if (radius > 0)
            side = 2.0 * radius; // the radius is a fraction of the image width
        double aspect;
        {
            std::lock_guard<std::mutex> lock(priv->trackMutex);
            if (priv->width <= 0)
                return mav::Result::TemporarilyRejected;
            aspect = static_cast<double>(priv->width) / priv->height;
        }
        // A square in pixels: `side` of the width, the same pixels of the height.
        const double w = std::min(side, 1.0), h = std::min(side * aspect, 1.0);
        const double x0 = std::clamp(x - w / 2, 0.0, 1.0 - w);
        const double y0 = std::clamp(y - h / 2, 0.0, 1.0 - h);
        return startTracking(self, x0, y0, x0 + w, y0 + h, mav::kTrackingModePoint);
    }
    case mav::kCmdCameraStopTracking:
        return stopTracking(self);
    default:
        return mav::Result::Unsupported;
    }
}

void postCommandMessage(
    GstMavlinkCamera *self, const mav::Frame &f, const mav::CommandLong &c, mav::Result r)
{
    gst_element_post_message(GST_ELEMENT(self),
        gst_message_new_element(GST_OBJECT(self),
            gst_structure_new("mavlinkcamera-command", "command", G_TYPE_UINT, c.command, "result",
                G_TYPE_STRING, resultName(r), "source-system", G_TYPE_UINT, f.systemId,
                "source-component", G_TYPE_UINT, f.componentId, nullptr)));
}

// Handles one valid frame; returns false for our own frames looped back.
bool handleFrame(GstMavlinkCamera *self, const mav::Frame &f)
{
    GstMavlinkCameraPrivate *priv = self->priv;
    const guint ourSystem = priv->active.systemId, ourComponent = priv->active.componentId;
    if (f.systemId == ourSystem && f.componentId == ourComponent) {
        ++priv->counters.foreign;
        return false;
    }
    ++priv->counters.received;
    if (f.messageId == mav::kMsgHeartbeat)
        return true; // it tells us the sender is there: the caller learns its address
    if (f.messageId != mav::kMsgCommandLong) {
        ++priv->counters.foreign;
        return true;
    }
    const mav::CommandLong c = mav::unpackCommandLong(f.payload);
    if ((c.targetSystem != 0 && c.targetSystem != ourSystem)
        || (c.targetComponent != 0 && c.targetComponent != ourComponent)) {
        ++priv->counters.foreign; // for another component: not ours to answer
        return true;
    }
    bool sendInfo = false, sendStatusNow = false;
    const mav::Result r = handleCommand(self, c, sendInfo, sendStatusNow);
    GST_INFO_OBJECT(
        self, "command %u from %u/%u: %s", c.command, f.systemId, f.componentId, resultName(r));
    // The application hears of the command before the ground station hears the answer, so a
    // sender that has its ack can rely on the bus message being there.
    postCommandMessage(self, f, c, r);
    mav::CommandAck ack;
    ack.command = c.command;
    ack.result = r;
    ack.targetSystem = f.systemId;
    ack.targetComponent = f.componentId;
    sendMessage(self, mav::kMsgCommandAck, mav::pack(ack));
    if (sendInfo)
        sendCameraInformation(self);
    if (sendStatusNow)
        sendStatus(self);
    return true;
}

// Feeds what arrived to the parser and accounts for it; returns the number of valid frames
// from others.
int consume(GstMavlinkCamera *self, const std::uint8_t *data, std::size_t size, bool datagram)
{
    GstMavlinkCameraPrivate *priv = self->priv;
    const mav::ParserStats before = priv->link.parser.stats();
    std::vector<mav::Frame> frames;
    auto collect = [&](const mav::Frame &f) { frames.push_back(f); };
    if (datagram)
        priv->link.parser.feedDatagram(data, size, collect);
    else
        priv->link.parser.feed(data, size, collect);
    const mav::ParserStats &after = priv->link.parser.stats();
    priv->counters.bad += (after.badFrames - before.badFrames)
        + (after.garbageBytes != before.garbageBytes ? 1 : 0);
    priv->counters.foreign += after.unknownFrames - before.unknownFrames;
    int fromOthers = 0;
    for (const mav::Frame &f : frames)
        fromOthers += handleFrame(self, f);
    return fromOthers;
}

// --- the link ---

bool resolve(const std::string &host, guint port, sockaddr_storage &out, socklen_t &length,
    std::string &error)
{
    addrinfo hints{};
    hints.ai_family = AF_INET;
    hints.ai_socktype = SOCK_DGRAM;
    addrinfo *res = nullptr;
    const std::string service = std::to_string(port);
    const int rc = getaddrinfo(host.c_str(), service.c_str(), &hints, &res);
    if (rc != 0 || !res) {
        error = std::string("getaddrinfo(): ") + gai_strerror(rc);
        return false;
    }
    std::memcpy(&out, res->ai_addr, res->ai_addrlen);
    length = res->ai_addrlen;
    freeaddrinfo(res);
    return true;
}

// Opens the link of `s` into `link`; on failure returns false with `what` and `why` set.
bool openLink(const Settings &s, Link &link, guint &boundPort, std::string &what, std::string &why)
{
    link = Link{};
    if (s.transport == GST_MAVLINK_CAMERA_TRANSPORT_SERIAL) {
        link.udp = false;
        if (s.device.empty()) {
            what = "No serial device set.";
            why = "set the device property to a tty or pseudo-terminal";
            return false;
        }
        const char *call = nullptr;
        link.fd = chtserial::openSerial(s.device, O_RDWR, s.baudRate, &call);
        if (link.fd < 0) {
            what = "Could not open serial device \"" + s.device + "\".";
            why = std::string(call) + ": " + g_strerror(errno);
            return false;
        }
        return true;
    }
    sockaddr_storage bind{};
    socklen_t bindLength = 0;
    if (!resolve(s.bindAddress, s.bindPort, bind, bindLength, why)) {
        what = "Could not resolve bind-address \"" + s.bindAddress + "\".";
        return false;
    }
    if (!s.remoteHost.empty()) {
        sockaddr_storage remote{};
        socklen_t remoteLength = 0;
        if (!resolve(s.remoteHost, s.remotePort, remote, remoteLength, why)) {
            what = "Could not resolve remote-host \"" + s.remoteHost + "\".";
            return false;
        }
        link.remote = remote;
        link.remoteLength = remoteLength;
    }
    link.fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (link.fd < 0) {
        what = "Could not create a UDP socket.";
        why = std::string("socket(): ") + g_strerror(errno);
        return false;
    }
    if (::bind(link.fd, reinterpret_cast<const sockaddr *>(&bind), bindLength) != 0) {
        what = "Could not bind UDP port " + std::to_string(s.bindPort) + " on " + s.bindAddress
            + ".";
        why = std::string("bind(): ") + g_strerror(errno);
        ::close(link.fd);
        link.fd = -1;
        return false;
    }
    sockaddr_in local{};
    socklen_t localLength = sizeof local;
    getsockname(link.fd, reinterpret_cast<sockaddr *>(&local), &localLength);
    boundPort = ntohs(local.sin_port);
    return true;
}

void readLink(GstMavlinkCamera *self, bool hangUp)
{
    GstMavlinkCameraPrivate *priv = self->priv;
    Link &link = priv->link;
    std::uint8_t buf[2048];
    for (;;) {
        if (link.udp) {
            sockaddr_storage from{};
            socklen_t fromLength = sizeof from;
            const ssize_t n = ::recvfrom(
                link.fd, buf, sizeof buf, 0, reinterpret_cast<sockaddr *>(&from), &fromLength);
            if (n < 0)
                return; // EAGAIN, or an ICMP error of an earlier send: nothing to read
            if (consume(self, buf, static_cast<std::size_t>(n), true) > 0
                && !(link.peer && sameAddress(*link.peer, link.peerLength, from, fromLength))) {
                GST_INFO_OBJECT(self, "serving %s", addressString(from).c_str());
                link.peer = from;
                link.peerLength = fromLength;
            }
        } else {
            const ssize_t n = ::read(link.fd, buf, sizeof buf);
            if (n > 0) {
                consume(self, buf, static_cast<std::size_t>(n), false);
                continue;
            }
            // A terminal reads 0 with nothing waiting; only a hang-up or an error means it went.
            if ((n == 0 && !hangUp)
                || (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)))
                return;
            // End of file or an error: the adapter went away (a pty whose other side closed).
            const std::string why = n == 0 ? "end of file" : g_strerror(errno);
            ::close(link.fd);
            link.fd = -1;
            link.vanished = true;
            link.lastReopen = Clock::now();
            link.parser.reset();
            const std::string message = "serial device \"" + priv->active.device + "\" vanished ("
                + why + "); reopening it when it returns";
            GST_WARNING_OBJECT(self, "%s", message.c_str());
            GST_ELEMENT_WARNING(self, RESOURCE, READ, ("%s", message.c_str()), (nullptr));
            return;
        }
    }
}

void reopenSerial(GstMavlinkCamera *self)
{
    GstMavlinkCameraPrivate *priv = self->priv;
    Link &link = priv->link;
    link.lastReopen = Clock::now();
    const char *call = nullptr;
    const int fd = chtserial::openSerial(priv->active.device, O_RDWR, priv->active.baudRate, &call);
    if (fd < 0)
        return;
    link.fd = fd;
    link.vanished = false;
    GST_INFO_OBJECT(self, "serial device \"%s\" is back", priv->active.device.c_str());
    GST_ELEMENT_INFO(self, RESOURCE, OPEN_READ_WRITE,
        ("serial device \"%s\" is back", priv->active.device.c_str()), (nullptr));
}

void ioLoop(GstMavlinkCamera *self)
{
    GstMavlinkCameraPrivate *priv = self->priv;
    Link &link = priv->link;
    Clock::time_point nextHeartbeat = Clock::now(), nextStatus = Clock::now();
    while (!priv->quit.load()) {
        double rate;
        {
            std::lock_guard<std::mutex> lock(priv->settingsMutex);
            rate = priv->settings.statusRate;
        }
        const Clock::time_point now = Clock::now();
        if (now >= nextHeartbeat) {
            sendMessage(self, mav::kMsgHeartbeat, mav::pack(mav::Heartbeat{}));
            nextHeartbeat += kHeartbeatInterval;
            if (nextHeartbeat < now)
                nextHeartbeat = now + kHeartbeatInterval;
        }
        if (rate > 0 && now >= nextStatus) {
            sendStatus(self);
            // Keep the average rate: the next one is due a period after this one was.
            nextStatus += std::chrono::duration_cast<Clock::duration>(
                std::chrono::duration<double>(1.0 / rate));
            if (nextStatus < now)
                nextStatus = now;
        } else if (rate <= 0) {
            nextStatus = now + std::chrono::milliseconds(100);
        }
        if (link.fd < 0 && link.vanished && now - link.lastReopen >= kReopenInterval)
            reopenSerial(self);

        Clock::time_point wake = std::min(nextHeartbeat, nextStatus);
        if (link.fd < 0 && link.vanished)
            wake = std::min(wake, link.lastReopen + kReopenInterval);
        const auto ms
            = std::chrono::duration_cast<std::chrono::milliseconds>(wake - Clock::now()).count();
        pollfd fds[2] = {{priv->wakeFd, POLLIN, 0}, {link.fd, POLLIN, 0}};
        const int n = ::poll(fds, link.fd >= 0 ? 2 : 1, static_cast<int>(std::max<long>(ms, 0)));
        if (n <= 0)
            continue;
        if (fds[0].revents & POLLIN) {
            eventfd_t value;
            eventfd_read(priv->wakeFd, &value);
        }
        if (link.fd >= 0 && (fds[1].revents & (POLLIN | POLLHUP | POLLERR)))
            readLink(self, fds[1].revents & (POLLHUP | POLLERR));
    }
}

} // namespace

static void gst_mavlink_camera_init(GstMavlinkCamera *self)
{
    self->priv = new GstMavlinkCameraPrivate();
    gst_base_transform_set_passthrough(GST_BASE_TRANSFORM(self), TRUE);
}

static void gst_mavlink_camera_finalize(GObject *object)
{
    delete GST_MAVLINK_CAMERA(object)->priv;
    G_OBJECT_CLASS(gst_mavlink_camera_parent_class)->finalize(object);
}

static gboolean gst_mavlink_camera_start(GstBaseTransform *trans)
{
    auto *self = GST_MAVLINK_CAMERA(trans);
    GstMavlinkCameraPrivate *priv = self->priv;
    {
        std::lock_guard<std::mutex> lock(priv->settingsMutex);
        priv->active = priv->settings;
    }
    {
        std::lock_guard<std::mutex> lock(priv->trackMutex);
        priv->track = Track{};
        priv->maxIdSeen = 0;
    }
    std::string what, why;
    guint port = 0;
    if (!openLink(priv->active, priv->link, port, what, why)) {
        GST_ELEMENT_ERROR(
            self, RESOURCE, OPEN_READ_WRITE, ("%s", what.c_str()), ("%s", why.c_str()));
        return FALSE;
    }
    priv->boundPort = port;
    priv->wakeFd = eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
    if (priv->wakeFd < 0) {
        GST_ELEMENT_ERROR(self, RESOURCE, FAILED, ("Could not create an eventfd."),
            ("eventfd(): %s", g_strerror(errno)));
        ::close(priv->link.fd);
        priv->link.fd = -1;
        return FALSE;
    }
    priv->started = Clock::now();
    priv->quit = false;
    if (priv->link.udp)
        GST_INFO_OBJECT(self, "MAVLink camera %u/%u on UDP port %u%s%s", priv->active.systemId,
            priv->active.componentId, port, priv->link.remote ? ", sending to " : "",
            priv->link.remote ? addressString(*priv->link.remote).c_str() : "");
    else
        GST_INFO_OBJECT(self, "MAVLink camera %u/%u on %s at %u baud", priv->active.systemId,
            priv->active.componentId, priv->active.device.c_str(), priv->active.baudRate);
    priv->io = std::thread(ioLoop, self);
    return TRUE;
}

static gboolean gst_mavlink_camera_stop(GstBaseTransform *trans)
{
    auto *self = GST_MAVLINK_CAMERA(trans);
    GstMavlinkCameraPrivate *priv = self->priv;
    priv->quit = true;
    if (priv->wakeFd >= 0)
        eventfd_write(priv->wakeFd, 1);
    if (priv->io.joinable())
        priv->io.join();
    if (priv->link.fd >= 0)
        ::close(priv->link.fd);
    priv->link = Link{};
    if (priv->wakeFd >= 0)
        ::close(priv->wakeFd);
    priv->wakeFd = -1;
    priv->boundPort = 0;
    return TRUE;
}

static gboolean gst_mavlink_camera_set_caps(GstBaseTransform *trans, GstCaps *incaps, GstCaps *)
{
    auto *self = GST_MAVLINK_CAMERA(trans);
    GstVideoInfo info;
    if (!gst_video_info_from_caps(&info, incaps)) {
        GST_ERROR_OBJECT(self, "invalid caps %" GST_PTR_FORMAT, incaps);
        return FALSE;
    }
    std::lock_guard<std::mutex> lock(self->priv->trackMutex);
    self->priv->width = GST_VIDEO_INFO_WIDTH(&info);
    self->priv->height = GST_VIDEO_INFO_HEIGHT(&info);
    return TRUE;
}

static GstFlowReturn gst_mavlink_camera_transform_ip(GstBaseTransform *trans, GstBuffer *buf)
{
    auto *self = GST_MAVLINK_CAMERA(trans);
    GstMavlinkCameraPrivate *priv = self->priv;
    struct Seen {
        guint id;
        guint x, y, w, h;
        bool claimed;
    };
    std::vector<Seen> seen;
    gpointer state = nullptr;
    while (GstMeta *meta = gst_buffer_iterate_meta_filtered(
               buf, &state, GST_VIDEO_REGION_OF_INTEREST_META_API_TYPE)) {
        auto *roi = reinterpret_cast<GstVideoRegionOfInterestMeta *>(meta);
        if (roi->id <= 0 || !gst_video_region_of_interest_meta_get_param(roi, "colorhisttrack"))
            continue; // only colorhisttrack's targets
        seen.push_back(Seen{static_cast<guint>(roi->id), roi->x, roi->y, roi->w, roi->h, false});
    }
    std::vector<guint> orphans;
    std::unique_lock<std::mutex> lock(priv->trackMutex);
    if (priv->width <= 0 || priv->height <= 0)
        return GST_FLOW_OK;
    const double fw = priv->width, fh = priv->height;
    Track &t = priv->track;
    // Match the targets that appear to the adds we pushed: by id order and by their box.
    for (auto it = t.pending.begin(); it != t.pending.end();) {
        Seen *match = nullptr;
        for (Seen &s : seen)
            if (!s.claimed && s.id > it->afterId && std::labs(long(s.x) - it->x) <= 1
                && std::labs(long(s.y) - it->y) <= 1 && std::labs(long(s.w) - it->width) <= 1
                && std::labs(long(s.h) - it->height) <= 1 && (!match || s.id < match->id))
                match = &s;
        // A box colorhisttrack changed on the way (clipped): after a few frames, the first
        // new id will do.
        if (!match && ++it->framesWaited > 3)
            for (Seen &s : seen)
                if (!s.claimed && s.id > it->afterId && s.id != t.id
                    && (!match || s.id < match->id))
                    match = &s;
        if (!match) {
            ++it;
            continue;
        }
        match->claimed = true;
        if (it->wanted && t.phase == Track::Phase::Requested) {
            t.id = match->id;
            t.phase = Track::Phase::Tracking;
            GST_INFO_OBJECT(self, "tracking colorhisttrack target %u", t.id);
        } else {
            orphans.push_back(match->id);
        }
        it = t.pending.erase(it);
    }
    if (t.phase == Track::Phase::Tracking || t.phase == Track::Phase::Lost) {
        const auto it
            = std::find_if(seen.begin(), seen.end(), [&](const Seen &s) { return s.id == t.id; });
        if (it != seen.end()) {
            if (t.phase == Track::Phase::Lost)
                GST_INFO_OBJECT(self, "target %u tracked again", t.id);
            t.phase = Track::Phase::Tracking;
            t.x0 = it->x / fw;
            t.y0 = it->y / fh;
            t.x1 = std::min(1.0, (it->x + it->w) / fw);
            t.y1 = std::min(1.0, (it->y + it->h) / fh);
        } else if (t.phase == Track::Phase::Tracking) {
            GST_INFO_OBJECT(self, "target %u lost: coasting", t.id);
            t.phase = Track::Phase::Lost;
        }
    }
    for (const Seen &s : seen)
        priv->maxIdSeen = std::max(priv->maxIdSeen, s.id);
    lock.unlock();
    // Targets stopped before they first showed up go now (an upstream event may be pushed from
    // the streaming thread; no lock of ours is held).
    for (guint id : orphans)
        pushUpstream(self, gst_cht_command_event_new_remove(id));
    return GST_FLOW_OK;
}

static void gst_mavlink_camera_set_property(
    GObject *object, guint prop_id, const GValue *value, GParamSpec *pspec)
{
    auto *self = GST_MAVLINK_CAMERA(object);
    if (prop_id == PROP_BAUD_RATE && !chtserial::isStandardRate(g_value_get_uint(value))) {
        g_warning("mavlinkcamera: baud-rate %u refused: not a standard rate (use %s)",
            g_value_get_uint(value), chtserial::standardRates());
        GST_ELEMENT_WARNING(self, RESOURCE, SETTINGS,
            ("Ignoring baud-rate %u: not a standard rate.", g_value_get_uint(value)),
            ("use %s", chtserial::standardRates()));
        return;
    }
    std::lock_guard<std::mutex> lock(self->priv->settingsMutex);
    Settings &s = self->priv->settings;
    auto str = [value]() {
        const char *v = g_value_get_string(value);
        return std::string(v ? v : "");
    };
    switch (prop_id) {
    case PROP_TRANSPORT:
        s.transport = static_cast<GstMavlinkCameraTransport>(g_value_get_enum(value));
        break;
    case PROP_BIND_ADDRESS:
        s.bindAddress = str();
        break;
    case PROP_BIND_PORT:
        s.bindPort = g_value_get_uint(value);
        break;
    case PROP_REMOTE_HOST:
        s.remoteHost = str();
        break;
    case PROP_REMOTE_PORT:
        s.remotePort = g_value_get_uint(value);
        break;
    case PROP_DEVICE:
        s.device = str();
        break;
    case PROP_BAUD_RATE:
        s.baudRate = g_value_get_uint(value);
        break;
    case PROP_SYSTEM_ID:
        s.systemId = g_value_get_uint(value);
        break;
    case PROP_COMPONENT_ID:
        s.componentId = g_value_get_uint(value);
        break;
    case PROP_STATUS_RATE:
        s.statusRate = g_value_get_double(value);
        break;
    case PROP_POINT_SIZE:
        s.pointSize = g_value_get_double(value);
        break;
    default:
        G_OBJECT_WARN_INVALID_PROPERTY_ID(object, prop_id, pspec);
        break;
    }
}

static void gst_mavlink_camera_get_property(
    GObject *object, guint prop_id, GValue *value, GParamSpec *pspec)
{
    auto *self = GST_MAVLINK_CAMERA(object);
    GstMavlinkCameraPrivate *priv = self->priv;
    switch (prop_id) {
    case PROP_BOUND_PORT:
        g_value_set_uint(value, priv->boundPort.load());
        return;
    case PROP_PACKETS_RECEIVED:
        g_value_set_uint64(value, priv->counters.received.load());
        return;
    case PROP_PACKETS_SENT:
        g_value_set_uint64(value, priv->counters.sent.load());
        return;
    case PROP_BAD_PACKETS:
        g_value_set_uint64(value, priv->counters.bad.load());
        return;
    case PROP_FOREIGN_PACKETS:
        g_value_set_uint64(value, priv->counters.foreign.load());
        return;
    default:
        break;
    }
    std::lock_guard<std::mutex> lock(priv->settingsMutex);
    const Settings &s = priv->settings;
    switch (prop_id) {
    case PROP_TRANSPORT:
        g_value_set_enum(value, s.transport);
        break;
    case PROP_BIND_ADDRESS:
        g_value_set_string(value, s.bindAddress.c_str());
        break;
    case PROP_BIND_PORT:
        g_value_set_uint(value, s.bindPort);
        break;
    case PROP_REMOTE_HOST:
        g_value_set_string(value, s.remoteHost.c_str());
        break;
    case PROP_REMOTE_PORT:
        g_value_set_uint(value, s.remotePort);
        break;
    case PROP_DEVICE:
        g_value_set_string(value, s.device.c_str());
        break;
    case PROP_BAUD_RATE:
        g_value_set_uint(value, s.baudRate);
        break;
    case PROP_SYSTEM_ID:
        g_value_set_uint(value, s.systemId);
        break;
    case PROP_COMPONENT_ID:
        g_value_set_uint(value, s.componentId);
        break;
    case PROP_STATUS_RATE:
        g_value_set_double(value, s.statusRate);
        break;
    case PROP_POINT_SIZE:
        g_value_set_double(value, s.pointSize);
        break;
    default:
        G_OBJECT_WARN_INVALID_PROPERTY_ID(object, prop_id, pspec);
        break;
    }
}

static void gst_mavlink_camera_class_init(GstMavlinkCameraClass *klass)
{
    GObjectClass *gobject_class = G_OBJECT_CLASS(klass);
    GstElementClass *element_class = GST_ELEMENT_CLASS(klass);
    GstBaseTransformClass *trans_class = GST_BASE_TRANSFORM_CLASS(klass);

    GST_DEBUG_CATEGORY_INIT(gst_mavlink_camera_debug, "mavlinkcamera", 0,
        "MAVLink camera component with visual tracking");

    gobject_class->set_property = gst_mavlink_camera_set_property;
    gobject_class->get_property = gst_mavlink_camera_get_property;
    gobject_class->finalize = gst_mavlink_camera_finalize;
    trans_class->start = GST_DEBUG_FUNCPTR(gst_mavlink_camera_start);
    trans_class->stop = GST_DEBUG_FUNCPTR(gst_mavlink_camera_stop);
    trans_class->set_caps = GST_DEBUG_FUNCPTR(gst_mavlink_camera_set_caps);
    trans_class->transform_ip = GST_DEBUG_FUNCPTR(gst_mavlink_camera_transform_ip);
    trans_class->transform_ip_on_passthrough = TRUE;

    GstCaps *caps = gst_caps_from_string("video/x-raw(ANY)");
    gst_element_class_add_pad_template(
        element_class, gst_pad_template_new("sink", GST_PAD_SINK, GST_PAD_ALWAYS, caps));
    gst_element_class_add_pad_template(
        element_class, gst_pad_template_new("src", GST_PAD_SRC, GST_PAD_ALWAYS, caps));
    gst_caps_unref(caps);
    gst_element_class_set_static_metadata(element_class, "MAVLink tracking camera",
        "Filter/Network/Video",
        "Acts as a MAVLink camera component: ground stations start and stop the upstream "
        "colorhisttrack target and get CAMERA_TRACKING_IMAGE_STATUS",
        "colorhisttrack developers");

    const auto rw = static_cast<GParamFlags>(
        G_PARAM_READWRITE | G_PARAM_STATIC_STRINGS | GST_PARAM_MUTABLE_PLAYING);
    const auto rwReady = static_cast<GParamFlags>(
        G_PARAM_READWRITE | G_PARAM_STATIC_STRINGS | GST_PARAM_MUTABLE_READY);
    const auto ro = static_cast<GParamFlags>(G_PARAM_READABLE | G_PARAM_STATIC_STRINGS);
    g_object_class_install_property(gobject_class, PROP_TRANSPORT,
        g_param_spec_enum("transport", "Transport", "UDP datagrams or a serial line",
            gst_mavlink_camera_transport_get_type(), kDefaultTransport, rwReady));
    g_object_class_install_property(gobject_class, PROP_BIND_ADDRESS,
        g_param_spec_string("bind-address", "Bind address", "Local IPv4 address to listen on (udp)",
            kDefaultBindAddress, rwReady));
    g_object_class_install_property(gobject_class, PROP_BIND_PORT,
        g_param_spec_uint("bind-port", "Bind port",
            "Local UDP port to listen on; 0 = any free port (see bound-port)", 0, 65535,
            kDefaultBindPort, rwReady));
    g_object_class_install_property(gobject_class, PROP_REMOTE_HOST,
        g_param_spec_string("remote-host", "Remote host",
            "Host to send to (udp), e.g. a ground station; empty = only the last sender", "",
            rwReady));
    g_object_class_install_property(gobject_class, PROP_REMOTE_PORT,
        g_param_spec_uint("remote-port", "Remote port", "UDP port of remote-host", 1, 65535,
            kDefaultRemotePort, rwReady));
    g_object_class_install_property(gobject_class, PROP_DEVICE,
        g_param_spec_string("device", "Device",
            "Serial device (transport=serial): a tty or a pseudo-terminal", "", rwReady));
    g_object_class_install_property(gobject_class, PROP_BAUD_RATE,
        g_param_spec_uint("baud-rate", "Baud rate",
            "Line rate in bit/s (transport=serial), a standard rate from 1200 to 921600 (8N1)",
            1200, 921600, kDefaultBaudRate, rwReady));
    g_object_class_install_property(gobject_class, PROP_SYSTEM_ID,
        g_param_spec_uint("system-id", "System id",
            "MAVLink system id of this component (the vehicle's)", 1, 255, kDefaultSystemId,
            rwReady));
    g_object_class_install_property(gobject_class, PROP_COMPONENT_ID,
        g_param_spec_uint("component-id", "Component id",
            "MAVLink component id (100 = MAV_COMP_ID_CAMERA)", 1, 255, kDefaultComponentId,
            rwReady));
    g_object_class_install_property(gobject_class, PROP_STATUS_RATE,
        g_param_spec_double("status-rate", "Status rate",
            "CAMERA_TRACKING_IMAGE_STATUS messages per second; 0 = off", 0.0, kMaxStatusRate,
            kDefaultStatusRate, rw));
    g_object_class_install_property(gobject_class, PROP_POINT_SIZE,
        g_param_spec_double("point-size", "Point box size",
            "Side of the square box TRACK_POINT starts without a radius, as a fraction of "
            "the frame width",
            0.01, 1.0, kDefaultPointSize, rw));
    g_object_class_install_property(gobject_class, PROP_BOUND_PORT,
        g_param_spec_uint("bound-port", "Bound port",
            "The UDP port listened on while running; 0 = not running", 0, 65535, 0, ro));
    g_object_class_install_property(gobject_class, PROP_PACKETS_RECEIVED,
        g_param_spec_uint64("packets-received", "Packets received",
            "Valid MAVLink packets received from others", 0, G_MAXUINT64, 0, ro));
    g_object_class_install_property(gobject_class, PROP_PACKETS_SENT,
        g_param_spec_uint64(
            "packets-sent", "Packets sent", "MAVLink packets sent", 0, G_MAXUINT64, 0, ro));
    g_object_class_install_property(gobject_class, PROP_BAD_PACKETS,
        g_param_spec_uint64("bad-packets", "Bad packets",
            "Packets ignored for a bad checksum, length or framing, or stray bytes", 0, G_MAXUINT64,
            0, ro));
    g_object_class_install_property(gobject_class, PROP_FOREIGN_PACKETS,
        g_param_spec_uint64("foreign-packets", "Foreign packets",
            "Valid packets ignored: for another component, or of messages not used here", 0,
            G_MAXUINT64, 0, ro));

    gst_type_mark_as_plugin_api(
        gst_mavlink_camera_transport_get_type(), static_cast<GstPluginAPIFlags>(0));
}
