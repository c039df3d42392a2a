// SPDX-License-Identifier: LGPL-2.1-or-later
// The benchmark's OTB metrics on hand-computed cases.
#include <gtest/gtest.h>

#include <cmath>

#include "metrics.h"

using namespace chtbench;

TEST(Metrics, IouAndCentreError)
{
    EXPECT_DOUBLE_EQ(iou({0, 0, 10, 10}, {0, 0, 10, 10}), 1.0);
    EXPECT_DOUBLE_EQ(iou({0, 0, 10, 10}, {5, 0, 10, 10}), 50.0 / 150.0);
    EXPECT_DOUBLE_EQ(iou({0, 0, 10, 10}, {20, 20, 5, 5}), 0.0);
    RectF invalid{0, 0, 10, 10, false};
    EXPECT_DOUBLE_EQ(iou(invalid, {0, 0, 10, 10}), 0.0);
    EXPECT_DOUBLE_EQ(centreError({0, 0, 10, 10}, {3, 4, 10, 10}), 5.0);
    EXPECT_TRUE(std::isinf(centreError(invalid, {0, 0, 1, 1})));
}

TEST(Metrics, KnownIouSeriesGivesKnownAuc)
{
    // Frame 0 is not scored. Frames 1..4 have IoU 1, 0.5, 0.25 and 0 (boxes built for it).
    const std::vector<RectF> truth
        = {{0, 0, 10, 10}, {0, 0, 10, 10}, {0, 0, 10, 10}, {0, 0, 10, 10}, {0, 0, 10, 10}};
    const std::vector<RectF> boxes
        = {{50, 50, 1, 1}, {0, 0, 10, 10}, {0, 0, 10, 5}, {0, 0, 5, 5}, {40, 40, 10, 10}};
    const Scores s = score(truth, boxes);
    EXPECT_EQ(s.frames, 4);
    // success(t) = share of IoU > t: t=0 -> 3/4; t in [0.05, 0.2] -> 3/4; t in [0.25, 0.45] -> 2/4
    // (0.25 is not > 0.25); t in [0.5, 0.95] -> 1/4; t = 1 -> 0.
    EXPECT_DOUBLE_EQ(s.success[0], 0.75);
    EXPECT_DOUBLE_EQ(s.success[4], 0.75);
    EXPECT_DOUBLE_EQ(s.success[5], 0.5);
    EXPECT_DOUBLE_EQ(s.success[10], 0.25);
    EXPECT_DOUBLE_EQ(s.success[20], 0.0);
    // AUC = (5 * 0.75 + 5 * 0.5 + 10 * 0.25 + 0) / 21.
    EXPECT_NEAR(s.auc, (5 * 0.75 + 5 * 0.5 + 10 * 0.25) / 21.0, 1e-12);
    // Centre errors: 0, 2.5, 3.54, 56.6 -> three within 20 px.
    EXPECT_DOUBLE_EQ(s.precision20, 0.75);
    EXPECT_NEAR(s.meanOverlap, (1 + 0.5 + 0.25 + 0) / 4, 1e-12);
}

TEST(Metrics, InvisibleFramesAreNotScoredAndAveragesArePerSequence)
{
    std::vector<RectF> truth = {{0, 0, 10, 10}, {0, 0, 10, 10, false}, {0, 0, 10, 10}};
    std::vector<RectF> boxes = {{0, 0, 10, 10}, {90, 90, 1, 1}, {0, 0, 10, 10}};
    const Scores a = score(truth, boxes);
    EXPECT_EQ(a.frames, 1);
    EXPECT_DOUBLE_EQ(a.auc, 20.0 / 21.0); // IoU 1 is > every threshold but 1
    const Scores b = score({{0, 0, 1, 1}, {0, 0, 10, 10}}, {{0, 0, 1, 1}, {50, 50, 10, 10}});
    EXPECT_DOUBLE_EQ(b.auc, 0.0);
    EXPECT_NEAR(average({a, b}).auc, 10.0 / 21.0, 1e-12);
}

TEST(Metrics, GroundTruthFormats)
{
    std::string error;
    auto boxes = parseGroundTruth("1,2,3,4\n5\t6\t7\t8\r\n9 10 11 12\nNaN,NaN,NaN,NaN\n\n", &error);
    ASSERT_TRUE(boxes) << error;
    ASSERT_EQ(boxes->size(), 4u);
    EXPECT_DOUBLE_EQ((*boxes)[0].x, 0.0); // 1-based to 0-based
    EXPECT_DOUBLE_EQ((*boxes)[1].w, 7.0);
    EXPECT_DOUBLE_EQ((*boxes)[2].y, 9.0);
    EXPECT_FALSE((*boxes)[3].valid);
    EXPECT_FALSE(parseGroundTruth("1,2,3\n", &error));
    EXPECT_NE(error.find("line 1"), std::string::npos);
    EXPECT_FALSE(parseGroundTruth("1,2,x,4\n", &error));
}

TEST(Metrics, Spread)
{
    const Spread s = spread({5, 1, 3, 2, 4});
    EXPECT_DOUBLE_EQ(s.median, 3.0);
    EXPECT_DOUBLE_EQ(s.p10, 1.4);
    EXPECT_DOUBLE_EQ(s.p90, 4.6);
}

TEST(Metrics, SpreadTail)
{
    // 1..100: p99 at position 0.99 * 99 = 98.01 between 99 and 100.
    std::vector<double> v;
    for (int i = 100; i >= 1; --i)
        v.push_back(i);
    const Spread s = spread(v);
    EXPECT_NEAR(s.p99, 99.01, 1e-9);
    EXPECT_DOUBLE_EQ(s.max, 100.0);
    EXPECT_DOUBLE_EQ(s.mean, 50.5);
    EXPECT_EQ(s.count, 100);
    EXPECT_EQ(spread({}).count, 0);
}

TEST(Metrics, FramesWithoutABoxAreMisses)
{
    // As chtbench scores an element's output: frames whose buffer carries no ROI meta come as
    // invalid boxes and count as overlap 0, centre error infinite.
    const std::vector<RectF> truth = {{0, 0, 10, 10}, {0, 0, 10, 10}, {0, 0, 10, 10}};
    const std::vector<RectF> boxes = {{0, 0, 10, 10}, {0, 0, 0, 0, false}, {0, 0, 10, 10}};
    const Scores s = score(truth, boxes);
    EXPECT_EQ(s.frames, 2);
    EXPECT_DOUBLE_EQ(s.success[0], 0.5);
    EXPECT_NEAR(s.auc, 0.5 * 20 / 21.0, 1e-12);
    EXPECT_DOUBLE_EQ(s.precision20, 0.5);
}

TEST(Metrics, MotTruthIsPerFrameAndZeroBased)
{
    std::string error;
    const auto t = parseMotTruth("1,9,11,21,5,6,1,-1,-1,-1\n3,4,1,1,2,2,1,-1,-1,-1\n"
                                 "3,5,1,1,2,2,0,-1,-1,-1\n",
        &error);
    ASSERT_TRUE(t) << error;
    ASSERT_EQ(t->size(), 3u);
    ASSERT_EQ((*t)[0].size(), 1u);
    EXPECT_EQ((*t)[0][0].id, 9);
    EXPECT_DOUBLE_EQ((*t)[0][0].box.x, 10);
    EXPECT_DOUBLE_EQ((*t)[0][0].box.y, 20);
    EXPECT_TRUE((*t)[1].empty());
    ASSERT_EQ((*t)[2].size(), 1u); // the conf-0 line is an ignored region
    EXPECT_FALSE(parseMotTruth("1,2,3\n", &error));
    EXPECT_FALSE(parseMotTruth("0,1,1,1,2,2,1\n", &error)); // frames count from 1
    EXPECT_FALSE(parseMotTruth("1,0,1,1,2,2,1\n", &error)); // ids too
    EXPECT_FALSE(parseMotTruth("99999999,1,1,1,2,2,1\n", &error)); // would allocate 1e8 frames
    EXPECT_FALSE(parseMotTruth("1,1,nan,1,2,2,1\n", &error));
    EXPECT_FALSE(parseMotTruth("", &error));
}

TEST(Metrics, MotIdentityScoresByHand)
{
    // Person 1 at x 0 on frames 0-3, person 2 at x 20 on frames 0-2 (gone on frame 3).
    const RectF p1{0, 0, 10, 10}, p2{20, 0, 10, 10}, none{0, 0, 0, 0, false};
    MotTruth truth(4);
    for (int n = 0; n < 4; ++n) {
        truth[n].push_back({1, p1});
        if (n < 3)
            truth[n].push_back({2, p2});
    }
    // Track of person 1 from frame 0: right on 1, on person 2 on 2 (FP, FN, on another, a
    // switch), nothing on 3 (FN). Track of person 2 from frame 1: right on 2, shown on 3 where
    // person 2 is gone (FP, on nobody).
    const std::vector<MotTrack> tracks = {{1, 0, {p1, p1, p2, none}}, {2, 1, {none, p2, p2, p2}}};
    const MotScores s = scoreMot(truth, tracks);
    EXPECT_EQ(s.tp, 2);
    EXPECT_EQ(s.fp, 2);
    EXPECT_EQ(s.fn, 2);
    EXPECT_EQ(s.shown, 4);
    EXPECT_EQ(s.onOther, 1);
    EXPECT_EQ(s.switches, 1);
    EXPECT_DOUBLE_EQ(s.idf1, 0.5);
    EXPECT_DOUBLE_EQ(s.onOtherShare, 0.25);
}

TEST(Metrics, LongTermScoresByHand)
{
    // Frame 0 is the start. Frames 1-4: visible, box IoU 1; visible, box IoU 1/3 (8 px off a
    // 16 px square... see below); visible, no box; invisible, a box shown (wrong).
    const RectF sq{0, 0, 16, 16}, off{8, 0, 16, 16}, none{0, 0, 0, 0, false};
    const RectF hidden{0, 0, 0, 0, false};
    const std::vector<RectF> truth = {sq, sq, sq, sq, hidden, sq};
    const std::vector<RectF> boxes = {sq, sq, off, none, sq, RectF{40, 40, 16, 16}};
    const LongTermScores s = longTerm(truth, boxes);
    // Shown on frames 1, 2, 4, 5: IoU 1, 1/3, 0 (hidden), 0 (far away): precision 4/3 / 4.
    EXPECT_EQ(s.shown, 4);
    EXPECT_EQ(s.wrong, 2);
    EXPECT_NEAR(s.precision, (1 + 1.0 / 3) / 4, 1e-12);
    // Visible on 1, 2, 3, 5: IoU 1, 1/3, 0 (no box), 0: recall 4/3 / 4.
    EXPECT_EQ(s.visible, 4);
    EXPECT_NEAR(s.recall, (1 + 1.0 / 3) / 4, 1e-12);
    EXPECT_NEAR(s.f, (1 + 1.0 / 3) / 4, 1e-12);
    EXPECT_DOUBLE_EQ(wrongShare(s), 0.5);
    // A set: means of precision and recall, f of the means, wrong boxes pooled.
    LongTermScores perfect;
    perfect.precision = perfect.recall = perfect.f = 1;
    perfect.shown = perfect.visible = 4;
    const LongTermScores set = averageLongTerm({s, perfect});
    const double p = ((1 + 1.0 / 3) / 4 + 1) / 2;
    EXPECT_NEAR(set.precision, p, 1e-12);
    EXPECT_NEAR(set.f, p, 1e-12);
    EXPECT_EQ(set.wrong, 2);
    EXPECT_EQ(set.shown, 8);
    EXPECT_DOUBLE_EQ(wrongShare(set), 0.25);
}

TEST(Metrics, ReliabilityBinsTheShownBoxesByConfidence)
{
    // Frame 0 is the start (not counted). Frames 1-6: IoU 1 at 0.95; IoU 1/3 at 0.9 (the last
    // bin's edge); no box; a box on the hidden target at 0.6; a box far away at 0.2; IoU 1 at
    // exactly 1.0 (the last bin includes 1).
    const RectF sq{0, 0, 16, 16}, off{8, 0, 16, 16}, none{0, 0, 0, 0, false};
    const std::vector<RectF> truth = {sq, sq, sq, sq, none, sq, sq};
    const std::vector<RectF> boxes = {sq, sq, off, none, sq, RectF{40, 40, 16, 16}, sq};
    const std::vector<double> conf = {1.0, 0.95, 0.9, 0.0, 0.6, 0.2, 1.0};
    const Reliability r = reliability(truth, boxes, conf);
    EXPECT_EQ(r.bins[0].shown, 1); // [0, 0.5): the far box
    EXPECT_EQ(r.bins[0].overlapping, 0);
    EXPECT_EQ(r.bins[1].shown, 1); // [0.5, 0.7): the box on the hidden target
    EXPECT_EQ(r.bins[1].overlapping, 0);
    EXPECT_EQ(r.bins[2].shown, 0); // [0.7, 0.9)
    EXPECT_EQ(r.bins[3].shown, 3); // [0.9, 1]: IoU 1, 1/3, 1
    EXPECT_EQ(r.bins[3].overlapping, 3);
    EXPECT_EQ(r.bins[3].half, 2);
    Reliability sum = r;
    sum.add(r);
    EXPECT_EQ(sum.bins[3].shown, 6);
    EXPECT_EQ(sum.bins[3].half, 4);
    // Confidences missing for the later frames: those boxes are not counted.
    EXPECT_EQ(reliability(truth, boxes, {1.0, 0.95}).bins[3].shown, 1);
    EXPECT_EQ(reliability(truth, boxes, {1.0, -1, -1, -1, -1, -1, -1}).bins[0].shown, 0);
}
