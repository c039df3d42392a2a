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
// Random levels per pixel, or (block > 1) per block x block cell (runs of one colour, as in
// real video, where a line's pixels often repeat one another).
Image randomImage(std::mt19937 &rng, int width, int height, int channels, int levels, int block = 1)
{
    Image img{width, height, channels, {}};
    img.pixels.resize(static_cast<std::size_t>(width) * height * channels);
    std::uniform_int_distribution<int> level(0, levels - 1);
    for (auto &p : img.pixels)
        p = static_cast<std::uint8_t>(level(rng) * (255 / std::max(1, levels - 1)));
    if (block > 1)
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x)
                for (int c = 0; c < channels; ++c)
                    img.pixels[(static_cast<std::size_t>(y) * width + x) * channels + c]
                        = img.pixels[(static_cast<std::size_t>(y - y % block) * width
                                         + (x - x % block))
                                * channels
                            + c];
    return img;
}

// A box of sides 1..maxSide at a random place inside width x height.
Box randomBox(std::mt19937 &rng, int width, int height, int maxSide)
{
    const int bw = 1 + static_cast<int>(rng() % std::min(width, maxSide));
    const int bh = 1 + static_cast<int>(rng() % std::min(height, maxSide));
    return Box{static_cast<int>(rng() % (width - bw + 1)),
        static_cast<int>(rng() % (height - bh + 1)), bw, bh};
}

// A model of 8 colours (k = 1) with small counts and small integer weights: many ties.
void tieProneModel(std::mt19937 &rng, Histogram *target, std::vector<std::int64_t> *weights)
{
    target->assign(8, 0);
    weights->assign(8, 0);
    for (int i = 0; i < 8; ++i) {
        (*target)[i] = rng() % 4;
        (*weights)[i] = rng() % 3;
    }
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
    for (int iter = 0; iter < 180; ++iter) {
        const int channels = iter % 4 == 3 ? 1 : 3;
        const int width = 8 + static_cast<int>(rng() % 40);
        const int height = 8 + static_cast<int>(rng() % 40);
        const int k
            = channels == 1 ? 1 + static_cast<int>(rng() % 8) : 1 + static_cast<int>(rng() % 4);
        // A third of the images of single pixels, the rest of blocks of 2 to 4 (runs).
        const int block = iter % 3 == 0 ? 1 : 2 + static_cast<int>(rng() % 3);
        Case c{randomImage(rng, width, height, channels, 2 + static_cast<int>(rng() % 5), block),
            {}, 0, k};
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
        c.box = randomBox(rng, width, height, 9);
        Histogram target;
        std::vector<std::int64_t> weights;
        tieProneModel(rng, &target, &weights);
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

TEST(BranchAndBound, BlockOriginsHandComputed)
{
    int size = 0;
    // 11 displacements -3..7 in blocks of 4: -3, 1 and the last flush with 7 (overlapping).
    EXPECT_EQ(blockOrigins(-3, 7, 4, &size), (std::vector<int>{-3, 1, 4}));
    EXPECT_EQ(size, 4);
    // An exact multiple: no overlap.
    EXPECT_EQ(blockOrigins(0, 7, 4, &size), (std::vector<int>{0, 4}));
    // Shorter than a block: one block of the whole axis.
    EXPECT_EQ(blockOrigins(-1, 1, 8, &size), (std::vector<int>{-1}));
    EXPECT_EQ(size, 3);
    // Blocks of 1: every displacement.
    EXPECT_EQ(blockOrigins(2, 4, 1, &size), (std::vector<int>{2, 3, 4}));
    EXPECT_TRUE(blockOrigins(3, 2, 4, &size).empty());
    EXPECT_EQ(size, 0);
}

TEST(BranchAndBound, FusionOverTheLatticeHandComputed)
{
    // A 3x1 area (dx = -1, 0, 1), merits 10, 80, 100 (self 100), template 0.9, 0.5, 0.1; blocks
    // of 2 start at -1 and 0: the colour's mean over the lattice is (0.1 + 0.8) / 2 = 0.45,
    // p_c = 1 - 0.45 = 0.55; the template's mean is 0.5 over all three, p_t = 0.4. w' = 0.7 *
    // 0.4 / (0.7 * 0.4 + 0.3 * 0.55) = 0.28 / 0.445.
    MeritMap m;
    m.range = DisplacementRange{-1, 1, 0, 0};
    m.values = {10, 80, 100};
    const std::vector<float> t = {0.9f, 0.5f, 0.1f};
    Fusion f;
    f.templ = &t;
    f.selfMerit = 100.0;
    f.colorFloor = 0.0;
    f.block = 2;
    const FusedResult r = fuseFull(m, f);
    EXPECT_NEAR(r.weight, 0.28 / 0.445, 1e-6);
    // Scores: 0.629 * 0.9 + 0.371 * 0.1 = 0.603, 0.629 * 0.5 + 0.371 * 0.8 = 0.611, 0.434.
    EXPECT_EQ(r.choice.dx, 0);
    // Blocks of 1: the mean over all three (0.633), as before the lattice: p_c = 0.367,
    // w' = 0.28 / (0.28 + 0.11) = 0.718; 0.718 * 0.9 + 0.282 * 0.1 = 0.674 wins at dx = -1.
    f.block = 1;
    const FusedResult all = fuseFull(m, f);
    EXPECT_NEAR(all.weight, 0.28 / (0.28 + 0.3 * (1.0 - 1.9 / 3.0)), 1e-6);
    EXPECT_EQ(all.choice.dx, -1);
}

namespace
{

// fusePruned against fuseFull over the full map, with the same fusion; and every merit the
// pruned search reports equals the full map's.
void checkPruned(const IndexMap &map, const Box &box, int m, const Box &bounds,
    const Histogram &target, const std::vector<std::int64_t> &weights, Fusion fusion,
    PruneStats *stats = nullptr)
{
    const MeritMap full = exhaustiveMeritMap(map, box, m, bounds, target, weights);
    if (full.empty())
        return;
    const FusedResult ref = fuseFull(full, fusion);
    for (unsigned threads : {0u, 2u, 3u}) {
        ThreadPool pool(std::max(threads, 1u));
        MeritMap partial;
        const FusedResult got = fusePruned(map, box, m, bounds, target, weights, fusion, &partial,
            stats, threads ? &pool : nullptr);
        ASSERT_EQ(got.choice.dx, ref.choice.dx) << threads << " threads, block " << fusion.block;
        ASSERT_EQ(got.choice.dy, ref.choice.dy);
        ASSERT_EQ(got.choice.merit, ref.choice.merit);
        ASSERT_EQ(got.choice.score, ref.choice.score);
        ASSERT_EQ(got.choice.templateValue, ref.choice.templateValue);
        ASSERT_EQ(got.weight, ref.weight);
        ASSERT_EQ(partial.values.size(), full.values.size());
        for (std::size_t i = 0; i < full.values.size(); ++i) {
            if (partial.known[i]) {
                ASSERT_EQ(partial.values[i], full.values[i]) << i;
            }
        }
    }
}

} // namespace

TEST(BranchAndBound, EqualsTheFullSearchOnRandomCases)
{
    std::mt19937 rng(20261220);
    for (int iter = 0; iter < 150; ++iter) {
        const int width = 10 + static_cast<int>(rng() % 50);
        const int height = 10 + static_cast<int>(rng() % 50);
        const int k = 1 + static_cast<int>(rng() % 3);
        const int block = iter % 2 == 0 ? 1 : 2 + static_cast<int>(rng() % 4);
        const Image img
            = randomImage(rng, width, height, 3, 2 + static_cast<int>(rng() % 4), block);
        const int bw = 1 + static_cast<int>(rng() % std::min(width, 16));
        const int bh = 1 + static_cast<int>(rng() % std::min(height, 16));
        const Box box{static_cast<int>(rng() % (width - bw + 1)),
            static_cast<int>(rng() % (height - bh + 1)), bw, bh};
        const int m = static_cast<int>(rng() % 20) + (iter % 7 == 0 ? 40 : 0);
        ColorQuantizer q(PixelFormat::RGB, k, ColorSpace::RGB);
        IndexMap all;
        q.quantize(img.view(), img.view().bounds(), &all);
        const Box modelBox{static_cast<int>(rng() % (width - bw + 1)),
            static_cast<int>(rng() % (height - bh + 1)), bw, bh};
        ModelHistograms h = computeModelHistograms(
            all, modelBox, static_cast<int>(rng() % 4), img.view().bounds(), q.binCount());
        const auto w = toFixedWeights(computeWeights(h.target, h.background, k, 3, {}));
        const DisplacementRange r = displacementRange(box, m, img.view().bounds());
        if (r.empty())
            continue;
        // A template answer with a peak somewhere and (every third case) coarse steps, so
        // that fused scores tie.
        std::vector<float> templ;
        const int px = r.dxMin + static_cast<int>(rng() % (r.dxMax - r.dxMin + 1));
        const int py = r.dyMin + static_cast<int>(rng() % (r.dyMax - r.dyMin + 1));
        for (int dy = r.dyMin; dy <= r.dyMax; ++dy)
            for (int dx = r.dxMin; dx <= r.dxMax; ++dx) {
                float v = std::exp(-0.02f
                              * static_cast<float>((dx - px) * (dx - px) + (dy - py) * (dy - py)))
                    - 0.1f;
                if (iter % 3 == 0)
                    v = std::round(v * 4.0f) / 4.0f;
                templ.push_back(v);
            }
        Fusion f;
        f.templ = iter % 5 == 4 ? nullptr : &templ;
        f.weight = (rng() % 11) / 10.0;
        f.adaptive = iter % 2 == 0;
        f.selfMerit = std::max<double>(1.0, static_cast<double>(meritFixed(w, h.target, h.target)));
        f.colorFloor = iter % 4 == 1 ? 0.0 : 0.5;
        f.block = 2 + static_cast<int>(rng() % 9);
        checkPruned(all, box, m, img.view().bounds(), h.target, w, f);
        if (block > 1) {
            // The full map the pruned search is compared with, against the plain merits.
            const MeritMap full = exhaustiveMeritMap(all, box, m, img.view().bounds(), h.target, w);
            for (int dy = r.dyMin; dy <= r.dyMax; ++dy)
                for (int dx = r.dxMin; dx <= r.dxMax; ++dx)
                    ASSERT_EQ(full.at(dx, dy),
                        meritFixed(w, h.target,
                            plainHistogram(
                                img, Box{box.x + dx, box.y + dy, box.width, box.height}, k)));
        }
    }
}

TEST(BranchAndBound, ManyTiesAndFlatMaps)
{
    // Few colours and small integer weights: many displacements and blocks score the same.
    std::mt19937 rng(11);
    for (int iter = 0; iter < 80; ++iter) {
        const int width = 6 + static_cast<int>(rng() % 30);
        const int height = 6 + static_cast<int>(rng() % 30);
        const Image img = randomImage(rng, width, height, 3, 2);
        ColorQuantizer q(PixelFormat::RGB, 1, ColorSpace::RGB);
        IndexMap all;
        q.quantize(img.view(), img.view().bounds(), &all);
        const Box box = randomBox(rng, width, height, 9);
        Histogram target;
        std::vector<std::int64_t> weights;
        tieProneModel(rng, &target, &weights);
        const int m = 1 + static_cast<int>(rng() % 12);
        const DisplacementRange r = displacementRange(box, m, img.view().bounds());
        if (r.empty())
            continue;
        const std::vector<float> flat(
            static_cast<std::size_t>(r.dxMax - r.dxMin + 1) * (r.dyMax - r.dyMin + 1), 0.25f);
        Fusion f;
        f.templ = iter % 2 ? &flat : nullptr;
        f.selfMerit = 10.0;
        f.block = 2 + iter % 4;
        checkPruned(all, box, m, img.view().bounds(), target, weights, f);
    }
}

TEST(BranchAndBound, OpensOnlyTheBlocksNearTheTarget)
{
    // A red 12x12 square on a grey and blue checkered background, the model the square's own:
    // the bound of a block far from the square is 0 (no red in its union window), so only the
    // blocks whose union windows reach the square are opened.
    Image img{120, 100, 3, std::vector<std::uint8_t>(120 * 100 * 3)};
    for (int y = 0; y < 100; ++y)
        for (int x = 0; x < 120; ++x) {
            std::uint8_t *p = &img.pixels[(static_cast<std::size_t>(y) * 120 + x) * 3];
            const bool square = x >= 70 && x < 82 && y >= 50 && y < 62;
            const bool blue = (x / 4 + y / 4) % 2 == 0;
            p[0] = square ? 230 : blue ? 20 : 128;
            p[1] = square ? 20 : blue ? 40 : 128;
            p[2] = square ? 20 : blue ? 220 : 128;
        }
    ColorQuantizer q(PixelFormat::RGB, 4, ColorSpace::RGB);
    IndexMap all;
    q.quantize(img.view(), img.view().bounds(), &all);
    const Box box{40, 30, 12, 12};
    ModelHistograms h
        = computeModelHistograms(all, Box{70, 50, 12, 12}, 8, img.view().bounds(), q.binCount());
    const auto w = toFixedWeights(computeWeights(h.target, h.background, 4, 3, {}));
    Fusion f;
    f.selfMerit = static_cast<double>(meritFixed(w, h.target, h.target));
    f.block = 8;
    PruneStats stats;
    MeritMap partial;
    const FusedResult r
        = fusePruned(all, box, 40, img.view().bounds(), h.target, w, f, &partial, &stats);
    EXPECT_EQ(r.choice.dx, 30);
    EXPECT_EQ(r.choice.dy, 20);
    EXPECT_DOUBLE_EQ(r.choice.score, 1.0);
    // Displacements dx -40..40 (81) by dy -30..40 (71); blocks of 8: 11 x 9 = 99. The model is
    // one colour (the square's 144 red pixels), so a bound reaches the self merit only where
    // the block's union window (19 x 19) holds the whole square: dx 23..30 and dy 13..20 for
    // the origin, which only the block at (24, 18) has. Once it is opened no other bound can
    // beat the 1.0 found there.
    EXPECT_EQ(stats.blocks, 99);
    EXPECT_EQ(stats.opened, 1);
    checkPruned(all, box, 40, img.view().bounds(), h.target, w, f);
}
