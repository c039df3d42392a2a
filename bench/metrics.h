// SPDX-License-Identifier: LGPL-2.1-or-later
// OTB-2015 metrics (success AUC over 21 overlap thresholds, precision at 20 px, mean overlap)
// and the OTB ground-truth format. No OpenCV, no GStreamer: tested on hand-computed cases.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "colorhisttrack/types.h"

namespace chtbench
{

// A box in floating point pixels (OTB boxes may be fractional); `valid` is false for the
// NaN,NaN,NaN,NaN frames where the target is not visible.
struct RectF {
    double x = 0, y = 0, w = 0, h = 0;
    bool valid = true;
};

double iou(const RectF &a, const RectF &b);
double centreError(const RectF &a, const RectF &b);

constexpr int kSuccessThresholds = 21; // 0, 0.05, ..., 1

struct Scores {
    std::vector<double> success; // fraction of frames with IoU > t, t = i / 20
    std::vector<double> precision; // fraction of frames with centre error <= d, d = 0..50 px
    double auc = 0; // mean of the success curve
    double precision20 = 0; // precision at 20 px
    double meanOverlap = 0;
    int frames = 0; // frames scored
};

// Scores a tracker's boxes against ground truth. Frame 0 (the initialisation) and frames whose
// ground truth is invalid are not scored; an invalid tracker box scores IoU 0 and an infinite
// centre error.
Scores score(const std::vector<RectF> &truth, const std::vector<RectF> &boxes);
// The mean of per-sequence curves (OTB's overall plot).
Scores average(const std::vector<Scores> &perSequence);

// Parses an OTB ground-truth file: one box per line, x,y,w,h 1-based, separated by commas,
// tabs or spaces; "NaN" fields make an invalid box. Converted to 0-based x, y.
std::optional<std::vector<RectF>> parseGroundTruth(const std::string &text, std::string *error);

// Long-term scores at the tracker's own decision to show a box, as VOT's long-term challenge
// measures them at one threshold. Frame 0 (the start) is not scored. precision: mean IoU over
// the frames with a box shown (a box while the target is invisible counts 0); recall: mean IoU
// over the frames where the target is visible (no box counts 0); f = 2 P R / (P + R).
// wrong: shown boxes that overlap nothing of the target (IoU 0, or the target invisible):
// the tracker was confidently wrong there.
struct LongTermScores {
    double precision = 0, recall = 0, f = 0;
    int shown = 0, visible = 0, wrong = 0;
};
LongTermScores longTerm(const std::vector<RectF> &truth, const std::vector<RectF> &boxes);
// A set's figures: precision and recall are the means over its sequences, f is made of those
// means (as VOT does), wrong and shown are summed (wrongShare() = the set's share).
LongTermScores averageLongTerm(const std::vector<LongTermScores> &perSequence);
inline double wrongShare(const LongTermScores &s)
{
    return s.shown > 0 ? static_cast<double>(s.wrong) / s.shown : 0.0;
}

// How far the shown confidence can be trusted (issue 19): the shown boxes (frame 0 left out)
// in bins of their confidence, and in each how many overlap the target at all (IoU > 0) and
// how many by at least 0.5. Bin b holds confidences in [kReliabilityEdges[b],
// kReliabilityEdges[b + 1]); the last bin includes 1.
inline constexpr double kReliabilityEdges[] = {0.0, 0.5, 0.7, 0.9, 1.0};
inline constexpr int kReliabilityBins = 4;
struct ReliabilityBin {
    int shown = 0, overlapping = 0, half = 0;
};
struct Reliability {
    ReliabilityBin bins[kReliabilityBins];
    void add(const Reliability &other);
};
// confidence[i] belongs to boxes[i]; a box without one (a shorter vector, or a negative
// value) is not counted.
Reliability reliability(const std::vector<RectF> &truth, const std::vector<RectF> &boxes,
    const std::vector<double> &confidence);

// MOTChallenge ground truth (gt.txt: frame,id,x,y,w,h,conf,...; 1-based frames and pixels):
// per frame (0-based), the people visible in it. Lines with conf 0 (ignored regions) are left
// out.
struct MotBox {
    int id = 0;
    RectF box; // 0-based pixels
};
using MotTruth = std::vector<std::vector<MotBox>>;
std::optional<MotTruth> parseMotTruth(const std::string &text, std::string *error);

// One track's output per frame: a box it shows (valid) or none, for the track started on
// person `person` at frame `start` (that frame is not scored).
struct MotTrack {
    int person = 0;
    std::size_t start = 0;
    std::vector<RectF> shown; // one entry per frame of the sequence
};

// Identity scores with the identity each track was started with (no matching of tracks to
// people): a shown box with IoU >= 0.5 to its person's box is a true positive, any other shown
// box a false positive (the person absent included), a frame where the person is visible and
// no such box is shown a false negative. IDF1 = 2 TP / (2 TP + FP + FN). onOther: shown boxes
// with IoU >= 0.5 to another person and not to their own; switches: changes of the person a
// track's box matches (IoU >= 0.5, the best) between two frames where it matches someone.
struct MotScores {
    long long tp = 0, fp = 0, fn = 0, shown = 0, onOther = 0;
    int switches = 0;
    double idf1 = 0;
    double onOtherShare = 0; // onOther / shown
};
MotScores scoreMot(const MotTruth &truth, const std::vector<MotTrack> &tracks);

// Percentiles (linear interpolation between order statistics), mean and extremes of a sample.
struct Spread {
    double median = 0, p10 = 0, p90 = 0, p99 = 0, mean = 0, max = 0;
    int count = 0;
};
Spread spread(std::vector<double> values);

} // namespace chtbench
