// SPDX-License-Identifier: LGPL-2.1-or-later
// OTB metrics and ground-truth parsing.
#include "metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace chtbench
{

double iou(const RectF &a, const RectF &b)
{
    if (!a.valid || !b.valid || a.w <= 0 || a.h <= 0 || b.w <= 0 || b.h <= 0)
        return 0.0;
    const double x0 = std::max(a.x, b.x), y0 = std::max(a.y, b.y);
    const double x1 = std::min(a.x + a.w, b.x + b.w), y1 = std::min(a.y + a.h, b.y + b.h);
    const double inter = std::max(0.0, x1 - x0) * std::max(0.0, y1 - y0);
    const double uni = a.w * a.h + b.w * b.h - inter;
    return uni > 0 ? inter / uni : 0.0;
}

double centreError(const RectF &a, const RectF &b)
{
    if (!a.valid || !b.valid)
        return std::numeric_limits<double>::infinity();
    return std::hypot(a.x + a.w / 2 - (b.x + b.w / 2), a.y + a.h / 2 - (b.y + b.h / 2));
}

Scores score(const std::vector<RectF> &truth, const std::vector<RectF> &boxes)
{
    Scores s;
    s.success.assign(kSuccessThresholds, 0.0);
    s.precision.assign(51, 0.0);
    std::vector<double> ious, errors;
    for (std::size_t i = 1; i < truth.size() && i < boxes.size(); ++i) {
        if (!truth[i].valid)
            continue;
        ious.push_back(iou(truth[i], boxes[i]));
        errors.push_back(centreError(truth[i], boxes[i]));
    }
    s.frames = static_cast<int>(ious.size());
    if (ious.empty())
        return s;
    for (int t = 0; t < kSuccessThresholds; ++t) {
        const double threshold = t / 20.0;
        s.success[t] = static_cast<double>(std::count_if(ious.begin(), ious.end(), [&](double v) {
            return v > threshold;
        })) / ious.size();
    }
    for (int d = 0; d <= 50; ++d)
        s.precision[d] = static_cast<double>(std::count_if(
                             errors.begin(), errors.end(), [&](double e) { return e <= d; }))
            / errors.size();
    double sum = 0;
    for (double v : s.success)
        sum += v;
    s.auc = sum / kSuccessThresholds;
    s.precision20 = s.precision[20];
    double overlapSum = 0;
    for (double v : ious)
        overlapSum += v;
    s.meanOverlap = overlapSum / ious.size();
    return s;
}

Scores average(const std::vector<Scores> &perSequence)
{
    Scores s;
    s.success.assign(kSuccessThresholds, 0.0);
    s.precision.assign(51, 0.0);
    if (perSequence.empty())
        return s;
    for (const Scores &q : perSequence) {
        for (int t = 0; t < kSuccessThresholds; ++t)
            s.success[t] += q.success[t] / perSequence.size();
        for (int d = 0; d <= 50; ++d)
            s.precision[d] += q.precision[d] / perSequence.size();
        s.auc += q.auc / perSequence.size();
        s.precision20 += q.precision20 / perSequence.size();
        s.meanOverlap += q.meanOverlap / perSequence.size();
        s.frames += q.frames;
    }
    return s;
}

std::optional<std::vector<RectF>> parseGroundTruth(const std::string &text, std::string *error)
{
    std::vector<RectF> boxes;
    std::istringstream in(text);
    std::string line;
    int number = 0;
    while (std::getline(in, line)) {
        ++number;
        for (char &c : line)
            if (c == ',' || c == '\t' || c == '\r')
                c = ' ';
        std::istringstream fields(line);
        std::vector<std::string> parts;
        std::string f;
        while (fields >> f)
            parts.push_back(f);
        if (parts.empty())
            continue;
        if (parts.size() != 4) {
            if (error)
                *error = "line " + std::to_string(number) + ": expected 4 numbers, found "
                    + std::to_string(parts.size());
            return std::nullopt;
        }
        RectF r;
        double v[4];
        for (int i = 0; i < 4; ++i) {
            std::string lower = parts[i];
            std::transform(lower.begin(), lower.end(), lower.begin(), ::tolower);
            if (lower == "nan") {
                r.valid = false;
                v[i] = 0;
                continue;
            }
            char *end = nullptr;
            v[i] = std::strtod(parts[i].c_str(), &end);
            if (*end != '\0') {
                if (error)
                    *error = "line " + std::to_string(number) + ": \"" + parts[i]
                        + "\" is not a number";
                return std::nullopt;
            }
        }
        r.x = v[0] - 1; // OTB is 1-based
        r.y = v[1] - 1;
        r.w = v[2];
        r.h = v[3];
        if (r.valid && (r.w <= 0 || r.h <= 0))
            r.valid = false;
        boxes.push_back(r);
    }
    return boxes;
}

Spread spread(std::vector<double> values)
{
    Spread s;
    if (values.empty())
        return s;
    std::sort(values.begin(), values.end());
    auto at = [&](double q) {
        const double pos = q * (values.size() - 1);
        const std::size_t i = static_cast<std::size_t>(pos);
        const double frac = pos - i;
        return i + 1 < values.size() ? values[i] * (1 - frac) + values[i + 1] * frac : values[i];
    };
    s.median = at(0.5);
    s.p10 = at(0.1);
    s.p90 = at(0.9);
    s.p99 = at(0.99);
    s.max = values.back();
    double sum = 0;
    for (double v : values)
        sum += v;
    s.mean = sum / static_cast<double>(values.size());
    s.count = static_cast<int>(values.size());
    return s;
}

LongTermScores longTerm(const std::vector<RectF> &truth, const std::vector<RectF> &boxes)
{
    LongTermScores s;
    double precisionSum = 0, recallSum = 0;
    for (std::size_t i = 1; i < truth.size(); ++i) {
        const bool shown = i < boxes.size() && boxes[i].valid;
        const double o = shown && truth[i].valid ? iou(truth[i], boxes[i]) : 0.0;
        if (shown) {
            ++s.shown;
            precisionSum += o;
            s.wrong += o <= 0.0 ? 1 : 0;
        }
        if (truth[i].valid) {
            ++s.visible;
            recallSum += o;
        }
    }
    s.precision = s.shown > 0 ? precisionSum / s.shown : 0.0;
    s.recall = s.visible > 0 ? recallSum / s.visible : 0.0;
    s.f = s.precision + s.recall > 0 ? 2 * s.precision * s.recall / (s.precision + s.recall) : 0.0;
    return s;
}

Reliability reliability(const std::vector<RectF> &truth, const std::vector<RectF> &boxes,
    const std::vector<double> &confidence)
{
    Reliability r;
    for (std::size_t i = 1; i < truth.size() && i < boxes.size() && i < confidence.size(); ++i) {
        if (!boxes[i].valid || confidence[i] < 0.0)
            continue;
        int b = 0;
        while (b + 1 < kReliabilityBins && confidence[i] >= kReliabilityEdges[b + 1])
            ++b;
        const double o = truth[i].valid ? iou(truth[i], boxes[i]) : 0.0;
        ReliabilityBin &bin = r.bins[b];
        ++bin.shown;
        bin.overlapping += o > 0.0 ? 1 : 0;
        bin.half += o >= 0.5 ? 1 : 0;
    }
    return r;
}

void Reliability::add(const Reliability &other)
{
    for (int b = 0; b < kReliabilityBins; ++b) {
        bins[b].shown += other.bins[b].shown;
        bins[b].overlapping += other.bins[b].overlapping;
        bins[b].half += other.bins[b].half;
    }
}

LongTermScores averageLongTerm(const std::vector<LongTermScores> &perSequence)
{
    LongTermScores s;
    if (perSequence.empty())
        return s;
    for (const LongTermScores &q : perSequence) {
        s.precision += q.precision;
        s.recall += q.recall;
        s.shown += q.shown;
        s.visible += q.visible;
        s.wrong += q.wrong;
    }
    s.precision /= perSequence.size();
    s.recall /= perSequence.size();
    s.f = s.precision + s.recall > 0 ? 2 * s.precision * s.recall / (s.precision + s.recall) : 0.0;
    return s;
}

std::optional<MotTruth> parseMotTruth(const std::string &text, std::string *error)
{
    MotTruth out;
    std::istringstream in(text);
    std::string line;
    int lineNo = 0;
    while (std::getline(in, line)) {
        ++lineNo;
        if (line.find_first_not_of(" \t\r") == std::string::npos)
            continue;
        for (char &c : line)
            if (c == ',')
                c = ' ';
        std::istringstream f(line);
        double frame = 0, id = 0, x = 0, y = 0, w = 0, h = 0, conf = 1;
        // Frames and ids count from 1 (0 stands for "nobody" in the scores); a million frames
        // bounds what one malformed line can make the table allocate.
        if (!(f >> frame >> id >> x >> y >> w >> h) || !(frame >= 1 && frame <= 1e6)
            || !(id >= 1 && id <= 1e9) || !(w > 0 && h > 0) || !std::isfinite(x)
            || !std::isfinite(y) || !std::isfinite(w) || !std::isfinite(h)) {
            *error = "line " + std::to_string(lineNo)
                + ": not frame,id,x,y,w,h,... (frame 1..1e6, id >= 1, w and h > 0)";
            return std::nullopt;
        }
        f >> conf;
        if (conf == 0)
            continue;
        const auto n = static_cast<std::size_t>(frame) - 1;
        if (out.size() <= n)
            out.resize(n + 1);
        out[n].push_back(MotBox{static_cast<int>(id), RectF{x - 1, y - 1, w, h}});
    }
    if (out.empty()) {
        *error = "no boxes";
        return std::nullopt;
    }
    return out;
}

MotScores scoreMot(const MotTruth &truth, const std::vector<MotTrack> &tracks)
{
    MotScores s;
    for (const MotTrack &t : tracks) {
        int lastMatch = 0; // the person the last matching box was on (0: none yet)
        const std::size_t frames = std::min(truth.size(), t.shown.size());
        for (std::size_t n = t.start + 1; n < frames; ++n) {
            const RectF *own = nullptr;
            int best = 0;
            double bestIou = 0.5;
            const RectF &b = t.shown[n];
            for (const MotBox &p : truth[n]) {
                if (p.id == t.person)
                    own = &p.box;
                if (b.valid) {
                    const double o = iou(b, p.box);
                    if (o >= bestIou) {
                        bestIou = o;
                        best = p.id;
                    }
                }
            }
            const bool match = b.valid && own && iou(b, *own) >= 0.5;
            if (b.valid) {
                ++s.shown;
                if (match)
                    ++s.tp;
                else
                    ++s.fp;
                if (!match && best != 0)
                    ++s.onOther;
            }
            if (own && !match)
                ++s.fn;
            const int matched = match ? t.person : best;
            if (matched != 0) {
                if (lastMatch != 0 && matched != lastMatch)
                    ++s.switches;
                lastMatch = matched;
            }
        }
    }
    const double d = 2.0 * s.tp + s.fp + s.fn;
    s.idf1 = d > 0 ? 2.0 * s.tp / d : 0.0;
    s.onOtherShare = s.shown > 0 ? static_cast<double>(s.onOther) / s.shown : 0.0;
    return s;
}

} // namespace chtbench
