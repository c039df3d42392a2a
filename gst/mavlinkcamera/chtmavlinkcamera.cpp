// SPDX-License-Identifier: LGPL-2.1-or-later
// The camera's state machines: track command, ground stations, status schedule (see
// chtmavlinkcamera.h).

#include "chtmavlinkcamera.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace chtmavlink
{

bool Endpoint::sameAddress(const Endpoint &o) const
{
    return length == o.length && std::memcmp(address.data(), o.address.data(), length) == 0;
}

bool TrackState::begin(std::uint32_t requestId, std::uint16_t command, const Endpoint &sender,
    const NormalBox &box, std::uint8_t mode, TimePoint now)
{
    if (request_)
        return false;
    Request r;
    r.requestId = requestId;
    r.command = command;
    r.sender = sender;
    r.deadline = now + timeout_;
    r.mode = mode;
    r.box = box;
    request_ = r;
    return true;
}

void TrackState::cancel(std::uint32_t requestId)
{
    if (request_ && request_->requestId == requestId)
        request_.reset();
}

void TrackState::abandon(std::uint32_t requestId)
{
    abandoned_.push_back(requestId);
    if (abandoned_.size() > 16)
        abandoned_.erase(abandoned_.begin());
}

std::uint32_t TrackState::answer(std::uint32_t requestId, Outcome outcome, std::uint32_t id)
{
    if (!request_ || request_->requestId != requestId || request_->answer) {
        const auto it = std::find(abandoned_.begin(), abandoned_.end(), requestId);
        if (it == abandoned_.end())
            return 0; // not ours
        abandoned_.erase(it);
        return outcome == Outcome::Started ? id : 0;
    }
    if (outcome != Outcome::Started) {
        request_->answer = outcome == Outcome::Refused ? Result::Denied : Result::Failed;
        return 0;
    }
    const std::uint32_t replaced = phase_ != Phase::Idle ? id_ : 0;
    phase_ = Phase::Tracking;
    id_ = id;
    mode_ = request_->mode;
    box_ = request_->box;
    request_->answer = Result::Accepted;
    return replaced;
}

std::optional<TrackState::Finished> TrackState::finish(TimePoint now)
{
    if (!request_)
        return std::nullopt;
    Finished f{request_->requestId, request_->command, request_->sender, Result::Failed};
    if (request_->answer) {
        f.result = *request_->answer;
    } else if (now >= request_->deadline) {
        f.result = request_->framesSince > 0 ? Result::Failed : Result::TemporarilyRejected;
        abandon(request_->requestId);
    } else {
        return std::nullopt;
    }
    request_.reset();
    return f;
}

void TrackState::frame(const std::optional<NormalBox> &ours)
{
    if (request_)
        ++request_->framesSince;
    if (phase_ == Phase::Idle)
        return;
    if (ours) {
        phase_ = Phase::Tracking;
        box_ = *ours;
    } else {
        phase_ = Phase::Lost;
    }
}

std::uint32_t TrackState::stop(std::optional<Finished> &dropped)
{
    dropped.reset();
    if (request_) {
        dropped = Finished{request_->requestId, request_->command, request_->sender,
            request_->answer.value_or(Result::Failed)};
        // Answered but not acked yet: its target started and is ours to remove; else it is
        // removed when colorhisttrack reports it.
        if (!request_->answer)
            abandon(request_->requestId);
        request_.reset();
    }
    const std::uint32_t id = phase_ != Phase::Idle ? id_ : 0;
    phase_ = Phase::Idle;
    mode_ = kTrackingModeNone;
    id_ = 0;
    return id;
}

std::optional<TimePoint> TrackState::deadline() const
{
    if (!request_ || request_->answer)
        return std::nullopt;
    return request_->deadline;
}

CameraTrackingImageStatus TrackState::status() const
{
    CameraTrackingImageStatus s;
    const float nan = std::nanf("");
    s.pointX = s.pointY = s.radius = nan;
    s.recTopX = s.recTopY = s.recBottomX = s.recBottomY = nan;
    if (phase_ == Phase::Idle)
        return s;
    s.trackingStatus = phase_ == Phase::Lost ? kTrackingCoasting : kTrackingActive;
    s.trackingMode = mode_;
    s.targetData = kTargetDataInStatus;
    s.recTopX = static_cast<float>(box_.x0);
    s.recTopY = static_cast<float>(box_.y0);
    s.recBottomX = static_cast<float>(box_.x1);
    s.recBottomY = static_cast<float>(box_.y1);
    if (mode_ == kTrackingModePoint) {
        s.pointX = static_cast<float>((box_.x0 + box_.x1) / 2);
        s.pointY = static_cast<float>((box_.y0 + box_.y1) / 2);
        s.radius = static_cast<float>((box_.x1 - box_.x0) / 2);
    }
    return s;
}

bool PeerTable::heard(const Endpoint &e, TimePoint now)
{
    for (Peer &p : peers_)
        if (p.endpoint.sameAddress(e)) {
            p.endpoint = e;
            p.lastHeard = now;
            return false;
        }
    if (peers_.size() >= max_ && !peers_.empty())
        peers_.erase(std::min_element(peers_.begin(), peers_.end(),
            [](const Peer &a, const Peer &b) { return a.lastHeard < b.lastHeard; }));
    if (max_ > 0)
        peers_.push_back(Peer{e, now});
    return true;
}

std::vector<Endpoint> PeerTable::forgetSilent(TimePoint now)
{
    std::vector<Endpoint> gone;
    for (auto it = peers_.begin(); it != peers_.end();) {
        if (now - it->lastHeard > timeout_) {
            gone.push_back(it->endpoint);
            it = peers_.erase(it);
        } else {
            ++it;
        }
    }
    return gone;
}

bool StatusSchedule::step(TimePoint now, double rate, bool tracking, bool idleRequested)
{
    const auto period = std::chrono::nanoseconds(periodNanoseconds(rate, maxRate_, maxPeriodNs_));
    const bool streaming = rate > 0 && (tracking || idleRequested);
    const TimePoint due = last_ + period;
    const bool ended = wasTracking_ && !tracking && rate > 0;
    wasTracking_ = tracking;
    const bool send = (streaming && now >= due) || ended;
    if (send)
        // Keep the average rate: the next one is due a period after this one was due.
        last_ = (streaming && now >= due && now - due < period) ? due : now;
    next_ = streaming ? std::optional<TimePoint>(last_ + period) : std::nullopt;
    return send;
}

} // namespace chtmavlink
