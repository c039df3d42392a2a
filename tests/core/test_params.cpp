// SPDX-License-Identifier: LGPL-2.1-or-later
// The parameter header: equality over every field, validation that names the bad value, and
// repair that refuses only the bad values.
#include <gtest/gtest.h>

#include <cmath>

#include "colorhisttrack/params.h"

using namespace cht;

namespace
{
bool mentions(const std::vector<ParamProblem> &problems, const std::string &text)
{
    for (const ParamProblem &p : problems)
        if (p.message.find(text) != std::string::npos)
            return true;
    return false;
}
} // namespace

TEST(Params, TieNamesEveryField)
{
    // The static_asserts in params.h already refuse to build otherwise; these pin the counts
    // the field counter finds, so that the counter itself is checked.
    EXPECT_EQ(fieldCount<WeightParams>(), 2u);
    EXPECT_EQ(fieldCount<AdaptParams>(), 4u);
    EXPECT_EQ(fieldCount<ParticleParams>(), 6u);
    EXPECT_TRUE(tiesEveryField<TrackerParams>());
}

// Defect: sameParams compared fields by hand and left out particle.autoMaxSpeed, so a change
// of auto-max-speed while playing never reached the trackers.
TEST(Params, EqualityCoversEveryField)
{
    const TrackerParams base;
    EXPECT_EQ(base, TrackerParams{});
    auto differs = [&](auto change) {
        TrackerParams p;
        change(p);
        return p != base;
    };
    EXPECT_TRUE(differs([](TrackerParams &p) { p.particle.autoMaxSpeed = 9.0; }));
    EXPECT_TRUE(differs([](TrackerParams &p) { p.particle.sharpness = 2.0; }));
    EXPECT_TRUE(differs([](TrackerParams &p) { p.particle.velocityNoise = 3.0; }));
    EXPECT_TRUE(differs([](TrackerParams &p) { p.adapt.minSize = 3; }));
    EXPECT_TRUE(differs([](TrackerParams &p) { p.weights.gaussSigma = 2.0; }));
    EXPECT_TRUE(differs([](TrackerParams &p) { p.maxLostFrames = 7; }));
    EXPECT_TRUE(differs([](TrackerParams &p) { p.method = SearchMethod::Auto; }));
}

TEST(Params, RelearnOnlyForModelFields)
{
    TrackerParams a, b;
    b.particle.autoMaxSpeed = 1.0;
    b.lostThreshold = 0.1;
    EXPECT_FALSE(paramsNeedRelearn(a, b));
    b.weights.gaussSigma = 3.0;
    EXPECT_TRUE(paramsNeedRelearn(a, b));
    b = a;
    b.searchRadius = 10; // b = m follows m
    EXPECT_TRUE(paramsNeedRelearn(a, b));
    b.backgroundBorder = 50;
    EXPECT_FALSE(paramsNeedRelearn(a, b));
}

TEST(Params, ValidationNamesTheValue)
{
    TrackerParams p;
    EXPECT_TRUE(checkParams(p, PixelFormat::RGB).empty());
    p.learnThreshold = 1.5;
    const auto problems = checkParams(p, PixelFormat::RGB);
    ASSERT_EQ(problems.size(), 1u);
    EXPECT_EQ(problems[0].field, "learnThreshold");
    EXPECT_NE(problems[0].message.find("1.5"), std::string::npos) << problems[0].message;
    EXPECT_FALSE(validateParams(p, PixelFormat::RGB));
    p = {};
    p.weights.gaussSigma = NAN;
    EXPECT_TRUE(mentions(checkParams(p, PixelFormat::RGB), "gauss sigma"));
    p = {};
    p.templateCue.colorFloor = -0.25;
    const auto floor = checkParams(p, PixelFormat::RGB);
    ASSERT_EQ(floor.size(), 1u);
    EXPECT_EQ(floor[0].field, "templateCue.colorFloor");
    EXPECT_NE(floor[0].message.find("-0.25"), std::string::npos) << floor[0].message;
    p = {};
    p.scale.colorCheck = 1.5;
    EXPECT_TRUE(mentions(checkParams(p, PixelFormat::RGB), "scale colour check"));
    p = {};
    p.local.radius = -3;
    EXPECT_TRUE(mentions(checkParams(p, PixelFormat::RGB), "local search radius -3"));
    p = {};
    p.local.widenBelow = 2;
    EXPECT_TRUE(mentions(checkParams(p, PixelFormat::RGB), "widen-below 2"));
    p = {};
    p.local.speedFactor = -1;
    EXPECT_TRUE(mentions(checkParams(p, PixelFormat::RGB), "speed factor -1"));
    p = {};
    p.scale.interval = 0;
    EXPECT_TRUE(mentions(checkParams(p, PixelFormat::RGB), "scale interval 0"));
    p = {};
    p.templateCue.maxUpsample = -1;
    EXPECT_TRUE(mentions(checkParams(p, PixelFormat::RGB), "max upsample -1"));
}

// Defect: one bad setting reset all the others. color-bits=8 is invalid on RGB (24-bit
// histograms) but search-radius=0 is fine and must stay.
TEST(Params, RepairRefusesTheBadValueAlone)
{
    TrackerParams p;
    p.searchRadius = 0;
    p.colorBits = 8;
    p.learnThreshold = 0.2;
    const auto problems = repairParams(&p, PixelFormat::RGB, TrackerParams{});
    ASSERT_EQ(problems.size(), 1u);
    EXPECT_EQ(problems[0].field, "colorBits");
    EXPECT_EQ(p.colorBits, 4);
    EXPECT_EQ(p.searchRadius, 0);
    EXPECT_EQ(p.learnThreshold, 0.2);
    EXPECT_TRUE(checkParams(p, PixelFormat::RGB).empty());
    // The same k is fine on grey frames.
    TrackerParams grey;
    grey.colorBits = 8;
    EXPECT_TRUE(repairParams(&grey, PixelFormat::GRAY8, TrackerParams{}).empty());
    EXPECT_EQ(grey.colorBits, 8);
}

// Defect: lost-threshold above reacquire-threshold was accepted and flapped every frame.
TEST(Params, ContradictoryThresholdsAreRefused)
{
    TrackerParams p;
    p.lostThreshold = 1.0;
    p.searchRadius = 12;
    const auto problems = checkParams(p, PixelFormat::RGB);
    ASSERT_EQ(problems.size(), 1u);
    EXPECT_NE(problems[0].message.find("lost threshold 1 is above the reacquire threshold 0.5"),
        std::string::npos)
        << problems[0].message;
    TrackerParams fallback;
    fallback.lostThreshold = 0.2;
    fallback.reacquireThreshold = 0.4;
    repairParams(&p, PixelFormat::RGB, fallback);
    EXPECT_EQ(p.lostThreshold, 0.2);
    EXPECT_EQ(p.reacquireThreshold, 0.4);
    EXPECT_EQ(p.searchRadius, 12);
    // Equal thresholds are consistent.
    p.lostThreshold = p.reacquireThreshold = 0.5;
    EXPECT_TRUE(checkParams(p, PixelFormat::RGB).empty());
}
