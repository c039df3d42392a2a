// SPDX-License-Identifier: LGPL-2.1-or-later
// The single-target tracker: learn the fingerprint, search, relearn.
#include "colorhisttrack/tracker.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "colorhisttrack/adapt.h"
#include "colorhisttrack/features.h"
#include "colorhisttrack/particle.h"
#include "colorhisttrack/scale.h"
#include "colorhisttrack/search.h"
#include "colorhisttrack/threadpool.h"

namespace cht
{

namespace
{
// method = Auto searches exhaustively for this many frames before it trusts its velocity.
constexpr int kAutoWarmUp = 5;
// A distractor (motionBound) not seen for this many frames is forgotten.
constexpr long kDistractorMemory = 30;
// Exit test (borderExit): a box held at the frame's edge has left the view once the speed it
// arrived with would have carried it this share of its depth (its width at a side edge, its
// height at the top or bottom) past the edge.
constexpr double kExitShare = 1.0;
} // namespace

const char *targetStateName(TargetState state)
{
    return state == TargetState::Lost ? "lost" : "tracking";
}

double regainReach(double motionBound, double meanSide, int frames, double drift, double step)
{
    // Centred on the last confident place, not on where the velocity predicts: the target (or
    // the camera) may have turned back (a disc around the prediction missed UAV123_car16_1's car,
    // which came back the other way), and an erratic target's velocity averages out while its
    // steps do not. The bound grows by a fiftieth of the side a frame for what the motion
    // figures miss.
    constexpr double kGrowth = 0.02;
    return motionBound * meanSide + frames * (kGrowth * meanSide + drift + step);
}

Tracker::Tracker(const TrackerParams &params)
    : params_(params)
{
}

void Tracker::setParams(const TrackerParams &params)
{
    // The filter keeps its own copy of the particle parameters: any change starts it afresh.
    if (params.particle != params_.particle || params.method != params_.method)
        particles_.reset();
    params_ = params;
}

Tracker::~Tracker() = default;
Tracker::Tracker(Tracker &&) noexcept = default;
Tracker &Tracker::operator=(Tracker &&) noexcept = default;

Status Tracker::init(const ImageView &image, const Box &box)
{
    initialized_ = false;
    if (Status s = validateImage(image); !s)
        return s;
    if (Status s = validateParams(params_, image.format); !s)
        return s;
    if (box.empty())
        return {StatusCode::EmptyBox,
            "box " + std::to_string(box.width) + "x" + std::to_string(box.height) + " is empty"};
    const Box clipped = intersect(box, image.bounds());
    if (clipped.empty())
        return {StatusCode::BoxOutsideImage,
            "box " + std::to_string(box.x) + "," + std::to_string(box.y) + ","
                + std::to_string(box.width) + "," + std::to_string(box.height)
                + " lies outside the " + std::to_string(image.width) + "x"
                + std::to_string(image.height) + " image"};
    format_ = image.format;
    width_ = image.width;
    height_ = image.height;
    quantizer_ = std::make_unique<ColorQuantizer>(format_, params_.colorBits, params_.colorSpace);
    box_ = clipped;
    centerX_ = box_.x + box_.width / 2.0;
    centerY_ = box_.y + box_.height / 2.0;
    sizeW_ = box_.width;
    sizeH_ = box_.height;
    lastGoodX_ = frameStartGoodX_ = centerX_;
    lastGoodY_ = frameStartGoodY_ = centerY_;
    state_ = TargetState::Tracking;
    lowFrames_ = 0;
    lostFrames_ = 0;
    velocityX_ = velocityY_ = 0.0;
    step_ = goodDrift_ = goodStep_ = 0.0;
    motionFrames_ = 0;
    typicalTemplate_ = 0.0;
    typicalColor_ = 1.0;
    lastConfidence_ = 1.0;
    outOfView_ = false;
    edge_ = Edge{};
    framesSinceGood_ = 0;
    frameIndex_ = 0;
    distractor_ = Distractor();
    scaleEstimator_.reset();
    scale_ = 1.0;
    particles_.reset(); // created at the first particle step
    targetShare_.clear();
    backgroundShare_.clear();

    // The template's grid: the padded box resampled to about patchArea pixels, each axis a power
    // of two number of cells.
    const TemplateParams &tp = params_.templateCue;
    const double pad = tp.padding * (sizeW_ + sizeH_) / 2.0;
    patchW_ = sizeW_ + pad;
    patchH_ = sizeH_ + pad;
    double resample = std::sqrt(tp.patchArea / (patchW_ * patchH_));
    if (tp.maxUpsample > 0.0)
        resample = std::min(resample, tp.maxUpsample);
    gridW_ = nearestPowerOfTwo(patchW_ * resample / tp.cell, 8, 64);
    gridH_ = nearestPowerOfTwo(patchH_ * resample / tp.cell, 8, 64);
    filter_ = CorrelationFilter();
    // The yardstick of the confidence starts at the score of the first box itself (colour
    // confidence 1, the filter's answer to the patch it learned) and follows the tracked frames.
    double selfResponse = 0.0;
    if (tp.enabled) {
        FeatureMap features;
        extractFeatures(image, patchAt(centerX_, centerY_, 1.0), &features);
        filter_.init(features, sizeW_ / patchW_ * gridW_, sizeH_ / patchH_ * gridH_, tp.filter);
        std::vector<float> response;
        filter_.respond(features, &response);
        selfResponse = response[0];
    }
    typicalTemplate_ = selfResponse;
    typicalColor_ = 1.0;
    typicalCount_ = 1;
    learn(image, 1.0, 0.0);
    // The user's box is the yardstick of how densely significant colours fill the object.
    quantizer_->quantize(image, box_, &scratch_);
    adaptDensity_
        = significantDensity(scratch_, box_, *model_.weights, params_.adapt.weightThreshold);
    initialized_ = true;
    return Status::ok();
}

bool Tracker::atBorder(const Box &b) const
{
    if (params_.borderExit <= 0.0)
        return false;
    const int margin = std::max(
        2, static_cast<int>(std::lround(params_.borderExit * std::min(b.width, b.height))));
    return b.x <= margin || b.y <= margin || b.x + b.width >= width_ - margin
        || b.y + b.height >= height_ - margin;
}

bool Tracker::leavesView(const Box &bounds)
{
    if (params_.borderExit <= 0.0)
        return false;
    // The side the box is held at (within a tenth of its depth, at least 2 px, of it: the
    // search cannot follow further, and the box jitters by a pixel or two on the sliver left
    // inside), the one its velocity points out of most when it is at two; -1 for none.
    // Outward speeds per side:
    const double outward[4] = {-velocityX_, velocityX_, -velocityY_, velocityY_};
    const int mx = std::max(2, box_.width / 10), my = std::max(2, box_.height / 10);
    const bool touches[4]
        = {box_.x <= bounds.x + mx, box_.x + box_.width >= bounds.x + bounds.width - mx,
            box_.y <= bounds.y + my, box_.y + box_.height >= bounds.y + bounds.height - my};
    int side = -1;
    for (int k = 0; k < 4; ++k)
        if (touches[k] && (side < 0 || outward[k] > outward[side]))
            side = k;
    if (side < 0) {
        edge_ = Edge{};
        return false;
    }
    if (side != edge_.side) {
        // Arrived: the speed it brought carries it on past the edge, where the box cannot go.
        edge_ = Edge{side, outward[side], 0.0};
    }
    constexpr double kMinExitSpeed = 0.5; // pixels per frame; slower is standing at the edge
    if (edge_.speed < kMinExitSpeed)
        return false;
    edge_.travel += edge_.speed;
    const double depth = side < 2 ? box_.width : box_.height;
    return edge_.travel >= kExitShare * depth;
}

void Tracker::markLost()
{
    if (!initialized_ || state_ == TargetState::Lost)
        return;
    state_ = TargetState::Lost;
    // A target regained this frame and lost again at once goes on counting its lost frames.
    lostFrames_ = frameStartLostFrames_ + 1;
    lowFrames_ = 0;
    outOfView_ = false; // another target holds its place: it is inside the frame
    // Where it was last seen before this frame: this frame's place is the one taken.
    centerX_ = lastGoodX_ = frameStartGoodX_;
    centerY_ = lastGoodY_ = frameStartGoodY_;
    setBoxFromState(Box{0, 0, width_, height_});
    lastConfidence_ = 0.0;
}

PatchGeometry Tracker::patchAt(double centerX, double centerY, double scale) const
{
    PatchGeometry g;
    g.centerX = centerX;
    g.centerY = centerY;
    g.width = patchW_ * scale;
    g.height = patchH_ * scale;
    g.gridWidth = gridW_;
    g.gridHeight = gridH_;
    g.cell = params_.templateCue.cell;
    return g;
}

void Tracker::setBoxFromState(const Box &bounds)
{
    const int w = std::clamp(static_cast<int>(std::lround(sizeW_)), 1, bounds.width);
    const int h = std::clamp(static_cast<int>(std::lround(sizeH_)), 1, bounds.height);
    int x = static_cast<int>(std::lround(centerX_ - w / 2.0));
    int y = static_cast<int>(std::lround(centerY_ - h / 2.0));
    x = std::clamp(x, bounds.x, bounds.x + bounds.width - w);
    y = std::clamp(y, bounds.y, bounds.y + bounds.height - h);
    box_ = Box{x, y, w, h};
}

Box Tracker::coarseCandidate(const ImageView &image, int radius, int step)
{
    // The whole area within `radius` of the box, every step-th pixel and row: the box, its
    // model histogram and the radius shrink by the step, so the cost stays that of an ordinary
    // search of radius radius / step.
    const Box bounds = image.bounds();
    const Box region = intersect(expand(box_, radius), bounds);
    quantizer_->quantizeSubsampled(image, region, step, &scratch_);
    const Box coarseBounds = scratch_.region();
    Box coarse{(box_.x - region.x) / step, (box_.y - region.y) / step,
        std::max(1, box_.width / step), std::max(1, box_.height / step)};
    coarse.width = std::min(coarse.width, coarseBounds.width);
    coarse.height = std::min(coarse.height, coarseBounds.height);
    coarse.x = std::clamp(coarse.x, 0, coarseBounds.width - coarse.width);
    coarse.y = std::clamp(coarse.y, 0, coarseBounds.height - coarse.height);
    const double ratio = static_cast<double>(coarse.area()) / static_cast<double>(box_.area());
    Histogram target(model_.target.size());
    for (std::size_t i = 0; i < target.size(); ++i)
        // Rounded up: a colour of the model keeps at least one coarse pixel, or small boxes
        // at large steps would lose most of their histogram.
        target[i] = static_cast<std::uint32_t>(std::ceil(model_.target[i] * ratio));
    const SearchResult found = exhaustiveSearch(
        scratch_, coarse, radius / step + 1, coarseBounds, target, model_.weightsFixed);
    Box candidate{
        region.x + found.box.x * step, region.y + found.box.y * step, box_.width, box_.height};
    candidate.x = std::clamp(candidate.x, 0, width_ - candidate.width);
    candidate.y = std::clamp(candidate.y, 0, height_ - candidate.height);
    return candidate;
}

bool Tracker::colorAgreesWithScale(const ImageView &image, double factor)
{
    // The template alone lets a box creep outwards over plain background; the colours decide
    // too: the ring a larger box adds must look more like the object than like its ring (mean
    // P(object | colour) at least colorCheck), the ring a smaller box gives up no more so.
    setBoxFromState(image.bounds());
    const Box current = box_;
    const double w = sizeW_ * factor, h = sizeH_ * factor;
    Box changed{static_cast<int>(std::lround(centerX_ - w / 2.0)),
        static_cast<int>(std::lround(centerY_ - h / 2.0)), static_cast<int>(std::lround(w)),
        static_cast<int>(std::lround(h))};
    changed = intersect(changed, image.bounds());
    const Box outer = factor > 1.0 ? changed : current;
    const Box inner = factor > 1.0 ? current : changed;
    if (outer.area() <= inner.area() || inner.empty())
        return false;
    const double share = ringObjectShare(
        indexMap(image, outer, &scaleScratch_), outer, inner, model_.target, model_.background);
    const double r = params_.scale.colorCheck;
    return factor > 1.0 ? share >= r : share <= r;
}

bool Tracker::localSearchArea(Box *area, int *radius) const
{
    const LocalSearchParams &lp = params_.local;
    const int m = params_.searchRadius;
    if (lp.radius <= 0 || motionFrames_ < 1 || lastConfidence_ < lp.widenBelow)
        return false;
    const double speed = std::hypot(velocityX_, velocityY_);
    const double wanted = lp.radius + std::ceil(lp.speedFactor * speed);
    if (wanted >= m)
        return false;
    *radius = static_cast<int>(wanted);
    // The predicted box, kept inside the frame.
    Box b = box_;
    b.x = std::clamp(b.x + static_cast<int>(std::lround(velocityX_)), 0, width_ - b.width);
    b.y = std::clamp(b.y + static_cast<int>(std::lround(velocityY_)), 0, height_ - b.height);
    *area = b;
    return true;
}

const IndexMap &Tracker::indexMap(const ImageView &image, const Box &region, IndexMap *scratch)
{
    if (frameMap_ && frameMap_->covers(image, *quantizer_, intersect(region, image.bounds())))
        return frameMap_->map;
    quantizer_->quantize(image, region, scratch);
    return *scratch;
}

Tracker::AreaChoice Tracker::searchArea(const ImageView &image, const IndexMap &map,
    const Box &searchBox, int radius, bool templateOn, double self, int predictedDx,
    int predictedDy)
{
    AreaChoice found;
    found.weight = params_.templateCue.weight;
    // When the choice lies on a distractor's track (below), every merit is evaluated after all.
    const bool prune = params_.pruneSearch && params_.searchBlock > 1;
    const DisplacementRange r = displacementRange(searchBox, radius, image.bounds());
    if (r.empty() || searchBox.empty()) {
        merits_.range = r;
        merits_.values.clear();
        merits_.known.clear();
        return found;
    }
    if (!prune)
        exhaustiveMeritMap(map, searchBox, radius, image.bounds(), model_.target,
            model_.weightsFixed, &merits_, searchPool_);
    // The template's answer around the patch at the search box's centre, then at every
    // displacement (0 beyond its patch).
    std::vector<float> &templ = templ_;
    auto answerTemplate = [&] {
        std::vector<float> &response = response_;
        // Kept: the scale estimate and the learning read the same patch when the box stays.
        stayPatch_.geometry = patchAt(
            searchBox.x + searchBox.width / 2.0, searchBox.y + searchBox.height / 2.0, scale_);
        extractFeatures(image, stayPatch_.geometry, &stayPatch_.features);
        filter_.transform(stayPatch_.features, &stayPatch_.spectra);
        stayPatch_.valid = true;
        filter_.respond(stayPatch_.spectra, &response);
        const double cellX = gridW_ / (patchW_ * scale_);
        const double cellY = gridH_ / (patchH_ * scale_);
        std::vector<double> &us = cellsU_, &vs = cellsV_;
        us.clear();
        vs.clear();
        for (int dx = r.dxMin; dx <= r.dxMax; ++dx)
            us.push_back(dx * cellX);
        for (int dy = r.dyMin; dy <= r.dyMax; ++dy)
            vs.push_back(dy * cellY);
        CorrelationFilter::sampleResponseGrid(
            response, gridW_, gridH_, us, vs, gridW_ / 2.0 - 1.0, gridH_ / 2.0 - 1.0, &templ);
    };
    // One target over the pool: the template's answer is computed beside the colour's bounds.
    const bool alongside = templateOn && prune && searchPool_;
    if (templateOn && !alongside)
        answerTemplate();
    Fusion fusion;
    fusion.templ = templateOn ? &templ : nullptr;
    fusion.weight = params_.templateCue.weight;
    fusion.adaptive = params_.templateCue.adaptiveWeight;
    fusion.selfMerit = self;
    fusion.colorFloor = params_.templateCue.colorFloor;
    fusion.block = params_.searchBlock;
    const FusedResult fusedResult = prune
        ? fusePruned(map, searchBox, radius, image.bounds(), model_.target, model_.weightsFixed,
            fusion, &merits_, &pruneStats_, searchPool_,
            alongside ? std::function<void()>(answerTemplate) : std::function<void()>())
        : fuseFull(merits_, fusion);
    const double weight = fusedResult.weight;
    found.weight = weight;
    FusedChoice best = fusedResult.choice;
    static const std::vector<float> colorOnly;
    if (state_ == TargetState::Lost && params_.motionBound > 0.0 && distractor_.valid) {
        // A lost target is looked for beside the distractor, not on it: when the choice lies
        // on its track, the distractor is followed there and every place on its track is left
        // out of a second choice.
        const double halfW = searchBox.width / 2.0, halfH = searchBox.height / 2.0;
        const double x0 = searchBox.x + halfW, y0 = searchBox.y + halfH;
        if (onDistractor(x0 + best.dx, y0 + best.dy)) {
            // Its track follows only a place that looks like it (a window between it and the
            // returning target must not pull the track onto the target).
            TrackResult seen;
            judge(Cues{best.dx, best.dy, best.merit, best.templateValue}, templateOn, &seen);
            if (cuesAgree(seen, templateOn))
                seeDistractor(x0 + best.dx, y0 + best.dy);
            if (!merits_.known.empty())
                exhaustiveMeritMap(map, searchBox, radius, image.bounds(), model_.target,
                    model_.weightsFixed, &merits_, searchPool_);
            for (int dy = r.dyMin; dy <= r.dyMax; ++dy)
                for (int dx = r.dxMin; dx <= r.dxMax; ++dx)
                    if (onDistractor(x0 + dx, y0 + dy))
                        merits_.at(dx, dy) = 0;
            best = chooseFused(merits_, templateOn ? templ : colorOnly, weight, self,
                params_.templateCue.colorFloor);
        }
    }
    if (predictedDx >= r.dxMin && predictedDx <= r.dxMax && predictedDy >= r.dyMin
        && predictedDy <= r.dyMax)
        found.predictedMerit = merits_.has(predictedDx, predictedDy)
            ? merits_.at(predictedDx, predictedDy)
            : evaluateWindows(map, searchBox.width, searchBox.height,
                {{searchBox.x + predictedDx, searchBox.y + predictedDy}}, model_.target,
                model_.weightsFixed)[0];
    found.dx = best.dx;
    found.dy = best.dy;
    found.merit = best.merit;
    found.templateValue = best.templateValue;
    // On the edge: at the radius on a side the frame did not cut short.
    found.onEdge = (best.dx == -radius && r.dxMin == -radius)
        || (best.dx == radius && r.dxMax == radius) || (best.dy == -radius && r.dyMin == -radius)
        || (best.dy == radius && r.dyMax == radius);
    return found;
}

Status Tracker::update(const ImageView &image, TrackResult *result)
{
    if (!initialized_)
        return {StatusCode::NotInitialized, "update() before a successful init()"};
    if (Status s = validateImage(image); !s)
        return s;
    if (image.format != format_ || image.width != width_ || image.height != height_)
        return {StatusCode::ImageMismatch,
            std::string("frame is ") + pixelFormatName(image.format) + " "
                + std::to_string(image.width) + "x" + std::to_string(image.height)
                + ", the tracker was started on " + pixelFormatName(format_) + " "
                + std::to_string(width_) + "x" + std::to_string(height_)};

    stayPatch_.valid = false;
    frameStartGoodX_ = lastGoodX_;
    frameStartGoodY_ = lastGoodY_;
    frameStartLostFrames_ = state_ == TargetState::Lost ? lostFrames_ : 0;
    const bool templateOn = params_.templateCue.enabled && filter_.initialized();
    TrackResult out;

    ++frameIndex_;
    ++framesSinceGood_;
    const SearchPlan plan = searchPlan(image, &out);
    Cues cues = locate(image, plan, templateOn, &out);
    judge(cues, templateOn, &out);
    if (state_ == TargetState::Tracking && params_.motionBound > 0.0)
        gateMotion(&cues, &out);
    const bool learnNow = state_ == TargetState::Lost
        ? decideWhileLost(cues, image.bounds(), &out)
        : decideWhileTracking(image, cues, templateOn, &out);
    if (learnNow)
        learn(image, params_.colorLearningRate, params_.templateCue.learningRate);

    out.box = box_;
    if (state_ == TargetState::Tracking) {
        constexpr double kSmoothing = 0.3;
        velocityX_ += kSmoothing * (cues.dx - velocityX_);
        velocityY_ += kSmoothing * (cues.dy - velocityY_);
        step_ += kSmoothing * (std::hypot(cues.dx, cues.dy) - step_);
        ++motionFrames_;
    }
    out.dx = cues.dx;
    out.dy = cues.dy;
    out.state = state_;
    lastConfidence_ = out.confidence;
    out.lostFrames = state_ == TargetState::Lost ? lostFrames_ : 0;
    out.outOfView = state_ == TargetState::Lost && outOfView_;
    if (result)
        *result = out;
    return Status::ok();
}

double Tracker::selfMerit() const
{
    return model_.selfMerit > 0 ? static_cast<double>(model_.selfMerit) : 1.0;
}

Tracker::SearchPlan Tracker::searchPlan(const ImageView &image, TrackResult *out)
{
    // Around the box with radius m; while lost, alternately around the last seen place (where
    // an occluded target reappears) and over an area that doubles each frame up to the whole
    // frame, searched coarsely at the same cost and refined at full resolution around the best
    // coarse window. No frame costs more than a few searches of radius m.
    const int m = params_.searchRadius;
    SearchPlan plan{box_, m};
    out->radius = m;
    if (state_ != TargetState::Lost)
        return plan;
    const int whole = std::max(width_, height_);
    int wide = std::max(m, 1);
    for (int i = 0; i < lostFrames_ && wide < whole; ++i)
        wide *= 2;
    wide = std::min(wide, whole);
    out->radius = wide;
    if (lostFrames_ % 2 == 0) {
        // The step keeps the coarse search near the cost of radius m, but the coarse box at
        // least 4 pixels on its shorter side, so that its histogram still means something.
        const int finest = std::max(1, std::min(box_.width, box_.height) / 4);
        const int step = std::clamp((wide + std::max(m, 8) - 1) / std::max(m, 8), 1, finest);
        plan.box = coarseCandidate(image, wide, step);
        plan.radius = step;
    }
    return plan;
}

Tracker::Cues Tracker::locate(
    const ImageView &image, const SearchPlan &plan, bool templateOn, TrackResult *out)
{
    const Box bounds = image.bounds();
    const int m = params_.searchRadius;
    const bool slow = motionFrames_ >= kAutoWarmUp
        && std::hypot(velocityX_, velocityY_) < params_.particle.autoMaxSpeed;
    const bool useParticles = state_ == TargetState::Tracking
        && (params_.method == SearchMethod::Particle
            || (params_.method == SearchMethod::Auto && slow));
    if (params_.method == SearchMethod::Auto && !useParticles)
        particles_.reset(); // started afresh, at the current box, when motion calms down
    usedParticles_ = useParticles;

    Cues cues;
    if (useParticles) {
        if (!particles_) {
            particles_ = std::make_unique<ParticleFilter>(params_.particle, params_.particle.seed);
            particles_->reset(box_);
        }
        const ParticleFilter::Step step
            = particles_->step(indexMap(image, expand(plan.box, plan.radius), &scratch_), box_, m,
                bounds, model_.target, model_.weightsFixed, &particleCost_);
        cues.dx = step.box.x - box_.x;
        cues.dy = step.box.y - box_.y;
        cues.merit = step.merit;
        if (templateOn) {
            std::vector<float> response;
            FeatureMap features;
            extractFeatures(image, patchAt(centerX_, centerY_, scale_), &features);
            filter_.respond(features, &response);
            cues.templateValue = CorrelationFilter::sampleResponse(response, gridW_, gridH_,
                cues.dx * gridW_ / (patchW_ * scale_), cues.dy * gridH_ / (patchH_ * scale_));
        }
        return cues;
    }
    // The local search: centred on the predicted place, sized by the speed, while the last
    // frame was confident; it widens to the paper's search when its best window lies on its
    // edge.
    const double self = selfMerit();
    Box searchBox = plan.box;
    Box area = plan.box;
    int areaRadius = plan.radius;
    const bool local = state_ == TargetState::Tracking && localSearchArea(&area, &areaRadius);
    // The colour merit where the velocity predicts the box (for the reach's test whether the
    // target is still there), as a displacement of each search box.
    const int vx = static_cast<int>(std::lround(velocityX_)) + box_.x;
    const int vy = static_cast<int>(std::lround(velocityY_)) + box_.y;
    AreaChoice found = searchArea(image, indexMap(image, expand(area, areaRadius), &scratch_), area,
        areaRadius, templateOn, self, vx - area.x, vy - area.y);
    if (local && found.onEdge) {
        found = searchArea(image, indexMap(image, expand(plan.box, plan.radius), &scratch_),
            plan.box, plan.radius, templateOn, self, vx - plan.box.x, vy - plan.box.y);
        out->widened = true;
    } else if (local) {
        searchBox = area;
        out->radius = areaRadius;
    }
    out->localSearch = local && !out->widened;
    out->templateWeight = templateOn ? found.weight : 0.0;
    // Search boxes of the lost sweep and of the local search are not where the box is: express
    // the result as a move of the box.
    cues.dx = found.dx + searchBox.x - box_.x;
    cues.dy = found.dy + searchBox.y - box_.y;
    cues.merit = found.merit;
    cues.templateValue = found.templateValue;
    if (params_.motionBound > 0.0 && found.predictedMerit >= 0)
        cues.predictedMerit = found.predictedMerit;
    return cues;
}

void Tracker::judge(const Cues &cues, bool templateOn, TrackResult *out) const
{
    out->merit = fixedToDouble(cues.merit);
    out->colorConfidence = cues.merit / selfMerit();
    out->templateResponse = cues.templateValue;
    // The confidence fuses the chosen place's cues with the set weight (not this frame's
    // adaptive one: when the target vanishes, the colour's flat map hands the choice to the
    // template, but the colour's collapse must still show) over the same fusion of each cue's
    // typical value.
    const double w = params_.templateCue.weight;
    const double typical
        = templateOn ? w * typicalTemplate_ + (1.0 - w) * typicalColor_ : typicalColor_;
    const double judged = templateOn ? w * out->templateResponse + (1.0 - w) * out->colorConfidence
                                     : out->colorConfidence;
    out->confidence = typical > 0 ? std::clamp(judged / typical, 0.0, 1.0) : 0.0;
}

bool Tracker::decideWhileLost(const Cues &cues, const Box &bounds, TrackResult *out)
{
    Box candidate = box_;
    candidate.x += cues.dx;
    candidate.y += cues.dy;
    // A target that left through the border comes back through it.
    bool mayRegain = !outOfView_ || atBorder(candidate);
    if (params_.motionBound > 0.0 && mayRegain && out->confidence >= params_.reacquireThreshold) {
        // Only where colour and layout both say it is the target, never on the distractor's
        // track, and (inside the frame) only within reach; a place out of reach that looks
        // like it is a look-alike's.
        const double x = candidate.x + candidate.width / 2.0;
        const double y = candidate.y + candidate.height / 2.0;
        const bool templateOn = params_.templateCue.enabled && filter_.initialized();
        if (!cuesAgree(*out, templateOn)) {
            mayRegain = false;
        } else if (onDistractor(x, y) || !withinReach(x, y)) {
            seeDistractor(x, y);
            mayRegain = false;
            out->outOfReach = true;
        }
    }
    if (out->confidence < params_.reacquireThreshold || !mayRegain) {
        ++lostFrames_; // the model stays frozen, the box where it was last seen
        return false;
    }
    outOfView_ = false;
    distractor_.valid = false;
    state_ = TargetState::Tracking;
    out->event = TargetEvent::Reacquired;
    lostFrames_ = 0;
    lowFrames_ = 0;
    centerX_ += cues.dx;
    centerY_ += cues.dy;
    setBoxFromState(bounds);
    if (particles_)
        particles_->reset(box_);
    return true;
}

bool Tracker::decideWhileTracking(
    const ImageView &image, const Cues &cues, bool templateOn, TrackResult *out)
{
    const Box bounds = image.bounds();
    centerX_ += cues.dx;
    centerY_ += cues.dy;
    setBoxFromState(bounds);
    if (leavesView(bounds)) {
        state_ = TargetState::Lost;
        out->event = TargetEvent::Lost;
        out->leftView = true;
        lostFrames_ = 1;
        lowFrames_ = 0;
        outOfView_ = true;
        edge_ = Edge{};
        return false;
    }
    if (params_.lostThreshold > 0.0 && out->confidence < params_.lostThreshold) {
        if (++lowFrames_ >= params_.lostAfterFrames) {
            state_ = TargetState::Lost;
            out->event = TargetEvent::Lost;
            lostFrames_ = 1;
            // The frames below the threshold followed whatever hid the target: it was last
            // seen where the last confident frame put it.
            centerX_ = lastGoodX_;
            centerY_ = lastGoodY_;
            setBoxFromState(bounds);
            outOfView_ = atBorder(box_);
        }
        return false;
    }
    lowFrames_ = 0;
    const bool scaleDue = scaleEstimator_.countFrame(params_.scale);
    if (templateOn && params_.scale.enabled && scaleDue)
        stepScale(image);
    setBoxFromState(bounds);
    const bool learnNow = out->confidence >= params_.learnThreshold;
    if (learnNow && params_.adapt.enabled)
        adaptBordersTo(image);
    // The last seen place, where a lost target is put back, is the last frame sure enough to
    // have regained it: a frame between the two thresholds may already sit on whatever took
    // the box.
    if (out->confidence >= params_.reacquireThreshold) {
        lastGoodX_ = centerX_;
        lastGoodY_ = centerY_;
        goodDrift_ = std::hypot(velocityX_, velocityY_);
        goodStep_ = step_;
        framesSinceGood_ = 0;
    }
    followTypical(*out);
    return learnNow;
}

void Tracker::stepScale(const ImageView &image)
{
    const ScaleParams &sp = params_.scale;
    const ScaleEstimate e = scaleEstimator_.estimate(
        image, filter_, patchAt(centerX_, centerY_, 1.0), scale_, sp, &stayPatch_, searchPool_);
    if (e.factor == 1.0 || !ScaleEstimator::fits(sp, sizeW_, sizeH_, e.factor, width_, height_))
        return;
    if (sp.colorCheck > 0.0 && !e.clear() && !colorAgreesWithScale(image, e.factor))
        return;
    scaleEstimator_.changed(sp);
    scale_ *= e.factor;
    sizeW_ *= e.factor;
    sizeH_ *= e.factor;
    // Learning at the new size reads the probe of this frame at that size (its geometry is
    // patchAt's at the new scale to the bit: the same product).
    scaleEstimator_.adopt(e.factor, &stayPatch_);
}

void Tracker::adaptBordersTo(const ImageView &image)
{
    // Section 5: the borders follow the significant colours of the new frame, judged by the
    // weights learned on the last one. (Its own map: the borders may move as far as the map
    // reaches.)
    quantizer_->quantize(image, expand(box_, params_.adapt.maxStep), &scratch_);
    box_ = adaptBorders(
        scratch_, box_, *model_.weights, params_.adapt, image.bounds(), adaptDensity_);
    centerX_ = box_.x + box_.width / 2.0;
    centerY_ = box_.y + box_.height / 2.0;
    // The template's patch follows the area (its aspect stays the first box's).
    scale_ *= std::sqrt(static_cast<double>(box_.area()) / (sizeW_ * sizeH_));
    sizeW_ = box_.width;
    sizeH_ = box_.height;
}

void Tracker::followTypical(const TrackResult &out)
{
    // The typical score is the mean of the first box's and the tracked frames' scores for the
    // first 20 frames, then follows them slowly.
    constexpr double kTypicalRate = 0.05;
    ++typicalCount_;
    const double rate = std::max(kTypicalRate, 1.0 / typicalCount_);
    typicalTemplate_ += rate * (out.templateResponse - typicalTemplate_);
    typicalColor_ += rate * (out.colorConfidence - typicalColor_);
}

double Tracker::meanSide() const
{
    return std::sqrt(sizeW_ * sizeH_);
}

void Tracker::gateMotion(Cues *cues, TrackResult *out)
{
    // A target may stop, or double its speed, in a frame.
    const double ex = cues->dx - velocityX_, ey = cues->dy - velocityY_;
    if (std::hypot(ex, ey) <= params_.motionBound * meanSide() + std::hypot(velocityX_, velocityY_))
        return;
    // Only when the target is not where it should be: a box that sits inside a larger target
    // (or on a shaking camera's view) may jump far and still be on it. Not measured there (the
    // particle filter, or a prediction outside the search area): no gate.
    if (cues->predictedMerit < 0
        || cues->predictedMerit / selfMerit() >= params_.reacquireThreshold * typicalColor_)
        return;
    // The target cannot have gone there: it vanished, and whatever the cues found looks like
    // it. The box moves on as predicted and the frame is unsure.
    if (out->confidence >= params_.reacquireThreshold)
        seeDistractor(centerX_ + cues->dx, centerY_ + cues->dy);
    cues->dx = static_cast<int>(std::lround(velocityX_));
    cues->dy = static_cast<int>(std::lround(velocityY_));
    out->confidence = 0.0;
    out->outOfReach = true;
}

bool Tracker::withinReach(double x, double y) const
{
    return std::hypot(x - lastGoodX_, y - lastGoodY_)
        <= regainReach(params_.motionBound, meanSide(), framesSinceGood_, goodDrift_, goodStep_);
}

bool Tracker::cuesAgree(const TrackResult &out, bool templateOn) const
{
    // The colour needs only to be there: through an H.264 round trip a small car's colours at
    // its true place stay near a third of their typical value (UAVDT_S0601), under the
    // template's share.
    constexpr double kColorAgreement = 0.2;
    if (typicalColor_ <= 0.0 || out.colorConfidence < kColorAgreement * typicalColor_)
        return false;
    const double r = params_.lostThreshold;
    return !templateOn || (typicalTemplate_ > 0.0 && out.templateResponse >= r * typicalTemplate_);
}

bool Tracker::onDistractor(double x, double y) const
{
    if (!distractor_.valid || frameIndex_ - distractor_.frame > kDistractorMemory)
        return false;
    const double dt = static_cast<double>(frameIndex_ - distractor_.frame);
    const double px = distractor_.x + distractor_.vx * dt, py = distractor_.y + distractor_.vy * dt;
    return std::hypot(x - px, y - py) <= 0.5 * meanSide();
}

void Tracker::seeDistractor(double x, double y)
{
    const long dt = frameIndex_ - distractor_.frame;
    if (onDistractor(x, y) && dt > 0) {
        constexpr double kRate = 0.5;
        distractor_.vx += kRate * ((x - distractor_.x) / dt - distractor_.vx);
        distractor_.vy += kRate * ((y - distractor_.y) / dt - distractor_.vy);
    } else if (!onDistractor(x, y)) {
        distractor_.vx = distractor_.vy = 0.0;
    }
    distractor_.valid = true;
    distractor_.x = x;
    distractor_.y = y;
    distractor_.frame = frameIndex_;
}

void Tracker::learn(const ImageView &image, double colorRate, double templateRate)
{
    // The colour model and the template learn from the same box independently: with a pool
    // (one target), side by side.
    if (searchPool_ && searchPool_->size() > 1) {
        searchPool_->parallelFor(2, [&](std::size_t i) {
            if (i == 0)
                learnTemplate(image, templateRate);
            else
                learnColors(image, colorRate);
        });
    } else {
        learnColors(image, colorRate);
        learnTemplate(image, templateRate);
    }
    stayPatch_.valid = false;
}

void Tracker::learnColors(const ImageView &image, double colorRate)
{
    const int b = params_.effectiveBorder();
    ModelHistograms hist = computeModelHistograms(indexMap(image, expand(box_, b), &scratch_), box_,
        b, image.bounds(), quantizer_->binCount());
    const std::size_t bins = hist.target.size();
    const double targetArea = static_cast<double>(box_.area());
    double ringArea = 0;
    for (std::uint32_t v : hist.background)
        ringArea += v;
    // Blend the shares H / |M|, then turn them back into counts for the current box and ring.
    if (targetShare_.size() != bins || colorRate >= 1.0) {
        targetShare_.assign(bins, 0.0);
        backgroundShare_.assign(bins, 0.0);
        colorRate = 1.0;
    }
    for (std::size_t i = 0; i < bins; ++i) {
        targetShare_[i] += colorRate * (hist.target[i] / targetArea - targetShare_[i]);
        const double ring = ringArea > 0 ? hist.background[i] / ringArea : 0.0;
        backgroundShare_[i] += colorRate * (ring - backgroundShare_[i]);
    }
    if (colorRate < 1.0)
        for (std::size_t i = 0; i < bins; ++i) {
            hist.target[i] = static_cast<std::uint32_t>(std::lround(targetShare_[i] * targetArea));
            hist.background[i]
                = static_cast<std::uint32_t>(std::lround(backgroundShare_[i] * ringArea));
        }
    model_.colorBits = params_.colorBits;
    model_.channels = quantizer_->channels();
    model_.colorSpace = params_.colorSpace;
    auto weights = std::make_shared<const std::vector<double>>(computeWeights(
        hist.target, hist.background, params_.colorBits, model_.channels, params_.weights));
    model_.weightsFixed = toFixedWeights(*weights);
    model_.weights = std::move(weights);
    model_.target = std::move(hist.target);
    model_.background = std::move(hist.background);
    model_.selfMerit = meritFixed(model_.weightsFixed, model_.target, model_.target);
}

void Tracker::learnTemplate(const ImageView &image, double templateRate)
{
    if (templateRate > 0.0 && params_.templateCue.enabled && filter_.initialized()) {
        const PatchGeometry geometry = patchAt(centerX_, centerY_, scale_);
        if (stayPatch_.valid && geometry == stayPatch_.geometry) {
            filter_.update(stayPatch_.spectra, templateRate);
        } else {
            extractFeatures(image, geometry, &stayPatch_.features);
            filter_.update(stayPatch_.features, templateRate);
        }
    }
}

} // namespace cht
