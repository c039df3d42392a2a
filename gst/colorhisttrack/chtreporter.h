// SPDX-License-Identifier: LGPL-2.1-or-later
// colorhisttrack's reporter: turns one frame's target reports into buffer meta (ROI,
// fingerprint) and bus messages, and decides when `updates=on-change` posts.
#pragma once

#include <gst/gst.h>
#include <gst/video/gstvideometa.h>

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "chtproperties.h"
#include "colorhisttrack/multitracker.h"

namespace chtgst
{

// The times of the frame a report is about (GST_CLOCK_TIME_NONE where unknown), and its size.
struct FrameTimes {
    GstClockTime timestamp = GST_CLOCK_TIME_NONE; // PTS
    GstClockTime streamTime = GST_CLOCK_TIME_NONE;
    GstClockTime runningTime = GST_CLOCK_TIME_NONE;
    GstClockTime duration = GST_CLOCK_TIME_NONE;
    // The video's size: messages carry each box normalised to it too (0 = unknown: they don't).
    int width = 0, height = 0;
};

// What a frame produced for the bus; posted by the element after it has released its locks.
struct Outbox {
    std::vector<GstMessage *> messages; // owned
    std::vector<std::string> warnings;

    Outbox() = default;
    Outbox(const Outbox &) = delete;
    Outbox &operator=(const Outbox &) = delete;
    ~Outbox();
    // Posts everything on `element`'s bus (warnings as GST_ELEMENT_WARNING) and empties itself.
    void post(GstElement *element);
};

// What the element knows of its targets beyond their reports, for one frame.
struct TargetTags {
    // The upstream detection (seed-roi-type) each target was matched with on this frame: it
    // is tagged with the target instead of the target getting a ROI meta of its own.
    std::map<std::uint32_t, GstVideoRegionOfInterestMeta *> detections;
    // Each target's class label (the detection that started or last matched it); targets
    // without one are labelled settings.label.
    std::map<std::uint32_t, std::string> labels;
};

class Reporter
{
public:
    // A target's learned model, or nullptr (for the fingerprint meta).
    using ModelLookup = std::function<const cht::ColorModel *(std::uint32_t id)>;

    // Attaches meta for `reports` to `buffer` and adds the frame's messages to `out`:
    // - every target gets a GstChtTrackMeta (id, label, box, confidence, state, first seen),
    //   which survives converters;
    // - a tracking target also gets a GstVideoRegionOfInterestMeta of roi_type settings.label
    //   with a "colorhisttrack" parameter structure (confidence, merit), the tracking meta's
    //   roi_id, and, with settings.fingerprintMeta, a GstChtFingerprintMeta; a lost one gets
    //   neither; a target in tags->detections instead tags that detection: its id becomes
    //   the target's, it gets the "colorhisttrack" parameters (detection-id: its old id), and
    //   no second ROI meta is added;
    // - target-lost / target-reacquired / target-dropped messages for the frame's events;
    // - the per-frame "colorhisttrack" message, by settings.updates: every frame, or
    //   on-change: only when the set of targets or a target's state changed (a target
    //   appeared, was lost, regained or dropped), as facedetect posts on a change of faces.
    void report(GstObject *source, GstBuffer *buffer, const FrameTimes &times,
        const std::vector<cht::TargetReport> &reports, const Settings &settings,
        const cht::TrackerParams &applied, const ModelLookup &model, Outbox *out,
        const TargetTags *tags = nullptr);

    // A new stream: nothing posted yet, nothing seen.
    void reset();

private:
    // (id, state) of every target in the last posted message, for on-change.
    std::vector<std::pair<std::uint32_t, cht::TargetState>> lastPosted_;
    // Running time of each target's first frame.
    std::map<std::uint32_t, GstClockTime> firstSeen_;
};

} // namespace chtgst
