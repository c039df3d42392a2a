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

    bool initialized() const { return initialized_; }
    const Box &box() const { return box_; }
    TargetState state() const { return state_; }
    // Pixel updates the particle filter's measurements made, and what rebuilding every
    // particle's histogram would have made (method = Particle).
    const WindowCost &particleCost() const { return particleCost_; }
    // Whether the last update used the particle filter (method = Particle, or Auto's choice).
    bool usedParticles() const { return usedParticles_; }
    int lostFrames() const { return lostFrames_; }
    const ColorModel &model() const { return model_; }
    // A pool the exhaustive search may split one target's displacement area across (the
    // MultiTracker lends its own when it tracks fewer targets than it has threads); nullptr =
    // the calling thread alone. The result is the same either way.
    void setSearchPool(ThreadPool *pool) { searchPool_ = pool; }

private:
    void learn(const ImageView &image, double colorRate, double templateRate);
    PatchGeometry patchAt(double centerX, double centerY, double scale) const;
    void setBoxFromState(const Box &bounds);
    // The best window of a coarse colour search of `radius` around the box, every step-th pixel.
    Box coarseCandidate(const ImageView &image, int radius, int step);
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
    MeritMap merits_; // the exhaustive search's, kept to reuse its storage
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
    CorrelationFilter filter_;
    int gridW_ = 0, gridH_ = 0;
    double patchW_ = 0, patchH_ = 0; // patch size at scale 1 (the init box's)
    double scale_ = 1.0; // current size over the init size, for the patch
    // Running typical template response and colour confidence of the tracked frames.
    double typicalTemplate_ = 0.0, typicalColor_ = 1.0;
    int typicalCount_ = 0; // frames averaged into them so far
    // This frame's features at the new place and size, when the scale step computed them.
    PatchGeometry cachedGeometry_;
    FeatureMap cachedFeatures_;
    CorrelationFilter::Spectra cachedSpectra_; // of cachedFeatures_
    bool haveCachedFeatures_ = false;

    // Smoothed velocity (pixels per frame) and frames observed, for method = Auto.
    double velocityX_ = 0.0, velocityY_ = 0.0;
    int motionFrames_ = 0;
    bool usedParticles_ = false;
    WindowCost particleCost_;
};

} // namespace cht
