// SPDX-License-Identifier: LGPL-2.1-or-later
// From target reports to meta and messages.
#include "chtreporter.h"

#include <gst/video/gstvideometa.h>

#include <algorithm>
#include <memory>

#include "chtroiwalk.h"
#include "chtstate.h"
#include "colorhisttrack/boxlist.h"
#include "gstchtfingerprintmeta.h"
#include "gstchttrackmeta.h"
#include "videoview.h"

namespace chtgst
{

namespace
{

struct WeightsHolder {
    std::shared_ptr<const std::vector<double>> weights;
};

GBytes *weightsBytes(const std::shared_ptr<const std::vector<double>> &weights)
{
    // The bytes point into the core's immutable weight vector; the holder keeps it alive.
    auto *holder = new WeightsHolder{weights};
    return g_bytes_new_with_free_func(
        weights->data(), weights->size() * sizeof(double),
        [](gpointer p) { delete static_cast<WeightsHolder *>(p); }, holder);
}

void setTimes(GstStructure *s, const FrameTimes &t)
{
    gst_structure_set(s, "timestamp", G_TYPE_UINT64, t.timestamp, "stream-time", G_TYPE_UINT64,
        t.streamTime, "running-time", G_TYPE_UINT64, t.runningTime, "duration", G_TYPE_UINT64,
        t.duration, nullptr);
}

// id and box in pixels, and the box in fractions 0..1 of the frame as "box-normalized" (a
// structure named "box" with double x, y, width, height) when the frame size is known.
GstStructure *boxStructure(const char *name, const cht::TargetReport &r, const FrameTimes &t)
{
    GstStructure *s = gst_structure_new(name, "id", G_TYPE_UINT, r.id, "x", G_TYPE_INT, r.box.x,
        "y", G_TYPE_INT, r.box.y, "width", G_TYPE_INT, r.box.width, "height", G_TYPE_INT,
        r.box.height, nullptr);
    if (t.width > 0 && t.height > 0) {
        const double w = t.width, h = t.height;
        GstStructure *n = gst_structure_new("box", "x", G_TYPE_DOUBLE, r.box.x / w, "y",
            G_TYPE_DOUBLE, r.box.y / h, "width", G_TYPE_DOUBLE, r.box.width / w, "height",
            G_TYPE_DOUBLE, r.box.height / h, nullptr);
        gst_structure_set(s, "box-normalized", GST_TYPE_STRUCTURE, n, nullptr);
        gst_structure_free(n);
    }
    return s;
}

GstMessage *eventMessage(
    GstObject *source, const char *name, const cht::TargetReport &r, const FrameTimes &times)
{
    GstStructure *s = boxStructure(name, r, times);
    if (r.event == cht::TargetEvent::Dropped)
        gst_structure_set(s, "reason", G_TYPE_STRING, cht::dropReasonName(r.dropReason), nullptr);
    if (r.event == cht::TargetEvent::Lost)
        gst_structure_set(s, "reason", G_TYPE_STRING, cht::lostReasonName(r.lostReason), nullptr);
    setTimes(s, times);
    return gst_message_new_element(source, s);
}

// The "colorhisttrack" parameters of a tracked target's ROI meta, set in place when the meta
// already carries them (a detection tagged by an earlier tracker is retagged, not doubled).
void setRoiParams(GstVideoRegionOfInterestMeta *roi, const cht::TargetReport &r,
    const std::string &label, const gint *detectionId)
{
    GstStructure *p = gst_video_region_of_interest_meta_get_param(roi, kRoiParamName);
    if (!p) {
        p = gst_structure_new_empty(kRoiParamName);
        gst_video_region_of_interest_meta_add_param(roi, p);
    }
    gst_structure_set(p, "id", G_TYPE_UINT, r.id, "state", G_TYPE_STRING,
        chtgst::trackStateName(r.state), "label", G_TYPE_STRING, label.c_str(), "confidence",
        G_TYPE_DOUBLE, r.confidence, "merit", G_TYPE_DOUBLE, r.merit, nullptr);
    if (detectionId)
        gst_structure_set(p, "detection-id", G_TYPE_INT, *detectionId, nullptr);

    // DL Streamer's track id, as gvatrack writes it: a structure "object_id" with a gint "id".
    // Its Python RegionOfInterest.object_id() and gvametaconvert read this one, not the ROI
    // meta's id; set in place on a detection that an earlier tracker already gave one.
    const gint objectId = static_cast<gint>(r.id);
    if (GstStructure *o = gst_video_region_of_interest_meta_get_param(roi, kObjectIdParamName))
        gst_structure_set(o, "id", G_TYPE_INT, objectId, nullptr);
    else
        gst_video_region_of_interest_meta_add_param(
            roi, gst_structure_new(kObjectIdParamName, "id", G_TYPE_INT, objectId, nullptr));
}

// DL Streamer's "detection" parameters on the tracker's own ROI meta, as gvadetect writes them:
// the corners normalised to the frame and the confidence. gvametaconvert (gvametapublish) writes
// a ROI's detection.bounding_box only from them, and gstgva's RegionOfInterest.confidence()
// reads them. A tagged detection keeps the detector's own.
void addDetectionParams(
    GstVideoRegionOfInterestMeta *roi, const cht::TargetReport &r, const FrameTimes &t)
{
    if (t.width <= 0 || t.height <= 0)
        return;
    const double w = t.width, h = t.height;
    gst_video_region_of_interest_meta_add_param(roi,
        gst_structure_new("detection", "x_min", G_TYPE_DOUBLE, r.box.x / w, "x_max", G_TYPE_DOUBLE,
            (r.box.x + r.box.width) / w, "y_min", G_TYPE_DOUBLE, r.box.y / h, "y_max",
            G_TYPE_DOUBLE, (r.box.y + r.box.height) / h, "confidence", G_TYPE_DOUBLE, r.confidence,
            nullptr));
}

} // namespace

Outbox::~Outbox()
{
    for (GstMessage *m : messages)
        gst_message_unref(m);
}

void Outbox::post(GstElement *element)
{
    for (const std::string &w : warnings) {
        GST_WARNING_OBJECT(element, "%s", w.c_str());
        GST_ELEMENT_WARNING(element, STREAM, FAILED, ("%s", w.c_str()), (nullptr));
    }
    warnings.clear();
    for (GstMessage *m : messages)
        gst_element_post_message(element, m);
    messages.clear();
}

void Reporter::reset()
{
    lastPosted_.clear();
    firstSeen_.clear();
}

void Reporter::report(GstObject *source, GstBuffer *buffer, const FrameTimes &times,
    const std::vector<cht::TargetReport> &reports, const Settings &settings,
    const cht::TrackerParams &applied, const ModelLookup &model, Outbox *out,
    const TargetTags *tags)
{
    const GQuark label = g_quark_from_string(settings.label.c_str());
    GValue list = G_VALUE_INIT;
    g_value_init(&list, GST_TYPE_LIST);
    std::vector<std::pair<std::uint32_t, cht::TargetState>> present;
    for (const cht::TargetReport &r : reports) {
        if (!r.ok) {
            out->warnings.push_back("target " + std::to_string(r.id) + ": " + r.error);
            continue;
        }
        switch (r.event) {
        case cht::TargetEvent::Lost:
            out->messages.push_back(eventMessage(source, "target-lost", r, times));
            break;
        case cht::TargetEvent::Reacquired:
            out->messages.push_back(eventMessage(source, "target-reacquired", r, times));
            break;
        case cht::TargetEvent::Dropped:
            out->messages.push_back(eventMessage(source, "target-dropped", r, times));
            if (r.dropReason == cht::DropReason::OutsideFrame)
                out->warnings.push_back("target " + std::to_string(r.id) + " dropped: " + r.error);
            firstSeen_.erase(r.id);
            continue; // gone: no meta, not in the list
        case cht::TargetEvent::None:
            break;
        }
        const GstClockTime firstSeen = firstSeen_.emplace(r.id, times.runningTime).first->second;
        present.emplace_back(r.id, r.state);

        std::string targetLabel = settings.label;
        GstVideoRegionOfInterestMeta *detection = nullptr;
        if (tags) {
            if (const auto it = tags->labels.find(r.id); it != tags->labels.end())
                targetLabel = it->second;
            if (const auto it = tags->detections.find(r.id); it != tags->detections.end())
                detection = it->second;
        }
        GstStructure *target = boxStructure("target", r, times);
        gst_structure_set(target, "confidence", G_TYPE_DOUBLE, r.confidence, "state", G_TYPE_STRING,
            chtgst::trackStateName(r.state), "first-seen", G_TYPE_UINT64, firstSeen, "skipped",
            G_TYPE_BOOLEAN, r.skipped, "label", G_TYPE_STRING, targetLabel.c_str(), "tagged",
            G_TYPE_BOOLEAN, detection != nullptr, nullptr);
        GValue v = G_VALUE_INIT;
        g_value_init(&v, GST_TYPE_STRUCTURE);
        g_value_take_boxed(&v, target);
        gst_value_list_append_and_take_value(&list, &v);

        // The tracking meta, for lost targets too: it survives converters, which drop the ROI
        // meta's parameters.
        const bool tracking = r.state == cht::TargetState::Tracking;
        GstChtTrackMeta *track
            = gst_buffer_add_cht_track_meta(buffer, r.id, targetLabel.c_str(), r.box.x, r.box.y,
                r.box.width, r.box.height, r.confidence, trackState(r.state), firstSeen);
        if (!tracking)
            continue; // a lost target has no box to show: consumers see "no target"
        track->roi_id = static_cast<gint>(r.id); // the ROI meta below, or the tagged detection
        if (detection) {
            // As gvatrack does: the detection's id becomes the track's (DL Streamer's object_id).
            const gint detectionId = detection->id;
            detection->id = static_cast<gint>(r.id);
            setRoiParams(detection, r, targetLabel, &detectionId);
        } else {
            GstVideoRegionOfInterestMeta *roi = gst_buffer_add_video_region_of_interest_meta_id(
                buffer, label, static_cast<guint>(r.box.x), static_cast<guint>(r.box.y),
                static_cast<guint>(r.box.width), static_cast<guint>(r.box.height));
            roi->id = static_cast<gint>(r.id);
            setRoiParams(roi, r, targetLabel, nullptr);
            addDetectionParams(roi, r, times);
        }
        if (settings.fingerprintMeta && model) {
            const cht::ColorModel *m = model(r.id);
            if (m && m->weights) {
                GBytes *bytes = weightsBytes(m->weights);
                GstChtFingerprintMeta *fp = gst_buffer_add_cht_fingerprint_meta(
                    buffer, r.id, r.box.x, r.box.y, r.box.width, r.box.height, bytes);
                g_bytes_unref(bytes);
                fp->search_radius = applied.searchRadius;
                fp->color_bits = static_cast<guint>(m->colorBits);
                fp->channels = static_cast<guint>(m->channels);
                fp->color_space = toGstSpace(m->colorSpace);
                fp->w_max = applied.weights.wMax;
                fp->confidence = r.confidence;
            }
        }
    }

    // Forget targets that are gone (removed, cleared or dropped). Reports come in id order.
    for (auto it = firstSeen_.begin(); it != firstSeen_.end();) {
        const auto at = std::lower_bound(present.begin(), present.end(), it->first,
            [](const auto &p, std::uint32_t id) { return p.first < id; });
        it = at != present.end() && at->first == it->first ? std::next(it) : firstSeen_.erase(it);
    }

    // Before the first message the last posted set is empty: no message while no target exists.
    const bool changed = present != lastPosted_;
    const bool post = settings.updates == GST_COLOR_HIST_TRACK_UPDATES_EVERY_FRAME
        || (settings.updates == GST_COLOR_HIST_TRACK_UPDATES_ON_CHANGE && changed);
    if (post) {
        GstStructure *s = gst_structure_new_empty("colorhisttrack");
        setTimes(s, times);
        gst_structure_take_value(s, "targets", &list);
        out->messages.push_back(gst_message_new_element(source, s));
        lastPosted_ = std::move(present);
    } else {
        g_value_unset(&list);
    }
}

} // namespace chtgst
