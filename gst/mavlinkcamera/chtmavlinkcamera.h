// SPDX-License-Identifier: LGPL-2.1-or-later
// The camera's state machines, without GStreamer, sockets or a clock of their own (time is
// passed in, so tests use a fake one): the track command in flight and the target it became,
// the ground stations being served, and when a tracking status is due.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <optional>
#include <vector>

#include "chtmavlink.h"

namespace chtmavlink
{

using TimePoint = std::chrono::steady_clock::time_point;

// Where a frame came from and where its answer goes: a socket address as bytes (length 0:
// the serial line), the MAVLink version it spoke and its ids.
struct Endpoint {
    std::array<std::uint8_t, 128> address{};
    std::uint32_t length = 0;
    int version = 2;
    std::uint8_t systemId = 0, componentId = 0;
    bool sameAddress(const Endpoint &o) const;
};

// A box in fractions 0..1 of the frame.
struct NormalBox {
    double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

// What colorhisttrack made of an add (chtcommand.h's GstChtCommandOutcome).
enum class Outcome { Started, Refused, Failed };

// The track command in flight (at most one: a burst cannot queue targets) and the target it
// became. colorhisttrack answers each add by its request id; only a target it says it started
// for our request is ours, and the old one goes only once the new one runs.
class TrackState
{
public:
    enum class Phase { Idle, Tracking, Lost };
    struct Finished {
        std::uint32_t requestId = 0;
        std::uint16_t command = 0;
        Endpoint sender;
        Result result = Result::Failed;
    };

    explicit TrackState(std::chrono::milliseconds timeout = std::chrono::milliseconds(1500))
        : timeout_(timeout)
    {
    }
    // A track command for `box`: false while another waits for its answer.
    bool begin(std::uint32_t requestId, std::uint16_t command, const Endpoint &sender,
        const NormalBox &box, std::uint8_t mode, TimePoint now);
    // The add could not be sent: forget the request.
    void cancel(std::uint32_t requestId);
    // colorhisttrack's answer to request `requestId`; returns a target to remove (the one
    // replaced, or one started for a request answered without it already), else 0.
    std::uint32_t answer(std::uint32_t requestId, Outcome outcome, std::uint32_t id);
    // The request to ack now: answered, or past its deadline (FAILED when frames came and no
    // answer did, TEMPORARILY_REJECTED when no frame came; its target, should it start
    // later, is removed then).
    std::optional<Finished> finish(TimePoint now);
    // Each frame: where our target is on it (nullopt: absent, it is lost).
    void frame(const std::optional<NormalBox> &ours);
    // Stops our target: returns its id (0: none) and the request dropped on the way.
    std::uint32_t stop(std::optional<Finished> &dropped);

    Phase phase() const { return phase_; }
    std::uint32_t targetId() const { return id_; }
    bool busy() const { return request_.has_value(); }
    std::optional<TimePoint> deadline() const;
    // The status a ground station gets now (IDLE with NaN boxes when nothing is tracked).
    CameraTrackingImageStatus status() const;

private:
    struct Request {
        std::uint32_t requestId = 0;
        std::uint16_t command = 0;
        Endpoint sender;
        TimePoint deadline;
        std::uint8_t mode = kTrackingModeNone;
        NormalBox box;
        std::optional<Result> answer;
        unsigned framesSince = 0;
    };
    void abandon(std::uint32_t requestId);

    std::chrono::milliseconds timeout_;
    Phase phase_ = Phase::Idle;
    std::uint8_t mode_ = kTrackingModeNone;
    std::uint32_t id_ = 0;
    NormalBox box_;
    std::optional<Request> request_;
    std::vector<std::uint32_t> abandoned_; // the last 16 request ids answered without them
};

// The ground stations being served: each one heard from in the last `timeout`, at most `max`
// (a new one replaces the one silent longest).
class PeerTable
{
public:
    struct Peer {
        Endpoint endpoint;
        TimePoint lastHeard;
    };
    PeerTable(std::size_t max, std::chrono::seconds timeout)
        : max_(max)
        , timeout_(timeout)
    {
    }
    // Returns true when `e` is new (false: an old one heard again).
    bool heard(const Endpoint &e, TimePoint now);
    // Drops the silent ones; returns them.
    std::vector<Endpoint> forgetSilent(TimePoint now);
    const std::vector<Peer> &peers() const { return peers_; }

private:
    std::size_t max_;
    std::chrono::seconds timeout_;
    std::vector<Peer> peers_;
};

// When CAMERA_TRACKING_IMAGE_STATUS is due: `rate` a second while tracking, or while idle
// when a ground station asked; one more when tracking ends (none with rate 0: off). The period is
// bounded for any rate (periodNanoseconds), and a new rate counts from the last status sent.
class StatusSchedule
{
public:
    StatusSchedule(double maxRate, std::int64_t maxPeriodNs, TimePoint start)
        : maxRate_(maxRate)
        , maxPeriodNs_(maxPeriodNs)
        , last_(start)
    {
    }
    // Whether to send a status at `now`.
    bool step(TimePoint now, double rate, bool tracking, bool idleRequested);
    // When the next one is due, if one is (as of the last step).
    std::optional<TimePoint> next() const { return next_; }

private:
    double maxRate_;
    std::int64_t maxPeriodNs_;
    TimePoint last_;
    std::optional<TimePoint> next_;
    bool wasTracking_ = false;
};

} // namespace chtmavlink
