// SPDX-License-Identifier: LGPL-2.1-or-later
// libFuzzer target for Tracker::init/update: random pixel formats, frame sizes, strides,
// settings (valid or not), start boxes (inside, partly outside or wholly outside the frame)
// and frames. Every call must return a Status; every result must lie inside the frame.
#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "colorhisttrack/tracker.h"

namespace
{

using cht::PixelFormat;

constexpr PixelFormat kFormats[] = {PixelFormat::RGB, PixelFormat::BGR, PixelFormat::RGBx,
    PixelFormat::BGRx, PixelFormat::xRGB, PixelFormat::xBGR, PixelFormat::RGBA, PixelFormat::BGRA,
    PixelFormat::ARGB, PixelFormat::ABGR, PixelFormat::GRAY8, PixelFormat::I420, PixelFormat::NV12};
constexpr cht::ColorSpace kSpaces[]
    = {cht::ColorSpace::RGB, cht::ColorSpace::HSV, cht::ColorSpace::Lab, cht::ColorSpace::YUV};
constexpr cht::SearchMethod kMethods[]
    = {cht::SearchMethod::Exhaustive, cht::SearchMethod::Particle, cht::SearchMethod::Auto};

[[noreturn]] void fail(const char *what)
{
    std::fprintf(stderr, "fuzz_tracker: %s\n", what);
    std::abort();
}

// A frame owned by the fuzzer, filled from its bytes (repeated when they run out).
struct Frame {
    std::vector<std::uint8_t> planes[3];
    cht::ImageView view;
};

void fill(std::vector<std::uint8_t> *plane, FuzzedDataProvider *in, std::uint8_t salt)
{
    const std::vector<std::uint8_t> pattern = in->ConsumeBytes<std::uint8_t>(64);
    for (std::size_t i = 0; i < plane->size(); ++i)
        (*plane)[i] = pattern.empty()
            ? static_cast<std::uint8_t>(i * 37 + salt)
            : static_cast<std::uint8_t>(pattern[i % pattern.size()] + salt + (i / pattern.size()));
}

void makeFrame(Frame *f, PixelFormat format, int width, int height, int pad, FuzzedDataProvider *in,
    std::uint8_t salt)
{
    const int chromaW = (width + 1) / 2, chromaH = (height + 1) / 2;
    if (auto layout = cht::packedLayout(format)) {
        const int stride = width * layout->bytesPerPixel + pad;
        f->planes[0].assign(static_cast<std::size_t>(stride) * height, 0);
        fill(&f->planes[0], in, salt);
        f->view = cht::ImageView::packed(format, f->planes[0].data(), stride, width, height);
    } else if (format == PixelFormat::GRAY8) {
        f->planes[0].assign(static_cast<std::size_t>(width + pad) * height, 0);
        fill(&f->planes[0], in, salt);
        f->view = cht::ImageView::packed(format, f->planes[0].data(), width + pad, width, height);
    } else if (format == PixelFormat::I420) {
        f->planes[0].assign(static_cast<std::size_t>(width + pad) * height, 0);
        f->planes[1].assign(static_cast<std::size_t>(chromaW + pad) * chromaH, 0);
        f->planes[2].assign(static_cast<std::size_t>(chromaW + pad) * chromaH, 0);
        for (auto &p : f->planes)
            fill(&p, in, salt);
        f->view = cht::ImageView::i420(f->planes[0].data(), width + pad, f->planes[1].data(),
            chromaW + pad, f->planes[2].data(), chromaW + pad, width, height);
    } else {
        f->planes[0].assign(static_cast<std::size_t>(width + pad) * height, 0);
        f->planes[1].assign(static_cast<std::size_t>(chromaW * 2 + pad) * chromaH, 0);
        fill(&f->planes[0], in, salt);
        fill(&f->planes[1], in, salt);
        f->view = cht::ImageView::nv12(f->planes[0].data(), width + pad, f->planes[1].data(),
            chromaW * 2 + pad, width, height);
    }
}

cht::TrackerParams makeParams(FuzzedDataProvider *in)
{
    cht::TrackerParams p;
    // k = 6 on three channels (2^18 bins) costs a second per input under the sanitizers, and
    // k > 6 is refused there; so k = -1..5 mostly, 6..9 one input in about twelve.
    p.colorBits = in->ConsumeIntegralInRange(-1, 5);
    if (p.colorBits == 5 && in->ConsumeBool())
        p.colorBits = in->ConsumeIntegralInRange(6, 9);
    p.colorSpace = in->PickValueInArray(kSpaces);
    // Kept small so that one input stays fast; the code paths do not depend on the size.
    p.searchRadius = in->ConsumeIntegralInRange(-2, 24);
    p.backgroundBorder = in->ConsumeIntegralInRange(-1, 24);
    p.weights.wMax = in->ConsumeBool() ? in->ConsumeFloatingPoint<double>()
                                       : in->ConsumeFloatingPointInRange(0.0, 100.0);
    p.weights.gaussSigma = in->ConsumeFloatingPointInRange(-1.0, 8.0);
    p.method = in->PickValueInArray(kMethods);
    p.particle.count = in->ConsumeIntegralInRange(1, 64);
    p.particle.motionNoise = in->ConsumeFloatingPointInRange(0.0, 20.0);
    p.particle.velocityNoise = in->ConsumeFloatingPointInRange(0.0, 10.0);
    p.particle.sharpness = in->ConsumeFloatingPointInRange(0.0, 200.0);
    p.particle.autoMaxSpeed = in->ConsumeFloatingPointInRange(0.0, 20.0);
    p.particle.seed = in->ConsumeIntegral<std::uint32_t>();
    p.adapt.enabled = in->ConsumeBool();
    p.adapt.weightThreshold = in->ConsumeFloatingPointInRange(0.0, 30.0);
    p.adapt.maxStep = in->ConsumeIntegralInRange(0, 8);
    p.adapt.minSize = in->ConsumeIntegralInRange(1, 32);
    p.learnThreshold = in->ConsumeFloatingPointInRange(-0.5, 1.5);
    p.lostThreshold = in->ConsumeFloatingPointInRange(-0.5, 1.5);
    p.lostAfterFrames = in->ConsumeIntegralInRange(0, 5);
    p.reacquireThreshold = in->ConsumeFloatingPointInRange(-0.5, 1.5);
    p.scale.colorCheck = in->ConsumeFloatingPointInRange(-0.5, 1.5);
    p.templateCue.colorFloor = in->ConsumeFloatingPointInRange(-0.5, 1.5);
    return p;
}

cht::Box makeBox(FuzzedDataProvider *in, int width, int height)
{
    cht::Box b;
    b.x = in->ConsumeIntegralInRange(-width, 2 * width);
    b.y = in->ConsumeIntegralInRange(-height, 2 * height);
    b.width = in->ConsumeIntegralInRange(-2, width + 4);
    b.height = in->ConsumeIntegralInRange(-2, height + 4);
    return b;
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    FuzzedDataProvider in(data, size);
    const PixelFormat format = in.PickValueInArray(kFormats);
    const int width = in.ConsumeIntegralInRange(1, 80);
    const int height = in.ConsumeIntegralInRange(1, 60);
    const int pad = in.ConsumeIntegralInRange(0, 7);
    const cht::TrackerParams params = makeParams(&in);
    const bool valid = cht::validateParams(params, format).isOk();
    // CHT_FUZZ_PRINT=1 says what an input does, to turn a crash into a precise report.
    const bool print = std::getenv("CHT_FUZZ_PRINT") != nullptr;
    if (print)
        std::fprintf(stderr,
            "%s %dx%d pad %d: k=%d space=%d m=%d b=%d w_max=%g sigma=%g method=%d particles=%d "
            "motion=%g velocity=%g sharpness=%g auto=%g seed=%u adapt=%d/%g/%d/%d learn=%g "
            "lost=%g after=%d reacquire=%g (%s)\n",
            cht::pixelFormatName(format), width, height, pad, params.colorBits,
            static_cast<int>(params.colorSpace), params.searchRadius, params.backgroundBorder,
            params.weights.wMax, params.weights.gaussSigma, static_cast<int>(params.method),
            params.particle.count, params.particle.motionNoise, params.particle.velocityNoise,
            params.particle.sharpness, params.particle.autoMaxSpeed, params.particle.seed,
            params.adapt.enabled, params.adapt.weightThreshold, params.adapt.maxStep,
            params.adapt.minSize, params.learnThreshold, params.lostThreshold,
            params.lostAfterFrames, params.reacquireThreshold, valid ? "valid" : "invalid");

    cht::Tracker tracker(params);
    Frame frame;
    makeFrame(&frame, format, width, height, pad, &in, 0);
    const cht::Box start = makeBox(&in, width, height);
    const cht::Status init = tracker.init(frame.view, start);
    if (print)
        std::fprintf(stderr, "init %d,%d,%d,%d: %s\n", start.x, start.y, start.width, start.height,
            init.isOk() ? "ok" : init.message().c_str());
    if (init.isOk() != tracker.initialized())
        fail("init's status and initialized() disagree");
    if (init.isOk() && !valid)
        fail("init accepted parameters that validateParams refuses");
    if (!init.isOk() && init.message().empty())
        fail("init refused without a message");

    const int frames = in.ConsumeIntegralInRange(1, 6);
    for (int i = 0; i < frames; ++i) {
        const std::uint8_t salt = in.ConsumeIntegral<std::uint8_t>();
        // Now and then a frame of another size or format: refused with ImageMismatch.
        const bool other = in.ConsumeIntegralInRange(0, 15) == 0;
        const PixelFormat f = other ? in.PickValueInArray(kFormats) : format;
        const int w = other ? in.ConsumeIntegralInRange(1, 80) : width;
        const int h = other ? in.ConsumeIntegralInRange(1, 60) : height;
        makeFrame(&frame, f, w, h, pad, &in, salt);
        // Settings changed mid-stream go through validation first, as the element does.
        if (in.ConsumeIntegralInRange(0, 7) == 0) {
            const cht::TrackerParams next = makeParams(&in);
            if (cht::validateParams(next, format).isOk())
                tracker.setParams(next);
        }
        cht::TrackResult result;
        if (print)
            std::fprintf(stderr, "update %d: %s %dx%d, m=%d method=%d particles=%d\n", i,
                cht::pixelFormatName(f), w, h, tracker.params().searchRadius,
                static_cast<int>(tracker.params().method), tracker.params().particle.count);
        const cht::Status s = tracker.update(frame.view, &result);
        if (print)
            std::fprintf(stderr, "  -> %s box %d,%d,%d,%d confidence %g radius %d\n",
                s.isOk() ? "ok" : s.message().c_str(), result.box.x, result.box.y, result.box.width,
                result.box.height, result.confidence, result.radius);
        if (!tracker.initialized()) {
            if (s.isOk())
                fail("update succeeded before a successful init");
            continue;
        }
        if (!s.isOk()) {
            if (s.message().empty())
                fail("update refused without a message");
            continue;
        }
        const cht::Box &b = result.box;
        if (b.empty() || b.x < 0 || b.y < 0 || b.x + b.width > width || b.y + b.height > height)
            fail("update returned a box outside the frame");
        if (!std::isfinite(result.confidence) || !std::isfinite(result.merit))
            fail("update returned a confidence that is not a number");
    }
    return 0;
}
