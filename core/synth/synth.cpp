// SPDX-License-Identifier: LGPL-2.1-or-later
// The sequence generator: deterministic for a seed, random access by frame number.
#include "synth.h"

#include "hash.h"

#include <algorithm>
#include <cmath>

namespace cht::synth
{

namespace
{

constexpr double kPi = 3.14159265358979323846;

std::uint32_t hash(std::uint32_t a, std::uint32_t b, std::uint32_t c)
{
    return hash3(a, b, c);
}

std::uint8_t clampByte(int v)
{
    return static_cast<std::uint8_t>(std::clamp(v, 0, 255));
}

// Folds a coordinate into [0, limit] so that targets bounce off the frame's edges.
double reflect(double v, double limit)
{
    if (limit <= 0)
        return 0;
    const double period = 2 * limit;
    double t = std::fmod(v, period);
    if (t < 0)
        t += period;
    return t <= limit ? t : period - t;
}

// Muted natural colours: grass, soil, asphalt, foliage, concrete.
constexpr Rgb8 kBackgroundPalette[] = {
    {96, 120, 70},
    {120, 135, 85},
    {130, 110, 85},
    {110, 110, 105},
    {80, 100, 75},
    {140, 130, 115},
    {100, 95, 80},
    {125, 125, 120},
};

constexpr Rgb8 kTargetPalettes[][3] = {
    {{210, 40, 40}, {245, 205, 40}, {40, 70, 210}},
    {{230, 120, 20}, {30, 30, 40}, {240, 240, 240}},
    {{170, 40, 200}, {40, 200, 210}, {250, 250, 120}},
    {{30, 160, 60}, {230, 60, 150}, {20, 20, 120}},
    {{250, 150, 170}, {60, 40, 20}, {0, 140, 255}},
    {{255, 255, 0}, {200, 0, 0}, {0, 0, 0}},
};

} // namespace

namespace
{
// The long-term scenes' target: 40x60 at height 110, moving only along x, no wobble; returns
// it for the scene's own motion.
TargetSpec &longTermTarget(SequenceSpec &spec, double x0, double vx)
{
    TargetSpec &t = spec.targets[0];
    t.width = 40;
    t.height = 60;
    t.x0 = x0;
    t.y0 = 110;
    t.vx = vx;
    t.vy = 0;
    t.wobbleX = t.wobbleY = 0;
    return t;
}
} // namespace

void makeLeaveAndReturn(SequenceSpec &spec)
{
    TargetSpec &t = longTermTarget(spec, 200, 0);
    t.wobbleX = 170;
    t.wobblePeriod = 120;
    t.bounce = false;
    TargetSpec look = t; // the same colours, standing still in the top left corner
    look.x0 = 40;
    look.y0 = 20;
    look.wobbleX = 0;
    look.bounce = true;
    spec.targets.push_back(look);
}

void makeHiddenLookalike(SequenceSpec &spec)
{
    TargetSpec &t = longTermTarget(spec, 100, 1);
    t.occludedFrom = 40;
    t.occludedTo = 60;
    TargetSpec look = t; // the same colours, crossing right to left, never hidden
    look.occludedFrom = look.occludedTo = -1;
    look.x0 = 360;
    look.vx = -4;
    look.bounce = false;
    spec.targets.push_back(look);
}

SequenceSpec defaultScene(int width, int height, int frames, int count, std::uint32_t seed)
{
    SequenceSpec spec;
    spec.width = width;
    spec.height = height;
    spec.frames = frames;
    spec.seed = seed;
    const double scale = std::min(width / 360.0, height / 288.0);
    for (int i = 0; i < count; ++i) {
        TargetSpec t;
        const std::uint32_t h = hash(seed, 1000 + i, 7);
        t.width = std::max(8, static_cast<int>(std::lround((28 + (h % 17)) * scale)));
        t.height = std::max(12, static_cast<int>(std::lround((44 + ((h >> 8) % 25)) * scale)));
        t.x0 = (h >> 4) % std::max(1, width - t.width);
        t.y0 = (h >> 12) % std::max(1, height - t.height);
        t.vx = (static_cast<int>((h >> 16) % 7) - 3) * scale + 0.5;
        t.vy = (static_cast<int>((h >> 20) % 5) - 2) * scale + 0.25;
        t.wobbleX = 6 * scale;
        t.wobbleY = 4 * scale;
        t.wobblePeriod = 40 + (h >> 24) % 30;
        const auto &palette
            = kTargetPalettes[i % (sizeof kTargetPalettes / sizeof kTargetPalettes[0])];
        t.colors.assign(palette, palette + 3);
        spec.targets.push_back(t);
    }
    return spec;
}

SequenceGenerator::SequenceGenerator(SequenceSpec spec)
    : spec_(std::move(spec))
{
    // Static background texture: bilinearly blended palette colours on a coarse grid plus a
    // fine per-pixel grain.
    const int w = spec_.width, h = spec_.height, cell = std::max(2, spec_.backgroundCell);
    const int gw = w / cell + 2, gh = h / cell + 2;
    constexpr int paletteSize = sizeof kBackgroundPalette / sizeof kBackgroundPalette[0];
    std::vector<Rgb8> grid(static_cast<std::size_t>(gw) * gh);
    for (int gy = 0; gy < gh; ++gy)
        for (int gx = 0; gx < gw; ++gx)
            grid[static_cast<std::size_t>(gy) * gw + gx]
                = kBackgroundPalette[hash(spec_.seed, gx, gy) % paletteSize];
    background_.resize(static_cast<std::size_t>(w) * h * 3);
    for (int y = 0; y < h; ++y) {
        const int gy = y / cell;
        const double fy = double(y % cell) / cell;
        for (int x = 0; x < w; ++x) {
            const int gx = x / cell;
            const double fx = double(x % cell) / cell;
            const Rgb8 &a = grid[static_cast<std::size_t>(gy) * gw + gx];
            const Rgb8 &b = grid[static_cast<std::size_t>(gy) * gw + gx + 1];
            const Rgb8 &c = grid[static_cast<std::size_t>(gy + 1) * gw + gx];
            const Rgb8 &d = grid[static_cast<std::size_t>(gy + 1) * gw + gx + 1];
            const int grain = static_cast<int>(hash(spec_.seed ^ 0xABCDu, x, y) % 25) - 12;
            auto mix = [&](double pa, double pb, double pc, double pd) {
                const double top = pa + (pb - pa) * fx;
                const double bottom = pc + (pd - pc) * fx;
                return static_cast<int>(std::lround(top + (bottom - top) * fy)) + grain;
            };
            std::uint8_t *p = &background_[(static_cast<std::size_t>(y) * w + x) * 3];
            p[0] = clampByte(mix(a.r, b.r, c.r, d.r));
            p[1] = clampByte(mix(a.g, b.g, c.g, d.g));
            p[2] = clampByte(mix(a.b, b.b, c.b, d.b));
        }
    }
}

Box SequenceGenerator::geometry(int target, int frame) const
{
    const TargetSpec &t = spec_.targets[static_cast<std::size_t>(target)];
    const double phase = spec_.frames > 1 ? kPi * frame / (spec_.frames - 1) : 0.0;
    const int w
        = std::max(2, static_cast<int>(std::lround(t.width * (1.0 + t.growthX * std::sin(phase)))));
    const int h = std::max(
        2, static_cast<int>(std::lround(t.height * (1.0 + t.growthY * std::sin(phase)))));
    // Growth keeps the centre where the unscaled box's centre would be.
    const double wobble = 2 * kPi * frame / t.wobblePeriod;
    const double cx = t.x0 + t.width / 2.0 + t.vx * frame + t.wobbleX * std::sin(wobble);
    const double cy
        = t.y0 + t.height / 2.0 + t.vy * frame + t.wobbleY * std::cos(wobble) - t.wobbleY;
    const double x = t.bounce ? reflect(cx - w / 2.0, spec_.width - w) : cx - w / 2.0;
    const double y = t.bounce ? reflect(cy - h / 2.0, spec_.height - h) : cy - h / 2.0;
    return Box{static_cast<int>(std::lround(x)), static_cast<int>(std::lround(y)), w, h};
}

Box SequenceGenerator::truth(int target, int frame) const
{
    const TargetSpec &t = spec_.targets[static_cast<std::size_t>(target)];
    if (frame >= t.occludedFrom && frame < t.occludedTo)
        return Box{};
    const Box inside = intersect(geometry(target, frame), Box{0, 0, spec_.width, spec_.height});
    return inside.empty() ? Box{} : inside;
}

void SequenceGenerator::render(int frame, std::vector<std::uint8_t> &rgb) const
{
    const int w = spec_.width, h = spec_.height;
    rgb = background_;
    for (std::size_t i = 0; i < spec_.targets.size(); ++i) {
        const TargetSpec &t = spec_.targets[i];
        // Drawn from the unclipped geometry so that a target leaving the frame keeps its look.
        if (truth(static_cast<int>(i), frame).empty())
            continue;
        const Box box = geometry(static_cast<int>(i), frame);
        if (t.colors.empty())
            continue;
        const int bands = static_cast<int>(t.colors.size());
        for (int y = std::max(0, box.y); y < std::min(h, box.y + box.height); ++y) {
            const Rgb8 &c = t.colors[static_cast<std::size_t>(
                std::min(bands - 1, (y - box.y) * bands / box.height))];
            for (int x = std::max(0, box.x); x < std::min(w, box.x + box.width); ++x) {
                // Texture that moves with the target.
                const int grain
                    = static_cast<int>(hash(spec_.seed + 77 + i, x - box.x, y - box.y) % 17) - 8;
                std::uint8_t *p = &rgb[(static_cast<std::size_t>(y) * w + x) * 3];
                p[0] = clampByte(c.r + grain);
                p[1] = clampByte(c.g + grain);
                p[2] = clampByte(c.b + grain);
            }
        }
    }
    if (spec_.noise > 0) {
        const int span = 2 * spec_.noise + 1;
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                std::uint8_t *p = &rgb[(static_cast<std::size_t>(y) * w + x) * 3];
                const std::uint32_t r = hash(spec_.seed + 0x5151u * (frame + 1), x, y);
                p[0] = clampByte(p[0] + static_cast<int>(r % span) - spec_.noise);
                p[1] = clampByte(p[1] + static_cast<int>((r >> 8) % span) - spec_.noise);
                p[2] = clampByte(p[2] + static_cast<int>((r >> 16) % span) - spec_.noise);
            }
    }
}

namespace
{

void toYuv(const std::uint8_t *p, int &y, int &u, int &v)
{
    const double r = p[0], g = p[1], b = p[2];
    y = static_cast<int>(std::lround(16.0 + (65.481 * r + 128.553 * g + 24.966 * b) / 255.0));
    u = static_cast<int>(std::lround(128.0 + (-37.797 * r - 74.203 * g + 112.0 * b) / 255.0));
    v = static_cast<int>(std::lround(128.0 + (112.0 * r - 93.786 * g - 18.214 * b) / 255.0));
}

} // namespace

void convertFrame(const std::vector<std::uint8_t> &rgb, int width, int height, PixelFormat format,
    std::vector<std::uint8_t> &out)
{
    const std::size_t pixels = static_cast<std::size_t>(width) * height;
    if (auto layout = packedLayout(format)) {
        out.assign(pixels * layout->bytesPerPixel, 255);
        for (std::size_t i = 0; i < pixels; ++i) {
            std::uint8_t *q = &out[i * layout->bytesPerPixel];
            q[layout->red] = rgb[i * 3];
            q[layout->green] = rgb[i * 3 + 1];
            q[layout->blue] = rgb[i * 3 + 2];
        }
        return;
    }
    if (format == PixelFormat::GRAY8) {
        out.resize(pixels);
        for (std::size_t i = 0; i < pixels; ++i)
            out[i] = clampByte(static_cast<int>(
                std::lround(bt601Luma<double>(rgb[i * 3], rgb[i * 3 + 1], rgb[i * 3 + 2]))));
        return;
    }
    const int cw = (width + 1) / 2, ch = (height + 1) / 2;
    out.assign(pixels + static_cast<std::size_t>(cw) * ch * 2, 128);
    std::uint8_t *luma = out.data();
    std::uint8_t *chroma = out.data() + pixels;
    std::vector<int> sumU(static_cast<std::size_t>(cw) * ch, 0), sumV(sumU.size(), 0),
        count(sumU.size(), 0);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            int yy, u, v;
            toYuv(&rgb[(static_cast<std::size_t>(y) * width + x) * 3], yy, u, v);
            luma[static_cast<std::size_t>(y) * width + x] = clampByte(yy);
            const std::size_t c = static_cast<std::size_t>(y / 2) * cw + x / 2;
            sumU[c] += u;
            sumV[c] += v;
            ++count[c];
        }
    for (std::size_t c = 0; c < sumU.size(); ++c) {
        const std::uint8_t u = clampByte((sumU[c] + count[c] / 2) / count[c]);
        const std::uint8_t v = clampByte((sumV[c] + count[c] / 2) / count[c]);
        if (format == PixelFormat::I420) {
            chroma[c] = u;
            chroma[sumU.size() + c] = v;
        } else {
            chroma[c * 2] = u;
            chroma[c * 2 + 1] = v;
        }
    }
}

ImageView viewFrame(
    const std::vector<std::uint8_t> &data, int width, int height, PixelFormat format)
{
    if (auto layout = packedLayout(format))
        return ImageView::packed(format, data.data(), width * layout->bytesPerPixel, width, height);
    if (format == PixelFormat::GRAY8)
        return ImageView::packed(format, data.data(), width, width, height);
    const std::size_t pixels = static_cast<std::size_t>(width) * height;
    const int cw = (width + 1) / 2, ch = (height + 1) / 2;
    if (format == PixelFormat::I420)
        return ImageView::i420(data.data(), width, data.data() + pixels, cw,
            data.data() + pixels + static_cast<std::size_t>(cw) * ch, cw, width, height);
    return ImageView::nv12(data.data(), width, data.data() + pixels, cw * 2, width, height);
}

} // namespace cht::synth
