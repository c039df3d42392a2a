// SPDX-License-Identifier: LGPL-2.1-or-later
// The property table of colorhisttrack. Adding a property is one row below; its default comes
// from Settings{} (the core's TrackerParams{} for tracking parameters).
#include "chtproperties.h"

#include <type_traits>

#include "chtenumtype.h"
#include "colorhisttrack/weights.h"
#include "gstchtfingerprintmeta.h"

// The element's enum types live with the table that uses them. Only the plugin module links
// this file (the tests read the table through the element), so each is registered once.
CHT_DEFINE_ENUM_TYPE(gst_color_hist_track_method_get_type, "GstColorHistTrackMethod",
    {GST_COLOR_HIST_TRACK_METHOD_EXHAUSTIVE, "Exhaustive search over {-m..m}^2 (exact)",
        "exhaustive"},
    {GST_COLOR_HIST_TRACK_METHOD_PARTICLE,
        "Particle filter over the displacement (smooth, slow motion)", "particle"},
    {GST_COLOR_HIST_TRACK_METHOD_AUTO,
        "Particle filter while the target is slower than auto-max-speed, else exhaustive", "auto"})

CHT_DEFINE_ENUM_TYPE(gst_color_hist_track_updates_get_type, "GstColorHistTrackUpdates",
    {GST_COLOR_HIST_TRACK_UPDATES_EVERY_FRAME, "Post a message for every frame", "every-frame"},
    {GST_COLOR_HIST_TRACK_UPDATES_ON_CHANGE,
        "Post a message when a target appears, is lost, is regained or is dropped", "on-change"},
    {GST_COLOR_HIST_TRACK_UPDATES_NONE, "Post no per-frame messages", "none"})

CHT_DEFINE_ENUM_TYPE(gst_cht_color_space_get_type, "GstChtColorSpace",
    {GST_CHT_COLOR_SPACE_RGB, "RGB (the paper's choice)", "rgb"},
    {GST_CHT_COLOR_SPACE_HSV, "HSV, hue over the full circle", "hsv"},
    {GST_CHT_COLOR_SPACE_LAB, "CIE L*a*b* (D65)", "lab"},
    {GST_CHT_COLOR_SPACE_YUV, "YUV, BT.601 (native for I420 and NV12)", "yuv"})

namespace chtgst
{

namespace
{

using rows::boolRow;
using rows::doubleRow;
using rows::Empty;
using rows::enumRow;
using rows::intRow;
using rows::stringRow;
using rows::uintRow;

static_assert(
    static_cast<int>(cht::SearchMethod::Exhaustive) == GST_COLOR_HIST_TRACK_METHOD_EXHAUSTIVE
    && static_cast<int>(cht::SearchMethod::Particle) == GST_COLOR_HIST_TRACK_METHOD_PARTICLE
    && static_cast<int>(cht::SearchMethod::Auto) == GST_COLOR_HIST_TRACK_METHOD_AUTO);
static_assert(static_cast<int>(cht::ColorSpace::RGB) == GST_CHT_COLOR_SPACE_RGB
    && static_cast<int>(cht::ColorSpace::HSV) == GST_CHT_COLOR_SPACE_HSV
    && static_cast<int>(cht::ColorSpace::Lab) == GST_CHT_COLOR_SPACE_LAB
    && static_cast<int>(cht::ColorSpace::YUV) == GST_CHT_COLOR_SPACE_YUV);

std::vector<PropertyRow<Settings>> buildRows()
{
    return {
        enumRow<Settings>("method", "Method", "How the next frame is searched",
            CHT_FIELD(params.method), gst_color_hist_track_method_get_type),
        intRow<Settings>("search-radius", "Search radius m",
            "Largest motion per frame searched, pixels each way (the paper's m)",
            CHT_FIELD(params.searchRadius), 0, 4096),
        intRow<Settings>("search-block", "Search block",
            "Displacements per side of the blocks the search bounds and skips (exact: the "
            "same box as evaluating every one); the adaptive weight's colour mean is over "
            "the blocks' origins; 1 = every displacement, no skipping",
            CHT_FIELD(params.searchBlock), 1, 64),
        boolRow<Settings>("search-prune", "Prune the search",
            "Skip the blocks of displacements that cannot hold the best place (exact); false "
            "= evaluate every displacement, for comparison",
            CHT_FIELD(params.pruneSearch)),
        intRow<Settings>("local-radius", "Local search radius",
            "While a target is tracked confidently, search only this many pixels each way (plus "
            "local-speed-factor times its speed) around the place its motion predicts, widening "
            "to search-radius when the best place lies on that area's edge or the last frame "
            "was unsure; 0 = always search-radius around the last box",
            CHT_FIELD(params.local.radius), 0, 4096),
        doubleRow<Settings>("local-speed-factor", "Local search speed factor",
            "Pixels added to local-radius per pixel per frame of the target's smoothed speed",
            CHT_FIELD(params.local.speedFactor), 0.0, 100.0),
        doubleRow<Settings>("local-widen-below", "Local search confidence",
            "Confidence (0..1) under which the next frame searches the whole search-radius "
            "around the last box instead of the local area",
            CHT_FIELD(params.local.widenBelow), 0.0, 1.0),
        intRow<Settings>("background-border", "Background border b",
            "Width of the background ring around a target, pixels (the paper's b); "
            "-1 = the search radius",
            CHT_FIELD(params.backgroundBorder), -1, 4096),
        intRow<Settings>("color-bits", "Colour bits k",
            "Bits kept per colour channel (the paper's k): 1..6 for colour, 1..8 for GRAY8",
            CHT_FIELD(params.colorBits), 1, 8),
        enumRow<Settings>("color-space", "Colour space",
            "Colour space the histograms are built in (GRAY8 is always grey)",
            CHT_FIELD(params.colorSpace), gst_cht_color_space_get_type),
        doubleRow<Settings>("w-max", "Largest weight w_max",
            "Cap on the weight of one colour (the paper's w_max). Weights have no unit: below 1 "
            "a colour is more common in the background ring than in the target, 1 as common, "
            "above 1 found in the target and rarely or never around it; a higher cap lets one "
            "such colour count for more in the match, a lower one spreads the match over more "
            "colours",
            CHT_FIELD(params.weights.wMax), 0.001, cht::kMaxWMax),
        doubleRow<Settings>("gauss-sigma", "Neighbourhood sigma",
            "How much a colour's near shades in the colour cube add to its weight: sigma of "
            "gauss(v) = exp(-v^2 / 2 sigma^2) at colour-cube distance v (the paper's eq. 13); "
            "larger = neighbouring shades count more",
            CHT_FIELD(params.weights.gaussSigma), 0.01, 100.0),
        uintRow<Settings>("threads", "Threads",
            "Threads tracking targets in parallel; 0 = one per core", CHT_FIELD(threads), 0, 256),
        doubleRow<Settings>("time-budget", "Time budget",
            "Milliseconds of tracking per frame; when spent, the targets not yet searched keep "
            "their box this frame (skipped, first in line next frame) and a "
            "colorhisttrack-budget message says so, at most once a second. 0 = no budget",
            CHT_FIELD(timeBudgetMs), 0.0, 10000.0),
        enumRow<Settings>("updates", "Updates",
            "When to post colorhisttrack bus messages: every frame, only when the set of "
            "targets changes (one appears, is lost, regained or dropped), or never",
            CHT_FIELD(updates), gst_color_hist_track_updates_get_type),
        stringRow<Settings>("label", "Label",
            "roi_type of the ROI meta attached per target (empty = \"object\")", CHT_FIELD(label),
            Empty::IsDefault),
        stringRow<Settings>("seed-roi-type", "Seed ROI type",
            "ROI meta of this roi_type arriving from upstream (a detector) is tagged with the "
            "id of the target it matches (match-iou), or starts a target where it matches "
            "none; empty = off",
            CHT_FIELD(seedRoiType)),
        doubleRow<Settings>("match-iou", "Match IoU",
            "seed-roi-type: smallest intersection over union (0..1] at which an upstream box "
            "counts as a target's (one box per target, best IoU first)",
            CHT_FIELD(matchIou), 0.01, 1.0),
        doubleRow<Settings>("lost-threshold", "Lost threshold",
            "Confidence (0..1) below which a frame counts towards losing the target; "
            "lost-after such frames in a row and it is lost (model frozen, search widening). "
            "0 = never lost. Must not exceed reacquire-threshold",
            CHT_FIELD(params.lostThreshold), 0.0, 1.0),
        doubleRow<Settings>("reacquire-threshold", "Reacquire threshold",
            "Confidence (0..1) a lost target must reach to be tracked again; at least "
            "lost-threshold",
            CHT_FIELD(params.reacquireThreshold), 0.0, 1.0),
        intRow<Settings>("lost-after", "Lost after",
            "Frames in a row below lost-threshold before a target is lost",
            CHT_FIELD(params.lostAfterFrames), 1, 1000),
        uintRow<Settings>("max-lost-frames", "Max lost frames",
            "Frames a target may stay lost before it is dropped; 0 = never",
            CHT_FIELD(params.maxLostFrames), 0, G_MAXINT),
        doubleRow<Settings>("border-exit", "Border exit",
            "A target lost while its box lay within this share (0..1) of its shorter side of the "
            "frame's edge has left the view, and is regained only at the edge (not on a "
            "look-alike inside the frame); a box held at the edge is lost once the speed it "
            "arrived with would have carried it wholly out; 0 = regained anywhere, no exit test",
            CHT_FIELD(params.borderExit), 0.0, 1.0),
        doubleRow<Settings>("motion-bound", "Motion bound",
            "How far a frame's move may differ from the one the target's velocity predicts, in "
            "box sides (0..100): a farther choice is not followed, and a lost target is regained "
            "only within reach of where it can be, where colour and template both agree, never "
            "on a look-alike seen out of reach; 0 = off (the reach is chosen and measured in "
            "docs/benchmarks.md)",
            CHT_FIELD(params.motionBound), 0.0, 100.0),
        doubleRow<Settings>("exclusion-iou", "Exclusion overlap",
            "Two tracked targets whose boxes overlap by at least this IoU (0..1) may not both "
            "keep them: the less confident one is lost (no box, searched for as a lost target) "
            "until it is found again apart; 0 = off",
            CHT_FIELD(params.exclusionIou), 0.0, 1.0),
        uintRow<Settings>("particles", "Particles",
            "Particles per target (method=particle or auto)", CHT_FIELD(params.particle.count), 1,
            100000),
        doubleRow<Settings>("motion-noise", "Motion noise",
            "Standard deviation of the particles' position noise, pixels per frame "
            "(method=particle or auto)",
            CHT_FIELD(params.particle.motionNoise), 0.0, 1000.0),
        doubleRow<Settings>("particle-sharpness", "Particle sharpness",
            "Exponent on each particle's merit (its weighted colour-histogram match, the score "
            "the search maximises) relative to the best before normalising: 1 = the paper's "
            "plain weights, larger = the estimate follows the best particles",
            CHT_FIELD(params.particle.sharpness), 1.0, 1000.0),
        doubleRow<Settings>("auto-max-speed", "Auto max speed",
            "method=auto: smoothed target speed, pixels per frame, below which the particle "
            "filter is used instead of the exhaustive search",
            CHT_FIELD(params.particle.autoMaxSpeed), 0.0, 1000.0),
        uintRow<Settings>("seed", "Seed", "Seed of the particle filter's random numbers",
            CHT_FIELD(params.particle.seed), 0, G_MAXUINT),
        boolRow<Settings>("adapt-size", "Adapt size",
            "Move each box border to the target's strongly weighted colours (the paper's "
            "section 5: shape and size)",
            CHT_FIELD(params.adapt.enabled)),
        doubleRow<Settings>("adapt-threshold", "Adapt threshold",
            "adapt-size: a pixel counts as the target's when its colour weight reaches this "
            "(no unit, as w-max: 1 = the colour is as common in the target as in the ring "
            "around it; higher = only colours that mark the target pull the borders)",
            CHT_FIELD(params.adapt.weightThreshold), 0.0, cht::kMaxWMax),
        intRow<Settings>("adapt-max-step", "Adapt max step",
            "adapt-size: largest move of one border per frame, pixels",
            CHT_FIELD(params.adapt.maxStep), 1, 256),
        intRow<Settings>("adapt-min-size", "Adapt min size",
            "adapt-size: smallest width or height a box may shrink to, pixels",
            CHT_FIELD(params.adapt.minSize), 1, 4096),
        doubleRow<Settings>("learn-threshold", "Learn threshold",
            "Confidence (0..1) a frame must reach for the model to be learned again there; "
            "0 = every frame (the paper)",
            CHT_FIELD(params.learnThreshold), 0.0, 1.0),
        doubleRow<Settings>("color-learning-rate", "Colour learning rate",
            "Share of each frame in the blended colour histograms of the target and of the "
            "background ring around it (the paper's H_T and H_B), (0..1]; 1 = relearned from "
            "every frame, as the paper does",
            CHT_FIELD(params.colorLearningRate), 0.0001, 1.0),
        boolRow<Settings>("template", "Template cue",
            "Fuse a correlation filter on gradient-orientation and grey features with the "
            "colour merit (the weighted colour-histogram match score) (tells look-alikes of the "
            "same colours apart; off = colour only, as the paper)",
            CHT_FIELD(params.templateCue.enabled)),
        doubleRow<Settings>("template-weight", "Template weight",
            "template: share of the correlation response in the fused score, 0..1 (the colour "
            "confidence gets the rest)",
            CHT_FIELD(params.templateCue.weight), 0.0, 1.0),
        boolRow<Settings>("template-adaptive-weight", "Adaptive template weight",
            "template: per frame, each cue's share follows how clearly it picks a place (its "
            "peak above its mean over the search area); template-weight is the share at equal "
            "clarity",
            CHT_FIELD(params.templateCue.adaptiveWeight)),
        doubleRow<Settings>("template-learning-rate", "Template learning rate",
            "template: share of each frame in the blended correlation filter (0..1]",
            CHT_FIELD(params.templateCue.learningRate), 0.0001, 1.0),
        doubleRow<Settings>("template-color-floor", "Template colour floor",
            "template: a place whose colour merit (colour-histogram match score) is below this "
            "share of the best one in the search area is never chosen, whatever the template "
            "says there (0..1; 0 = off)",
            CHT_FIELD(params.templateCue.colorFloor), 0.0, 1.0),
        doubleRow<Settings>("template-padding", "Template padding",
            "template: context around the target in the correlation patch, as a share of "
            "(w + h) / 2 added to each dimension (0..4)",
            CHT_FIELD(params.templateCue.padding), 0.0, 4.0),
        intRow<Settings>("template-patch-area", "Template patch area",
            "template: area in pixels of the resampled correlation patch (larger: finer and "
            "slower); the grid is the nearest power of two per axis",
            CHT_FIELD(params.templateCue.patchArea), 32 * 32, 512 * 512),
        doubleRow<Settings>("template-max-upsample", "Template upsampling limit",
            "template: a small target's patch is enlarged at most this many times per axis to "
            "reach template-patch-area (its grid is coarser and cheaper instead); 0 = no limit",
            CHT_FIELD(params.templateCue.maxUpsample), 0.0, 64.0),
        boolRow<Settings>("scale", "Scale estimation",
            "template: follow the target's size with the correlation response at one scale "
            "step smaller and larger each frame",
            CHT_FIELD(params.scale.enabled)),
        doubleRow<Settings>("scale-step", "Scale step",
            "scale: ratio between the scales tried each frame", CHT_FIELD(params.scale.step), 1.001,
            1.5),
        intRow<Settings>("scale-interval", "Scale interval",
            "scale: frames between scale estimates while the size holds (after a change the "
            "next frame estimates again); 1 = every frame",
            CHT_FIELD(params.scale.interval), 1, 1000),
        doubleRow<Settings>("scale-penalty", "Scale penalty",
            "scale: a smaller or larger scale's response is multiplied by this before it is "
            "compared with staying (0..1]; lower keeps the size steadier",
            CHT_FIELD(params.scale.penalty), 0.01, 1.0),
        doubleRow<Settings>("scale-color-check", "Scale colour check",
            "scale: a size change must also agree with the colours: the mean P(object | colour) "
            "over the ring a larger box adds is at least this, over the ring a smaller box drops "
            "at most this (unless the template prefers the change by the penalty twice over); "
            "0 = the template decides alone",
            CHT_FIELD(params.scale.colorCheck), 0.0, 1.0),
        boolRow<Settings>("fingerprint-meta", "Fingerprint meta",
            "Attach each target's colour weights as GstChtFingerprintMeta (for weightoverlay; "
            "shared, not copied)",
            CHT_FIELD(fingerprintMeta)),
        uintRow<Settings>("tracker-width", "Tracker width",
            "Width in pixels of the downscaled frame the targets are tracked in (boxes in and "
            "out stay in the video's pixels; pixel settings such as search-radius are in the "
            "tracker's); 0 = the video's width, or the aspect ratio's when only tracker-height "
            "is set; above the video's width = the video's width; below 32 = 32 (or the "
            "video's width if smaller), with a warning",
            CHT_FIELD(trackerWidth), 0, G_MAXINT),
        uintRow<Settings>("tracker-height", "Tracker height",
            "Height in pixels of the downscaled frame the targets are tracked in; 0 = the "
            "video's height, or the aspect ratio's when only tracker-width is set; above the "
            "video's height = the video's height; below 32 = 32 (or the video's height if "
            "smaller), with a warning",
            CHT_FIELD(trackerHeight), 0, G_MAXINT),
        uintRow<Settings>("max-targets", "Max targets",
            "Most targets tracked at once (each costs its models and search buffers, about "
            "0.6 MB at 640x480 RGB, and its share of the frame time); roi boxes, add-target "
            "calls, mouse drags, commands and upstream seeds beyond it are refused with a "
            "warning",
            CHT_FIELD(maxTargets), 1, G_MAXINT),
    };
}

} // namespace

const PropertyTable<Settings> &propertyTable()
{
    static const PropertyTable<Settings> table(buildRows(), kFirstPropertyRow);
    return table;
}

} // namespace chtgst
