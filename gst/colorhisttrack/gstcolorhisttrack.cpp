// SPDX-License-Identifier: LGPL-2.1-or-later
// The colorhisttrack element: GObject glue around the parts (property table, command inbox,
// reporter, ROI walker) and the core's MultiTracker, which tracks many targets in place.

/**
 * SECTION:element-colorhisttrack
 * @title: colorhisttrack
 *
 * Tracks one or many objects by their colour fingerprint (Mueller & Mueller, Fraunhofer IOSB):
 * colour histograms of each target box and of the ring of background around it give every
 * colour a weight; the next frame is searched exhaustively (or with a particle filter) for the
 * window of highest weighted histogram intersection (method=auto switches to the particle
 * filter while a target moves slowly). The exhaustive search skips the blocks of displacements
 * whose bound cannot beat the best place found (branch and bound, exact: `search-prune=false`
 * evaluates every one and gives the same box; `search-block` sets the blocks' size). With
 * `template` (on) the colour merit of every displacement is fused with a correlation-filter
 * template of the target's layout, and `scale` (on) follows its size (docs/algorithm.md). The frame
 * passes unchanged; each tracked target gets a #GstVideoRegionOfInterestMeta, a tracking meta
 * (#GstChtTrackMeta) and a fingerprint meta for `weightoverlay`, and an element message named
 * `colorhisttrack` lists the targets of each frame.
 *
 * Targets start from the `roi` property, the `add-target` action signal, a mouse drag in the
 * video window (right-click on a box removes it), or ROI meta from upstream whose type is
 * `seed-roi-type` (a detector): such a detection that matches a tracked target (IoU at least
 * `match-iou`, one to one, best first) is tagged with the target's id, state and confidence
 * instead of the target getting a second ROI meta, and lends it its class label. At most
 * `max-targets` targets are tracked at once; what would start more is refused with a warning.
 *
 * With `tracker-width` / `tracker-height` the targets are tracked on a downscaled copy of each
 * frame (at least 32 pixels a side); every box going in or coming out stays in the video's
 * pixels. `roi` also takes boxes normalised to the frame, and messages carry each box
 * normalised too (`box-normalized`).
 *
 * A target that stays unlike its model is lost: it gets no ROI meta, its model is frozen,
 * a bounded coarse search looks for it, and `target-lost` / `target-reacquired` messages mark the
 * changes; it comes back under the same id, or is dropped after `max-lost-frames` with
 * `target-dropped` (docs/lifecycle.md). A target lost at the frame's edge, or whose box is held
 * at the edge until the speed it came with would have carried it out, has left the view and is
 * regained only at the edge (`border-exit`); of two targets whose boxes come to overlap by
 * `exclusion-iou` the less confident is lost until it is found apart. `target-lost` says why in
 * `reason`: `low-confidence`, `left-view` or `excluded`. A lost target is regained only within
 * reach of where it can be, never on a look-alike seen elsewhere while it was missing
 * (`motion-bound`).
 *
 * Live sources: when upstream answers the latency query as live, the element turns on
 * basetransform's QoS at the first buffer, so that frames the sink reports as too late are
 * dropped before they are tracked (a QoS message each); setting `qos` yourself always wins.
 * `time-budget` caps the milliseconds spent tracking per frame: the targets whose turn did not
 * come keep their box (`skipped` in the per-frame message, first in line next frame) and a
 * `colorhisttrack-budget` message, at most once a second, says how many (docs/drone.md).
 *
 * ## Example launch line
 * |[
 * gst-launch-1.0 videotestsrc pattern=ball num-buffers=60 !
 * video/x-raw,format=RGB,width=320,height=240 ! colorhisttrack roi="150,110,30,30" ! fakesink
 * ]|
 *
 * Since: 0.1
 */

#include "gstcolorhisttrack.h"

#include <gst/video/navigation.h>
#include <gst/video/video.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "chtcommand.h"
#include "chtdebug.h"
#include "chtinbox.h"
#include "chtlive.h"
#include "chtproperties.h"
#include "chtreporter.h"
#include "chtroiwalk.h"
#include "chtwarnings.h"
#include "colorhisttrack/boxlist.h"
#include "colorhisttrack/downscale.h"
#include "colorhisttrack/multitracker.h"
#include "videoview.h"

#define GST_CAT_DEFAULT cht_debug

using chtgst::BoxRequest;
using chtgst::Command;
using chtgst::Settings;

namespace
{

// `roi` and `target-count` are handled here; the table's rows follow them.
enum { PROP_0, PROP_ROI, PROP_TARGET_COUNT, PROP_QOS, PROP_FIRST_ROW };
static_assert(PROP_FIRST_ROW == chtgst::kFirstPropertyRow);

enum { SIGNAL_ADD_TARGET, SIGNAL_REMOVE_TARGET, SIGNAL_CLEAR_TARGETS, LAST_SIGNAL };

// Per-stream state, built on caps and dropped on stop. Touched only by the streaming thread
// (set_caps, transform_ip) and by start/stop while no buffer flows, so it needs no lock.
struct State {
    GstVideoInfo info;
    bool hasInfo = false;
    std::unique_ptr<cht::MultiTracker> tracker;
    cht::TrackerParams applied; // the settings in force, valid for the current format
    std::vector<std::string> problems; // the refused settings already warned about
    chtgst::Reporter reporter;
    // The processing resolution (tracker-width / tracker-height): the size the targets are
    // tracked at, their boxes in its pixels (0 before the first frame), and the downscaled
    // frame when it is smaller than the video.
    int trackWidth = 0, trackHeight = 0;
    cht::DownscaledImage scaled;
    bool videoResized = false; // set_caps saw a new size; the next frame rescales
    std::string sizeNote; // the last clamping of tracker-width / tracker-height warned about
    bool seedsCapped = false; // warned that max-targets stops upstream seeds (until below it)
    // Each target's class label, from the upstream detection that started or last matched it.
    std::map<std::uint32_t, std::string> labels;

    State() { gst_video_info_init(&info); }
};

} // namespace

struct GstColorHistTrackPrivate {
    // Lock order: settingsMutex, then the inbox's own. Neither is held while tracking, and no
    // lock is held while a message is posted (a bus handler may set properties or emit
    // signals).
    chtgst::Mutex settingsMutex;
    Settings settings CHT_GUARDED_BY(settingsMutex);
    std::string roi CHT_GUARDED_BY(settingsMutex); // the roi property's text
    // Refused settings (a malformed roi), kept while the element has no bus (gst-launch
    // sets properties before it adds the element to the pipeline).
    chtgst::SettingWarnings warnings;
    chtgst::CommandInbox inbox;
    chtgst::LiveGuard live; // QoS for live sources and the time budget's message
    State state; // streaming thread only
};

struct _GstColorHistTrack {
    GstBaseTransform parent;
    GstColorHistTrackPrivate *priv;
};

static guint signals[LAST_SIGNAL];

G_DEFINE_TYPE(GstColorHistTrack, gst_color_hist_track, GST_TYPE_BASE_TRANSFORM)
GST_ELEMENT_REGISTER_DEFINE(
    colorhisttrack, "colorhisttrack", GST_RANK_NONE, GST_TYPE_COLOR_HIST_TRACK)

namespace
{

void postWarning(GstColorHistTrack *self, const std::string &text)
{
    GST_WARNING_OBJECT(self, "%s", text.c_str());
    GST_ELEMENT_WARNING(self, RESOURCE, SETTINGS, ("%s", text.c_str()), (nullptr));
}

// `text` cut to its first `keep` characters plus how much was left out, for messages that echo
// what a client sent (a malformed roi of a million boxes is 8 MB).
std::string shortened(const std::string &text, std::size_t keep)
{
    if (text.size() <= keep + 32)
        return text;
    return text.substr(0, keep) + "... (" + std::to_string(text.size() - keep)
        + " more characters)";
}

// A new stream: ids from 1, nothing tracked, the roi property's boxes queued again.
void resetStream(GstColorHistTrack *self)
{
    GstColorHistTrackPrivate *priv = self->priv;
    priv->state = State{};
    priv->inbox.reset();
    priv->live.reset();
    chtgst::MutexLocker lock(priv->settingsMutex);
    if (auto boxes = chtgst::parseRoi(priv->roi, nullptr); boxes && !boxes->empty())
        priv->inbox.replace(std::move(*boxes));
}

} // namespace

// The user set basetransform's `qos` property: the element no longer decides it by liveness.
static void gst_color_hist_track_qos_set(GObject *object, GParamSpec *, gpointer)
{
    GST_COLOR_HIST_TRACK(object)->priv->live.userSetQos();
}

static void gst_color_hist_track_init(GstColorHistTrack *self)
{
    self->priv = new GstColorHistTrackPrivate();
    {
        chtgst::MutexLocker lock(self->priv->settingsMutex); // no other thread has it yet
        self->priv->inbox.setMaxTargets(self->priv->settings.maxTargets);
    }
    gst_base_transform_set_in_place(GST_BASE_TRANSFORM(self), TRUE);
    // Never passthrough: the element adds metadata to every buffer.
    gst_base_transform_set_passthrough(GST_BASE_TRANSFORM(self), FALSE);
    // gst_base_transform_set_qos_enabled() does not notify, so only a user's set comes here.
    g_signal_connect(self, "notify::qos", G_CALLBACK(gst_color_hist_track_qos_set), nullptr);
}

static void gst_color_hist_track_finalize(GObject *object)
{
    auto *self = GST_COLOR_HIST_TRACK(object);
    delete self->priv;
    self->priv = nullptr;
    G_OBJECT_CLASS(gst_color_hist_track_parent_class)->finalize(object);
}

static GstColorHistTrackPrivate *privOf(GObject *object)
{
    return GST_COLOR_HIST_TRACK(object)->priv;
}

static void gst_color_hist_track_set_property(
    GObject *object, guint prop_id, const GValue *value, GParamSpec *pspec)
{
    auto *self = GST_COLOR_HIST_TRACK(object);
    GstColorHistTrackPrivate *priv = self->priv;

    if (prop_id == PROP_QOS) {
        // basetransform's own qos, shadowed for its blurb; notify::qos marks it as the user's.
        gst_base_transform_set_qos_enabled(GST_BASE_TRANSFORM(self), g_value_get_boolean(value));
        return;
    }
    if (prop_id == PROP_ROI) {
        const char *text = g_value_get_string(value);
        const std::string roi = text ? text : "";
        std::string error;
        auto boxes = chtgst::parseRoi(roi, &error);
        if (!boxes) {
            priv->warnings.warn(GST_ELEMENT(self),
                "Ignoring roi \"" + shortened(roi, 80) + "\": " + shortened(error, 160)
                    + " (expected \"x,y,width,height\" boxes separated by ';', all in pixels "
                      "or all normalised: 0..1 with a decimal point).");
            return;
        }
        const std::size_t count = boxes->size();
        {
            chtgst::MutexLocker lock(priv->settingsMutex);
            priv->roi = roi;
            priv->inbox.replace(std::move(*boxes));
        }
        GST_INFO_OBJECT(self, "roi set to \"%s\" (%zu boxes)", shortened(roi, 200).c_str(), count);
        return;
    }
    chtgst::setProperty<chtgst::propertyTable, privOf>(object, prop_id, value, pspec);
    {
        chtgst::MutexLocker lock(priv->settingsMutex);
        priv->inbox.setMaxTargets(priv->settings.maxTargets);
    }
    GST_DEBUG_OBJECT(self, "property %s changed", pspec->name);
}

static void gst_color_hist_track_get_property(
    GObject *object, guint prop_id, GValue *value, GParamSpec *pspec)
{
    auto *self = GST_COLOR_HIST_TRACK(object);
    GstColorHistTrackPrivate *priv = self->priv;
    if (prop_id == PROP_TARGET_COUNT) {
        g_value_set_uint(value, static_cast<guint>(priv->inbox.targetCount()));
        return;
    }
    if (prop_id == PROP_QOS) {
        g_value_set_boolean(value, gst_base_transform_is_qos_enabled(GST_BASE_TRANSFORM(self)));
        return;
    }
    if (prop_id == PROP_ROI) {
        chtgst::MutexLocker lock(priv->settingsMutex);
        g_value_set_string(value, priv->roi.c_str());
        return;
    }
    chtgst::getProperty<chtgst::propertyTable, privOf>(object, prop_id, value, pspec);
}

// Action signal handlers: any thread; the change applies from the next frame.
static guint gst_color_hist_track_add_target(
    GstColorHistTrack *self, gint x, gint y, gint width, gint height)
{
    const cht::Box box{x, y, width, height};
    std::string problem;
    const guint id = self->priv->inbox.add(BoxRequest::pixels(box), "signal", &problem);
    if (id == 0)
        postWarning(self, "add-target refused: " + problem + ".");
    else
        GST_INFO_OBJECT(self, "target %u queued at %s", id, cht::formatBoxList({box}).c_str());
    return id;
}

static gboolean gst_color_hist_track_remove_target(GstColorHistTrack *self, guint id)
{
    return self->priv->inbox.remove(id, "signal");
}

static void gst_color_hist_track_clear_targets(GstColorHistTrack *self)
{
    self->priv->inbox.clear("signal");
}

static GstStateChangeReturn gst_color_hist_track_change_state(
    GstElement *element, GstStateChange transition)
{
    if (transition == GST_STATE_CHANGE_NULL_TO_READY
        || transition == GST_STATE_CHANGE_READY_TO_PAUSED)
        GST_COLOR_HIST_TRACK(element)->priv->warnings.postPending(element);
    return GST_ELEMENT_CLASS(gst_color_hist_track_parent_class)->change_state(element, transition);
}

// The colorhisttrack-command upstream event (chtcommand.h), sent by mavlinkcamera or an
// application downstream: queued in the inbox like the action signals' commands (a normalised
// box is converted with the frame size when the command is applied).
static gboolean gst_color_hist_track_command_event(GstColorHistTrack *self, GstEvent *event)
{
    GstChtCommand c;
    gchar *error = nullptr;
    gboolean ok = gst_cht_command_event_parse(event, &c, &error);
    // The sender's label names the command in the log and in warnings ("mavlink" for
    // mavlinkcamera's), else "event".
    const std::string origin = ok && c.label && *c.label ? c.label : "event";
    std::string problem;
    if (ok && c.action == GST_CHT_COMMAND_ADD) {
        ok = self->priv->inbox.add(
                 chtgst::BoxRequest{c.x, c.y, c.width, c.height, c.normalized != FALSE}, origin,
                 &problem, c.request_id)
            != 0;
    } else if (ok && c.action == GST_CHT_COMMAND_REMOVE) {
        ok = self->priv->inbox.remove(c.id, origin);
        if (!ok)
            problem = "remove: no target " + std::to_string(c.id);
    } else if (ok) {
        self->priv->inbox.clear(origin);
    }
    if (!ok)
        postWarning(self,
            "colorhisttrack-command from " + origin
                + " refused: " + (error ? error : problem.c_str()) + ".");
    g_free(error);
    gst_event_unref(event);
    return ok;
}

static gboolean gst_color_hist_track_start(GstBaseTransform *trans)
{
    resetStream(GST_COLOR_HIST_TRACK(trans));
    return TRUE;
}

static gboolean gst_color_hist_track_stop(GstBaseTransform *trans)
{
    // A restarted pipeline starts clean: ids from 1, the roi property's boxes again.
    resetStream(GST_COLOR_HIST_TRACK(trans));
    return TRUE;
}

static gboolean gst_color_hist_track_set_caps(GstBaseTransform *trans, GstCaps *incaps, GstCaps *)
{
    auto *self = GST_COLOR_HIST_TRACK(trans);
    GstVideoInfo info;
    if (!gst_video_info_from_caps(&info, incaps)) {
        GST_ERROR_OBJECT(self, "invalid caps %" GST_PTR_FORMAT, incaps);
        return FALSE;
    }
    if (!chtgst::toPixelFormat(GST_VIDEO_INFO_FORMAT(&info))) {
        GST_ERROR_OBJECT(self, "unsupported format in %" GST_PTR_FORMAT, incaps);
        return FALSE;
    }
    State &st = self->priv->state;
    if (st.hasInfo && st.tracker) {
        const int ow = GST_VIDEO_INFO_WIDTH(&st.info), oh = GST_VIDEO_INFO_HEIGHT(&st.info);
        const int nw = GST_VIDEO_INFO_WIDTH(&info), nh = GST_VIDEO_INFO_HEIGHT(&info);
        if (ow != nw || oh != nh) {
            // Documented behaviour: boxes are rescaled with the frame and relearned there (by
            // the next frame, which knows the processing resolution for the new size).
            GST_INFO_OBJECT(self, "resolution %dx%d -> %dx%d: rescaling %zu targets", ow, oh, nw,
                nh, st.tracker->size());
            st.videoResized = true;
        } else if (GST_VIDEO_INFO_FORMAT(&st.info) != GST_VIDEO_INFO_FORMAT(&info)) {
            GST_INFO_OBJECT(self, "format changed: relearning %zu targets", st.tracker->size());
            st.tracker->relearnAll();
        }
    }
    st.info = info;
    st.hasInfo = true;
    st.problems.clear(); // settings are checked again against the new format
    GST_INFO_OBJECT(self, "tracking on %" GST_PTR_FORMAT, incaps);
    return TRUE;
}

static gboolean gst_color_hist_track_src_event(GstBaseTransform *trans, GstEvent *event)
{
    auto *self = GST_COLOR_HIST_TRACK(trans);
    if (gst_cht_command_event_is(event))
        return gst_color_hist_track_command_event(self, event);
    if (GST_EVENT_TYPE(event) == GST_EVENT_NAVIGATION) {
        const GstNavigationEventType type = gst_navigation_event_get_type(event);
        gint button = 0;
        gdouble x = 0, y = 0;
        chtgst::Drag::Action action;
        if (type == GST_NAVIGATION_EVENT_MOUSE_BUTTON_PRESS
            && gst_navigation_event_parse_mouse_button_event(event, &button, &x, &y))
            action = self->priv->inbox.pointerPress(button, x, y);
        else if (type == GST_NAVIGATION_EVENT_MOUSE_BUTTON_RELEASE
            && gst_navigation_event_parse_mouse_button_event(event, &button, &x, &y))
            action = self->priv->inbox.pointerRelease(button, x, y);
        if (action.kind == chtgst::Drag::Action::Kind::Add)
            GST_INFO_OBJECT(self, "mouse drag starts target %u at %s", action.id,
                cht::formatBoxList({action.box}).c_str());
        else if (action.kind == chtgst::Drag::Action::Kind::Remove)
            GST_INFO_OBJECT(self, "right-click at %.0f,%.0f removes target %u", x, y, action.id);
    }
    // Navigation goes on upstream in every case (other elements may want it too).
    return GST_BASE_TRANSFORM_CLASS(gst_color_hist_track_parent_class)->src_event(trans, event);
}

namespace
{

// Settings take effect here, once per frame. A value invalid for this format is refused alone
// (the last value in force stays), with one warning per refused value.
void applySettings(
    State &st, const Settings &settings, cht::PixelFormat format, chtgst::Outbox &out)
{
    cht::TrackerParams fallback = st.applied;
    cht::repairParams(&fallback, format, cht::TrackerParams{}); // after a format change
    cht::TrackerParams wanted = settings.params;
    std::vector<std::string> problems;
    for (const cht::ParamProblem &p : cht::repairParams(&wanted, format, fallback)) {
        if (std::find(st.problems.begin(), st.problems.end(), p.message) == st.problems.end())
            out.warnings.push_back("Setting refused, the others apply: " + p.message);
        problems.push_back(p.message);
    }
    st.problems = std::move(problems);
    if (!st.tracker) {
        st.tracker = std::make_unique<cht::MultiTracker>(wanted, settings.threads);
    } else {
        st.tracker->setThreads(settings.threads);
        if (st.tracker->params() != wanted)
            st.tracker->setParams(wanted);
    }
    st.applied = wanted;
}

// The processing resolution for a video of vw x vh: tracker-width / tracker-height, 0 = the
// video's (or, when only the other is set, the aspect ratio's), clamped to the video's size
// and raised to kMinTrackerSide (or the video's side, when smaller); `note` says what was
// clamped ("" when nothing).
std::pair<int, int> trackerSize(const Settings &settings, int vw, int vh, std::string *note)
{
    note->clear();
    long w = settings.trackerWidth, h = settings.trackerHeight;
    if (w > vw || h > vh) {
        *note = "tracker-width/height " + std::to_string(settings.trackerWidth) + "x"
            + std::to_string(settings.trackerHeight) + " exceeds the " + std::to_string(vw) + "x"
            + std::to_string(vh) + " video: clamped to the video's size";
        w = std::min<long>(w, vw);
        h = std::min<long>(h, vh);
    }
    if (w == 0 && h == 0)
        return {vw, vh};
    if (h == 0)
        h = std::max<long>(1, std::lround(static_cast<double>(vh) * w / vw));
    else if (w == 0)
        w = std::max<long>(1, std::lround(static_cast<double>(vw) * h / vh));
    const long minW = std::min<long>(chtgst::kMinTrackerSide, vw);
    const long minH = std::min<long>(chtgst::kMinTrackerSide, vh);
    if (w < minW || h < minH) {
        const long rw = std::max(w, minW), rh = std::max(h, minH);
        if (!note->empty())
            *note += "; ";
        *note += "tracking at " + std::to_string(w) + "x" + std::to_string(h)
            + " would shrink a box to a pixel or two: raised to " + std::to_string(rw) + "x"
            + std::to_string(rh) + " (tracker-width/height " + std::to_string(settings.trackerWidth)
            + "x" + std::to_string(settings.trackerHeight) + "; the minimum is "
            + std::to_string(chtgst::kMinTrackerSide) + " pixels a side)";
        w = rw;
        h = rh;
    }
    return {static_cast<int>(w), static_cast<int>(h)};
}

// Boxes between the video's pixels and the tracker's.
cht::Box toTracker(const State &st, const cht::Box &box)
{
    return cht::scaleBox(box, GST_VIDEO_INFO_WIDTH(&st.info), GST_VIDEO_INFO_HEIGHT(&st.info),
        st.trackWidth, st.trackHeight);
}

cht::Box toVideo(const State &st, const cht::Box &box)
{
    return cht::scaleBox(box, st.trackWidth, st.trackHeight, GST_VIDEO_INFO_WIDTH(&st.info),
        GST_VIDEO_INFO_HEIGHT(&st.info));
}

chtgst::TargetBoxes videoBoxes(const State &st)
{
    chtgst::TargetBoxes out = st.tracker->boxes();
    for (auto &entry : out)
        entry.second = toVideo(st, entry.second);
    return out;
}

// Settles the processing resolution for this frame: a new size (tracker-width / -height
// changed, or the video's size did) rescales every target's box to it, and the models are
// relearned there; the same size after a new video size only relearns them.
void applyProcessingSize(
    GstColorHistTrack *self, State &st, const Settings &settings, chtgst::Outbox &out)
{
    const int vw = GST_VIDEO_INFO_WIDTH(&st.info), vh = GST_VIDEO_INFO_HEIGHT(&st.info);
    std::string note;
    const auto [tw, th] = trackerSize(settings, vw, vh, &note);
    if (note != st.sizeNote && !note.empty())
        out.warnings.push_back(note);
    st.sizeNote = note;
    if (st.trackWidth > 0 && (tw != st.trackWidth || th != st.trackHeight)) {
        GST_INFO_OBJECT(self, "tracking at %dx%d (was %dx%d) for the %dx%d video", tw, th,
            st.trackWidth, st.trackHeight, vw, vh);
        st.tracker->rescale(st.trackWidth, st.trackHeight, tw, th);
    } else if (st.videoResized) {
        st.tracker->relearnAll();
    } else if (st.trackWidth == 0 && (tw != vw || th != vh)) {
        GST_INFO_OBJECT(self, "tracking at %dx%d for the %dx%d video", tw, th, vw, vh);
    }
    st.videoResized = false;
    st.trackWidth = tw;
    st.trackHeight = th;
}

// The frame the targets are tracked in: the video frame itself, or its downscale.
const cht::ImageView *trackerView(State &st, const cht::ImageView &view, chtgst::Outbox &out)
{
    if (st.trackWidth == view.width && st.trackHeight == view.height)
        return &view;
    if (cht::Status s = st.scaled.scale(view, st.trackWidth, st.trackHeight); !s) {
        out.warnings.push_back("frame not downscaled, tracking skipped: " + s.message());
        return nullptr;
    }
    return &st.scaled.view();
}

// Applies the inbox's commands (boxes in the video's pixels, or normalised to it). An add with
// a request id gets a colorhisttrack-command-result event in `results`, pushed downstream
// before this frame.
void applyCommands(GstColorHistTrack *self, State &st, const Settings &settings,
    const cht::ImageView &view, chtgst::Outbox &out, std::vector<GstEvent *> &results)
{
    const int vw = GST_VIDEO_INFO_WIDTH(&st.info), vh = GST_VIDEO_INFO_HEIGHT(&st.info);
    std::size_t overMax = 0;
    std::string overMaxOrigins;
    for (const Command &c : self->priv->inbox.take()) {
        switch (c.kind) {
        case Command::Kind::Clear:
            st.tracker->clear();
            st.labels.clear();
            break;
        case Command::Kind::Remove:
            if (st.tracker->remove(c.id))
                GST_INFO_OBJECT(self, "target %u removed (%s)", c.id, c.origin.c_str());
            st.labels.erase(c.id);
            break;
        case Command::Kind::Add: {
            if (st.tracker->size() >= settings.maxTargets) {
                if (overMaxOrigins.find(c.origin) == std::string::npos)
                    overMaxOrigins += (overMaxOrigins.empty() ? "" : ", ") + c.origin;
                ++overMax;
                if (c.requestId != 0)
                    results.push_back(gst_cht_command_result_event_new(
                        c.requestId, GST_CHT_COMMAND_REFUSED, 0, "max-targets reached"));
                break;
            }
            const cht::Box box = c.box.toPixels(vw, vh);
            const cht::Status s = st.tracker->add(c.id, view, toTracker(st, box));
            if (s)
                GST_INFO_OBJECT(self, "target %u started at %s (%s)", c.id,
                    cht::formatBoxList({box}).c_str(), c.origin.c_str());
            else
                out.warnings.push_back("target " + std::to_string(c.id) + " from " + c.origin
                    + " not started: " + s.message());
            if (c.requestId != 0) {
                const bool badBox = s.code() == cht::StatusCode::EmptyBox
                    || s.code() == cht::StatusCode::BoxOutsideImage;
                results.push_back(gst_cht_command_result_event_new(c.requestId,
                    s ? GST_CHT_COMMAND_STARTED
                      : (badBox ? GST_CHT_COMMAND_REFUSED : GST_CHT_COMMAND_FAILED),
                    s ? c.id : 0, s ? nullptr : s.message().c_str()));
            }
            break;
        }
        }
    }
    // One warning for the lot: a roi of 10,000 boxes is one mistake, not 9,744.
    if (overMax > 0)
        out.warnings.push_back(std::to_string(overMax) + " target(s) from " + overMaxOrigins
            + " not started: max-targets is " + std::to_string(settings.maxTargets)
            + " and that many are tracked");
}

// Upstream ROIs of seed-roi-type (a detector's boxes) that match no target (IoU with every
// target's last box below match-iou) start one, labelled with the detection's class.
void seedTargets(GstColorHistTrack *self, State &st, const Settings &settings,
    const std::vector<chtgst::RoiEntry> &detections, const cht::ImageView &view,
    chtgst::Outbox &out)
{
    chtgst::TargetBoxes current = videoBoxes(st);
    const cht::Box frame{0, 0, GST_VIDEO_INFO_WIDTH(&st.info), GST_VIDEO_INFO_HEIGHT(&st.info)};
    if (st.tracker->size() < settings.maxTargets)
        st.seedsCapped = false;
    for (const chtgst::RoiEntry &roi : detections) {
        const bool matches = std::any_of(current.begin(), current.end(),
            [&](const auto &b) { return cht::overlap(b.second, roi.box) >= settings.matchIou; });
        // A detection reaching past the frame's edge starts a target on its visible part; one
        // wholly outside starts none.
        const cht::Box seed = cht::intersect(roi.box, frame);
        if (matches || seed.empty())
            continue;
        if (st.tracker->size() >= settings.maxTargets) {
            // A detector sends its boxes every frame: one warning until there is room again.
            if (!st.seedsCapped)
                out.warnings.push_back("upstream " + settings.seedRoiType
                    + " ROIs start no more targets: max-targets is "
                    + std::to_string(settings.maxTargets) + " and that many are tracked");
            st.seedsCapped = true;
            break;
        }
        const std::uint32_t id = self->priv->inbox.newId();
        if (cht::Status s = st.tracker->add(id, view, toTracker(st, seed)); !s) {
            out.warnings.push_back("upstream ROI not started: " + s.message());
            continue;
        }
        st.labels[id] = chtgst::classLabelOf(roi.meta);
        GST_INFO_OBJECT(self, "upstream %s ROI starts target %u at %s",
            settings.seedRoiType.c_str(), id, cht::formatBoxList({seed}).c_str());
        current.emplace_back(id, seed);
    }
}

// Matches this frame's tracked targets one-to-one with its detections (best IoU first, at
// least match-iou): each matched detection is tagged with its target instead of the target
// getting a second ROI meta, and lends the target its class label.
chtgst::TargetTags tagDetections(State &st, const Settings &settings,
    const std::vector<cht::TargetReport> &reports, const std::vector<chtgst::RoiEntry> &detections)
{
    chtgst::TargetTags tags;
    if (!detections.empty()) {
        chtgst::TargetBoxes tracking;
        for (const cht::TargetReport &r : reports)
            if (r.ok && r.state == cht::TargetState::Tracking
                && r.event != cht::TargetEvent::Dropped)
                tracking.emplace_back(r.id, r.box);
        std::vector<cht::Box> boxes;
        for (const chtgst::RoiEntry &d : detections)
            boxes.push_back(d.box);
        for (const auto &[id, index] : chtgst::matchBoxes(tracking, boxes, settings.matchIou)) {
            tags.detections[id] = detections[index].meta;
            st.labels[id] = chtgst::classLabelOf(detections[index].meta);
        }
    }
    for (auto it = st.labels.begin(); it != st.labels.end();)
        it = st.tracker->contains(it->first) ? std::next(it) : st.labels.erase(it);
    tags.labels = st.labels;
    return tags;
}

void logEvents(GstColorHistTrack *self, const std::vector<cht::TargetReport> &reports)
{
    for (const cht::TargetReport &r : reports) {
        const std::string box = cht::formatBoxList({r.box});
        if (r.event == cht::TargetEvent::Lost)
            GST_INFO_OBJECT(self, "target %u lost at %s", r.id, box.c_str());
        else if (r.event == cht::TargetEvent::Reacquired)
            GST_INFO_OBJECT(self, "target %u reacquired at %s", r.id, box.c_str());
        else if (r.event == cht::TargetEvent::Dropped)
            GST_INFO_OBJECT(self, "target %u dropped (%s: %s)", r.id,
                cht::dropReasonName(r.dropReason), r.error.c_str());
    }
}

} // namespace

static GstFlowReturn gst_color_hist_track_transform_ip(GstBaseTransform *trans, GstBuffer *buf)
{
    auto *self = GST_COLOR_HIST_TRACK(trans);
    GstColorHistTrackPrivate *priv = self->priv;
    State &st = priv->state;
    if (!st.hasInfo) {
        GST_ELEMENT_ERROR(self, CORE, NEGOTIATION, (nullptr), ("no caps before the first buffer"));
        return GST_FLOW_NOT_NEGOTIATED;
    }
    self->priv->warnings.postPending(GST_ELEMENT(self));
    priv->live.onBuffer(trans);
    Settings settings;
    {
        chtgst::MutexLocker lock(priv->settingsMutex);
        settings = priv->settings;
    }
    GstVideoFrame frame;
    // Read-only map: the pixels are never written, so shared memory is never copied.
    if (!gst_video_frame_map(&frame, &st.info, buf, GST_MAP_READ)) {
        GST_ELEMENT_ERROR(self, STREAM, FAILED, (nullptr), ("could not map the video frame"));
        return GST_FLOW_ERROR;
    }
    const cht::ImageView view = chtgst::viewOf(frame);
    chtgst::Outbox out;
    applySettings(st, settings, view.format, out);
    applyProcessingSize(self, st, settings, out);
    const cht::ImageView *tracked = trackerView(st, view, out);
    if (!tracked) {
        gst_video_frame_unmap(&frame);
        out.post(GST_ELEMENT(self));
        return GST_FLOW_OK;
    }
    std::vector<GstEvent *> results;
    applyCommands(self, st, settings, *tracked, out, results);
    const std::vector<chtgst::RoiEntry> detections = settings.seedRoiType.empty()
        ? std::vector<chtgst::RoiEntry>{}
        : chtgst::roisOf(buf, g_quark_from_string(settings.seedRoiType.c_str()));
    seedTargets(self, st, settings, detections, *tracked, out);
    chtgst::applyTimeBudget(*st.tracker, settings.timeBudgetMs);
    std::vector<cht::TargetReport> reports = st.tracker->update(*tracked);
    gst_video_frame_unmap(&frame);
    for (cht::TargetReport &r : reports)
        r.box = toVideo(st, r.box);
    logEvents(self, reports);
    const chtgst::TargetTags tags = tagDetections(st, settings, reports, detections);

    chtgst::FrameTimes times;
    times.timestamp = GST_BUFFER_PTS(buf);
    times.duration = GST_BUFFER_DURATION(buf);
    times.streamTime
        = gst_segment_to_stream_time(&trans->segment, GST_FORMAT_TIME, times.timestamp);
    times.runningTime
        = gst_segment_to_running_time(&trans->segment, GST_FORMAT_TIME, times.timestamp);
    times.width = view.width;
    times.height = view.height;
    // The fingerprint meta's search radius is drawn around a box in the video's pixels.
    cht::TrackerParams reported = st.applied;
    reported.searchRadius = static_cast<int>(
        std::lround(static_cast<double>(st.applied.searchRadius) * view.width / st.trackWidth));
    const cht::MultiTracker &tracker = *st.tracker;
    st.reporter.report(
        GST_OBJECT(self), buf, times, reports, settings, reported,
        [&tracker](std::uint32_t id) -> const cht::ColorModel * {
            const cht::Tracker *t = tracker.find(id);
            return t ? &t->model() : nullptr;
        },
        &out, &tags);
    if (GstMessage *m = priv->live.budgetMessage(GST_OBJECT(self), tracker.lastFrame(),
            settings.timeBudgetMs, times.timestamp, times.runningTime))
        out.messages.push_back(m);
    priv->inbox.publish(videoBoxes(st), view.width, view.height);
    out.post(GST_ELEMENT(self));
    // After publish(), so that a sender removing the target it was just told of finds it.
    for (GstEvent *e : results)
        gst_pad_push_event(GST_BASE_TRANSFORM_SRC_PAD(trans), e);
    return GST_FLOW_OK;
}

static void gst_color_hist_track_class_init(GstColorHistTrackClass *klass)
{
    GObjectClass *gobject_class = G_OBJECT_CLASS(klass);
    GstElementClass *element_class = GST_ELEMENT_CLASS(klass);
    GstBaseTransformClass *trans_class = GST_BASE_TRANSFORM_CLASS(klass);

    chtgst::initDebugCategory();

    gobject_class->set_property = gst_color_hist_track_set_property;
    gobject_class->get_property = gst_color_hist_track_get_property;
    gobject_class->finalize = gst_color_hist_track_finalize;

    const auto rw = static_cast<GParamFlags>(
        G_PARAM_READWRITE | G_PARAM_STATIC_STRINGS | GST_PARAM_MUTABLE_PLAYING);

    /**
     * GstColorHistTrack:roi:
     * Start boxes "x,y,width,height", several separated by ';', all in the video's pixels or
     * all normalised (0..1, every value with a decimal point). Setting it replaces
     * the targets.
     * Since: 0.1
     */
    g_object_class_install_property(gobject_class, PROP_ROI,
        g_param_spec_string("roi", "Start boxes",
            "Targets to start, \"x,y,width,height\" in the video's pixels, several separated "
            "by ';' (e.g. \"100,120,40,80;300,200,30,60\"), or all normalised to the frame "
            "with a decimal point in every value (e.g. \"0.25,0.5,0.1,0.2\"). Setting it "
            "replaces all targets with new ones; a malformed string is refused with a "
            "warning",
            "", rw));
    g_object_class_install_property(gobject_class, PROP_TARGET_COUNT,
        g_param_spec_uint("target-count", "Target count",
            "Targets tracked (or lost) after the last frame", 0, G_MAXUINT, 0,
            static_cast<GParamFlags>(G_PARAM_READABLE | G_PARAM_STATIC_STRINGS)));
    /**
     * GstColorHistTrack:qos:
     * GstBaseTransform's qos, installed again to say what the element does with it: unset, it
     * follows the source (on for a live one, off for a file) at each stream's first buffer.
     * Since: 0.1
     */
    g_object_class_install_property(gobject_class, PROP_QOS,
        g_param_spec_boolean("qos", "QoS",
            "Drop frames that downstream reports as too late before tracking them. Unset, the "
            "element turns it on at the first buffer when the source is live (a camera, RTSP) "
            "and off for a file, so the default shown here (false) is only what it reads before "
            "the first buffer; setting it yourself, true or false, always wins",
            FALSE, rw));
    // Every other property: one row each in chtproperties.cpp.
    chtgst::propertyTable().install(gobject_class, rw);

    /**
     * GstColorHistTrack::add-target:
     * Starts a target at the box (x, y, width, height) from the next frame on. Returns its id,
     * or 0 (and posts a warning) when the box is empty or outside the frame.
     */
    signals[SIGNAL_ADD_TARGET] = g_signal_new_class_handler("add-target", G_TYPE_FROM_CLASS(klass),
        static_cast<GSignalFlags>(G_SIGNAL_RUN_LAST | G_SIGNAL_ACTION),
        G_CALLBACK(gst_color_hist_track_add_target), nullptr, nullptr, nullptr, G_TYPE_UINT, 4,
        G_TYPE_INT, G_TYPE_INT, G_TYPE_INT, G_TYPE_INT);
    /**
     * GstColorHistTrack::remove-target:
     * Removes the target with the id; returns FALSE if there is none.
     */
    signals[SIGNAL_REMOVE_TARGET] = g_signal_new_class_handler("remove-target",
        G_TYPE_FROM_CLASS(klass), static_cast<GSignalFlags>(G_SIGNAL_RUN_LAST | G_SIGNAL_ACTION),
        G_CALLBACK(gst_color_hist_track_remove_target), nullptr, nullptr, nullptr, G_TYPE_BOOLEAN,
        1, G_TYPE_UINT);
    /**
     * GstColorHistTrack::clear-targets:
     * Removes every target from the next frame on.
     */
    signals[SIGNAL_CLEAR_TARGETS] = g_signal_new_class_handler("clear-targets",
        G_TYPE_FROM_CLASS(klass), static_cast<GSignalFlags>(G_SIGNAL_RUN_LAST | G_SIGNAL_ACTION),
        G_CALLBACK(gst_color_hist_track_clear_targets), nullptr, nullptr, nullptr, G_TYPE_NONE, 0);

    gst_element_class_set_static_metadata(element_class, "Colour histogram tracker",
        "Filter/Analyzer/Video",
        "Tracks many objects by their colour fingerprint and attaches ROI meta. Action "
        "signals: add-target (x, y, width, height: a box in the video's pixels) returns the "
        "new target's id, 0 if refused; remove-target (id) returns whether that target "
        "existed; clear-targets removes them all",
        "colorhisttrack developers");
    chtgst::addVideoPadTemplates(element_class);
    element_class->change_state = GST_DEBUG_FUNCPTR(gst_color_hist_track_change_state);

    trans_class->start = GST_DEBUG_FUNCPTR(gst_color_hist_track_start);
    trans_class->stop = GST_DEBUG_FUNCPTR(gst_color_hist_track_stop);
    trans_class->set_caps = GST_DEBUG_FUNCPTR(gst_color_hist_track_set_caps);
    trans_class->transform_ip = GST_DEBUG_FUNCPTR(gst_color_hist_track_transform_ip);
    trans_class->src_event = GST_DEBUG_FUNCPTR(gst_color_hist_track_src_event);
    trans_class->passthrough_on_same_caps = FALSE;
    trans_class->transform_ip_on_passthrough = FALSE;

    gst_type_mark_as_plugin_api(
        gst_color_hist_track_method_get_type(), static_cast<GstPluginAPIFlags>(0));
    gst_type_mark_as_plugin_api(
        gst_color_hist_track_updates_get_type(), static_cast<GstPluginAPIFlags>(0));
    gst_type_mark_as_plugin_api(gst_cht_color_space_get_type(), static_cast<GstPluginAPIFlags>(0));
}
