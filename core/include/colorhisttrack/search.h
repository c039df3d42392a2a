// SPDX-License-Identifier: LGPL-2.1-or-later
// The figure of merit h (paper eq. 15) and the exhaustive search over {-m..m}^2 (eqs. 16, 17).
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "colorhisttrack/histogram.h"
#include "colorhisttrack/types.h"

namespace cht
{

class ThreadPool;

// h = sum_i w(i) min(H_T(i), H_X(i)) (eq. 15) over fixed-point weights (toFixedWeights): exact,
// order-independent.
std::int64_t meritFixed(
    const std::vector<std::int64_t> &weights, const Histogram &target, const Histogram &candidate);

// The tie-break among displacements of equal merit: the smaller |dx| + |dy| wins (stay put
// rather than jump), then the smaller dy, then the smaller dx. Returns true if (dx, dy) with
// merit `value` beats the current best.
bool beatsBest(std::int64_t value, int dx, int dy, std::int64_t bestValue, int bestDx, int bestDy);

// The displacement range {-m..m}^2 restricted so that the moved box stays inside `bounds`.
struct DisplacementRange {
    int dxMin, dxMax, dyMin, dyMax;
    bool empty() const { return dxMin > dxMax || dyMin > dyMax; }
};
DisplacementRange displacementRange(const Box &box, int radius, const Box &bounds);

struct SearchResult {
    Box box;
    int dx = 0;
    int dy = 0;
    std::int64_t merit = 0; // fixed point, kWeightFractionBits
};

// Exhaustive search: evaluates h at every displacement in displacementRange(box, radius) with
// the histogram updated one line in, one line out per step (section 4), and returns the
// maximum under beatsBest's tie-break. `map` must cover the union of all displaced boxes.
// `box` must lie inside `bounds`.
SearchResult exhaustiveSearch(const IndexMap &map, const Box &box, int radius, const Box &bounds,
    const Histogram &target, const std::vector<std::int64_t> &weights);

// The merit of every displacement of displacementRange(box, radius, bounds), computed by the same
// incremental scan as exhaustiveSearch (the template cue fuses it with its own score).
struct MeritMap {
    DisplacementRange range{0, -1, 0, -1};
    std::vector<std::int64_t> values; // row dy - dyMin, column dx - dxMin
    int columns() const { return range.dxMax - range.dxMin + 1; }
    int rows() const { return range.dyMax - range.dyMin + 1; }
    bool empty() const { return values.empty(); }
    // A map filled by the pruned search holds exact merits only where known is set; empty
    // known = every merit is there.
    std::vector<std::uint8_t> known;
    bool has(int dx, int dy) const
    {
        return known.empty()
            || known[static_cast<std::size_t>(dy - range.dyMin) * columns() + (dx - range.dxMin)];
    }
    std::int64_t &at(int dx, int dy)
    {
        return values[static_cast<std::size_t>(dy - range.dyMin) * columns() + (dx - range.dxMin)];
    }
    std::int64_t at(int dx, int dy) const
    {
        return values[static_cast<std::size_t>(dy - range.dyMin) * columns() + (dx - range.dxMin)];
    }
};
// With a pool, bands of rows of the displacement area are scanned in parallel (the same map);
// the second form reuses out's storage.
MeritMap exhaustiveMeritMap(const IndexMap &map, const Box &box, int radius, const Box &bounds,
    const Histogram &target, const std::vector<std::int64_t> &weights, ThreadPool *pool = nullptr);
void exhaustiveMeritMap(const IndexMap &map, const Box &box, int radius, const Box &bounds,
    const Histogram &target, const std::vector<std::int64_t> &weights, MeritMap *out,
    ThreadPool *pool = nullptr);

// The fused choice over a merit map (the template cue): score = weight * t + (1 - weight) *
// merit / selfMerit at every displacement, t the template's answer there (templ, laid out as
// map.values); an empty templ means colour only. Displacements whose merit is
// below colorFloor times the best merit of the map cannot be chosen (0 = all may), so that the
// template cannot take the box to a place whose colours are much worse than the best the area
// offers. Ties: beatsBest's order on (dx, dy). The map must not be empty.
struct FusedChoice {
    int dx = 0, dy = 0;
    std::int64_t merit = 0;
    double templateValue = 0.0;
    double score = 0.0;
};
FusedChoice chooseFused(const MeritMap &merits, const std::vector<float> &templ, double weight,
    double selfMerit, double colorFloor);

// Blocks of displacements (branch and bound, below). Along one axis [lo, hi], blocks of `block`
// displacements start at lo, lo + block, ...; the last starts at hi - block + 1, so that every
// block has the same size (it may overlap the one before); an axis shorter than `block` is one
// block of its whole length. *size receives the blocks' length.
std::vector<int> blockOrigins(int lo, int hi, int block, int *size);

// How the template's answer and the colour merit are fused (chooseFused), with the adaptive
// weight: per frame each cue counts by how clearly it picks a place, p_t and p_c its peak above
// its mean over the search area, w' = w p_t / (w p_t + (1 - w) p_c). The template's mean is over
// every displacement; the colour's over the lattice of block origins (every displacement when
// block = 1), so that a search that skips displacements knows it exactly.
struct Fusion {
    const std::vector<float> *templ = nullptr; // at every displacement; null: colour only
    double weight = 0.7;
    bool adaptive = true;
    double selfMerit = 1.0;
    double colorFloor = 0.5;
    int block = 8;
};
struct FusedResult {
    FusedChoice choice;
    double weight = 0.0; // the frame's weight (adaptive or not)
};
// The reference: over a full merit map (not empty).
FusedResult fuseFull(const MeritMap &merits, const Fusion &fusion);

// The same result without evaluating most displacements (exact branch and bound, after
// Lampert et al.'s efficient subwindow search). The area is cut into blocks of fusion.block x
// fusion.block displacements; the union of a block's windows holds at least as many pixels of
// every colour as any of its windows, so its merit (eq. 15 over the union's histogram) bounds
// every merit in the block from above. One scan over the block origins gives each block's bound
// and the exact merit at its origin; blocks are then opened (every merit evaluated) best bound
// first, first until no block can hold a larger colour merit (the floor and p_c need the
// maximum), then until no block's bound on the fused score reaches the best score found.
// Returns fuseFull's result exactly; *partial receives the merits evaluated (known set).
// Preconditions (validateParams ensures them for the tracker): fusion.weight in 0..1 and
// fusion.selfMerit > 0, so that the score grows with both cues and the bound holds.
struct PruneStats {
    long long blocks = 0; // blocks of the area
    long long opened = 0; // blocks whose merits were all evaluated
};
// With a pool, the block stage runs in bands across it, and `alongside` (if set) runs there too,
// beside the bands; it returns before the template's answer (fusion.templ) is first read, so
// `alongside` may compute it. Without a pool `alongside` runs first.
FusedResult fusePruned(const IndexMap &map, const Box &box, int radius, const Box &bounds,
    const Histogram &target, const std::vector<std::int64_t> &weights, const Fusion &fusion,
    MeritMap *partial, PruneStats *stats = nullptr, ThreadPool *pool = nullptr,
    const std::function<void()> &alongside = {});

// The merit of windows of one size at many positions (the particle filter's measurements).
// One window travels from position to position in the given order; each move either slides
// it (|dx| h + |dy| w pixel updates, one line in and one out at a time) or rebuilds its
// histogram (w h updates), whichever touches fewer pixels. Every window must lie inside
// map.region(). The result equals meritFixed of each window's histogram exactly.
struct WindowPosition {
    int x, y; // top-left corner in image coordinates
};
struct WindowCost {
    long long pixelUpdates = 0; // what the travelling window did
    long long rebuildUpdates = 0; // what rebuilding every window from nothing would do
};
std::vector<std::int64_t> evaluateWindows(const IndexMap &map, int width, int height,
    const std::vector<WindowPosition> &positions, const Histogram &target,
    const std::vector<std::int64_t> &weights, WindowCost *cost = nullptr);

} // namespace cht
