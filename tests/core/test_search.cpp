// SPDX-License-Identifier: LGPL-2.1-or-later
// The incremental exhaustive search against a brute-force evaluation of eq. 15 at every
// displacement, on seeded random images, boxes and radii.
#include <gtest/gtest.h>

#include <random>

#include "colorhisttrack/search.h"
#include "colorhisttrack/threadpool.h"
#include "colorhisttrack/weights.h"

using namespace cht;

namespace
{

struct Image {
    int width, height, channels;
    std::vector<std::uint8_t> pixels;
    ImageView view() const
    {
        return ImageView::packed(channels == 1 ? PixelFormat::GRAY8 : PixelFormat::RGB,
            pixels.data(), width * channels, width, height);
    }
};

// Random image with `levels` distinct values per channel, so that colours repeat and ties occur.
Image randomImage(std::mt19937 &rng, int width, int height, int channels, int levels)
{
    Image img{width, height, channels, {}};
    img.pixels.resize(static_cast<std::size_t>(width) * height * channels);
    std::uniform_int_distribution<int> level(0, levels - 1);
    for (auto &p : img.pixels)
        p = static_cast<std::uint8_t>(level(rng) * (255 / std::max(1, levels - 1)));
    return img;
}

// The plain definitions: eq. 3 and 5 per pixel, eq. 4 from scratch, eq. 15, eq. 16.
std::uint32_t plainIndex(const Image &img, int x, int y, int k)
{
    const std::uint8_t *p
        = &img.pixels[(static_cast<std::size_t>(y) * img.width + x) * img.channels];
    if (img.channels == 1)
        return reduceChannel(p[0], k);
    return colorIndex(reduceChannel(p[0], k), reduceChannel(p[1], k), reduceChannel(p[2], k), k);
}

Histogram plainHistogram(const Image &img, const Box &box, int k)
{
    Histogram h(1u << (img.channels * k), 0);
    for (int y = box.y; y <= box.bottom(); ++y)
        for (int x = box.x; x <= box.right(); ++x)
            ++h[plainIndex(img, x, y, k)];
    return h;
}

SearchResult bruteForce(const Image &img, const Box &box, int m, int k, const Histogram &target,
    const std::vector<std::int64_t> &weights)
{
    SearchResult best;
    bool first = true;
    for (int dy = -m; dy <= m; ++dy)
        for (int dx = -m; dx <= m; ++dx) {
            const Box moved{box.x + dx, box.y + dy, box.width, box.height};
            if (!contains(Box{0, 0, img.width, img.height}, moved))
                continue; // X must lie inside D (eq. 16)
            const std::int64_t h = meritFixed(weights, target, plainHistogram(img, moved, k));
            if (first || beatsBest(h, dx, dy, best.merit, best.dx, best.dy)) {
                best = SearchResult{moved, dx, dy, h};
                first = false;
            }
        }
    return best;
}

struct Case {
    Image image;
    Box box;
    int m;
    int k;
};

void checkCase(const Case &c, const Histogram &target, const std::vector<std::int64_t> &weights)
{
    const ImageView view = c.image.view();
    ColorQuantizer q(view.format, c.k, ColorSpace::RGB);
    IndexMap map;
    q.quantize(view, expand(c.box, c.m), &map);
    const SearchResult fast = exhaustiveSearch(map, c.box, c.m, view.bounds(), target, weights);
    const SearchResult ref = bruteForce(c.image, c.box, c.m, c.k, target, weights);
    ASSERT_EQ(fast.merit, ref.merit) << "box " << c.box.x << "," << c.box.y << " " << c.box.width
                                     << "x" << c.box.height << " m " << c.m;
    ASSERT_EQ(fast.dx, ref.dx);
    ASSERT_EQ(fast.dy, ref.dy);
    ASSERT_EQ(fast.box, ref.box);
    // The merit map that the template cue fuses holds eq. 15 at every displacement.
    const MeritMap merits = exhaustiveMeritMap(map, c.box, c.m, view.bounds(), target, weights);
    const DisplacementRange range = displacementRange(c.box, c.m, view.bounds());
    ASSERT_EQ(merits.empty(), range.empty());
    for (int dy = range.dyMin; dy <= range.dyMax && !range.empty(); ++dy)
        for (int dx = range.dxMin; dx <= range.dxMax; ++dx) {
            const Box moved{c.box.x + dx, c.box.y + dy, c.box.width, c.box.height};
            ASSERT_EQ(
                merits.at(dx, dy), meritFixed(weights, target, plainHistogram(c.image, moved, c.k)))
                << "dx " << dx << " dy " << dy;
        }
    // Split across a pool in bands of rows (2 and 3 threads: even, odd and more bands than
    // rows): the same map.
    for (unsigned threads : {2u, 3u}) {
        ThreadPool pool(threads);
        const MeritMap split
            = exhaustiveMeritMap(map, c.box, c.m, view.bounds(), target, weights, &pool);
        ASSERT_EQ(split.values, merits.values) << threads << " threads";
        ASSERT_EQ(split.columns(), merits.columns());
    }
}

} // namespace

TEST(ExhaustiveSearch, MatchesBruteForceWithLearnedWeights)
{
    std::mt19937 rng(20261214);
    for (int iter = 0; iter < 120; ++iter) {
        const int channels = iter % 4 == 3 ? 1 : 3;
        const int width = 8 + static_cast<int>(rng() % 40);
        const int height = 8 + static_cast<int>(rng() % 40);
        const int k
            = channels == 1 ? 1 + static_cast<int>(rng() % 8) : 1 + static_cast<int>(rng() % 4);
        Case c{
            randomImage(rng, width, height, channels, 2 + static_cast<int>(rng() % 5)), {}, 0, k};
        const int bw = 1 + static_cast<int>(rng() % std::min(width, 20));
        const int bh = 1 + static_cast<int>(rng() % std::min(height, 20));
        // Every fourth box touches a border; radii up to beyond the image.
        int bx = static_cast<int>(rng() % (width - bw + 1));
        int by = static_cast<int>(rng() % (height - bh + 1));
        if (iter % 4 == 1) {
            bx = 0;
            by = height - bh;
        }
        c.box = Box{bx, by, bw, bh};
        c.m = static_cast<int>(rng() % 12) + (iter % 5 == 0 ? 60 : 0);
        // The model comes from the same image at a random other box, as in tracking.
        const Box modelBox{static_cast<int>(rng() % (width - bw + 1)),
            static_cast<int>(rng() % (height - bh + 1)), bw, bh};
        ColorQuantizer q(c.image.view().format, k, ColorSpace::RGB);
        IndexMap all;
        q.quantize(c.image.view(), c.image.view().bounds(), &all);
        const int b = static_cast<int>(rng() % 6);
        ModelHistograms h
            = computeModelHistograms(all, modelBox, b, c.image.view().bounds(), q.binCount());
        const auto w = toFixedWeights(computeWeights(h.target, h.background, k, channels, {}));
        checkCase(c, h.target, w);
    }
}

TEST(ExhaustiveSearch, MatchesBruteForceWithManyTies)
{
    // Small integer weights and few colours make many displacements score the same: the
    // tie-break must pick the same one in both implementations.
    std::mt19937 rng(7);
    for (int iter = 0; iter < 80; ++iter) {
        const int width = 6 + static_cast<int>(rng() % 30);
        const int height = 6 + static_cast<int>(rng() % 30);
        Case c{randomImage(rng, width, height, 3, 2), {}, 1 + static_cast<int>(rng() % 10), 1};
        const int bw = 1 + static_cast<int>(rng() % std::min(width, 9));
        const int bh = 1 + static_cast<int>(rng() % std::min(height, 9));
        c.box = Box{static_cast<int>(rng() % (width - bw + 1)),
            static_cast<int>(rng() % (height - bh + 1)), bw, bh};
        Histogram target(8);
        std::vector<std::int64_t> weights(8);
        for (int i = 0; i < 8; ++i) {
            target[i] = rng() % 4;
            weights[i] = rng() % 3;
        }
        checkCase(c, target, weights);
    }
}

TEST(ExhaustiveSearch, UniformImageStaysPut)
{
    Image img{30, 20, 3, std::vector<std::uint8_t>(30 * 20 * 3, 90)};
    ColorQuantizer q(PixelFormat::RGB, 4, ColorSpace::RGB);
    IndexMap map;
    q.quantize(img.view(), img.view().bounds(), &map);
    Histogram t(4096, 0);
    t[q.indexOf(90, 90, 90)] = 12;
    std::vector<std::int64_t> w(4096, 1);
    const SearchResult r = exhaustiveSearch(map, Box{10, 5, 4, 3}, 8, img.view().bounds(), t, w);
    EXPECT_EQ(r.dx, 0);
    EXPECT_EQ(r.dy, 0);
    EXPECT_EQ(r.merit, 12);
}

TEST(ExhaustiveSearch, DisplacementRangeKeepsTheBoxInside)
{
    const DisplacementRange r = displacementRange(Box{2, 3, 10, 10}, 50, Box{0, 0, 20, 15});
    EXPECT_EQ(r.dxMin, -2);
    EXPECT_EQ(r.dxMax, 8);
    EXPECT_EQ(r.dyMin, -3);
    EXPECT_EQ(r.dyMax, 2);
    EXPECT_TRUE(displacementRange(Box{0, 0, 30, 5}, 5, Box{0, 0, 20, 15}).empty());
}

TEST(FusedChoice, HandComputedWithAndWithoutTheColourFloor)
{
    // A 3x1 map of displacements dx = -1, 0, 1: merits 10, 80, 100 (self 100), template 0.9,
    // 0.5, 0.1 there.
    MeritMap m;
    m.range = DisplacementRange{-1, 1, 0, 0};
    m.values = {10, 80, 100};
    const std::vector<float> t = {0.9f, 0.5f, 0.1f};
    // Colour only: the best merit, dx = 1.
    FusedChoice c = chooseFused(m, {}, 0.7, 100.0, 0.5);
    EXPECT_EQ(c.dx, 1);
    EXPECT_EQ(c.merit, 100);
    EXPECT_DOUBLE_EQ(c.score, 1.0);
    // Weight 0.7, no floor: 0.7 * 0.9 + 0.3 * 0.1 = 0.66 at dx = -1 beats 0.59 and 0.37.
    c = chooseFused(m, t, 0.7, 100.0, 0.0);
    EXPECT_EQ(c.dx, -1);
    EXPECT_NEAR(c.score, 0.66, 1e-6);
    EXPECT_FLOAT_EQ(static_cast<float>(c.templateValue), 0.9f);
    // Floor 0.5: merit 10 < 50 cannot be chosen; dx = 0 (0.59) wins over dx = 1 (0.37).
    c = chooseFused(m, t, 0.7, 100.0, 0.5);
    EXPECT_EQ(c.dx, 0);
    EXPECT_NEAR(c.score, 0.7 * 0.5 + 0.3 * 0.8, 1e-6);
    // Floor 0.81: only dx = 1 is left.
    EXPECT_EQ(chooseFused(m, t, 0.7, 100.0, 0.81).dx, 1);
    // Ties: the smaller displacement wins.
    MeritMap flat;
    flat.range = DisplacementRange{-1, 1, -1, 1};
    flat.values.assign(9, 50);
    EXPECT_EQ(chooseFused(flat, std::vector<float>(9, 0.2f), 0.5, 100.0, 0.5).dx, 0);
    EXPECT_EQ(chooseFused(flat, std::vector<float>(9, 0.2f), 0.5, 100.0, 0.5).dy, 0);
}
