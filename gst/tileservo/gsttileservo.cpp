// SPDX-License-Identifier: LGPL-2.1-or-later
// The tileservo sink: the tracked target's tile as one byte per frame on a serial line
// (paper section 8.2, Fig. 7).

/**
 * SECTION:element-tileservo
 * @title: tileservo
 *
 * For each buffer, takes the ROI meta of the chosen target (`target-id`, default the lowest
 * id present; `roi-type` filters), finds which of `tiles-x` x `tiles-y` tiles holds the box
 * centre, and writes one byte to `device`: the upper nibble is the vertical deviation from the
 * centre tile, the lower nibble the horizontal one, each encoded as `encoding` says. Without
 * a target it sends `lost-action`'s byte. The device is set to raw 8N1 at `baud-rate` when it
 * is a terminal; a pseudo-terminal, a FIFO or a plain file works too. Writes never block: a
 * byte the device cannot take now is dropped and counted. A device that vanishes while
 * playing gives a warning and is reopened when it returns; one that reopens but keeps failing
 * (`/dev/full`) warns once, then at most every 10 seconds with the number of failures since.
 *
 * ## Example launch line
 * |[
 * gst-launch-1.0 videotestsrc pattern=ball num-buffers=50 ! video/x-raw,width=360,height=288 !
 * colorhisttrack roi="165,129,30,30" ! tileservo device=/dev/null
 * ]|
 *
 * Since: 0.1
 */

#include "gsttileservo.h"

#include <gst/video/gstvideometa.h>
#include <gst/video/video.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <ctime>
#include <fcntl.h>
#include <mutex>
#include <pthread.h>
#include <string>
#include <sys/stat.h>
#include <unistd.h>

#include "chtenumtype.h"
#include "chtproperty.h"
#include "chtroiwalk.h"
#include "chtserial.h"
#include "chtserialproperty.h"
#include "chtwarnings.h"
#include "colorhisttrack/tiles.h"

GST_DEBUG_CATEGORY_STATIC(gst_tile_servo_debug);
#define GST_CAT_DEFAULT gst_tile_servo_debug

namespace
{

constexpr guint kDefaultBaudRate = 115200;
constexpr GstTileServoLostAction kDefaultLostAction = GST_TILE_SERVO_LOST_CENTRE;
constexpr guint kDefaultLostValue = 0;
constexpr gboolean kDefaultPostMessages = FALSE;
// How often a vanished device is looked for again.
constexpr GstClockTime kReopenInterval = 200 * GST_MSECOND;
// A device that reopens but keeps failing (/dev/full, a wedged adapter) warns once, then at
// most once per this interval, with the number of failures the warning stands for.
constexpr GstClockTime kVanishedWarningInterval = 10 * GST_SECOND;

struct Settings {
    std::string device;
    guint baudRate = kDefaultBaudRate;
    cht::ServoConfig servo;
    GstTileServoLostAction lostAction = kDefaultLostAction;
    guint lostValue = kDefaultLostValue;
    guint targetId = 0;
    std::string roiType;
    bool postMessages = kDefaultPostMessages;
};

// The open device and the counters. Guarded by stateMutex.
struct State {
    int fd = -1;
    bool vanished = false;
    bool reopened = false; // reopened after vanishing, and no write has worked since
    GstClockTime lastReopen = GST_CLOCK_TIME_NONE;
    GstClockTime lastVanishedWarning = GST_CLOCK_TIME_NONE; // none since the device last worked
    guint64 unwarnedVanishes = 0; // failures since the last warning
    std::string openedPath;
    guint64 written = 0;
    guint64 dropped = 0;
    gint lastByte = -1;
    gint lastTileX = -1;
    gint lastTileY = -1;
    GstVideoInfo info;
    bool hasInfo = false;
};

} // namespace

struct GstTileServoPrivate {
    // The two locks are never held together; no lock is held while posting.
    chtgst::Mutex settingsMutex;
    Settings settings CHT_GUARDED_BY(settingsMutex);
    chtgst::Mutex stateMutex;
    State state CHT_GUARDED_BY(stateMutex);
    chtgst::SettingWarnings warnings;
};

struct _GstTileServo {
    GstBaseSink parent;
    GstTileServoPrivate *priv;
};

G_DEFINE_TYPE(GstTileServo, gst_tile_servo, GST_TYPE_BASE_SINK)
GST_ELEMENT_REGISTER_DEFINE(tileservo, "tileservo", GST_RANK_NONE, GST_TYPE_TILE_SERVO)

CHT_DEFINE_ENUM_TYPE(gst_tile_servo_encoding_get_type, "GstTileServoEncoding",
    {GST_TILE_SERVO_ENCODING_TWOS_COMPLEMENT, "Two's complement, -8..7", "twos-complement"},
    {GST_TILE_SERVO_ENCODING_SIGN_MAGNITUDE, "Sign bit and magnitude, -7..7", "sign-magnitude"},
    {GST_TILE_SERVO_ENCODING_OFFSET, "Deviation + 7 (the tile index for 15 tiles), -7..8",
        "offset"})

CHT_DEFINE_ENUM_TYPE(gst_tile_servo_lost_action_get_type, "GstTileServoLostAction",
    {GST_TILE_SERVO_LOST_CENTRE, "Send the centre (neutral) byte", "centre"},
    {GST_TILE_SERVO_LOST_VALUE, "Send lost-value", "value"},
    {GST_TILE_SERVO_LOST_NOTHING, "Send nothing", "nothing"})

namespace
{

cht::NibbleEncoding toCore(GstTileServoEncoding e)
{
    switch (e) {
    case GST_TILE_SERVO_ENCODING_SIGN_MAGNITUDE:
        return cht::NibbleEncoding::SignMagnitude;
    case GST_TILE_SERVO_ENCODING_OFFSET:
        return cht::NibbleEncoding::Offset;
    default:
        return cht::NibbleEncoding::TwosComplement;
    }
}

GstTileServoEncoding fromCore(cht::NibbleEncoding e)
{
    switch (e) {
    case cht::NibbleEncoding::SignMagnitude:
        return GST_TILE_SERVO_ENCODING_SIGN_MAGNITUDE;
    case cht::NibbleEncoding::Offset:
        return GST_TILE_SERVO_ENCODING_OFFSET;
    default:
        return GST_TILE_SERVO_ENCODING_TWOS_COMPLEMENT;
    }
}

// Opens the device for non-blocking writes (raw 8N1 when it is a terminal).
int openDevice(const std::string &path, guint rate, const char **call)
{
    return chtserial::openSerial(path, O_WRONLY, rate, call);
}

// write() of one byte that cannot raise SIGPIPE (a FIFO whose reader left): the signal is
// blocked in this thread for the call and a pending one is consumed, so the process is never
// killed and the caller sees EPIPE.
ssize_t writeByte(int fd, std::uint8_t byte)
{
    sigset_t pipe, old;
    sigemptyset(&pipe);
    sigaddset(&pipe, SIGPIPE);
    pthread_sigmask(SIG_BLOCK, &pipe, &old);
    const ssize_t n = ::write(fd, &byte, 1);
    const int err = errno;
    if (n < 0 && err == EPIPE) {
        const timespec zero{0, 0};
        sigtimedwait(&pipe, nullptr, &zero);
    }
    pthread_sigmask(SIG_SETMASK, &old, nullptr);
    errno = err;
    return n;
}

} // namespace

static gboolean gst_tile_servo_start(GstBaseSink *sink)
{
    auto *self = GST_TILE_SERVO(sink);
    GstTileServoPrivate *priv = self->priv;
    std::string path;
    guint rate;
    {
        chtgst::MutexLocker lock(priv->settingsMutex);
        path = priv->settings.device;
        rate = priv->settings.baudRate;
    }
    priv->warnings.postPending(GST_ELEMENT(self));
    if (path.empty()) {
        GST_ELEMENT_ERROR(self, RESOURCE, NOT_FOUND, ("No serial device set."),
            ("set the device property to a tty, pty, FIFO or file path"));
        return FALSE;
    }
    const char *call = nullptr;
    const int fd = openDevice(path, rate, &call);
    if (fd < 0) {
        const int err = errno;
        GST_ELEMENT_ERROR(self, RESOURCE, OPEN_WRITE,
            ("Could not open serial device \"%s\".", path.c_str()),
            ("%s: %s", call, g_strerror(err)));
        return FALSE;
    }
    chtgst::MutexLocker lock(priv->stateMutex);
    priv->state = State{};
    gst_video_info_init(&priv->state.info);
    priv->state.fd = fd;
    priv->state.openedPath = path;
    GST_INFO_OBJECT(self, "opened %s at %u baud (%s)", path.c_str(), rate,
        isatty(fd) ? "terminal, raw 8N1" : "not a terminal");
    return TRUE;
}

static gboolean gst_tile_servo_stop(GstBaseSink *sink)
{
    auto *self = GST_TILE_SERVO(sink);
    chtgst::MutexLocker lock(self->priv->stateMutex);
    if (self->priv->state.fd >= 0)
        ::close(self->priv->state.fd);
    self->priv->state.fd = -1;
    return TRUE;
}

static gboolean gst_tile_servo_set_caps(GstBaseSink *sink, GstCaps *caps)
{
    auto *self = GST_TILE_SERVO(sink);
    GstVideoInfo info;
    if (!gst_video_info_from_caps(&info, caps)) {
        GST_ERROR_OBJECT(self, "caps without a frame size: %" GST_PTR_FORMAT, caps);
        return FALSE;
    }
    chtgst::MutexLocker lock(self->priv->stateMutex);
    self->priv->state.info = info;
    self->priv->state.hasInfo = true;
    return TRUE;
}

static GstFlowReturn gst_tile_servo_render(GstBaseSink *sink, GstBuffer *buf)
{
    auto *self = GST_TILE_SERVO(sink);
    GstTileServoPrivate *priv = self->priv;
    Settings s;
    {
        chtgst::MutexLocker lock(priv->settingsMutex);
        s = priv->settings;
    }
    std::string warning, info;
    GstMessage *message = nullptr;
    {
        chtgst::MutexLocker lock(priv->stateMutex);
        State &st = priv->state;
        if (!st.hasInfo)
            return GST_FLOW_NOT_NEGOTIATED;
        const int width = GST_VIDEO_INFO_WIDTH(&st.info), height = GST_VIDEO_INFO_HEIGHT(&st.info);

        // The chosen target: target-id if set, else the lowest id, among ROIs of roi-type.
        const GQuark type = s.roiType.empty() ? 0 : g_quark_from_string(s.roiType.c_str());
        const chtgst::RoiEntry *chosen = nullptr;
        const std::vector<chtgst::RoiEntry> rois = chtgst::roisOf(buf, type);
        for (const chtgst::RoiEntry &roi : rois) {
            if (s.targetId != 0) {
                if (roi.id == static_cast<gint>(s.targetId))
                    chosen = &roi;
            } else if (!chosen || roi.id < chosen->id) {
                chosen = &roi;
            }
        }

        int byte = -1;
        if (chosen) {
            const cht::Tile tile = cht::tileOf(
                chosen->box.centerX(), chosen->box.centerY(), width, height, s.servo.grid);
            byte = cht::tileByte(tile, s.servo);
            st.lastTileX = tile.column;
            st.lastTileY = tile.row;
        } else {
            st.lastTileX = st.lastTileY = -1;
            if (s.lostAction == GST_TILE_SERVO_LOST_CENTRE)
                byte = cht::centreByte(s.servo);
            else if (s.lostAction == GST_TILE_SERVO_LOST_VALUE)
                byte = static_cast<int>(s.lostValue);
        }
        if (byte < 0)
            return GST_FLOW_OK;

        // A vanished device is looked for again now and then, under the same path.
        const GstClockTime now = gst_util_get_timestamp();
        if (st.fd < 0 && st.vanished
            && (st.lastReopen == GST_CLOCK_TIME_NONE || now - st.lastReopen >= kReopenInterval)) {
            st.lastReopen = now;
            const char *call = nullptr;
            const int fd = openDevice(s.device, s.baudRate, &call);
            if (fd >= 0) {
                st.fd = fd;
                st.vanished = false;
                st.reopened = true; // "is back" once a write works
            }
        }
        if (st.fd < 0) {
            ++st.dropped;
        } else {
            const ssize_t n = writeByte(st.fd, static_cast<std::uint8_t>(byte));
            if (n == 1) {
                ++st.written;
                st.lastByte = byte;
                if (st.reopened) {
                    info = "serial device \"" + s.device + "\" is back";
                    st.reopened = false;
                    st.lastVanishedWarning = GST_CLOCK_TIME_NONE;
                    st.unwarnedVanishes = 0;
                }
            } else if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) {
                ++st.dropped; // the line is busy: drop, never queue without bound
            } else {
                const int err = errno;
                ++st.dropped;
                ::close(st.fd);
                st.fd = -1;
                st.vanished = true;
                st.lastReopen = now;
                ++st.unwarnedVanishes;
                if (st.lastVanishedWarning == GST_CLOCK_TIME_NONE
                    || now - st.lastVanishedWarning >= kVanishedWarningInterval) {
                    warning = "serial device \"" + s.device + "\" vanished (write(): "
                        + g_strerror(err) + "); reopening it when it returns";
                    if (st.lastVanishedWarning != GST_CLOCK_TIME_NONE)
                        warning += " (" + std::to_string(st.unwarnedVanishes)
                            + " failed writes after reopening since the last warning)";
                    st.lastVanishedWarning = now;
                    st.unwarnedVanishes = 0;
                }
            }
        }
        if (s.postMessages)
            message = gst_message_new_element(GST_OBJECT(self),
                gst_structure_new("tileservo", "byte", G_TYPE_INT, byte, "tile-x", G_TYPE_INT,
                    st.lastTileX, "tile-y", G_TYPE_INT, st.lastTileY, "timestamp", G_TYPE_UINT64,
                    GST_BUFFER_PTS(buf), "target-id", G_TYPE_INT, chosen ? chosen->id : -1,
                    nullptr));
    }
    if (!warning.empty()) {
        GST_WARNING_OBJECT(self, "%s", warning.c_str());
        GST_ELEMENT_WARNING(self, RESOURCE, WRITE, ("%s", warning.c_str()), (nullptr));
    }
    if (!info.empty()) {
        GST_INFO_OBJECT(self, "%s", info.c_str());
        GST_ELEMENT_INFO(self, RESOURCE, OPEN_WRITE, ("%s", info.c_str()), (nullptr));
    }
    if (message)
        gst_element_post_message(GST_ELEMENT(self), message);
    return GST_FLOW_OK;
}

namespace
{

using chtgst::PropertyRow;
using chtgst::PropertyTable;
namespace rows = chtgst::rows;

// A State field read under stateMutex, for a counter row.
template <typename F> auto stateRead(F field)
{
    return [field](GObject *e) {
        GstTileServoPrivate *priv = GST_TILE_SERVO(e)->priv;
        chtgst::MutexLocker lock(priv->stateMutex);
        return field(priv->state);
    };
}

PropertyRow<Settings> lastRow(
    const char *name, const char *nick, const char *blurb, gint max, gint (*field)(const State &))
{
    return rows::counterRow<Settings>(
        name, nick, blurb,
        [max](const char *n, const char *k, const char *b, GParamFlags flags) {
            return g_param_spec_int(n, k, b, -1, max, -1, flags);
        },
        [field](GObject *e, GValue *v) { g_value_set_int(v, stateRead(field)(e)); });
}

const PropertyTable<Settings> &propertyTable()
{
    const auto rwReady = static_cast<GParamFlags>(
        G_PARAM_READWRITE | G_PARAM_STATIC_STRINGS | GST_PARAM_MUTABLE_READY);
    static const PropertyTable<Settings> table(
        {
            rows::stringRow<Settings>("device", "Device",
                "Serial device to write to: a tty, a pseudo-terminal, a FIFO or a plain file",
                CHT_FIELD(device))
                .withFlags(rwReady),
            chtgst::baudRateRow<Settings>(
                "Line rate in bit/s, a standard rate from 1200 to 921600 (8N1, no flow control)",
                CHT_FIELD(baudRate))
                .withFlags(rwReady),
            rows::intRow<Settings>("tiles-x", "Tiles across",
                "Tile columns; odd counts have a centre tile (even: see docs)",
                CHT_FIELD(servo.grid.tilesX), 1, 255),
            rows::intRow<Settings>("tiles-y", "Tiles down",
                "Tile rows; odd counts have a centre tile (even: see docs)",
                CHT_FIELD(servo.grid.tilesY), 1, 255),
            {"encoding", "Nibble encoding",
                "How each deviation is packed into its 4 bits (saturating)",
                [](const char *n, const char *k, const char *b, GParamFlags flags) {
                    return g_param_spec_enum(n, k, b, gst_tile_servo_encoding_get_type(),
                        fromCore(rows::defaults<Settings>().servo.encoding), flags);
                },
                [](Settings &s, const GValue *v, chtgst::Refusal *) {
                    s.servo.encoding
                        = toCore(static_cast<GstTileServoEncoding>(g_value_get_enum(v)));
                    return true;
                },
                [](const Settings &s, GValue *v) {
                    g_value_set_enum(v, fromCore(s.servo.encoding));
                },
                {}},
            rows::boolRow<Settings>("invert-x", "Invert X", "Negate the horizontal deviation",
                CHT_FIELD(servo.invertX)),
            rows::boolRow<Settings>(
                "invert-y", "Invert Y", "Negate the vertical deviation", CHT_FIELD(servo.invertY)),
            rows::enumRow<Settings>("lost-action", "Lost action",
                "What to send when no target is present", CHT_FIELD(lostAction),
                gst_tile_servo_lost_action_get_type),
            rows::uintRow<Settings>("lost-value", "Lost value", "Byte sent with lost-action=value",
                CHT_FIELD(lostValue), 0, 255),
            rows::uintRow<Settings>("target-id", "Target id",
                "ROI id to follow; 0 = the lowest id present", CHT_FIELD(targetId), 0, G_MAXINT),
            rows::stringRow<Settings>("roi-type", "ROI type",
                "Only ROIs of this roi_type; empty = any", CHT_FIELD(roiType)),
            rows::boolRow<Settings>("post-messages", "Post messages",
                "Post a tileservo element message per byte", CHT_FIELD(postMessages)),
            rows::uint64Counter<Settings>("bytes-written", "Bytes written", "Bytes the device took",
                stateRead([](const State &st) { return st.written; })),
            rows::uint64Counter<Settings>("bytes-dropped", "Bytes dropped",
                "Bytes not written because the device was busy or gone",
                stateRead([](const State &st) { return st.dropped; })),
            lastRow("last-byte", "Last byte", "The last byte written; -1 = none yet", 255,
                [](const State &st) { return st.lastByte; }),
            lastRow("last-tile-x", "Last tile column",
                "Tile column of the last frame's target; -1 = no target", 255,
                [](const State &st) { return st.lastTileX; }),
            lastRow("last-tile-y", "Last tile row",
                "Tile row of the last frame's target; -1 = no target", 255,
                [](const State &st) { return st.lastTileY; }),
        },
        1);
    return table;
}

} // namespace

static GstTileServoPrivate *privOf(GObject *object)
{
    return GST_TILE_SERVO(object)->priv;
}

static void gst_tile_servo_init(GstTileServo *self)
{
    self->priv = new GstTileServoPrivate();
    {
        chtgst::MutexLocker lock(self->priv->stateMutex); // no other thread has it yet
        gst_video_info_init(&self->priv->state.info);
    }
    // The control loop wants the byte as soon as the frame is tracked, not at its PTS.
    gst_base_sink_set_sync(GST_BASE_SINK(self), FALSE);
}

static void gst_tile_servo_finalize(GObject *object)
{
    auto *self = GST_TILE_SERVO(object);
    {
        chtgst::MutexLocker lock(self->priv->stateMutex); // no other thread has it any more
        if (self->priv->state.fd >= 0)
            ::close(self->priv->state.fd);
    }
    delete self->priv;
    self->priv = nullptr;
    G_OBJECT_CLASS(gst_tile_servo_parent_class)->finalize(object);
}

static void gst_tile_servo_class_init(GstTileServoClass *klass)
{
    GObjectClass *gobject_class = G_OBJECT_CLASS(klass);
    GstElementClass *element_class = GST_ELEMENT_CLASS(klass);
    GstBaseSinkClass *sink_class = GST_BASE_SINK_CLASS(klass);

    GST_DEBUG_CATEGORY_INIT(gst_tile_servo_debug, "tileservo", 0, "servo tile byte sink");
    gobject_class->finalize = gst_tile_servo_finalize;

    chtgst::installProperties<propertyTable, privOf>(gobject_class,
        static_cast<GParamFlags>(
            G_PARAM_READWRITE | G_PARAM_STATIC_STRINGS | GST_PARAM_MUTABLE_PLAYING));

    gst_element_class_set_static_metadata(element_class, "Servo tile byte sink", "Sink/Device",
        "Writes the tracked target's image tile as one byte "
        "per frame to a serial line",
        "colorhisttrack developers");
    GstCaps *caps = gst_caps_from_string("video/x-raw; video/x-raw(ANY)");
    gst_element_class_add_pad_template(
        element_class, gst_pad_template_new("sink", GST_PAD_SINK, GST_PAD_ALWAYS, caps));
    gst_caps_unref(caps);

    sink_class->start = GST_DEBUG_FUNCPTR(gst_tile_servo_start);
    sink_class->stop = GST_DEBUG_FUNCPTR(gst_tile_servo_stop);
    sink_class->set_caps = GST_DEBUG_FUNCPTR(gst_tile_servo_set_caps);
    sink_class->render = GST_DEBUG_FUNCPTR(gst_tile_servo_render);

    gst_type_mark_as_plugin_api(
        gst_tile_servo_encoding_get_type(), static_cast<GstPluginAPIFlags>(0));
    gst_type_mark_as_plugin_api(
        gst_tile_servo_lost_action_get_type(), static_cast<GstPluginAPIFlags>(0));
}
