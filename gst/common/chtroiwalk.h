// SPDX-License-Identifier: LGPL-2.1-or-later
// One walk over a buffer's region-of-interest meta, shared by colorhisttrack (upstream seeds),
// tileservo (the target to steer to), weightoverlay (the boxes to draw) and the tests.
#pragma once

#include <gst/gst.h>
#include <gst/video/gstvideometa.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "colorhisttrack/types.h"

namespace chtgst
{

// The name of the parameter structure colorhisttrack puts on each ROI meta of a tracked target,
// its own or an upstream detection it tagged: id, state, label, confidence, merit (and, on a
// tagged detection, detection-id: the ROI meta's id before the tracker set it to the target's).
inline constexpr const char *kRoiParamName = "colorhisttrack";
// DL Streamer's parameter structure for a track id (gvatrack's): "object_id" with a gint "id".
inline constexpr const char *kObjectIdParamName = "object_id";

struct RoiEntry {
    GstVideoRegionOfInterestMeta *meta;
    gint id;
    GQuark type;
    cht::Box box;
    double confidence; // from the colorhisttrack parameters; -1 when the meta carries none
};

// Every ROI meta on `buffer` whose roi_type is `type` (0 = any), in the buffer's order. The
// unsigned coordinates become a Box whose x + width and y + height fit an int: a start past
// INT_MAX is INT_MAX, and an extent is cut where it would pass INT_MAX.
std::vector<RoiEntry> roisOf(GstBuffer *buffer, GQuark type = 0);

// The class label of a detection: the "label" string of its first parameter structure that has
// one (DL Streamer's "detection" structure has it), else its roi_type.
std::string classLabelOf(const GstVideoRegionOfInterestMeta *roi);

// One-to-one matching of targets (id, box) with detections (boxes): every pair with IoU at
// least `minIou` (cht::overlap), best IoU first; ties go to the lower target id, then to the
// earlier detection. Returns (target id, detection index) pairs in target id order.
std::vector<std::pair<std::uint32_t, std::size_t>> matchBoxes(
    const std::vector<std::pair<std::uint32_t, cht::Box>> &targets,
    const std::vector<cht::Box> &detections, double minIou);

} // namespace chtgst
