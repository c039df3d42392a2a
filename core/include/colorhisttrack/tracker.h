// SPDX-License-Identifier: LGPL-2.1-or-later
// The tracker: init(image, box) learns the colour fingerprint, update(image) finds the target.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "colorhisttrack/correlation.h"
#include "colorhisttrack/histogram.h"
#include "colorhisttrack/image.h"
#include "colorhisttrack/params.h"
#include "colorhisttrack/quantize.h"
#include "colorhisttrack/scale.h"
#include "colorhisttrack/search.h"
#include "colorhisttrack/types.h"
#include "colorhisttrack/weights.h"

namespace cht
{

class ThreadPool;

enum class TargetState { Tracking, Lost };
// What changed in this frame. Dropped: MultiTracker removed the target (TargetReport says why).
enum class TargetEvent { None, Lost, Reacquired, Dropped };

const char *targetStateName(TargetState state);

// How far from its last confident centre a target lost `frames` frames after its last
// confident one may be regained, in pixels: motionBound * meanSide + frames * (meanSide / 50 +
// drift + step) (TrackerParams::motionBound; meanSide = sqrt(w * h); drift, the length of its
// smoothed velocity then, and step, the smoothed length of its moves then, in pixels per
// frame: it may have gone on as its velocity said and strayed by a step a frame in any
// direction, or turned back).
double regainReach(double motionBound, double meanSide, int frames, double drift, double step);

// The learned model of one target: H_T and the weighting vector w of the last frame.
struct ColorModel {
    Histogram target; // H_T
    Histogram background; // H_B
    // w; shared and immutable, so that a consumer (the fingerprint meta) can hold a frame's
    // weights without copying them while the tracker learns the next.
    std::shared_ptr<const std::vector<double>> weights;
    std::vector<std::int64_t> weightsFixed;
    std::int64_t selfMerit = 0; // sum_i w(i) H_T(i): the merit of the model against itself
    int colorBits = 0;
    int channels = 0;
    ColorSpace colorSpace = ColorSpace::RGB;
};

struct TrackResult {
    Box box;
    int dx = 0;
    int dy = 0;
    // Merit h of the chosen window (eq. 15), in pixels weighted by w.
    double merit = 0.0;
    // h divided by the model's merit against itself: 1 = looks exactly like the model.
    double colorConfidence = 0.0;
    // The correlation filter's response at the chosen position (template cue; 0 when off).
    double templateResponse = 0.0;
    // The template's share in this frame's fused score (0 when off).
    double templateWeight = 0.0;
    // The fused score over its running typical value, clamped to 0..1: what the lost and
    // reacquire thresholds compare.
    double confidence = 0.0;
    TargetState state = TargetState::Tracking;
    TargetEvent event = TargetEvent::None;
    int lostFrames = 0; // frames spent lost so far (0 while tracking)
    int radius = 0; // the search radius used for this frame
    // The local search (LocalSearchParams) chose this frame's place; widened: it was tried and
    // its best lay on its edge, so the search of radius m decided.
    bool localSearch = false;
    bool widened = false;
    // Lost after leaving through the frame's border (TrackerParams::borderExit): it is regained
    // only at the border.
    bool outOfView = false;
    // This frame's exit test found the target gone through the frame's edge (event Lost).
    bool leftView = false;
    // The cues' choice was refused as out of reach or on a distractor (TrackerParams::
    // motionBound): not followed while tracking, not regained while lost.
    bool outOfReach = false;
};

class ParticleFilter;

class Tracker
{
public:
    explicit Tracker(const TrackerParams &params = {});
    ~Tracker();
    Tracker(Tracker &&) noexcept;
    Tracker &operator=(Tracker &&) noexcept;

    const TrackerParams &params() const { return params_; }
    // Changes parameters that need no relearning (see paramsNeedRelearn); others take effect
    // at the next init().
    void setParams(const TrackerParams &params);

    // Learns the model from `box` in `image`. A box partly outside the image is clipped to it;
    // one wholly outside, or empty, is refused.
    Status init(const ImageView &image, const Box &box);
    // Finds the target in the next frame (same format and size as init's) and relearns the model
    // there.
    Status update(const ImageView &image, TrackResult *result);

    // Loses the target now, as a run of low frames would: the box goes back to where it was
    // last seen confidently and the next update() searches for a lost target (the
    // MultiTracker's exclusion, when another target holds the same place). No-op when lost.
    void markLost();

    bool initialized() const { return initialized_; }
    const Box &box() const { return box_; }
    TargetState state() const { return state_; }
    // Pixel updates the particle filter's measurements made, and what rebuilding every
    // particle's histogram would have made (method = Particle).
    const WindowCost &particleCost() const { return particleCost_; }
    // What the pruned search skipped (blocks of the areas searched, and those opened), summed.
    const PruneStats &pruneStats() const { return pruneStats_; }
    // Whether the last update used the particle filter (method = Particle, or Auto's choice).
    bool usedParticles() const { return usedParticles_; }
    int lostFrames() const { return lostFrames_; }
    const ColorModel &model() const { return model_; }
    // A pool the exhaustive search may split one target's displacement area across (the
    // MultiTracker lends its own when it tracks fewer targets than it has threads); nullptr =
    // the calling thread alone. The result is the same either way.
    void setSearchPool(ThreadPool *pool) { searchPool_ = pool; }
    // A colour-index map of the whole frame that the next update() may read instead of
    // quantising its own regions (the MultiTracker makes one per frame for many targets); used
    // only where it was made from this frame with this tracker's format, k and colour space, so
    // the result is the same. nullptr = quantise alone.
    void setFrameMap(const FrameIndexMap *map) { frameMap_ = map; }

private:
    // One frame, in the order update() runs it: where to search, the cues' choice there, its
    // confidence, the decision (lose, regain, hold; while tracking the scale step, the borders
    // and the typical score), and learning.
    struct SearchPlan {
        Box box; // the displacement area is `radius` around this box
        int radius = 0;
    };
    // The chosen move of the box and each cue's value there.
    struct Cues {
        int dx = 0, dy = 0;
        std::int64_t merit = 0; // fixed point
        double templateValue = 0.0;
        // The colour merit where the velocity predicts the box; -1: not measured (motionBound
        // off, the particle filter, or outside the search area).
        std::int64_t predictedMerit = -1;
    };
    // Around the box with radius m; while lost, the lost search (last seen place or a wide
    // coarse sweep, in turn). Sets out->radius.
    SearchPlan searchPlan(const ImageView &image, TrackResult *out);
    // The particle filter's or the (local) exhaustive search's choice, the colour merit fused
    // with the template. Sets out's radius, localSearch, widened and templateWeight.
    Cues locate(const ImageView &image, const SearchPlan &plan, bool templateOn, TrackResult *out);
    // The cues' values in out and the fused confidence against their typical values.
    void judge(const Cues &cues, bool templateOn, TrackResult *out) const;
    // Lost: regain at the cues' choice, or stay lost. Returns whether this frame learns.
    bool decideWhileLost(const Cues &cues, const Box &bounds, TrackResult *out);
    // Tracking: follow the cues; lose after lostAfterFrames low frames, else the scale step,
    // the borders and the typical score. Returns whether this frame learns.
    bool decideWhileTracking(
        const ImageView &image, const Cues &cues, bool templateOn, TrackResult *out);
    // The scale estimate at the new place, and the change when the size limits and the colours
    // allow it.
    void stepScale(const ImageView &image);
    // Section 5's border adjustment of the new box.
    void adaptBordersTo(const ImageView &image);
    // The running typical template response and colour confidence follow a tracked frame.
    void followTypical(const TrackResult &out);
    // The model's merit against itself (1 when it has none), the colour confidence's yardstick.
    double selfMerit() const;

    // Reach (TrackerParams::motionBound), between judge and the decision while tracking: a
    // choice farther from the predicted move than the bound, while the colour merit at the
    // predicted place (measured) is below reacquireThreshold of its typical value, is not
    // followed (the box moves as predicted, confidence 0) and, when it looked like the target,
    // is noted as a distractor.
    void gateMotion(Cues *cues, TrackResult *out);
    // Whether a lost target may be regained with its centre at (x, y): its last confident
    // place moved on by the velocity it had there, within a reach that grows with the frames
    // since then.
    bool withinReach(double x, double y) const;
    // Colour and template each at least lostThreshold of their typical value (neither cue says
    // on its own that this is not the target).
    bool cuesAgree(const TrackResult &out, bool templateOn) const;
    // Whether (x, y) lies on the distractor's track (its last place moved on by its velocity).
    bool onDistractor(double x, double y) const;
    // The distractor seen at (x, y) this frame: its track goes on, or starts there.
    void seeDistractor(double x, double y);
    double meanSide() const;

    void learn(const ImageView &image, double colorRate, double templateRate);
    // learn's two parts (independent of each other).
    void learnColors(const ImageView &image, double colorRate);
    void learnTemplate(const ImageView &image, double templateRate);
    PatchGeometry patchAt(double centerX, double centerY, double scale) const;
    void setBoxFromState(const Box &bounds);
    // The best window of a coarse colour search of `radius` around the box, every step-th pixel.
    Box coarseCandidate(const ImageView &image, int radius, int step);
    // The best place in the displacement area of `radius` around `searchBox` (scratch_ must
    // cover it): the exhaustive merit map fused with the template's answer. dx, dy relative to
    // searchBox; onEdge: the choice lies on the area's edge where the frame did not cut it.
    struct AreaChoice {
        int dx = 0, dy = 0;
        std::int64_t merit = 0;
        double templateValue = 0.0;
        double weight = 0.0; // the template's share this frame
        bool onEdge = false;
        std::int64_t predictedMerit = -1; // the colour merit at `predicted`, -1 outside the area
    };
    // predicted: the displacement of searchBox whose colour merit is wanted too.
    AreaChoice searchArea(const ImageView &image, const IndexMap &map, const Box &searchBox,
        int radius, bool templateOn, double self, int predictedDx, int predictedDy);
    // The colour indices of `region`: the shared frame map where it covers them, else
    // quantised into `scratch`.
    const IndexMap &indexMap(const ImageView &image, const Box &region, IndexMap *scratch);
    // The local search's box (the predicted place) and radius; false when this frame searches
    // radius m around the box (off, no motion seen yet, the last frame unsure, or fast).
    bool localSearchArea(Box *area, int *radius) const;
    // Whether `b` lies within borderExit of its shorter side of the frame's edge.
    bool atBorder(const Box &b) const;
    // The exit test (borderExit > 0), on each tracked frame after the box is placed: true once
    // a box held at the frame's edge, which arrived there moving out of it at speed u, has
    // been there for as many frames as u needs to carry half the box past the edge.
    bool leavesView(const Box &bounds);
    // Whether the colours agree with resizing the box by `factor` about its centre.
    bool colorAgreesWithScale(const ImageView &image, double factor);

    TrackerParams params_;
    bool initialized_ = false;
    Box box_;
    PixelFormat format_ = PixelFormat::RGB;
    int width_ = 0;
    int height_ = 0;
    std::unique_ptr<ColorQuantizer> quantizer_;
    ColorModel model_;
    IndexMap scratch_;
    IndexMap scaleScratch_;
    ThreadPool *searchPool_ = nullptr;
    const FrameIndexMap *frameMap_ = nullptr;
    MeritMap merits_; // the exhaustive search's, kept to reuse its storage
    // The template's response over its patch and the displacements in cells (storage kept).
    std::vector<float> response_;
    std::vector<double> cellsU_, cellsV_;
    std::vector<float> templ_; // the template's answer at each displacement, likewise
    TargetState state_ = TargetState::Tracking;
    int lowFrames_ = 0;
    int lostFrames_ = 0;
    std::unique_ptr<ParticleFilter> particles_;
    double adaptDensity_ = 0.0;
    // Blended colour model: H_T / |T| and H_B / |B|.
    std::vector<double> targetShare_, backgroundShare_;
    // Target state in floating point: centre and size.
    double centerX_ = 0, centerY_ = 0, sizeW_ = 0, sizeH_ = 0;
    double lastGoodX_ = 0, lastGoodY_ = 0; // centre at the last frame above the lost threshold
    double frameStartGoodX_ = 0, frameStartGoodY_ = 0; // the same before this frame's update
    int frameStartLostFrames_ = 0; // lostFrames_ before this frame's update (0: tracking)
    CorrelationFilter filter_;
    int gridW_ = 0, gridH_ = 0;
    double patchW_ = 0, patchH_ = 0; // patch size at scale 1 (the init box's)
    double scale_ = 1.0; // current size over the init size, for the patch
    ScaleEstimator scaleEstimator_;
    // Running typical template response and colour confidence of the tracked frames.
    double typicalTemplate_ = 0.0, typicalColor_ = 1.0;
    int typicalCount_ = 0; // frames averaged into them so far
    // This frame's features at the new place and size, when the scale step computed them.
    PatchFeatures stayPatch_;

    // Smoothed velocity (pixels per frame) and frames observed, for method = Auto.
    double velocityX_ = 0.0, velocityY_ = 0.0;
    double lastConfidence_ = 1.0; // the last update's confidence
    bool outOfView_ = false; // lost after leaving through the border (borderExit)
    struct Edge {
        int side = -1; // the frame edge the box is held at: left, right, top, bottom; -1 none
        double speed = 0.0; // its outward speed when it arrived, pixels per frame
        double travel = 0.0; // how far that speed has carried it past the edge since
    };
    Edge edge_;
    // Reach (motionBound): the smoothed length of the frames' moves (an erratic target's
    // velocity averages out, its step length does not), the velocity's length and the step's
    // at the last confident frame, the frames since it, and a look-alike seen out of reach while
    // the target was missing.
    double step_ = 0.0, goodDrift_ = 0.0, goodStep_ = 0.0;
    int framesSinceGood_ = 0;
    long frameIndex_ = 0; // updates since init
    struct Distractor {
        bool valid = false;
        double x = 0, y = 0; // centre when last seen
        double vx = 0, vy = 0; // its velocity, pixels per frame
        long frame = 0; // frameIndex_ when last seen
    };
    Distractor distractor_;
    int motionFrames_ = 0;
    bool usedParticles_ = false;
    WindowCost particleCost_;
    PruneStats pruneStats_;
};

} // namespace cht
