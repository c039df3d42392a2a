// SPDX-License-Identifier: LGPL-2.1-or-later
// Every tracking parameter in one place: the structs with their defaults, their validation, and
// an equality that cannot forget a field.
#pragma once

#include <cstdint>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "colorhisttrack/image.h"
#include "colorhisttrack/quantize.h"
#include "colorhisttrack/types.h"

namespace cht
{

// Adding a parameter: one field (with its default) in a struct below, the same name in that
// struct's tie() (the static_assert after the struct refuses to build otherwise), a check in
// params.cpp's table if some values are invalid, and one row in the element's property table
// (gst/chtproperties.cpp). A new nested struct gets its own tie() and CHT_TIED_EQUALITY line
// before the struct that holds it. Members are plain values or std::array (a C array would be
// counted element by element).

namespace detail
{
// Counts the members of an aggregate: the largest N for which T{any x N} compiles. An `Any`
// converts to every member type, so no brace elision happens and nested structs count as one.
struct Any {
    template <typename T> operator T() const;
};
template <typename T, typename... A>
constexpr auto canBrace(int) -> decltype(void(T{std::declval<A>()...}), true)
{
    return true;
}
template <typename T, typename... A> constexpr bool canBrace(long)
{
    return false;
}
template <typename T, typename... A> constexpr std::size_t countFrom()
{
    if constexpr (canBrace<T, A..., Any>(0))
        return countFrom<T, A..., Any>();
    else
        return sizeof...(A);
}
} // namespace detail

// How many data members the aggregate T has.
template <typename T> constexpr std::size_t fieldCount()
{
    return detail::countFrom<T>();
}

// True when T's tie() names every one of its data members.
template <typename T> constexpr bool tiesEveryField()
{
    return std::tuple_size_v<decltype(std::declval<const T &>().tie())> == fieldCount<T>();
}

// Equality through tie(), for every struct below.
#define CHT_TIED_EQUALITY(T)                                                                       \
    inline bool operator==(const T &a, const T &b)                                                 \
    {                                                                                              \
        return a.tie() == b.tie();                                                                 \
    }                                                                                              \
    inline bool operator!=(const T &a, const T &b)                                                 \
    {                                                                                              \
        return !(a == b);                                                                          \
    }                                                                                              \
    static_assert(tiesEveryField<T>(), #T "::tie() must name every field of " #T)

enum class SearchMethod {
    Exhaustive, // every displacement in {-m..m}^2 (section 4)
    Particle, // a particle filter over the displacement (section 6)
    // The particle filter while the target moves slowly and smoothly, the exhaustive search
    // otherwise (the switch the paper makes by hand, section 7).
    Auto,
};

// The colour weighting vector's parameters (eqs. 8, 9 and 13).
struct WeightParams {
    double wMax = 20.0; // w_max of eqs. 8 and 9
    double gaussSigma = 1.0; // sigma of gauss(v) = exp(-v^2 / (2 sigma^2)), eq. 13

    auto tie() const { return std::tie(wMax, gaussSigma); }
};
CHT_TIED_EQUALITY(WeightParams);

struct ParticleParams {
    int count = 200; // particles per frame
    double motionNoise = 4.0; // standard deviation of the position noise, pixels per frame
    double velocityNoise = 1.0; // standard deviation of the velocity noise, pixels per frame
    // Exponent applied to each particle's merit, relative to the best, before normalising:
    // 1 is the paper's plain normalisation; larger values sharpen the density so that the
    // expectation is not pulled towards the particle cloud's centre by half-overlapping
    // windows (docs/algorithm.md, section 6).
    double sharpness = 50.0;
    // method = Auto: the particle filter is used while the target's smoothed speed stays below
    // this, pixels per frame (chosen on the benchmark, docs/benchmarks.md).
    double autoMaxSpeed = 4.0;
    std::uint32_t seed = 1; // the filter's random stream; same seed, same result

    auto tie() const
    {
        return std::tie(count, motionNoise, velocityNoise, sharpness, autoMaxSpeed, seed);
    }
};
CHT_TIED_EQUALITY(ParticleParams);

// Border adjustment for shape and size (section 5), off by default.
struct AdaptParams {
    bool enabled = false;
    double weightThreshold = 1.0; // a pixel is significant when w(its colour) >= this
    int maxStep = 2; // largest move of one border per frame, pixels
    int minSize = 8; // smallest width or height, pixels

    auto tie() const { return std::tie(enabled, weightThreshold, maxStep, minSize); }
};
CHT_TIED_EQUALITY(AdaptParams);

// The template cue's correlation filter.
struct CorrelationParams {
    double lambda = 1e-3; // regularisation of the filter's denominator
    // Standard deviation of the desired Gaussian response, as a fraction of sqrt(target area)
    // in cells.
    double sigmaFactor = 0.1;

    auto tie() const { return std::tie(lambda, sigmaFactor); }
};
CHT_TIED_EQUALITY(CorrelationParams);

// The template cue (not in the paper, which allows one where colour alone cannot separate target
// and ring): a correlation filter on gradient-orientation and grey features, fused with the
// colour merit as Staple does (docs/algorithm.md, "Template cue").
struct TemplateParams {
    bool enabled = true;
    // Share of the correlation response in the fused score; the colour confidence gets the rest.
    // 0.7 is Staple's merge factor (0.3 for colour).
    double weight = 0.7;
    double learningRate = 0.01; // blend of the filter per frame (Staple's learning_rate_cf)
    int cell = 4; // pixels of the resampled patch per feature cell
    // Context: the patch is the target grown by padding * (w + h) / 2 in each dimension.
    double padding = 1.0;
    // The resampled patch's area in pixels (the grid is the nearest power of two to it per axis).
    int patchArea = 128 * 128;
    // Largest resampling factor of the padded box to that area: a small target is not blown up
    // past this many times its size per axis (its grid is smaller and cheaper instead); 0 = no
    // limit.
    double maxUpsample = 0.0;
    CorrelationParams filter;
    // Per frame, each cue's share follows how clearly it picks a place (its peak above its mean
    // over the search area); `weight` is the share at equal clarity.
    bool adaptiveWeight = true;
    // Colour floor: no place whose colour merit is below this share of the best merit in the
    // search area is chosen, whatever the template says there (0 = off).
    double colorFloor = 0.5;

    auto tie() const
    {
        return std::tie(enabled, weight, learningRate, cell, padding, patchArea, maxUpsample,
            filter, adaptiveWeight, colorFloor);
    }
};
CHT_TIED_EQUALITY(TemplateParams);

// Scale: the template's response at a few scales of the patch around the new position, the best
// one (DSST/SAMF's scale pyramid, here three steps) gives the new size.
struct ScaleParams {
    bool enabled = true;
    double step = 1.03; // ratio between neighbouring scales
    double penalty = 0.98; // a scale change must beat staying by this factor
    int minSize = 6; // smallest width or height, pixels
    // The colours must agree with a change: over the ring a larger box adds, the mean share of
    // the object, P(object | colour) = p_T / (p_T + p_B) from the model's normalised H_T and
    // H_B, is at least colorCheck; over the ring a smaller box drops, at most colorCheck. A
    // change the colours refuse is still made when the template prefers it by the penalty
    // twice over (response * penalty^2 above staying's). 0 = the template decides alone.
    double colorCheck = 0.5;
    // Frames between scale estimates while the size holds: after an estimate that kept the size
    // the next interval - 1 frames try no other scale (a change is estimated again the next
    // frame). 1 = every frame.
    int interval = 1;

    auto tie() const { return std::tie(enabled, step, penalty, minSize, colorCheck, interval); }
};
CHT_TIED_EQUALITY(ScaleParams);

// The local search (not in the paper): while the target is tracked confidently, the exhaustive
// search is centred on the place its smoothed velocity predicts, with a radius sized by that
// speed, instead of radius m around the last box. It widens to the paper's search (radius m
// around the last box) in the same frame when the best window lies on the local area's edge
// (the merit still rises outwards), and in the next frame after one below widenBelow.
struct LocalSearchParams {
    int radius = 0; // smallest local radius, pixels; 0 = off (always radius m)
    double speedFactor = 1.0; // the radius grows by this times the smoothed speed (px / frame)
    double widenBelow = 0.6; // a frame's confidence under this: the next one searches radius m
    auto tie() const { return std::tie(radius, speedFactor, widenBelow); }
};
CHT_TIED_EQUALITY(LocalSearchParams);

struct TrackerParams {
    int colorBits = 4; // k (eq. 3)
    ColorSpace colorSpace = ColorSpace::RGB;
    int searchRadius = 50; // m (eq. 16)
    // Branch and bound over the displacements (exact, fusePruned in search.h): blocks of
    // searchBlock x searchBlock displacements, each bounded by its union window's merit. The
    // adaptive weight's colour mean is taken over the blocks' origins; 1 = over every
    // displacement (the definition before 2026-12-20), and no pruning.
    int searchBlock = 8;
    // false: every displacement's merit is evaluated (the reference that the pruned search
    // equals exactly; the same boxes, slower).
    bool pruneSearch = true;
    LocalSearchParams local; // a smaller search around the predicted place while tracking
    int backgroundBorder = -1; // b (eq. 6); negative: b = m, as the paper suggests
    WeightParams weights; // w_max and gauss sigma
    SearchMethod method = SearchMethod::Exhaustive;
    ParticleParams particle;
    AdaptParams adapt;
    TemplateParams templateCue;
    ScaleParams scale;

    // Model update (not in the paper, which relearns H_T and H_B from each frame): the colour
    // histograms are blended over time, p <- (1 - rate) p + rate p_frame; 1 = the paper.
    double colorLearningRate = 0.04; // Staple's learning_rate_pwp
    // Learning gate: frames whose confidence is below learnThreshold teach nothing; 0 = off.
    double learnThreshold = 0.0;
    // Losing and regaining (not in the paper). The confidence is the frame's fused score over
    // its running typical value. After lostAfterFrames frames in a row below lostThreshold the
    // target is lost: it is put back where it was last seen, its model stays frozen, and the
    // search alternates between the last seen place (radius m) and an area that doubles each
    // frame up to the whole frame, searched coarsely at about the same cost, until a window
    // reaches reacquireThreshold. lostThreshold = 0 turns this off. lostThreshold must not
    // exceed reacquireThreshold.
    double lostThreshold = 0.35;
    int lostAfterFrames = 2;
    double reacquireThreshold = 0.5;
    // Leaving the view: a target lost while its last confident box lay within this share of its
    // shorter side of the frame's edge left through that edge; it is regained only by a window
    // that touches an edge the same way (an object comes back into view through the border, and
    // a look-alike inside the frame does not take its id). It also turns on the exit test: a box
    // held at the frame's edge is lost as out of view once the speed it arrived with would have
    // carried it its whole depth past the edge (Tracker::leavesView), however sure the cues are.
    // 0 = off.
    double borderExit = 0.25;
    // Reach (issue 19): how far, in the box's mean side sqrt(w * h), a frame's move may differ
    // from the move the target's velocity predicts. A farther choice is not followed (the frame
    // counts as unsure, confidence 0: the target vanished and something else looks like it);
    // a lost target is regained only within reach of where it can be (around its last
    // confident place, the reach growing with the frames lost and its speed, regainReach), only
    // where the colour is there (a fifth of its typical value) and the template reaches
    // lostThreshold of its typical value, and never on a look-alike seen out of reach while it
    // was missing (followed as a distractor). 0 = off. 0.7 was chosen on the tune half of the
    // shared set and the generated scenes, and checked on all four decode paths and the
    // held-out half (docs/benchmarks.md, "Reach").
    double motionBound = 0.7;
    // Dropping (MultiTracker): a target lost for more than this many frames in a row is
    // removed; 0 = never.
    int maxLostFrames = 0;
    // Exclusion (MultiTracker): two tracked targets may not claim the same person. When two
    // boxes overlap by at least this IoU, the less confident target is lost (it shows no box
    // and searches as a lost target does); 0 = off. (PETS09-S2L1: IDF1 0.481 -> 0.490, boxes on
    // another person 13.5 % -> 8.6 %, switches 41 -> 26; docs/benchmarks.md.)
    double exclusionIou = 0.5;

    int effectiveBorder() const { return backgroundBorder < 0 ? searchRadius : backgroundBorder; }

    auto tie() const
    {
        return std::tie(colorBits, colorSpace, searchRadius, searchBlock, pruneSearch, local,
            backgroundBorder, weights, method, particle, adapt, templateCue, scale,
            colorLearningRate, learnThreshold, lostThreshold, lostAfterFrames, reacquireThreshold,
            borderExit, motionBound, maxLostFrames, exclusionIou);
    }
};
CHT_TIED_EQUALITY(TrackerParams);

// One invalid setting: which field (the C++ name, e.g. "colorBits" or "lostThreshold") and a
// sentence that names the bad value.
struct ParamProblem {
    std::string field;
    std::string message;
};

// Every problem of `params` for frames of `format`; empty when all values are valid.
std::vector<ParamProblem> checkParams(const TrackerParams &params, PixelFormat format);

// The first problem as a Status (Ok when there is none).
Status validateParams(const TrackerParams &params, PixelFormat format);

// Refuses the bad values alone: every field with a problem is replaced by `fallback`'s value
// (which must itself be valid for `format`, e.g. the last settings applied or the defaults);
// every other setting is kept. Returns the problems found.
std::vector<ParamProblem> repairParams(
    TrackerParams *params, PixelFormat format, const TrackerParams &fallback);

// True when going from `a` to `b` requires the model to be learned again (k, colour space,
// ring width or weight parameters differ); false when only search or loss settings differ.
bool paramsNeedRelearn(const TrackerParams &a, const TrackerParams &b);

} // namespace cht
