// SPDX-License-Identifier: LGPL-2.1-or-later
// The one box transform of both metas (not installed): a copy keeps the box, a scale rescales it
// by the two frame sizes, anything else (a crop, a matrix) or a frame without size drops the
// meta. The tracking and the fingerprint meta of a target stay equal because they share it.
#pragma once

#include <gst/video/video.h>

#include <algorithm>
#include <cmath>

namespace
{

// Transforms the box (x, y, w, h) for a meta transform of `type` with `data`; false: drop the
// meta.
inline bool chtTransformBox(GQuark type, gpointer data, gint &x, gint &y, gint &w, gint &h)
{
    if (GST_META_TRANSFORM_IS_COPY(type))
        return true; // whole and region copies keep the box: a region copy of a video is bytes
    if (!GST_VIDEO_META_TRANSFORM_IS_SCALE(type))
        return false; // unknown transform: drop the meta rather than carry a wrong box
    const auto *trans = static_cast<const GstVideoMetaTransform *>(data);
    const gint inW = GST_VIDEO_INFO_WIDTH(trans->in_info);
    const gint inH = GST_VIDEO_INFO_HEIGHT(trans->in_info);
    if (inW <= 0 || inH <= 0)
        return false;
    const double sx = double(GST_VIDEO_INFO_WIDTH(trans->out_info)) / inW;
    const double sy = double(GST_VIDEO_INFO_HEIGHT(trans->out_info)) / inH;
    x = static_cast<gint>(std::lround(x * sx));
    y = static_cast<gint>(std::lround(y * sy));
    w = std::max(1, static_cast<gint>(std::lround(w * sx)));
    h = std::max(1, static_cast<gint>(std::lround(h * sy)));
    return true;
}

} // namespace
