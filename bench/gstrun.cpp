// SPDX-License-Identifier: LGPL-2.1-or-later
// chtbench's GStreamer side: decode paths into memory, and tracker elements timed by pad probes.
#include "gstrun.h"

#include <gst/app/gstappsink.h>
#include <gst/app/gstappsrc.h>
#include <gst/video/video.h>

#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <sstream>

namespace chtbench
{

namespace
{

using Clock = std::chrono::steady_clock;
constexpr int kFps = 30; // OTB, UAV123 and VOT sequences are 25-30 fps

std::string takeError(GstMessage *msg)
{
    GError *err = nullptr;
    gchar *dbg = nullptr;
    gst_message_parse_error(msg, &err, &dbg);
    std::string s = std::string(GST_OBJECT_NAME(GST_MESSAGE_SRC(msg))) + ": "
        + (err ? err->message : "error") + (dbg ? std::string(" (") + dbg + ")" : "");
    if (err)
        g_error_free(err);
    g_free(dbg);
    gst_message_unref(msg);
    return s;
}

// The first ERROR on the bus, if any; other messages are dropped.
std::optional<std::string> busError(GstBus *bus, GstClockTime wait)
{
    GstMessage *msg = gst_bus_timed_pop_filtered(bus, wait, GST_MESSAGE_ERROR);
    if (!msg)
        return std::nullopt;
    return takeError(msg);
}

// Waits for EOS; false with `error` on an ERROR or when `seconds` pass.
bool waitEos(GstBus *bus, double seconds, std::string *error)
{
    GstMessage *msg
        = gst_bus_timed_pop_filtered(bus, static_cast<GstClockTime>(seconds * GST_SECOND),
            static_cast<GstMessageType>(GST_MESSAGE_EOS | GST_MESSAGE_ERROR));
    if (!msg) {
        *error = "no end of stream within " + std::to_string(static_cast<int>(seconds)) + " s";
        return false;
    }
    if (GST_MESSAGE_TYPE(msg) == GST_MESSAGE_ERROR) {
        *error = takeError(msg);
        return false;
    }
    gst_message_unref(msg);
    return true;
}

GstBuffer *bufferOf(const std::vector<std::uint8_t> &bytes, std::size_t n)
{
    GstBuffer *b = gst_buffer_new_memdup(bytes.data(), bytes.size());
    GST_BUFFER_PTS(b) = gst_util_uint64_scale(n, GST_SECOND, kFps);
    GST_BUFFER_DURATION(b) = gst_util_uint64_scale(1, GST_SECOND, kFps);
    return b;
}

// Pulls every sample from `sink` into `out` (deep copies, so that no decoder pool is held).
bool pullAll(GstAppSink *sink, GstBus *bus, std::size_t expected, Frames *out, std::string *error)
{
    for (;;) {
        GstSample *sample = gst_app_sink_try_pull_sample(sink, 60 * GST_SECOND);
        if (!sample) {
            if (auto e = busError(bus, 0)) {
                *error = *e;
                return false;
            }
            if (gst_app_sink_is_eos(sink))
                break;
            *error = "decoder produced no frame within 60 s";
            return false;
        }
        if (!out->caps) {
            out->caps = gst_caps_copy(gst_sample_get_caps(sample));
            GstVideoInfo info;
            if (gst_video_info_from_caps(&info, out->caps)) {
                out->width = GST_VIDEO_INFO_WIDTH(&info);
                out->height = GST_VIDEO_INFO_HEIGHT(&info);
                out->format = gst_video_format_to_string(GST_VIDEO_INFO_FORMAT(&info));
            }
        }
        out->buffers.push_back(gst_buffer_copy_deep(gst_sample_get_buffer(sample)));
        gst_sample_unref(sample);
        if (expected > 0 && out->buffers.size() >= expected)
            break;
    }
    return true;
}

} // namespace

bool gstSetup(int *argc, char ***argv, const std::string &pluginDir, const std::string &registry,
    const std::vector<std::string> &needed, std::string *error)
{
    if (!pluginDir.empty()) {
        const char *old = std::getenv("GST_PLUGIN_PATH_1_0");
        const std::string path = pluginDir + (old && *old ? std::string(":") + old : "");
        setenv("GST_PLUGIN_PATH_1_0", path.c_str(), 1);
    }
    if (!registry.empty() && !std::getenv("GST_REGISTRY_1_0"))
        setenv("GST_REGISTRY_1_0", registry.c_str(), 1);
    GError *err = nullptr;
    if (!gst_init_check(argc, argv, &err)) {
        *error = std::string("gst_init: ") + (err ? err->message : "failed");
        if (err)
            g_error_free(err);
        return false;
    }
    std::string missing;
    for (const auto &name : needed) {
        GstElementFactory *f = gst_element_factory_find(name.c_str());
        if (!f)
            missing += (missing.empty() ? "" : ", ") + name;
        else
            gst_object_unref(f);
    }
    if (!missing.empty()) {
        *error = "GStreamer elements not found: " + missing
            + " (scripts/install-deps.sh installs them; the plugin path was " + pluginDir + ")";
        return false;
    }
    return true;
}

Frames &Frames::operator=(Frames &&o) noexcept
{
    if (this != &o) {
        clear();
        caps = o.caps;
        o.caps = nullptr;
        buffers = std::move(o.buffers);
        o.buffers.clear();
        format = o.format;
        width = o.width;
        height = o.height;
        decodeSeconds = o.decodeSeconds;
    }
    return *this;
}

void Frames::clear()
{
    for (GstBuffer *b : buffers)
        gst_buffer_unref(b);
    buffers.clear();
    if (caps)
        gst_caps_unref(caps);
    caps = nullptr;
}

bool isGstPath(const std::string &path)
{
    return path == "rgb" || path == "i420" || path == "nv12" || path == "h264";
}

int h264Kbps(int width, int height)
{
    const double kbps = 2000.0 * width * height / (1280.0 * 720.0);
    return std::max(100, static_cast<int>(kbps + 0.5));
}

std::string decodeDescription(const std::string &path, const EncodedSequence &seq)
{
    const std::string dec = seq.mime == "image/png" ? "pngdec" : "jpegdec";
    std::ostringstream s;
    s << "appsrc name=src ! " << dec << " ! videoconvert";
    if (path == "rgb" || path == "i420" || path == "nv12") {
        std::string f = path == "rgb" ? "RGB" : path == "i420" ? "I420" : "NV12";
        s << " ! video/x-raw,format=" << f;
    } else if (path == "h264") {
        // x264 needs even sizes: an odd last column or row is cropped before the encoder and
        // put back (black) after the decoder, so that boxes keep their coordinates.
        const int cw = seq.width % 2, ch = seq.height % 2;
        if (cw || ch)
            s << " ! videocrop right=" << cw << " bottom=" << ch << " ! videoconvert";
        s << " ! video/x-raw,format=I420 ! x264enc bitrate=" << h264Kbps(seq.width, seq.height)
          << " tune=zerolatency speed-preset=veryfast threads=1 ! h264parse ! avdec_h264 ! "
             "videoconvert";
        if (cw || ch)
            s << " ! videobox right=-" << cw << " bottom=-" << ch << " ! videoconvert";
        s << " ! video/x-raw,format=RGB";
    }
    s << " ! appsink name=sink sync=false";
    return s.str();
}

namespace
{

// A decode pipeline from its description, or nullptr with the reason in *error.
GstElement *launchDecoder(const std::string &description, std::string *error)
{
    GError *err = nullptr;
    GstElement *pipe = gst_parse_launch(description.c_str(), &err);
    if (pipe && !err)
        return pipe;
    *error = std::string("decode pipeline: ") + (err ? err->message : "cannot build");
    if (err)
        g_error_free(err);
    if (pipe)
        gst_object_unref(pipe);
    return nullptr;
}

} // namespace

std::optional<Frames> decode(
    const EncodedSequence &seq, const std::string &path, std::size_t first, std::string *error)
{
    if (!isGstPath(path)) {
        *error = "unknown GStreamer path \"" + path + "\"";
        return std::nullopt;
    }
    const auto t0 = Clock::now();
    GstElement *pipe = launchDecoder(decodeDescription(path, seq), error);
    if (!pipe)
        return std::nullopt;
    GstElement *src = gst_bin_get_by_name(GST_BIN(pipe), "src");
    GstElement *sink = gst_bin_get_by_name(GST_BIN(pipe), "sink");
    GstCaps *caps
        = gst_caps_new_simple(seq.mime.c_str(), "framerate", GST_TYPE_FRACTION, kFps, 1, nullptr);
    g_object_set(src, "caps", caps, "format", GST_FORMAT_TIME, nullptr);
    gst_caps_unref(caps);
    GstBus *bus = gst_element_get_bus(pipe);
    Frames out;
    bool ok = gst_element_set_state(pipe, GST_STATE_PLAYING) != GST_STATE_CHANGE_FAILURE;
    if (!ok)
        *error = busError(bus, 0).value_or("decode pipeline does not start");
    std::size_t pushed = 0;
    for (std::size_t n = first; ok && n < seq.images.size(); ++n, ++pushed)
        ok = gst_app_src_push_buffer(GST_APP_SRC(src), bufferOf(seq.images[n], n - first))
            == GST_FLOW_OK;
    if (ok) {
        gst_app_src_end_of_stream(GST_APP_SRC(src));
        ok = pullAll(GST_APP_SINK(sink), bus, 0, &out, error);
    } else if (error->empty()) {
        *error = busError(bus, GST_SECOND).value_or("appsrc refused a frame");
    }
    if (ok && out.buffers.size() != pushed) {
        *error = "decoder gave " + std::to_string(out.buffers.size()) + " frames for "
            + std::to_string(pushed) + " images";
        ok = false;
    }
    gst_element_set_state(pipe, GST_STATE_NULL);
    gst_object_unref(bus);
    gst_object_unref(src);
    gst_object_unref(sink);
    gst_object_unref(pipe);
    if (!ok)
        return std::nullopt;
    out.decodeSeconds = std::chrono::duration<double>(Clock::now() - t0).count();
    return out;
}

std::optional<Frames> decodeFile(const std::string &file, int maxFrames, std::string *error)
{
    gchar *uriSafe = g_strescape(file.c_str(), nullptr);
    const std::string desc = std::string("filesrc location=\"") + uriSafe
        + "\" ! decodebin ! videoconvert ! video/x-raw,format=RGB ! appsink name=sink sync=false";
    g_free(uriSafe);
    GstElement *pipe = launchDecoder(desc, error);
    if (!pipe)
        return std::nullopt;
    GstElement *sink = gst_bin_get_by_name(GST_BIN(pipe), "sink");
    GstBus *bus = gst_element_get_bus(pipe);
    Frames out;
    bool ok = gst_element_set_state(pipe, GST_STATE_PLAYING) != GST_STATE_CHANGE_FAILURE;
    if (!ok)
        *error = busError(bus, GST_SECOND).value_or(file + ": cannot start decoding");
    else
        ok = pullAll(GST_APP_SINK(sink), bus, static_cast<std::size_t>(maxFrames), &out, error);
    if (ok && out.buffers.empty()) {
        *error = file + ": no frames";
        ok = false;
    }
    gst_element_set_state(pipe, GST_STATE_NULL);
    gst_object_unref(bus);
    gst_object_unref(sink);
    gst_object_unref(pipe);
    if (!ok)
        return std::nullopt;
    // Timestamps from 0 at the benchmark's rate, as for the other sources.
    for (std::size_t n = 0; n < out.buffers.size(); ++n) {
        GST_BUFFER_PTS(out.buffers[n]) = gst_util_uint64_scale(n, GST_SECOND, kFps);
        GST_BUFFER_DURATION(out.buffers[n]) = gst_util_uint64_scale(1, GST_SECOND, kFps);
    }
    return out;
}

Frames fromRgb(const std::vector<std::vector<std::uint8_t>> &rgb, int width, int height)
{
    Frames out;
    GstVideoInfo info;
    gst_video_info_set_format(
        &info, GST_VIDEO_FORMAT_RGB, static_cast<guint>(width), static_cast<guint>(height));
    GST_VIDEO_INFO_FPS_N(&info) = kFps;
    GST_VIDEO_INFO_FPS_D(&info) = 1;
    out.caps = gst_video_info_to_caps(&info);
    out.width = width;
    out.height = height;
    out.format = "RGB";
    const int stride = GST_VIDEO_INFO_PLANE_STRIDE(&info, 0);
    for (std::size_t n = 0; n < rgb.size(); ++n) {
        GstBuffer *b = gst_buffer_new_allocate(nullptr, GST_VIDEO_INFO_SIZE(&info), nullptr);
        GstMapInfo map;
        gst_buffer_map(b, &map, GST_MAP_WRITE);
        for (int y = 0; y < height; ++y)
            std::memcpy(map.data + static_cast<std::size_t>(y) * stride,
                rgb[n].data() + static_cast<std::size_t>(y) * width * 3,
                static_cast<std::size_t>(width) * 3);
        gst_buffer_unmap(b, &map);
        GST_BUFFER_PTS(b) = gst_util_uint64_scale(n, GST_SECOND, kFps);
        GST_BUFFER_DURATION(b) = gst_util_uint64_scale(1, GST_SECOND, kFps);
        out.buffers.push_back(b);
    }
    return out;
}

bool parseProps(const std::string &text, std::vector<std::pair<std::string, std::string>> *out,
    std::string *error)
{
    std::istringstream in(text);
    std::string word;
    while (in >> word) {
        const auto eq = word.find('=');
        if (eq == std::string::npos || eq == 0) {
            *error = "\"" + word + "\" is not name=value";
            return false;
        }
        out->emplace_back(word.substr(0, eq), word.substr(eq + 1));
    }
    return true;
}

namespace
{

struct ProbeState {
    std::mutex lock;
    std::condition_variable done;
    Clock::time_point in;
    std::size_t outCount = 0;
    ElementRun *run = nullptr;
};

GstPadProbeReturn sinkProbe(GstPad *, GstPadProbeInfo *, gpointer data)
{
    auto *st = static_cast<ProbeState *>(data);
    st->in = Clock::now(); // same streaming thread as the src probe: no lock needed for `in`
    return GST_PAD_PROBE_OK;
}

GstPadProbeReturn srcProbe(GstPad *, GstPadProbeInfo *info, gpointer data)
{
    const auto now = Clock::now();
    auto *st = static_cast<ProbeState *>(data);
    GstBuffer *buf = GST_PAD_PROBE_INFO_BUFFER(info);
    RectF box{0, 0, 0, 0, false};
    double confidence = -1;
    int count = 0;
    gpointer state = nullptr;
    std::vector<TaggedBox> all;
    while (GstMeta *m = gst_buffer_iterate_meta_filtered(
               buf, &state, GST_VIDEO_REGION_OF_INTEREST_META_API_TYPE)) {
        auto *roi = reinterpret_cast<GstVideoRegionOfInterestMeta *>(m);
        const RectF b{double(roi->x), double(roi->y), double(roi->w), double(roi->h),
            roi->w > 0 && roi->h > 0};
        TaggedBox t{0, b};
        if (const GstStructure *p
            = gst_video_region_of_interest_meta_get_param(roi, "colorhisttrack")) {
            gst_structure_get_uint(p, "id", &t.id);
            gst_structure_get_double(p, "confidence", &t.confidence);
        }
        if (count++ == 0) {
            box = b;
            confidence = t.confidence;
        }
        all.push_back(t);
    }
    {
        std::lock_guard<std::mutex> g(st->lock);
        st->run->all.push_back(std::move(all));
        st->run->ms.push_back(std::chrono::duration<double, std::milli>(now - st->in).count());
        st->run->boxes.push_back(box);
        st->run->confidences.push_back(confidence);
        st->run->boxesPerFrameMax = std::max(st->run->boxesPerFrameMax, count);
        ++st->outCount;
    }
    st->done.notify_all();
    return GST_PAD_PROBE_OK;
}

bool setProp(GstElement *el, const std::string &name, const std::string &value, std::string *error)
{
    GParamSpec *pspec = g_object_class_find_property(G_OBJECT_GET_CLASS(el), name.c_str());
    if (!pspec) {
        *error = std::string(GST_ELEMENT_NAME(el)) + " has no property \"" + name + "\"";
        return false;
    }
    GValue v = G_VALUE_INIT;
    g_value_init(&v, pspec->value_type);
    if (!gst_value_deserialize_with_pspec(&v, value.c_str(), pspec)) {
        g_value_unset(&v);
        *error = "\"" + value + "\" is not a valid value of " + GST_ELEMENT_NAME(el) + "'s " + name;
        return false;
    }
    g_object_set_property(G_OBJECT(el), name.c_str(), &v);
    g_value_unset(&v);
    return true;
}

} // namespace

std::optional<ElementRun> runElement(
    const Frames &frames, const ElementSpec &spec, double timeoutSeconds, std::string *error)
{
    if (!frames.caps || frames.buffers.empty()) {
        *error = "no frames";
        return std::nullopt;
    }
    GstElement *pipe = gst_pipeline_new("chtbench");
    GstElement *src = gst_element_factory_make("appsrc", "src");
    GstElement *tracker = gst_element_factory_make(spec.factory.c_str(), "tracker");
    GstElement *sink = gst_element_factory_make("fakesink", "sink");
    if (!tracker) {
        *error = "no element " + spec.factory;
        gst_object_unref(pipe);
        return std::nullopt;
    }
    for (const auto &[k, v] : spec.props)
        if (!setProp(tracker, k, v, error)) {
            gst_object_unref(tracker);
            gst_object_unref(pipe);
            return std::nullopt;
        }
    g_object_set(src, "caps", frames.caps, "format", GST_FORMAT_TIME, nullptr);
    g_object_set(sink, "sync", FALSE, "async", FALSE, nullptr);
    gst_bin_add_many(GST_BIN(pipe), src, tracker, sink, nullptr);
    // cvtracker (GstOpencvVideoFilter) wraps the buffer in a cv::Mat without its row stride, so
    // RGB rows padded to 4 bytes (width * 3 not a multiple of 4) reach OpenCV skewed. Such
    // frames get black columns on the right up to a width that needs no padding: coordinates
    // stay, the tracker sees the picture.
    const int padColumns = spec.needsRgb ? (4 - frames.width % 4) % 4 : 0;
    auto rgbFilter = [&]() {
        GstElement *filter = gst_element_factory_make("capsfilter", nullptr);
        GstCaps *rgb = gst_caps_from_string("video/x-raw,format=RGB");
        g_object_set(filter, "caps", rgb, nullptr);
        gst_caps_unref(rgb);
        gst_bin_add(GST_BIN(pipe), filter);
        return filter;
    };
    std::vector<GstElement *> chain = {src};
    if (spec.needsRgb && frames.format != "RGB") {
        GstElement *conv = gst_element_factory_make("videoconvert", nullptr);
        gst_bin_add(GST_BIN(pipe), conv);
        chain.push_back(conv);
        chain.push_back(rgbFilter());
    }
    if (padColumns > 0) {
        GstElement *box = gst_element_factory_make("videobox", nullptr);
        g_object_set(box, "right", -padColumns, nullptr); // default fill: black
        gst_bin_add(GST_BIN(pipe), box);
        chain.push_back(box);
        chain.push_back(rgbFilter()); // padding in RGB, no other conversion
    }
    chain.push_back(tracker);
    chain.push_back(sink);
    bool linked = true;
    for (std::size_t i = 0; linked && i + 1 < chain.size(); ++i)
        linked = gst_element_link(chain[i], chain[i + 1]);

    if (!linked) {
        *error = "cannot link " + spec.factory + " after " + frames.format + " frames";
        gst_object_unref(pipe);
        return std::nullopt;
    }
    ElementRun run;
    ProbeState st;
    st.run = &run;
    GstPad *sinkPad = gst_element_get_static_pad(tracker, "sink");
    GstPad *srcPad = gst_element_get_static_pad(tracker, "src");
    gst_pad_add_probe(sinkPad, GST_PAD_PROBE_TYPE_BUFFER, sinkProbe, &st, nullptr);
    gst_pad_add_probe(srcPad, GST_PAD_PROBE_TYPE_BUFFER, srcProbe, &st, nullptr);
    gst_object_unref(sinkPad);
    gst_object_unref(srcPad);

    GstBus *bus = gst_element_get_bus(pipe);
    const auto deadline
        = Clock::now() + std::chrono::milliseconds(static_cast<long>(timeoutSeconds * 1000));
    bool ok = gst_element_set_state(pipe, GST_STATE_PLAYING) != GST_STATE_CHANGE_FAILURE;
    if (!ok)
        *error = busError(bus, GST_SECOND).value_or(spec.factory + " does not start");
    // One buffer at a time: the next is pushed when the element has let the previous one out,
    // so that copying frames never competes with the element for the cores.
    for (std::size_t n = 0; ok && n < frames.buffers.size(); ++n) {
        if (spec.beforeFrame)
            spec.beforeFrame(tracker, n);
        GstBuffer *b = gst_buffer_copy_deep(frames.buffers[n]);
        if (gst_app_src_push_buffer(GST_APP_SRC(src), b) != GST_FLOW_OK) {
            *error = "appsrc refused a frame";
            ok = false;
            break;
        }
        for (;;) {
            {
                std::unique_lock<std::mutex> g(st.lock);
                if (st.done.wait_for(
                        g, std::chrono::milliseconds(50), [&] { return st.outCount > n; }))
                    break;
            }
            if (auto e = busError(bus, 0)) {
                *error = *e;
                ok = false;
                break;
            }
            if (Clock::now() > deadline) {
                *error = spec.factory + ": frame " + std::to_string(n) + " did not come out within "
                    + std::to_string(static_cast<int>(timeoutSeconds)) + " s of the run";
                ok = false;
                break;
            }
        }
        // Drop the element's per-frame bus messages as they come, keep errors.
        if (ok)
            if (auto e = busError(bus, 0)) {
                *error = *e;
                ok = false;
            }
    }
    if (ok) {
        gst_app_src_end_of_stream(GST_APP_SRC(src));
        const double left = std::chrono::duration<double>(deadline - Clock::now()).count();
        ok = waitEos(bus, std::max(1.0, left), error);
    }
    gst_element_set_state(pipe, GST_STATE_NULL);
    gst_object_unref(bus);
    gst_object_unref(pipe);
    if (!ok)
        return std::nullopt;
    return run;
}

} // namespace chtbench
