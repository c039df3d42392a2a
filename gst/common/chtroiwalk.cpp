// SPDX-License-Identifier: LGPL-2.1-or-later
// The shared ROI-meta walk.
#include "chtroiwalk.h"

#include <algorithm>
#include <climits>
#include <tuple>

namespace chtgst
{

namespace
{
// ROI meta is unsigned and comes from any upstream element: a start beyond INT_MAX is INT_MAX
// (far off the frame, not a negative coordinate), and the extent is cut so that start + extent
// still fits an int, which every box computation after the walk relies on.
std::pair<int, int> span(guint start, guint extent)
{
    const guint s = std::min<guint>(start, INT_MAX);
    const guint e = std::min<guint>(extent, INT_MAX - s);
    return {static_cast<int>(s), static_cast<int>(e)};
}
} // namespace

std::vector<RoiEntry> roisOf(GstBuffer *buffer, GQuark type)
{
    std::vector<RoiEntry> out;
    gpointer state = nullptr;
    GstMeta *meta;
    while ((meta = gst_buffer_iterate_meta_filtered(
                buffer, &state, GST_VIDEO_REGION_OF_INTEREST_META_API_TYPE))) {
        auto *roi = reinterpret_cast<GstVideoRegionOfInterestMeta *>(meta);
        if (type && roi->roi_type != type)
            continue;
        double confidence = -1.0;
        if (GstStructure *p = gst_video_region_of_interest_meta_get_param(roi, kRoiParamName))
            gst_structure_get_double(p, "confidence", &confidence);
        const auto [x, width] = span(roi->x, roi->w);
        const auto [y, height] = span(roi->y, roi->h);
        out.push_back(
            RoiEntry{roi, roi->id, roi->roi_type, cht::Box{x, y, width, height}, confidence});
    }
    return out;
}

std::string classLabelOf(const GstVideoRegionOfInterestMeta *roi)
{
    for (const GList *l = roi->params; l; l = l->next) {
        const char *label
            = gst_structure_get_string(static_cast<const GstStructure *>(l->data), "label");
        if (label && *label)
            return label;
    }
    const char *type = g_quark_to_string(roi->roi_type);
    return type ? type : "";
}

std::vector<std::pair<std::uint32_t, std::size_t>> matchBoxes(
    const std::vector<std::pair<std::uint32_t, cht::Box>> &targets,
    const std::vector<cht::Box> &detections, double minIou)
{
    struct Pair {
        double iou;
        std::uint32_t id;
        std::size_t target, detection;
    };
    std::vector<Pair> pairs;
    for (std::size_t t = 0; t < targets.size(); ++t)
        for (std::size_t d = 0; d < detections.size(); ++d)
            if (const double v = cht::overlap(targets[t].second, detections[d]);
                v >= minIou && v > 0.0)
                pairs.push_back(Pair{v, targets[t].first, t, d});
    std::sort(pairs.begin(), pairs.end(), [](const Pair &a, const Pair &b) {
        return std::make_tuple(-a.iou, a.id, a.detection)
            < std::make_tuple(-b.iou, b.id, b.detection);
    });
    std::vector<bool> targetTaken(targets.size()), detectionTaken(detections.size());
    std::vector<std::pair<std::uint32_t, std::size_t>> out;
    for (const Pair &p : pairs) {
        if (targetTaken[p.target] || detectionTaken[p.detection])
            continue;
        targetTaken[p.target] = detectionTaken[p.detection] = true;
        out.emplace_back(p.id, p.detection);
    }
    std::sort(out.begin(), out.end());
    return out;
}

} // namespace chtgst
