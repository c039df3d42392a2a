// SPDX-License-Identifier: LGPL-2.1-or-later
// colorhisttrack staying live: QoS turned on for a live upstream (unless the user set `qos`),
// the time budget handed to the core, and the budget's rate-limited bus message.
#pragma once

#include <gst/base/gstbasetransform.h>
#include <gst/gst.h>

#include <atomic>

#include "colorhisttrack/multitracker.h"

namespace chtgst
{

// The name of the element message posted when the time budget cut a frame's work.
inline constexpr const char *kBudgetMessageName = "colorhisttrack-budget";

class LiveGuard
{
public:
    // The user set the `qos` property (notify::qos): from then on it is theirs, the element
    // never changes it. Any thread; kept across streams.
    void userSetQos() { userQos_.store(true); }
    bool userSetsQos() const { return userQos_.load(); }

    // A new stream: live or not is asked again at its first buffer; no budget message yet.
    void reset();

    // Before each buffer is tracked. At a stream's first buffer asks upstream (latency query)
    // whether it is live and, unless the user set `qos`, turns basetransform's QoS on for a
    // live upstream and off for another: a sink that sends QoS events then makes basetransform
    // drop the frames that would come too late before they are tracked, posting a QoS
    // message for each. Returns whether upstream is live (false when it does not answer).
    bool onBuffer(GstBaseTransform *trans);

    // After tracking a frame. When the budget cut the frame's work (some targets skipped),
    // returns the colorhisttrack-budget message for the bus: at the first cut frame of a
    // stream, then at most one per second of running time (every 30th cut frame without a
    // running time), counting the cut frames in between. nullptr otherwise.
    //   budget (double, ms), spent (double, ms: this frame), updated (uint), skipped (uint),
    //   frames-cut (uint: cut frames since the last message, this one included),
    //   total-frames-cut (guint64), timestamp, running-time (guint64)
    GstMessage *budgetMessage(GstObject *source, const cht::FrameBudget &frame, double budgetMs,
        GstClockTime timestamp, GstClockTime runningTime);

private:
    std::atomic<bool> userQos_{false};
    // Streaming thread only:
    bool checked_ = false;
    bool live_ = false;
    GstClockTime lastPosted_ = GST_CLOCK_TIME_NONE;
    guint cutSinceLast_ = 0;
    guint64 cutTotal_ = 0;
};

// The time-budget property in milliseconds as the core's budget (0 or less: none).
void applyTimeBudget(cht::MultiTracker &tracker, double budgetMs);

} // namespace chtgst
