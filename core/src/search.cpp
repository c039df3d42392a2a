// SPDX-License-Identifier: LGPL-2.1-or-later
// The figure of merit (eq. 15) and the incremental exhaustive search (section 4).
#include "colorhisttrack/search.h"

#include "colorhisttrack/threadpool.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <tuple>

namespace cht
{

std::int64_t meritFixed(
    const std::vector<std::int64_t> &weights, const Histogram &target, const Histogram &candidate)
{
    std::int64_t sum = 0;
    for (std::size_t i = 0; i < weights.size(); ++i)
        sum += weights[i] * static_cast<std::int64_t>(std::min(target[i], candidate[i]));
    return sum;
}

bool beatsBest(std::int64_t value, int dx, int dy, std::int64_t bestValue, int bestDx, int bestDy)
{
    if (value != bestValue)
        return value > bestValue;
    return std::make_tuple(std::abs(dx) + std::abs(dy), dy, dx)
        < std::make_tuple(std::abs(bestDx) + std::abs(bestDy), bestDy, bestDx);
}

DisplacementRange displacementRange(const Box &box, int radius, const Box &bounds)
{
    return DisplacementRange{
        std::max(-radius, bounds.x - box.x),
        std::min(radius, bounds.x + bounds.width - box.x - box.width),
        std::max(-radius, bounds.y - box.y),
        std::min(radius, bounds.y + bounds.height - box.y - box.height),
    };
}

namespace
{

// The histogram H_X of the moving window and its merit, kept up to date pixel by pixel:
// adding a pixel of colour i raises min(H_T(i), H_X(i)) by one exactly when H_X(i) < H_T(i)
// before, removing lowers it exactly when H_X(i) <= H_T(i) before. Each colour keeps
// room = H_T(i) - H_X(i) next to its weight in one 8-byte slot, so the hot loop touches one
// 32 KiB array for k = 4 (it fits the L1 cache) instead of three.

class SlidingMerit
{
public:
    SlidingMerit(
        const IndexMap &map, const Histogram &target, const std::vector<std::int64_t> &weights)
        : map_(map)
        , store_(acquire())
        , slots_(*store_)
    {
        slots_.resize(target.size());
        for (std::size_t i = 0; i < target.size(); ++i)
            slots_[i]
                = Slot{static_cast<std::int32_t>(target[i]), static_cast<std::int32_t>(weights[i])};
    }
    ~SlidingMerit() { spare().push_back(std::move(store_)); }
    SlidingMerit(const SlidingMerit &) = delete;
    SlidingMerit &operator=(const SlidingMerit &) = delete;
    std::int64_t value() const { return merit_; }

    // The window of width x height at (x, y), built from nothing. A window already placed is
    // emptied by taking its own pixels out again (as many updates as building it), not by
    // resetting every colour's slot: at k = 6 there are 2^18 of them.
    void place(int x, int y, int width, int height)
    {
        if (placed_)
            for (int r = 0; r < height_; ++r)
                along<false>(map_.ptr(x_, y_ + r), 1, width_);
        placed_ = true;
        for (int r = 0; r < height; ++r)
            along<true>(map_.ptr(x, y + r), 1, width);
        x_ = x;
        y_ = y;
        width_ = width;
        height_ = height;
    }
    int x() const { return x_; }
    int y() const { return y_; }
    // Moves the placed window to (x, y): slid one line at a time (the columns, then the rows)
    // or built again, whichever touches fewer pixels. Returns the pixel updates counted for
    // the move (a rebuild counts the window's area).
    long long moveTo(int x, int y)
    {
        const long long area = static_cast<long long>(width_) * height_;
        const long long slideCost = 2LL
            * (std::abs(x - x_) * static_cast<long long>(height_)
                + std::abs(y - y_) * static_cast<long long>(width_));
        if (slideCost >= area) {
            place(x, y, width_, height_);
            return area;
        }
        while (x_ != x)
            stepX(x > x_ ? 1 : -1);
        while (y_ != y)
            stepY(y > y_ ? 1 : -1);
        return slideCost;
    }
    // The line that leaves and the line that enters on one step along x (a column: one pixel
    // right, dir = 1, or left, -1) or y (a row: down or up), each from its first pixel; the
    // window moves.
    struct Line {
        enum Kind { Row, Column } kind;
        int outX, outY, inX, inY, count;
    };
    Line advance(bool alongX, int dir)
    {
        Line l;
        if (alongX) {
            l = Line{Line::Column, dir > 0 ? x_ : x_ + width_ - 1, y_,
                dir > 0 ? x_ + width_ : x_ - 1, y_, height_};
            x_ += dir;
        } else {
            l = Line{Line::Row, x_, dir > 0 ? y_ : y_ + height_ - 1, x_,
                dir > 0 ? y_ + height_ : y_ - 1, width_};
            y_ += dir;
        }
        return l;
    }
    void stepX(int dir) { slide(advance(true, dir)); }
    void stepY(int dir) { slide(advance(false, dir)); }

    // One step of the window: the line `out` leaves and the line `in` enters.
    void slide(const Line &l)
    {
        // The merit and the slots in locals (as members: a load and a store per update).
        Slot *slots = slots_.data();
        std::int64_t merit = merit_;
        pixelsOf(l, [&](std::uint16_t o, std::uint16_t n) {
            merit -= removed(slots[o]);
            merit += added(slots[n]);
        });
        merit_ = merit;
    }
    // The pairs of pixels (leaving, entering) of a step's lines, in order.
    template <class F> void pixelsOf(const Line &l, F f) const
    {
        const std::uint16_t *out = map_.ptr(l.outX, l.outY), *in = map_.ptr(l.inX, l.inY);
        const std::ptrdiff_t step = l.kind == Line::Row ? 1 : map_.stride();
        for (int i = 0; i < l.count; ++i, out += step, in += step)
            f(*out, *in);
    }

    // One step of two windows on one map (each its own histogram, any sizes), both moving
    // the same way; the result is that of stepping each alone.
    friend void stepBoth(SlidingMerit &a, SlidingMerit &b, bool alongX, int dir);

private:
    struct Slot {
        std::int32_t room; // H_T(i) - H_X(i)
        std::int32_t weight; // w(i) in fixed point; w_max <= kMaxWMax keeps it in range
    };
    // What one pixel of the slot's colour entering (leaving) the window adds to (takes from)
    // the merit. Branch-free: whether room was left is data-dependent and mispredicts half the
    // time.
    // (A mask, not ?: : GCC turned one of the selects of stepBoth's loop into a branch.)
    static std::int64_t added(Slot &s)
    {
        const std::int32_t room = s.room;
        s.room = room - 1;
        return static_cast<std::int64_t>(s.weight) & -static_cast<std::int64_t>(room > 0);
    }
    static std::int64_t removed(Slot &s)
    {
        const std::int32_t room = s.room + 1;
        s.room = room;
        return static_cast<std::int64_t>(s.weight) & -static_cast<std::int64_t>(room > 0);
    }

    // Adds (Adding) or removes the `count` pixels from p on, `step` apart.
    template <bool Adding> void along(const std::uint16_t *p, std::ptrdiff_t step, int count)
    {
        Slot *slots = slots_.data();
        std::int64_t merit = merit_;
        for (int i = 0; i < count; ++i, p += step) {
            if (Adding)
                merit += added(slots[*p]);
            else
                merit -= removed(slots[*p]);
        }
        merit_ = merit;
    }

    // The slot arrays (32 KiB at k = 4) are kept per thread and lent to each window, so that the
    // many windows of a frame (several per target) allocate nothing.
    using Store = std::unique_ptr<std::vector<Slot>>;
    static std::vector<Store> &spare()
    {
        static thread_local std::vector<Store> s;
        return s;
    }
    static Store acquire()
    {
        std::vector<Store> &s = spare();
        if (s.empty())
            return std::make_unique<std::vector<Slot>>();
        Store out = std::move(s.back());
        s.pop_back();
        return out;
    }

    const IndexMap &map_;
    Store store_;
    std::vector<Slot> &slots_;
    std::int64_t merit_ = 0;
    int x_ = 0, y_ = 0, width_ = 0, height_ = 0; // the window, once placed
    bool placed_ = false;
};

void stepBoth(SlidingMerit &a, SlidingMerit &b, bool alongX, int dir)
{
    const SlidingMerit::Line la = a.advance(alongX, dir), lb = b.advance(alongX, dir);
    if (&a.map_ != &b.map_) {
        a.slide(la);
        b.slide(lb);
        return;
    }
    // Pixel by pixel, the two windows' updates in one loop: they do not depend on each other,
    // so the processor overlaps them. Where one window's line is longer, its tail is moved alone.
    const int both = std::min(la.count, lb.count);
    const std::ptrdiff_t step = la.kind == SlidingMerit::Line::Row ? 1 : a.map_.stride();
    const std::uint16_t *ao = a.map_.ptr(la.outX, la.outY), *ai = a.map_.ptr(la.inX, la.inY);
    const std::uint16_t *bo = a.map_.ptr(lb.outX, lb.outY), *bi = a.map_.ptr(lb.inX, lb.inY);
    // The merits and slot arrays in locals: as members they were loaded and stored on every
    // update (a and b might have been one window as far as the compiler knew).
    SlidingMerit::Slot *sa = a.slots_.data(), *sb = b.slots_.data();
    std::int64_t ma = a.merit_, mb = b.merit_;
    for (int i = 0; i < both; ++i, ao += step, ai += step, bo += step, bi += step) {
        ma -= SlidingMerit::removed(sa[*ao]);
        ma += SlidingMerit::added(sa[*ai]);
        mb -= SlidingMerit::removed(sb[*bo]);
        mb += SlidingMerit::added(sb[*bi]);
    }
    for (int i = both; i < la.count; ++i, ao += step, ai += step) {
        ma -= SlidingMerit::removed(sa[*ao]);
        ma += SlidingMerit::added(sa[*ai]);
    }
    for (int i = both; i < lb.count; ++i, bo += step, bi += step) {
        mb -= SlidingMerit::removed(sb[*bo]);
        mb += SlidingMerit::added(sb[*bi]);
    }
    a.merit_ = ma;
    b.merit_ = mb;
}

// Moves two placed windows by the same offset (dx, dy), line by line side by side.
void moveBoth(SlidingMerit &a, SlidingMerit &b, int dx, int dy)
{
    for (; dx != 0; dx -= dx > 0 ? 1 : -1)
        stepBoth(a, b, true, dx > 0 ? 1 : -1);
    for (; dy != 0; dy -= dy > 0 ? 1 : -1)
        stepBoth(a, b, false, dy > 0 ? 1 : -1);
}

} // namespace

std::vector<std::int64_t> evaluateWindows(const IndexMap &map, int width, int height,
    const std::vector<WindowPosition> &positions, const Histogram &target,
    const std::vector<std::int64_t> &weights, WindowCost *cost)
{
    std::vector<std::int64_t> merits(positions.size(), 0);
    if (positions.empty() || width <= 0 || height <= 0)
        return merits;
    SlidingMerit sliding(map, target, weights);
    const long long area = static_cast<long long>(width) * height;
    long long updates = 0;
    for (std::size_t i = 0; i < positions.size(); ++i) {
        const WindowPosition p = positions[i];
        if (i == 0) {
            sliding.place(p.x, p.y, width, height);
            updates += area;
        } else {
            updates += sliding.moveTo(p.x, p.y);
        }
        merits[i] = sliding.value();
    }
    if (cost) {
        cost->pixelUpdates += updates;
        cost->rebuildUpdates += area * static_cast<long long>(positions.size());
    }
    return merits;
}

namespace
{

// Visits every displacement of the non-empty `range` once, in serpentine order, with the
// window's histogram updated one line in and one line out per step (section 4), and calls
// visit(dx, dy, merit) for each. `sliding` must hold the window of `box` moved by (range.dxMin,
// range.dyMin).
template <class Visit>
void serpentineWith(
    SlidingMerit &sliding, const Box &box, const DisplacementRange &range, Visit visit)
{
    int dx = range.dxMin;
    int dy = range.dyMin;
    visit(dx, dy, sliding.value());

    auto stepX = [&](int dir) {
        sliding.stepX(dir);
        dx += dir;
    };
    auto stepY = [&](int dir) {
        sliding.stepY(dir);
        dy += dir;
    };

    // Most steps run along the inner axis, so the inner axis is the one whose step touches the
    // shorter line: a horizontal step moves a column of box.height pixels.
    const bool innerIsX = box.height <= box.width;
    int dir = 1;
    if (innerIsX) {
        for (;;) {
            while (dir > 0 ? dx < range.dxMax : dx > range.dxMin) {
                stepX(dir);
                visit(dx, dy, sliding.value());
            }
            if (dy == range.dyMax)
                break;
            stepY(1);
            visit(dx, dy, sliding.value());
            dir = -dir;
        }
    } else {
        for (;;) {
            while (dir > 0 ? dy < range.dyMax : dy > range.dyMin) {
                stepY(dir);
                visit(dx, dy, sliding.value());
            }
            if (dx == range.dxMax)
                break;
            stepX(1);
            visit(dx, dy, sliding.value());
            dir = -dir;
        }
    }
}

// serpentineWith with a window of its own. Returns false (visiting nothing) for an empty range.
template <class Visit>
bool serpentineScan(const IndexMap &map, const Box &box, const DisplacementRange &range,
    const Histogram &target, const std::vector<std::int64_t> &weights, Visit visit)
{
    if (range.empty() || box.empty())
        return false;

    SlidingMerit sliding(map, target, weights);
    sliding.place(box.x + range.dxMin, box.y + range.dyMin, box.width, box.height);
    serpentineWith(sliding, box, range, visit);
    return true;
}

// The serpentine of serpentineScan over `range`, split in two parts along its outer axis that
// are scanned side by side (stepBoth): the first part's window (the outer lines [0, first)) and
// the second's ([first, lines)) make the same moves, the first making one more line when the
// count is odd. Visits every displacement of `range` once with its merit (in another order than
// serpentineScan; the merits are the same).
template <class Visit>
bool pairedSerpentineScan(const IndexMap &map, const Box &box, const DisplacementRange &range,
    const Histogram &target, const std::vector<std::int64_t> &weights, Visit visit)
{
    if (range.empty() || box.empty())
        return false;
    const bool innerIsX = box.height <= box.width;
    const int lines = innerIsX ? range.dyMax - range.dyMin + 1 : range.dxMax - range.dxMin + 1;
    if (lines < 4)
        return serpentineScan(map, box, range, target, weights, visit);
    const int second = lines / 2, first = lines - second; // first >= second
    SlidingMerit a(map, target, weights), b(map, target, weights);
    int dx = range.dxMin, dy = range.dyMin; // the first window's displacement
    const int odx = innerIsX ? 0 : first, ody = innerIsX ? first : 0; // the second's, beyond it
    a.place(box.x + dx, box.y + dy, box.width, box.height);
    b.place(box.x + dx + odx, box.y + dy + ody, box.width, box.height);
    auto visitBoth = [&] {
        visit(dx, dy, a.value());
        visit(dx + odx, dy + ody, b.value());
    };
    visitBoth();
    const int innerMin = innerIsX ? range.dxMin : range.dyMin;
    const int innerMax = innerIsX ? range.dxMax : range.dyMax;
    int &inner = innerIsX ? dx : dy;
    int &outer = innerIsX ? dy : dx;
    auto stepAlone = [&](SlidingMerit &w, bool alongX, int dir) {
        if (alongX)
            w.stepX(dir);
        else
            w.stepY(dir);
    };
    int dir = 1;
    for (int line = 0;; ++line) {
        while (dir > 0 ? inner < innerMax : inner > innerMin) {
            stepBoth(a, b, innerIsX, dir);
            inner += dir;
            visitBoth();
        }
        if (line + 1 == first)
            return true; // first == second: both parts done
        dir = -dir;
        if (line + 1 < second) {
            stepBoth(a, b, !innerIsX, 1);
            ++outer;
            visitBoth();
            continue;
        }
        // The first part's extra line, its window alone.
        stepAlone(a, !innerIsX, 1);
        ++outer;
        visit(dx, dy, a.value());
        while (dir > 0 ? inner < innerMax : inner > innerMin) {
            stepAlone(a, innerIsX, dir);
            inner += dir;
            visit(dx, dy, a.value());
        }
        return true;
    }
}

} // namespace

SearchResult exhaustiveSearch(const IndexMap &map, const Box &box, int radius, const Box &bounds,
    const Histogram &target, const std::vector<std::int64_t> &weights)
{
    SearchResult best;
    best.box = box;
    bool first = true;
    // Every displacement is visited once; the tie-break is a total order, so the choice does not
    // depend on the order of the visits.
    const bool any = pairedSerpentineScan(map, box, displacementRange(box, radius, bounds), target,
        weights, [&](int dx, int dy, std::int64_t value) {
            if (first || beatsBest(value, dx, dy, best.merit, best.dx, best.dy)) {
                best.merit = value;
                best.dx = dx;
                best.dy = dy;
                first = false;
            }
        });
    if (any)
        best.box = Box{box.x + best.dx, box.y + best.dy, box.width, box.height};
    return best;
}

MeritMap exhaustiveMeritMap(const IndexMap &map, const Box &box, int radius, const Box &bounds,
    const Histogram &target, const std::vector<std::int64_t> &weights, ThreadPool *pool)
{
    MeritMap out;
    exhaustiveMeritMap(map, box, radius, bounds, target, weights, &out, pool);
    return out;
}

void exhaustiveMeritMap(const IndexMap &map, const Box &box, int radius, const Box &bounds,
    const Histogram &target, const std::vector<std::int64_t> &weights, MeritMap *out,
    ThreadPool *pool)
{
    out->range = displacementRange(box, radius, bounds);
    if (out->range.empty() || box.empty()) {
        out->values.clear();
        out->known.clear();
        return;
    }
    out->values.resize(static_cast<std::size_t>(out->columns()) * out->rows());
    out->known.clear();
    auto scan = [&](const DisplacementRange &part) {
        pairedSerpentineScan(map, box, part, target, weights,
            [&](int dx, int dy, std::int64_t value) { out->at(dx, dy) = value; });
    };
    // Split into bands of rows across the pool: each band starts its own window (one box of
    // updates) and the merits are exact integers, so the map is the same however it is split.
    const int rows = out->rows();
    const unsigned bands = pool ? std::min<unsigned>(pool->size(), static_cast<unsigned>(rows)) : 1;
    if (bands <= 1) {
        scan(out->range);
        return;
    }
    pool->parallelFor(bands, [&](std::size_t b) {
        DisplacementRange part = out->range;
        part.dyMin = out->range.dyMin + static_cast<int>(b * rows / bands);
        part.dyMax = out->range.dyMin + static_cast<int>((b + 1) * rows / bands) - 1;
        scan(part);
    });
}

namespace
{

// The fused score of one displacement (chooseFused's).
double fusedScore(bool fused, double weight, double t, std::int64_t merit, double selfMerit)
{
    const double c = merit / selfMerit;
    return fused ? weight * t + (1.0 - weight) * c : c;
}

// Keeps the better of best and the displacement (dx, dy): the larger score, then beatsBest's
// order. A total order, so the winner does not depend on the order of the visits.
void consider(
    FusedChoice *best, bool *first, int dx, int dy, std::int64_t merit, double t, double score)
{
    if (*first || score > best->score
        || (score == best->score && beatsBest(0, dx, dy, 0, best->dx, best->dy))) {
        *first = false;
        *best = FusedChoice{dx, dy, merit, t, score};
    }
}

std::int64_t floorOf(bool fused, double colorFloor, std::int64_t top)
{
    return fused && colorFloor > 0.0
        ? static_cast<std::int64_t>(std::ceil(colorFloor * static_cast<double>(top)))
        : 0;
}

// The mean of merit / selfMerit over the block origins, row by row (every merit there must be
// known).
double latticeMean(const MeritMap &m, int block, double selfMerit)
{
    int bw = 0, bh = 0;
    const std::vector<int> xs = blockOrigins(m.range.dxMin, m.range.dxMax, block, &bw);
    const std::vector<int> ys = blockOrigins(m.range.dyMin, m.range.dyMax, block, &bh);
    double sum = 0;
    for (int y : ys)
        for (int x : xs)
            sum += m.at(x, y) / selfMerit;
    return sum / static_cast<double>(xs.size() * ys.size());
}

// The adaptive weight from the colour's peak and mean and the template's map.
double clarityWeight(double weight, double cMax, double cMean, const std::vector<float> &templ)
{
    double tMax = -1e300, tSum = 0;
    for (float t : templ) {
        tMax = std::max(tMax, static_cast<double>(t));
        tSum += t;
    }
    const double pc = std::max(cMax - cMean, 0.0);
    const double pt = std::max(tMax - tSum / static_cast<double>(templ.size()), 0.0);
    return pc + pt > 0 ? weight * pt / (weight * pt + (1.0 - weight) * pc) : weight;
}

} // namespace

FusedChoice chooseFused(const MeritMap &merits, const std::vector<float> &templ, double weight,
    double selfMerit, double colorFloor)
{
    const DisplacementRange &r = merits.range;
    const bool fused = !templ.empty();
    const std::int64_t floor
        = floorOf(fused, colorFloor, *std::max_element(merits.values.begin(), merits.values.end()));
    FusedChoice best;
    bool first = true;
    std::size_t i = 0;
    for (int dy = r.dyMin; dy <= r.dyMax; ++dy)
        for (int dx = r.dxMin; dx <= r.dxMax; ++dx, ++i) {
            const std::int64_t merit = merits.values[i];
            if (merit < floor)
                continue;
            const double t = fused ? templ[i] : 0.0;
            consider(
                &best, &first, dx, dy, merit, t, fusedScore(fused, weight, t, merit, selfMerit));
        }
    return best;
}

std::vector<int> blockOrigins(int lo, int hi, int block, int *size)
{
    std::vector<int> origins;
    const int len = hi - lo + 1;
    if (len <= 0) {
        *size = 0;
        return origins;
    }
    const int b = std::clamp(block, 1, len);
    *size = b;
    const int n = (len + b - 1) / b;
    for (int k = 0; k + 1 < n; ++k)
        origins.push_back(lo + k * b);
    origins.push_back(hi - b + 1);
    return origins;
}

FusedResult fuseFull(const MeritMap &merits, const Fusion &fusion)
{
    FusedResult out;
    out.weight = fusion.weight;
    const bool fused = fusion.templ && !fusion.templ->empty();
    if (fused && fusion.adaptive) {
        const std::int64_t top = *std::max_element(merits.values.begin(), merits.values.end());
        out.weight = clarityWeight(fusion.weight, top / fusion.selfMerit,
            latticeMean(merits, fusion.block, fusion.selfMerit), *fusion.templ);
    }
    static const std::vector<float> colorOnly;
    out.choice = chooseFused(
        merits, fused ? *fusion.templ : colorOnly, out.weight, fusion.selfMerit, fusion.colorFloor);
    return out;
}

FusedResult fusePruned(const IndexMap &map, const Box &box, int radius, const Box &bounds,
    const Histogram &target, const std::vector<std::int64_t> &weights, const Fusion &fusion,
    MeritMap *partial, PruneStats *stats, ThreadPool *pool, const std::function<void()> &alongside)
{
    MeritMap &pm = *partial;
    pm.range = displacementRange(box, radius, bounds);
    FusedResult out;
    out.weight = fusion.weight;
    if (alongside && !pool)
        alongside();
    if (pm.range.empty() || box.empty()) {
        if (alongside && pool)
            alongside();
        pm.values.clear();
        pm.known.clear();
        return out;
    }
    const int columns = pm.columns();
    const std::size_t n = static_cast<std::size_t>(columns) * pm.rows();
    pm.values.resize(n);
    pm.known.assign(n, 0);
    auto index = [&](int dx, int dy) {
        return static_cast<std::size_t>(dy - pm.range.dyMin) * columns + (dx - pm.range.dxMin);
    };
    int bw = 0, bh = 0;
    const std::vector<int> xs = blockOrigins(pm.range.dxMin, pm.range.dxMax, fusion.block, &bw);
    const std::vector<int> ys = blockOrigins(pm.range.dyMin, pm.range.dyMax, fusion.block, &bh);
    const int nbx = static_cast<int>(xs.size()), nby = static_cast<int>(ys.size());
    // Scratch per thread: the vectors below keep their storage from call to call.
    struct Scratch {
        std::vector<std::int64_t> bound;
        std::vector<std::uint8_t> opened;
        std::vector<double> key;
        std::vector<std::size_t> order;
    };
    static thread_local Scratch scratch;
    std::vector<std::int64_t> &bound = scratch.bound;
    bound.assign(static_cast<std::size_t>(nbx) * nby, 0);

    // The block stage: the union window (every window of the block at once) and the window at
    // the block's origin travel over the origins together in serpentine order, the inner axis
    // the one whose step moves the shorter lines (as serpentineWith's); bands along the outer
    // axis run in parallel, each with its own windows.
    const bool innerIsX = box.height <= box.width;
    const int outerCount = innerIsX ? nby : nbx, innerCount = innerIsX ? nbx : nby;
    auto stage = [&](int outerFrom, int outerTo) {
        SlidingMerit whole(map, target, weights), corner(map, target, weights);
        bool placed = false;
        for (int o = outerFrom; o < outerTo; ++o)
            for (int step = 0; step < innerCount; ++step) {
                const int in = (o - outerFrom) % 2 == 0 ? step : innerCount - 1 - step;
                const int i = innerIsX ? in : o, j = innerIsX ? o : in;
                const int x = box.x + xs[i], y = box.y + ys[j];
                if (!placed) {
                    whole.place(x, y, box.width + bw - 1, box.height + bh - 1);
                    corner.place(x, y, box.width, box.height);
                    placed = true;
                } else {
                    // At most one block's side along one axis: sliding both side by side.
                    moveBoth(whole, corner, x - corner.x(), y - corner.y());
                }
                bound[static_cast<std::size_t>(j) * nbx + i] = whole.value();
                const std::size_t at = index(xs[i], ys[j]);
                pm.values[at] = corner.value();
                pm.known[at] = 1;
            }
    };
    // Beside another job, one band more than threads: whichever thread ends first takes the
    // next band (the job is item 0, taken first). Each band places its own windows, so more
    // bands cost more (one 70x110 target, 2 threads: 3 bands 1.05 ms a frame, 4 bands 1.11).
    const unsigned wanted = pool ? pool->size() + (alongside ? 1 : 0) : 1;
    const unsigned bands = std::min<unsigned>(wanted, static_cast<unsigned>(outerCount));
    const std::size_t jobs = pool && alongside ? 1 : 0;
    auto band = [&](std::size_t item) {
        if (item < jobs) {
            alongside();
            return;
        }
        const std::size_t b = item - jobs;
        stage(static_cast<int>(b * outerCount / bands),
            static_cast<int>((b + 1) * outerCount / bands));
    };
    if (!pool || bands + jobs <= 1)
        band(0);
    else
        pool->parallelFor(bands + jobs, band);

    // Opening a block: every merit in it, by one window that travels from block to block.
    SlidingMerit probe(map, target, weights);
    bool probePlaced = false;
    std::vector<std::uint8_t> &opened = scratch.opened;
    opened.assign(bound.size(), 0);
    auto open = [&](std::size_t k, auto each) {
        const int ox = xs[k % nbx], oy = ys[k / nbx];
        if (!probePlaced) {
            probe.place(box.x + ox, box.y + oy, box.width, box.height);
            probePlaced = true;
        } else {
            probe.moveTo(box.x + ox, box.y + oy);
        }
        serpentineWith(probe, box, DisplacementRange{ox, ox + bw - 1, oy, oy + bh - 1},
            [&](int dx, int dy, std::int64_t value) {
                const std::size_t at = index(dx, dy);
                pm.values[at] = value;
                pm.known[at] = 1;
                each(dx, dy, value);
            });
        opened[k] = 1;
    };
    // Blocks best bound first (ties by index: any order gives the same result).
    auto byBound = [&](const std::vector<double> &key) -> const std::vector<std::size_t> & {
        std::vector<std::size_t> &order = scratch.order;
        order.resize(key.size());
        for (std::size_t k = 0; k < order.size(); ++k)
            order[k] = k;
        // Ties by index (stable_sort would allocate a buffer).
        std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
            return key[a] > key[b] || (key[a] == key[b] && a < b);
        });
        return order;
    };

    const bool fused = fusion.templ && !fusion.templ->empty();
    std::int64_t top = 0;
    for (std::size_t k = 0; k < bound.size(); ++k)
        top = std::max(top, pm.values[index(xs[k % nbx], ys[k / nbx])]);
    if (fused && (fusion.colorFloor > 0.0 || fusion.adaptive)) {
        // The largest colour merit: no block whose bound is at most the best found holds more.
        std::vector<double> &key = scratch.key;
        key.assign(bound.begin(), bound.end());
        for (std::size_t k : byBound(key)) {
            if (bound[k] <= top)
                break;
            open(k, [&](int, int, std::int64_t value) { top = std::max(top, value); });
        }
    }
    const std::int64_t floor = floorOf(fused, fusion.colorFloor, top);
    if (fused && fusion.adaptive)
        out.weight = clarityWeight(fusion.weight, top / fusion.selfMerit,
            latticeMean(pm, fusion.block, fusion.selfMerit), *fusion.templ);
    const double weight = out.weight;
    auto templAt = [&](std::size_t at) { return fused ? (*fusion.templ)[at] : 0.0; };

    // The best of what is known, then the blocks whose bound on the fused score reaches it.
    FusedChoice best;
    bool first = true;
    auto visit = [&](int dx, int dy, std::int64_t merit) {
        if (merit < floor)
            return;
        const double t = templAt(index(dx, dy));
        consider(
            &best, &first, dx, dy, merit, t, fusedScore(fused, weight, t, merit, fusion.selfMerit));
    };
    for (std::size_t k = 0; k < bound.size(); ++k) {
        const int ox = xs[k % nbx], oy = ys[k / nbx];
        if (!opened[k]) {
            visit(ox, oy, pm.values[index(ox, oy)]);
            continue;
        }
        for (int dy = oy; dy < oy + bh; ++dy)
            for (int dx = ox; dx < ox + bw; ++dx)
                visit(dx, dy, pm.values[index(dx, dy)]);
    }
    std::vector<double> &key = scratch.key;
    key.assign(bound.size(), -1e300);
    for (std::size_t k = 0; k < bound.size(); ++k) {
        if (opened[k] || bound[k] < floor)
            continue; // nothing new there, or nothing that may be chosen
        double tMax = 0.0;
        if (fused) {
            const int ox = xs[k % nbx], oy = ys[k / nbx];
            tMax = -1e300;
            for (int dy = oy; dy < oy + bh; ++dy)
                for (int dx = ox; dx < ox + bw; ++dx)
                    tMax = std::max(tMax, templAt(index(dx, dy)));
        }
        // Every score in the block is at most this: the score grows with t and the merit.
        key[k] = fusedScore(fused, weight, tMax, bound[k], fusion.selfMerit);
    }
    for (std::size_t k : byBound(key)) {
        if (key[k] < best.score)
            break; // (opened blocks and those under the floor sort last)
        open(k, visit);
    }
    out.choice = best;
    if (stats) {
        stats->blocks += static_cast<long long>(bound.size());
        for (std::uint8_t o : opened)
            stats->opened += o;
    }
    return out;
}

} // namespace cht
