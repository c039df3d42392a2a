// SPDX-License-Identifier: LGPL-2.1-or-later
// Multi-target tracking: one Tracker per target, run in parallel.
#include "colorhisttrack/multitracker.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

namespace cht
{

const char *lostReasonName(LostReason reason)
{
    switch (reason) {
    case LostReason::LowConfidence:
        return "low-confidence";
    case LostReason::LeftView:
        return "left-view";
    case LostReason::Excluded:
        return "excluded";
    case LostReason::None:
        break;
    }
    return "";
}

const char *dropReasonName(DropReason reason)
{
    switch (reason) {
    case DropReason::LostTooLong:
        return "lost-too-long";
    case DropReason::OutsideFrame:
        return "outside-frame";
    case DropReason::None:
        break;
    }
    return "";
}

TrackerParams MultiTracker::paramsFor(std::uint32_t id) const
{
    // Each target's particles draw from their own stream: the same seed and id give the same
    // result whatever the other targets and the thread count.
    TrackerParams p = params_;
    p.particle.seed = params_.particle.seed ^ (id * 0x9E3779B1u);
    return p;
}

MultiTracker::MultiTracker(const TrackerParams &params, unsigned threads)
    : params_(params)
    , pool_(std::make_unique<ThreadPool>(threads))
{
}

void MultiTracker::setParams(const TrackerParams &params)
{
    const bool relearn = paramsNeedRelearn(params_, params);
    params_ = params;
    for (auto &t : targets_) {
        t->tracker.setParams(paramsFor(t->id));
        if (relearn && !t->needsInit) {
            t->pendingBox = t->tracker.box();
            t->needsInit = true;
        }
    }
}

void MultiTracker::setThreads(unsigned threads)
{
    if (threads == 0)
        threads = std::max(1u, std::thread::hardware_concurrency());
    if (threads != pool_->size())
        pool_ = std::make_unique<ThreadPool>(threads);
}

Status MultiTracker::add(std::uint32_t id, const ImageView &image, const Box &box)
{
    auto target
        = std::make_unique<Target>(Target{id, Tracker(paramsFor(id)), {}, false, true, 0, {}});
    if (Status s = target->tracker.init(image, box); !s)
        return s;
    target->ticket = nextTicket_++; // last in the round-robin queue
    remove(id);
    const auto pos = std::lower_bound(targets_.begin(), targets_.end(), id,
        [](const auto &t, std::uint32_t v) { return t->id < v; });
    targets_.insert(pos, std::move(target));
    return Status::ok();
}

bool MultiTracker::remove(std::uint32_t id)
{
    const auto it = std::find_if(
        targets_.begin(), targets_.end(), [id](const auto &t) { return t->id == id; });
    if (it == targets_.end())
        return false;
    targets_.erase(it);
    return true;
}

void MultiTracker::clear()
{
    targets_.clear();
}

bool MultiTracker::contains(std::uint32_t id) const
{
    return find(id) != nullptr;
}

const Tracker *MultiTracker::find(std::uint32_t id) const
{
    for (const auto &t : targets_)
        if (t->id == id)
            return &t->tracker;
    return nullptr;
}

std::vector<std::pair<std::uint32_t, Box>> MultiTracker::boxes() const
{
    std::vector<std::pair<std::uint32_t, Box>> out;
    for (const auto &t : targets_)
        out.emplace_back(t->id, t->needsInit ? t->pendingBox : t->tracker.box());
    return out;
}

void MultiTracker::rescale(int oldWidth, int oldHeight, int newWidth, int newHeight)
{
    const double sx = static_cast<double>(newWidth) / oldWidth;
    const double sy = static_cast<double>(newHeight) / oldHeight;
    for (auto &t : targets_) {
        const Box b = t->needsInit ? t->pendingBox : t->tracker.box();
        const int x0 = static_cast<int>(std::lround(b.x * sx));
        const int y0 = static_cast<int>(std::lround(b.y * sy));
        const int x1 = static_cast<int>(std::lround((b.x + b.width) * sx));
        const int y1 = static_cast<int>(std::lround((b.y + b.height) * sy));
        t->pendingBox = Box{x0, y0, std::max(1, x1 - x0), std::max(1, y1 - y0)};
        t->needsInit = true;
    }
}

void MultiTracker::relearnAll()
{
    for (auto &t : targets_) {
        if (!t->needsInit)
            t->pendingBox = t->tracker.box();
        t->needsInit = true;
    }
}

void MultiTracker::setTimeBudget(std::chrono::microseconds budget)
{
    budget_ = std::max(std::chrono::microseconds{0}, budget);
}

void MultiTracker::setClock(Clock clock)
{
    clock_ = clock ? std::move(clock) : Clock([] { return std::chrono::steady_clock::now(); });
}

void MultiTracker::track(Target &t, const ImageView &image, TargetReport &r) const
{
    r.id = t.id;
    if (t.fresh) {
        t.fresh = false;
        r.box = t.tracker.box();
        r.confidence = 1.0;
        r.merit = fixedToDouble(t.tracker.model().selfMerit);
        return;
    }
    if (t.needsInit) {
        Status s = t.tracker.init(image, t.pendingBox);
        if (!s) {
            // Its box does not fit this frame (after a resolution change): it cannot be
            // tracked any more and is dropped, reported once.
            r.event = TargetEvent::Dropped;
            r.dropReason = DropReason::OutsideFrame;
            r.error = s.message();
            r.box = t.pendingBox;
            return;
        }
        t.needsInit = false;
        r.box = t.tracker.box();
        r.confidence = 1.0;
        r.merit = fixedToDouble(t.tracker.model().selfMerit);
        r.state = t.tracker.state();
        return;
    }
    TrackResult result;
    Status s = t.tracker.update(image, &result);
    if (!s) {
        r.ok = false;
        r.error = s.message();
        r.box = t.tracker.box();
        return;
    }
    r.box = result.box;
    r.confidence = result.confidence;
    r.merit = result.merit;
    r.state = result.state;
    r.event = result.event;
    if (r.event == TargetEvent::Lost)
        r.lostReason = result.outOfView ? LostReason::LeftView : LostReason::LowConfidence;
    r.lostFrames = result.lostFrames;
    const int maxLost = params_.maxLostFrames;
    if (result.state == TargetState::Lost && maxLost > 0 && result.lostFrames > maxLost) {
        r.event = TargetEvent::Dropped;
        r.dropReason = DropReason::LostTooLong;
        r.error = "lost for " + std::to_string(result.lostFrames) + " frames";
    }
}

bool MultiTracker::makeFrameMap(const ImageView &image)
{
    if (targets_.size() < 2)
        return false;
    // The pixels each target would quantise: its search area of radius m and its ring.
    const int reach = std::max(params_.searchRadius, params_.effectiveBorder());
    const Box bounds = image.bounds();
    long long own = 0;
    for (const auto &t : targets_)
        if (!t->needsInit && !t->fresh)
            own += intersect(expand(t->tracker.box(), reach), bounds).area();
    if (own <= bounds.area())
        return false;
    if (!quantizer_ || quantizer_->format() != image.format
        || quantizer_->colorBits() != params_.colorBits
        || quantizer_->space() != params_.colorSpace) {
        quantizer_.reset();
        if (!ColorQuantizer::validate(image.format, params_.colorBits, params_.colorSpace))
            return false; // each tracker reports the problem itself
        quantizer_
            = std::make_unique<ColorQuantizer>(image.format, params_.colorBits, params_.colorSpace);
    }
    frameMap_.make(image, *quantizer_);
    return true;
}

void MultiTracker::exclude(std::vector<TargetReport> &reports, const std::vector<bool> &started)
{
    // Most confident first: each target keeps its place unless a more confident one already
    // holds it. Ties: the smaller id (older target) keeps it.
    std::vector<std::size_t> order;
    for (std::size_t i = 0; i < reports.size(); ++i)
        if (reports[i].ok && reports[i].state == TargetState::Tracking && !reports[i].skipped
            && reports[i].event != TargetEvent::Dropped)
            order.push_back(i);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        return reports[a].confidence > reports[b].confidence;
    });
    std::vector<std::size_t> kept;
    for (std::size_t i : order) {
        const bool taken = std::any_of(kept.begin(), kept.end(), [&](std::size_t k) {
            return overlap(reports[k].box, reports[i].box) >= params_.exclusionIou;
        });
        if (!taken) {
            kept.push_back(i);
            continue;
        }
        Target &t = *targets_[i];
        if (started[i])
            continue; // a start (or relearn) this frame is the user's word: it stays
        t.tracker.markLost();
        TargetReport &r = reports[i];
        r.event = r.event == TargetEvent::Reacquired ? TargetEvent::None : TargetEvent::Lost;
        r.lostReason = r.event == TargetEvent::Lost ? LostReason::Excluded : LostReason::None;
        r.state = TargetState::Lost;
        r.box = t.tracker.box();
        r.lostFrames = t.tracker.lostFrames();
        t.last = r;
    }
}

std::vector<TargetReport> MultiTracker::update(const ImageView &image)
{
    const auto start = clock_();
    std::vector<TargetReport> reports(targets_.size());
    // Round-robin order by ticket; targets_ (and so the reports) stay in id order.
    std::vector<std::size_t> order(targets_.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(),
        [this](std::size_t a, std::size_t b) { return targets_[a]->ticket < targets_[b]->ticket; });
    const bool budgeted = budget_.count() > 0;
    std::vector<bool> started(targets_.size());
    for (std::size_t i = 0; i < targets_.size(); ++i)
        started[i] = targets_[i]->fresh || targets_[i]->needsInit;
    // One target: the pool splits its search instead (the same result, sooner).
    const bool lendPool = targets_.size() == 1 && pool_->size() > 1;
    auto step = [&](std::size_t k) {
        Target &t = *targets_[order[k]];
        TargetReport &r = reports[order[k]];
        // The pool hands out k in increasing order, so the targets skipped are (nearly) the
        // tail of the queue. A fresh target costs nothing and is never skipped; the first in
        // line always runs.
        if (budgeted && !t.fresh && k > 0 && clock_() - start >= budget_) {
            r = t.last;
            r.id = t.id;
            r.box = t.needsInit ? t.pendingBox : t.tracker.box();
            r.state = t.tracker.state();
            r.lostFrames = t.tracker.lostFrames();
            r.event = TargetEvent::None;
            r.dropReason = DropReason::None;
            r.ok = true;
            r.error.clear();
            r.skipped = true;
            return;
        }
        track(t, image, r);
        t.last = r;
    };
    if (lendPool) {
        targets_[0]->tracker.setSearchPool(pool_.get());
        step(0);
        targets_[0]->tracker.setSearchPool(nullptr);
    } else {
        const bool shared = makeFrameMap(image);
        if (shared)
            for (auto &t : targets_)
                t->tracker.setFrameMap(&frameMap_);
        pool_->parallelFor(order.size(), step);
        if (shared)
            for (auto &t : targets_)
                t->tracker.setFrameMap(nullptr);
    }
    if (params_.exclusionIou > 0.0)
        exclude(reports, started);
    FrameBudget frame;
    for (std::size_t i : order) {
        if (reports[i].skipped) {
            ++frame.skipped;
        } else {
            ++frame.updated;
            targets_[i]->ticket = nextTicket_++; // to the back, in the order they ran
        }
    }
    for (const TargetReport &r : reports)
        if (r.event == TargetEvent::Dropped)
            remove(r.id);
    frame.spent = std::chrono::duration_cast<std::chrono::nanoseconds>(clock_() - start);
    lastFrame_ = frame;
    return reports;
}

} // namespace cht
