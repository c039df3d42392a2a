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

#include "chtroiwalk.h"
#include "chtserial.h"
#include "colorhisttrack/tiles.h"

GST_DEBUG_CATEGORY_STATIC(gst_tile_servo_debug);
#define GST_CAT_DEFAULT gst_tile_servo_debug

namespace
{

constexpr guint kDefaultBaudRate = 115200;
constexpr int kDefaultTiles = cht::kPaperTiles;
constexpr GstTileServoLostAction kDefaultLostAction = GST_TILE_SERVO_LOST_CENTRE;
constexpr guint kDefaultLostValue = 0;
constexpr gboolean kDefaultPostMessages = FALSE;
// How often a vanished device is looked for again.
constexpr GstClockTime kReopenInterval = 200 * GST_MSECOND;
// A device that reopens but keeps failing (/dev/full, a wedged adapter) warns once, then at
// most once per this interval, with the number of failures the warning stands for.
constexpr GstClockTime kVanishedWarningInterval = 10 * GST_SECOND;

enum {
    PROP_0,
    PROP_DEVICE,
    PROP_BAUD_RATE,
    PROP_TILES_X,
    PROP_TILES_Y,
    PROP_ENCODING,
    PROP_INVERT_X,
    PROP_INVERT_Y,
    PROP_LOST_ACTION,
    PROP_LOST_VALUE,
    PROP_TARGET_ID,
    PROP_ROI_TYPE,
    PROP_POST_MESSAGES,
    PROP_BYTES_WRITTEN,
    PROP_BYTES_DROPPED,
    PROP_LAST_BYTE,
    PROP_LAST_TILE_X,
    PROP_LAST_TILE_Y,
};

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
    // Lock order: stateMutex before settingsMutex; no lock is held while posting.
    std::mutex settingsMutex;
    Settings settings;
    // A baud-rate refused while the element had no bus (gst-launch sets properties before it
    // adds the element to the pipeline), warned about at start; guarded by settingsMutex.
    guint refusedBaudRate = 0;
    std::mutex stateMutex;
    State state;
};

struct _GstTileServo {
    GstBaseSink parent;
    GstTileServoPrivate *priv;
};

G_DEFINE_TYPE(GstTileServo, gst_tile_servo, GST_TYPE_BASE_SINK)
GST_ELEMENT_REGISTER_DEFINE(tileservo, "tileservo", GST_RANK_NONE, GST_TYPE_TILE_SERVO)

GType gst_tile_servo_encoding_get_type(void)
{
    static GType type = 0;
    static const GEnumValue values[] = {
        {GST_TILE_SERVO_ENCODING_TWOS_COMPLEMENT, "Two's complement, -8..7", "twos-complement"},
        {GST_TILE_SERVO_ENCODING_SIGN_MAGNITUDE, "Sign bit and magnitude, -7..7", "sign-magnitude"},
        {GST_TILE_SERVO_ENCODING_OFFSET, "Deviation + 7 (the tile index for 15 tiles), -7..8",
            "offset"},
        {0, nullptr, nullptr}};
    if (g_once_init_enter(&type))
        g_once_init_leave(&type, g_enum_register_static("GstTileServoEncoding", values));
    return type;
}

GType gst_tile_servo_lost_action_get_type(void)
{
    static GType type = 0;
    static const GEnumValue values[]
        = {{GST_TILE_SERVO_LOST_CENTRE, "Send the centre (neutral) byte", "centre"},
            {GST_TILE_SERVO_LOST_VALUE, "Send lost-value", "value"},
            {GST_TILE_SERVO_LOST_NOTHING, "Send nothing", "nothing"}, {0, nullptr, nullptr}};
    if (g_once_init_enter(&type))
        g_once_init_leave(&type, g_enum_register_static("GstTileServoLostAction", values));
    return type;
}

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

static void gst_tile_servo_warn_baud_rate(GstTileServo *self, guint rate, guint kept)
{
    GST_ELEMENT_WARNING(self, RESOURCE, SETTINGS,
        ("Ignoring baud-rate %u: not a standard rate; keeping %u.", rate, kept),
        ("use %s", chtserial::standardRates()));
}

static gboolean gst_tile_servo_start(GstBaseSink *sink)
{
    auto *self = GST_TILE_SERVO(sink);
    GstTileServoPrivate *priv = self->priv;
    std::string path;
    guint rate;
    guint refused;
    {
        std::lock_guard<std::mutex> lock(priv->settingsMutex);
        path = priv->settings.device;
        rate = priv->settings.baudRate;
        refused = priv->refusedBaudRate;
        priv->refusedBaudRate = 0;
    }
    if (refused)
        gst_tile_servo_warn_baud_rate(self, refused, rate);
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
    std::lock_guard<std::mutex> lock(priv->stateMutex);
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
    std::lock_guard<std::mutex> lock(self->priv->stateMutex);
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
    std::lock_guard<std::mutex> lock(self->priv->stateMutex);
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
        std::lock_guard<std::mutex> lock(priv->settingsMutex);
        s = priv->settings;
    }
    std::string warning, info;
    GstMessage *message = nullptr;
    {
        std::lock_guard<std::mutex> lock(priv->stateMutex);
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

static void gst_tile_servo_set_property(
    GObject *object, guint prop_id, const GValue *value, GParamSpec *pspec)
{
    auto *self = GST_TILE_SERVO(object);
    if (prop_id == PROP_BAUD_RATE && !chtserial::isStandardRate(g_value_get_uint(value))) {
        // gst-launch prints g_warning; an application also gets the warning message on the
        // bus (at start when the element has no bus yet); the rate in force stays.
        g_warning("tileservo: baud-rate %u refused: not a standard rate (use %s)",
            g_value_get_uint(value), chtserial::standardRates());
        guint kept;
        {
            std::lock_guard<std::mutex> lock(self->priv->settingsMutex);
            kept = self->priv->settings.baudRate;
        }
        if (GstBus *bus = gst_element_get_bus(GST_ELEMENT(self))) {
            gst_object_unref(bus);
            gst_tile_servo_warn_baud_rate(self, g_value_get_uint(value), kept);
        } else {
            std::lock_guard<std::mutex> lock(self->priv->settingsMutex);
            self->priv->refusedBaudRate = g_value_get_uint(value);
        }
        return;
    }
    std::lock_guard<std::mutex> lock(self->priv->settingsMutex);
    Settings &s = self->priv->settings;
    switch (prop_id) {
    case PROP_DEVICE: {
        const char *d = g_value_get_string(value);
        s.device = d ? d : "";
        break;
    }
    case PROP_BAUD_RATE:
        s.baudRate = g_value_get_uint(value);
        break;
    case PROP_TILES_X:
        s.servo.grid.tilesX = g_value_get_int(value);
        break;
    case PROP_TILES_Y:
        s.servo.grid.tilesY = g_value_get_int(value);
        break;
    case PROP_ENCODING:
        s.servo.encoding = toCore(static_cast<GstTileServoEncoding>(g_value_get_enum(value)));
        break;
    case PROP_INVERT_X:
        s.servo.invertX = g_value_get_boolean(value);
        break;
    case PROP_INVERT_Y:
        s.servo.invertY = g_value_get_boolean(value);
        break;
    case PROP_LOST_ACTION:
        s.lostAction = static_cast<GstTileServoLostAction>(g_value_get_enum(value));
        break;
    case PROP_LOST_VALUE:
        s.lostValue = g_value_get_uint(value);
        break;
    case PROP_TARGET_ID:
        s.targetId = g_value_get_uint(value);
        break;
    case PROP_ROI_TYPE: {
        const char *t = g_value_get_string(value);
        s.roiType = t ? t : "";
        break;
    }
    case PROP_POST_MESSAGES:
        s.postMessages = g_value_get_boolean(value);
        break;
    default:
        G_OBJECT_WARN_INVALID_PROPERTY_ID(object, prop_id, pspec);
        break;
    }
}

static void gst_tile_servo_get_property(
    GObject *object, guint prop_id, GValue *value, GParamSpec *pspec)
{
    auto *self = GST_TILE_SERVO(object);
    GstTileServoPrivate *priv = self->priv;
    switch (prop_id) {
    case PROP_BYTES_WRITTEN: {
        std::lock_guard<std::mutex> lock(priv->stateMutex);
        g_value_set_uint64(value, priv->state.written);
        return;
    }
    case PROP_BYTES_DROPPED: {
        std::lock_guard<std::mutex> lock(priv->stateMutex);
        g_value_set_uint64(value, priv->state.dropped);
        return;
    }
    case PROP_LAST_BYTE: {
        std::lock_guard<std::mutex> lock(priv->stateMutex);
        g_value_set_int(value, priv->state.lastByte);
        return;
    }
    case PROP_LAST_TILE_X: {
        std::lock_guard<std::mutex> lock(priv->stateMutex);
        g_value_set_int(value, priv->state.lastTileX);
        return;
    }
    case PROP_LAST_TILE_Y: {
        std::lock_guard<std::mutex> lock(priv->stateMutex);
        g_value_set_int(value, priv->state.lastTileY);
        return;
    }
    default:
        break;
    }
    std::lock_guard<std::mutex> lock(priv->settingsMutex);
    const Settings &s = priv->settings;
    switch (prop_id) {
    case PROP_DEVICE:
        g_value_set_string(value, s.device.c_str());
        break;
    case PROP_BAUD_RATE:
        g_value_set_uint(value, s.baudRate);
        break;
    case PROP_TILES_X:
        g_value_set_int(value, s.servo.grid.tilesX);
        break;
    case PROP_TILES_Y:
        g_value_set_int(value, s.servo.grid.tilesY);
        break;
    case PROP_ENCODING:
        g_value_set_enum(value, fromCore(s.servo.encoding));
        break;
    case PROP_INVERT_X:
        g_value_set_boolean(value, s.servo.invertX);
        break;
    case PROP_INVERT_Y:
        g_value_set_boolean(value, s.servo.invertY);
        break;
    case PROP_LOST_ACTION:
        g_value_set_enum(value, s.lostAction);
        break;
    case PROP_LOST_VALUE:
        g_value_set_uint(value, s.lostValue);
        break;
    case PROP_TARGET_ID:
        g_value_set_uint(value, s.targetId);
        break;
    case PROP_ROI_TYPE:
        g_value_set_string(value, s.roiType.c_str());
        break;
    case PROP_POST_MESSAGES:
        g_value_set_boolean(value, s.postMessages);
        break;
    default:
        G_OBJECT_WARN_INVALID_PROPERTY_ID(object, prop_id, pspec);
        break;
    }
}

static void gst_tile_servo_init(GstTileServo *self)
{
    self->priv = new GstTileServoPrivate();
    gst_video_info_init(&self->priv->state.info);
    // The control loop wants the byte as soon as the frame is tracked, not at its PTS.
    gst_base_sink_set_sync(GST_BASE_SINK(self), FALSE);
}

static void gst_tile_servo_finalize(GObject *object)
{
    auto *self = GST_TILE_SERVO(object);
    if (self->priv->state.fd >= 0)
        ::close(self->priv->state.fd);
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
    gobject_class->set_property = gst_tile_servo_set_property;
    gobject_class->get_property = gst_tile_servo_get_property;
    gobject_class->finalize = gst_tile_servo_finalize;

    const auto rw = static_cast<GParamFlags>(
        G_PARAM_READWRITE | G_PARAM_STATIC_STRINGS | GST_PARAM_MUTABLE_PLAYING);
    const auto rwReady = static_cast<GParamFlags>(
        G_PARAM_READWRITE | G_PARAM_STATIC_STRINGS | GST_PARAM_MUTABLE_READY);
    const auto ro = static_cast<GParamFlags>(G_PARAM_READABLE | G_PARAM_STATIC_STRINGS);
    g_object_class_install_property(gobject_class, PROP_DEVICE,
        g_param_spec_string("device", "Device",
            "Serial device to write to: a tty, a pseudo-terminal, a FIFO or a "
            "plain file",
            "", rwReady));
    g_object_class_install_property(gobject_class, PROP_BAUD_RATE,
        g_param_spec_uint("baud-rate", "Baud rate",
            "Line rate in bit/s, a standard rate from 1200 to 921600 (8N1, no "
            "flow control)",
            1200, 921600, kDefaultBaudRate, rwReady));
    g_object_class_install_property(gobject_class, PROP_TILES_X,
        g_param_spec_int("tiles-x", "Tiles across",
            "Tile columns; odd counts have a centre tile (even: see docs)", 1, 255, kDefaultTiles,
            rw));
    g_object_class_install_property(gobject_class, PROP_TILES_Y,
        g_param_spec_int("tiles-y", "Tiles down",
            "Tile rows; odd counts have a centre tile (even: see docs)", 1, 255, kDefaultTiles,
            rw));
    g_object_class_install_property(gobject_class, PROP_ENCODING,
        g_param_spec_enum("encoding", "Nibble encoding",
            "How each deviation is packed into its 4 bits (saturating)",
            gst_tile_servo_encoding_get_type(), GST_TILE_SERVO_ENCODING_TWOS_COMPLEMENT, rw));
    g_object_class_install_property(gobject_class, PROP_INVERT_X,
        g_param_spec_boolean("invert-x", "Invert X", "Negate the horizontal deviation", FALSE, rw));
    g_object_class_install_property(gobject_class, PROP_INVERT_Y,
        g_param_spec_boolean("invert-y", "Invert Y", "Negate the vertical deviation", FALSE, rw));
    g_object_class_install_property(gobject_class, PROP_LOST_ACTION,
        g_param_spec_enum("lost-action", "Lost action", "What to send when no target is present",
            gst_tile_servo_lost_action_get_type(), kDefaultLostAction, rw));
    g_object_class_install_property(gobject_class, PROP_LOST_VALUE,
        g_param_spec_uint("lost-value", "Lost value", "Byte sent with lost-action=value", 0, 255,
            kDefaultLostValue, rw));
    g_object_class_install_property(gobject_class, PROP_TARGET_ID,
        g_param_spec_uint("target-id", "Target id", "ROI id to follow; 0 = the lowest id present",
            0, G_MAXINT, 0, rw));
    g_object_class_install_property(gobject_class, PROP_ROI_TYPE,
        g_param_spec_string(
            "roi-type", "ROI type", "Only ROIs of this roi_type; empty = any", "", rw));
    g_object_class_install_property(gobject_class, PROP_POST_MESSAGES,
        g_param_spec_boolean("post-messages", "Post messages",
            "Post a tileservo element message per byte", kDefaultPostMessages, rw));
    g_object_class_install_property(gobject_class, PROP_BYTES_WRITTEN,
        g_param_spec_uint64(
            "bytes-written", "Bytes written", "Bytes the device took", 0, G_MAXUINT64, 0, ro));
    g_object_class_install_property(gobject_class, PROP_BYTES_DROPPED,
        g_param_spec_uint64("bytes-dropped", "Bytes dropped",
            "Bytes not written because the device was busy or gone", 0, G_MAXUINT64, 0, ro));
    g_object_class_install_property(gobject_class, PROP_LAST_BYTE,
        g_param_spec_int(
            "last-byte", "Last byte", "The last byte written; -1 = none yet", -1, 255, -1, ro));
    g_object_class_install_property(gobject_class, PROP_LAST_TILE_X,
        g_param_spec_int("last-tile-x", "Last tile column",
            "Tile column of the last frame's target; -1 = no target", -1, 255, -1, ro));
    g_object_class_install_property(gobject_class, PROP_LAST_TILE_Y,
        g_param_spec_int("last-tile-y", "Last tile row",
            "Tile row of the last frame's target; -1 = no target", -1, 255, -1, ro));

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
