// SPDX-License-Identifier: LGPL-2.1-or-later
// Unit tests of the camera's state machines (chtmavlinkcamera.h) on a fake clock, without
// GStreamer or sockets: one track command at a time, answers by request id, the old target
// kept until the new one runs, timeouts, ground stations served and forgotten, the status
// schedule under tiny, huge and changing rates.
#include <gtest/gtest.h>

#include <cmath>

#include "chtmavlinkcamera.h"

using namespace chtmavlink;
using namespace std::chrono_literals;

namespace
{

const TimePoint t0 = TimePoint{} + 1000s;

Endpoint endpoint(std::uint8_t tag)
{
    Endpoint e;
    e.length = 16;
    e.address[4] = tag;
    e.systemId = tag;
    return e;
}

} // namespace

TEST(TrackState, OneCommandInFlightAndOnlyItsAnswerCounts)
{
    TrackState t;
    EXPECT_TRUE(t.begin(1, kCmdCameraTrackRectangle, endpoint(1), {0.1, 0.1, 0.3, 0.3},
        kTrackingModeRectangle, t0));
    EXPECT_FALSE(t.begin(
        2, kCmdCameraTrackRectangle, endpoint(2), {0.2, 0.2, 0.4, 0.4}, kTrackingModeRectangle, t0))
        << "busy";
    EXPECT_FALSE(t.finish(t0 + 10ms)) << "no answer yet, not late";
    EXPECT_EQ(t.answer(99, Outcome::Started, 7), 0u) << "an answer to someone else's add";
    EXPECT_EQ(t.phase(), TrackState::Phase::Idle);
    EXPECT_EQ(t.answer(1, Outcome::Started, 5), 0u);
    EXPECT_EQ(t.phase(), TrackState::Phase::Tracking);
    EXPECT_EQ(t.targetId(), 5u);
    auto f = t.finish(t0 + 20ms);
    ASSERT_TRUE(f);
    EXPECT_EQ(f->result, Result::Accepted);
    EXPECT_EQ(f->sender.systemId, 1);
    EXPECT_FALSE(t.busy());
    const auto s = t.status();
    EXPECT_EQ(s.trackingStatus, kTrackingActive);
    EXPECT_FLOAT_EQ(s.recTopX, 0.1f);
    EXPECT_TRUE(std::isnan(s.pointX));
}

TEST(TrackState, TheOldTargetGoesOnlyOnceTheNewOneRuns)
{
    TrackState t;
    t.begin(
        1, kCmdCameraTrackRectangle, endpoint(1), {0.1, 0.1, 0.3, 0.3}, kTrackingModeRectangle, t0);
    t.answer(1, Outcome::Started, 5);
    t.finish(t0);
    // Refused: the current target stays, the command is DENIED.
    t.begin(2, kCmdCameraTrackRectangle, endpoint(1), {0.5, 0.5, 0.5001, 0.5001},
        kTrackingModeRectangle, t0);
    EXPECT_EQ(t.answer(2, Outcome::Refused, 0), 0u);
    EXPECT_EQ(t.finish(t0)->result, Result::Denied);
    EXPECT_EQ(t.targetId(), 5u);
    EXPECT_EQ(t.phase(), TrackState::Phase::Tracking);
    // Failed: the same, FAILED.
    t.begin(3, kCmdCameraTrackPoint, endpoint(1), {0.4, 0.4, 0.5, 0.5}, kTrackingModePoint, t0);
    t.answer(3, Outcome::Failed, 0);
    EXPECT_EQ(t.finish(t0)->result, Result::Failed);
    EXPECT_EQ(t.targetId(), 5u);
    // Started: the old one is to be removed, the new one is ours, in point mode.
    t.begin(4, kCmdCameraTrackPoint, endpoint(1), {0.4, 0.4, 0.5, 0.5}, kTrackingModePoint, t0);
    EXPECT_EQ(t.answer(4, Outcome::Started, 6), 5u);
    EXPECT_EQ(t.targetId(), 6u);
    EXPECT_FLOAT_EQ(t.status().pointX, 0.45f);
    EXPECT_FLOAT_EQ(t.status().radius, 0.05f);
}

TEST(TrackState, ATimedOutRequestsLateTargetIsRemoved)
{
    TrackState t(1500ms);
    t.begin(
        1, kCmdCameraTrackRectangle, endpoint(1), {0.1, 0.1, 0.3, 0.3}, kTrackingModeRectangle, t0);
    EXPECT_EQ(*t.deadline(), t0 + 1500ms);
    EXPECT_FALSE(t.finish(t0 + 1499ms));
    auto f = t.finish(t0 + 1500ms);
    ASSERT_TRUE(f);
    EXPECT_EQ(f->result, Result::TemporarilyRejected) << "no frame came";
    EXPECT_EQ(t.answer(1, Outcome::Started, 9), 9u) << "started late: remove it";
    EXPECT_EQ(t.phase(), TrackState::Phase::Idle);
    EXPECT_EQ(t.answer(1, Outcome::Started, 9), 0u) << "only once";
    // With frames and no answer (no colorhisttrack upstream): FAILED.
    t.begin(
        2, kCmdCameraTrackRectangle, endpoint(1), {0.1, 0.1, 0.3, 0.3}, kTrackingModeRectangle, t0);
    t.frame(std::nullopt);
    EXPECT_EQ(t.finish(t0 + 2s)->result, Result::Failed);
}

TEST(TrackState, FramesMoveTheBoxLoseAndFindTheTarget)
{
    TrackState t;
    t.frame(NormalBox{0.1, 0.1, 0.2, 0.2});
    EXPECT_EQ(t.phase(), TrackState::Phase::Idle) << "nothing of ours";
    t.begin(
        1, kCmdCameraTrackRectangle, endpoint(1), {0.1, 0.1, 0.3, 0.3}, kTrackingModeRectangle, t0);
    t.answer(1, Outcome::Started, 2);
    t.frame(NormalBox{0.2, 0.2, 0.4, 0.4});
    EXPECT_FLOAT_EQ(t.status().recTopX, 0.2f);
    t.frame(std::nullopt);
    EXPECT_EQ(t.phase(), TrackState::Phase::Lost);
    EXPECT_EQ(t.status().trackingStatus, kTrackingCoasting);
    EXPECT_FLOAT_EQ(t.status().recTopX, 0.2f) << "the last box";
    t.frame(NormalBox{0.3, 0.3, 0.5, 0.5});
    EXPECT_EQ(t.phase(), TrackState::Phase::Tracking);
}

TEST(TrackState, StopRemovesOnlyOurTargetAndDropsTheRequest)
{
    TrackState t;
    std::optional<TrackState::Finished> dropped;
    EXPECT_EQ(t.stop(dropped), 0u) << "nothing of ours to stop";
    EXPECT_FALSE(dropped);
    t.begin(
        1, kCmdCameraTrackRectangle, endpoint(3), {0.1, 0.1, 0.3, 0.3}, kTrackingModeRectangle, t0);
    t.answer(1, Outcome::Started, 4);
    t.finish(t0);
    t.begin(
        2, kCmdCameraTrackRectangle, endpoint(3), {0.5, 0.5, 0.7, 0.7}, kTrackingModeRectangle, t0);
    EXPECT_EQ(t.stop(dropped), 4u);
    ASSERT_TRUE(dropped);
    EXPECT_EQ(dropped->requestId, 2u);
    EXPECT_EQ(dropped->result, Result::Failed);
    EXPECT_EQ(t.phase(), TrackState::Phase::Idle);
    EXPECT_TRUE(std::isnan(t.status().recTopX));
    EXPECT_EQ(t.answer(2, Outcome::Started, 8), 8u) << "the dropped request's target goes";
}

TEST(PeerTable, ServesSeveralForgetsTheSilentAndReplacesTheOldest)
{
    PeerTable peers(3, 10s);
    EXPECT_TRUE(peers.heard(endpoint(1), t0));
    EXPECT_TRUE(peers.heard(endpoint(2), t0 + 1s));
    EXPECT_FALSE(peers.heard(endpoint(1), t0 + 2s)) << "heard again";
    EXPECT_EQ(peers.peers().size(), 2u);
    peers.heard(endpoint(3), t0 + 3s);
    peers.heard(endpoint(4), t0 + 4s); // full: the one silent longest (2) makes room
    ASSERT_EQ(peers.peers().size(), 3u);
    for (const auto &p : peers.peers())
        EXPECT_NE(p.endpoint.systemId, 2);
    const auto gone = peers.forgetSilent(t0 + 12500ms);
    ASSERT_EQ(gone.size(), 1u);
    EXPECT_EQ(gone[0].systemId, 1);
    EXPECT_EQ(peers.peers().size(), 2u);
}

TEST(StatusSchedule, RateIdleAndTheEndOfTracking)
{
    StatusSchedule s(100, 3600LL * 1000000000LL, t0);
    EXPECT_FALSE(s.step(t0 + 1s, 10, false, false)) << "idle, not asked: nothing";
    EXPECT_FALSE(s.next());
    int sent = 0;
    for (auto t = t0 + 1s; t < t0 + 2s; t += 1ms)
        sent += s.step(t, 10, true, false);
    EXPECT_EQ(sent, 10) << "10 a second";
    EXPECT_TRUE(s.step(t0 + 2s + 1ms, 10, false, false)) << "one when tracking ends";
    EXPECT_FALSE(s.step(t0 + 3s, 10, false, false));
    EXPECT_TRUE(s.step(t0 + 3s, 10, false, true)) << "idle, asked";
}

TEST(StatusSchedule, TinyAndHugeRatesAreBoundedAndANewRateCountsAtOnce)
{
    StatusSchedule s(100, 3600LL * 1000000000LL, t0);
    int sent = 0;
    for (auto t = t0; t < t0 + 2s; t += 1ms)
        sent += s.step(t, 1e-12, true, false);
    EXPECT_EQ(sent, 0) << "the first one is an hour away";
    ASSERT_TRUE(s.next());
    EXPECT_EQ(*s.next() - t0, std::chrono::hours(1));
    sent = 0;
    for (auto t = t0 + 2s; t < t0 + 3s; t += 1ms)
        sent += s.step(t, 1e30, true, false);
    EXPECT_LE(sent, 101) << "never faster than 100 a second";
    EXPECT_GE(sent, 99);
    // 1000 s, then 10 Hz: the short one counts from the last status, not after 1000 s.
    StatusSchedule r(100, 3600LL * 1000000000LL, t0);
    r.step(t0, 0.001, true, false);
    EXPECT_FALSE(r.step(t0 + 50ms, 10, true, false));
    EXPECT_TRUE(r.step(t0 + 100ms, 10, true, false));
}
