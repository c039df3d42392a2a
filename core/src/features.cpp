// SPDX-License-Identifier: LGPL-2.1-or-later
// Patch resampling and the gradient-orientation features of the template cue.
#include "colorhisttrack/features.h"

#include "vectorclones.h"

#include <algorithm>
#include <cmath>

namespace cht
{

float pixelLuma(const ImageView &image, int x, int y)
{
    switch (image.format) {
    case PixelFormat::GRAY8:
        return image.planes[0][static_cast<std::size_t>(y) * image.strides[0] + x];
    case PixelFormat::I420:
    case PixelFormat::NV12: {
        const float v = image.planes[0][static_cast<std::size_t>(y) * image.strides[0] + x];
        return (v - 16.0f) * (255.0f / 219.0f);
    }
    default: {
        const PackedLayout l = *packedLayout(image.format);
        const std::uint8_t *p = image.planes[0] + static_cast<std::size_t>(y) * image.strides[0]
            + static_cast<std::size_t>(x) * l.bytesPerPixel;
        return bt601Luma<float>(p[l.red], p[l.green], p[l.blue]);
    }
    }
}

float sampleLuma(const ImageView &image, double x, double y)
{
    const double cx = std::clamp(x, 0.0, static_cast<double>(image.width - 1));
    const double cy = std::clamp(y, 0.0, static_cast<double>(image.height - 1));
    const int x0 = static_cast<int>(cx);
    const int y0 = static_cast<int>(cy);
    const int x1 = std::min(x0 + 1, image.width - 1);
    const int y1 = std::min(y0 + 1, image.height - 1);
    const float fx = static_cast<float>(cx - x0);
    const float fy = static_cast<float>(cy - y0);
    const float top = pixelLuma(image, x0, y0) * (1 - fx) + pixelLuma(image, x1, y0) * fx;
    const float bottom = pixelLuma(image, x0, y1) * (1 - fx) + pixelLuma(image, x1, y1) * fx;
    return top * (1 - fy) + bottom * fy;
}

namespace
{

// Luma readers with the format's switch taken out of the per-pixel loop.
struct PackedLuma {
    const std::uint8_t *data;
    int stride, bpp, r, g, b;
    float operator()(int x, int y) const
    {
        const std::uint8_t *p
            = data + static_cast<std::size_t>(y) * stride + static_cast<std::size_t>(x) * bpp;
        return bt601Luma<float>(p[r], p[g], p[b]);
    }
};
// PackedLuma for one layout known at compile time (RGB, BGR and their 4-byte forms): constant
// offsets in the per-pixel loops; the same arithmetic.
template <int Bpp, int R, int G, int B> struct FixedPackedLuma {
    const std::uint8_t *data;
    int stride;
    float operator()(int x, int y) const
    {
        const std::uint8_t *p
            = data + static_cast<std::size_t>(y) * stride + static_cast<std::size_t>(x) * Bpp;
        return bt601Luma<float>(p[R], p[G], p[B]);
    }
};
struct PlaneLuma {
    const std::uint8_t *data;
    int stride;
    float scale, offset; // value * scale + offset
    float operator()(int x, int y) const
    {
        return data[static_cast<std::size_t>(y) * stride + x] * scale + offset;
    }
};

// h[x] = l[x0[x]] * gx[x] + l[x1[x]] * fx[x]: one row's horizontal interpolation from its
// luma. A function of its own with nothing aliased, so that the loop keeps its pointers in
// registers (inside resample's lambda they were reloaded from the stack on every sample).
CHT_INLINE_INTO_CLONES void blendTaps(const float *__restrict l, const int *__restrict x0,
    const int *__restrict x1, const float *__restrict gx, const float *__restrict fx,
    float *__restrict h, int n)
{
    for (int x = 0; x < n; ++x)
        h[x] = l[x0[x]] * gx[x] + l[x1[x]] * fx[x];
}

// The patch's sample at column x of each row adds into lane x % kSumLanes, and its square into
// the same lane of s2, the rows in order.
constexpr int kSumLanes = 8;
CHT_INLINE_INTO_CLONES void addIntoLanes(
    const float *__restrict row, int n, double *__restrict s, double *__restrict s2)
{
    int x = 0;
    for (; x + kSumLanes <= n; x += kSumLanes)
        for (int j = 0; j < kSumLanes; ++j) {
            const double v = row[x + j];
            s[j] += v;
            s2[j] += v * v;
        }
    for (int j = 0; x < n; ++x, ++j) {
        const double v = row[x];
        s[j] += v;
        s2[j] += v * v;
    }
}

// Bilinear resampling of the patch (with a one-pixel margin) into `grey`; returns sum and sum
// of squares through the pointers (summed lane by lane, addIntoLanes).
// Each output row blends two source rows that were first interpolated horizontally; a source
// row's horizontal pass is computed once and kept, not once for every output row that reads it
// (upsampled patches read each source row two or three times), with the same arithmetic as
// interpolating each sample's four pixels (the same values). The horizontal pass reads the luma
// of the whole source row first (each source pixel converted once) when the row is not much
// wider than the patch, else the luma of each tap.
template <typename Luma>
CHT_INLINE_INTO_CLONES void resample(const Luma &luma, int width, int height, double left,
    double top, double stepX, double stepY, int pw, int ph, LumaCache mode,
    std::vector<float> &grey, double *sum, double *sumSq)
{
    // Scratch kept per thread: allocating it each time cost more than filling it.
    struct Scratch {
        std::vector<int> x0, x1, y0, y1;
        std::vector<float> fx, gx, fy, rowLuma, horizontal;
        std::vector<char> done;
    };
    static thread_local Scratch sc;
    sc.x0.resize(static_cast<std::size_t>(pw));
    sc.x1.resize(sc.x0.size());
    sc.fx.resize(sc.x0.size());
    sc.gx.resize(sc.x0.size());
    for (int x = 0; x < pw; ++x) {
        const double sx = std::clamp(left + (x - 1 + 0.5) * stepX - 0.5, 0.0, width - 1.0);
        sc.x0[x] = static_cast<int>(sx);
        sc.x1[x] = std::min(sc.x0[x] + 1, width - 1);
        sc.fx[x] = static_cast<float>(sx - sc.x0[x]);
        sc.gx[x] = 1 - sc.fx[x];
    }
    sc.y0.resize(static_cast<std::size_t>(ph));
    sc.y1.resize(sc.y0.size());
    sc.fy.resize(sc.y0.size());
    for (int y = 0; y < ph; ++y) {
        const double sy = std::clamp(top + (y - 1 + 0.5) * stepY - 0.5, 0.0, height - 1.0);
        sc.y0[y] = static_cast<int>(sy);
        sc.y1[y] = std::min(sc.y0[y] + 1, height - 1);
        sc.fy[y] = static_cast<float>(sy - sc.y0[y]);
    }
    const int rx0 = sc.x0.front(), rx1 = sc.x1.back(), ry0 = sc.y0.front(), ry1 = sc.y1.back();
    const int rw = rx1 - rx0 + 1, rh = ry1 - ry0 + 1;
    const bool wholeRows = mode == LumaCache::Always || (mode == LumaCache::Auto && rw <= 2 * pw);
    sc.horizontal.resize(static_cast<std::size_t>(rh) * pw);
    sc.done.assign(static_cast<std::size_t>(rh), 0);
    if (wholeRows)
        sc.rowLuma.resize(static_cast<std::size_t>(rw));
    const int *x0 = sc.x0.data(), *x1 = sc.x1.data();
    const float *fx = sc.fx.data(), *gx = sc.gx.data();
    auto horizontal = [&](int sy) -> const float * {
        float *h = sc.horizontal.data() + static_cast<std::size_t>(sy - ry0) * pw;
        if (sc.done[static_cast<std::size_t>(sy - ry0)])
            return h;
        sc.done[static_cast<std::size_t>(sy - ry0)] = 1;
        if (wholeRows) {
            float *l = sc.rowLuma.data() - rx0;
            for (int x = rx0; x <= rx1; ++x)
                l[x] = luma(x, sy);
            blendTaps(l, x0, x1, gx, fx, h, pw);
        } else {
            for (int x = 0; x < pw; ++x)
                h[x] = luma(x0[x], sy) * gx[x] + luma(x1[x], sy) * fx[x];
        }
        return h;
    };
    // The sums in kSumLanes partial sums (addIntoLanes), the lanes added in order at the end:
    // one sum in the plain order was a chain of dependent additions, one per sample, about a
    // sixth of the extraction's time; the lanes are independent, so they stay in vector
    // registers. (A defined order, not the plain one: the tests' plain extraction sums the same
    // way.)
    double s[kSumLanes] = {}, s2[kSumLanes] = {};
    for (int y = 0; y < ph; ++y) {
        const float *t = horizontal(sc.y0[y]);
        const float *b = horizontal(sc.y1[y]);
        float *row = grey.data() + static_cast<std::size_t>(y) * pw;
        const float wy = sc.fy[y], vy = 1 - wy;
        for (int x = 0; x < pw; ++x)
            row[x] = t[x] * vy + b[x] * wy;
        addIntoLanes(row, pw, s, s2);
    }
    *sum = 0;
    *sumSq = 0;
    for (int j = 0; j < kSumLanes; ++j) {
        *sum += s[j];
        *sumSq += s2[j];
    }
}

} // namespace

namespace
{

constexpr float kPi = 3.14159265358979f;

// unsignedGradientAngle with selects instead of branches, so that the compiler can vectorise the
// loop that calls it; the arithmetic is the same, and so are the results.
inline float angleOf(float gy, float gx)
{
    const bool flip = (gy < 0) | ((gy == 0) & (gx < 0)); // no short circuit: no branch
    gy = flip ? -gy : gy;
    gx = flip ? -gx : gx;
    // Now gy >= 0: the angle lies in [0, pi].
    const float ax = std::abs(gx), ay = gy;
    const float a = std::min(ax, ay) / std::max(std::max(ax, ay), 1e-20f);
    const float s = a * a;
    float r = ((-0.0464964749f * s + 0.15931422f) * s - 0.327622764f) * s * a + a;
    r = ay > ax ? kPi / 2 - r : r;
    r = gx < 0 ? kPi - r : r;
    return r >= kPi ? 0.0f : r;
}

} // namespace

float unsignedGradientAngle(float gy, float gx)
{
    return angleOf(gy, gx);
}

CHT_VECTOR_CLONES void extractFeatures(
    const ImageView &image, const PatchGeometry &patch, FeatureMap *out, LumaCache cache)
{
    const int gw = patch.gridWidth, gh = patch.gridHeight, cell = patch.cell;
    // The resampled patch with a one-pixel margin for the gradients.
    const int pw = gw * cell + 2, ph = gh * cell + 2;
    const double stepX = patch.width / (gw * cell);
    const double stepY = patch.height / (gh * cell);
    const double left = patch.centerX - patch.width / 2.0;
    const double top = patch.centerY - patch.height / 2.0;
    static thread_local std::vector<float> grey; // every value is written below
    grey.resize(static_cast<std::size_t>(pw) * ph);
    double sum = 0, sumSq = 0;
    if (const auto layout = packedLayout(image.format)) {
        // Each call written out: a lambda would not be compiled into the vector clones.
        const PackedLayout &l = *layout;
        const auto is = [&](int bpp, int r, int g, int b) {
            return l.bytesPerPixel == bpp && l.red == r && l.green == g && l.blue == b;
        };
        const std::uint8_t *data = image.planes[0];
        const int stride = image.strides[0];
        const int w = image.width, h = image.height;
        if (is(3, 0, 1, 2))
            resample(FixedPackedLuma<3, 0, 1, 2>{data, stride}, w, h, left, top, stepX, stepY, pw,
                ph, cache, grey, &sum, &sumSq);
        else if (is(3, 2, 1, 0))
            resample(FixedPackedLuma<3, 2, 1, 0>{data, stride}, w, h, left, top, stepX, stepY, pw,
                ph, cache, grey, &sum, &sumSq);
        else if (is(4, 0, 1, 2))
            resample(FixedPackedLuma<4, 0, 1, 2>{data, stride}, w, h, left, top, stepX, stepY, pw,
                ph, cache, grey, &sum, &sumSq);
        else if (is(4, 2, 1, 0))
            resample(FixedPackedLuma<4, 2, 1, 0>{data, stride}, w, h, left, top, stepX, stepY, pw,
                ph, cache, grey, &sum, &sumSq);
        else
            resample(PackedLuma{data, stride, l.bytesPerPixel, l.red, l.green, l.blue}, w, h, left,
                top, stepX, stepY, pw, ph, cache, grey, &sum, &sumSq);
    } else {
        const bool video = image.format != PixelFormat::GRAY8; // Y of I420 / NV12
        const PlaneLuma luma{image.planes[0], image.strides[0], video ? 255.0f / 219.0f : 1.0f,
            video ? -16.0f * 255.0f / 219.0f : 0.0f};
        resample(luma, image.width, image.height, left, top, stepX, stepY, pw, ph, cache, grey,
            &sum, &sumSq);
    }
    const double n = static_cast<double>(pw) * ph;
    const double mean = sum / n;
    const double deviation = std::sqrt(std::max(sumSq / n - mean * mean, 0.0)) + 1.0;
    const float scale = static_cast<float>(1.0 / deviation);
    for (float &v : grey)
        v = (v - static_cast<float>(mean)) * scale;

    out->width = gw;
    out->height = gh;
    out->channels = kFeatureChannels;
    out->data.assign(static_cast<std::size_t>(kFeatureChannels) * gw * gh, 0.0f);
    const std::size_t plane = static_cast<std::size_t>(gw) * gh;
    // Per pixel row: first every pixel's two votes (their cells' slots and weights) in a loop
    // without branches or scattered writes that the compiler vectorises, then the votes added
    // into the cells in the pixels' order (each cell's sums in the same order as one pixel at a
    // time; a pixel without a gradient adds zeros to sums that are never negative, which leaves
    // them as they are).
    const int inner = pw - 2;
    struct Votes {
        std::vector<float> w0, w1;
        std::vector<int> o0, o1, cellOf;
    };
    static thread_local Votes vs;
    vs.w0.resize(static_cast<std::size_t>(inner));
    vs.w1.resize(vs.w0.size());
    vs.o0.resize(vs.w0.size());
    vs.o1.resize(vs.w0.size());
    vs.cellOf.resize(vs.w0.size());
    int *__restrict cellOf = vs.cellOf.data();
    for (int x = 0; x < inner; ++x)
        cellOf[x] = x / cell;
    const int planeInt = static_cast<int>(plane);
    for (int y = 1; y < ph - 1; ++y) {
        const int cy = (y - 1) / cell;
        const float *row = grey.data() + static_cast<std::size_t>(y) * pw;
        float *__restrict w0 = vs.w0.data();
        float *__restrict w1 = vs.w1.data();
        int *__restrict o0 = vs.o0.data();
        int *__restrict o1 = vs.o1.data();
        for (int i = 0; i < inner; ++i) {
            const int x = i + 1;
            const float gx = row[x + 1] - row[x - 1];
            const float gy = row[x + pw] - row[x - pw];
            const float root = std::sqrt(gx * gx + gy * gy);
            float bin = angleOf(gy, gx) / kPi * kOrientationBins - 0.5f;
            bin = bin < 0 ? bin + kOrientationBins : bin;
            w0[i] = root > 0.0f ? root : 0.0f; // no vote without a gradient
            w1[i] = bin;
        }
        for (int i = 0; i < inner; ++i) {
            const float m = w0[i], bin = w1[i];
            // bin >= 0: truncation is the floor; b0 = bins (bin rounded up to the top) wraps.
            const int whole = static_cast<int>(bin);
            const int b0 = whole == kOrientationBins ? 0 : whole;
            const int b1 = b0 + 1 == kOrientationBins ? 0 : b0 + 1;
            const float frac = bin - static_cast<float>(whole);
            w0[i] = m * (1 - frac);
            w1[i] = m * frac;
            o0[i] = b0 * planeInt + cellOf[i];
            o1[i] = b1 * planeInt + cellOf[i];
        }
        float *greyCells
            = out->data.data() + kOrientationBins * plane + static_cast<std::size_t>(cy) * gw;
        if (cell == 4) { // the default, written out (the same additions in the same order)
            for (int cx = 0; cx < gw; ++cx) {
                const float *p = row + 1 + 4 * cx;
                float g = greyCells[cx];
                g += p[0];
                g += p[1];
                g += p[2];
                g += p[3];
                greyCells[cx] = g;
            }
        } else {
            for (int cx = 0, i = 0; cx < gw; ++cx) {
                float g = greyCells[cx];
                for (int k = 0; k < cell; ++k, ++i)
                    g += row[i + 1];
                greyCells[cx] = g;
            }
        }
        // The k-th pixel of every cell, then the next: each cell's sums take its pixels' votes
        // in the pixels' order as before (a cell's pixels are consecutive), but one addition's
        // cell is not the next one's, so it need not wait for the last store to that address
        // (a cell's pixels mostly vote into the same bins, which chained the additions).
        float *cellsRow = out->data.data() + static_cast<std::size_t>(cy) * gw;
        for (int k = 0; k < cell; ++k)
            for (int i = k; i < inner; i += cell) {
                cellsRow[o0[i]] += w0[i];
                cellsRow[o1[i]] += w1[i];
            }
    }
    // Energy of each cell, then each cell's histogram over the energy of its 3x3 neighbourhood.
    static thread_local std::vector<float> energy, norm; // scratch, as above
    energy.assign(plane, 0.0f);
    for (std::size_t i = 0; i < plane; ++i)
        for (int b = 0; b < kOrientationBins; ++b)
            energy[i] += out->data[b * plane + i] * out->data[b * plane + i];
    norm.resize(plane);
    for (int y = 0; y < gh; ++y)
        for (int x = 0; x < gw; ++x) {
            float e = 0;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    const int nx = x + dx, ny = y + dy;
                    if (nx >= 0 && nx < gw && ny >= 0 && ny < gh)
                        e += energy[static_cast<std::size_t>(ny) * gw + nx];
                }
            norm[static_cast<std::size_t>(y) * gw + x] = 0.5f / std::sqrt(e / 9.0f + 1e-4f);
        }
    for (int b = 0; b < kOrientationBins; ++b)
        for (std::size_t i = 0; i < plane; ++i)
            out->data[b * plane + i] = std::min(out->data[b * plane + i] * norm[i], 0.2f);
    const float meanScale = 0.2f / static_cast<float>(cell * cell);
    for (std::size_t i = 0; i < plane; ++i)
        out->data[kOrientationBins * plane + i] *= meanScale;
}

} // namespace cht
