// SPDX-License-Identifier: LGPL-2.1-or-later
// Robust tracking: the particle filter (exact measurements, determinism, where it is good and
// where it is weak), shape and size adaptation, and losing and regaining a target.
#include <gtest/gtest.h>

#include <algorithm>

#include <random>

#include "colorhisttrack/adapt.h"
#include "colorhisttrack/particle.h"
#include "colorhisttrack/tracker.h"
#include "synth.h"

using namespace cht;

namespace
{

struct RunStats {
    double meanIou = 0;
    double minIou = 1;
    std::vector<TrackResult> results;
};

RunStats track(const synth::SequenceSpec &spec, const TrackerParams &params)
{
    synth::SequenceGenerator gen(spec);
    std::vector<std::uint8_t> rgb;
    gen.render(0, rgb);
    auto view = [&]() {
        return ImageView::packed(
            PixelFormat::RGB, rgb.data(), spec.width * 3, spec.width, spec.height);
    };
    Tracker tracker(params);
    EXPECT_TRUE(tracker.init(view(), gen.truth(0, 0)));
    RunStats stats;
    for (int n = 1; n < spec.frames; ++n) {
        gen.render(n, rgb);
        TrackResult r;
        EXPECT_TRUE(tracker.update(view(), &r));
        stats.results.push_back(r);
        const Box truth = gen.truth(0, n);
        if (truth.empty())
            continue;
        const double iou = overlap(r.box, truth);
        stats.meanIou += iou;
        stats.minIou = std::min(stats.minIou, iou);
    }
    stats.meanIou /= spec.frames - 1;
    return stats;
}

synth::SequenceSpec smoothScene(std::uint32_t seed)
{
    synth::SequenceSpec s = synth::defaultScene(360, 288, 100, 1, seed);
    s.targets[0].vx = 1.0;
    s.targets[0].vy = 0.6;
    s.targets[0].wobbleX = 2;
    s.targets[0].wobbleY = 1;
    return s;
}

synth::SequenceSpec erraticScene(std::uint32_t seed)
{
    synth::SequenceSpec s = synth::defaultScene(360, 288, 100, 1, seed);
    s.targets[0].vx = 7;
    s.targets[0].vy = -5;
    s.targets[0].wobbleX = 25;
    s.targets[0].wobbleY = 20;
    s.targets[0].wobblePeriod = 9;
    return s;
}

synth::SequenceSpec growingScene(double growthX, double growthY)
{
    synth::SequenceSpec g = synth::defaultScene(640, 480, 120, 1, 5);
    g.targets[0].width = 30;
    g.targets[0].height = 45;
    g.targets[0].x0 = 280;
    g.targets[0].y0 = 200;
    g.targets[0].vx = 0.3;
    g.targets[0].vy = 0.2;
    g.targets[0].growthX = growthX;
    g.targets[0].growthY = growthY;
    return g;
}

} // namespace

TEST(Particles, MeasurementsEqualFreshHistograms)
{
    // The travelling window's merits equal eq. 15 on histograms built from nothing.
    std::mt19937 rng(3);
    std::vector<std::uint8_t> img(64 * 48 * 3);
    for (auto &p : img)
        p = static_cast<std::uint8_t>((rng() % 4) * 80);
    const ImageView view = ImageView::packed(PixelFormat::RGB, img.data(), 64 * 3, 64, 48);
    ColorQuantizer q(PixelFormat::RGB, 3, ColorSpace::RGB);
    IndexMap map;
    q.quantize(view, view.bounds(), &map);
    Histogram target(q.binCount());
    std::vector<std::int64_t> weights(q.binCount());
    for (std::size_t i = 0; i < target.size(); ++i) {
        target[i] = rng() % 6;
        weights[i] = rng() % 1000;
    }
    std::vector<WindowPosition> positions;
    for (int i = 0; i < 300; ++i)
        positions.push_back(
            {static_cast<int>(rng() % (64 - 9)), static_cast<int>(rng() % (48 - 7))});
    std::sort(positions.begin(), positions.end(),
        [](auto &a, auto &b) { return a.y != b.y ? a.y < b.y : a.x < b.x; });
    WindowCost cost;
    const auto merits = evaluateWindows(map, 9, 7, positions, target, weights, &cost);
    for (std::size_t i = 0; i < positions.size(); ++i) {
        Histogram h(q.binCount(), 0);
        accumulateHistogram(map, Box{positions[i].x, positions[i].y, 9, 7}, h);
        ASSERT_EQ(merits[i], meritFixed(weights, target, h)) << i;
    }
    EXPECT_LT(cost.pixelUpdates, cost.rebuildUpdates);
    // In random order most moves rebuild the window (emptied by taking its pixels out again,
    // not by resetting every slot): the same merits.
    std::shuffle(positions.begin(), positions.end(), rng);
    const auto shuffled = evaluateWindows(map, 9, 7, positions, target, weights, nullptr);
    for (std::size_t i = 0; i < positions.size(); ++i) {
        Histogram h(q.binCount(), 0);
        accumulateHistogram(map, Box{positions[i].x, positions[i].y, 9, 7}, h);
        ASSERT_EQ(shuffled[i], meritFixed(weights, target, h)) << i;
    }
}

TEST(Particles, SameSeedSameResult)
{
    TrackerParams p;
    p.searchRadius = 16;
    p.method = SearchMethod::Particle;
    p.particle.seed = 42;
    const RunStats a = track(smoothScene(2), p);
    const RunStats b = track(smoothScene(2), p);
    ASSERT_EQ(a.results.size(), b.results.size());
    for (std::size_t i = 0; i < a.results.size(); ++i)
        ASSERT_EQ(a.results[i].box, b.results[i].box);
    p.particle.seed = 43;
    const RunStats c = track(smoothScene(2), p);
    bool differs = false;
    for (std::size_t i = 0; i < a.results.size(); ++i)
        differs |= a.results[i].box != c.results[i].box;
    EXPECT_TRUE(differs);
}

TEST(Particles, SmoothSlowMotionAsWellAsExhaustive)
{
    for (std::uint32_t seed : {1u, 2u, 3u, 4u}) {
        TrackerParams ex;
        ex.searchRadius = 16;
        ex.scale.enabled = false; // positions compared: the size stays the truth's
        TrackerParams pf = ex;
        pf.method = SearchMethod::Particle;
        const RunStats e = track(smoothScene(seed), ex);
        const RunStats p = track(smoothScene(seed), pf);
        EXPECT_GT(p.meanIou, 0.95) << seed;
        EXPECT_GE(p.meanIou, e.meanIou - 0.03) << seed;
    }
}

TEST(Particles, FastErraticMotionIsItsWeakness)
{
    // The paper (section 7): with fast, erratic motion the particle filter loses the object
    // while the exhaustive search holds it. This test documents that, with the same radius.
    double exhaustive = 0, particle = 0;
    for (std::uint32_t seed : {1u, 2u, 3u, 4u}) {
        TrackerParams ex;
        ex.searchRadius = 40;
        TrackerParams pf = ex;
        pf.method = SearchMethod::Particle;
        exhaustive += track(erraticScene(seed), ex).meanIou / 4;
        particle += track(erraticScene(seed), pf).meanIou / 4;
    }
    EXPECT_GT(exhaustive, 0.9);
    EXPECT_LT(particle, 0.6);
}

TEST(Adapt, GrowsFourTimesAndShrinksBack)
{
    TrackerParams fixed;
    fixed.searchRadius = 16;
    fixed.scale.enabled = false;
    TrackerParams adapt = fixed;
    adapt.adapt.enabled = true;
    const RunStats f = track(growingScene(3.0, 3.0), fixed);
    const RunStats a = track(growingScene(3.0, 3.0), adapt);
    // The default scale estimation (the template's scale pyramid) follows the growth too.
    TrackerParams pyramid;
    pyramid.searchRadius = 16;
    EXPECT_GT(track(growingScene(3.0, 3.0), pyramid).meanIou, 0.5);
    EXPECT_GT(a.minIou, 0.5);
    EXPECT_GT(a.meanIou, 0.6);
    EXPECT_LT(f.minIou, 0.2);
    EXPECT_LT(f.meanIou, 0.3);
    // It did grow and come back.
    int widest = 0;
    for (const TrackResult &r : a.results)
        widest = std::max(widest, r.box.width);
    EXPECT_GT(widest, 85);
    EXPECT_LT(a.results.back().box.width, 45);
}

TEST(Adapt, FollowsAnAspectChange)
{
    TrackerParams fixed;
    fixed.searchRadius = 16;
    fixed.scale.enabled = false;
    TrackerParams adapt = fixed;
    adapt.adapt.enabled = true;
    const RunStats f = track(growingScene(1.5, -0.5), fixed);
    const RunStats a = track(growingScene(1.5, -0.5), adapt);
    EXPECT_GT(a.meanIou, 0.8);
    EXPECT_GT(a.minIou, 0.5);
    EXPECT_LT(f.meanIou, 0.5);
}

TEST(Adapt, LeavesAWellFittingBoxAlone)
{
    TrackerParams adapt;
    adapt.searchRadius = 16;
    adapt.adapt.enabled = true;
    for (std::uint32_t seed : {1u, 2u, 3u})
        EXPECT_GT(track(synth::defaultScene(360, 288, 80, 1, seed), adapt).meanIou, 0.9) << seed;
}

TEST(Adapt, HandComputedBorders)
{
    // 20x10 grey image: significant value 200 in columns 6..13 of rows 2..7, background 50
    // elsewhere.
    std::vector<std::uint8_t> img(20 * 10, 50);
    for (int y = 2; y < 8; ++y)
        for (int x = 6; x < 14; ++x)
            img[static_cast<std::size_t>(y) * 20 + x] = 200;
    const ImageView view = ImageView::packed(PixelFormat::GRAY8, img.data(), 20, 20, 10);
    ColorQuantizer q(PixelFormat::GRAY8, 8, ColorSpace::RGB);
    IndexMap map;
    q.quantize(view, view.bounds(), &map);
    std::vector<double> w(256, 0.1);
    w[200] = 20.0;
    AdaptParams p;
    p.enabled = true;
    p.maxStep = 2;
    p.minSize = 2;
    // Box columns 8..11 inside the bright band: left and right move out by 2, rows stay.
    EXPECT_EQ(adaptBorders(map, Box{8, 2, 4, 6}, w, p, view.bounds()), (Box{6, 2, 8, 6}));
    // Box columns 3..16 with 3 dark columns each side: both move in by 2 (the step limit).
    EXPECT_EQ(adaptBorders(map, Box{3, 2, 14, 6}, w, p, view.bounds()), (Box{5, 2, 10, 6}));
    // No significant pixel: unchanged.
    EXPECT_EQ(adaptBorders(map, Box{0, 0, 4, 4}, w, p, view.bounds()), (Box{0, 0, 4, 4}));
}

TEST(Scale, RingObjectShareHandComputed)
{
    // 6x4 grey image, k = 8: value 200 (the object's colour) in columns 0..2, 50 (the ring's) in
    // columns 3..5.
    std::vector<std::uint8_t> img(6 * 4, 50);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 3; ++x)
            img[static_cast<std::size_t>(y) * 6 + x] = 200;
    const ImageView view = ImageView::packed(PixelFormat::GRAY8, img.data(), 6, 6, 4);
    ColorQuantizer q(PixelFormat::GRAY8, 8, ColorSpace::RGB);
    IndexMap map;
    q.quantize(view, view.bounds(), &map);
    // H_T: 3 of colour 200, 1 of colour 50 (p_T = 3/4, 1/4); H_B: 1 of 200, 3 of 50.
    Histogram target(256, 0), background(256, 0);
    target[200] = 3;
    target[50] = 1;
    background[200] = 1;
    background[50] = 3;
    // P(object | 200) = (3/4) / (3/4 + 1/4) = 3/4; P(object | 50) = 1/4.
    const Box whole{0, 0, 6, 4};
    // Ring: the right half (12 pixels of colour 50).
    EXPECT_DOUBLE_EQ(ringObjectShare(map, whole, Box{0, 0, 3, 4}, target, background), 0.25);
    // Ring: the left half (colour 200).
    EXPECT_DOUBLE_EQ(ringObjectShare(map, whole, Box{3, 0, 3, 4}, target, background), 0.75);
    // Ring: columns 2 and 3 of rows 0..3 minus nothing else: box 2..3, inner empty of it.
    EXPECT_DOUBLE_EQ(
        ringObjectShare(map, Box{2, 0, 2, 4}, Box{0, 0, 0, 0}, target, background), 0.5);
    // A colour neither histogram holds counts 1/2; an empty ring gives 1/2.
    Histogram none(256, 0);
    EXPECT_DOUBLE_EQ(ringObjectShare(map, whole, Box{0, 0, 3, 4}, none, none), 0.5);
    EXPECT_DOUBLE_EQ(ringObjectShare(map, whole, whole, target, background), 0.5);
}

TEST(Scale, ColourCheckKeepsAPlainObjectsSizeAndFollowsGrowth)
{
    // A target of constant size on textured ground: with the colour check the box keeps its
    // size within 10 %; without it, nothing stops the template's creep. A growing target is
    // still followed with the check on.
    synth::SequenceSpec still = synth::defaultScene(360, 288, 90, 1, 101);
    TrackerParams on;
    TrackerParams off;
    off.scale.colorCheck = 0.0;
    const RunStats keep = track(still, on);
    const Box first = synth::SequenceGenerator(still).truth(0, 0);
    for (const TrackResult &r : keep.results) {
        EXPECT_LE(r.box.area(), first.area() * 1.1 * 1.1);
        EXPECT_GE(r.box.area(), first.area() / (1.1 * 1.1));
    }
    const RunStats creep = track(still, off);
    EXPECT_GT(keep.meanIou, creep.meanIou);

    synth::SequenceSpec grow = synth::defaultScene(360, 288, 90, 1, 103);
    grow.targets[0].growthX = 1.8;
    grow.targets[0].growthY = 1.8;
    grow.targets[0].vx = 0.5;
    grow.targets[0].vy = 0.3;
    const RunStats follow = track(grow, on);
    const Box start = synth::SequenceGenerator(grow).truth(0, 0);
    EXPECT_GT(follow.results.back().box.area(), start.area() * 1.5);
    EXPECT_GT(follow.meanIou, 0.6);
}

TEST(Lost, OccludedTwentyFramesThenBackElsewhere)
{
    synth::SequenceSpec s = synth::defaultScene(360, 288, 90, 1, 5);
    s.targets[0].vx = 2.5;
    s.targets[0].vy = 1.0;
    s.targets[0].occludedFrom = 30;
    s.targets[0].occludedTo = 50;
    TrackerParams p;
    p.searchRadius = 12;
    const RunStats r = track(s, p);
    int lostAt = -1, backAt = -1;
    for (std::size_t i = 0; i < r.results.size(); ++i) {
        if (r.results[i].event == TargetEvent::Lost)
            lostAt = static_cast<int>(i) + 1;
        if (r.results[i].event == TargetEvent::Reacquired)
            backAt = static_cast<int>(i) + 1;
    }
    EXPECT_GE(lostAt, 30);
    EXPECT_LE(lostAt, 33);
    EXPECT_GE(backAt, 50); // it reappears 50 px from where it vanished, beyond m = 12
    EXPECT_LE(backAt, 54);
    synth::SequenceGenerator gen(s);
    for (int n = backAt; n < 90; ++n)
        EXPECT_GT(overlap(r.results[static_cast<std::size_t>(n - 1)].box, gen.truth(0, n)), 0.5)
            << n;
}

// A 160x120 textured frame with, if `parts` says so, a 20x20 target at (x, 50): a red top half
// (parts & 1) and a blue bottom half (parts & 2).
std::vector<std::uint8_t> halvesFrame(int x, int parts)
{
    std::vector<std::uint8_t> f(160 * 120 * 3);
    for (int y = 0; y < 120; ++y)
        for (int i = 0; i < 160; ++i) {
            const int v = 90 + static_cast<int>((i * 7 + y * 13 + (i * y) % 17) % 40);
            for (int c = 0; c < 3; ++c)
                f[(static_cast<std::size_t>(y) * 160 + i) * 3 + c] = static_cast<std::uint8_t>(v);
        }
    for (int y = 50; y < 70; ++y)
        for (int i = x; i < x + 20; ++i) {
            const bool top = y < 60;
            if (!(parts & (top ? 1 : 2)))
                continue;
            std::uint8_t *p = &f[(static_cast<std::size_t>(y) * 160 + i) * 3];
            p[0] = top ? 220 : 30;
            p[1] = 30;
            p[2] = top ? 30 : 220;
        }
    return f;
}

TEST(Lost, PutBackWhereItWasLastSureEnoughToRegain)
{
    // Six frames of the whole target at x = 60; one frame where only its red half shows, 8 px
    // to the right (the box follows it, with a confidence between lost-threshold and
    // reacquire-threshold); then it is gone. Lost, the box goes back to x = 60, the last frame
    // sure enough to have regained it, not to the doubtful frame's x = 68.
    TrackerParams p;
    p.searchRadius = 16;
    Tracker t(p);
    auto view = [](const std::vector<std::uint8_t> &f) {
        return ImageView::packed(PixelFormat::RGB, f.data(), 160 * 3, 160, 120);
    };
    const auto whole = halvesFrame(60, 3);
    ASSERT_TRUE(t.init(view(whole), Box{60, 50, 20, 20}));
    TrackResult r;
    for (int n = 0; n < 5; ++n)
        ASSERT_TRUE(t.update(view(whole), &r));
    EXPECT_EQ(r.box.x, 60);
    const auto half = halvesFrame(68, 1);
    ASSERT_TRUE(t.update(view(half), &r));
    EXPECT_GE(r.box.x, 66);
    ASSERT_GE(r.confidence, p.lostThreshold);
    ASSERT_LT(r.confidence, p.reacquireThreshold);
    const auto gone = halvesFrame(0, 0);
    int lostAt = -1;
    for (int n = 0; n < 4; ++n) {
        ASSERT_TRUE(t.update(view(gone), &r));
        if (r.event == TargetEvent::Lost)
            lostAt = n;
        if (lostAt >= 0) {
            EXPECT_EQ(r.state, TargetState::Lost);
            EXPECT_EQ(r.box, (Box{60, 50, 20, 20})) << n;
        }
    }
    EXPECT_EQ(lostAt, p.lostAfterFrames - 1);
}

TEST(Lost, SmallTargetFoundFarAwayByTheCoarseSearch)
{
    // A 12x16 target hidden for 15 frames reappears about 90 px from where it vanished, far
    // beyond m = 12: the coarse search (every 3rd pixel, the finest step a 12-pixel box allows)
    // must still see its colours.
    synth::SequenceSpec s = synth::defaultScene(360, 288, 70, 1, 5);
    s.targets[0].width = 12;
    s.targets[0].height = 16;
    s.targets[0].x0 = 60;
    s.targets[0].y0 = 120;
    s.targets[0].vx = 6.0;
    s.targets[0].vy = 0.0;
    s.targets[0].wobbleX = 0;
    s.targets[0].wobbleY = 0;
    s.targets[0].occludedFrom = 20;
    s.targets[0].occludedTo = 35;
    TrackerParams p;
    p.searchRadius = 12;
    const RunStats r = track(s, p);
    int lostAt = -1, backAt = -1;
    for (std::size_t i = 0; i < r.results.size(); ++i) {
        if (r.results[i].event == TargetEvent::Lost && lostAt < 0)
            lostAt = static_cast<int>(i) + 1;
        if (r.results[i].event == TargetEvent::Reacquired && backAt < 0)
            backAt = static_cast<int>(i) + 1;
    }
    EXPECT_GE(lostAt, 20);
    EXPECT_LE(lostAt, 25);
    EXPECT_GE(backAt, 35);
    EXPECT_LE(backAt, 45);
    synth::SequenceGenerator gen(s);
    ASSERT_GT(backAt, 0);
    for (int n = backAt; n < 70; ++n)
        EXPECT_GT(overlap(r.results[static_cast<std::size_t>(n - 1)].box, gen.truth(0, n)), 0.3)
            << n;
}

TEST(Template, AdaptiveWeightFollowsTheClearerCue)
{
    // Fixed: the template's share is the set weight on every frame. Adaptive: it moves with how
    // clearly each cue picks a place, stays in 0..1, and the confidence keeps its meaning (the
    // fused score over the same weights applied to the typical cue values).
    synth::SequenceSpec s = smoothScene(2);
    TrackerParams fixed;
    fixed.searchRadius = 16;
    fixed.templateCue.adaptiveWeight = false;
    TrackerParams adaptive = fixed;
    adaptive.templateCue.adaptiveWeight = true;
    bool moved = false;
    for (const TrackResult &r : track(s, fixed).results)
        EXPECT_DOUBLE_EQ(r.templateWeight, fixed.templateCue.weight);
    const RunStats a = track(s, adaptive);
    for (const TrackResult &r : a.results) {
        EXPECT_GE(r.templateWeight, 0.0);
        EXPECT_LE(r.templateWeight, 1.0);
        moved |= std::abs(r.templateWeight - adaptive.templateCue.weight) > 0.01;
        EXPECT_GT(r.confidence, 0.5);
    }
    EXPECT_TRUE(moved);
    EXPECT_GT(a.meanIou, 0.8);
}

TEST(Lost, ModelIsFrozenWhileLost)
{
    synth::SequenceSpec s = synth::defaultScene(360, 288, 40, 1, 5);
    s.targets[0].occludedFrom = 10;
    s.targets[0].occludedTo = 40;
    synth::SequenceGenerator gen(s);
    std::vector<std::uint8_t> rgb;
    gen.render(0, rgb);
    const ImageView view = ImageView::packed(PixelFormat::RGB, rgb.data(), 360 * 3, 360, 288);
    Tracker t;
    ASSERT_TRUE(t.init(view, gen.truth(0, 0)));
    const void *frozen = nullptr;
    for (int n = 1; n < 40; ++n) {
        gen.render(n, rgb);
        TrackResult r;
        ASSERT_TRUE(t.update(view, &r));
        if (t.state() == TargetState::Lost) {
            if (!frozen)
                frozen = t.model().weights.get();
            EXPECT_EQ(t.model().weights.get(), frozen) << n; // nothing learned from the wrong place
            if (r.event != TargetEvent::Lost) {
                EXPECT_GT(r.radius, 50); // the search widens after the frame it was lost in
            }
        }
    }
    EXPECT_EQ(t.state(), TargetState::Lost);
    EXPECT_NE(frozen, nullptr);
}

TEST(Lost, LeavingTheFrameIsLostNotBackground)
{
    synth::SequenceSpec s = synth::defaultScene(360, 288, 70, 1, 6);
    s.targets[0].x0 = 200;
    s.targets[0].y0 = 120;
    s.targets[0].vx = 6;
    s.targets[0].vy = 0;
    s.targets[0].bounce = false;
    TrackerParams p;
    p.searchRadius = 16;
    const RunStats r = track(s, p);
    synth::SequenceGenerator gen(s);
    int gone = -1;
    for (int n = 1; n < 70; ++n)
        if (gone < 0 && gen.truth(0, n).empty())
            gone = n;
    ASSERT_GT(gone, 0);
    ASSERT_LT(gone, 50);
    // A few frames after it has left it is lost, and stays lost.
    for (int n = gone + 4; n < 70; ++n)
        EXPECT_EQ(r.results[static_cast<std::size_t>(n - 1)].state, TargetState::Lost) << n;
}

TEST(Auto, ChoosesParticlesForSlowTargetsAndExhaustiveForFastOnes)
{
    auto usage = [](const synth::SequenceSpec &spec, const TrackerParams &params) {
        synth::SequenceGenerator gen(spec);
        std::vector<std::uint8_t> rgb;
        gen.render(0, rgb);
        const ImageView view = ImageView::packed(
            PixelFormat::RGB, rgb.data(), spec.width * 3, spec.width, spec.height);
        Tracker t(params);
        EXPECT_TRUE(t.init(view, gen.truth(0, 0)));
        int particleFrames = 0;
        for (int n = 1; n < spec.frames; ++n) {
            gen.render(n, rgb);
            TrackResult r;
            EXPECT_TRUE(t.update(view, &r));
            particleFrames += t.usedParticles() ? 1 : 0;
        }
        return static_cast<double>(particleFrames) / (spec.frames - 1);
    };
    TrackerParams automatic;
    automatic.searchRadius = 40;
    automatic.method = SearchMethod::Auto;
    automatic.scale.enabled = false; // positions compared: the size stays the truth's
    // The motion bound is on (the default): its reach grows with the smoothed length of the
    // target's steps too, so the erratic target (whose velocity averages out) is regained; with
    // the velocity's length alone, around the place it predicted, it was not (mean IoU 0.15).
    ASSERT_EQ(automatic.motionBound, 0.7);
    EXPECT_GT(usage(smoothScene(1), automatic), 0.85);
    EXPECT_LT(usage(erraticScene(1), automatic), 0.5);
    // On the erratic target it is a compromise: far better than the particle filter alone,
    // not as good as the exhaustive search alone (docs/benchmarks.md gives the figures).
    TrackerParams particle = automatic;
    particle.method = SearchMethod::Particle;
    const double autoIou = track(erraticScene(1), automatic).meanIou;
    EXPECT_GT(autoIou, 0.75);
    EXPECT_GT(autoIou, track(erraticScene(1), particle).meanIou + 0.2);
    EXPECT_GT(track(smoothScene(1), automatic).meanIou, 0.95);
}
