// SPDX-License-Identifier: LGPL-2.1-or-later
// chtbench: speed and accuracy of colorhisttrack next to OpenCV's trackers, in one run, on OTB
// folders and generated sequences; a table, JSON and PNG plots.
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/tracking.hpp>
#include <opencv2/tracking/tracking_legacy.hpp>
#include <opencv2/video/tracking.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "colorhisttrack/multitracker.h"
#include "colorhisttrack/tracker.h"
#include "metrics.h"
#include "synth.h"

namespace fs = std::filesystem;
using chtbench::RectF;

namespace
{

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t)
{
    return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

// One tracker behind one interface: init on the first frame, update per frame.
class AnyTracker
{
public:
    virtual ~AnyTracker() = default;
    virtual bool init(const cv::Mat &frame, const RectF &box) = 0;
    virtual RectF update(const cv::Mat &frame) = 0;
    // Anything worth printing after a timing run.
    virtual std::string detail() const { return {}; }
};

cht::ImageView viewOf(const cv::Mat &m)
{
    return cht::ImageView::packed(
        m.channels() == 1 ? cht::PixelFormat::GRAY8 : cht::PixelFormat::BGR, m.data,
        static_cast<int>(m.step), m.cols, m.rows);
}

class Ours : public AnyTracker
{
public:
    explicit Ours(cht::TrackerParams p)
        : tracker_(p)
    {
    }
    bool init(const cv::Mat &frame, const RectF &b) override
    {
        return tracker_
            .init(viewOf(frame),
                cht::Box{static_cast<int>(std::lround(b.x)), static_cast<int>(std::lround(b.y)),
                    std::max(1, static_cast<int>(std::lround(b.w))),
                    std::max(1, static_cast<int>(std::lround(b.h)))})
            .isOk();
    }
    RectF update(const cv::Mat &frame) override
    {
        cht::TrackResult r;
        if (!tracker_.update(viewOf(frame), &r))
            return RectF{0, 0, 0, 0, false};
        // OTB has no "lost": the last known box is reported, as a user's overlay would show.
        return RectF{double(r.box.x), double(r.box.y), double(r.box.width), double(r.box.height)};
    }
    std::string detail() const override
    {
        const cht::WindowCost &c = tracker_.particleCost();
        if (c.rebuildUpdates == 0)
            return {};
        char buf[96];
        std::snprintf(buf, sizeof buf,
            "  (particle measurements: %.1f%% of the pixel updates of rebuilding each)",
            100.0 * static_cast<double>(c.pixelUpdates) / static_cast<double>(c.rebuildUpdates));
        return buf;
    }

private:
    cht::Tracker tracker_;
};

cv::Mat colour(const cv::Mat &m)
{
    if (m.channels() == 3)
        return m;
    cv::Mat c;
    cv::cvtColor(m, c, cv::COLOR_GRAY2BGR);
    return c;
}

class OpenCvTracker : public AnyTracker
{
public:
    explicit OpenCvTracker(cv::Ptr<cv::Tracker> t)
        : tracker_(std::move(t))
    {
    }
    bool init(const cv::Mat &frame, const RectF &b) override
    {
        tracker_->init(colour(frame),
            cv::Rect(static_cast<int>(b.x), static_cast<int>(b.y), static_cast<int>(b.w),
                static_cast<int>(b.h)));
        last_ = b;
        return true;
    }
    RectF update(const cv::Mat &frame) override
    {
        cv::Rect r;
        if (tracker_->update(colour(frame), r))
            last_ = RectF{double(r.x), double(r.y), double(r.width), double(r.height)};
        return last_;
    }

private:
    cv::Ptr<cv::Tracker> tracker_;
    RectF last_;
};

class LegacyTracker : public AnyTracker
{
public:
    explicit LegacyTracker(cv::Ptr<cv::legacy::Tracker> t)
        : tracker_(std::move(t))
    {
    }
    bool init(const cv::Mat &frame, const RectF &b) override
    {
        last_ = b;
        return tracker_->init(colour(frame), cv::Rect2d(b.x, b.y, b.w, b.h));
    }
    RectF update(const cv::Mat &frame) override
    {
        cv::Rect2d r;
        if (tracker_->update(colour(frame), r))
            last_ = RectF{r.x, r.y, r.width, r.height};
        return last_;
    }

private:
    cv::Ptr<cv::legacy::Tracker> tracker_;
    RectF last_;
};

// The classic colour-histogram tracker: hue histogram of the first box, back-projection,
// CamShift (OpenCV's camshiftdemo).
class CamShift : public AnyTracker
{
public:
    bool init(const cv::Mat &frame, const RectF &b) override
    {
        window_ = cv::Rect(static_cast<int>(b.x), static_cast<int>(b.y), static_cast<int>(b.w),
                      static_cast<int>(b.h))
            & cv::Rect(0, 0, frame.cols, frame.rows);
        cv::Mat hue, mask;
        split(frame, hue, mask);
        const int bins = 16;
        const float range[] = {0, 180};
        const float *ranges[] = {range};
        cv::Mat roiHue = hue(window_), roiMask = mask(window_);
        cv::calcHist(&roiHue, 1, nullptr, roiMask, hist_, 1, &bins, ranges);
        cv::normalize(hist_, hist_, 0, 255, cv::NORM_MINMAX);
        return !window_.empty();
    }
    RectF update(const cv::Mat &frame) override
    {
        cv::Mat hue, mask, back;
        split(frame, hue, mask);
        const float range[] = {0, 180};
        const float *ranges[] = {range};
        cv::calcBackProject(&hue, 1, nullptr, hist_, back, ranges);
        back &= mask;
        if (window_.area() <= 1)
            window_ = cv::Rect(window_.x, window_.y, 2, 2) & cv::Rect(0, 0, frame.cols, frame.rows);
        cv::CamShift(back, window_,
            cv::TermCriteria(cv::TermCriteria::EPS | cv::TermCriteria::COUNT, 10, 1));
        return RectF{
            double(window_.x), double(window_.y), double(window_.width), double(window_.height)};
    }

private:
    static void split(const cv::Mat &frame, cv::Mat &hue, cv::Mat &mask)
    {
        cv::Mat hsv;
        cv::cvtColor(colour(frame), hsv, cv::COLOR_BGR2HSV);
        cv::inRange(hsv, cv::Scalar(0, 60, 32), cv::Scalar(180, 255, 255), mask);
        hue.create(hsv.size(), CV_8UC1);
        const int from[] = {0, 0};
        cv::mixChannels(&hsv, 1, &hue, 1, from, 1);
    }
    cv::Rect window_;
    cv::Mat hist_;
};

struct TrackerKind {
    std::string name;
    std::function<std::unique_ptr<AnyTracker>()> make;
    bool ours;
};

std::vector<TrackerKind> trackerKinds(int radius, const std::vector<std::string> &only)
{
    auto oursWith = [radius](std::function<void(cht::TrackerParams &)> tweak) {
        return [radius, tweak]() -> std::unique_ptr<AnyTracker> {
            cht::TrackerParams p;
            p.searchRadius = radius;
            tweak(p);
            return std::make_unique<Ours>(p);
        };
    };
    std::vector<TrackerKind> all = {
        {"cht-exhaustive", oursWith([](cht::TrackerParams &) {}), true},
        {"cht-paper", oursWith([](cht::TrackerParams &p) {
             // The paper exactly: relearn every frame, never lost.
             p.learnThreshold = 0;
             p.lostThreshold = 0;
         }),
            true},
        {"cht-particle",
            oursWith([](cht::TrackerParams &p) { p.method = cht::SearchMethod::Particle; }), true},
        {"cht-adapt", oursWith([](cht::TrackerParams &p) { p.adapt.enabled = true; }), true},
        {"cht-auto", oursWith([](cht::TrackerParams &p) { p.method = cht::SearchMethod::Auto; }),
            true},
        {"KCF", [] { return std::make_unique<OpenCvTracker>(cv::TrackerKCF::create()); }, false},
        {"CSRT", [] { return std::make_unique<OpenCvTracker>(cv::TrackerCSRT::create()); }, false},
        {"MOSSE",
            [] { return std::make_unique<LegacyTracker>(cv::legacy::TrackerMOSSE::create()); },
            false},
        {"MedianFlow",
            [] { return std::make_unique<LegacyTracker>(cv::legacy::TrackerMedianFlow::create()); },
            false},
        {"MIL", [] { return std::make_unique<OpenCvTracker>(cv::TrackerMIL::create()); }, false},
        {"CamShift", [] { return std::make_unique<CamShift>(); }, false},
    };
    if (only.empty())
        return all;
    std::vector<TrackerKind> chosen;
    for (auto &k : all)
        if (std::find(only.begin(), only.end(), k.name) != only.end())
            chosen.push_back(k);
    return chosen;
}

struct Sequence {
    std::string name;
    std::vector<cv::Mat> frames;
    std::vector<RectF> truth;
};

// Loads an OTB folder; one Sequence per groundtruth_rect[.N].txt.
std::vector<Sequence> loadOtb(const fs::path &dir, int maxFrames, std::string *error)
{
    std::vector<fs::path> images;
    for (const auto &e : fs::directory_iterator(dir / "img")) {
        const std::string ext = e.path().extension().string();
        if (ext == ".jpg" || ext == ".png" || ext == ".jpeg" || ext == ".bmp")
            images.push_back(e.path());
    }
    std::sort(images.begin(), images.end());
    std::vector<fs::path> truths;
    for (const auto &e : fs::directory_iterator(dir)) {
        const std::string n = e.path().filename().string();
        if (n.rfind("groundtruth_rect", 0) == 0 && e.path().extension() == ".txt")
            truths.push_back(e.path());
    }
    std::sort(truths.begin(), truths.end());
    if (images.empty() || truths.empty()) {
        *error = dir.string() + ": no img/ frames or no groundtruth_rect*.txt";
        return {};
    }
    if (maxFrames > 0 && static_cast<int>(images.size()) > maxFrames)
        images.resize(static_cast<std::size_t>(maxFrames));
    std::vector<cv::Mat> frames;
    for (const auto &p : images) {
        cv::Mat m = cv::imread(p.string(), cv::IMREAD_UNCHANGED);
        if (m.empty()) {
            *error = "cannot read " + p.string();
            return {};
        }
        if (m.channels() == 4)
            cv::cvtColor(m, m, cv::COLOR_BGRA2BGR);
        if (m.depth() != CV_8U)
            m.convertTo(m, CV_8U, 1.0 / 256);
        frames.push_back(m);
    }
    std::vector<Sequence> out;
    for (const auto &t : truths) {
        std::ifstream in(t);
        std::stringstream ss;
        ss << in.rdbuf();
        auto gt = chtbench::parseGroundTruth(ss.str(), error);
        if (!gt) {
            *error = t.string() + ": " + *error;
            return {};
        }
        gt->resize(std::min(gt->size(), frames.size()));
        Sequence s;
        s.name = dir.filename().string()
            + (truths.size() > 1 ? "." + t.stem().extension().string().substr(1) : "");
        s.frames = frames;
        s.truth = *gt;
        out.push_back(std::move(s));
    }
    return out;
}

// Generated sequences modelled on the paper's scenes: the faithful, smooth case and the
// difficulties of its figures (fast motion, growth, occlusion, shape change, a look-alike).
std::vector<Sequence> generatedSequences(int frames)
{
    struct Variant {
        const char *name;
        std::function<void(cht::synth::SequenceSpec &)> tweak;
    };
    const std::vector<Variant> variants = {
        {"gen-plain", [](auto &) {}},
        {"gen-fast",
            [](auto &s) {
                s.targets[0].vx = 9;
                s.targets[0].vy = -6;
                s.targets[0].wobbleX = 12;
            }},
        {"gen-grow",
            [](auto &s) {
                s.targets[0].growthX = 2.0;
                s.targets[0].growthY = 2.0;
                s.targets[0].vx = 0.5;
                s.targets[0].vy = 0.3;
            }},
        {"gen-occlusion",
            [](auto &s) {
                s.targets[0].occludedFrom = s.frames / 3;
                s.targets[0].occludedTo = s.frames / 3 + 15;
            }},
        {"gen-aspect",
            [](auto &s) {
                s.targets[0].growthX = 1.2;
                s.targets[0].growthY = -0.4;
            }},
        {"gen-noisy", [](auto &s) { s.noise = 30; }},
        {"gen-lookalike",
            [](auto &s) {
                s.targets.push_back(s.targets[0]);
                s.targets[1].x0 = s.width - s.targets[0].x0 - s.targets[0].width;
                s.targets[1].vx = -s.targets[0].vx;
            }},
    };
    std::vector<Sequence> out;
    std::uint32_t seed = 100;
    for (const Variant &v : variants) {
        cht::synth::SequenceSpec spec = cht::synth::defaultScene(360, 288, frames, 1, ++seed);
        v.tweak(spec);
        cht::synth::SequenceGenerator gen(spec);
        Sequence s;
        s.name = v.name;
        std::vector<std::uint8_t> rgb;
        for (int n = 0; n < frames; ++n) {
            gen.render(n, rgb);
            cv::Mat m(spec.height, spec.width, CV_8UC3, rgb.data());
            cv::Mat bgr;
            cv::cvtColor(m, bgr, cv::COLOR_RGB2BGR);
            s.frames.push_back(bgr);
            const cht::Box b = gen.truth(0, n);
            s.truth.push_back(
                RectF{double(b.x), double(b.y), double(b.width), double(b.height), !b.empty()});
        }
        out.push_back(std::move(s));
    }
    return out;
}

struct RunResult {
    chtbench::Scores scores;
    std::vector<double> ms; // per frame
};

RunResult runTracker(const TrackerKind &kind, const Sequence &seq)
{
    RunResult r;
    std::size_t first = 0;
    while (first < seq.truth.size() && !seq.truth[first].valid)
        ++first;
    std::vector<RectF> boxes(seq.truth.size(), RectF{0, 0, 0, 0, false});
    if (first >= seq.truth.size())
        return r;
    auto tracker = kind.make();
    if (!tracker->init(seq.frames[first], seq.truth[first])) {
        r.scores = chtbench::score(seq.truth, boxes);
        return r;
    }
    boxes[first] = seq.truth[first];
    for (std::size_t n = first + 1; n < seq.truth.size(); ++n) {
        const auto t = Clock::now();
        boxes[n] = tracker->update(seq.frames[n]);
        r.ms.push_back(msSince(t));
    }
    std::vector<RectF> truth(seq.truth.begin() + static_cast<long>(first), seq.truth.end());
    std::vector<RectF> got(boxes.begin() + static_cast<long>(first), boxes.end());
    r.scores = chtbench::score(truth, got);
    return r;
}

// ---------------------------------------------------------------------------------------
// Plots with OpenCV drawing.

const cv::Scalar kPalette[] = {{40, 40, 230}, {40, 160, 40}, {230, 120, 30}, {200, 40, 200},
    {30, 180, 220}, {120, 120, 120}, {0, 0, 0}, {160, 80, 20}, {80, 20, 160}, {20, 120, 200}};

struct Series {
    std::string label;
    std::vector<double> x, y;
};

void plotCurves(const std::string &file, const std::string &title, const std::string &xlabel,
    const std::string &ylabel, double xmax, const std::vector<Series> &series)
{
    const int W = 820, H = 560, L = 70, R = 230, T = 50, B = 60;
    cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
    auto px = [&](double x, double y) {
        return cv::Point(L + static_cast<int>(x / xmax * (W - L - R)),
            H - B - static_cast<int>(y * (H - T - B)));
    };
    for (int i = 0; i <= 10; ++i) {
        const double v = i / 10.0;
        cv::line(img, px(0, v), px(xmax, v), cv::Scalar(225, 225, 225), 1);
        cv::line(img, px(xmax * v, 0), px(xmax * v, 1), cv::Scalar(225, 225, 225), 1);
        char buf[16];
        std::snprintf(buf, sizeof buf, "%.1f", v);
        cv::putText(img, buf, px(0, v) + cv::Point(-40, 5), cv::FONT_HERSHEY_SIMPLEX, 0.45,
            {0, 0, 0}, 1, cv::LINE_AA);
        std::snprintf(buf, sizeof buf, "%g", xmax * v);
        cv::putText(img, buf, px(xmax * v, 0) + cv::Point(-12, 20), cv::FONT_HERSHEY_SIMPLEX, 0.45,
            {0, 0, 0}, 1, cv::LINE_AA);
    }
    cv::rectangle(img, px(0, 1), px(xmax, 0), cv::Scalar(0, 0, 0), 1);
    cv::putText(img, title, {L, 30}, cv::FONT_HERSHEY_SIMPLEX, 0.7, {0, 0, 0}, 2, cv::LINE_AA);
    cv::putText(img, xlabel, {L + (W - L - R) / 2 - 60, H - 15}, cv::FONT_HERSHEY_SIMPLEX, 0.55,
        {0, 0, 0}, 1, cv::LINE_AA);
    cv::putText(
        img, ylabel, {5, T - 10}, cv::FONT_HERSHEY_SIMPLEX, 0.55, {0, 0, 0}, 1, cv::LINE_AA);
    for (std::size_t s = 0; s < series.size(); ++s) {
        const cv::Scalar c = kPalette[s % 10];
        const int thick = series[s].label.rfind("cht", 0) == 0 ? 3 : 2;
        for (std::size_t i = 1; i < series[s].x.size(); ++i)
            cv::line(img, px(series[s].x[i - 1], series[s].y[i - 1]),
                px(series[s].x[i], series[s].y[i]), c, thick, cv::LINE_AA);
        const cv::Point legend(W - R + 15, T + 20 + static_cast<int>(s) * 24);
        cv::line(img, legend, legend + cv::Point(25, 0), c, thick, cv::LINE_AA);
        cv::putText(img, series[s].label, legend + cv::Point(32, 5), cv::FONT_HERSHEY_SIMPLEX, 0.45,
            {0, 0, 0}, 1, cv::LINE_AA);
    }
    cv::imwrite(file, img);
}

void plotScatter(const std::string &file, const std::string &title,
    const std::vector<std::tuple<std::string, double, double>> &points)
{
    // x: milliseconds per frame on a log axis (0.01 .. 1000), y: success AUC.
    const int W = 820, H = 560, L = 70, R = 40, T = 50, B = 60;
    cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
    const double lo = -2, hi = 3;
    auto px = [&](double ms, double auc) {
        const double lx = std::log10(std::max(ms, 1e-2));
        return cv::Point(L + static_cast<int>((lx - lo) / (hi - lo) * (W - L - R)),
            H - B - static_cast<int>(auc * (H - T - B)));
    };
    for (int e = -2; e <= 3; ++e) {
        const double ms = std::pow(10.0, e);
        cv::line(img, px(ms, 0), px(ms, 1), cv::Scalar(225, 225, 225), 1);
        char buf[16];
        std::snprintf(buf, sizeof buf, "%g", ms);
        cv::putText(img, buf, px(ms, 0) + cv::Point(-12, 20), cv::FONT_HERSHEY_SIMPLEX, 0.45,
            {0, 0, 0}, 1, cv::LINE_AA);
    }
    for (int i = 0; i <= 10; ++i) {
        cv::line(img, px(0.01, i / 10.0), px(1000, i / 10.0), cv::Scalar(225, 225, 225), 1);
        char buf[16];
        std::snprintf(buf, sizeof buf, "%.1f", i / 10.0);
        cv::putText(img, buf, px(0.01, i / 10.0) + cv::Point(-40, 5), cv::FONT_HERSHEY_SIMPLEX,
            0.45, {0, 0, 0}, 1, cv::LINE_AA);
    }
    cv::putText(img, title, {L, 30}, cv::FONT_HERSHEY_SIMPLEX, 0.7, {0, 0, 0}, 2, cv::LINE_AA);
    cv::putText(img, "median ms per frame (log)", {L + 250, H - 15}, cv::FONT_HERSHEY_SIMPLEX, 0.55,
        {0, 0, 0}, 1, cv::LINE_AA);
    cv::putText(
        img, "success AUC", {5, T - 10}, cv::FONT_HERSHEY_SIMPLEX, 0.55, {0, 0, 0}, 1, cv::LINE_AA);
    for (std::size_t i = 0; i < points.size(); ++i) {
        const auto &[name, ms, auc] = points[i];
        const cv::Point p = px(ms, auc);
        cv::circle(img, p, 7, kPalette[i % 10], cv::FILLED, cv::LINE_AA);
        cv::putText(img, name, p + cv::Point(10, -8), cv::FONT_HERSHEY_SIMPLEX, 0.5, {0, 0, 0}, 1,
            cv::LINE_AA);
    }
    cv::imwrite(file, img);
}

// ---------------------------------------------------------------------------------------

std::string jsonEscape(const std::string &s)
{
    std::string o;
    for (char c : s) {
        if (c == '"' || c == '\\')
            o += '\\';
        o += c;
    }
    return o;
}

std::string jsonArray(const std::vector<double> &v)
{
    std::ostringstream o;
    o << "[";
    for (std::size_t i = 0; i < v.size(); ++i)
        o << (i ? "," : "") << v[i];
    o << "]";
    return o.str();
}

struct Options {
    std::vector<fs::path> otbDirs;
    bool generated = false;
    int generatedFrames = 120;
    bool speed = false;
    bool quick = false;
    int maxFrames = 0;
    int radius = 50;
    fs::path out = "out/bench";
    std::vector<std::string> only;
};

void progress(const std::string &what)
{
    std::fprintf(stderr, "\r\033[K%s", what.c_str());
    std::fflush(stderr);
}

struct AccuracyReport {
    std::map<std::string, std::vector<chtbench::Scores>> perTracker;
    std::map<std::string, std::vector<double>> msPerTracker;
    std::vector<std::string> order;
    std::vector<std::string> sequences;
    std::map<std::string, std::map<std::string, chtbench::Scores>> table; // seq -> tracker
};

void accuracy(const std::string &label, const std::vector<Sequence> &seqs,
    const std::vector<TrackerKind> &kinds, AccuracyReport &rep)
{
    for (const auto &k : kinds)
        if (std::find(rep.order.begin(), rep.order.end(), k.name) == rep.order.end())
            rep.order.push_back(k.name);
    for (std::size_t s = 0; s < seqs.size(); ++s) {
        rep.sequences.push_back(seqs[s].name);
        for (std::size_t k = 0; k < kinds.size(); ++k) {
            progress("[" + label + "] " + seqs[s].name + " (" + std::to_string(s + 1) + "/"
                + std::to_string(seqs.size()) + "): " + kinds[k].name);
            RunResult r = runTracker(kinds[k], seqs[s]);
            rep.perTracker[kinds[k].name].push_back(r.scores);
            auto &ms = rep.msPerTracker[kinds[k].name];
            ms.insert(ms.end(), r.ms.begin(), r.ms.end());
            rep.table[seqs[s].name][kinds[k].name] = r.scores;
        }
    }
    progress("");
}

void printAccuracy(const std::string &title, const AccuracyReport &rep, std::ostream &json,
    const fs::path &out, const std::string &stem)
{
    std::printf("\n%s: success AUC per sequence (precision@20 px in brackets)\n", title.c_str());
    std::printf("%-22s", "sequence");
    for (const auto &t : rep.order)
        std::printf(" %14s", t.c_str());
    std::printf("\n");
    for (const auto &s : rep.sequences) {
        std::printf("%-22s", s.c_str());
        for (const auto &t : rep.order) {
            const auto &sc = rep.table.at(s).at(t);
            std::printf("   %.3f (%.2f)", sc.auc, sc.precision20);
        }
        std::printf("\n");
    }
    std::printf("%-22s", "MEAN AUC");
    std::vector<Series> success, precision;
    std::vector<std::tuple<std::string, double, double>> scatter;
    json << "{\"sequences\":[";
    for (std::size_t i = 0; i < rep.sequences.size(); ++i)
        json << (i ? "," : "") << "\"" << jsonEscape(rep.sequences[i]) << "\"";
    json << "],\"trackers\":{";
    bool first = true;
    for (const auto &t : rep.order) {
        const chtbench::Scores avg = chtbench::average(rep.perTracker.at(t));
        const chtbench::Spread sp = chtbench::spread(rep.msPerTracker.at(t));
        std::printf("   %.3f        ", avg.auc);
        char label[96];
        std::snprintf(label, sizeof label, "%s [%.3f]", t.c_str(), avg.auc);
        Series s{label, {}, avg.success};
        for (int i = 0; i < chtbench::kSuccessThresholds; ++i)
            s.x.push_back(i / 20.0);
        success.push_back(s);
        std::snprintf(label, sizeof label, "%s [%.3f]", t.c_str(), avg.precision20);
        Series p{label, {}, avg.precision};
        for (int d = 0; d <= 50; ++d)
            p.x.push_back(d);
        precision.push_back(p);
        scatter.emplace_back(t, sp.median, avg.auc);
        json << (first ? "" : ",") << "\"" << t << "\":{\"auc\":" << avg.auc
             << ",\"precision20\":" << avg.precision20 << ",\"mean_overlap\":" << avg.meanOverlap
             << ",\"ms_median\":" << sp.median << ",\"ms_p10\":" << sp.p10
             << ",\"ms_p90\":" << sp.p90 << ",\"success\":" << jsonArray(avg.success)
             << ",\"per_sequence_auc\":[";
        const auto &per = rep.perTracker.at(t);
        for (std::size_t i = 0; i < per.size(); ++i)
            json << (i ? "," : "") << per[i].auc;
        json << "]}";
        first = false;
    }
    json << "}}";
    std::printf("\n%-22s", "MEAN overlap");
    for (const auto &t : rep.order)
        std::printf("   %.3f        ", chtbench::average(rep.perTracker.at(t)).meanOverlap);
    std::printf("\n%-22s", "median ms/frame");
    for (const auto &t : rep.order)
        std::printf("   %8.3f     ", chtbench::spread(rep.msPerTracker.at(t)).median);
    std::printf("\n");
    plotCurves((out / (stem + "-success.png")).string(), title + ": success plot (AUC)",
        "overlap threshold", "success rate", 1.0, success);
    plotCurves((out / (stem + "-precision.png")).string(), title + ": precision plot (at 20 px)",
        "location error threshold (px)", "precision", 50.0, precision);
    plotScatter(
        (out / (stem + "-speed-accuracy.png")).string(), title + ": speed vs accuracy", scatter);
}

// Speed on generated 720x576 and 360x288 frames.
void speed(const Options &opt, std::ostream &json)
{
    const int frames = opt.quick ? 8 : 60;
    json << "{";
    std::printf("\nSpeed: median ms per target-frame [p10 .. p90], frames per second\n");
    bool firstRes = true;
    for (const auto &[w, h] : std::vector<std::pair<int, int>>{{720, 576}, {360, 288}}) {
        cht::synth::SequenceSpec spec = cht::synth::defaultScene(w, h, frames, 1, 77);
        const double scale = w / 720.0;
        spec.targets[0].width = static_cast<int>(70 * scale);
        spec.targets[0].height = static_cast<int>(110 * scale);
        spec.targets[0].x0 = w / 2.0;
        spec.targets[0].y0 = h / 3.0;
        cht::synth::SequenceGenerator gen(spec);
        std::vector<cv::Mat> mats;
        std::vector<std::uint8_t> rgb;
        for (int n = 0; n < frames; ++n) {
            gen.render(n, rgb);
            cv::Mat m(h, w, CV_8UC3, rgb.data());
            cv::Mat bgr;
            cv::cvtColor(m, bgr, cv::COLOR_RGB2BGR);
            mats.push_back(bgr);
        }
        Sequence seq{"speed", mats, {}};
        const cht::Box t0 = gen.truth(0, 0);
        std::string lastDetail;
        auto timeIt = [&](const std::function<std::unique_ptr<AnyTracker>()> &make, int bw,
                          int bh) {
            auto tracker = make();
            tracker->init(mats[0],
                RectF{t0.centerX() - bw / 2.0, t0.centerY() - bh / 2.0, double(bw), double(bh)});
            std::vector<double> ms;
            for (int n = 1; n < frames; ++n) {
                const auto t = Clock::now();
                tracker->update(mats[static_cast<std::size_t>(n)]);
                ms.push_back(msSince(t));
            }
            lastDetail = tracker->detail();
            return chtbench::spread(ms);
        };
        json << (firstRes ? "" : ",") << "\"" << w << "x" << h << "\":{";
        firstRes = false;
        std::printf("\n%dx%d\n", w, h);
        const int bw = static_cast<int>(70 * scale), bh = static_cast<int>(110 * scale);
        std::map<std::string, double> peers;
        json << "\"peers\":{";
        bool first = true;
        for (const auto &k : trackerKinds(50, {})) {
            if (k.ours)
                continue;
            progress("[speed " + std::to_string(w) + "x" + std::to_string(h) + "] " + k.name);
            const chtbench::Spread s = timeIt(k.make, bw, bh);
            peers[k.name] = s.median;
            std::printf("  %-26s %8.3f ms [%.3f .. %.3f]  %8.0f fps\n",
                (k.name + " " + std::to_string(bw) + "x" + std::to_string(bh)).c_str(), s.median,
                s.p10, s.p90, 1000.0 / s.median);
            json << (first ? "" : ",") << "\"" << k.name << "\":{\"median\":" << s.median
                 << ",\"p10\":" << s.p10 << ",\"p90\":" << s.p90 << "}";
            first = false;
        }
        json << "},\"ours\":[";
        first = true;
        const std::vector<int> radii
            = opt.quick ? std::vector<int>{16, 50} : std::vector<int>{16, 32, 50, 100};
        const std::vector<std::pair<int, int>> sizes = {{20, 40}, {40, 80}, {70, 110}, {120, 240}};
        for (const char *method : {"exhaustive", "particle"}) {
            for (int m : radii) {
                for (auto [sw, sh] : sizes) {
                    sw = std::max(8, static_cast<int>(sw * scale));
                    sh = std::max(8, static_cast<int>(sh * scale));
                    if (std::string(method) == "particle" && (sw != bw || sh != bh))
                        continue; // the particle filter is timed at the reference size only
                    progress("[speed " + std::to_string(w) + "x" + std::to_string(h) + "] cht-"
                        + method + " m=" + std::to_string(m) + " " + std::to_string(sw) + "x"
                        + std::to_string(sh));
                    const bool particle = std::string(method) == "particle";
                    const chtbench::Spread s = timeIt(
                        [m, particle] {
                            cht::TrackerParams p;
                            p.searchRadius = m;
                            if (particle)
                                p.method = cht::SearchMethod::Particle;
                            return std::unique_ptr<AnyTracker>(std::make_unique<Ours>(p));
                        },
                        sw, sh);
                    std::string ratios;
                    if (sw == bw && sh == bh) {
                        char buf[160];
                        std::snprintf(buf, sizeof buf, "  = %.2fx KCF, %.2fx MOSSE, %.3fx CSRT",
                            s.median / peers["KCF"], s.median / peers["MOSSE"],
                            s.median / peers["CSRT"]);
                        ratios = buf;
                    }
                    std::printf(
                        "  cht-%-10s m=%-3d %3dx%-3d %8.3f ms [%.3f .. %.3f]  %8.0f fps%s\n",
                        method, m, sw, sh, s.median, s.p10, s.p90, 1000.0 / s.median,
                        (ratios + lastDetail).c_str());
                    json << (first ? "" : ",") << "{\"method\":\"" << method << "\",\"m\":" << m
                         << ",\"box\":[" << sw << "," << sh << "],\"median\":" << s.median
                         << ",\"p10\":" << s.p10 << ",\"p90\":" << s.p90
                         << ",\"ratio_kcf\":" << s.median / peers["KCF"]
                         << ",\"ratio_mosse\":" << s.median / peers["MOSSE"] << "}";
                    first = false;
                }
            }
        }
        json << "],\"many\":[";
        // Many targets through the element's thread pool (MultiTracker, one thread per core).
        first = true;
        const std::vector<int> counts
            = opt.quick ? std::vector<int>{1, 8} : std::vector<int>{1, 8, 32, 128};
        for (int count : counts) {
            cht::synth::SequenceSpec crowd = cht::synth::defaultScene(w, h, frames, count, 91);
            cht::synth::SequenceGenerator cg(crowd);
            cht::TrackerParams p;
            p.searchRadius = static_cast<int>(16 * scale + 0.5);
            cht::MultiTracker mt(p, 0);
            std::vector<std::vector<std::uint8_t>> cf(static_cast<std::size_t>(frames));
            for (int n = 0; n < frames; ++n)
                cg.render(n, cf[static_cast<std::size_t>(n)]);
            auto view = [&](int n) {
                return cht::ImageView::packed(
                    cht::PixelFormat::RGB, cf[static_cast<std::size_t>(n)].data(), w * 3, w, h);
            };
            for (int t = 0; t < count; ++t)
                mt.add(static_cast<std::uint32_t>(t + 1), view(0), cg.truth(t, 0));
            std::vector<double> ms;
            progress("[speed " + std::to_string(w) + "x" + std::to_string(h) + "] "
                + std::to_string(count) + " targets");
            for (int n = 1; n < frames; ++n) {
                const auto t = Clock::now();
                mt.update(view(n));
                ms.push_back(msSince(t));
            }
            const chtbench::Spread s = chtbench::spread(ms);
            std::printf("  %3d targets (m=%d, %u threads): %8.3f ms per frame, %.3f ms per "
                        "target-frame, %.0f fps\n",
                count, p.searchRadius, mt.threads(), s.median, s.median / count, 1000.0 / s.median);
            json << (first ? "" : ",") << "{\"targets\":" << count
                 << ",\"threads\":" << mt.threads() << ",\"frame_median\":" << s.median
                 << ",\"per_target\":" << s.median / count << "}";
            first = false;
        }
        json << "]}";
    }
    json << "}";
    progress("");
}

void usage()
{
    std::fprintf(stderr,
        "usage: chtbench [--otb DIR]... [--generated] [--speed] [--all] [--out DIR]\n"
        "                [--frames N] [--gen-frames N] [--radius M] [--only NAME,...] [--quick]\n"
        "  --otb DIR     a sequence folder (DIR/img, DIR/groundtruth_rect*.txt) or a folder of "
        "them\n"
        "  --generated   the project's generated sequences with ground truth\n"
        "  --speed       timing on generated 720x576 and 360x288 frames\n"
        "  --all         --otb ../shared/data/otb (when present) --generated --speed\n"
        "  --out DIR     where results.json and the plots go (default out/bench)\n"
        "  --frames N    use at most N frames of each OTB sequence\n"
        "  --only LIST   trackers to run (cht-exhaustive, cht-paper, cht-particle, cht-adapt,\n"
        "                KCF, CSRT, MOSSE, MedianFlow, MIL, CamShift)\n"
        "  --quick       few frames and settings (the test suite's smoke run)\n");
}

} // namespace

int main(int argc, char **argv)
{
    Options opt;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        // A non-negative integer argument, or a usage error naming the option.
        auto number = [&](const std::string &text) {
            char *end = nullptr;
            const long v = std::strtol(text.c_str(), &end, 10);
            if (text.empty() || *end != '\0' || v < 0 || v > 1000000) {
                std::fprintf(stderr, "chtbench: %s needs a non-negative integer, not \"%s\"\n",
                    a.c_str(), text.c_str());
                std::exit(2);
            }
            return static_cast<int>(v);
        };
        auto value = [&]() -> std::string {
            if (i + 1 >= argc) {
                usage();
                std::exit(2);
            }
            return argv[++i];
        };
        if (a == "--otb")
            opt.otbDirs.push_back(value());
        else if (a == "--generated")
            opt.generated = true;
        else if (a == "--speed")
            opt.speed = true;
        else if (a == "--all") {
            opt.generated = opt.speed = true;
            const fs::path shared = fs::path("..") / "shared" / "data" / "otb";
            if (fs::is_directory(shared))
                opt.otbDirs.push_back(shared);
            else
                std::fprintf(stderr, "chtbench: %s not found, running without real sequences\n",
                    shared.c_str());
        } else if (a == "--out")
            opt.out = value();
        else if (a == "--frames")
            opt.maxFrames = number(value());
        else if (a == "--gen-frames")
            opt.generatedFrames = std::max(3, number(value()));
        else if (a == "--radius")
            opt.radius = number(value());
        else if (a == "--quick")
            opt.quick = true;
        else if (a == "--only") {
            std::stringstream ss(value());
            std::string n;
            while (std::getline(ss, n, ','))
                opt.only.push_back(n);
        } else {
            usage();
            return 2;
        }
    }
    if (opt.otbDirs.empty() && !opt.generated && !opt.speed) {
        usage();
        return 2;
    }
    std::error_code ec;
    fs::create_directories(opt.out, ec);
    if (ec) {
        std::fprintf(
            stderr, "chtbench: cannot create %s: %s\n", opt.out.c_str(), ec.message().c_str());
        return 1;
    }
    cv::setNumThreads(1); // one core per tracker, as in the element's per-target work
    const auto kinds = trackerKinds(opt.radius, opt.only);
    std::ofstream json(opt.out / "results.json");
    json << "{\"machine_threads\":" << std::thread::hardware_concurrency()
         << ",\"radius\":" << opt.radius;

    if (!opt.otbDirs.empty()) {
        std::vector<Sequence> seqs;
        for (const fs::path &d : opt.otbDirs) {
            std::vector<fs::path> dirs;
            if (fs::is_directory(d / "img"))
                dirs.push_back(d);
            else if (fs::is_directory(d))
                for (const auto &e : fs::directory_iterator(d))
                    if (fs::is_directory(e.path() / "img"))
                        dirs.push_back(e.path());
            std::sort(dirs.begin(), dirs.end());
            if (dirs.empty()) {
                std::fprintf(stderr, "chtbench: %s holds no OTB sequence\n", d.c_str());
                return 1;
            }
            for (const auto &s : dirs) {
                progress("[load] " + s.string());
                std::string error;
                auto loaded = loadOtb(s, opt.maxFrames, &error);
                if (loaded.empty()) {
                    std::fprintf(stderr, "\nchtbench: %s\n", error.c_str());
                    return 1;
                }
                for (auto &q : loaded)
                    seqs.push_back(std::move(q));
            }
        }
        AccuracyReport rep;
        accuracy("real", seqs, kinds, rep);
        json << ",\"real\":";
        printAccuracy("Real sequences", rep, json, opt.out, "real");
    }
    if (opt.generated) {
        AccuracyReport rep;
        accuracy("generated", generatedSequences(opt.quick ? 12 : opt.generatedFrames), kinds, rep);
        json << ",\"generated\":";
        printAccuracy("Generated sequences", rep, json, opt.out, "generated");
    }
    if (opt.speed) {
        json << ",\"speed\":";
        speed(opt, json);
    }
    json << "}\n";
    std::printf(
        "\nresults: %s, plots: %s/*.png\n", (opt.out / "results.json").c_str(), opt.out.c_str());
    return 0;
}
