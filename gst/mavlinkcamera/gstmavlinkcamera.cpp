// SPDX-License-Identifier: LGPL-2.1-or-later
// The mavlinkcamera element: a MAVLink camera component over UDP or a serial line that starts
// and stops the upstream colorhisttrack's target and streams CAMERA_TRACKING_IMAGE_STATUS.

/**
 * SECTION:element-mavlinkcamera
 * @title: mavlinkcamera
 *
 * Makes the pipeline a MAVLink 2 camera component (MAV_TYPE_CAMERA) with visual tracking, for
 * ground stations and autopilots that speak the MAVLink camera protocol. Place it after
 * `colorhisttrack`; frames pass unchanged. It sends HEARTBEAT once a second and answers
 * `COMMAND_LONG` and `COMMAND_INT` with `COMMAND_ACK` to the sender (in MAVLink 1 to a MAVLink
 * 1 sender): `MAV_CMD_REQUEST_MESSAGE` (CAMERA_INFORMATION, CAMERA_TRACKING_IMAGE_STATUS,
 * VIDEO_STREAM_INFORMATION, MESSAGE_INTERVAL, PROTOCOL_VERSION),
 * `MAV_CMD_REQUEST_CAMERA_INFORMATION`, `MAV_CMD_REQUEST_VIDEO_STREAM_INFORMATION`,
 * `MAV_CMD_REQUEST_PROTOCOL_VERSION`, `MAV_CMD_GET_MESSAGE_INTERVAL`,
 * `MAV_CMD_SET_MESSAGE_INTERVAL` (for the status), `MAV_CMD_CAMERA_TRACK_RECTANGLE`,
 * `MAV_CMD_CAMERA_TRACK_POINT` (a square of twice the radius, a fraction of the image width;
 * radius 0 is one pixel) and `MAV_CMD_CAMERA_STOP_TRACKING`. Camera commands for another
 * target camera id than 0 or `component-id` are denied.
 *
 * A track command sends an add with a request id upstream in a `colorhisttrack-command`
 * event; colorhisttrack answers with a `colorhisttrack-command-result` event on the next
 * frame, and only then is the command acked: ACCEPTED once the target runs (the one started
 * before is removed then, so a refused command leaves it tracked), DENIED for a box the
 * tracker cannot use. One track command is in flight at a time; others meanwhile get
 * TEMPORARILY_REJECTED, so a burst cannot pile up targets. Only targets it started itself are
 * ever reported or stopped. `CAMERA_TRACKING_IMAGE_STATUS` goes out `status-rate` times a
 * second while tracking with the box in 0..1 coordinates: ACTIVE while the target is tracked,
 * COASTING (with the last box) while it is lost, one IDLE when tracking ends; while idle only
 * after a ground station set an interval with SET_MESSAGE_INTERVAL. With `video-uri` it
 * advertises the video stream (CAMERA_CAP_FLAGS_HAS_VIDEO_STREAM, VIDEO_STREAM_INFORMATION).
 *
 * Over UDP the element binds `bind-address`:`bind-port` and sends to `remote-host`:
 * `remote-port` when set, and to every ground station heard from in the last 10 s (up to 8),
 * so several are served at once and one that comes back on another port is served again.
 * The default bind address 0.0.0.0 is every interface, as ground stations expect: anyone who
 * reaches the port may command the camera unless `signing-key` (MAVLink 2 message signing:
 * unsigned frames, bad signatures and replayed timestamps are refused), `allowed-systems` or
 * `allowed-address` say otherwise; refusals are counted in `refused-packets`. Over a serial
 * line (`device`, a terminal; `baud-rate`, raw 8N1) it reads and writes the same frames; a
 * device that vanishes is reopened. Packets with a bad checksum or framing are ignored and
 * counted in `bad-packets`; packets for another component or of messages it does not use are
 * ignored and counted in `foreign-packets`. All I/O runs in a thread of its own, never in the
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

#include "chtboxrequest.h"
#include "chtcommand.h"
#include "chtenumtype.h"
#include "chtmavlink.h"
#include "chtmavlinkcamera.h"
#include "chtproperty.h"
#include "chtroiwalk.h"
#include "chtserial.h"
#include "chtserialproperty.h"
#include "chtwarnings.h"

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
// "Component ids 1-6 should never be used for MAVLink cameras" (they name autopilot cameras).
constexpr guint kMinComponentId = 7;
constexpr double kDefaultStatusRate = 10.0;
constexpr double kMaxStatusRate = 100.0;
// The slowest status SET_MESSAGE_INTERVAL may ask for (one an hour), and the longest period
// the status-rate property turns into, so that no period overflows the clock.
constexpr double kMinRequestedRate = 1.0 / 3600.0;
constexpr std::int64_t kMaxStatusPeriodNs = 3600LL * 1000000000LL;
constexpr double kDefaultPointSize = 0.1;
constexpr auto kHeartbeatInterval = std::chrono::seconds(1);
constexpr auto kReopenInterval = std::chrono::milliseconds(500);
// How long a track command waits for colorhisttrack's answer before it is acked anyway.
constexpr auto kRequestTimeout = std::chrono::milliseconds(1500);
// Ground stations served at once (each sends a heartbeat a second); one not heard from for
// kPeerTimeout is dropped, and a new one beyond kMaxPeers replaces the longest silent.
constexpr std::size_t kMaxPeers = 8;
constexpr auto kPeerTimeout = std::chrono::seconds(10);
// A datagram can hold 65,507 bytes of UDP payload; read it whole so that no frame is cut.
constexpr std::size_t kDatagramSize = 65535;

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
    std::optional<mav::SigningKey> signingKey;
    std::string allowedSystemsText;
    std::vector<std::uint8_t> allowedSystems; // empty: every system
    std::string allowedAddressText;
    mav::AddressFilter allowedAddress; // mask 0: every address
    std::string videoUri;
};

// Where a frame came from, and so where its answer goes (length 0: the serial line).
using Sender = mav::Endpoint;
static_assert(sizeof(sockaddr_storage) <= sizeof(Sender::address));

Sender senderOf(const sockaddr_storage &a, socklen_t length)
{
    Sender e;
    std::memcpy(e.address.data(), &a, length);
    e.length = length;
    return e;
}

const sockaddr *sockaddrOf(const Sender &e)
{
    return reinterpret_cast<const sockaddr *>(e.address.data());
}

struct Counters {
    std::atomic<guint64> received{0};
    std::atomic<guint64> sent{0};
    std::atomic<guint64> bad{0};
    std::atomic<guint64> foreign{0};
    std::atomic<guint64> refused{0};
};

// The link, touched only by start/stop and the I/O thread between them.
struct Link {
    int fd = -1;
    bool udp = true;
    std::optional<sockaddr_storage> remote;
    socklen_t remoteLength = 0;
    mav::PeerTable peers{kMaxPeers, kPeerTimeout}; // ground stations heard from (udp)
    int lineVersion = 2; // of the last frame on the serial line
    mav::Parser parser;
    std::optional<mav::Signer> signer;
    std::vector<std::uint8_t> buffer = std::vector<std::uint8_t>(kDatagramSize);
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

std::uint64_t signingNow()
{
    return mav::signingTimestamp(g_get_real_time());
}

} // namespace

struct GstMavlinkCameraPrivate {
    // settingsMutex and trackMutex are never held together, nor while posting a message or
    // pushing an event.
    chtgst::Mutex settingsMutex;
    Settings settings CHT_GUARDED_BY(settingsMutex);
    chtgst::Mutex trackMutex;
    // What the ground station asked for and got.
    mav::TrackState track CHT_GUARDED_BY(trackMutex){kRequestTimeout};
    int width CHT_GUARDED_BY(trackMutex) = 0; // of the negotiated caps
    int height CHT_GUARDED_BY(trackMutex) = 0;
    double framerate CHT_GUARDED_BY(trackMutex) = 0;
    chtgst::SettingWarnings warnings; // refused values, kept until there is a bus
    Counters counters;
    std::atomic<guint> boundPort{0};
    std::atomic<guint> nextRequestId{1};
    // Whether a ground station asked for the status while idle (SET_MESSAGE_INTERVAL).
    std::atomic<bool> idleStatus{false};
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

CHT_DEFINE_ENUM_TYPE(gst_mavlink_camera_transport_get_type, "GstMavlinkCameraTransport",
    {GST_MAVLINK_CAMERA_TRANSPORT_UDP, "UDP datagrams (bind-port, remote-host)", "udp"},
    {GST_MAVLINK_CAMERA_TRANSPORT_SERIAL, "A serial line (device, baud-rate)", "serial"})

namespace
{

// --- sending (I/O thread) ---

std::vector<std::uint8_t> frameFor(GstMavlinkCameraPrivate *priv, std::uint32_t id,
    const std::vector<std::uint8_t> &payload, int version)
{
    Link &link = priv->link;
    const auto system = static_cast<std::uint8_t>(priv->active.systemId);
    const auto component = static_cast<std::uint8_t>(priv->active.componentId);
    if (link.signer) {
        const mav::Sign sign = link.signer->next(signingNow());
        return mav::encodeFrame(link.sequence++, system, component, id, payload, &sign);
    }
    // A MAVLink 1 peer is answered in MAVLink 1 where the message exists there.
    if (version == 1 && id <= 255)
        return mav::encodeFrameV1(link.sequence++, system, component, id, payload);
    return mav::encodeFrame(link.sequence++, system, component, id, payload);
}

void sendTo(GstMavlinkCameraPrivate *priv, const std::vector<std::uint8_t> &frame,
    const sockaddr *a, socklen_t l)
{
    if (::sendto(priv->link.fd, frame.data(), frame.size(), MSG_NOSIGNAL, a, l)
        == static_cast<ssize_t>(frame.size()))
        ++priv->counters.sent;
}

void writeLine(GstMavlinkCameraPrivate *priv, const std::vector<std::uint8_t> &frame)
{
    // Non-blocking: a frame the line cannot take now is dropped whole or cut; the receiver's
    // parser resynchronises on the next frame.
    if (::write(priv->link.fd, frame.data(), frame.size()) == static_cast<ssize_t>(frame.size()))
        ++priv->counters.sent;
}

// To remote-host and every ground station being served.
void broadcast(GstMavlinkCamera *self, std::uint32_t id, const std::vector<std::uint8_t> &payload)
{
    GstMavlinkCameraPrivate *priv = self->priv;
    Link &link = priv->link;
    if (link.fd < 0)
        return;
    if (!link.udp) {
        writeLine(priv, frameFor(priv, id, payload, link.lineVersion));
        return;
    }
    if (link.remote)
        sendTo(priv, frameFor(priv, id, payload, 2),
            reinterpret_cast<const sockaddr *>(&*link.remote), link.remoteLength);
    for (const mav::PeerTable::Peer &p : link.peers.peers()) {
        const Sender &e = p.endpoint;
        if (!(link.remote
                && sameAddress(*reinterpret_cast<const sockaddr_storage *>(e.address.data()),
                    e.length, *link.remote, link.remoteLength)))
            sendTo(priv, frameFor(priv, id, payload, e.version), sockaddrOf(e), e.length);
    }
}

// To the sender of a request only, in its MAVLink version.
void reply(GstMavlinkCamera *self, const Sender &to, std::uint32_t id,
    const std::vector<std::uint8_t> &payload)
{
    GstMavlinkCameraPrivate *priv = self->priv;
    if (priv->link.fd < 0)
        return;
    const std::vector<std::uint8_t> frame = frameFor(priv, id, payload, to.version);
    if (to.length == 0)
        writeLine(priv, frame);
    else
        sendTo(priv, frame, sockaddrOf(to), to.length);
}

mav::CameraTrackingImageStatus currentStatus(GstMavlinkCameraPrivate *priv)
{
    chtgst::MutexLocker lock(priv->trackMutex);
    return priv->track.status();
}

mav::CameraInformation cameraInformation(GstMavlinkCameraPrivate *priv)
{
    mav::CameraInformation info;
    info.timeBootMs = static_cast<std::uint32_t>(
        std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - priv->started)
            .count());
    info.firmwareVersion = 2u << 8; // 0.2.0: (dev << 24) | (patch << 16) | (minor << 8) | major
    // "Use NaN if not known": the element knows nothing of the lens or the sensor.
    info.focalLength = info.sensorSizeH = info.sensorSizeV = std::nanf("");
    info.flags = mav::kCapTrackingPoint | mav::kCapTrackingRectangle;
    if (!priv->active.videoUri.empty())
        info.flags |= mav::kCapVideoStream;
    info.vendorName = "colorhisttrack";
    info.modelName = "mavlinkcamera";
    chtgst::MutexLocker lock(priv->trackMutex);
    info.resolutionH = static_cast<std::uint16_t>(priv->width);
    info.resolutionV = static_cast<std::uint16_t>(priv->height);
    return info;
}

mav::VideoStreamInformation videoStreamInformation(GstMavlinkCameraPrivate *priv)
{
    mav::VideoStreamInformation v;
    const std::string &uri = priv->active.videoUri;
    v.type = g_str_has_prefix(uri.c_str(), "udp://") ? 1 // VIDEO_STREAM_TYPE_RTPUDP
        : g_str_has_prefix(uri.c_str(), "tcp://")    ? 2 // VIDEO_STREAM_TYPE_TCP_MPEG
                                                     : mav::kVideoStreamTypeRtsp;
    v.flags = mav::kVideoStreamRunning;
    v.streamId = 1;
    v.count = 1;
    v.name = "colorhisttrack";
    v.uri = uri;
    chtgst::MutexLocker lock(priv->trackMutex);
    v.resolutionH = static_cast<std::uint16_t>(priv->width);
    v.resolutionV = static_cast<std::uint16_t>(priv->height);
    v.framerate = static_cast<float>(priv->framerate);
    return v;
}

// --- commands (I/O thread) ---

gboolean pushUpstream(GstMavlinkCamera *self, GstEvent *event)
{
    return gst_pad_push_event(GST_BASE_TRANSFORM_SINK_PAD(self), event);
}

double statusRate(GstMavlinkCameraPrivate *priv)
{
    chtgst::MutexLocker lock(priv->settingsMutex);
    return priv->settings.statusRate;
}

// The camera id of a camera command: 0 (every camera) or ours.
bool forThisCamera(GstMavlinkCameraPrivate *priv, float cameraId)
{
    return cameraId == 0.0f || cameraId == static_cast<float>(priv->active.componentId);
}

// Sends an add for the normalised box upstream; the ACK waits for colorhisttrack's answer
// (see gst_mavlink_camera_sink_event). Returns a result only when it is known now.
std::optional<mav::Result> startTracking(GstMavlinkCamera *self, const mav::CommandLong &c,
    const Sender &sender, double x0, double y0, double x1, double y1, std::uint8_t mode)
{
    GstMavlinkCameraPrivate *priv = self->priv;
    const guint requestId = priv->nextRequestId++;
    {
        chtgst::MutexLocker lock(priv->trackMutex);
        if (priv->width <= 0)
            return mav::Result::TemporarilyRejected; // no frame size yet
        // The box colorhisttrack will make of it: the same numbers through the same rounding
        // (BoxRequest::toPixels, each edge to the nearest pixel). Under a pixel is no box.
        if (chtgst::BoxRequest{x0, y0, x1 - x0, y1 - y0, true}
                .toPixels(priv->width, priv->height)
                .empty()) {
            GST_WARNING_OBJECT(self, "box %g,%g-%g,%g denied: under a pixel", x0, y0, x1, y1);
            return mav::Result::Denied;
        }
        // One at a time: a burst cannot queue targets colorhisttrack must learn.
        if (!priv->track.begin(
                requestId, c.command, sender, mav::NormalBox{x0, y0, x1, y1}, mode, Clock::now())) {
            GST_DEBUG_OBJECT(self, "busy: command %u temporarily rejected", c.command);
            return mav::Result::TemporarilyRejected;
        }
    }
    if (!pushUpstream(self,
            gst_cht_command_event_new_add_request(
                x0, y0, x1 - x0, y1 - y0, TRUE, "mavlink", requestId))) {
        GST_WARNING_OBJECT(self, "no colorhisttrack upstream took the target");
        chtgst::MutexLocker lock(priv->trackMutex);
        priv->track.cancel(requestId);
        return mav::Result::Failed;
    }
    return std::nullopt;
}

void sendAck(GstMavlinkCamera *self, const Sender &to, std::uint16_t command, mav::Result r);
void postCommandMessage(
    GstMavlinkCamera *self, const Sender &from, std::uint16_t command, mav::Result r);

// Stops our own target only (never one an application started); a request in flight is
// abandoned (its target is removed when colorhisttrack reports it) and acked FAILED.
mav::Result stopTracking(GstMavlinkCamera *self)
{
    GstMavlinkCameraPrivate *priv = self->priv;
    std::uint32_t id = 0;
    std::optional<mav::TrackState::Finished> dropped;
    {
        chtgst::MutexLocker lock(priv->trackMutex);
        id = priv->track.stop(dropped);
    }
    if (dropped) {
        postCommandMessage(self, dropped->sender, dropped->command, dropped->result);
        sendAck(self, dropped->sender, dropped->command, dropped->result);
    }
    if (id)
        pushUpstream(self, gst_cht_command_event_new_remove(id));
    return mav::Result::Accepted;
}

// What a command asks to be sent after its ACK.
struct Replies {
    bool cameraInformation = false;
    bool status = false;
    bool videoStream = false;
    bool protocolVersion = false;
    std::optional<std::uint16_t> interval; // MESSAGE_INTERVAL of this message
};

std::int32_t intervalOf(GstMavlinkCameraPrivate *priv, std::uint16_t id)
{
    if (id == mav::kMsgHeartbeat)
        return 1000000;
    const double rate = statusRate(priv);
    if (rate <= 0)
        return -1;
    return static_cast<std::int32_t>(
        std::lround(mav::periodNanoseconds(rate, kMaxStatusRate, kMaxStatusPeriodNs) / 1000.0));
}

bool sendsMessage(GstMavlinkCameraPrivate *priv, float id)
{
    return id == static_cast<float>(mav::kMsgCameraInformation)
        || id == static_cast<float>(mav::kMsgCameraTrackingImageStatus)
        || id == static_cast<float>(mav::kMsgProtocolVersion)
        || id == static_cast<float>(mav::kMsgMessageInterval)
        || (id == static_cast<float>(mav::kMsgVideoStreamInformation)
            && !priv->active.videoUri.empty());
}

// A MESSAGE_INTERVAL answer about message `of` (its interval is reported for the heartbeat and
// the status only).
mav::Result answerInterval(float of, Replies &out)
{
    if (of != static_cast<float>(mav::kMsgHeartbeat)
        && of != static_cast<float>(mav::kMsgCameraTrackingImageStatus))
        return mav::Result::Unsupported;
    out.interval = static_cast<std::uint16_t>(of);
    return mav::Result::Accepted;
}

// Handles one command; returns the ACK's result, or nullopt when the ACK comes later.
std::optional<mav::Result> handleCommand(
    GstMavlinkCamera *self, const mav::CommandLong &c, const Sender &sender, Replies &out)
{
    GstMavlinkCameraPrivate *priv = self->priv;
    switch (c.command) {
    case mav::kCmdRequestMessage: {
        const float id = c.param[0];
        if (!sendsMessage(priv, id))
            return mav::Result::Unsupported;
        if (id == static_cast<float>(mav::kMsgCameraInformation))
            out.cameraInformation = true;
        else if (id == static_cast<float>(mav::kMsgCameraTrackingImageStatus))
            out.status = true;
        else if (id == static_cast<float>(mav::kMsgProtocolVersion))
            out.protocolVersion = true;
        else if (id == static_cast<float>(mav::kMsgVideoStreamInformation)) {
            if (c.param[1] != 0.0f && c.param[1] != 1.0f)
                return mav::Result::Denied; // stream 1 is the only one
            out.videoStream = true;
        } else { // MESSAGE_INTERVAL of param 2
            return answerInterval(c.param[1], out);
        }
        return mav::Result::Accepted;
    }
    case mav::kCmdRequestCameraInformation:
        if (c.param[0] != 0.0f && c.param[0] != 1.0f)
            return mav::Result::Denied;
        out.cameraInformation = c.param[0] == 1.0f; // "0: no action"
        return mav::Result::Accepted;
    case mav::kCmdRequestVideoStreamInformation:
        if (priv->active.videoUri.empty())
            return mav::Result::Unsupported;
        if (c.param[0] != 0.0f && c.param[0] != 1.0f)
            return mav::Result::Denied;
        out.videoStream = true;
        return mav::Result::Accepted;
    case mav::kCmdRequestProtocolVersion:
        if (c.param[0] != 1.0f)
            return c.param[0] == 0.0f ? mav::Result::Accepted : mav::Result::Denied;
        out.protocolVersion = true;
        return mav::Result::Accepted;
    case mav::kCmdGetMessageInterval:
        return answerInterval(c.param[0], out);
    case mav::kCmdSetMessageInterval: {
        if (c.param[0] != static_cast<float>(mav::kMsgCameraTrackingImageStatus))
            return mav::Result::Unsupported;
        const std::optional<double> rate = mav::rateFromInterval(
            c.param[1], kDefaultStatusRate, kMinRequestedRate, kMaxStatusRate);
        if (!rate) {
            GST_WARNING_OBJECT(self, "SET_MESSAGE_INTERVAL %g us denied: not -1, 0 or %g..%g us",
                c.param[1], 1e6 / kMaxStatusRate, 1e6 / kMinRequestedRate);
            return mav::Result::Denied;
        }
        {
            chtgst::MutexLocker lock(priv->settingsMutex);
            priv->settings.statusRate = *rate;
        }
        // An interval asks for the stream even while idle; 0 is the default (while tracking).
        priv->idleStatus = c.param[1] > 0;
        g_object_notify(G_OBJECT(self), "status-rate");
        out.interval = mav::kMsgCameraTrackingImageStatus;
        return mav::Result::Accepted;
    }
    case mav::kCmdCameraTrackRectangle: {
        const float x0 = c.param[0], y0 = c.param[1], x1 = c.param[2], y1 = c.param[3];
        if (!forThisCamera(priv, c.param[4])) {
            GST_WARNING_OBJECT(self, "TRACK_RECTANGLE for camera %g denied: not ours", c.param[4]);
            return mav::Result::Denied;
        }
        if (!unitInterval(x0) || !unitInterval(y0) || !unitInterval(x1) || !unitInterval(y1)
            || x1 <= x0 || y1 <= y0) {
            GST_WARNING_OBJECT(
                self, "TRACK_RECTANGLE %g,%g-%g,%g denied: not a box inside 0..1", x0, y0, x1, y1);
            return mav::Result::Denied;
        }
        return startTracking(self, c, sender, x0, y0, x1, y1, mav::kTrackingModeRectangle);
    }
    case mav::kCmdCameraTrackPoint: {
        const float x = c.param[0], y = c.param[1], radius = c.param[2];
        if (!forThisCamera(priv, c.param[3])) {
            GST_WARNING_OBJECT(self, "TRACK_POINT for camera %g denied: not ours", c.param[3]);
            return mav::Result::Denied;
        }
        if (!unitInterval(x) || !unitInterval(y) || !unitInterval(radius)) {
            GST_WARNING_OBJECT(
                self, "TRACK_POINT %g,%g radius %g denied: outside 0..1", x, y, radius);
            return mav::Result::Denied;
        }
        int width, height;
        {
            chtgst::MutexLocker lock(priv->trackMutex);
            if (priv->width <= 0)
                return mav::Result::TemporarilyRejected;
            width = priv->width;
            height = priv->height;
        }
        // "0 is one pixel, 1 is full image width": a square of 2 * radius * width pixels (at
        // least one), centred on the point and kept inside the frame.
        const double side = std::max(1.0, 2.0 * radius * width);
        const double w = std::min(side / width, 1.0), h = std::min(side / height, 1.0);
        const double x0 = std::clamp(x - w / 2, 0.0, 1.0 - w);
        const double y0 = std::clamp(y - h / 2, 0.0, 1.0 - h);
        return startTracking(self, c, sender, x0, y0, x0 + w, y0 + h, mav::kTrackingModePoint);
    }
    case mav::kCmdCameraStopTracking: {
        if (!forThisCamera(priv, c.param[0]))
            return mav::Result::Denied;
        return stopTracking(self); // the I/O loop says the end with one IDLE status
    }
    default:
        return mav::Result::Unsupported;
    }
}

void postCommandMessage(
    GstMavlinkCamera *self, const Sender &from, std::uint16_t command, mav::Result r)
{
    gst_element_post_message(GST_ELEMENT(self),
        gst_message_new_element(GST_OBJECT(self),
            gst_structure_new("mavlinkcamera-command", "command", G_TYPE_UINT, command, "result",
                G_TYPE_STRING, resultName(r), "source-system", G_TYPE_UINT, from.systemId,
                "source-component", G_TYPE_UINT, from.componentId, nullptr)));
}

void sendAck(GstMavlinkCamera *self, const Sender &to, std::uint16_t command, mav::Result r)
{
    mav::CommandAck ack;
    ack.command = command;
    ack.result = r;
    ack.targetSystem = to.systemId;
    ack.targetComponent = to.componentId;
    reply(self, to, mav::kMsgCommandAck, mav::pack(ack));
}

void sendStatus(GstMavlinkCamera *self, const Sender *to = nullptr)
{
    const mav::CameraTrackingImageStatus s = currentStatus(self->priv);
    if (to)
        reply(self, *to, mav::kMsgCameraTrackingImageStatus, mav::pack(s));
    else
        broadcast(self, mav::kMsgCameraTrackingImageStatus, mav::pack(s));
}

// The ACK of a track command whose answer came (or whose time ran out).
void finishRequest(GstMavlinkCamera *self)
{
    GstMavlinkCameraPrivate *priv = self->priv;
    std::optional<mav::TrackState::Finished> done;
    {
        chtgst::MutexLocker lock(priv->trackMutex);
        done = priv->track.finish(Clock::now());
    }
    if (!done)
        return;
    GST_INFO_OBJECT(self, "command %u (request %u) from %u/%u: %s", done->command, done->requestId,
        done->sender.systemId, done->sender.componentId, resultName(done->result));
    postCommandMessage(self, done->sender, done->command, done->result);
    sendAck(self, done->sender, done->command, done->result);
}

// Whether a valid frame passes signing and the allowed senders.
bool admitted(GstMavlinkCamera *self, const mav::Frame &f)
{
    GstMavlinkCameraPrivate *priv = self->priv;
    if (priv->link.signer) {
        const mav::Signer::Verdict v = priv->link.signer->check(f, signingNow());
        if (v != mav::Signer::Verdict::Accepted) {
            ++priv->counters.refused;
            GST_LOG_OBJECT(self, "frame %u from %u/%u refused: %s", f.messageId, f.systemId,
                f.componentId, mav::Signer::name(v));
            return false;
        }
    }
    const auto &allowed = priv->active.allowedSystems;
    if (!allowed.empty()
        && std::find(allowed.begin(), allowed.end(), f.systemId) == allowed.end()) {
        ++priv->counters.refused;
        GST_LOG_OBJECT(self, "frame from system %u refused: not in allowed-systems", f.systemId);
        return false;
    }
    return true;
}

// Handles one valid frame; returns whether its sender is a ground station to serve (it spoke
// to us or to everyone, and passed the checks).
bool handleFrame(GstMavlinkCamera *self, const mav::Frame &f, Sender sender)
{
    GstMavlinkCameraPrivate *priv = self->priv;
    const guint ourSystem = priv->active.systemId, ourComponent = priv->active.componentId;
    if (f.systemId == ourSystem && f.componentId == ourComponent) {
        ++priv->counters.foreign;
        return false;
    }
    if (!admitted(self, f))
        return false;
    ++priv->counters.received;
    if (f.messageId == mav::kMsgHeartbeat)
        return true; // it tells us the sender is there: the caller learns its address
    if (f.messageId != mav::kMsgCommandLong && f.messageId != mav::kMsgCommandInt) {
        ++priv->counters.foreign;
        return false;
    }
    const mav::CommandLong c = f.messageId == mav::kMsgCommandLong
        ? mav::unpackCommandLong(f.payload)
        : mav::toCommandLong(mav::unpackCommandInt(f.payload));
    if ((c.targetSystem != 0 && c.targetSystem != ourSystem)
        || (c.targetComponent != 0 && c.targetComponent != ourComponent)) {
        ++priv->counters.foreign; // for another component: not ours to answer
        return false;
    }
    sender.version = f.version;
    sender.systemId = f.systemId;
    sender.componentId = f.componentId;
    Replies replies;
    const std::optional<mav::Result> r = handleCommand(self, c, sender, replies);
    if (r) {
        GST_INFO_OBJECT(self, "command %u from %u/%u: %s", c.command, f.systemId, f.componentId,
            resultName(*r));
        // The application hears of the command before the ground station hears the answer, so
        // a sender that has its ack can rely on the bus message being there.
        postCommandMessage(self, sender, c.command, *r);
        sendAck(self, sender, c.command, *r);
    }
    if (replies.cameraInformation)
        reply(self, sender, mav::kMsgCameraInformation, mav::pack(cameraInformation(priv)));
    if (replies.videoStream)
        reply(
            self, sender, mav::kMsgVideoStreamInformation, mav::pack(videoStreamInformation(priv)));
    if (replies.protocolVersion) {
        Sender v2 = sender;
        v2.version = 2; // PROTOCOL_VERSION is a MAVLink 2 message
        reply(self, v2, mav::kMsgProtocolVersion, mav::pack(mav::ProtocolVersion{}));
    }
    if (replies.interval)
        reply(self, sender, mav::kMsgMessageInterval,
            mav::pack(
                mav::MessageInterval{intervalOf(priv, *replies.interval), *replies.interval}));
    if (replies.status)
        sendStatus(self, &sender);
    return true;
}

void learnPeer(GstMavlinkCamera *self, const Sender &from)
{
    if (self->priv->link.peers.heard(from, Clock::now()))
        GST_INFO_OBJECT(self, "serving %s",
            addressString(*reinterpret_cast<const sockaddr_storage *>(from.address.data()))
                .c_str());
}

void forgetSilentPeers(GstMavlinkCamera *self)
{
    for (const Sender &gone : self->priv->link.peers.forgetSilent(Clock::now()))
        GST_INFO_OBJECT(self, "%s went silent: no longer serving it",
            addressString(*reinterpret_cast<const sockaddr_storage *>(gone.address.data()))
                .c_str());
}

// Feeds what arrived to the parser and handles its frames (from `from`, or the serial line).
void consume(GstMavlinkCamera *self, const std::uint8_t *data, std::size_t size,
    const sockaddr_storage *from, socklen_t fromLength)
{
    GstMavlinkCameraPrivate *priv = self->priv;
    const mav::ParserStats before = priv->link.parser.stats();
    std::vector<mav::Frame> frames;
    auto collect = [&](const mav::Frame &f) { frames.push_back(f); };
    if (from)
        priv->link.parser.feedDatagram(data, size, collect);
    else
        priv->link.parser.feed(data, size, collect);
    const mav::ParserStats &after = priv->link.parser.stats();
    priv->counters.bad += (after.badFrames - before.badFrames)
        + (after.garbageBytes != before.garbageBytes ? 1 : 0);
    priv->counters.foreign += after.unknownFrames - before.unknownFrames;
    const Sender sender = from ? senderOf(*from, fromLength) : Sender{};
    for (const mav::Frame &f : frames) {
        if (!handleFrame(self, f, sender))
            continue;
        Sender heard = sender;
        heard.version = f.version;
        heard.systemId = f.systemId;
        heard.componentId = f.componentId;
        if (from)
            learnPeer(self, heard);
        else
            priv->link.lineVersion = f.version;
    }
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

// Opens the serial device; a descriptor that is not a terminal (/dev/null, a plain file) is
// refused: it reads end-of-file forever and would spin the I/O thread.
int openLine(const std::string &device, guint baudRate, std::string &why)
{
    const char *call = nullptr;
    const int fd = chtserial::openSerial(device, O_RDWR, baudRate, &call);
    if (fd < 0) {
        why = std::string(call) + ": " + g_strerror(errno);
        return -1;
    }
    if (!isatty(fd)) {
        why = "isatty(): not a terminal (a serial adapter or a pseudo-terminal is needed)";
        ::close(fd);
        return -1;
    }
    return fd;
}

// Opens the link of `s` into `link`; on failure returns false with `what` and `why` set.
bool openLink(const Settings &s, Link &link, guint &boundPort, std::string &what, std::string &why)
{
    link = Link{};
    if (s.signingKey)
        link.signer.emplace(*s.signingKey);
    if (s.transport == GST_MAVLINK_CAMERA_TRANSPORT_SERIAL) {
        link.udp = false;
        if (s.device.empty()) {
            what = "No serial device set.";
            why = "set the device property to a tty or pseudo-terminal";
            return false;
        }
        link.fd = openLine(s.device, s.baudRate, why);
        if (link.fd < 0) {
            what = "Could not open serial device \"" + s.device + "\".";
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

bool addressAllowed(GstMavlinkCameraPrivate *priv, const sockaddr_storage &from)
{
    const mav::AddressFilter &filter = priv->active.allowedAddress;
    if (filter.mask == 0)
        return true;
    if (from.ss_family != AF_INET)
        return false;
    const auto *in = reinterpret_cast<const sockaddr_in *>(&from);
    return filter.matches(ntohl(in->sin_addr.s_addr));
}

void readLink(GstMavlinkCamera *self, bool hangUp)
{
    GstMavlinkCameraPrivate *priv = self->priv;
    Link &link = priv->link;
    std::uint8_t *buf = link.buffer.data();
    const std::size_t size = link.buffer.size();
    // Bounded, so that a flood cannot keep the thread from its heartbeats and statuses.
    for (int i = 0; i < 256; ++i) {
        if (link.udp) {
            sockaddr_storage from{};
            socklen_t fromLength = sizeof from;
            const ssize_t n = ::recvfrom(
                link.fd, buf, size, 0, reinterpret_cast<sockaddr *>(&from), &fromLength);
            if (n < 0)
                return; // EAGAIN, or an ICMP error of an earlier send: nothing to read
            if (!addressAllowed(priv, from)) {
                ++priv->counters.refused;
                continue;
            }
            consume(self, buf, static_cast<std::size_t>(n), &from, fromLength);
        } else {
            const ssize_t n = ::read(link.fd, buf, size);
            if (n > 0) {
                consume(self, buf, static_cast<std::size_t>(n), nullptr, 0);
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
    std::string why;
    const int fd = openLine(priv->active.device, priv->active.baudRate, why);
    if (fd < 0) {
        GST_LOG_OBJECT(
            self, "serial device \"%s\" not back: %s", priv->active.device.c_str(), why.c_str());
        return;
    }
    link.fd = fd;
    link.vanished = false;
    GST_INFO_OBJECT(self, "serial device \"%s\" is back", priv->active.device.c_str());
    GST_ELEMENT_INFO(self, RESOURCE, OPEN_READ_WRITE,
        ("serial device \"%s\" is back", priv->active.device.c_str()), (nullptr));
}

bool tracking(GstMavlinkCameraPrivate *priv)
{
    chtgst::MutexLocker lock(priv->trackMutex);
    return priv->track.phase() != mav::TrackState::Phase::Idle;
}

void ioLoop(GstMavlinkCamera *self)
{
    GstMavlinkCameraPrivate *priv = self->priv;
    Link &link = priv->link;
    Clock::time_point nextHeartbeat = Clock::now();
    // Bounded for any rate, so that it fits the clock and never makes a busy loop.
    mav::StatusSchedule statuses(kMaxStatusRate, kMaxStatusPeriodNs, Clock::now());
    while (!priv->quit.load()) {
        const double rate = statusRate(priv);
        const Clock::time_point now = Clock::now();
        finishRequest(self);
        if (now >= nextHeartbeat) {
            broadcast(self, mav::kMsgHeartbeat, mav::pack(mav::Heartbeat{}));
            nextHeartbeat += kHeartbeatInterval;
            if (nextHeartbeat < now)
                nextHeartbeat = now + kHeartbeatInterval;
            forgetSilentPeers(self);
        }
        // "Sent while in active tracking": idle only when a ground station set an interval;
        // the end of tracking is said with one IDLE status.
        if (statuses.step(now, rate, tracking(priv), priv->idleStatus.load()))
            sendStatus(self);
        if (link.fd < 0 && link.vanished && now - link.lastReopen >= kReopenInterval)
            reopenSerial(self);

        // Wake for the next heartbeat, status, reopen, or request deadline; at least every
        // 100 ms (which also catches a new status-rate or a SET_MESSAGE_INTERVAL).
        Clock::time_point wake
            = std::min(nextHeartbeat, Clock::now() + std::chrono::milliseconds(100));
        if (statuses.next())
            wake = std::min(wake, *statuses.next());
        if (link.fd < 0 && link.vanished)
            wake = std::min(wake, link.lastReopen + kReopenInterval);
        const auto ms
            = std::chrono::duration_cast<std::chrono::milliseconds>(wake - Clock::now()).count();
        pollfd fds[2] = {{priv->wakeFd, POLLIN, 0}, {link.fd, POLLIN, 0}};
        const int n
            = ::poll(fds, link.fd >= 0 ? 2 : 1, static_cast<int>(std::clamp<long>(ms, 0, 100)));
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

void wakeIo(GstMavlinkCameraPrivate *priv)
{
    if (priv->wakeFd >= 0)
        eventfd_write(priv->wakeFd, 1);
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

static GstStateChangeReturn gst_mavlink_camera_change_state(
    GstElement *element, GstStateChange transition)
{
    if (transition == GST_STATE_CHANGE_NULL_TO_READY
        || transition == GST_STATE_CHANGE_READY_TO_PAUSED)
        GST_MAVLINK_CAMERA(element)->priv->warnings.postPending(element);
    return GST_ELEMENT_CLASS(gst_mavlink_camera_parent_class)->change_state(element, transition);
}

static gboolean gst_mavlink_camera_start(GstBaseTransform *trans)
{
    auto *self = GST_MAVLINK_CAMERA(trans);
    GstMavlinkCameraPrivate *priv = self->priv;
    {
        chtgst::MutexLocker lock(priv->settingsMutex);
        priv->active = priv->settings;
    }
    {
        chtgst::MutexLocker lock(priv->trackMutex);
        priv->track = mav::TrackState{kRequestTimeout};
    }
    priv->idleStatus = false;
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
        GST_INFO_OBJECT(self, "MAVLink camera %u/%u on UDP port %u%s%s%s", priv->active.systemId,
            priv->active.componentId, port, priv->link.remote ? ", sending to " : "",
            priv->link.remote ? addressString(*priv->link.remote).c_str() : "",
            priv->link.signer ? ", signed" : "");
    else
        GST_INFO_OBJECT(self, "MAVLink camera %u/%u on %s at %u baud%s", priv->active.systemId,
            priv->active.componentId, priv->active.device.c_str(), priv->active.baudRate,
            priv->link.signer ? ", signed" : "");
    priv->io = std::thread(ioLoop, self);
    return TRUE;
}

static gboolean gst_mavlink_camera_stop(GstBaseTransform *trans)
{
    auto *self = GST_MAVLINK_CAMERA(trans);
    GstMavlinkCameraPrivate *priv = self->priv;
    priv->quit = true;
    wakeIo(priv);
    if (priv->io.joinable())
        priv->io.join();
    GST_INFO_OBJECT(self,
        "stopped: %" G_GUINT64_FORMAT " packets received, %" G_GUINT64_FORMAT
        " sent, %" G_GUINT64_FORMAT " bad, %" G_GUINT64_FORMAT " foreign, %" G_GUINT64_FORMAT
        " refused",
        priv->counters.received.load(), priv->counters.sent.load(), priv->counters.bad.load(),
        priv->counters.foreign.load(), priv->counters.refused.load());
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
    chtgst::MutexLocker lock(self->priv->trackMutex);
    self->priv->width = GST_VIDEO_INFO_WIDTH(&info);
    self->priv->height = GST_VIDEO_INFO_HEIGHT(&info);
    self->priv->framerate = GST_VIDEO_INFO_FPS_D(&info) > 0
        ? static_cast<double>(GST_VIDEO_INFO_FPS_N(&info)) / GST_VIDEO_INFO_FPS_D(&info)
        : 0.0;
    return TRUE;
}

// colorhisttrack's answer to one of our adds (chtcommand.h): only a target it says it started
// for our request id is ours. The old target goes only once the new one runs, so a failed
// command leaves it tracked.
static void handleResult(GstMavlinkCamera *self, const GstChtCommandResult &r)
{
    GstMavlinkCameraPrivate *priv = self->priv;
    const mav::Outcome outcome = r.outcome == GST_CHT_COMMAND_STARTED ? mav::Outcome::Started
        : r.outcome == GST_CHT_COMMAND_REFUSED                        ? mav::Outcome::Refused
                                                                      : mav::Outcome::Failed;
    std::uint32_t remove = 0;
    {
        chtgst::MutexLocker lock(priv->trackMutex);
        remove = priv->track.answer(r.request_id, outcome, r.id);
    }
    if (outcome == mav::Outcome::Started)
        GST_INFO_OBJECT(self, "request %u: colorhisttrack target %u", r.request_id, r.id);
    else
        GST_WARNING_OBJECT(self, "request %u: colorhisttrack did not start the target: %s",
            r.request_id, r.message ? r.message : "(no reason)");
    wakeIo(priv);
    if (remove)
        pushUpstream(self, gst_cht_command_event_new_remove(remove));
}

static gboolean gst_mavlink_camera_sink_event(GstBaseTransform *trans, GstEvent *event)
{
    auto *self = GST_MAVLINK_CAMERA(trans);
    GstChtCommandResult r;
    if (GST_EVENT_TYPE(event) == GST_EVENT_CUSTOM_DOWNSTREAM
        && gst_cht_command_result_event_parse(event, &r))
        handleResult(self, r);
    return GST_BASE_TRANSFORM_CLASS(gst_mavlink_camera_parent_class)->sink_event(trans, event);
}

static GstFlowReturn gst_mavlink_camera_transform_ip(GstBaseTransform *trans, GstBuffer *buf)
{
    auto *self = GST_MAVLINK_CAMERA(trans);
    GstMavlinkCameraPrivate *priv = self->priv;
    chtgst::MutexLocker lock(priv->trackMutex);
    mav::TrackState &t = priv->track;
    const gint ourId = static_cast<gint>(t.targetId());
    std::optional<mav::NormalBox> ours;
    if (ourId > 0 && priv->width > 0 && priv->height > 0) {
        const double fw = priv->width, fh = priv->height;
        gpointer state = nullptr;
        while (GstMeta *meta = gst_buffer_iterate_meta_filtered(
                   buf, &state, GST_VIDEO_REGION_OF_INTEREST_META_API_TYPE)) {
            auto *roi = reinterpret_cast<GstVideoRegionOfInterestMeta *>(meta);
            if (roi->id == ourId
                && gst_video_region_of_interest_meta_get_param(roi, chtgst::kRoiParamName)) {
                ours = mav::NormalBox{roi->x / fw, roi->y / fh,
                    std::min(1.0, (roi->x + roi->w) / fw), std::min(1.0, (roi->y + roi->h) / fh)};
                break;
            }
        }
    }
    const mav::TrackState::Phase before = t.phase();
    t.frame(ours);
    if (before == mav::TrackState::Phase::Tracking && t.phase() == mav::TrackState::Phase::Lost)
        GST_INFO_OBJECT(self, "target %d lost: coasting", ourId);
    else if (before == mav::TrackState::Phase::Lost
        && t.phase() == mav::TrackState::Phase::Tracking)
        GST_INFO_OBJECT(self, "target %d tracked again", ourId);
    return GST_FLOW_OK;
}

namespace
{

using chtgst::PropertyTable;
namespace rows = chtgst::rows;

template <typename F> auto counter(F field)
{
    return [field](GObject *e) -> guint64 {
        return field(GST_MAVLINK_CAMERA(e)->priv->counters).load();
    };
}

// allowed-systems and allowed-address: the text reads back, `parse` gives what it means; a
// value that does not parse is refused alone, the one in force stays.
template <typename T>
chtgst::PropertyRow<Settings> senderFilterRow(const char *name, const char *nick, const char *blurb,
    std::optional<T> (*parse)(const std::string &, std::string *), std::string Settings::*text,
    T Settings::*value)
{
    return rows::parsedStringRow<Settings>(
        name, nick, blurb, "",
        [=](Settings &s, const std::string &given, chtgst::Refusal *refusal) {
            std::string problem;
            std::optional<T> parsed = parse(given, &problem);
            if (!parsed) {
                *refusal = {std::string(name) + " \"" + given + "\" refused", problem};
                return false;
            }
            s.*text = given;
            s.*value = *parsed;
            return true;
        },
        [=](const Settings &s) { return s.*text; });
}

const PropertyTable<Settings> &propertyTable()
{
    const auto rw = static_cast<GParamFlags>(
        G_PARAM_READWRITE | G_PARAM_STATIC_STRINGS | GST_PARAM_MUTABLE_PLAYING);
    static const PropertyTable<Settings> table(
        {
            rows::enumRow<Settings>("transport", "Transport", "UDP datagrams or a serial line",
                CHT_FIELD(transport), gst_mavlink_camera_transport_get_type),
            rows::stringRow<Settings>("bind-address", "Bind address",
                "Local IPv4 address to listen on (udp); the default 0.0.0.0 is every interface, "
                "as ground stations expect: anyone who reaches the port can command the camera "
                "unless signing-key or allowed-address / allowed-systems are set",
                CHT_FIELD(bindAddress)),
            rows::uintRow<Settings>("bind-port", "Bind port",
                "Local UDP port to listen on; 0 = any free port (see bound-port)",
                CHT_FIELD(bindPort), 0, 65535),
            rows::stringRow<Settings>("remote-host", "Remote host",
                "Host to send to (udp), e.g. a ground station, besides every ground station "
                "heard from in the last 10 s (at most 8); empty = only those",
                CHT_FIELD(remoteHost)),
            rows::uintRow<Settings>("remote-port", "Remote port", "UDP port of remote-host",
                CHT_FIELD(remotePort), 1, 65535),
            rows::stringRow<Settings>("device", "Device",
                "Serial device (transport=serial): a tty or a pseudo-terminal", CHT_FIELD(device)),
            chtgst::baudRateRow<Settings>("Line rate in bit/s (transport=serial), a standard rate "
                                          "from 1200 to 921600 (8N1)",
                CHT_FIELD(baudRate)),
            rows::uintRow<Settings>("system-id", "System id",
                "MAVLink system id of this component (the vehicle's)", CHT_FIELD(systemId), 1, 255),
            rows::uintRow<Settings>("component-id", "Component id",
                "MAVLink component id (100 = MAV_COMP_ID_CAMERA); 1-6 name autopilot cameras "
                "and are not allowed",
                CHT_FIELD(componentId), kMinComponentId, 255),
            rows::doubleRow<Settings>("status-rate", "Status rate",
                "CAMERA_TRACKING_IMAGE_STATUS messages per second while tracking (while idle "
                "only after a ground station's SET_MESSAGE_INTERVAL); 0 = off",
                CHT_FIELD(statusRate), 0.0, kMaxStatusRate)
                .withFlags(rw),
            rows::doubleRow<Settings>("point-size", "Point box size",
                "Unused: TRACK_POINT's radius sets the box (0 = one pixel, as the "
                "protocol has it); kept so that pipelines setting it still parse",
                CHT_FIELD(pointSize), 0.01, 1.0)
                .withFlags(rw),
            rows::parsedStringRow<Settings>(
                "signing-key", "Signing key",
                "MAVLink 2 signing secret, 64 hex digits (32 bytes; write-only); when set, every "
                "frame sent is signed and only frames signed with it and a fresh timestamp are "
                "obeyed; empty = no signing",
                "",
                [](Settings &s, const std::string &text, chtgst::Refusal *refusal) {
                    std::optional<mav::SigningKey> key;
                    if (!text.empty() && !(key = mav::parseSigningKey(text))) {
                        *refusal
                            = {"signing-key refused", "it must be 64 hex digits (a 32-byte key)"};
                        return false;
                    }
                    s.signingKey = key;
                    return true;
                },
                nullptr)
                .withFlags(static_cast<GParamFlags>(
                    G_PARAM_WRITABLE | G_PARAM_STATIC_STRINGS | GST_PARAM_MUTABLE_READY)),
            senderFilterRow("allowed-systems", "Allowed systems",
                "System ids whose frames are obeyed, e.g. \"255\" or \"240-255,190\"; empty = "
                "any",
                mav::parseSystemList, &Settings::allowedSystemsText, &Settings::allowedSystems),
            senderFilterRow("allowed-address", "Allowed address",
                "IPv4 address or network (a.b.c.d[/bits]) datagrams are taken from (udp); empty "
                "= any",
                mav::parseAddressFilter, &Settings::allowedAddressText, &Settings::allowedAddress),
            rows::stringRow<Settings>("video-uri", "Video URI",
                "URI of the video stream served beside this camera (e.g. "
                "rtsp://drone:8554/cam), advertised with VIDEO_STREAM_INFORMATION; empty = none",
                CHT_FIELD(videoUri)),
            rows::counterRow<Settings>(
                "bound-port", "Bound port",
                "The UDP port listened on while running; 0 = not running",
                [](const char *n, const char *k, const char *b, GParamFlags flags) {
                    return g_param_spec_uint(n, k, b, 0, 65535, 0, flags);
                },
                [](GObject *e, GValue *v) {
                    g_value_set_uint(v, GST_MAVLINK_CAMERA(e)->priv->boundPort.load());
                }),
            rows::uint64Counter<Settings>("packets-received", "Packets received",
                "Valid MAVLink packets received from others",
                counter([](Counters & c) -> auto & { return c.received; })),
            rows::uint64Counter<Settings>("packets-sent", "Packets sent", "MAVLink packets sent",
                counter([](Counters & c) -> auto & { return c.sent; })),
            rows::uint64Counter<Settings>("bad-packets", "Bad packets",
                "Packets ignored for a bad checksum, length or framing, or stray bytes",
                counter([](Counters & c) -> auto & { return c.bad; })),
            rows::uint64Counter<Settings>("foreign-packets", "Foreign packets",
                "Valid packets ignored: for another component, or of messages not used here",
                counter([](Counters & c) -> auto & { return c.foreign; })),
            rows::uint64Counter<Settings>("refused-packets", "Refused packets",
                "Packets refused by signing-key (unsigned, bad signature, replayed or stale "
                "timestamp), allowed-systems or allowed-address",
                counter([](Counters & c) -> auto & { return c.refused; })),
        },
        1);
    return table;
}

} // namespace

static GstMavlinkCameraPrivate *privOf(GObject *object)
{
    return GST_MAVLINK_CAMERA(object)->priv;
}

static void gst_mavlink_camera_class_init(GstMavlinkCameraClass *klass)
{
    GObjectClass *gobject_class = G_OBJECT_CLASS(klass);
    GstElementClass *element_class = GST_ELEMENT_CLASS(klass);
    GstBaseTransformClass *trans_class = GST_BASE_TRANSFORM_CLASS(klass);

    GST_DEBUG_CATEGORY_INIT(gst_mavlink_camera_debug, "mavlinkcamera", 0,
        "MAVLink camera component with visual tracking");

    gobject_class->finalize = gst_mavlink_camera_finalize;
    trans_class->start = GST_DEBUG_FUNCPTR(gst_mavlink_camera_start);
    trans_class->stop = GST_DEBUG_FUNCPTR(gst_mavlink_camera_stop);
    trans_class->set_caps = GST_DEBUG_FUNCPTR(gst_mavlink_camera_set_caps);
    trans_class->transform_ip = GST_DEBUG_FUNCPTR(gst_mavlink_camera_transform_ip);
    trans_class->sink_event = GST_DEBUG_FUNCPTR(gst_mavlink_camera_sink_event);
    element_class->change_state = GST_DEBUG_FUNCPTR(gst_mavlink_camera_change_state);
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

    chtgst::installProperties<propertyTable, privOf>(gobject_class,
        static_cast<GParamFlags>(
            G_PARAM_READWRITE | G_PARAM_STATIC_STRINGS | GST_PARAM_MUTABLE_READY));

    gst_type_mark_as_plugin_api(
        gst_mavlink_camera_transport_get_type(), static_cast<GstPluginAPIFlags>(0));
}
