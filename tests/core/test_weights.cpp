// SPDX-License-Identifier: LGPL-2.1-or-later
// Histograms (eqs. 4, 6), the weighting vector (eqs. 7-13) and the figure of merit (eq. 15),
// each on tiny hand-computed cases.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "colorhisttrack/histogram.h"
#include "colorhisttrack/search.h"
#include "colorhisttrack/weights.h"

using namespace cht;

namespace
{

const double g1 = std::exp(-0.5);
const double g2 = std::exp(-2.0);
const double g3 = std::exp(-4.5);

// k = 2: a 4x4x4 colour cube of 64 bins.
std::uint32_t p2(std::uint32_t a, std::uint32_t b, std::uint32_t c)
{
    return colorIndex(a, b, c, 2);
}

} // namespace

TEST(Histogram, TargetAndBackgroundRing)
{
    // 4x3 grey image, k = 8 so that the index is the value itself.
    //  1 2 3 4
    //  5 6 7 8
    //  9 9 9 9
    const std::uint8_t img[] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 9, 9, 9};
    const ImageView view = ImageView::packed(PixelFormat::GRAY8, img, 4, 4, 3);
    ColorQuantizer q(PixelFormat::GRAY8, 8, ColorSpace::RGB);
    IndexMap map;
    q.quantize(view, view.bounds(), &map);
    // T = the 2x1 box at (1,1): colours 6 and 7. b = 1: ring is rows 0..2, columns 0..3 minus T,
    // clipped to the image.
    const ModelHistograms h = computeModelHistograms(map, Box{1, 1, 2, 1}, 1, view.bounds(), 256);
    EXPECT_EQ(h.target[6], 1u);
    EXPECT_EQ(h.target[7], 1u);
    std::uint32_t total = 0;
    for (auto v : h.target)
        total += v;
    EXPECT_EQ(total, 2u);
    EXPECT_EQ(h.background[6], 0u);
    EXPECT_EQ(h.background[9], 4u);
    EXPECT_EQ(h.background[1], 1u);
    EXPECT_EQ(h.background[5], 1u);
    total = 0;
    for (auto v : h.background)
        total += v;
    EXPECT_EQ(total, 10u); // 12 pixels of the clipped outer box minus 2 of T
}

TEST(Histogram, RingEqualsTheOuterBoxLessTheTargetOnRandomBoxes)
{
    // Boxes inside, across the image's edges and outside it, rings of 0 to 6, noise and block
    // images: the ring's histogram is, pixel by pixel, that of the clipped outer box minus
    // that of the clipped target.
    std::mt19937 rng(18);
    for (int iter = 0; iter < 300; ++iter) {
        const int w = 5 + static_cast<int>(rng() % 30), h = 5 + static_cast<int>(rng() % 30);
        const int block = iter % 2 == 0 ? 1 : 3;
        std::vector<std::uint8_t> grey(static_cast<std::size_t>(w) * h);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                grey[static_cast<std::size_t>(y) * w + x] = x % block == 0 && y % block == 0
                    ? static_cast<std::uint8_t>(rng() % 6)
                    : grey[static_cast<std::size_t>(y - y % block) * w + (x - x % block)];
        const ImageView view = ImageView::packed(PixelFormat::GRAY8, grey.data(), w, w, h);
        ColorQuantizer q(PixelFormat::GRAY8, 8, ColorSpace::RGB);
        IndexMap map;
        q.quantize(view, view.bounds(), &map);
        const Box box{static_cast<int>(rng() % (w + 10)) - 5,
            static_cast<int>(rng() % (h + 10)) - 5, 1 + static_cast<int>(rng() % 12),
            1 + static_cast<int>(rng() % 12)};
        const int b = static_cast<int>(rng() % 7);
        const ModelHistograms got = computeModelHistograms(map, box, b, view.bounds(), 256);
        Histogram target(256, 0), ring(256, 0);
        const Box outer = expand(box, b);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const std::uint8_t v = grey[static_cast<std::size_t>(y) * w + x];
                const bool inT
                    = x >= box.x && x < box.x + box.width && y >= box.y && y < box.y + box.height;
                const bool inO = x >= outer.x && x < outer.x + outer.width && y >= outer.y
                    && y < outer.y + outer.height;
                if (inT)
                    ++target[v];
                else if (inO)
                    ++ring[v];
            }
        ASSERT_EQ(got.target, target) << iter;
        ASSERT_EQ(got.background, ring) << iter;
    }
}

TEST(Gauss, MaximumIsOne)
{
    EXPECT_DOUBLE_EQ(gaussWeight(0, 1.0), 1.0);
    EXPECT_DOUBLE_EQ(gaussWeight(1, 1.0), g1);
    EXPECT_DOUBLE_EQ(gaussWeight(2, 2.0), g1);
}

TEST(Neighbours, CountsAtTheCubesEdges)
{
    Histogram empty(64, 0);
    // Corner: only the octant inside the cube: 1, 3, 3, 1.
    auto corner = countNeighbours(empty, empty, 2, 3, p2(0, 0, 0));
    EXPECT_EQ(corner.e1, (std::array<int, 4>{1, 3, 3, 1}));
    // Interior: the whole 27-neighbourhood: 1, 6, 12, 8.
    auto inner = countNeighbours(empty, empty, 2, 3, p2(1, 2, 1));
    EXPECT_EQ(inner.e1, (std::array<int, 4>{1, 6, 12, 8}));
    // On a face: 1, 5, 8, 4.
    auto face = countNeighbours(empty, empty, 2, 3, p2(0, 1, 1));
    EXPECT_EQ(face.e1, (std::array<int, 4>{1, 5, 8, 4}));
    // Along an edge of the cube: 1, 4, 5, 2.
    auto edge = countNeighbours(empty, empty, 2, 3, p2(0, 0, 1));
    EXPECT_EQ(edge.e1, (std::array<int, 4>{1, 4, 5, 2}));
    // Nothing has H_T > H_B in empty histograms.
    EXPECT_EQ(inner.e2, (std::array<int, 4>{0, 0, 0, 0}));
    // Grey: a line of 2^k colours, distances 0 and 1 only.
    Histogram grey(4, 0);
    EXPECT_EQ(countNeighbours(grey, grey, 2, 1, 0).e1, (std::array<int, 4>{1, 1, 0, 0}));
    EXPECT_EQ(countNeighbours(grey, grey, 2, 1, 2).e1, (std::array<int, 4>{1, 2, 0, 0}));
}

TEST(Neighbours, BackgroundAndTargetNeighbours)
{
    Histogram t(64, 0), b(64, 0);
    b[p2(1, 0, 0)] = 1; // distance 1 from the corner
    b[p2(1, 1, 1)] = 2; // distance 3
    t[p2(0, 1, 0)] = 5; // distance 1, H_T > H_B
    t[p2(1, 1, 1)] = 2; // H_T == H_B: not counted in e2
    auto n = countNeighbours(t, b, 2, 3, p2(0, 0, 0));
    EXPECT_EQ(n.e1, (std::array<int, 4>{1, 2, 3, 0}));
    EXPECT_EQ(n.e2, (std::array<int, 4>{0, 1, 0, 0}));
}

TEST(Weights, EachBranchOfEquationSeven)
{
    Histogram t(64, 0), b(64, 0);
    // w1: H_T = 2 > H_B = 0 at the corner; no background anywhere near.
    t[p2(0, 0, 0)] = 2;
    // w2: H_T = 6 > H_B = 1 at (2,2,2); one target neighbour (2,2,3) with H_T 3 > H_B 0.
    t[p2(2, 2, 2)] = 6;
    b[p2(2, 2, 2)] = 1;
    t[p2(2, 2, 3)] = 3;
    // w3: H_T = 2 <= H_B = 5, and H_T == H_B = 3.
    t[p2(3, 0, 3)] = 2;
    b[p2(3, 0, 3)] = 5;
    t[p2(0, 3, 0)] = 3;
    b[p2(0, 3, 0)] = 3;
    // 0: H_T = 0 with background present.
    b[p2(3, 3, 0)] = 7;
    // w_max cap: H_T = 100 and H_B = 0.
    t[p2(3, 3, 3)] = 100;

    const WeightParams params{20.0, 1.0};
    const auto w = computeWeights(t, b, 2, 3, params);
    // No corner neighbour has background: e1 = {1, 3, 3, 1}.
    EXPECT_NEAR(w[p2(0, 0, 0)], 2 * (1 + 3 * g1 + 3 * g2 + g3), 1e-12);
    // e2 at (2,2,2): itself (6 > 1), (2,2,3) at distance 1 (3 > 0) and (3,3,3) at distance 3
    // (100 > 0): {1, 1, 0, 1}.
    EXPECT_NEAR(w[p2(2, 2, 2)], 6.0 / 4.0 * (1 + g1 + g3), 1e-12);
    EXPECT_DOUBLE_EQ(w[p2(3, 0, 3)], 0.4);
    EXPECT_DOUBLE_EQ(w[p2(0, 3, 0)], 1.0);
    EXPECT_DOUBLE_EQ(w[p2(3, 3, 0)], 0.0);
    EXPECT_DOUBLE_EQ(w[p2(3, 3, 3)], 20.0);
    EXPECT_DOUBLE_EQ(w[p2(1, 1, 1)], 0.0);
    // (2,2,3): H_T 3 > H_B 0; e1 counts neighbours without background: all 18 face
    // neighbours of (2,2,3) except (2,2,2), which has H_B = 1.
    EXPECT_NEAR(w[p2(2, 2, 3)], std::min(20.0, 3 * (1 + 4 * g1 + 8 * g2 + 4 * g3)), 1e-12);
}

// Distractors (DAT's point, Possegger et al. 2015) are already in the paper's counts: a look-alike
// inside the ring b puts its pixels into H_B, so a colour it shares with the target drops from
// w1 or w2 (up to w_max) to w3 = H_T / H_B <= 1, while the colours that tell the two apart keep
// theirs. One beyond b changes nothing, and the search (m = b) cannot reach it either.
TEST(Weights, ALookAlikeInTheRingLosesTheColoursItShares)
{
    // 16x3 grey image of background 100, k = 8 so that the index is the value itself. The
    // target is the 2x1 box at (2,1): a shirt of 200 and trousers of 50.
    auto weightsWith = [](int lookAlikeX) {
        std::vector<std::uint8_t> img(16 * 3, 100);
        img[16 + 2] = 200;
        img[16 + 3] = 50;
        if (lookAlikeX >= 0) { // the same shirt, other trousers
            img[16 + lookAlikeX] = 200;
            img[16 + lookAlikeX + 1] = 150;
        }
        const ImageView view = ImageView::packed(PixelFormat::GRAY8, img.data(), 16, 16, 3);
        ColorQuantizer q(PixelFormat::GRAY8, 8, ColorSpace::RGB);
        IndexMap map;
        q.quantize(view, view.bounds(), &map);
        const ModelHistograms h
            = computeModelHistograms(map, Box{2, 1, 2, 1}, 4, view.bounds(), 256);
        return computeWeights(h.target, h.background, 8, 1, WeightParams{20.0, 1.0});
    };
    // Alone: both colours have H_T = 1, H_B = 0 and no background next to them (e1 = {1, 2}).
    const double alone = 1 + 2 * g1;
    const auto w = weightsWith(-1);
    EXPECT_NEAR(w[200], alone, 1e-12);
    EXPECT_NEAR(w[50], alone, 1e-12);
    EXPECT_DOUBLE_EQ(w[100], 0.0);
    // The look-alike at x = 6..7 lies in the ring (x < 2 + 2 + 4): the shared shirt falls to
    // w3 = 1 / 1, the trousers that differ keep their weight.
    const auto near = weightsWith(6);
    EXPECT_DOUBLE_EQ(near[200], 1.0);
    EXPECT_NEAR(near[50], alone, 1e-12);
    EXPECT_DOUBLE_EQ(near[150], 0.0) << "not the target's colour";
    // At x = 12..13 it is beyond the ring: nothing changes.
    const auto far = weightsWith(12);
    EXPECT_NEAR(far[200], alone, 1e-12);
    EXPECT_NEAR(far[50], alone, 1e-12);
}

TEST(Weights, SigmaWidensTheNeighbourhood)
{
    Histogram t(64, 0), b(64, 0);
    t[p2(1, 1, 1)] = 1;
    const auto narrow = computeWeights(t, b, 2, 3, {20.0, 0.5});
    const auto wide = computeWeights(t, b, 2, 3, {20.0, 2.0});
    EXPECT_LT(narrow[p2(1, 1, 1)], wide[p2(1, 1, 1)]);
    EXPECT_NEAR(narrow[p2(1, 1, 1)],
        1 + 6 * std::exp(-2.0) + 12 * std::exp(-8.0) + 8 * std::exp(-18.0), 1e-12);
}

TEST(Merit, KnownWindow)
{
    // h = sum w(i) min(H_T(i), H_X(i)).
    const std::vector<double> w = {2.0, 0.5, 10.0, 0.0};
    const Histogram t = {3, 4, 1, 9};
    const Histogram x = {5, 2, 0, 9};
    // 2 * 3 + 0.5 * 2 + 10 * 0 + 0 * 9 = 7, exact in fixed point.
    EXPECT_EQ(meritFixed(toFixedWeights(w), t, x), 7LL << kWeightFractionBits);
    EXPECT_DOUBLE_EQ(fixedToDouble(meritFixed(toFixedWeights(w), t, x)), 7.0);
    EXPECT_DOUBLE_EQ(fixedToDouble(meritFixed(toFixedWeights(w), t, t)), 2.0 * 3 + 0.5 * 4 + 10.0);
}

TEST(TieBreak, SmallerDisplacementThenRowThenColumn)
{
    EXPECT_TRUE(beatsBest(10, 5, 5, 9, 0, 0)); // higher merit wins outright
    EXPECT_FALSE(beatsBest(9, 0, 0, 10, 5, 5));
    EXPECT_TRUE(beatsBest(10, 0, 1, 10, 1, 1)); // |d| 1 beats |d| 2
    EXPECT_TRUE(beatsBest(10, 1, -1, 10, -1, 1)); // same |d|: smaller dy
    EXPECT_TRUE(beatsBest(10, -1, 1, 10, 1, 1)); // same |d| and dy: smaller dx
    EXPECT_FALSE(beatsBest(10, 0, 0, 10, 0, 0));
}
