// SPDX-License-Identifier: LGPL-2.1-or-later
// Live sources: QoS by default, the time budget and its message.
#include "chtlive.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "chtdebug.h"

#define GST_CAT_DEFAULT cht_debug

namespace chtgst
{

void LiveGuard::reset()
{
    checked_ = false;
    live_ = false;
    lastPosted_ = GST_CLOCK_TIME_NONE;
    cutSinceLast_ = 0;
    cutTotal_ = 0;
}

bool LiveGuard::onBuffer(GstBaseTransform *trans)
{
    if (checked_)
        return live_;
    initDebugCategory();
    checked_ = true;
    GstQuery *query = gst_query_new_latency();
    gboolean live = FALSE;
    GstClockTime minLatency = 0, maxLatency = GST_CLOCK_TIME_NONE;
    if (gst_pad_peer_query(GST_BASE_TRANSFORM_SINK_PAD(trans), query))
        gst_query_parse_latency(query, &live, &minLatency, &maxLatency);
    gst_query_unref(query);
    live_ = live != FALSE;
    if (userSetsQos()) {
        GST_INFO_OBJECT(trans, "upstream is %slive; qos=%s as set by the user", live ? "" : "not ",
            gst_base_transform_is_qos_enabled(trans) ? "true" : "false");
    } else {
        gst_base_transform_set_qos_enabled(trans, live);
        GST_INFO_OBJECT(trans,
            "upstream is %slive (latency %" GST_TIME_FORMAT "): qos %s (the `qos` property "
            "overrides this)",
            live ? "" : "not ", GST_TIME_ARGS(minLatency), live ? "on" : "off");
    }
    return live_;
}

GstMessage *LiveGuard::budgetMessage(GstObject *source, const cht::FrameBudget &frame,
    double budgetMs, GstClockTime timestamp, GstClockTime runningTime)
{
    if (!frame.cut())
        return nullptr;
    ++cutSinceLast_;
    ++cutTotal_;
    bool post;
    if (!GST_CLOCK_TIME_IS_VALID(runningTime))
        post = cutTotal_ == 1 || cutSinceLast_ >= 30;
    else
        post = !GST_CLOCK_TIME_IS_VALID(lastPosted_) || runningTime < lastPosted_
            || runningTime - lastPosted_ >= GST_SECOND;
    if (!post)
        return nullptr;
    if (GST_CLOCK_TIME_IS_VALID(runningTime))
        lastPosted_ = runningTime;
    const double spentMs = std::chrono::duration<double, std::milli>(frame.spent).count();
    GstStructure *s = gst_structure_new(kBudgetMessageName, "budget", G_TYPE_DOUBLE, budgetMs,
        "spent", G_TYPE_DOUBLE, spentMs, "updated", G_TYPE_UINT, static_cast<guint>(frame.updated),
        "skipped", G_TYPE_UINT, static_cast<guint>(frame.skipped), "frames-cut", G_TYPE_UINT,
        cutSinceLast_, "total-frames-cut", G_TYPE_UINT64, cutTotal_, "timestamp", G_TYPE_UINT64,
        timestamp, "running-time", G_TYPE_UINT64, runningTime, nullptr);
    cutSinceLast_ = 0;
    return gst_message_new_element(source, s);
}

void applyTimeBudget(cht::MultiTracker &tracker, double budgetMs)
{
    const auto budget = std::chrono::microseconds(
        budgetMs > 0.0 ? std::max<long long>(1, std::llround(budgetMs * 1000.0)) : 0);
    if (tracker.timeBudget() != budget)
        tracker.setTimeBudget(budget);
}

} // namespace chtgst
