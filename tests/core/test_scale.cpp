// SPDX-License-Identifier: LGPL-2.1-or-later
// The scale estimator and the regain reach on hand-checked cases: when an estimate is due, the
// size limits, the three-size probe on a patch the filter learned, the reach's growth.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "colorhisttrack/scale.h"
#include "colorhisttrack/tracker.h"

using namespace cht;

TEST(ScaleEstimator, IntervalCountsTrackedFramesAndAChangeIsEstimatedAgainAtOnce)
{
    ScaleParams p;
    p.interval = 3;
    ScaleEstimator s;
    s.reset();
    // Frames since the last estimate 0, 1, 2: due at the third.
    EXPECT_FALSE(s.countFrame(p));
    EXPECT_FALSE(s.countFrame(p));
    EXPECT_TRUE(s.countFrame(p));
    // The estimate (estimate() starts a new interval) kept the size: two frames without one.
    s.reset();
    EXPECT_FALSE(s.countFrame(p));
    s.changed(p); // a size that changed is estimated again in the next frame
    EXPECT_TRUE(s.countFrame(p));
    p.interval = 1;
    s.reset();
    for (int i = 0; i < 4; ++i)
        EXPECT_TRUE(s.countFrame(p));
}

TEST(ScaleEstimator, SizeLimits)
{
    ScaleParams p; // minSize 6
    EXPECT_TRUE(ScaleEstimator::fits(p, 10, 6, 1.0, 100, 100));
    EXPECT_FALSE(ScaleEstimator::fits(p, 10, 6, 0.99, 100, 100)); // 5.94 < 6
    EXPECT_TRUE(ScaleEstimator::fits(p, 100, 50, 1.0, 100, 100));
    EXPECT_FALSE(ScaleEstimator::fits(p, 100, 50, 1.01, 100, 100)); // 101 wider than the frame
    EXPECT_FALSE(ScaleEstimator::fits(p, 50, 100, 1.01, 200, 100)); // 101 taller
}

// The plain reference: the peak response at each of the three sizes, the changes penalised.
double referencePeak(const ImageView &img, const CorrelationFilter &filter, PatchGeometry g,
    double scale, double penalty)
{
    g.width *= scale;
    g.height *= scale;
    FeatureMap f;
    extractFeatures(img, g, &f);
    std::vector<float> response;
    filter.respond(f, &response);
    return *std::max_element(response.begin(), response.end()) * penalty;
}

TEST(ScaleEstimator, ChoosesTheBestPenalisedPeakAndKeepsTheCurrentPatch)
{
    // A bright square on grey; the filter learns the patch around it. The estimate equals the
    // reference's choice among 1 / step, 1 and step, and the kept patch is the current size's.
    const int w = 96, h = 96;
    std::vector<std::uint8_t> grey(static_cast<std::size_t>(w) * h, 60);
    for (int y = 36; y < 60; ++y)
        for (int x = 36; x < 60; ++x)
            grey[static_cast<std::size_t>(y) * w + x]
                = static_cast<std::uint8_t>(150 + (x * 7 + y * 13) % 90);
    const ImageView img = ImageView::packed(PixelFormat::GRAY8, grey.data(), w, w, h);
    PatchGeometry unit;
    unit.centerX = 48;
    unit.centerY = 48;
    unit.width = 48;
    unit.height = 48;
    unit.gridWidth = 16;
    unit.gridHeight = 16;
    unit.cell = 4;
    FeatureMap features;
    extractFeatures(img, unit, &features);
    CorrelationFilter filter;
    filter.init(features, 8, 8, CorrelationParams{});
    for (const double penalty : {0.98, 0.5, 1.2}) {
        ScaleParams p;
        p.penalty = penalty;
        ScaleEstimator s;
        PatchFeatures stay;
        const ScaleEstimate e = s.estimate(img, filter, unit, 1.0, p, &stay);
        const double small = referencePeak(img, filter, unit, 1.0 / p.step, penalty);
        const double same = referencePeak(img, filter, unit, 1.0, 1.0);
        const double large = referencePeak(img, filter, unit, p.step, penalty);
        const double best = std::max({small, same, large});
        EXPECT_EQ(e.peak, best) << penalty;
        EXPECT_EQ(e.stayPeak, same);
        EXPECT_EQ(e.factor, best == small ? 1.0 / p.step : best == same ? 1.0 : p.step);
        EXPECT_EQ(e.clear(), e.factor != 1.0 && best * penalty > same);
        ASSERT_TRUE(stay.valid);
        EXPECT_EQ(stay.geometry, unit);
        EXPECT_EQ(stay.features.data, features.data);
        if (penalty == 0.5) {
            EXPECT_EQ(e.factor, 1.0); // halved, no change can win
        }
    }
    // At scale 2 the probe's patches are twice as large: the kept one says so.
    ScaleEstimator s;
    PatchFeatures stay;
    s.estimate(img, filter, unit, 2.0, ScaleParams{}, &stay);
    EXPECT_EQ(stay.geometry.width, 96.0);
    EXPECT_EQ(stay.geometry.height, 96.0);
}

TEST(RegainReach, GrowsWithTheFramesLostAndTheSpeed)
{
    // Bound 0.7 of a 40x90 box (mean side 60): 42 pixels at once, whatever the motion.
    EXPECT_DOUBLE_EQ(regainReach(0.7, 60.0, 0, 3.0, 4.0), 42.0);
    // 10 frames later, drifting at 2 px a frame in steps of 3: 42 + 10 * (60 / 50 + 2 + 3) = 104.
    EXPECT_DOUBLE_EQ(regainReach(0.7, 60.0, 10, 2.0, 3.0), 104.0);
    // An erratic target (no drift, steps of 5) still reaches 5 px a frame farther.
    EXPECT_DOUBLE_EQ(regainReach(0.7, 60.0, 10, 0.0, 5.0), 104.0);
    EXPECT_DOUBLE_EQ(regainReach(0.0, 60.0, 10, 0.0, 0.0), 12.0);
}
