// SPDX-License-Identifier: LGPL-2.1-or-later
// The tracker API: parameter validation, and tracking generated sequences with ground truth in
// every input format, with shifted and scaled start boxes.
#include <gtest/gtest.h>

#include <cmath>
#include <utility>

#include "colorhisttrack/tracker.h"
#include "synth.h"

using namespace cht;

TEST(TrackerParams, Validation)
{
    TrackerParams p;
    EXPECT_TRUE(validateParams(p, PixelFormat::RGB));
    p.colorBits = 7;
    EXPECT_EQ(validateParams(p, PixelFormat::RGB).code(), StatusCode::InvalidArgument);
    EXPECT_TRUE(validateParams(p, PixelFormat::GRAY8));
    p = {};
    p.searchRadius = -1;
    EXPECT_NE(validateParams(p, PixelFormat::RGB).message().find("m = -1"), std::string::npos);
    p = {};
    p.weights.wMax = 0;
    EXPECT_FALSE(validateParams(p, PixelFormat::RGB));
    p = {};
    p.weights.gaussSigma = NAN;
    EXPECT_FALSE(validateParams(p, PixelFormat::RGB));
    // The search's blocks: 1..64 displacements a side.
    for (int bad : {0, -3, 65}) {
        p = {};
        p.searchBlock = bad;
        const Status s = validateParams(p, PixelFormat::RGB);
        EXPECT_EQ(s.code(), StatusCode::InvalidArgument) << bad;
        EXPECT_NE(s.message().find("search block " + std::to_string(bad)), std::string::npos)
            << s.message();
    }
    for (int good : {1, 8, 64}) {
        p = {};
        p.searchBlock = good;
        EXPECT_TRUE(validateParams(p, PixelFormat::RGB)) << good;
    }
}

TEST(Tracker, RefusesBadBoxesAndFrames)
{
    std::vector<std::uint8_t> rgb(40 * 30 * 3, 100);
    const ImageView view = ImageView::packed(PixelFormat::RGB, rgb.data(), 120, 40, 30);
    Tracker t;
    TrackResult r;
    EXPECT_EQ(t.update(view, &r).code(), StatusCode::NotInitialized);
    EXPECT_EQ(t.init(view, Box{1, 1, 0, 5}).code(), StatusCode::EmptyBox);
    EXPECT_EQ(t.init(view, Box{40, 0, 5, 5}).code(), StatusCode::BoxOutsideImage);
    EXPECT_EQ(t.init(view, Box{-10, -10, 5, 5}).code(), StatusCode::BoxOutsideImage);
    // Partly outside: clipped.
    ASSERT_TRUE(t.init(view, Box{35, 25, 10, 10}));
    EXPECT_EQ(t.box(), (Box{35, 25, 5, 5}));
    std::vector<std::uint8_t> small(20 * 30 * 3, 100);
    EXPECT_EQ(t.update(ImageView::packed(PixelFormat::RGB, small.data(), 60, 20, 30), &r).code(),
        StatusCode::ImageMismatch);
    ImageView broken = view;
    broken.strides[0] = 10;
    EXPECT_EQ(t.update(broken, &r).code(), StatusCode::InvalidArgument);
    EXPECT_TRUE(t.update(view, &r));
}

TEST(Tracker, ConfidenceIsOneOnTheSameFrame)
{
    synth::SequenceGenerator gen(synth::defaultScene(160, 120, 2, 1, 3));
    std::vector<std::uint8_t> rgb;
    gen.render(0, rgb);
    const ImageView view = ImageView::packed(PixelFormat::RGB, rgb.data(), 480, 160, 120);
    Tracker t;
    ASSERT_TRUE(t.init(view, gen.truth(0, 0)));
    TrackResult r;
    ASSERT_TRUE(t.update(view, &r));
    EXPECT_EQ(r.box, gen.truth(0, 0));
    EXPECT_DOUBLE_EQ(r.confidence, 1.0);
    EXPECT_GT(r.merit, 0.0);
}

namespace
{

struct SequenceCase {
    PixelFormat format;
    ColorSpace space;
    double shift; // start box moved by this fraction of its size
    double scale; // start box scaled by this factor about its centre
    bool templateCue = true;
};

std::string caseName(const testing::TestParamInfo<SequenceCase> &info)
{
    const SequenceCase &c = info.param;
    return std::string(pixelFormatName(c.format)) + "_" + colorSpaceName(c.space) + "_shift"
        + (c.shift < 0 ? "m" : "") + std::to_string(static_cast<int>(std::abs(c.shift) * 100))
        + "_scale" + std::to_string(static_cast<int>(c.scale * 100))
        + (c.templateCue ? "" : "_colouronly");
}

class TrackSequence : public testing::TestWithParam<SequenceCase>
{
};

} // namespace

TEST_P(TrackSequence, FollowsGroundTruth)
{
    const SequenceCase c = GetParam();
    synth::SequenceSpec spec = synth::defaultScene(360, 288, 80, 1, 11);
    spec.targets[0].vx = 3.0;
    spec.targets[0].vy = -2.0;
    synth::SequenceGenerator gen(spec);
    TrackerParams params;
    params.searchRadius = 16;
    params.colorSpace = c.space;
    params.templateCue.enabled = c.templateCue;
    if (!c.templateCue) {
        // Colour only, relearned from every confident frame as the paper does.
        params.colorLearningRate = 1.0;
        params.learnThreshold = 0.6;
    }
    Tracker tracker(params);

    std::vector<std::uint8_t> rgb, frame;
    const Box truth0 = gen.truth(0, 0);
    const double w = truth0.width * c.scale, h = truth0.height * c.scale;
    const Box start{
        static_cast<int>(std::lround(truth0.centerX() - w / 2 + c.shift * truth0.width)),
        static_cast<int>(std::lround(truth0.centerY() - h / 2 + c.shift * truth0.height)),
        static_cast<int>(std::lround(w)), static_cast<int>(std::lround(h))};
    gen.render(0, rgb);
    synth::convertFrame(rgb, 360, 288, c.format, frame);
    ASSERT_TRUE(tracker.init(synth::viewFrame(frame, 360, 288, c.format), start));

    double sumError = 0, sumOverlap = 0;
    int frames = 0;
    for (int n = 1; n < spec.frames; ++n) {
        gen.render(n, rgb);
        synth::convertFrame(rgb, 360, 288, c.format, frame);
        TrackResult r;
        ASSERT_TRUE(tracker.update(synth::viewFrame(frame, 360, 288, c.format), &r));
        const Box truth = gen.truth(0, n);
        const double error
            = std::hypot(r.box.centerX() - truth.centerX(), r.box.centerY() - truth.centerY());
        sumError += error;
        sumOverlap += overlap(r.box, truth);
        ++frames;
        EXPECT_LT(error, 0.5 * std::max(truth.width, truth.height)) << "frame " << n;
    }
    if (c.shift != 0.0 && c.templateCue) {
        // The template holds the box where the user put it, partly off the object (the colour
        // cue alone pulls it onto the object: the _colouronly cases).
        EXPECT_LT(sumError / frames, 20.0);
        EXPECT_GT(sumOverlap / frames, 0.45);
        return;
    }
    // A start box of the wrong size may slide within the target (colour only) or hold its place
    // on it (with the template); without scale estimation it keeps its size.
    EXPECT_LT(sumError / frames, c.scale == 1.0 ? 6.0 : 10.0);
    if (c.scale == 1.0)
        EXPECT_GT(sumOverlap / frames, 0.6);
    else
        EXPECT_GT(sumOverlap / frames, 0.4);
}

INSTANTIATE_TEST_SUITE_P(Formats, TrackSequence,
    testing::Values(SequenceCase{PixelFormat::RGB, ColorSpace::RGB, 0, 1.0},
        SequenceCase{PixelFormat::BGRx, ColorSpace::RGB, 0, 1.0},
        SequenceCase{PixelFormat::ABGR, ColorSpace::RGB, 0, 1.0},
        SequenceCase{PixelFormat::GRAY8, ColorSpace::RGB, 0, 1.0},
        SequenceCase{PixelFormat::I420, ColorSpace::YUV, 0, 1.0},
        SequenceCase{PixelFormat::NV12, ColorSpace::YUV, 0, 1.0},
        SequenceCase{PixelFormat::NV12, ColorSpace::RGB, 0, 1.0},
        SequenceCase{PixelFormat::RGB, ColorSpace::HSV, 0, 1.0},
        SequenceCase{PixelFormat::RGB, ColorSpace::Lab, 0, 1.0},
        SequenceCase{PixelFormat::RGB, ColorSpace::RGB, 0.2, 1.0},
        SequenceCase{PixelFormat::RGB, ColorSpace::RGB, -0.2, 1.0},
        SequenceCase{PixelFormat::RGB, ColorSpace::RGB, 0.2, 1.0, false},
        SequenceCase{PixelFormat::RGB, ColorSpace::RGB, -0.2, 1.0, false},
        SequenceCase{PixelFormat::RGB, ColorSpace::RGB, 0, 1.2, false},
        SequenceCase{PixelFormat::RGB, ColorSpace::RGB, 0, 0.8, false},
        SequenceCase{PixelFormat::RGB, ColorSpace::RGB, 0, 1.2},
        SequenceCase{PixelFormat::RGB, ColorSpace::RGB, 0, 0.8}),
    caseName);

namespace
{
// A 200x80 grey frame with a red 10x10 square at (x, 30).
std::vector<std::uint8_t> squareAt(int x)
{
    std::vector<std::uint8_t> rgb(200 * 80 * 3, 128);
    for (int y = 30; y < 40; ++y)
        for (int i = x; i < x + 10; ++i) {
            std::uint8_t *p = &rgb[(static_cast<std::size_t>(y) * 200 + i) * 3];
            p[0] = 220;
            p[1] = 20;
            p[2] = 20;
        }
    return rgb;
}
} // namespace

// The local search: centred on the predicted place while the target moves steadily, sized
// 16 + speed; a jump past its edge widens it to the paper's search in the same frame, which
// then finds what a tracker without the local search finds. Colour only, so that the choice
// is the merit's own maximum.
TEST(Tracker, LocalSearchFollowsThePredictionAndWidensAtItsEdge)
{
    TrackerParams local;
    local.templateCue.enabled = false;
    local.searchRadius = 50;
    local.local.radius = 16;
    local.motionBound = 0.0; // the jump below is a square moved by hand, not a look-alike
    TrackerParams plain = local;
    plain.local.radius = 0;
    Tracker a(local), b(plain);
    auto frame = squareAt(40);
    const ImageView v0 = ImageView::packed(PixelFormat::RGB, frame.data(), 600, 200, 80);
    ASSERT_TRUE(a.init(v0, Box{40, 30, 10, 10}));
    ASSERT_TRUE(b.init(v0, Box{40, 30, 10, 10}));
    int x = 40;
    TrackResult ra, rb;
    for (int n = 1; n <= 6; ++n) {
        x += 2;
        frame = squareAt(x);
        const ImageView v = ImageView::packed(PixelFormat::RGB, frame.data(), 600, 200, 80);
        ASSERT_TRUE(a.update(v, &ra));
        ASSERT_TRUE(b.update(v, &rb));
        EXPECT_EQ(ra.box, (Box{x, 30, 10, 10})) << "frame " << n;
        EXPECT_EQ(rb.box, ra.box) << "frame " << n;
        EXPECT_FALSE(rb.localSearch);
        // From the second frame on (a velocity seen) the search is local.
        EXPECT_EQ(ra.localSearch, n >= 2) << "frame " << n;
        if (n >= 2) {
            EXPECT_GE(ra.radius, 17);
            EXPECT_LE(ra.radius, 18); // 16 + ceil(smoothed speed <= 2)
        } else {
            EXPECT_EQ(ra.radius, 50);
        }
    }
    // A jump of 20 pixels: past the local area of radius 18 around the prediction (x + 2), so
    // its best window lies on its edge, partly over the square.
    x += 20;
    frame = squareAt(x);
    const ImageView v = ImageView::packed(PixelFormat::RGB, frame.data(), 600, 200, 80);
    ASSERT_TRUE(a.update(v, &ra));
    ASSERT_TRUE(b.update(v, &rb));
    EXPECT_TRUE(ra.widened);
    EXPECT_FALSE(ra.localSearch);
    EXPECT_EQ(ra.radius, 50);
    EXPECT_EQ(ra.box, (Box{x, 30, 10, 10}));
    EXPECT_EQ(ra.box, rb.box);
    EXPECT_EQ(ra.merit, rb.merit);
}

// After a frame below local.widenBelow the next frame searches radius m around the box.
TEST(Tracker, LocalSearchWidensAfterAnUnsureFrame)
{
    TrackerParams p;
    p.templateCue.enabled = false;
    p.local.radius = 16;
    p.lostThreshold = 0.0; // never lost: the box stays and the confidence is just low
    Tracker t(p);
    auto frame = squareAt(40);
    ImageView v = ImageView::packed(PixelFormat::RGB, frame.data(), 600, 200, 80);
    ASSERT_TRUE(t.init(v, Box{40, 30, 10, 10}));
    TrackResult r;
    for (int n = 1; n <= 3; ++n) {
        frame = squareAt(40 + 2 * n);
        v = ImageView::packed(PixelFormat::RGB, frame.data(), 600, 200, 80);
        ASSERT_TRUE(t.update(v, &r));
    }
    EXPECT_TRUE(r.localSearch);
    // The square vanishes: an unsure frame, then the next one searches wide.
    std::vector<std::uint8_t> empty(200 * 80 * 3, 128);
    v = ImageView::packed(PixelFormat::RGB, empty.data(), 600, 200, 80);
    ASSERT_TRUE(t.update(v, &r));
    EXPECT_LT(r.confidence, p.local.widenBelow);
    ASSERT_TRUE(t.update(v, &r));
    EXPECT_FALSE(r.localSearch);
    EXPECT_EQ(r.radius, p.searchRadius);
}

// Leaving the view: the target swings out of the right edge and back while a look-alike of the
// same colours stands inside the frame. Lost at the border, it is regained only at the border:
// never on the look-alike, and on the target once it is back. With border-exit off the lost
// search takes the look-alike at full confidence and keeps it (the failure this prevents).
TEST(Tracker, ATargetThatLeftThroughTheBorderComesBackThroughIt)
{
    synth::SequenceSpec s = synth::defaultScene(360, 288, 120, 1, 107);
    synth::makeLeaveAndReturn(s);
    synth::SequenceGenerator gen(s);
    for (const auto &[exit, bound] :
        {std::pair{0.0, 0.0}, std::pair{0.25, 0.0}, std::pair{0.25, 0.7}}) {
        TrackerParams p;
        p.borderExit = exit;
        p.motionBound = bound; // the reach leaves a target that left the view to the border rule
        Tracker tr(p);
        std::vector<std::uint8_t> rgb;
        gen.render(0, rgb);
        ASSERT_TRUE(tr.init(
            ImageView::packed(PixelFormat::RGB, rgb.data(), 1080, 360, 288), gen.truth(0, 0)));
        int onLookalike = 0, outOfView = 0;
        TrackResult r;
        for (int n = 1; n < 80; ++n) {
            gen.render(n, rgb);
            ASSERT_TRUE(
                tr.update(ImageView::packed(PixelFormat::RGB, rgb.data(), 1080, 360, 288), &r));
            if (r.state == TargetState::Tracking && overlap(r.box, gen.truth(1, n)) > 0)
                ++onLookalike;
            outOfView += r.outOfView ? 1 : 0;
        }
        if (exit == 0.0) {
            EXPECT_GT(onLookalike, 30) << "without the border rule the look-alike takes it";
        } else {
            EXPECT_EQ(onLookalike, 0);
            EXPECT_GE(outOfView, 13); // at least the frames it is wholly outside
            EXPECT_EQ(r.state, TargetState::Tracking);
            EXPECT_GT(overlap(r.box, gen.truth(0, 79)), 0.7);
        }
    }
}

// The exit test: a target walking out of the right edge at 3 px a frame, with losing by
// confidence off (lost-threshold 0), so that only the exit test can lose it. The box is held
// at the edge (within a tenth of its width, 4 px) from frame 22 (316 + 40 = 356); the speed it
// arrived with carries its whole width past the edge in 14 frames (3 px on each of frames
// 22-35: 42 >= 40), so it is lost as out of view at frame 35, when 5 of the target's 40
// columns are left inside, and no box is shown after. Slower than 0.5 px a frame is standing
// at the edge: no exit. With border-exit off there is no exit test. With the defaults the
// confidence loses it first, and no box is shown once it is gone.
TEST(Tracker, ATargetWalkingOutOfTheEdgeIsLostAsOutOfView)
{
    struct Case {
        double vx, exit, lostThreshold;
        int exitFrame; // -1: no exit test fires
    };
    for (const Case c : {Case{3.0, 0.25, 0.0, 35}, Case{0.4, 0.25, 0.0, -1},
             Case{3.0, 0.0, 0.0, -1}, Case{3.0, 0.25, TrackerParams{}.lostThreshold, -2}}) {
        synth::SequenceSpec s = synth::defaultScene(360, 288, 60, 1, 109);
        synth::TargetSpec &t = s.targets[0];
        t.width = 40;
        t.height = 60;
        t.x0 = c.vx > 1 ? 250 : 305;
        t.y0 = 100;
        t.vx = c.vx;
        t.vy = 0;
        t.bounce = false;
        t.wobbleX = t.wobbleY = t.growthX = t.growthY = 0;
        synth::SequenceGenerator gen(s);
        TrackerParams p;
        p.borderExit = c.exit;
        p.lostThreshold = c.lostThreshold;
        Tracker tr(p);
        std::vector<std::uint8_t> rgb;
        gen.render(0, rgb);
        ASSERT_TRUE(tr.init(
            ImageView::packed(PixelFormat::RGB, rgb.data(), 1080, 360, 288), gen.truth(0, 0)));
        int exitFrame = -1, shownAfter = 0, shownWhileGone = 0;
        for (int n = 1; n < 60; ++n) {
            gen.render(n, rgb);
            TrackResult r;
            ASSERT_TRUE(
                tr.update(ImageView::packed(PixelFormat::RGB, rgb.data(), 1080, 360, 288), &r));
            if (r.leftView) {
                EXPECT_EQ(exitFrame, -1) << "one exit";
                EXPECT_EQ(r.event, TargetEvent::Lost);
                EXPECT_EQ(r.state, TargetState::Lost);
                EXPECT_TRUE(r.outOfView);
                exitFrame = n;
            } else if (exitFrame >= 0 && r.state == TargetState::Tracking) {
                ++shownAfter;
            }
            if (gen.truth(0, n).empty() && r.state == TargetState::Tracking)
                ++shownWhileGone;
        }
        if (c.exitFrame >= -1) {
            EXPECT_EQ(exitFrame, c.exitFrame) << "vx " << c.vx << ", border-exit " << c.exit;
        }
        if (c.exitFrame >= 0) {
            EXPECT_EQ(gen.truth(0, c.exitFrame).width, 5);
            EXPECT_EQ(shownAfter, 0);
        }
        if (c.exitFrame == -2) {
            EXPECT_EQ(shownWhileGone, 0);
        }
    }
}

// Hidden while a look-alike passes (the benchmark's gen-hide): the target vanishes for frames
// 40-59 and the look-alike crosses its place meanwhile. Without the reach the box jumps to the
// look-alike when the target vanishes and follows it away; with motion-bound the far jump is
// refused (the target's own place lost its colours), the target is lost, the look-alike seen
// out of reach is followed as a distractor and never taken, and the target is regained when
// it reappears.
TEST(Tracker, AHiddenTargetIsNotRegainedOnALookalikeThatPassed)
{
    synth::SequenceSpec s = synth::defaultScene(360, 288, 120, 1, 108);
    synth::makeHiddenLookalike(s);
    synth::SequenceGenerator gen(s);
    for (const double bound : {0.0, 0.5, 0.7}) {
        TrackerParams p;
        p.motionBound = bound;
        Tracker tr(p);
        std::vector<std::uint8_t> rgb;
        gen.render(0, rgb);
        ASSERT_TRUE(tr.init(
            ImageView::packed(PixelFormat::RGB, rgb.data(), 1080, 360, 288), gen.truth(0, 0)));
        int onLookalike = 0, shownWhileHidden = 0, outOfReach = 0, firstBack = -1;
        TrackResult r;
        for (int n = 1; n < 120; ++n) {
            gen.render(n, rgb);
            ASSERT_TRUE(
                tr.update(ImageView::packed(PixelFormat::RGB, rgb.data(), 1080, 360, 288), &r));
            const Box target = gen.truth(0, n);
            const bool tracking = r.state == TargetState::Tracking;
            if (tracking && overlap(r.box, gen.truth(1, n)) > 0 && overlap(r.box, target) == 0)
                ++onLookalike;
            // The frame it vanishes in is still shown (one frame is needed to see it is gone).
            if (tracking && target.empty() && n > 40)
                ++shownWhileHidden;
            if (tracking && n >= 60 && firstBack < 0 && overlap(r.box, target) > 0.5)
                firstBack = n;
            outOfReach += r.outOfReach ? 1 : 0;
        }
        if (bound == 0.0) {
            EXPECT_GT(onLookalike, 30) << "without the reach the look-alike takes it";
            EXPECT_EQ(outOfReach, 0);
        } else {
            EXPECT_EQ(onLookalike, 0) << bound;
            EXPECT_EQ(shownWhileHidden, 0) << bound;
            EXPECT_GE(outOfReach, 2) << bound; // the frame it vanishes and the look-alike's
            EXPECT_GE(firstBack, 60) << bound;
            EXPECT_LE(firstBack, 65) << bound;
            EXPECT_EQ(r.state, TargetState::Tracking);
            EXPECT_GT(overlap(r.box, gen.truth(0, 119)), 0.7);
        }
    }
}

// The pruned search (branch and bound, the default) against every displacement evaluated: the
// same box, merit, confidence and state on every frame, through look-alikes, losing and
// regaining (a scene where a look-alike passes while the target hides), with the template and
// colour alone.
TEST(Tracker, PrunedSearchEqualsEvaluatingEveryDisplacement)
{
    synth::SequenceSpec s = synth::defaultScene(360, 288, 120, 1, 108);
    synth::makeHiddenLookalike(s);
    synth::SequenceGenerator gen(s);
    for (const bool templateCue : {true, false}) {
        TrackerParams p;
        p.templateCue.enabled = templateCue;
        TrackerParams reference = p;
        reference.pruneSearch = false;
        Tracker pruned(p), every(reference);
        std::vector<std::uint8_t> rgb;
        gen.render(0, rgb);
        const ImageView first = ImageView::packed(PixelFormat::RGB, rgb.data(), 1080, 360, 288);
        ASSERT_TRUE(pruned.init(first, gen.truth(0, 0)));
        ASSERT_TRUE(every.init(first, gen.truth(0, 0)));
        int lost = 0;
        for (int n = 1; n < 120; ++n) {
            gen.render(n, rgb);
            const ImageView view = ImageView::packed(PixelFormat::RGB, rgb.data(), 1080, 360, 288);
            TrackResult a, b;
            ASSERT_TRUE(pruned.update(view, &a));
            ASSERT_TRUE(every.update(view, &b));
            ASSERT_EQ(a.box, b.box) << "frame " << n;
            ASSERT_EQ(a.merit, b.merit) << "frame " << n;
            ASSERT_EQ(a.confidence, b.confidence) << "frame " << n;
            ASSERT_EQ(a.templateWeight, b.templateWeight) << "frame " << n;
            ASSERT_EQ(a.state, b.state) << "frame " << n;
            lost += a.state == TargetState::Lost ? 1 : 0;
        }
        // The scene does what it is for: the target is lost while hidden, and the pruned
        // search skipped most blocks while tracking.
        EXPECT_GE(lost, 3) << templateCue;
        EXPECT_GT(pruned.pruneStats().blocks, 0);
        EXPECT_LT(pruned.pruneStats().opened * 4, pruned.pruneStats().blocks);
        EXPECT_EQ(every.pruneStats().blocks, 0);
    }
}
