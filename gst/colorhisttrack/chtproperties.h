// SPDX-License-Identifier: LGPL-2.1-or-later
// colorhisttrack's settings and its property table: one row per property, from which the
// GObject properties are installed, set and read.
#pragma once

#include <glib-object.h>

#include <string>
#include <vector>

#include "chtenums.h"
#include "chtproperty.h"
#include "colorhisttrack/params.h"

namespace chtgst
{

// The smallest processing resolution per side, in pixels (or the video's side when it is
// smaller): below it a target's box shrinks to a pixel or two and comes back as a meaningless
// box, up to the whole frame.
inline constexpr guint kMinTrackerSide = 32;
inline constexpr guint kDefaultMaxTargets = 256;

// What the properties say. set_property writes it under the element's settings lock; the
// streaming thread copies it once per frame. The defaults are the core's (TrackerParams{}).
struct Settings {
    cht::TrackerParams params;
    GstColorHistTrackUpdates updates = GST_COLOR_HIST_TRACK_UPDATES_EVERY_FRAME;
    guint threads = 0; // 0 = one per core
    double timeBudgetMs = 0.0; // per frame; 0 = none (chtlive.h)
    std::string label = "object";
    std::string seedRoiType;
    double matchIou = 0.3; // an upstream seed-roi-type box is a target's at this IoU or more
    bool fingerprintMeta = true;
    // The processing resolution: 0 = the video's; one of them 0 = the other's aspect ratio;
    // a value above the video's size is clamped to it, one below kMinTrackerSide raised to it.
    guint trackerWidth = 0;
    guint trackerHeight = 0;
    // Targets tracked at once; commands and seeds beyond it are refused with a warning (each
    // target costs its histograms and search buffers: ~0.6 MB at 640x480 RGB).
    guint maxTargets = kDefaultMaxTargets;
};

// The id of the table's first property (roi, target-count and qos come before it: the element
// handles them itself).
inline constexpr guint kFirstPropertyRow = 4;

// Every property that maps to a Settings field, in the order gst-inspect-1.0 lists them.
const PropertyTable<Settings> &propertyTable();

} // namespace chtgst
