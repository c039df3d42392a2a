// SPDX-License-Identifier: LGPL-2.1-or-later
// The chtmetapublish element: writes each frame's tracked targets as one JSON object per line
// (JSON Lines) to a file, stdout or a UDP socket, as DL Streamer's gvametapublish does.

/**
 * SECTION:element-chtmetapublish
 * @title: chtmetapublish
 *
 * Passes buffers through untouched and publishes, for every frame, one JSON object on one
 * line: the frame's number, PTS, running time and stream time (nanoseconds, `null` when
 * unknown), the frame size, and its targets with id, label, box in pixels and normalised to
 * 0..1 of the frame, confidence, state (`tracking` or `lost`), when the target was first seen
 * and the id of the ROI meta it tags. The targets come from #GstChtTrackMeta when the buffer
 * has any (`"source": "track"`); otherwise from #GstVideoRegionOfInterestMeta (`"source":
 * "roi"`: the label is the ROI type, confidence is read from a `colorhisttrack` parameter
 * when present, else `null`, and the state is `null` unless colorhisttrack set it). The
 * format is described by the JSON Schema `docs/metadata-schema.json`.
 *
 * `format=gva` writes DL Streamer's gvametaconvert/gvametapublish layout instead, so that its
 * consumers read ours unchanged (`docs/metadata-schema-gva.json`): `resolution` {width, height},
 * `source` (the `source` property, else the media URI upstream answers), `timestamp` (stream
 * time, ns) and `objects`, each with x, y, w, h in pixels, `region_id`, `id` (the track id),
 * `roi_type` and `detection` {bounding_box {x_min, x_max, y_min, y_max} normalised to 0..1,
 * confidence, label}. Only tracked targets are objects; a frame without any has no `objects`.
 *
 * `method` chooses where the lines go: `stdout` (the default), `file` (`location`, truncated
 * on start) or `udp` (one datagram per frame to `host`:`port`; a datagram the network cannot
 * take now is dropped and counted in `frames-dropped`). A file or stdout that cannot be
 * written is an error; a missing location, an unknown host, an unset port, a `location` that
 * is a FIFO with no reader (start the reader first) and a closed standard output fail the
 * start, which never waits. A reader of a FIFO or pipe that leaves while playing is an error
 * (EPIPE), never a SIGPIPE that kills the process.
 *
 * ## Example launch line
 * |[
 * gst-launch-1.0 videotestsrc pattern=ball num-buffers=30 ! video/x-raw,width=320,height=240 !
 * colorhisttrack roi="150,110,30,30" ! chtmetapublish method=file location=targets.jsonl !
 * fakesink
 * ]|
 *
 * Since: 0.1
 */

#include "gstchtmetapublish.h"

#include <gio/gio.h>
#include <gst/video/gstvideometa.h>
#include <gst/video/video.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <fcntl.h>
#include <mutex>
#include <pthread.h>
#include <string>
#include <type_traits>
#include <unistd.h>

#include "chtenumtype.h"
#include "chtjson.h"
#include "chtproperty.h"
#include "chtroiwalk.h"
#include "chtstate.h"
#include "gstchttrackmeta.h"

GST_DEBUG_CATEGORY_STATIC(gst_cht_meta_publish_debug);
#define GST_CAT_DEFAULT gst_cht_meta_publish_debug

namespace
{

constexpr GstChtMetaPublishMethod kDefaultMethod = GST_CHT_META_PUBLISH_METHOD_STDOUT;
constexpr const char *kDefaultHost = "127.0.0.1";
constexpr gint kDefaultPort = 0; // not set: method=udp refuses to start without one

constexpr GstChtMetaPublishFormat kDefaultFormat = GST_CHT_META_PUBLISH_FORMAT_COLORHISTTRACK;

struct Settings {
    GstChtMetaPublishMethod method = kDefaultMethod;
    std::string location;
    std::string host = kDefaultHost;
    gint port = kDefaultPort;
    GstChtMetaPublishFormat format = kDefaultFormat;
    std::string source; // format=gva's "source"; empty: the URI upstream answers
};

/**
 * GstChtMetaPublish:method:
 *
 * Where the JSON lines go: `file` (location), `stdout` or `udp` (host, port). Since: 0.1
 */
/**
 * GstChtMetaPublish:location:
 *
 * The file of method=file, truncated on start. Since: 0.1
 */
/**
 * GstChtMetaPublish:host:
 *
 * The receiver of method=udp: an address or a host name. Since: 0.1
 */
/**
 * GstChtMetaPublish:port:
 *
 * The UDP port of method=udp, 1..65535; 0 is not set and fails the start. Since: 0.1
 */
/**
 * GstChtMetaPublish:format:
 *
 * The layout of each line: `colorhisttrack` (docs/metadata-schema.json) or `gva`, DL
 * Streamer's gvametaconvert/gvametapublish JSON (docs/metadata-schema-gva.json). Since: 0.1
 */
/**
 * GstChtMetaPublish:source:
 *
 * The `source` field of format=gva; empty: the URI upstream answers to a URI query. Since: 0.1
 */
// The open output. Touched by start/stop and the streaming thread only, never at once.
struct State {
    GstChtMetaPublishMethod method = kDefaultMethod;
    FILE *file = nullptr; // owned when method == file
    GSocket *socket = nullptr;
    GSocketAddress *address = nullptr;
    std::string where; // for messages: the file name or host:port
    bool sendFailing = false;
    guint64 frame = 0;
    gint width = 0, height = 0;
    GstChtMetaPublishFormat format = kDefaultFormat;
    std::string source; // format=gva: the property, else upstream's URI once known
    bool sourceKnown = false; // source set, or upstream asked once
};

} // namespace

struct GstChtMetaPublishPrivate {
    chtgst::Mutex settingsMutex; // never held while posting
    Settings settings CHT_GUARDED_BY(settingsMutex);
    State state;
    std::atomic<guint64> published{0};
    std::atomic<guint64> dropped{0};
};

struct _GstChtMetaPublish {
    GstBaseTransform parent;
    GstChtMetaPublishPrivate *priv;
};

G_DEFINE_TYPE(GstChtMetaPublish, gst_cht_meta_publish, GST_TYPE_BASE_TRANSFORM)
GST_ELEMENT_REGISTER_DEFINE(
    chtmetapublish, "chtmetapublish", GST_RANK_NONE, GST_TYPE_CHT_META_PUBLISH)

CHT_DEFINE_ENUM_TYPE(gst_cht_meta_publish_method_get_type, "GstChtMetaPublishMethod",
    {GST_CHT_META_PUBLISH_METHOD_FILE, "Write to the file named by location", "file"},
    {GST_CHT_META_PUBLISH_METHOD_STDOUT, "Write to standard output", "stdout"},
    {GST_CHT_META_PUBLISH_METHOD_UDP, "Send one UDP datagram per frame to host:port", "udp"})

CHT_DEFINE_ENUM_TYPE(gst_cht_meta_publish_format_get_type, "GstChtMetaPublishFormat",
    {GST_CHT_META_PUBLISH_FORMAT_COLORHISTTRACK,
        "frame, times, size and targets with state (docs/metadata-schema.json)", "colorhisttrack"},
    {GST_CHT_META_PUBLISH_FORMAT_GVA,
        "DL Streamer gvametapublish: resolution, timestamp, source, objects with detection "
        "(docs/metadata-schema-gva.json)",
        "gva"})

namespace
{

// A string of the line; NULL is null, invalid UTF-8 is made valid first.
void appendString(std::string &out, const char *s)
{
    if (!s) {
        out += "null";
        return;
    }
    gchar *valid = g_utf8_make_valid(s, -1);
    chtjson::appendString(out, valid);
    g_free(valid);
}

void appendTime(std::string &out, GstClockTime t)
{
    out += GST_CLOCK_TIME_IS_VALID(t) ? std::to_string(t) : "null";
}

void appendDouble(std::string &out, double v)
{
    chtjson::appendNumber(out, v, chtjson::Digits::Fixed6);
}

struct Target {
    guint id = 0;
    const char *label = nullptr;
    gint x = 0, y = 0, width = 0, height = 0;
    double confidence = NAN;
    const char *state = nullptr;
    GstClockTime firstSeen = GST_CLOCK_TIME_NONE;
    gint roiId = -1;
};

Target targetOf(const GstChtTrackMeta *m)
{
    Target t;
    t.id = m->id;
    t.label = gst_cht_track_meta_get_label(m);
    t.x = m->x;
    t.y = m->y;
    t.width = m->width;
    t.height = m->height;
    t.confidence = m->confidence;
    t.state = chtgst::trackStateName(m->state);
    t.firstSeen = m->first_seen;
    t.roiId = m->roi_id;
    return t;
}

void appendTarget(std::string &out, const Target &t, gint frameW, gint frameH)
{
    out += "{\"id\":" + std::to_string(t.id) + ",\"label\":";
    appendString(out, t.label);
    out += ",\"box\":{\"x\":" + std::to_string(t.x) + ",\"y\":" + std::to_string(t.y)
        + ",\"width\":" + std::to_string(t.width) + ",\"height\":" + std::to_string(t.height)
        + "},\"box_normalized\":{\"x\":";
    const double w = frameW > 0 ? frameW : NAN, h = frameH > 0 ? frameH : NAN;
    appendDouble(out, t.x / w);
    out += ",\"y\":";
    appendDouble(out, t.y / h);
    out += ",\"width\":";
    appendDouble(out, t.width / w);
    out += ",\"height\":";
    appendDouble(out, t.height / h);
    out += "},\"confidence\":";
    appendDouble(out, t.confidence);
    out += ",\"state\":";
    appendString(out, t.state);
    out += ",\"first_seen\":";
    appendTime(out, t.firstSeen);
    out += ",\"roi_id\":";
    out += t.roiId >= 0 ? std::to_string(t.roiId) : "null";
    out += '}';
}

// The frame's JSON line (with its newline): track meta when present, else ROI meta.
std::string frameLine(GstBaseTransform *trans, GstBuffer *buf, const State &st)
{
    const GstClockTime pts = GST_BUFFER_PTS(buf);
    GstClockTime running = GST_CLOCK_TIME_NONE, stream = GST_CLOCK_TIME_NONE;
    if (GST_CLOCK_TIME_IS_VALID(pts) && trans->segment.format == GST_FORMAT_TIME) {
        running = gst_segment_to_running_time(&trans->segment, GST_FORMAT_TIME, pts);
        stream = gst_segment_to_stream_time(&trans->segment, GST_FORMAT_TIME, pts);
    }
    std::string targets;
    const char *source = "none";
    gpointer iter = nullptr;
    while (GstChtTrackMeta *m = gst_buffer_iterate_cht_track_meta(buf, &iter)) {
        const Target t = targetOf(m);
        if (!targets.empty())
            targets += ',';
        appendTarget(targets, t, st.width, st.height);
        source = "track";
    }
    if (targets.empty()) {
        iter = nullptr;
        GstMeta *meta;
        while ((meta = gst_buffer_iterate_meta_filtered(
                    buf, &iter, GST_VIDEO_REGION_OF_INTEREST_META_API_TYPE))) {
            auto *roi = reinterpret_cast<GstVideoRegionOfInterestMeta *>(meta);
            Target t;
            t.id = roi->id >= 0 ? static_cast<guint>(roi->id) : 0;
            t.label = roi->roi_type ? g_quark_to_string(roi->roi_type) : nullptr;
            t.x = static_cast<gint>(roi->x);
            t.y = static_cast<gint>(roi->y);
            t.width = static_cast<gint>(roi->w);
            t.height = static_cast<gint>(roi->h);
            // colorhisttrack puts only tracked targets in ROI meta, with its confidence.
            if (const GstStructure *p
                = gst_video_region_of_interest_meta_get_param(roi, chtgst::kRoiParamName)) {
                gst_structure_get_double(p, "confidence", &t.confidence);
                t.state = chtgst::trackStateName(GST_CHT_TRACK_STATE_TRACKING);
            }
            t.roiId = roi->id;
            if (!targets.empty())
                targets += ',';
            appendTarget(targets, t, st.width, st.height);
            source = "roi";
        }
    }
    std::string line = "{\"frame\":" + std::to_string(st.frame) + ",\"pts\":";
    appendTime(line, pts);
    line += ",\"running_time\":";
    appendTime(line, running);
    line += ",\"stream_time\":";
    appendTime(line, stream);
    line += ",\"width\":" + std::to_string(st.width) + ",\"height\":" + std::to_string(st.height)
        + ",\"source\":\"" + source + "\",\"targets\":[" + targets + "]}\n";
    return line;
}

// One object of format=gva, as gvametaconvert writes a ROI: the box in pixels, region_id (the
// ROI meta's id), id (the track id, left out when 0 as gvametaconvert does), roi_type and the
// detection with its box in corners normalised to the frame, confidence and label.
void appendGvaObject(std::string &out, const Target &t, gint regionId, gint frameW, gint frameH)
{
    out += "{\"x\":" + std::to_string(t.x) + ",\"y\":" + std::to_string(t.y)
        + ",\"w\":" + std::to_string(t.width) + ",\"h\":" + std::to_string(t.height)
        + ",\"region_id\":" + std::to_string(regionId);
    if (t.id != 0)
        out += ",\"id\":" + std::to_string(t.id);
    if (t.label) {
        out += ",\"roi_type\":";
        appendString(out, t.label);
    }
    const double w = frameW > 0 ? frameW : NAN, h = frameH > 0 ? frameH : NAN;
    out += ",\"detection\":{\"bounding_box\":{\"x_min\":";
    appendDouble(out, t.x / w);
    out += ",\"x_max\":";
    appendDouble(out, (t.x + t.width) / w);
    out += ",\"y_min\":";
    appendDouble(out, t.y / h);
    out += ",\"y_max\":";
    appendDouble(out, (t.y + t.height) / h);
    out += '}';
    if (std::isfinite(t.confidence)) {
        out += ",\"confidence\":";
        appendDouble(out, t.confidence);
    }
    if (t.label) {
        out += ",\"label\":";
        appendString(out, t.label);
    }
    out += "}}";
}

// The frame's line in format=gva: gvametaconvert's frame (resolution, source, timestamp = stream
// time in ns, objects), written for every frame as with its add-empty-results=true; a frame
// without targets has no "objects", as there. Only tracked targets are objects: a lost one has
// no box to show (nor a ROI meta). Tracking meta first, else ROI meta, as in the default layout.
std::string gvaFrameLine(GstBaseTransform *trans, GstBuffer *buf, const State &st)
{
    const GstClockTime pts = GST_BUFFER_PTS(buf);
    GstClockTime stream = GST_CLOCK_TIME_NONE;
    if (GST_CLOCK_TIME_IS_VALID(pts) && trans->segment.format == GST_FORMAT_TIME)
        stream = gst_segment_to_stream_time(&trans->segment, GST_FORMAT_TIME, pts);
    std::string objects;
    bool fromTrack = false;
    gpointer iter = nullptr;
    while (GstChtTrackMeta *m = gst_buffer_iterate_cht_track_meta(buf, &iter)) {
        fromTrack = true;
        if (m->state != GST_CHT_TRACK_STATE_TRACKING)
            continue;
        const Target t = targetOf(m);
        if (!objects.empty())
            objects += ',';
        appendGvaObject(
            objects, t, m->roi_id >= 0 ? m->roi_id : static_cast<gint>(m->id), st.width, st.height);
    }
    iter = nullptr;
    GstMeta *meta;
    while (!fromTrack
        && (meta = gst_buffer_iterate_meta_filtered(
                buf, &iter, GST_VIDEO_REGION_OF_INTEREST_META_API_TYPE))) {
        auto *roi = reinterpret_cast<GstVideoRegionOfInterestMeta *>(meta);
        Target t;
        t.label = roi->roi_type ? g_quark_to_string(roi->roi_type) : nullptr;
        t.x = static_cast<gint>(roi->x);
        t.y = static_cast<gint>(roi->y);
        t.width = static_cast<gint>(roi->w);
        t.height = static_cast<gint>(roi->h);
        // The track id where gvametaconvert reads it (object_id), confidence from ours or a
        // detector's parameters.
        gint objectId = 0;
        if (const GstStructure *o = gst_video_region_of_interest_meta_get_param(roi, "object_id"))
            if (gst_structure_get_int(o, "id", &objectId) && objectId > 0)
                t.id = static_cast<guint>(objectId);
        const GstStructure *ours
            = gst_video_region_of_interest_meta_get_param(roi, chtgst::kRoiParamName);
        const GstStructure *det = gst_video_region_of_interest_meta_get_param(roi, "detection");
        if (!(ours && gst_structure_get_double(ours, "confidence", &t.confidence)) && det)
            gst_structure_get_double(det, "confidence", &t.confidence);
        if (!objects.empty())
            objects += ',';
        appendGvaObject(objects, t, roi->id, st.width, st.height);
    }
    std::string line = "{\"resolution\":{\"width\":" + std::to_string(st.width)
        + ",\"height\":" + std::to_string(st.height) + '}';
    if (!st.source.empty()) {
        line += ",\"source\":";
        appendString(line, st.source.c_str());
    }
    if (GST_CLOCK_TIME_IS_VALID(stream))
        line += ",\"timestamp\":" + std::to_string(stream);
    if (!objects.empty())
        line += ",\"objects\":[" + objects + ']';
    line += "}\n";
    return line;
}

// Opens (creates, truncates) `path` for writing without ever blocking in open(): a FIFO with no
// reader fails at once with ENXIO instead of waiting for one (fopen would wait forever, and so
// would the application's set_state). Writes then block as on any file. Returns nullptr with
// errno set and `call` naming the call that failed.
FILE *openForWriting(const std::string &path, const char **call)
{
    *call = "open()";
    const int fd
        = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_NONBLOCK | O_CLOEXEC, 0666);
    if (fd < 0)
        return nullptr;
    const int flags = fcntl(fd, F_GETFL);
    FILE *file = nullptr;
    if (flags < 0 || fcntl(fd, F_SETFL, flags & ~O_NONBLOCK) < 0)
        *call = "fcntl()";
    else if (!(file = fdopen(fd, "w")))
        *call = "fdopen()";
    if (!file) {
        const int err = errno;
        ::close(fd);
        errno = err;
    }
    return file;
}

// Writes and flushes `line` without SIGPIPE: when a FIFO's or a pipe's reader has left, the
// signal would kill the whole process; it is blocked in this thread for the call and a pending
// one is consumed, so the caller sees EPIPE and posts an error instead. False with errno set.
bool writeLine(FILE *file, const std::string &line)
{
    sigset_t pipe, old;
    sigemptyset(&pipe);
    sigaddset(&pipe, SIGPIPE);
    pthread_sigmask(SIG_BLOCK, &pipe, &old);
    const bool ok = fwrite(line.data(), 1, line.size(), file) == line.size() && fflush(file) == 0;
    const int err = errno;
    if (!ok && err == EPIPE) {
        const timespec zero{0, 0};
        sigtimedwait(&pipe, nullptr, &zero);
    }
    pthread_sigmask(SIG_SETMASK, &old, nullptr);
    errno = err;
    return ok;
}

void closeOutput(State &st)
{
    if (st.file && st.method == GST_CHT_META_PUBLISH_METHOD_FILE)
        fclose(st.file);
    st.file = nullptr;
    g_clear_object(&st.socket);
    g_clear_object(&st.address);
}

} // namespace

static gboolean gst_cht_meta_publish_start(GstBaseTransform *trans)
{
    auto *self = GST_CHT_META_PUBLISH(trans);
    Settings s;
    {
        chtgst::MutexLocker lock(self->priv->settingsMutex);
        s = self->priv->settings;
    }
    State &st = self->priv->state;
    closeOutput(st);
    st = State{};
    st.method = s.method;
    st.format = s.format;
    st.source = s.source;
    st.sourceKnown = !s.source.empty();
    self->priv->published = 0;
    self->priv->dropped = 0;
    const char *call = nullptr;
    switch (s.method) {
    case GST_CHT_META_PUBLISH_METHOD_FILE:
        if (s.location.empty()) {
            GST_ELEMENT_ERROR(self, RESOURCE, NOT_FOUND, ("No file name set."),
                ("method=file needs the location property"));
            return FALSE;
        }
        st.file = openForWriting(s.location, &call);
        if (!st.file) {
            const int err = errno;
            if (err == ENXIO)
                GST_ELEMENT_ERROR(self, RESOURCE, OPEN_WRITE,
                    ("Could not open file \"%s\" for writing: it is a FIFO with no reader.",
                        s.location.c_str()),
                    ("%s: %s (start the reader first)", call, g_strerror(err)));
            else
                GST_ELEMENT_ERROR(self, RESOURCE, OPEN_WRITE,
                    ("Could not open file \"%s\" for writing.", s.location.c_str()),
                    ("%s: %s", call, g_strerror(err)));
            return FALSE;
        }
        st.where = s.location;
        break;
    case GST_CHT_META_PUBLISH_METHOD_STDOUT: {
        // A closed fd 1 is refused now: the next descriptor the process opens gets number 1,
        // and the lines would go into it (a socket, a pipe of someone else's) without an error.
        const int flags = fcntl(STDOUT_FILENO, F_GETFL);
        if (flags < 0 || (flags & O_ACCMODE) == O_RDONLY) {
            const int err = flags < 0 ? errno : EBADF;
            GST_ELEMENT_ERROR(self, RESOURCE, OPEN_WRITE,
                ("Could not write to standard output: file descriptor 1 is %s.",
                    flags < 0 ? "closed" : "open for reading only"),
                ("fcntl(1, F_GETFL): %s; use method=file or method=udp", g_strerror(err)));
            return FALSE;
        }
        st.file = stdout;
        st.where = "stdout";
        break;
    }
    case GST_CHT_META_PUBLISH_METHOD_UDP: {
        if (s.port <= 0) {
            GST_ELEMENT_ERROR(self, RESOURCE, SETTINGS, ("No UDP port set."),
                ("method=udp needs the port property, 1..65535"));
            return FALSE;
        }
        GError *error = nullptr;
        GInetAddress *addr = g_inet_address_new_from_string(s.host.c_str());
        if (!addr) {
            GResolver *resolver = g_resolver_get_default();
            GList *found = g_resolver_lookup_by_name(resolver, s.host.c_str(), nullptr, &error);
            g_object_unref(resolver);
            if (!found) {
                GST_ELEMENT_ERROR(self, RESOURCE, NOT_FOUND,
                    ("Could not resolve host \"%s\".", s.host.c_str()),
                    ("g_resolver_lookup_by_name(): %s", error ? error->message : "no address"));
                g_clear_error(&error);
                return FALSE;
            }
            addr = G_INET_ADDRESS(g_object_ref(found->data));
            g_resolver_free_addresses(found);
        }
        st.address = g_inet_socket_address_new(addr, static_cast<guint16>(s.port));
        st.socket = g_socket_new(
            g_inet_address_get_family(addr), G_SOCKET_TYPE_DATAGRAM, G_SOCKET_PROTOCOL_UDP, &error);
        g_object_unref(addr);
        if (!st.socket) {
            GST_ELEMENT_ERROR(self, RESOURCE, OPEN_WRITE, ("Could not open a UDP socket."),
                ("g_socket_new(): %s", error->message));
            g_clear_error(&error);
            closeOutput(st);
            return FALSE;
        }
        // A full send buffer drops the frame's line instead of stalling the video.
        g_socket_set_blocking(st.socket, FALSE);
        st.where = s.host + ":" + std::to_string(s.port);
        break;
    }
    }
    GST_INFO_OBJECT(self, "publishing to %s", st.where.c_str());
    return TRUE;
}

static gboolean gst_cht_meta_publish_stop(GstBaseTransform *trans)
{
    auto *self = GST_CHT_META_PUBLISH(trans);
    closeOutput(self->priv->state);
    return TRUE;
}

static gboolean gst_cht_meta_publish_set_caps(GstBaseTransform *trans, GstCaps *incaps, GstCaps *)
{
    auto *self = GST_CHT_META_PUBLISH(trans);
    GstVideoInfo info;
    if (!gst_video_info_from_caps(&info, incaps)) {
        GST_ERROR_OBJECT(self, "caps without a frame size: %" GST_PTR_FORMAT, incaps);
        return FALSE;
    }
    self->priv->state.width = GST_VIDEO_INFO_WIDTH(&info);
    self->priv->state.height = GST_VIDEO_INFO_HEIGHT(&info);
    GST_INFO_OBJECT(self, "frames of %dx%d", self->priv->state.width, self->priv->state.height);
    State &st = self->priv->state;
    if (st.format == GST_CHT_META_PUBLISH_FORMAT_GVA && !st.sourceKnown) {
        // The media's URI, as gvametapublish users set it by hand: filesrc, souphttpsrc,
        // rtspsrc... answer the URI query; a source that does not leaves "source" out.
        st.sourceKnown = true;
        GstQuery *query = gst_query_new_uri();
        gchar *uri = nullptr;
        if (gst_pad_peer_query(GST_BASE_TRANSFORM_SINK_PAD(trans), query))
            gst_query_parse_uri(query, &uri);
        gst_query_unref(query);
        if (uri)
            st.source = uri;
        GST_INFO_OBJECT(self, "format=gva source: %s", uri ? uri : "(none: left out)");
        g_free(uri);
    }
    return TRUE;
}

static GstFlowReturn gst_cht_meta_publish_transform_ip(GstBaseTransform *trans, GstBuffer *buf)
{
    auto *self = GST_CHT_META_PUBLISH(trans);
    GstChtMetaPublishPrivate *priv = self->priv;
    State &st = priv->state;
    const std::string line = st.format == GST_CHT_META_PUBLISH_FORMAT_GVA
        ? gvaFrameLine(trans, buf, st)
        : frameLine(trans, buf, st);
    ++st.frame;
    if (st.socket) {
        GError *error = nullptr;
        const gssize n
            = g_socket_send_to(st.socket, st.address, line.data(), line.size(), nullptr, &error);
        if (n < 0) {
            ++priv->dropped;
            // One warning per run of failures, not one per frame.
            if (!st.sendFailing)
                GST_ELEMENT_WARNING(self, RESOURCE, WRITE,
                    ("Could not send metadata to %s; dropping frames until it works.",
                        st.where.c_str()),
                    ("g_socket_send_to(): %s", error->message));
            st.sendFailing = true;
            g_clear_error(&error);
        } else {
            st.sendFailing = false;
            ++priv->published;
        }
        return GST_FLOW_OK;
    }
    if (!writeLine(st.file, line)) {
        const int err = errno;
        GST_ELEMENT_ERROR(self, RESOURCE, WRITE,
            ("Could not write metadata to %s.", st.where.c_str()),
            ("fwrite(): %s", g_strerror(err)));
        return GST_FLOW_ERROR;
    }
    ++priv->published;
    return GST_FLOW_OK;
}

namespace
{

using chtgst::PropertyTable;
namespace rows = chtgst::rows;

// A counter of the element's, for a read-only row.
template <typename F> auto counter(F field)
{
    return [field](GObject *e) -> guint64 { return field(GST_CHT_META_PUBLISH(e)->priv)->load(); };
}

const PropertyTable<Settings> &propertyTable()
{
    static const PropertyTable<Settings> table(
        {
            rows::enumRow<Settings>("method", "Method",
                "Where the JSON lines go: a file (location), stdout, or UDP datagrams (host, port)",
                CHT_FIELD(method), gst_cht_meta_publish_method_get_type),
            rows::stringRow<Settings>("location", "Location",
                "File to write with method=file (truncated on start); required for it",
                CHT_FIELD(location)),
            rows::stringRow<Settings>("host", "Host",
                "Receiver of method=udp: an IPv4/IPv6 address or a host name", CHT_FIELD(host)),
            rows::intRow<Settings>("port", "Port",
                "UDP port of method=udp, 1..65535; 0 (default) = not set, method=udp then fails to "
                "start",
                CHT_FIELD(port), 0, 65535),
            rows::enumRow<Settings>("format", "Format",
                "Layout of each line: colorhisttrack (default; docs/metadata-schema.json) or gva "
                "(DL Streamer gvametapublish's objects/detection layout; "
                "docs/metadata-schema-gva.json)",
                CHT_FIELD(format), gst_cht_meta_publish_format_get_type),
            rows::stringRow<Settings>("source", "Source",
                "The \"source\" of each line in format=gva (gvametaconvert's source, e.g. the "
                "media URI); empty (default) = the URI that upstream answers (filesrc: "
                "file:///...), left out when there is none",
                CHT_FIELD(source)),
            /**
             * GstChtMetaPublish:frames-published:
             *
             * Lines written or datagrams sent since the start. Since: 0.1
             */
            rows::uint64Counter<Settings>("frames-published", "Frames published",
                "Lines written or datagrams sent since the start",
                counter([](GstChtMetaPublishPrivate *p) { return &p->published; })),
            /**
             * GstChtMetaPublish:frames-dropped:
             *
             * Datagrams that could not be sent (method=udp) since the start. Since: 0.1
             */
            rows::uint64Counter<Settings>("frames-dropped", "Frames dropped",
                "Datagrams not sent because the socket refused them (method=udp)",
                counter([](GstChtMetaPublishPrivate *p) { return &p->dropped; })),
        },
        1);
    return table;
}

} // namespace

static GstChtMetaPublishPrivate *privOf(GObject *object)
{
    return GST_CHT_META_PUBLISH(object)->priv;
}

static void gst_cht_meta_publish_init(GstChtMetaPublish *self)
{
    self->priv = new GstChtMetaPublishPrivate();
    // Reads metadata only: the buffers go on untouched and never need to be writable.
    gst_base_transform_set_passthrough(GST_BASE_TRANSFORM(self), TRUE);
    gst_base_transform_set_in_place(GST_BASE_TRANSFORM(self), TRUE);
}

static void gst_cht_meta_publish_finalize(GObject *object)
{
    auto *self = GST_CHT_META_PUBLISH(object);
    closeOutput(self->priv->state);
    delete self->priv;
    self->priv = nullptr;
    G_OBJECT_CLASS(gst_cht_meta_publish_parent_class)->finalize(object);
}

static void gst_cht_meta_publish_class_init(GstChtMetaPublishClass *klass)
{
    GObjectClass *gobject_class = G_OBJECT_CLASS(klass);
    GstElementClass *element_class = GST_ELEMENT_CLASS(klass);
    GstBaseTransformClass *trans_class = GST_BASE_TRANSFORM_CLASS(klass);

    GST_DEBUG_CATEGORY_INIT(
        gst_cht_meta_publish_debug, "chtmetapublish", 0, "tracking metadata as JSON Lines");
    gobject_class->finalize = gst_cht_meta_publish_finalize;

    chtgst::installProperties<propertyTable, privOf>(gobject_class,
        static_cast<GParamFlags>(
            G_PARAM_READWRITE | G_PARAM_STATIC_STRINGS | GST_PARAM_MUTABLE_READY));

    gst_element_class_set_static_metadata(element_class, "Tracking metadata publisher",
        "Filter/Metadata",
        "Writes each frame's tracked targets as one JSON line to a file, stdout or UDP",
        "colorhisttrack developers");
    GstCaps *caps = gst_caps_from_string("video/x-raw; video/x-raw(ANY)");
    gst_element_class_add_pad_template(
        element_class, gst_pad_template_new("sink", GST_PAD_SINK, GST_PAD_ALWAYS, caps));
    gst_element_class_add_pad_template(
        element_class, gst_pad_template_new("src", GST_PAD_SRC, GST_PAD_ALWAYS, caps));
    gst_caps_unref(caps);

    trans_class->start = GST_DEBUG_FUNCPTR(gst_cht_meta_publish_start);
    trans_class->stop = GST_DEBUG_FUNCPTR(gst_cht_meta_publish_stop);
    trans_class->set_caps = GST_DEBUG_FUNCPTR(gst_cht_meta_publish_set_caps);
    trans_class->transform_ip = GST_DEBUG_FUNCPTR(gst_cht_meta_publish_transform_ip);
    trans_class->transform_ip_on_passthrough = TRUE;

    gst_type_mark_as_plugin_api(
        gst_cht_meta_publish_method_get_type(), static_cast<GstPluginAPIFlags>(0));
    gst_type_mark_as_plugin_api(
        gst_cht_meta_publish_format_get_type(), static_cast<GstPluginAPIFlags>(0));
}
