// SPDX-License-Identifier: LGPL-2.1-or-later
// Many targets tracked at once on a thread pool (paper section 8.3), each with a stable id.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "colorhisttrack/threadpool.h"
#include "colorhisttrack/tracker.h"

namespace cht
{

// Why a target was dropped (TargetEvent::Dropped).
enum class DropReason {
    None,
    LostTooLong, // lost for more than TrackerParams::maxLostFrames frames in a row
    OutsideFrame, // its box no longer fits the frame (after a resolution change)
};
// "lost-too-long", "outside-frame" ("" for None): the reason's name in messages.
const char *dropReasonName(DropReason reason);

// Why a target was lost (TargetEvent::Lost).
enum class LostReason {
    None,
    LowConfidence, // its confidence stayed under TrackerParams::lostThreshold (hidden, changed)
    LeftView, // it left through the frame's edge (TrackerParams::borderExit, the exit test)
    Excluded, // another target more confident holds its place (TrackerParams::exclusionIou)
};
// "low-confidence", "left-view", "excluded" ("" for None): the reason's name in messages.
const char *lostReasonName(LostReason reason);

// One target's outcome in one frame. Every change of a target's life (lost, reacquired,
// dropped) comes as `event`; a dropped target is reported once and is gone afterwards.
struct TargetReport {
    std::uint32_t id = 0;
    Box box;
    double confidence = 0.0;
    double merit = 0.0;
    int lostFrames = 0;
    TargetState state = TargetState::Tracking;
    TargetEvent event = TargetEvent::None;
    DropReason dropReason = DropReason::None; // with event == TargetEvent::Dropped
    LostReason lostReason = LostReason::None; // with event == TargetEvent::Lost
    bool ok = true; // false: this target's update failed (see error); the others went on
    std::string error; // why it failed, or why it was dropped
    // The time budget ran out before this target's turn: it was not searched this frame and
    // reports its last box, confidence and state again. It is first in line next frame.
    bool skipped = false;
};

// What the last update() did under the time budget (MultiTracker::setTimeBudget).
struct FrameBudget {
    std::size_t updated = 0; // targets reported current: searched, relearned or just started
    std::size_t skipped = 0; // targets the budget left as they were (TargetReport::skipped)
    std::chrono::nanoseconds spent{0}; // from the start of update() to its end
    bool cut() const { return skipped > 0; }
};

class MultiTracker
{
public:
    // Where update() reads the time; steady_clock::now by default. A test injects a fake one
    // (called from the pool's threads: it must be thread-safe, or the pool one thread).
    using Clock = std::function<std::chrono::steady_clock::time_point()>;

    explicit MultiTracker(const TrackerParams &params = {}, unsigned threads = 0);

    // New parameters apply to every target from the next frame on: each relearns its model at
    // its current box.
    void setParams(const TrackerParams &params);
    const TrackerParams &params() const { return params_; }
    void setThreads(unsigned threads);
    unsigned threads() const { return pool_->size(); }

    // Starts target `id` at `box` on `image` (learns its model now; the next update() reports
    // it where it is without searching this frame again). Fails with the tracker's status, for
    // example for a box outside the image.
    Status add(std::uint32_t id, const ImageView &image, const Box &box);
    bool remove(std::uint32_t id);
    void clear();
    std::size_t size() const { return targets_.size(); }
    bool contains(std::uint32_t id) const;
    // Current boxes, in id order.
    std::vector<std::pair<std::uint32_t, Box>> boxes() const;
    const Tracker *find(std::uint32_t id) const;

    // Boxes are scaled to a new frame size; every model is relearned on the next frame.
    void rescale(int oldWidth, int oldHeight, int newWidth, int newHeight);
    // Every model is relearned on the next frame at the target's current box.
    void relearnAll();

    // Time budget per update() (0 = none, the default). Targets are taken in round-robin order
    // (those skipped last time first, then the others, each by how long ago it was searched);
    // once `budget` has passed since update() began, the targets not yet started are skipped
    // (TargetReport::skipped) and are first in line next frame, so none starves. A target
    // already started finishes, so a frame may overrun by about one target's search per
    // thread; the first target in line is always searched, so every frame makes progress.
    void setTimeBudget(std::chrono::microseconds budget);
    std::chrono::microseconds timeBudget() const { return budget_; }
    void setClock(Clock clock);
    // The last update()'s count of updated and skipped targets, and its duration.
    const FrameBudget &lastFrame() const { return lastFrame_; }

    // Tracks every target in `image`, in parallel. Reports come in id order. Targets lost for
    // longer than params().maxLostFrames, or whose box no longer fits the frame, are removed
    // and reported once with TargetEvent::Dropped.
    std::vector<TargetReport> update(const ImageView &image);

private:
    struct Target {
        std::uint32_t id;
        Tracker tracker;
        Box pendingBox; // where to relearn when needsInit
        bool needsInit = false;
        bool fresh = false; // started this frame: reported as it is, not searched again
        // Place in the round-robin queue: smaller goes first. A searched target gets a new,
        // larger ticket; a skipped one keeps its own and so leads the next frame.
        std::uint64_t ticket = 0;
        TargetReport last; // what it reported last, repeated when the budget skips it
    };

    TrackerParams paramsFor(std::uint32_t id) const;
    // Quantises the whole frame once when the targets' own regions would add up to more
    // pixels than it has (many targets); false when each should quantise its own.
    bool makeFrameMap(const ImageView &image);
    // params().exclusionIou: of two tracked targets on one place the less confident is lost.
    // `started`: the targets that started or relearned this frame (never lost by it).
    void exclude(std::vector<TargetReport> &reports, const std::vector<bool> &started);
    // One target's work for one frame (search, relearn, or the report of a fresh start).
    void track(Target &t, const ImageView &image, TargetReport &r) const;

    TrackerParams params_;
    std::unique_ptr<ThreadPool> pool_;
    std::vector<std::unique_ptr<Target>> targets_; // sorted by id
    std::chrono::microseconds budget_{0};
    Clock clock_ = [] { return std::chrono::steady_clock::now(); };
    std::uint64_t nextTicket_ = 0;
    FrameBudget lastFrame_;
    std::unique_ptr<ColorQuantizer> quantizer_; // for the frame map, of params_ and the format
    FrameIndexMap frameMap_;
};

} // namespace cht
