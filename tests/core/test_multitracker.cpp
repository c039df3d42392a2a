// SPDX-License-Identifier: LGPL-2.1-or-later
// Many targets at once: the thread pool, parallel results equal to serial ones, per-target
// failures, rescaling and parameter changes.
#include <gtest/gtest.h>

#include <atomic>

#include "colorhisttrack/multitracker.h"
#include "synth.h"

using namespace cht;

TEST(ThreadPool, RunsEveryItemOnce)
{
    for (unsigned threads : {1u, 2u, 4u}) {
        ThreadPool pool(threads);
        for (std::size_t n : {0u, 1u, 7u, 1000u}) {
            std::vector<std::atomic<int>> hits(n);
            pool.parallelFor(n, [&](std::size_t i) { hits[i]++; });
            for (std::size_t i = 0; i < n; ++i)
                ASSERT_EQ(hits[i].load(), 1);
        }
    }
}

// Defect: runItems read the loop's job and size without the lock, so a worker that woke late
// could read them while the next parallelFor wrote them (a data race ThreadSanitizer reports;
// on x86 it shows as a call into a finished loop). Many short loops back to back: every item
// runs once, inside its own loop.
TEST(ThreadPool, LateWorkersNeverJoinAFinishedLoop)
{
    ThreadPool pool(4);
    std::atomic<int> current{-1};
    std::atomic<int> strays{0};
    for (int round = 0; round < 20000; ++round) {
        std::atomic<int> hits[2] = {{0}, {0}};
        current.store(round);
        pool.parallelFor(2, [&, round](std::size_t i) {
            if (current.load() != round)
                strays++;
            hits[i]++;
        });
        current.store(-1);
        ASSERT_EQ(hits[0].load(), 1);
        ASSERT_EQ(hits[1].load(), 1);
    }
    EXPECT_EQ(strays.load(), 0);
}

namespace
{

// Tracks `targets` generated targets with one thread and with `threads`, frame by frame, and
// expects the same boxes, confidences and states.
void expectParallelEqualsSerial(int targets, int radius, unsigned threads, unsigned sceneSeed)
{
    synth::SequenceGenerator gen(synth::defaultScene(360, 288, 25, targets, sceneSeed));
    TrackerParams params;
    params.searchRadius = radius;
    MultiTracker serial(params, 1), parallel(params, threads);
    std::vector<std::uint8_t> rgb;
    gen.render(0, rgb);
    const ImageView first = ImageView::packed(PixelFormat::RGB, rgb.data(), 360 * 3, 360, 288);
    for (int t = 0; t < targets; ++t) {
        ASSERT_TRUE(serial.add(t + 1, first, gen.truth(t, 0)));
        ASSERT_TRUE(parallel.add(t + 1, first, gen.truth(t, 0)));
    }
    for (int n = 1; n < 25; ++n) {
        gen.render(n, rgb);
        const ImageView view = ImageView::packed(PixelFormat::RGB, rgb.data(), 360 * 3, 360, 288);
        const auto a = serial.update(view);
        const auto b = parallel.update(view);
        ASSERT_EQ(a.size(), static_cast<std::size_t>(targets));
        ASSERT_EQ(b.size(), a.size());
        for (std::size_t i = 0; i < a.size(); ++i) {
            EXPECT_EQ(a[i].id, b[i].id);
            EXPECT_EQ(a[i].box, b[i].box) << "frame " << n;
            EXPECT_EQ(a[i].confidence, b[i].confidence) << "frame " << n;
            EXPECT_EQ(a[i].state, b[i].state) << "frame " << n;
        }
    }
}

} // namespace

TEST(MultiTracker, ParallelEqualsSerial)
{
    expectParallelEqualsSerial(8, 12, 4, 4);
}

TEST(MultiTracker, OneTargetSplitAcrossThePoolEqualsSerial)
{
    // One target and more threads than targets: the pool splits that target's search into
    // bands of rows; the results stay those of one thread.
    expectParallelEqualsSerial(1, 30, 3, 6);
}

TEST(MultiTracker, IdsFailuresAndRescale)
{
    std::vector<std::uint8_t> rgb(100 * 80 * 3, 50);
    for (int y = 20; y < 40; ++y)
        for (int x = 30; x < 50; ++x)
            rgb[(y * 100 + x) * 3] = 250;
    const ImageView view = ImageView::packed(PixelFormat::RGB, rgb.data(), 300, 100, 80);
    // Boxes are compared exactly: no scale estimation.
    TrackerParams params;
    params.scale.enabled = false;
    MultiTracker mt(params);
    EXPECT_EQ(mt.add(5, view, Box{500, 500, 10, 10}).code(), StatusCode::BoxOutsideImage);
    ASSERT_TRUE(mt.add(7, view, Box{30, 20, 20, 20}));
    ASSERT_TRUE(mt.add(3, view, Box{0, 0, 10, 10}));
    auto r = mt.update(view);
    ASSERT_EQ(r.size(), 2u);
    EXPECT_EQ(r[0].id, 3u); // id order
    EXPECT_EQ(r[1].id, 7u);
    EXPECT_EQ(r[1].confidence, 1.0); // started this frame: reported where it is
    r = mt.update(view);
    EXPECT_EQ(r[1].box, (Box{30, 20, 20, 20}));

    // Rescale to twice the size: boxes follow and are relearned on the next frame.
    std::vector<std::uint8_t> big(200 * 160 * 3, 50);
    for (int y = 40; y < 80; ++y)
        for (int x = 60; x < 100; ++x)
            big[(y * 200 + x) * 3] = 250;
    mt.rescale(100, 80, 200, 160);
    EXPECT_EQ(mt.boxes()[1].second, (Box{60, 40, 40, 40}));
    r = mt.update(ImageView::packed(PixelFormat::RGB, big.data(), 600, 200, 160));
    ASSERT_TRUE(r[1].ok);
    EXPECT_EQ(r[1].box, (Box{60, 40, 40, 40}));
    // A frame of the old size now fails for every target, reported per target.
    r = mt.update(view);
    EXPECT_FALSE(r[0].ok);
    EXPECT_FALSE(r[1].ok);
    EXPECT_NE(r[1].error.find("200x160"), std::string::npos) << r[1].error;
    EXPECT_TRUE(mt.remove(3));
    EXPECT_FALSE(mt.remove(3));
    EXPECT_EQ(mt.size(), 1u);
}

namespace
{
// A red square on grey at (x, y) (none when x < 0), w x h RGB.
std::vector<std::uint8_t> squareFrame(int w, int h, int x, int y)
{
    std::vector<std::uint8_t> rgb(static_cast<std::size_t>(w) * h * 3, 60);
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i)
            if (x >= 0 && i >= x && i < x + 20 && j >= y && j < y + 20) {
                std::uint8_t *p = &rgb[(static_cast<std::size_t>(j) * w + i) * 3];
                p[0] = 230;
                p[1] = 20;
                p[2] = 20;
            }
    return rgb;
}
} // namespace

// Defect: the element dropped targets lost too long, the core dropped those whose box no longer
// fit and reported that only as an error. Both now come from MultiTracker as one event.
TEST(MultiTracker, DropsTargetsLostTooLong)
{
    TrackerParams params;
    params.searchRadius = 8;
    params.maxLostFrames = 4;
    MultiTracker mt(params, 1);
    const auto with = squareFrame(120, 90, 40, 30);
    const auto without = squareFrame(120, 90, -1, 0);
    ASSERT_TRUE(mt.add(
        1, ImageView::packed(PixelFormat::RGB, with.data(), 360, 120, 90), Box{40, 30, 20, 20}));
    mt.update(ImageView::packed(PixelFormat::RGB, with.data(), 360, 120, 90));
    std::vector<TargetEvent> events;
    int dropFrame = -1;
    for (int n = 0; n < 20 && mt.size() > 0; ++n) {
        const auto r = mt.update(ImageView::packed(PixelFormat::RGB, without.data(), 360, 120, 90));
        ASSERT_EQ(r.size(), 1u);
        if (r[0].event != TargetEvent::None)
            events.push_back(r[0].event);
        if (r[0].event == TargetEvent::Dropped) {
            EXPECT_EQ(r[0].dropReason, DropReason::LostTooLong);
            EXPECT_STREQ(dropReasonName(r[0].dropReason), "lost-too-long");
            EXPECT_EQ(r[0].lostFrames, 5);
            dropFrame = n;
        }
    }
    ASSERT_EQ(events.size(), 2u);
    EXPECT_EQ(events[0], TargetEvent::Lost);
    EXPECT_EQ(events[1], TargetEvent::Dropped);
    // Lost on the lostAfterFrames-th low frame, dropped 4 frames later.
    EXPECT_EQ(dropFrame, params.lostAfterFrames - 1 + 4);
    EXPECT_EQ(mt.size(), 0u);
}

TEST(MultiTracker, DropsTargetsThatNoLongerFit)
{
    MultiTracker mt(TrackerParams{}, 1);
    const auto small = squareFrame(100, 80, 60, 50);
    const ImageView view = ImageView::packed(PixelFormat::RGB, small.data(), 300, 100, 80);
    ASSERT_TRUE(mt.add(2, view, Box{60, 50, 20, 20}));
    mt.update(view);
    mt.rescale(100, 80, 200, 160); // the box moves to 120,100 ...
    const auto r = mt.update(view); // ... which a 100x80 frame does not hold
    ASSERT_EQ(r.size(), 1u);
    EXPECT_TRUE(r[0].ok);
    EXPECT_EQ(r[0].event, TargetEvent::Dropped);
    EXPECT_EQ(r[0].dropReason, DropReason::OutsideFrame);
    EXPECT_NE(r[0].error.find("outside"), std::string::npos) << r[0].error;
    EXPECT_EQ(mt.size(), 0u);
}

// The shared frame map: with many targets the MultiTracker quantises the frame once and every
// tracker reads it; the reports must be exactly those of trackers that quantise their own
// regions (each Tracker run alone, outside any MultiTracker).
TEST(MultiTracker, SharedFrameMapEqualsTrackersAlone)
{
    synth::SequenceGenerator gen(synth::defaultScene(360, 288, 12, 12, 17));
    TrackerParams params;
    params.exclusionIou = 0.0; // (exclusion is the MultiTracker's own: trackers alone lack it)
    MultiTracker many(params, 2);
    std::vector<Tracker> alone;
    std::vector<std::uint8_t> rgb;
    gen.render(0, rgb);
    const ImageView first = ImageView::packed(PixelFormat::RGB, rgb.data(), 360 * 3, 360, 288);
    for (int t = 0; t < 12; ++t) {
        ASSERT_TRUE(many.add(t + 1, first, gen.truth(t, 0)));
        TrackerParams own = params;
        own.particle.seed = params.particle.seed ^ ((t + 1) * 0x9E3779B1u); // as paramsFor
        alone.emplace_back(own);
        ASSERT_TRUE(alone.back().init(first, gen.truth(t, 0)));
    }
    // 12 targets with radius 50 would quantise more pixels than the frame has: shared.
    many.update(first); // the fresh targets' report
    for (int n = 1; n < 12; ++n) {
        gen.render(n, rgb);
        const ImageView view = ImageView::packed(PixelFormat::RGB, rgb.data(), 360 * 3, 360, 288);
        const auto reports = many.update(view);
        ASSERT_EQ(reports.size(), 12u);
        for (int t = 0; t < 12; ++t) {
            TrackResult r;
            ASSERT_TRUE(alone[t].update(view, &r));
            EXPECT_EQ(reports[t].box, r.box) << "target " << t + 1 << " frame " << n;
            EXPECT_EQ(reports[t].confidence, r.confidence) << "target " << t + 1;
        }
    }
}

TEST(FrameIndexMap, CoversOnlyItsOwnFrameAndSettings)
{
    std::vector<std::uint8_t> a(20 * 10 * 3, 7), b(a);
    const ImageView va = ImageView::packed(PixelFormat::RGB, a.data(), 60, 20, 10);
    const ImageView vb = ImageView::packed(PixelFormat::RGB, b.data(), 60, 20, 10);
    const ColorQuantizer k4(PixelFormat::RGB, 4, ColorSpace::RGB);
    const ColorQuantizer k3(PixelFormat::RGB, 3, ColorSpace::RGB);
    FrameIndexMap map;
    map.make(va, k4);
    EXPECT_TRUE(map.covers(va, k4, Box{0, 0, 20, 10}));
    EXPECT_TRUE(map.covers(va, k4, Box{5, 2, 3, 3}));
    EXPECT_FALSE(map.covers(va, k4, Box{5, 2, 30, 3})); // beyond the frame
    EXPECT_FALSE(map.covers(vb, k4, Box{0, 0, 4, 4})); // another frame
    EXPECT_FALSE(map.covers(va, k3, Box{0, 0, 4, 4})); // another k
    EXPECT_EQ(map.map.at(3, 3), k4.indexOf(7, 7, 7));
}

namespace
{
// A 240x100 grey frame with red 12x12 squares at the given x (y = 40).
std::vector<std::uint8_t> squaresAt(std::initializer_list<int> xs)
{
    std::vector<std::uint8_t> rgb(240 * 100 * 3, 128);
    for (int x : xs)
        for (int y = 40; y < 52; ++y)
            for (int i = x; i < x + 12; ++i) {
                std::uint8_t *p = &rgb[(static_cast<std::size_t>(y) * 240 + i) * 3];
                p[0] = 220;
                p[1] = 20;
                p[2] = 20;
            }
    return rgb;
}
} // namespace

// Exclusion: two look-alikes 40 pixels apart; the second vanishes and its search reaches the
// first, which looks exactly like its model. Without exclusion both boxes end on the first
// square, both "tracking"; with it the less confident (here equal: the younger) target is lost
// and shows where it was last seen, and the first keeps its box.
TEST(MultiTracker, ExclusionLosesTheTargetThatTakesAnothersPlace)
{
    for (const double iou : {0.0, 0.5}) {
        TrackerParams p;
        p.templateCue.enabled = false;
        p.backgroundBorder = 5; // the ring of each square does not reach the other square
        p.exclusionIou = iou;
        // The reach would refuse the 40-pixel jump itself (the square's own place is empty):
        // off, so that the search reaches the first square and exclusion is what is tested.
        p.motionBound = 0.0;
        MultiTracker mt(p, 1);
        auto both = squaresAt({60, 100});
        const ImageView v0 = ImageView::packed(PixelFormat::RGB, both.data(), 720, 240, 100);
        ASSERT_TRUE(mt.add(1, v0, Box{60, 40, 12, 12}));
        ASSERT_TRUE(mt.add(2, v0, Box{100, 40, 12, 12}));
        mt.update(v0);
        auto reports = mt.update(v0);
        ASSERT_EQ(reports.size(), 2u);
        EXPECT_EQ(reports[1].box, (Box{100, 40, 12, 12}));
        auto one = squaresAt({60});
        const ImageView v1 = ImageView::packed(PixelFormat::RGB, one.data(), 720, 240, 100);
        reports = mt.update(v1);
        ASSERT_EQ(reports.size(), 2u);
        EXPECT_EQ(reports[0].box, (Box{60, 40, 12, 12}));
        EXPECT_EQ(reports[0].state, TargetState::Tracking);
        if (iou == 0.0) {
            EXPECT_EQ(reports[1].box, (Box{60, 40, 12, 12})) << "the failure exclusion prevents";
            EXPECT_EQ(reports[1].state, TargetState::Tracking);
        } else {
            EXPECT_EQ(reports[1].state, TargetState::Lost);
            EXPECT_EQ(reports[1].event, TargetEvent::Lost);
            EXPECT_EQ(reports[1].lostReason, LostReason::Excluded);
            EXPECT_STREQ(lostReasonName(reports[1].lostReason), "excluded");
            EXPECT_EQ(reports[1].box, (Box{100, 40, 12, 12})); // where it was last seen
            EXPECT_EQ(mt.find(2)->state(), TargetState::Lost);
            // It stays lost while only the first square is there (its regain would be on
            // the first target's place, which is taken).
            for (int n = 0; n < 5; ++n) {
                reports = mt.update(v1);
                EXPECT_EQ(reports[0].state, TargetState::Tracking);
                EXPECT_EQ(reports[1].state, TargetState::Lost) << "frame " << n;
            }
            // The second square comes back: found again under its own id.
            for (int n = 0; n < 3; ++n)
                reports = mt.update(v0);
            EXPECT_EQ(reports[1].state, TargetState::Tracking);
            EXPECT_EQ(reports[1].box, (Box{100, 40, 12, 12}));
        }
    }
}
