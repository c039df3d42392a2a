// SPDX-License-Identifier: LGPL-2.1-or-later
// The template cue's pieces on small hand-checkable cases: the FFT against the plain DFT, the
// features of a constant and an edge patch, the correlation filter's peak under a known shift.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "colorhisttrack/correlation.h"
#include "colorhisttrack/features.h"
#include "colorhisttrack/fft.h"

using namespace cht;

TEST(Fft, MatchesThePlainDftInBothDirections)
{
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(-1, 1);
    for (int n : {1, 2, 4, 8, 32}) {
        std::vector<Complex> x(static_cast<std::size_t>(n));
        for (auto &v : x)
            v = Complex(u(rng), u(rng));
        Fft2d fft(n, 1);
        std::vector<Complex> fast = x;
        fft.forward(fast);
        const std::vector<Complex> ref = naiveDft(x, false);
        for (int i = 0; i < n; ++i) {
            EXPECT_NEAR(fast[i].real(), ref[i].real(), 1e-4) << n << " " << i;
            EXPECT_NEAR(fast[i].imag(), ref[i].imag(), 1e-4);
        }
        fft.inverse(fast);
        for (int i = 0; i < n; ++i)
            EXPECT_NEAR(std::abs(fast[i] - x[i]), 0.0, 1e-5);
    }
}

TEST(Fft, TwoDimensionalImpulseIsFlat)
{
    // The transform of a unit impulse at (0, 0) is 1 everywhere; at (1, 0) it is e^(-2 pi i u/W).
    Fft2d fft(8, 4);
    std::vector<Complex> d(32, Complex(0, 0));
    d[1] = 1;
    fft.forward(d);
    for (int v = 0; v < 4; ++v)
        for (int u = 0; u < 8; ++u) {
            const double a = -2 * 3.14159265358979 * u / 8;
            EXPECT_NEAR(d[v * 8 + u].real(), std::cos(a), 1e-5);
            EXPECT_NEAR(d[v * 8 + u].imag(), std::sin(a), 1e-5);
        }
}

TEST(Fft, RealPairEqualsTwoSeparateTransforms)
{
    // Two real planes through one complex transform split by symmetry: each equals its own
    // forward transform, also in 2-D and at the Nyquist rows and columns.
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(-1, 1);
    for (auto [w, h] : {std::pair{1, 1}, std::pair{2, 1}, std::pair{8, 4}, std::pair{32, 16}}) {
        const std::size_t n = static_cast<std::size_t>(w) * h;
        std::vector<float> a(n), b(n);
        for (std::size_t i = 0; i < n; ++i) {
            a[i] = u(rng);
            b[i] = u(rng);
        }
        Fft2d fft(w, h);
        std::vector<Complex> ra(n), rb(n), pa, pb;
        for (std::size_t i = 0; i < n; ++i) {
            ra[i] = Complex(a[i], 0);
            rb[i] = Complex(b[i], 0);
        }
        fft.forward(ra);
        fft.forward(rb);
        fft.forwardRealPair(a.data(), b.data(), &pa, &pb);
        ASSERT_EQ(pa.size(), n);
        for (std::size_t i = 0; i < n; ++i) {
            EXPECT_NEAR(std::abs(pa[i] - ra[i]), 0.0, 1e-4) << w << "x" << h << " " << i;
            EXPECT_NEAR(std::abs(pb[i] - rb[i]), 0.0, 1e-4) << w << "x" << h << " " << i;
        }
    }
}

TEST(Fft, FastTransformEqualsThePlainRowThenColumnOneExactly)
{
    // Fft2d reorders the reference's butterflies (whole rows at a time, split planes); every
    // value must come out the same, not merely close. Also the real-pair split and the inverse's
    // real parts, against the same split written out on the reference's transform.
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(-3, 3);
    const std::pair<int, int> sizes[]
        = {{1, 1}, {2, 1}, {1, 8}, {8, 8}, {16, 8}, {8, 32}, {32, 32}, {64, 16}, {64, 64}};
    for (auto [w, h] : sizes) {
        const std::size_t n = static_cast<std::size_t>(w) * h;
        std::vector<Complex> x(n);
        std::vector<float> a(n), b(n);
        for (std::size_t i = 0; i < n; ++i) {
            x[i] = Complex(u(rng), u(rng));
            a[i] = u(rng);
            b[i] = u(rng);
        }
        Fft2d fft(w, h);
        for (bool inverse : {false, true}) {
            std::vector<Complex> fast = x, ref = x;
            if (inverse)
                fft.inverse(fast);
            else
                fft.forward(fast);
            referenceFft2d(ref, w, h, inverse);
            for (std::size_t i = 0; i < n; ++i) {
                ASSERT_EQ(fast[i].real(), ref[i].real()) << w << "x" << h << " " << i;
                ASSERT_EQ(fast[i].imag(), ref[i].imag()) << w << "x" << h << " " << i;
            }
        }
        std::vector<float> real;
        fft.inverseReal(x, &real);
        std::vector<Complex> ref = x;
        referenceFft2d(ref, w, h, true);
        ASSERT_EQ(real.size(), n);
        for (std::size_t i = 0; i < n; ++i)
            ASSERT_EQ(real[i], ref[i].real()) << w << "x" << h << " " << i;

        std::vector<Complex> pa, pb, z(n);
        fft.forwardRealPair(a.data(), b.data(), &pa, &pb);
        for (std::size_t i = 0; i < n; ++i)
            z[i] = Complex(a[i], b[i]);
        referenceFft2d(z, w, h, false);
        for (int y = 0; y < h; ++y)
            for (int xx = 0; xx < w; ++xx) {
                const std::size_t k = static_cast<std::size_t>(y) * w + xx;
                const Complex zk = z[k];
                const Complex zn
                    = z[static_cast<std::size_t>(y == 0 ? 0 : h - y) * w + (xx == 0 ? 0 : w - xx)];
                ASSERT_EQ(pa[k].real(), 0.5f * (zk.real() + zn.real()));
                ASSERT_EQ(pa[k].imag(), 0.5f * (zk.imag() - zn.imag()));
                ASSERT_EQ(pb[k].real(), 0.5f * (zk.imag() + zn.imag()));
                ASSERT_EQ(pb[k].imag(), -0.5f * (zk.real() - zn.real()));
            }
    }
}

TEST(Fft, NearestPowerOfTwoOnALogScale)
{
    EXPECT_EQ(nearestPowerOfTwo(11, 8, 64), 8); // log2 11 = 3.46, nearer 3 than 4
    EXPECT_EQ(nearestPowerOfTwo(12, 8, 64), 16); // log2 12 = 3.58
    EXPECT_EQ(nearestPowerOfTwo(1000, 8, 64), 64);
    EXPECT_EQ(nearestPowerOfTwo(1, 8, 64), 8);
}

namespace
{
std::vector<std::uint8_t> greyImage(int w, int h, int edgeX)
{
    std::vector<std::uint8_t> px(static_cast<std::size_t>(w) * h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            px[static_cast<std::size_t>(y) * w + x] = edgeX >= 0 && x >= edgeX ? 200 : 50;
    return px;
}
} // namespace

TEST(Features, LumaIsTheSameForEveryFormat)
{
    const std::uint8_t rgb[3] = {200, 100, 50};
    const ImageView packed = ImageView::packed(PixelFormat::RGB, rgb, 3, 1, 1);
    EXPECT_NEAR(pixelLuma(packed, 0, 0), 0.299 * 200 + 0.587 * 100 + 0.114 * 50, 1e-3);
    // Video-range Y 16..235 maps onto 0..255.
    std::uint8_t y[4] = {16, 235, 16, 235}, u = 128, v = 128;
    const ImageView yuv = ImageView::i420(y, 2, &u, 1, &v, 1, 2, 2);
    EXPECT_NEAR(pixelLuma(yuv, 0, 0), 0.0, 1e-3);
    EXPECT_NEAR(pixelLuma(yuv, 1, 0), 255.0, 1e-3);
    const std::uint8_t g = 77;
    EXPECT_EQ(pixelLuma(ImageView::packed(PixelFormat::GRAY8, &g, 1, 1, 1), 0, 0), 77.0f);
}

TEST(Features, BilinearSamplingBetweenPixelsAndClampedOutside)
{
    const std::uint8_t px[2] = {0, 100};
    const ImageView img = ImageView::packed(PixelFormat::GRAY8, px, 2, 2, 1);
    EXPECT_NEAR(sampleLuma(img, 0.25, 0), 25.0, 1e-4);
    EXPECT_NEAR(sampleLuma(img, -5, 3), 0.0, 1e-4);
    EXPECT_NEAR(sampleLuma(img, 7, -2), 100.0, 1e-4);
}

TEST(Features, FastAngleAgreesWithAtan2)
{
    std::mt19937 rng(9);
    std::uniform_real_distribution<float> u(-100, 100);
    const float pi = 3.14159265358979f;
    for (int i = 0; i < 10000; ++i) {
        const float gx = u(rng), gy = u(rng);
        float ref = std::atan2(gy, gx);
        if (ref < 0)
            ref += pi;
        float d = std::abs(unsignedGradientAngle(gy, gx) - ref);
        d = std::min(d, pi - d); // 0 and pi are the same orientation
        ASSERT_LT(d, 0.01f) << gx << "," << gy;
    }
    EXPECT_EQ(unsignedGradientAngle(0, 5), 0.0f);
    EXPECT_EQ(unsignedGradientAngle(0, -5), 0.0f);
    EXPECT_NEAR(unsignedGradientAngle(5, 0), pi / 2, 1e-6);
}

TEST(Features, SameLumaSameFeaturesInEveryFormat)
{
    // A grey ramp given as GRAY8 and as RGB with equal channels: the same features.
    const int w = 40, h = 30;
    std::vector<std::uint8_t> grey(static_cast<std::size_t>(w) * h), rgb(grey.size() * 3);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const auto v = static_cast<std::uint8_t>((x * 7 + y * 3) % 256);
            grey[static_cast<std::size_t>(y) * w + x] = v;
            for (int c = 0; c < 3; ++c)
                rgb[(static_cast<std::size_t>(y) * w + x) * 3 + c] = v;
        }
    PatchGeometry g{20.3, 14.7, 25.5, 19.0, 8, 8, 4};
    FeatureMap a, b;
    extractFeatures(ImageView::packed(PixelFormat::GRAY8, grey.data(), w, w, h), g, &a);
    extractFeatures(ImageView::packed(PixelFormat::RGB, rgb.data(), w * 3, w, h), g, &b);
    ASSERT_EQ(a.data.size(), b.data.size());
    for (std::size_t i = 0; i < a.data.size(); ++i)
        EXPECT_NEAR(a.data[i], b.data[i], 1e-4) << i;
}

TEST(Features, LumaCacheGivesTheSameFeatures)
{
    // A small patch (cached), a large one (not cached by default) and one clamped at the image's
    // corner: computing each pixel's luma once or per sample gives identical features.
    std::mt19937 rng(9);
    std::vector<std::uint8_t> px(97 * 61 * 3);
    for (auto &v : px)
        v = static_cast<std::uint8_t>(rng() % 256);
    const ImageView view = ImageView::packed(PixelFormat::RGB, px.data(), 97 * 3, 97, 61);
    for (const PatchGeometry g : {PatchGeometry{40, 30, 20, 16, 8, 8, 2},
             PatchGeometry{48, 30, 90, 58, 4, 4, 4}, PatchGeometry{3, 2, 30, 24, 8, 8, 2}}) {
        FeatureMap a, b, c;
        extractFeatures(view, g, &a, LumaCache::Always);
        extractFeatures(view, g, &b, LumaCache::Never);
        extractFeatures(view, g, &c);
        EXPECT_EQ(a.data, b.data);
        EXPECT_EQ(a.data, c.data);
    }
}

namespace
{
// The plain feature extraction that extractFeatures reorders (its form before the row cache,
// the vote passes and the vector clones): each sample's four pixels read and interpolated on
// their own, one pixel's votes at a time. The luma formulas are extractFeatures' own, and so
// is the order of the sums for the mean and deviation (eight lanes).
float referenceLuma(const ImageView &image, int x, int y)
{
    const std::uint8_t *row = image.planes[0] + static_cast<std::size_t>(y) * image.strides[0];
    if (const auto l = packedLayout(image.format)) {
        const std::uint8_t *p = row + static_cast<std::size_t>(x) * l->bytesPerPixel;
        return bt601Luma<float>(p[l->red], p[l->green], p[l->blue]);
    }
    const bool video = image.format != PixelFormat::GRAY8;
    return row[x] * (video ? 255.0f / 219.0f : 1.0f) + (video ? -16.0f * 255.0f / 219.0f : 0.0f);
}

FeatureMap referenceFeatures(const ImageView &image, const PatchGeometry &patch)
{
    const int gw = patch.gridWidth, gh = patch.gridHeight, cell = patch.cell;
    const int pw = gw * cell + 2, ph = gh * cell + 2;
    const double stepX = patch.width / (gw * cell), stepY = patch.height / (gh * cell);
    const double left = patch.centerX - patch.width / 2.0;
    const double top = patch.centerY - patch.height / 2.0;
    std::vector<float> grey(static_cast<std::size_t>(pw) * ph);
    // The mean and deviation's sums in eight lanes: sample x of each row into lane x % 8, the
    // rows in order, the lanes added in order at the end.
    double lane[8] = {}, laneSq[8] = {};
    for (int y = 0; y < ph; ++y) {
        const double sy = std::clamp(top + (y - 1 + 0.5) * stepY - 0.5, 0.0, image.height - 1.0);
        const int y0 = static_cast<int>(sy), y1 = std::min(y0 + 1, image.height - 1);
        const float fy = static_cast<float>(sy - y0);
        for (int x = 0; x < pw; ++x) {
            const double sx
                = std::clamp(left + (x - 1 + 0.5) * stepX - 0.5, 0.0, image.width - 1.0);
            const int x0 = static_cast<int>(sx), x1 = std::min(x0 + 1, image.width - 1);
            const float fx = static_cast<float>(sx - x0);
            const float t
                = referenceLuma(image, x0, y0) * (1 - fx) + referenceLuma(image, x1, y0) * fx;
            const float b
                = referenceLuma(image, x0, y1) * (1 - fx) + referenceLuma(image, x1, y1) * fx;
            const float v = t * (1 - fy) + b * fy;
            grey[static_cast<std::size_t>(y) * pw + x] = v;
            lane[x % 8] += v;
            laneSq[x % 8] += static_cast<double>(v) * v;
        }
    }
    double s = 0, s2 = 0;
    for (int j = 0; j < 8; ++j) {
        s += lane[j];
        s2 += laneSq[j];
    }
    const double n = static_cast<double>(pw) * ph, mean = s / n;
    const float scale
        = static_cast<float>(1.0 / (std::sqrt(std::max(s2 / n - mean * mean, 0.0)) + 1.0));
    for (float &v : grey)
        v = (v - static_cast<float>(mean)) * scale;
    FeatureMap out;
    out.width = gw;
    out.height = gh;
    out.channels = kFeatureChannels;
    const std::size_t plane = static_cast<std::size_t>(gw) * gh;
    out.data.assign(kFeatureChannels * plane, 0.0f);
    const float pi = 3.14159265358979f;
    for (int y = 1; y < ph - 1; ++y)
        for (int x = 1; x < pw - 1; ++x) {
            const float *row = grey.data() + static_cast<std::size_t>(y) * pw;
            const std::size_t c = static_cast<std::size_t>((y - 1) / cell) * gw
                + static_cast<std::size_t>((x - 1) / cell);
            out.data[kOrientationBins * plane + c] += row[x];
            const float gx = row[x + 1] - row[x - 1], gy = row[x + pw] - row[x - pw];
            const float m = std::sqrt(gx * gx + gy * gy);
            if (!(m > 0.0f))
                continue;
            float bin = unsignedGradientAngle(gy, gx) / pi * kOrientationBins - 0.5f;
            bin = bin < 0 ? bin + kOrientationBins : bin;
            const int whole = static_cast<int>(bin);
            const int b0 = whole == kOrientationBins ? 0 : whole;
            const int b1 = b0 + 1 == kOrientationBins ? 0 : b0 + 1;
            const float frac = bin - static_cast<float>(whole);
            out.data[static_cast<std::size_t>(b0) * plane + c] += m * (1 - frac);
            out.data[static_cast<std::size_t>(b1) * plane + c] += m * frac;
        }
    std::vector<float> energy(plane, 0.0f);
    for (std::size_t i = 0; i < plane; ++i)
        for (int b = 0; b < kOrientationBins; ++b)
            energy[i] += out.data[b * plane + i] * out.data[b * plane + i];
    std::vector<float> norm(plane);
    for (int y = 0; y < gh; ++y)
        for (int x = 0; x < gw; ++x) {
            float e = 0;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx)
                    if (x + dx >= 0 && x + dx < gw && y + dy >= 0 && y + dy < gh)
                        e += energy[static_cast<std::size_t>(y + dy) * gw + x + dx];
            norm[static_cast<std::size_t>(y) * gw + x] = 0.5f / std::sqrt(e / 9.0f + 1e-4f);
        }
    for (int b = 0; b < kOrientationBins; ++b)
        for (std::size_t i = 0; i < plane; ++i)
            out.data[b * plane + i] = std::min(out.data[b * plane + i] * norm[i], 0.2f);
    for (std::size_t i = 0; i < plane; ++i)
        out.data[kOrientationBins * plane + i] *= 0.2f / static_cast<float>(cell * cell);
    return out;
}
} // namespace

TEST(Features, EqualThePlainExtractionExactly)
{
    // Upsampled, downsampled, clamped at a corner and at the far edge, non-square cells and
    // grids, in a packed, a planar and a grey format: every value as the plain code makes it.
    std::mt19937 rng(21);
    const int w = 181, h = 123;
    std::vector<std::uint8_t> rgb(static_cast<std::size_t>(w) * h * 3),
        y(static_cast<std::size_t>(w) * h), uv(static_cast<std::size_t>(w) * h);
    for (auto &v : rgb)
        v = static_cast<std::uint8_t>(rng() % 256);
    for (auto &v : y)
        v = static_cast<std::uint8_t>(16 + rng() % 220);
    for (auto &v : uv)
        v = 128;
    const ImageView views[] = {ImageView::packed(PixelFormat::RGB, rgb.data(), w * 3, w, h),
        ImageView::packed(PixelFormat::BGRx, rgb.data(), (w / 4) * 12, (w / 4) * 3, h),
        ImageView::nv12(y.data(), w, uv.data(), w + (w & 1), w, h),
        ImageView::packed(PixelFormat::GRAY8, y.data(), w, w, h)};
    const PatchGeometry patches[] = {PatchGeometry{60.3, 50.7, 40, 55, 32, 32, 4},
        PatchGeometry{90, 61, 170, 118, 16, 8, 4}, PatchGeometry{3, 2, 30, 24, 8, 8, 2},
        PatchGeometry{175.5, 120.25, 64, 40, 16, 16, 3}, PatchGeometry{50, 40, 9, 7, 64, 32, 4}};
    for (const ImageView &view : views)
        for (const PatchGeometry &g : patches)
            for (LumaCache mode : {LumaCache::Auto, LumaCache::Always, LumaCache::Never}) {
                FeatureMap fast;
                extractFeatures(view, g, &fast, mode);
                const FeatureMap ref = referenceFeatures(view, g);
                ASSERT_EQ(fast.data.size(), ref.data.size());
                for (std::size_t i = 0; i < ref.data.size(); ++i)
                    ASSERT_EQ(fast.data[i], ref.data[i])
                        << pixelFormatName(view.format) << " patch " << g.width << "x" << g.height
                        << " grid " << g.gridWidth << "x" << g.gridHeight << " at " << i;
            }
}

TEST(Features, ConstantPatchHasNoGradientAndZeroMean)
{
    const auto px = greyImage(32, 32, -1);
    const ImageView img = ImageView::packed(PixelFormat::GRAY8, px.data(), 32, 32, 32);
    PatchGeometry g{16, 16, 32, 32, 8, 8, 4};
    FeatureMap f;
    extractFeatures(img, g, &f);
    ASSERT_EQ(f.channels, kFeatureChannels);
    for (float v : f.data)
        EXPECT_EQ(v, 0.0f);
}

TEST(Features, VerticalEdgeVotesIntoTheHorizontalGradientBin)
{
    // A dark-to-bright edge along x: the gradient points along +x (0 degrees), which lies
    // between bins 8 (170 degrees) and 0 (10 degrees) with equal shares.
    const auto px = greyImage(32, 32, 16);
    const ImageView img = ImageView::packed(PixelFormat::GRAY8, px.data(), 32, 32, 32);
    PatchGeometry g{16, 16, 32, 32, 8, 8, 4};
    FeatureMap f;
    extractFeatures(img, g, &f);
    const int edgeCellX = 15 / 4; // the resampled gradient is non-zero at x = 15 and 16
    const std::size_t at = static_cast<std::size_t>(4) * 8 + edgeCellX;
    const std::size_t plane = 64;
    EXPECT_GT(f.data[0 * plane + at], 0.0f);
    EXPECT_NEAR(f.data[0 * plane + at], f.data[8 * plane + at], 1e-5);
    for (int b = 1; b < 8; ++b)
        EXPECT_EQ(f.data[b * plane + at], 0.0f) << "bin " << b;
    // The bright side has positive standardised mean, the dark side negative.
    EXPECT_LT(f.data[kOrientationBins * plane + 4 * 8 + 0], 0.0f);
    EXPECT_GT(f.data[kOrientationBins * plane + 4 * 8 + 7], 0.0f);
}

TEST(CorrelationFilter, ResponseGridEqualsPointSamples)
{
    // The grid form reads the same values as sampleResponse at each point, 0 beyond the reach,
    // with negative, fractional and wrapped displacements.
    std::mt19937 rng(11);
    std::vector<float> response(16 * 8);
    for (auto &v : response)
        v = static_cast<float>(rng() % 1000) / 100.0f;
    std::vector<double> us, vs;
    for (int i = -9; i <= 9; ++i)
        us.push_back(i * 0.73);
    for (int j = -6; j <= 6; ++j)
        vs.push_back(j * 0.61);
    std::vector<float> grid;
    CorrelationFilter::sampleResponseGrid(response, 16, 8, us, vs, 6.5, 3.0, &grid);
    ASSERT_EQ(grid.size(), us.size() * vs.size());
    for (std::size_t j = 0; j < vs.size(); ++j)
        for (std::size_t i = 0; i < us.size(); ++i) {
            const bool inside = std::abs(us[i]) <= 6.5 && std::abs(vs[j]) <= 3.0;
            const float want
                = inside ? CorrelationFilter::sampleResponse(response, 16, 8, us[i], vs[j]) : 0.0f;
            EXPECT_EQ(grid[j * us.size() + i], want) << us[i] << "," << vs[j];
        }
}

TEST(CorrelationFilter, PeakFollowsAKnownShift)
{
    // A textured patch learned at (32, 32); the same texture moved by (+5, -3) pixels: with
    // 4-pixel cells at scale 1 the response peaks at (+1.25, -0.75) cells, i.e. its largest
    // sample is at cell (1, -1).
    const int w = 96, h = 96;
    std::mt19937 rng(11);
    std::vector<std::uint8_t> a(static_cast<std::size_t>(w) * h), b(a.size());
    for (auto &v : a)
        v = static_cast<std::uint8_t>(rng() % 256);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const int sx = std::clamp(x - 5, 0, w - 1), sy = std::clamp(y + 3, 0, h - 1);
            b[static_cast<std::size_t>(y) * w + x] = a[static_cast<std::size_t>(sy) * w + sx];
        }
    const ImageView ia = ImageView::packed(PixelFormat::GRAY8, a.data(), w, w, h);
    const ImageView ib = ImageView::packed(PixelFormat::GRAY8, b.data(), w, w, h);
    PatchGeometry g{48, 48, 64, 64, 16, 16, 4};
    FeatureMap fa, fb;
    extractFeatures(ia, g, &fa);
    extractFeatures(ib, g, &fb);
    CorrelationFilter filter;
    filter.init(fa, 8, 8, {});
    std::vector<float> same, moved;
    filter.respond(fa, &same);
    filter.respond(fb, &moved);
    EXPECT_EQ(std::max_element(same.begin(), same.end()) - same.begin(), 0);
    EXPECT_GT(same[0], 0.5f);
    const auto peak = std::max_element(moved.begin(), moved.end()) - moved.begin();
    EXPECT_EQ(peak % 16, 1);
    EXPECT_EQ(peak / 16, 15); // -1 cyclic
    // Reading between cells interpolates the samples.
    const float mid = CorrelationFilter::sampleResponse(moved, 16, 16, 0.5, -1.0);
    EXPECT_NEAR(mid, 0.5f * (moved[15 * 16 + 0] + moved[15 * 16 + 1]), 1e-6);
}

TEST(CorrelationFilter, UpdateBlendsTowardsTheNewAppearance)
{
    const int w = 64, h = 64;
    std::mt19937 rng(5);
    std::vector<std::uint8_t> a(static_cast<std::size_t>(w) * h), b(a.size());
    for (auto &v : a)
        v = static_cast<std::uint8_t>(rng() % 256);
    for (auto &v : b)
        v = static_cast<std::uint8_t>(rng() % 256);
    const ImageView ia = ImageView::packed(PixelFormat::GRAY8, a.data(), w, w, h);
    const ImageView ib = ImageView::packed(PixelFormat::GRAY8, b.data(), w, w, h);
    PatchGeometry g{32, 32, 64, 64, 16, 16, 4};
    FeatureMap fa, fb;
    extractFeatures(ia, g, &fa);
    extractFeatures(ib, g, &fb);
    CorrelationFilter filter;
    filter.init(fa, 8, 8, {});
    std::vector<float> r;
    filter.respond(fb, &r);
    const float before = r[0];
    filter.update(fb, 0.5);
    filter.respond(fb, &r);
    EXPECT_GT(r[0], before + 0.1f);
}
