// SPDX-License-Identifier: LGPL-2.1-or-later
// chtbench: accuracy and speed of the colorhisttrack element next to cvtracker's CSRT, KCF and
// MOSSE, through the decode paths users have (imread, jpegdec to RGB/I420/NV12, an H.264 round
// trip), on OTB-layout folders and generated sequences; many-target and search-radius timing.
// Writes results.json and a text table; bench/plots.py draws the plots from the JSON.
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/tracking.hpp>
#include <opencv2/tracking/tracking_legacy.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <unistd.h>
#include <vector>

#include <gst/video/video.h>

#include "colorhisttrack/multitracker.h"
#include "colorhisttrack/tracker.h"
#include "gstrun.h"
#include "json.h"
#include "metrics.h"
#include "spread.h"
#include "synth.h"

#ifndef CHTBENCH_PLUGIN_DIR
#define CHTBENCH_PLUGIN_DIR ""
#endif
#ifndef CHTBENCH_REGISTRY
#define CHTBENCH_REGISTRY ""
#endif
#ifndef CHTBENCH_PLOTS
#define CHTBENCH_PLOTS ""
#endif

namespace fs = std::filesystem;
using chtbench::Json;
using chtbench::RectF;

namespace
{

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t)
{
    return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

// A one-line progress note on stderr when it is a terminal (rewritten in place).
void progress(const std::string &what)
{
    static const bool tty = isatty(2);
    if (!tty)
        return;
    std::fprintf(stderr, "\r\033[K%s", what.c_str());
    std::fflush(stderr);
}

// ---------------------------------------------------------------------------------------
// The imread path: OpenCV-decoded BGR frames, our core library and OpenCV's trackers called
// directly (the benchmark as it was before the GStreamer paths).

class AnyTracker
{
public:
    virtual ~AnyTracker() = default;
    virtual bool init(const cv::Mat &frame, const RectF &box) = 0;
    virtual RectF update(const cv::Mat &frame) = 0;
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
        if (!tracker_.update(viewOf(frame), &r) || r.state != cht::TargetState::Tracking)
            return RectF{0, 0, 0, 0, false}; // as the element: a lost target has no box
        return RectF{double(r.box.x), double(r.box.y), double(r.box.width), double(r.box.height)};
    }

private:
    cht::Tracker tracker_{cht::TrackerParams{}};
};

cv::Mat colour(const cv::Mat &m)
{
    if (m.channels() == 3)
        return m;
    cv::Mat c;
    cv::cvtColor(m, c, cv::COLOR_GRAY2BGR);
    return c;
}

// Boxes as cvtracker reports them: none on a frame where update() fails.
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
        return true;
    }
    RectF update(const cv::Mat &frame) override
    {
        cv::Rect r;
        if (tracker_->update(colour(frame), r))
            return RectF{double(r.x), double(r.y), double(r.width), double(r.height)};
        return RectF{0, 0, 0, 0, false};
    }

private:
    cv::Ptr<cv::Tracker> tracker_;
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
        return tracker_->init(colour(frame), cv::Rect2d(b.x, b.y, b.w, b.h));
    }
    RectF update(const cv::Mat &frame) override
    {
        cv::Rect2d r;
        if (tracker_->update(colour(frame), r))
            return RectF{r.x, r.y, r.width, r.height};
        return RectF{0, 0, 0, 0, false};
    }

private:
    cv::Ptr<cv::legacy::Tracker> tracker_;
};

std::unique_ptr<AnyTracker> openCvPeer(const std::string &name)
{
    if (name == "CSRT")
        return std::make_unique<OpenCvTracker>(cv::TrackerCSRT::create());
    if (name == "KCF")
        return std::make_unique<OpenCvTracker>(cv::TrackerKCF::create());
    if (name == "MIL")
        return std::make_unique<OpenCvTracker>(cv::TrackerMIL::create());
    if (name == "MOSSE")
        return std::make_unique<LegacyTracker>(cv::legacy::TrackerMOSSE::create());
    if (name == "MedianFlow")
        return std::make_unique<LegacyTracker>(cv::legacy::TrackerMedianFlow::create());
    if (name == "Boosting")
        return std::make_unique<LegacyTracker>(cv::legacy::TrackerBoosting::create());
    if (name == "TLD")
        return std::make_unique<LegacyTracker>(cv::legacy::TrackerTLD::create());
    return nullptr;
}

// ---------------------------------------------------------------------------------------
// Trackers as the benchmark names them.

struct TrackerDef {
    std::string name; // "cht", a variant's name, or a cvtracker algorithm
    bool ours = false;
    std::string props; // ours: extra colorhisttrack properties
};

const std::vector<std::string> kPeers
    = {"CSRT", "KCF", "MOSSE", "MedianFlow", "MIL", "Boosting", "TLD"};

chtbench::ElementSpec elementSpec(const TrackerDef &t, const RectF &box, std::string *error)
{
    chtbench::ElementSpec spec;
    const int x = std::max(0, static_cast<int>(std::lround(box.x)));
    const int y = std::max(0, static_cast<int>(std::lround(box.y)));
    const int w = std::max(1, static_cast<int>(std::lround(box.w)));
    const int h = std::max(1, static_cast<int>(std::lround(box.h)));
    if (t.ours) {
        spec.factory = "colorhisttrack";
        spec.props.emplace_back("roi",
            std::to_string(x) + "," + std::to_string(y) + "," + std::to_string(w) + ","
                + std::to_string(h));
        if (!chtbench::parseProps(t.props, &spec.props, error))
            return {};
    } else {
        spec.factory = "cvtracker";
        spec.needsRgb = true;
        spec.props = {{"algorithm", t.name}, {"draw-rect", "false"},
            {"object-initial-x", std::to_string(x)}, {"object-initial-y", std::to_string(y)},
            {"object-initial-width", std::to_string(w)},
            {"object-initial-height", std::to_string(h)}};
    }
    return spec;
}

// ---------------------------------------------------------------------------------------
// Sequences: encoded images plus ground truth.

struct Sequence {
    std::string name;
    chtbench::EncodedSequence images;
    std::vector<RectF> truth;
    std::size_t first = 0; // first frame with a visible target: the start box
};

std::optional<std::vector<std::uint8_t>> readFile(const fs::path &p)
{
    std::ifstream in(p, std::ios::binary);
    if (!in)
        return std::nullopt;
    return std::vector<std::uint8_t>(
        (std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

bool finish(Sequence &s, std::string *error)
{
    const std::size_t n = std::min(s.truth.size(), s.images.images.size());
    s.truth.resize(n);
    s.images.images.resize(n);
    while (s.first < n && !s.truth[s.first].valid)
        ++s.first;
    if (s.first + 1 >= n) {
        *error = s.name + ": fewer than two frames from the first visible target on";
        return false;
    }
    cv::Mat m = cv::imdecode(s.images.images[0], cv::IMREAD_UNCHANGED);
    if (m.empty()) {
        *error = s.name + ": the first image cannot be decoded";
        return false;
    }
    s.images.width = m.cols;
    s.images.height = m.rows;
    return true;
}

// An OTB folder: one Sequence per groundtruth_rect[.N].txt.
std::vector<Sequence> loadOtb(const fs::path &dir, int maxFrames, std::string *error)
{
    std::vector<fs::path> files;
    std::string ext;
    for (const auto &e : fs::directory_iterator(dir / "img")) {
        std::string x = e.path().extension().string();
        std::transform(x.begin(), x.end(), x.begin(), ::tolower);
        if (x == ".jpeg")
            x = ".jpg";
        if (x != ".jpg" && x != ".png")
            continue;
        if (!ext.empty() && x != ext) {
            *error = dir.string() + ": img/ mixes .jpg and .png";
            return {};
        }
        ext = x;
        files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    std::vector<fs::path> truths;
    for (const auto &e : fs::directory_iterator(dir)) {
        const std::string n = e.path().filename().string();
        if (n.rfind("groundtruth_rect", 0) == 0 && e.path().extension() == ".txt")
            truths.push_back(e.path());
    }
    std::sort(truths.begin(), truths.end());
    if (files.empty() || truths.empty()) {
        *error = dir.string() + ": no img/*.jpg|png frames or no groundtruth_rect*.txt";
        return {};
    }
    if (maxFrames > 0 && static_cast<int>(files.size()) > maxFrames)
        files.resize(static_cast<std::size_t>(maxFrames));
    chtbench::EncodedSequence enc;
    enc.mime = ext == ".png" ? "image/png" : "image/jpeg";
    for (const auto &p : files) {
        auto bytes = readFile(p);
        if (!bytes || bytes->empty()) {
            *error = "cannot read " + p.string();
            return {};
        }
        enc.images.push_back(std::move(*bytes));
    }
    std::vector<Sequence> out;
    for (const auto &t : truths) {
        auto text = readFile(t);
        std::string perr;
        auto gt = chtbench::parseGroundTruth(
            text ? std::string(text->begin(), text->end()) : std::string(), &perr);
        if (!gt) {
            *error = t.string() + ": " + perr;
            return {};
        }
        Sequence s;
        s.name = dir.filename().string()
            + (truths.size() > 1 ? "." + t.stem().extension().string().substr(1) : "");
        s.images = enc;
        s.truth = *gt;
        if (!finish(s, error))
            return {};
        out.push_back(std::move(s));
    }
    return out;
}

// Generated sequences modelled on the paper's scenes, encoded as JPEG (quality 90) in memory
// so that they go through the same decode paths as real sequences.
std::vector<Sequence> generatedSequences(int frames, bool few, std::string *error)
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
        {"gen-noisy", [](auto &s) { s.noise = 30; }},
        {"gen-lookalike",
            [](auto &s) {
                s.targets.push_back(s.targets[0]);
                s.targets[1].x0 = s.width - s.targets[0].x0 - s.targets[0].width;
                s.targets[1].vx = -s.targets[0].vx;
            }},
        // The long-term scenes (issue 19; core/synth/synth.h): the target leaves the frame
        // and comes back while a look-alike stands inside it, or hides while a look-alike
        // crosses its place. Honest: no box while it is out or hidden, none on the look-alike.
        {"gen-leave", cht::synth::makeLeaveAndReturn},
        {"gen-hide", cht::synth::makeHiddenLookalike},
    };
    std::vector<Sequence> out;
    std::uint32_t seed = 100;
    for (const Variant &v : variants) {
        ++seed;
        const std::string name = v.name;
        if (few && name != "gen-plain" && name != "gen-occlusion" && name != "gen-lookalike")
            continue;
        cht::synth::SequenceSpec spec = cht::synth::defaultScene(360, 288, frames, 1, seed);
        v.tweak(spec);
        cht::synth::SequenceGenerator gen(spec);
        Sequence s;
        s.name = v.name;
        s.images.mime = "image/jpeg";
        std::vector<std::uint8_t> rgb;
        for (int n = 0; n < frames; ++n) {
            gen.render(n, rgb);
            cv::Mat m(spec.height, spec.width, CV_8UC3, rgb.data());
            cv::Mat bgr;
            cv::cvtColor(m, bgr, cv::COLOR_RGB2BGR);
            std::vector<std::uint8_t> jpg;
            cv::imencode(".jpg", bgr, jpg, {cv::IMWRITE_JPEG_QUALITY, 90});
            s.images.images.push_back(std::move(jpg));
            const cht::Box b = gen.truth(0, n);
            s.truth.push_back(
                RectF{double(b.x), double(b.y), double(b.width), double(b.height), !b.empty()});
        }
        if (!finish(s, error))
            return {};
        out.push_back(std::move(s));
    }
    return out;
}

// ---------------------------------------------------------------------------------------
// One run of one tracker on one path of one sequence.

struct RunResult {
    chtbench::Scores scores;
    chtbench::Spread ms;
    std::vector<double> rawMs;
    int missing = 0; // scored frames without a box
    int hidden = 0; // frames where the target is invisible (NaN ground truth)
    int boxesWhileHidden = 0; // of those, frames where the tracker still showed a box
    chtbench::LongTermScores longTerm;
    chtbench::Reliability reliability; // shown boxes by confidence (colorhisttrack's)
    std::vector<RectF> boxes; // as shown, from the start frame (for --dump-boxes)
    bool ran = false;
    std::string error;
};

RunResult scoreRun(const Sequence &seq, const std::vector<RectF> &boxes, std::vector<double> ms,
    const std::vector<double> &confidences = {})
{
    RunResult r;
    r.ran = true;
    std::vector<RectF> truth(seq.truth.begin() + static_cast<long>(seq.first), seq.truth.end());
    std::vector<RectF> got = boxes;
    got.resize(truth.size(), RectF{0, 0, 0, 0, false});
    r.scores = chtbench::score(truth, got);
    r.longTerm = chtbench::longTerm(truth, got);
    r.reliability = chtbench::reliability(truth, got, confidences);
    for (std::size_t i = 1; i < truth.size(); ++i) {
        if (truth[i].valid && !got[i].valid)
            ++r.missing;
        if (!truth[i].valid) {
            ++r.hidden;
            r.boxesWhileHidden += got[i].valid ? 1 : 0;
        }
    }
    // The first frame (the element learns its model there) is not timed, as it is not scored.
    if (!ms.empty())
        ms.erase(ms.begin());
    r.ms = chtbench::spread(ms);
    r.rawMs = std::move(ms);
    r.boxes = boxes;
    return r;
}

RunResult runImread(const TrackerDef &t, const Sequence &seq, const std::vector<cv::Mat> &mats)
{
    std::unique_ptr<AnyTracker> tracker
        = t.ours ? std::unique_ptr<AnyTracker>(std::make_unique<Ours>()) : openCvPeer(t.name);
    std::vector<RectF> boxes;
    std::vector<double> ms;
    if (!tracker->init(mats[seq.first], seq.truth[seq.first])) {
        RunResult r = scoreRun(seq, boxes, ms);
        r.error = "init failed";
        return r;
    }
    boxes.push_back(seq.truth[seq.first]);
    ms.push_back(0);
    for (std::size_t n = seq.first + 1; n < mats.size(); ++n) {
        const auto t0 = Clock::now();
        boxes.push_back(tracker->update(mats[n]));
        ms.push_back(msSince(t0));
    }
    return scoreRun(seq, boxes, ms);
}

// ---------------------------------------------------------------------------------------

struct Options {
    std::vector<fs::path> otbDirs;
    std::vector<fs::path> motDirs;
    bool generated = false;
    bool speed = false;
    bool quick = false;
    bool plots = true;
    int maxFrames = 0;
    int generatedFrames = 120;
    fs::path out = "out/bench";
    std::vector<std::string> paths = {"imread", "rgb", "i420", "nv12", "h264"};
    std::vector<TrackerDef> trackers;
    std::string pluginDir = CHTBENCH_PLUGIN_DIR;
    int opencvThreads = -1; // --opencv-threads; -1: OpenCV's default
    fs::path dump; // --dump-frames: decoded frames as PNG, to look at what trackers get
    fs::path dumpBoxes; // --dump-boxes: every frame's box of every run, as text
};

// Writes one run's boxes, a line per frame from the start frame: x y w h (%.17g), or "-" for a
// frame without a box; two runs gave the same boxes exactly when their files are equal.
void dumpBoxes(const fs::path &dir, const std::string &set, const Sequence &seq,
    const std::string &path, const std::string &tracker, const std::vector<RectF> &boxes)
{
    std::error_code ec;
    fs::create_directories(dir / set, ec);
    std::ofstream out(dir / set / (seq.name + "." + path + "." + tracker + ".txt"));
    char line[160];
    for (const RectF &b : boxes) {
        if (b.valid)
            std::snprintf(line, sizeof line, "%.17g %.17g %.17g %.17g\n", b.x, b.y, b.w, b.h);
        else
            std::snprintf(line, sizeof line, "-\n");
        out << line;
    }
}

// Writes frames 0, 1 and every 25th of a decoded path as PNG (converted to RGB by GStreamer's
// own videoconvert when needed).
void dumpFrames(const chtbench::Frames &frames, const fs::path &dir)
{
    std::error_code ec;
    fs::create_directories(dir, ec);
    for (std::size_t n = 0; n < frames.buffers.size(); ++n) {
        if (n > 1 && n % 25 != 0)
            continue;
        GstVideoInfo info;
        if (!gst_video_info_from_caps(&info, frames.caps))
            return;
        GstVideoFrame vf;
        if (!gst_video_frame_map(&vf, &info, frames.buffers[n], GST_MAP_READ))
            return;
        cv::Mat out;
        const int w = frames.width, h = frames.height;
        if (frames.format == "RGB") {
            cv::Mat m(h, w, CV_8UC3, GST_VIDEO_FRAME_PLANE_DATA(&vf, 0),
                static_cast<std::size_t>(GST_VIDEO_FRAME_PLANE_STRIDE(&vf, 0)));
            cv::cvtColor(m, out, cv::COLOR_RGB2BGR);
        } else {
            // I420 / NV12: the luma plane is enough to check geometry and order.
            cv::Mat m(h, w, CV_8UC1, GST_VIDEO_FRAME_PLANE_DATA(&vf, 0),
                static_cast<std::size_t>(GST_VIDEO_FRAME_PLANE_STRIDE(&vf, 0)));
            out = m.clone();
        }
        gst_video_frame_unmap(&vf);
        char name[32];
        std::snprintf(name, sizeof name, "%06zu.png", n + 1);
        cv::imwrite((dir / name).string(), out);
    }
}

Json spreadJson(const chtbench::Spread &s)
{
    Json j = Json::object();
    j["median"] = s.median;
    j["p99"] = s.p99;
    j["mean"] = s.mean;
    j["p10"] = s.p10;
    j["p90"] = s.p90;
    j["max"] = s.max;
    j["frames"] = s.count;
    j["p99_over_median"] = s.median > 0 ? s.p99 / s.median : NAN;
    return j;
}

std::string fmt(const char *f, double v)
{
    char buf[64];
    std::snprintf(buf, sizeof buf, f, v);
    return buf;
}

const std::vector<std::string> kSpreadPaths = {"rgb", "i420", "nv12", "h264"};

// Runs every tracker on every path of every sequence of a set; fills `json`.
bool accuracySet(
    const std::string &setName, const std::vector<Sequence> &seqs, const Options &opt, Json &json)
{
    // results[path][tracker] per sequence, in sequence order.
    std::map<std::string, std::map<std::string, std::vector<RunResult>>> all;
    Json seqArray = Json::array();
    std::printf("\n== %s: %zu sequences; success AUC per path (precision at 20 px in the JSON)\n",
        setName.c_str(), seqs.size());
    std::printf("%-24s %-10s", "sequence", "tracker");
    for (const auto &p : opt.paths)
        std::printf(" %7s", p.c_str());
    std::printf("  spread\n");
    for (const Sequence &seq : seqs) {
        Json sj = Json::object();
        sj["name"] = seq.name;
        sj["frames"] = seq.truth.size() - seq.first;
        sj["width"] = seq.images.width;
        sj["height"] = seq.images.height;
        sj["format"] = seq.images.mime;
        Json &res = sj["results"];
        res = Json::object();
        std::map<std::string, std::map<std::string, RunResult>> here; // path -> tracker
        for (const std::string &path : opt.paths) {
            Json &pj = res[path];
            pj = Json::object();
            if (path == "imread") {
                std::vector<cv::Mat> mats(seq.images.images.size());
                for (std::size_t n = seq.first; n < mats.size(); ++n) {
                    cv::Mat m = cv::imdecode(seq.images.images[n], cv::IMREAD_UNCHANGED);
                    if (m.channels() == 4)
                        cv::cvtColor(m, m, cv::COLOR_BGRA2BGR);
                    if (m.depth() != CV_8U)
                        m.convertTo(m, CV_8U, 1.0 / 256);
                    mats[n] = m;
                }
                for (const TrackerDef &t : opt.trackers) {
                    // Only the element's defaults exist in the core path; variants and
                    // --element-props need the element.
                    if (t.ours && (t.name != "cht" || !t.props.empty()))
                        continue;
                    progress("[" + setName + "] " + seq.name + " imread " + t.name);
                    here[path][t.name] = runImread(t, seq, mats);
                    if (!opt.dumpBoxes.empty())
                        dumpBoxes(
                            opt.dumpBoxes, setName, seq, path, t.name, here[path][t.name].boxes);
                }
            } else {
                progress("[" + setName + "] " + seq.name + " " + path + ": decoding");
                std::string error;
                auto frames = chtbench::decode(seq.images, path, seq.first, &error);
                if (!frames) {
                    std::fprintf(stderr, "\nchtbench: %s, path %s: %s\n", seq.name.c_str(),
                        path.c_str(), error.c_str());
                    return false;
                }
                if (!opt.dump.empty())
                    dumpFrames(*frames, opt.dump / seq.name / path);
                pj["decode_seconds"] = frames->decodeSeconds;
                pj["frame_format"] = frames->format;
                for (const TrackerDef &t : opt.trackers) {
                    progress("[" + setName + "] " + seq.name + " " + path + " " + t.name);
                    std::string serr;
                    chtbench::ElementSpec spec = elementSpec(t, seq.truth[seq.first], &serr);
                    if (!serr.empty()) {
                        std::fprintf(stderr, "\nchtbench: %s: %s\n", t.name.c_str(), serr.c_str());
                        return false;
                    }
                    const double timeout = 60.0 + 2.0 * frames->buffers.size();
                    auto run = chtbench::runElement(*frames, spec, timeout, &serr);
                    if (!run) {
                        std::fprintf(stderr, "\nchtbench: %s, path %s, %s: %s\n", seq.name.c_str(),
                            path.c_str(), t.name.c_str(), serr.c_str());
                        return false;
                    }
                    here[path][t.name] = scoreRun(seq, run->boxes, run->ms, run->confidences);
                    if (!opt.dumpBoxes.empty())
                        dumpBoxes(
                            opt.dumpBoxes, setName, seq, path, t.name, here[path][t.name].boxes);
                }
            }
            for (auto &[tname, r] : here[path]) {
                Json tj = Json::object();
                tj["auc"] = r.scores.auc;
                tj["precision20"] = r.scores.precision20;
                tj["mean_overlap"] = r.scores.meanOverlap;
                tj["scored_frames"] = r.scores.frames;
                tj["frames_without_box"] = r.missing;
                tj["hidden_frames"] = r.hidden;
                tj["boxes_while_hidden"] = r.boxesWhileHidden;
                tj["lt_precision"] = r.longTerm.precision;
                tj["lt_recall"] = r.longTerm.recall;
                tj["lt_f"] = r.longTerm.f;
                tj["boxes_shown"] = r.longTerm.shown;
                tj["boxes_wrong"] = r.longTerm.wrong;
                tj["success"] = r.scores.success;
                tj["precision"] = r.scores.precision;
                tj["ms"] = spreadJson(r.ms);
                pj[tname] = tj;
            }
        }
        // Spread across the GStreamer paths.
        Json &spj = sj["spread"];
        spj = Json::object();
        for (const TrackerDef &t : opt.trackers) {
            double lo = 2, hi = -1;
            int count = 0;
            for (const auto &p : kSpreadPaths) {
                auto pit = here.find(p);
                if (pit == here.end() || !pit->second.count(t.name))
                    continue;
                const double a = pit->second.at(t.name).scores.auc;
                lo = std::min(lo, a);
                hi = std::max(hi, a);
                ++count;
            }
            if (count >= 2)
                spj[t.name] = hi - lo;
        }
        // Text rows.
        progress("");
        for (const TrackerDef &t : opt.trackers) {
            std::printf("%-24s %-10s", seq.name.c_str(), t.name.c_str());
            for (const auto &p : opt.paths) {
                auto it = here[p].find(t.name);
                std::printf(
                    " %7s", it == here[p].end() ? "-" : fmt("%.3f", it->second.scores.auc).c_str());
            }
            const Json *sp = spj.find(t.name);
            std::printf("  %s\n", sp ? fmt("%.3f", sp->number()).c_str() : "-");
        }
        for (auto &[p, byTracker] : here)
            for (auto &[tn, r] : byTracker)
                all[p][tn].push_back(std::move(r));
        seqArray.push(sj);
    }
    progress("");

    // Summary per path and tracker.
    Json summary = Json::object();
    std::vector<std::string> longTermRows; // "precision recall F wrong%" per tracker and path
    std::vector<std::pair<std::string, chtbench::Reliability>> reliabilityRows; // "tracker path"
    std::printf("\n%s: mean success AUC over %zu sequences / precision at 20 px / median and p99 "
                "element ms per frame\n",
        setName.c_str(), seqs.size());
    std::printf("%-10s", "tracker");
    for (const auto &p : opt.paths)
        std::printf(" %26s", p.c_str());
    std::printf("  spread\n");
    for (const TrackerDef &t : opt.trackers) {
        std::printf("%-10s", t.name.c_str());
        for (const auto &p : opt.paths) {
            auto it = all[p].find(t.name);
            if (it == all[p].end()) {
                std::printf(" %26s", "-");
                continue;
            }
            std::vector<chtbench::Scores> sc;
            std::vector<chtbench::LongTermScores> lt;
            std::vector<double> ms;
            int missing = 0, hidden = 0, shown = 0, scored = 0;
            chtbench::Reliability rel;
            for (const auto &r : it->second) {
                rel.add(r.reliability);
                sc.push_back(r.scores);
                lt.push_back(r.longTerm);
                ms.insert(ms.end(), r.rawMs.begin(), r.rawMs.end());
                missing += r.missing;
                hidden += r.hidden;
                shown += r.boxesWhileHidden;
                scored += r.scores.frames;
            }
            const chtbench::Scores avg = chtbench::average(sc);
            const chtbench::Spread sp = chtbench::spread(ms);
            Json tj = Json::object();
            tj["auc"] = avg.auc;
            tj["precision20"] = avg.precision20;
            tj["mean_overlap"] = avg.meanOverlap;
            tj["success"] = avg.success;
            tj["precision"] = avg.precision;
            tj["ms"] = spreadJson(sp);
            tj["scored_frames"] = scored;
            tj["frames_without_box"] = missing;
            tj["hidden_frames"] = hidden;
            tj["boxes_while_hidden"] = shown;
            const chtbench::LongTermScores lts = chtbench::averageLongTerm(lt);
            tj["lt_precision"] = lts.precision;
            tj["lt_recall"] = lts.recall;
            tj["lt_f"] = lts.f;
            tj["boxes_shown"] = lts.shown;
            tj["boxes_wrong"] = lts.wrong;
            tj["wrong_share"] = chtbench::wrongShare(lts);
            if (std::any_of(std::begin(rel.bins), std::end(rel.bins),
                    [](const chtbench::ReliabilityBin &b) { return b.shown > 0; })) {
                Json bins = Json::array();
                for (int b = 0; b < chtbench::kReliabilityBins; ++b) {
                    Json bj = Json::object();
                    bj["from"] = chtbench::kReliabilityEdges[b];
                    bj["to"] = chtbench::kReliabilityEdges[b + 1];
                    bj["shown"] = rel.bins[b].shown;
                    bj["overlapping"] = rel.bins[b].overlapping;
                    bj["iou_half"] = rel.bins[b].half;
                    bins.push(bj);
                }
                tj["reliability"] = bins;
                reliabilityRows.emplace_back(t.name + " " + p, rel);
            }
            longTermRows.push_back(fmt("%.3f", lts.precision) + " " + fmt("%.3f", lts.recall) + " "
                + fmt("%.3f", lts.f) + " " + fmt("%.1f%%", 100 * chtbench::wrongShare(lts)));
            Json per = Json::array();
            for (const auto &r : it->second)
                per.push(r.scores.auc);
            tj["per_sequence_auc"] = per;
            summary[p][t.name] = tj;
            std::printf(" %7.3f %6.3f %5.2f/%6.2f", avg.auc, avg.precision20, sp.median, sp.p99);
        }
        // Mean over sequences of the spread.
        double sum = 0;
        int n = 0;
        {
            // From the per-path results (in sequence order for every path).
            for (std::size_t i = 0; i < seqs.size(); ++i) {
                double lo = 2, hi = -1;
                int k = 0;
                for (const auto &p : kSpreadPaths) {
                    auto pit = all.find(p);
                    if (pit == all.end() || !pit->second.count(t.name))
                        continue;
                    const double a = pit->second.at(t.name)[i].scores.auc;
                    lo = std::min(lo, a);
                    hi = std::max(hi, a);
                    ++k;
                }
                if (k >= 2) {
                    sum += hi - lo;
                    ++n;
                }
            }
        }
        if (n > 0) {
            summary["spread"][t.name] = sum / n;
            std::printf("  %.3f", sum / n);
        }
        std::printf("\n");
    }
    // Long-term scores at the tracker's own decision to show a box (rows as the loop above).
    std::printf("%s: long-term precision / recall / F / share of shown boxes on nothing of the "
                "target\n",
        setName.c_str());
    {
        std::size_t row = 0;
        for (const TrackerDef &t : opt.trackers) {
            std::printf("%-10s", t.name.c_str());
            for (const auto &p : opt.paths)
                std::printf(" %26s",
                    all[p].count(t.name) && row < longTermRows.size() ? longTermRows[row++].c_str()
                                                                      : "-");
            std::printf("\n");
        }
    }
    // The shown boxes by their confidence: how many overlap the target at all, and by 0.5.
    if (!reliabilityRows.empty()) {
        std::printf("%s: shown boxes by confidence: count, share on the target (IoU > 0), share "
                    "with IoU >= 0.5\n%-16s",
            setName.c_str(), "tracker path");
        char cell[64];
        for (int b = 0; b < chtbench::kReliabilityBins; ++b) {
            std::snprintf(cell, sizeof cell, "[%.1f, %.1f%s", chtbench::kReliabilityEdges[b],
                chtbench::kReliabilityEdges[b + 1],
                b + 1 == chtbench::kReliabilityBins ? "]" : ")");
            std::printf(" %21s", cell);
        }
        std::printf("\n");
        for (const auto &[name, rel] : reliabilityRows) {
            std::printf("%-16s", name.c_str());
            for (const chtbench::ReliabilityBin &b : rel.bins) {
                if (b.shown == 0)
                    std::snprintf(cell, sizeof cell, "-");
                else
                    std::snprintf(cell, sizeof cell, "%6d %5.1f%% %5.1f%%", b.shown,
                        100.0 * b.overlapping / b.shown, 100.0 * b.half / b.shown);
                std::printf(" %21s", cell);
            }
            std::printf("\n");
        }
    }
    // Nothing of a table may wait in stdio's buffer: a process forked later (GStreamer's
    // helpers) would write it a second time.
    std::fflush(stdout);
    // Time ratios of ours to CSRT and MOSSE on each path (pooled medians, same run).
    for (const auto &p : opt.paths) {
        const Json *pj = summary.find(p);
        if (!pj)
            continue;
        for (const TrackerDef &t : opt.trackers) {
            if (!t.ours || !pj->find(t.name))
                continue;
            const double mine = (*(*pj->find(t.name)).find("ms")->find("median")).number();
            for (const char *peer : {"CSRT", "MOSSE", "KCF"}) {
                const Json *pp = pj->find(peer);
                if (!pp)
                    continue;
                const double theirs = pp->find("ms")->find("median")->number();
                summary["time_ratio"][p][t.name + "/" + peer] = theirs > 0 ? mine / theirs : NAN;
            }
        }
    }
    if (summary.find("time_ratio")) {
        std::printf("median time ratios (same run):");
        for (const auto &p : opt.paths)
            for (const TrackerDef &t : opt.trackers)
                for (const char *peer : {"CSRT", "MOSSE"}) {
                    const Json *r = summary.find("time_ratio")->find(p);
                    if (!r || !r->find(t.name + "/" + peer))
                        continue;
                    std::printf(" %s %s/%s %.3f;", p.c_str(), t.name.c_str(), peer,
                        r->find(t.name + "/" + peer)->number());
                }
        std::printf("\n");
    }
    json["sequences"] = seqArray;
    json["summary"] = summary;
    return true;
}

// ---------------------------------------------------------------------------------------
// Speed through the element: targets, search radius, one target against cvtracker.

std::vector<std::vector<std::uint8_t>> renderScene(const cht::synth::SequenceSpec &spec)
{
    cht::synth::SequenceGenerator gen(spec);
    std::vector<std::vector<std::uint8_t>> frames(static_cast<std::size_t>(spec.frames));
    for (int n = 0; n < spec.frames; ++n)
        gen.render(n, frames[static_cast<std::size_t>(n)]);
    return frames;
}

std::string roiString(const std::vector<cht::Box> &boxes)
{
    std::string s;
    for (const auto &b : boxes)
        s += (s.empty() ? "" : ";") + std::to_string(b.x) + "," + std::to_string(b.y) + ","
            + std::to_string(b.width) + "," + std::to_string(b.height);
    return s;
}

using chtbench::spreadBoxes;

std::optional<chtbench::Spread> timeElement(const chtbench::Frames &frames,
    const chtbench::ElementSpec &spec, std::string *error, int *boxesMax = nullptr)
{
    auto run = chtbench::runElement(frames, spec, 120.0 + 5.0 * frames.buffers.size(), error);
    if (!run)
        return std::nullopt;
    if (boxesMax)
        *boxesMax = run->boxesPerFrameMax;
    std::vector<double> ms = run->ms;
    if (!ms.empty())
        ms.erase(ms.begin()); // the learning frame
    return chtbench::spread(ms);
}

bool speed(const Options &opt, const std::vector<std::pair<std::string, std::string>> &userProps,
    Json &json)
{
    const int frames = opt.quick ? 8 : 60;
    std::string error;
    auto fail = [&](const std::string &what) {
        std::fprintf(stderr, "\nchtbench: speed, %s: %s\n", what.c_str(), error.c_str());
        return false;
    };
    auto ours = [&](const std::string &roi, int radius) {
        chtbench::ElementSpec s;
        s.factory = "colorhisttrack";
        s.props.emplace_back("roi", roi);
        for (const auto &p : userProps)
            s.props.push_back(p);
        if (radius > 0)
            s.props.emplace_back("search-radius", std::to_string(radius));
        return s;
    };
    std::printf("\n== Speed through the element (median / p99 ms per frame, %d frames)\n", frames);

    // 1. Time against the number of targets on a generated crowd and on vtest.avi.
    const std::vector<int> counts
        = opt.quick ? std::vector<int>{1, 5} : std::vector<int>{1, 5, 10, 20, 50, 100, 200};
    Json targets = Json::array();
    {
        const int maxCount = counts.back();
        cht::synth::SequenceSpec crowd = cht::synth::defaultScene(720, 576, frames, maxCount, 91);
        const auto rgb = renderScene(crowd);
        const chtbench::Frames gen = chtbench::fromRgb(rgb, 720, 576);
        cht::synth::SequenceGenerator g(crowd);
        std::optional<chtbench::Frames> vt;
        const fs::path vtest = fs::path("..") / "shared" / "data" / "video" / "vtest.avi";
        if (fs::exists(vtest)) {
            progress("[speed] decoding " + vtest.string());
            vt = chtbench::decodeFile(vtest.string(), frames, &error);
            if (!vt)
                return fail(vtest.string());
        }
        for (int count : counts) {
            std::vector<cht::Box> boxes;
            for (int t = 0; t < count; ++t)
                boxes.push_back(g.truth(t, 0));
            progress("[speed] generated crowd, " + std::to_string(count) + " targets");
            int shown = 0;
            auto s = timeElement(gen, ours(roiString(boxes), 0), &error, &shown);
            if (!s)
                return fail("crowd");
            Json j = Json::object();
            j["scene"] = "generated 720x576";
            j["targets"] = count;
            j["ms"] = spreadJson(*s);
            j["fps"] = 1000.0 / s->median;
            j["boxes_max"] = shown;
            targets.push(j);
            progress("");
            std::printf("  generated 720x576 %3d targets: %8.2f / %8.2f ms  %6.0f fps  "
                        "p99/median %.2f\n",
                count, s->median, s->p99, 1000.0 / s->median, s->p99 / s->median);
            if (vt) {
                progress("[speed] vtest.avi, " + std::to_string(count) + " targets");
                const auto vb = spreadBoxes(count, vt->width, vt->height, 32, 64);
                auto v = timeElement(*vt, ours(roiString(vb), 0), &error, &shown);
                if (!v)
                    return fail("vtest");
                Json k = Json::object();
                k["scene"]
                    = "vtest.avi " + std::to_string(vt->width) + "x" + std::to_string(vt->height);
                k["targets"] = count;
                k["ms"] = spreadJson(*v);
                k["fps"] = 1000.0 / v->median;
                k["boxes_max"] = shown;
                targets.push(k);
                progress("");
                std::printf("  vtest.avi %dx%d  %3d targets: %8.2f / %8.2f ms  %6.0f fps  "
                            "p99/median %.2f\n",
                    vt->width, vt->height, count, v->median, v->p99, 1000.0 / v->median,
                    v->p99 / v->median);
            }
        }
    }
    json["targets"] = targets;

    // 2. One target (70x110 at 720x576): search radius, and the peers on the same frames.
    cht::synth::SequenceSpec one = cht::synth::defaultScene(720, 576, frames, 1, 77);
    one.targets[0].width = 70;
    one.targets[0].height = 110;
    one.targets[0].x0 = 360;
    one.targets[0].y0 = 192;
    const chtbench::Frames oneFrames = chtbench::fromRgb(renderScene(one), 720, 576);
    const cht::Box b0 = cht::synth::SequenceGenerator(one).truth(0, 0);
    const std::string roi = roiString({b0});
    const std::vector<int> radii
        = opt.quick ? std::vector<int>{16, 50} : std::vector<int>{8, 16, 25, 50, 75, 100};
    Json radius = Json::array();
    double m50 = NAN;
    for (int m : radii) {
        progress("[speed] one target, m=" + std::to_string(m));
        auto s = timeElement(oneFrames, ours(roi, m), &error);
        if (!s)
            return fail("radius");
        if (m == 50)
            m50 = s->median;
        Json j = Json::object();
        j["m"] = m;
        j["ms"] = spreadJson(*s);
        radius.push(j);
        progress("");
        std::printf("  one target 70x110, m=%3d: %8.3f / %8.3f ms\n", m, s->median, s->p99);
    }
    json["radius"] = radius;
    Json peers = Json::object();
    for (const char *peer : {"MOSSE", "KCF", "CSRT"}) {
        progress(std::string("[speed] one target, cvtracker ") + peer);
        TrackerDef t{peer, false, ""};
        std::string serr;
        auto spec = elementSpec(
            t, RectF{double(b0.x), double(b0.y), double(b0.width), double(b0.height)}, &serr);
        auto s = timeElement(oneFrames, spec, &error);
        if (!s)
            return fail(peer);
        Json j = Json::object();
        j["ms"] = spreadJson(*s);
        j["ours_over_peer"] = m50 / s->median;
        peers[peer] = j;
        progress("");
        std::printf("  cvtracker %-6s: %8.3f / %8.3f ms   ours (m=50) / %s = %.2f\n", peer,
            s->median, s->p99, peer, m50 / s->median);
    }
    json["one_target_720x576"] = Json::object();
    json["one_target_720x576"]["ours_m50_ms"] = m50;
    json["one_target_720x576"]["peers"] = peers;
    progress("");
    return true;
}

// ---------------------------------------------------------------------------------------
// Crowds with identities (MOTChallenge folders): every person is started from their first box
// on the frame they first appear, and scored with the identity given by that start.

// The MOT sequences under `dir`: dir itself when it holds gt.txt or gt/gt.txt, else each
// sub-folder that does.
std::vector<fs::path> motSequences(const fs::path &dir)
{
    auto isSeq = [](const fs::path &d) {
        return fs::exists(d / "gt.txt") || fs::exists(d / "gt" / "gt.txt");
    };
    if (isSeq(dir))
        return {dir};
    std::vector<fs::path> out;
    std::error_code ec;
    for (const auto &e : fs::directory_iterator(dir, ec))
        if (e.is_directory() && isSeq(e.path()))
            out.push_back(e.path());
    std::sort(out.begin(), out.end());
    return out;
}

bool motSet(const fs::path &dir, const Options &opt, Json &json)
{
    std::string error;
    const auto seqs = motSequences(dir);
    if (seqs.empty()) {
        std::fprintf(
            stderr, "chtbench: %s: no MOTChallenge sequence (gt.txt or gt/gt.txt)\n", dir.c_str());
        return false;
    }
    std::printf("\n== mot: %zu sequence(s) from %s (jpegdec ! videoconvert to RGB, then "
                "colorhisttrack; each person started by add-target on their first frame)\n",
        seqs.size(), dir.c_str());
    std::printf("%-22s %-10s %7s %7s %9s %8s %7s %7s\n", "sequence", "tracker", "people", "IDF1",
        "on-other", "switches", "fps", "frames");
    std::fflush(stdout);
    Json arr = Json::array();
    for (const fs::path &seqDir : seqs) {
        const fs::path imgDir = fs::exists(seqDir / "img1") ? seqDir / "img1" : seqDir / "img";
        const fs::path gtFile
            = fs::exists(seqDir / "gt" / "gt.txt") ? seqDir / "gt" / "gt.txt" : seqDir / "gt.txt";
        std::vector<fs::path> files;
        std::error_code ec;
        // JPEG frames as MOTChallenge ships them; PNG as well (the tests' lossless ones).
        std::string ext;
        for (const auto &e : fs::directory_iterator(imgDir, ec)) {
            const std::string x = e.path().extension().string();
            if ((x == ".jpg" || x == ".png") && (ext.empty() || x == ext)) {
                ext = x;
                files.push_back(e.path());
            }
        }
        std::sort(files.begin(), files.end());
        if (opt.maxFrames > 0 && static_cast<int>(files.size()) > opt.maxFrames)
            files.resize(static_cast<std::size_t>(opt.maxFrames));
        const auto text = readFile(gtFile);
        auto truth = chtbench::parseMotTruth(
            text ? std::string(text->begin(), text->end()) : std::string(), &error);
        if (files.empty() || !truth) {
            std::fprintf(stderr, "chtbench: %s: %s\n", seqDir.c_str(),
                files.empty() ? "no img1/*.jpg|png" : error.c_str());
            return false;
        }
        truth->resize(files.size());
        chtbench::EncodedSequence enc;
        enc.mime = ext == ".png" ? "image/png" : "image/jpeg";
        for (const auto &f : files)
            enc.images.push_back(*readFile(f));
        cv::Mat first = cv::imdecode(enc.images[0], cv::IMREAD_UNCHANGED);
        enc.width = first.cols;
        enc.height = first.rows;
        progress("[mot] decoding " + seqDir.filename().string());
        auto frames = chtbench::decode(enc, "rgb", 0, &error);
        if (!frames) {
            std::fprintf(stderr, "chtbench: %s: %s\n", seqDir.c_str(), error.c_str());
            return false;
        }
        const chtbench::MotTruth &gt = *truth;
        for (const TrackerDef &def : opt.trackers) {
            if (!def.ours)
                continue;
            std::vector<std::pair<std::string, std::string>> props;
            chtbench::parseProps(def.props, &props, &error); // checked in main
            // Each person starts with add-target just before the frame they first appear on; the
            // id the signal returns is theirs.
            std::map<unsigned, int> personOf;
            std::map<int, chtbench::MotTrack> tracks;
            chtbench::ElementSpec spec;
            spec.factory = "colorhisttrack";
            spec.props = props;
            const std::size_t count = frames->buffers.size();
            spec.beforeFrame = [&](GstElement *el, std::size_t n) {
                for (const auto &p : gt[n]) {
                    if (tracks.count(p.id))
                        continue;
                    guint id = 0;
                    g_signal_emit_by_name(el, "add-target", static_cast<gint>(std::lround(p.box.x)),
                        static_cast<gint>(std::lround(p.box.y)),
                        static_cast<gint>(std::lround(p.box.w)),
                        static_cast<gint>(std::lround(p.box.h)), &id);
                    chtbench::MotTrack t;
                    t.person = p.id;
                    t.start = n;
                    t.shown.assign(count, RectF{0, 0, 0, 0, false});
                    tracks[p.id] = t;
                    if (id != 0)
                        personOf[id] = p.id;
                }
            };
            progress("[mot] " + seqDir.filename().string());
            auto run = chtbench::runElement(*frames, spec, 120.0 + 2.0 * count, &error);
            if (!run) {
                std::fprintf(stderr, "chtbench: %s: %s\n", seqDir.c_str(), error.c_str());
                return false;
            }
            for (std::size_t n = 0; n < run->all.size() && n < count; ++n)
                for (const auto &b : run->all[n]) {
                    auto p = personOf.find(b.id);
                    if (p != personOf.end())
                        tracks[p->second].shown[n] = b.box;
                }
            std::vector<double> ms = run->ms;
            if (!ms.empty())
                ms.erase(ms.begin());
            std::vector<chtbench::MotTrack> list;
            for (auto &kv : tracks)
                list.push_back(kv.second);
            {
                // Every shown box, MOTChallenge's result form (frame,id,x,y,w,h,1,-1,-1,-1;
                // 1-based), for a look at the frames or another scorer.
                std::ofstream res(opt.out / (seqDir.filename().string() + "." + def.name + ".txt"));
                for (std::size_t n = 0; n < count; ++n)
                    for (const auto &t : list)
                        if (t.shown[n].valid)
                            res << n + 1 << ',' << t.person << ',' << t.shown[n].x + 1 << ','
                                << t.shown[n].y + 1 << ',' << t.shown[n].w << ',' << t.shown[n].h
                                << ",1,-1,-1,-1\n";
            }
            const chtbench::MotScores sc = chtbench::scoreMot(*truth, list);
            const chtbench::Spread sp = chtbench::spread(ms);
            progress("");
            std::printf("%-22s %-10s %7zu %7.3f %8.1f%% %8d %7.1f %7zu\n",
                seqDir.filename().c_str(), def.name.c_str(), list.size(), sc.idf1,
                100.0 * sc.onOtherShare, sc.switches, 1000.0 / std::max(sp.median, 1e-9),
                frames->buffers.size());
            Json j = Json::object();
            j["sequence"] = seqDir.filename().string();
            j["tracker"] = def.name;
            j["people"] = static_cast<int>(list.size());
            j["frames"] = static_cast<int>(frames->buffers.size());
            j["idf1"] = sc.idf1;
            j["on_other_share"] = sc.onOtherShare;
            j["switches"] = sc.switches;
            j["tp"] = static_cast<double>(sc.tp);
            j["fp"] = static_cast<double>(sc.fp);
            j["fn"] = static_cast<double>(sc.fn);
            j["ms"] = spreadJson(sp);
            Json people = Json::array();
            for (const auto &t : list) {
                const chtbench::MotScores one = chtbench::scoreMot(*truth, {t});
                Json q = Json::object();
                q["person"] = t.person;
                q["start"] = static_cast<int>(t.start);
                q["tp"] = static_cast<double>(one.tp);
                q["fp"] = static_cast<double>(one.fp);
                q["fn"] = static_cast<double>(one.fn);
                q["on_other"] = static_cast<double>(one.onOther);
                q["switches"] = one.switches;
                people.push(q);
            }
            j["per_person"] = people;
            arr.push(j);
        }
    }
    json[dir.filename().string()] = arr;
    return true;
}

void usage()
{
    std::fprintf(stderr,
        "usage: chtbench [--otb DIR]... [--generated] [--speed] [--all] [--quick] [--out DIR]\n"
        "                [--paths LIST] [--trackers LIST] [--element-props \"k=v ...\"]\n"
        "                [--variant NAME:\"k=v ...\"]... [--frames N] [--no-plots]\n"
        "  --otb DIR       a sequence folder (DIR/img/*.jpg|png, DIR/groundtruth_rect*.txt) or a\n"
        "                  folder of them; each DIR is one set, named after it\n"
        "  --generated     the built-in generated sequences (JPEG in memory)\n"
        "  --mot DIR       a MOTChallenge sequence (img1/ or img/, gt/gt.txt or gt.txt) or a\n"
        "                  folder of them: IDF1, boxes on another person, switches\n"
        "  --speed         element time against targets and search radius, one target against\n"
        "                  cvtracker\n"
        "  --all           --otb ../shared/data/otb --mot ../shared/data/mot (when present)\n"
        "                  --generated --speed\n"
        "  --quick         a few frames of each sequence and few speed points (the tests' run)\n"
        "  --paths LIST    imread,rgb,i420,nv12,h264 (the default: all)\n"
        "  --trackers LIST cht and cvtracker algorithms: CSRT,KCF,MOSSE,MedianFlow,MIL,Boosting,\n"
        "                  TLD (default cht,CSRT,KCF,MOSSE)\n"
        "  --element-props colorhisttrack properties for \"cht\" (GStreamer syntax)\n"
        "  --variant N:P   one more colorhisttrack named N with properties P (repeatable)\n"
        "  --frames N      at most N frames of each sequence\n"
        "  --out DIR       results.json, report.txt and the plots (default out/bench)\n"
        "  --dump-boxes D  every run's boxes, one line per frame, in D/SET/SEQ.PATH.TRACKER.txt\n"
        "  --opencv-threads N  cv::setNumThreads(N) for every OpenCV tracker, cvtracker's too\n"
        "                  (default: OpenCV's own, as in a user's pipeline)\n"
        "  --no-plots      do not run bench/plots.py at the end\n");
}

std::vector<std::string> splitList(const std::string &s)
{
    std::vector<std::string> out;
    std::stringstream ss(s);
    std::string n;
    while (std::getline(ss, n, ','))
        if (!n.empty())
            out.push_back(n);
    return out;
}

} // namespace

int main(int argc, char **argv)
{
    std::setvbuf(stdout, nullptr, _IOLBF, 0); // the table as it grows, also into a file
    Options opt;
    std::vector<std::string> trackerNames = {"cht", "CSRT", "KCF", "MOSSE"};
    std::string chtProps;
    std::vector<TrackerDef> variants;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc) {
                std::fprintf(stderr, "chtbench: %s needs a value\n", a.c_str());
                std::exit(2);
            }
            return argv[++i];
        };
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
        if (a == "--otb")
            opt.otbDirs.push_back(value());
        else if (a == "--mot")
            opt.motDirs.push_back(value());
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
            const fs::path mot = fs::path("..") / "shared" / "data" / "mot";
            if (fs::is_directory(mot))
                opt.motDirs.push_back(mot);
        } else if (a == "--quick")
            opt.quick = true;
        else if (a == "--no-plots")
            opt.plots = false;
        else if (a == "--out")
            opt.out = value();
        else if (a == "--frames")
            opt.maxFrames = number(value());
        else if (a == "--gen-frames")
            opt.generatedFrames = std::max(3, number(value()));
        else if (a == "--opencv-threads")
            opt.opencvThreads = number(value());
        else if (a == "--dump-frames")
            opt.dump = value();
        else if (a == "--dump-boxes")
            opt.dumpBoxes = value();
        else if (a == "--plugin-dir")
            opt.pluginDir = value();
        else if (a == "--paths")
            opt.paths = splitList(value());
        else if (a == "--trackers")
            trackerNames = splitList(value());
        else if (a == "--element-props")
            chtProps = value();
        else if (a == "--variant") {
            const std::string v = value();
            const auto colon = v.find(':');
            if (colon == std::string::npos || colon == 0) {
                std::fprintf(
                    stderr, "chtbench: --variant needs NAME:PROPS, not \"%s\"\n", v.c_str());
                return 2;
            }
            variants.push_back(TrackerDef{v.substr(0, colon), true, v.substr(colon + 1)});
        } else if (a == "--help" || a == "-h") {
            usage();
            return 0;
        } else {
            std::fprintf(stderr, "chtbench: unknown option %s\n", a.c_str());
            usage();
            return 2;
        }
    }
    if (opt.otbDirs.empty() && opt.motDirs.empty() && !opt.generated && !opt.speed) {
        usage();
        return 2;
    }
    for (const auto &p : opt.paths)
        if (p != "imread" && !chtbench::isGstPath(p)) {
            std::fprintf(stderr, "chtbench: unknown path \"%s\" (imread, rgb, i420, nv12, h264)\n",
                p.c_str());
            return 2;
        }
    for (const auto &n : trackerNames) {
        if (n == "cht")
            opt.trackers.push_back(TrackerDef{"cht", true, chtProps});
        else if (std::find(kPeers.begin(), kPeers.end(), n) != kPeers.end())
            opt.trackers.push_back(TrackerDef{n, false, ""});
        else {
            std::fprintf(stderr,
                "chtbench: unknown tracker \"%s\" (cht, CSRT, KCF, MOSSE, "
                "MedianFlow, MIL, Boosting, TLD)\n",
                n.c_str());
            return 2;
        }
    }
    for (const auto &v : variants) {
        if (std::any_of(opt.trackers.begin(), opt.trackers.end(),
                [&](const TrackerDef &t) { return t.name == v.name; })) {
            std::fprintf(stderr, "chtbench: tracker name \"%s\" used twice\n", v.name.c_str());
            return 2;
        }
        opt.trackers.push_back(v);
    }
    std::vector<std::pair<std::string, std::string>> userProps;
    for (const auto &t : opt.trackers) {
        std::vector<std::pair<std::string, std::string>> props;
        std::string perr;
        if (!chtbench::parseProps(t.props, &props, &perr)) {
            std::fprintf(stderr, "chtbench: properties of %s: %s\n", t.name.c_str(), perr.c_str());
            return 2;
        }
        if (t.name == "cht")
            userProps = props;
    }

    std::string error;
    std::vector<std::string> needed = {"colorhisttrack", "appsrc", "appsink", "videoconvert",
        "fakesink", "capsfilter", "videobox"};
    for (const auto &p : opt.paths) {
        if (p == "h264")
            for (const char *e : {"x264enc", "avdec_h264", "h264parse", "videocrop", "videobox"})
                needed.push_back(e);
        if (chtbench::isGstPath(p)) {
            needed.push_back("jpegdec");
            needed.push_back("pngdec");
        }
    }
    if (std::any_of(
            opt.trackers.begin(), opt.trackers.end(), [](const TrackerDef &t) { return !t.ours; })
        || opt.speed)
        needed.push_back("cvtracker");
    if (opt.speed)
        needed.push_back("decodebin");
    if (!chtbench::gstSetup(&argc, &argv, opt.pluginDir, CHTBENCH_REGISTRY, needed, &error)) {
        std::fprintf(stderr, "chtbench: %s\n", error.c_str());
        return 1;
    }
    std::error_code ec;
    fs::create_directories(opt.out, ec);
    if (ec) {
        std::fprintf(
            stderr, "chtbench: cannot create %s: %s\n", opt.out.c_str(), ec.message().c_str());
        return 1;
    }
    // OpenCV's thread count is one setting for the whole process, cvtracker's included: left
    // at OpenCV's default (as in a user's pipeline) unless --opencv-threads says otherwise.
    if (opt.opencvThreads >= 0)
        cv::setNumThreads(opt.opencvThreads);
    const auto started = Clock::now();

    Json json = Json::object();
    {
        std::string cmd;
        for (int i = 0; i < argc; ++i)
            cmd += (i ? " " : "") + std::string(argv[i]);
        json["command"] = cmd;
        char date[32];
        const std::time_t now = std::time(nullptr);
        std::strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
        json["date"] = date;
        json["machine_threads"] = static_cast<int>(std::thread::hardware_concurrency());
        json["opencv_threads"] = cv::getNumThreads();
        json["quick"] = opt.quick;
        Json paths = Json::array();
        for (const auto &p : opt.paths)
            paths.push(p);
        json["paths"] = paths;
        Json trackers = Json::array();
        Json props = Json::object();
        for (const auto &t : opt.trackers) {
            trackers.push(t.name);
            props[t.name] = t.ours ? "colorhisttrack " + t.props
                                   : "cvtracker algorithm=" + t.name + " draw-rect=false";
        }
        json["trackers"] = trackers;
        json["tracker_elements"] = props;
        Json desc = Json::object();
        desc["imread"] = "cv::imdecode (BGR); ours: the core library with its defaults; peers: "
                         "OpenCV's C++ API";
        chtbench::EncodedSequence example;
        example.mime = "image/jpeg";
        example.width = 1280;
        example.height = 720;
        for (const auto &p : opt.paths)
            if (chtbench::isGstPath(p))
                desc[p] = chtbench::decodeDescription(p, example);
        json["path_pipelines"] = desc;
        GstPlugin *plugin = gst_registry_find_plugin(gst_registry_get(), "colorhisttrack");
        if (plugin) {
            json["plugin"] = gst_plugin_get_filename(plugin) ? gst_plugin_get_filename(plugin) : "";
            gst_object_unref(plugin);
        }
    }

    std::vector<std::pair<std::string, std::vector<Sequence>>> sets;
    const int maxFrames = opt.maxFrames > 0 ? opt.maxFrames : (opt.quick ? 20 : 0);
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
        std::vector<Sequence> seqs;
        for (const auto &s : dirs) {
            progress("[load] " + s.string());
            auto loaded = loadOtb(s, maxFrames, &error);
            if (loaded.empty()) {
                std::fprintf(stderr, "\nchtbench: %s\n", error.c_str());
                return 1;
            }
            for (auto &q : loaded)
                seqs.push_back(std::move(q));
        }
        fs::path named = d;
        while (!named.empty() && named.filename().empty())
            named = named.parent_path();
        std::string name = fs::is_directory(d / "img") ? "otb-" + named.filename().string()
                                                       : named.filename().string();
        sets.emplace_back(name, std::move(seqs));
    }
    if (opt.generated) {
        auto gen = generatedSequences(opt.quick ? 8 : opt.generatedFrames, opt.quick, &error);
        if (gen.empty()) {
            std::fprintf(stderr, "chtbench: %s\n", error.c_str());
            return 1;
        }
        sets.emplace_back("generated", std::move(gen));
    }
    Json setsJson = Json::object();
    for (const auto &[name, seqs] : sets) {
        Json sj = Json::object();
        if (!accuracySet(name, seqs, opt, sj))
            return 1;
        setsJson[name] = sj;
    }
    json["sets"] = setsJson;
    if (!opt.motDirs.empty()) {
        Json mot = Json::object();
        for (const auto &d : opt.motDirs)
            if (!motSet(d, opt, mot))
                return 1;
        json["mot"] = mot;
    }
    if (opt.speed) {
        Json sp = Json::object();
        if (!speed(opt, userProps, sp))
            return 1;
        json["speed"] = sp;
    }
    json["run_seconds"] = std::chrono::duration<double>(Clock::now() - started).count();
    const fs::path file = opt.out / "results.json";
    {
        std::ofstream out(file);
        json.write(out);
        out << "\n";
        if (!out) {
            std::fprintf(stderr, "chtbench: cannot write %s\n", file.c_str());
            return 1;
        }
    }
    std::printf("\nresults: %s (%.0f s)\n", file.c_str(),
        std::chrono::duration<double>(Clock::now() - started).count());
    if (opt.plots) {
        const std::string script = CHTBENCH_PLOTS;
        if (script.empty() || !fs::exists(script)) {
            std::printf("plots: bench/plots.py not found; run it on %s\n", file.c_str());
        } else {
            const std::string cmd = "/usr/bin/python3 '" + script + "' '" + file.string() + "'";
            const int rc = std::system(cmd.c_str());
            if (rc != 0)
                std::fprintf(
                    stderr, "chtbench: %s failed (%d); the JSON is complete\n", cmd.c_str(), rc);
        }
    }
    return 0;
}
