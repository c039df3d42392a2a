// SPDX-License-Identifier: LGPL-2.1-or-later
// Validation of the tracking parameters: one row per check, each naming the value it refuses
// and restoring only the fields it covers.
#include "colorhisttrack/params.h"

#include <cmath>
#include <sstream>

#include "colorhisttrack/weights.h"

namespace cht
{

namespace
{

// Numbers in messages as a user typed them: 0.35, not 0.350000.
std::string num(double v)
{
    std::ostringstream s;
    s << v;
    return s.str();
}

bool inUnit(double v)
{
    return v >= 0.0 && v <= 1.0;
}

struct Check {
    const char *field;
    // The problem's message, or an empty string when the value is fine.
    std::string (*problem)(const TrackerParams &p, PixelFormat format);
    // Copies the fields this check covers from the fallback.
    void (*restore)(TrackerParams &p, const TrackerParams &fallback);
};

// In the order a user reads the settings. A check that involves two fields (the lost and
// reacquire thresholds) comes after the checks of each field alone.
const Check kChecks[] = {
    {"colorBits",
        [](const TrackerParams &p, PixelFormat f) {
            const Status s = ColorQuantizer::validate(f, p.colorBits, p.colorSpace);
            return s ? std::string() : s.message();
        },
        [](TrackerParams &p, const TrackerParams &fb) {
            p.colorBits = fb.colorBits;
            p.colorSpace = fb.colorSpace;
        }},
    {"searchRadius",
        [](const TrackerParams &p, PixelFormat) {
            return p.searchRadius >= 0
                ? std::string()
                : "search radius m = " + std::to_string(p.searchRadius) + " is negative";
        },
        [](TrackerParams &p, const TrackerParams &fb) { p.searchRadius = fb.searchRadius; }},
    {"searchBlock",
        [](const TrackerParams &p, PixelFormat) {
            return p.searchBlock >= 1 && p.searchBlock <= 64
                ? std::string()
                : "search block " + std::to_string(p.searchBlock) + " is outside 1..64";
        },
        [](TrackerParams &p, const TrackerParams &fb) { p.searchBlock = fb.searchBlock; }},
    {"local.radius",
        [](const TrackerParams &p, PixelFormat) {
            return p.local.radius >= 0
                ? std::string()
                : "local search radius " + std::to_string(p.local.radius) + " is negative";
        },
        [](TrackerParams &p, const TrackerParams &fb) { p.local.radius = fb.local.radius; }},
    {"local.speedFactor",
        [](const TrackerParams &p, PixelFormat) {
            return p.local.speedFactor >= 0.0 && p.local.speedFactor <= 100.0
                ? std::string()
                : "local search speed factor " + num(p.local.speedFactor) + " is outside 0..100";
        },
        [](TrackerParams &p, const TrackerParams &fb) {
            p.local.speedFactor = fb.local.speedFactor;
        }},
    {"local.widenBelow",
        [](const TrackerParams &p, PixelFormat) {
            return inUnit(p.local.widenBelow)
                ? std::string()
                : "local search widen-below " + num(p.local.widenBelow) + " is outside 0..1";
        },
        [](TrackerParams &p, const TrackerParams &fb) {
            p.local.widenBelow = fb.local.widenBelow;
        }},
    {"weights.wMax",
        [](const TrackerParams &p, PixelFormat) {
            return p.weights.wMax > 0.0 && p.weights.wMax <= kMaxWMax
                ? std::string()
                : "w_max = " + num(p.weights.wMax) + " must lie in (0, " + num(kMaxWMax) + "]";
        },
        [](TrackerParams &p, const TrackerParams &fb) { p.weights.wMax = fb.weights.wMax; }},
    {"weights.gaussSigma",
        [](const TrackerParams &p, PixelFormat) {
            return p.weights.gaussSigma > 0.0 && std::isfinite(p.weights.gaussSigma)
                ? std::string()
                : "gauss sigma = " + num(p.weights.gaussSigma) + " must be a positive number";
        },
        [](TrackerParams &p, const TrackerParams &fb) {
            p.weights.gaussSigma = fb.weights.gaussSigma;
        }},
    {"learnThreshold",
        [](const TrackerParams &p, PixelFormat) {
            return inUnit(p.learnThreshold)
                ? std::string()
                : "learn threshold " + num(p.learnThreshold) + " is outside 0..1";
        },
        [](TrackerParams &p, const TrackerParams &fb) { p.learnThreshold = fb.learnThreshold; }},
    {"lostThreshold",
        [](const TrackerParams &p, PixelFormat) {
            return inUnit(p.lostThreshold)
                ? std::string()
                : "lost threshold " + num(p.lostThreshold) + " is outside 0..1";
        },
        [](TrackerParams &p, const TrackerParams &fb) { p.lostThreshold = fb.lostThreshold; }},
    {"reacquireThreshold",
        [](const TrackerParams &p, PixelFormat) {
            return inUnit(p.reacquireThreshold)
                ? std::string()
                : "reacquire threshold " + num(p.reacquireThreshold) + " is outside 0..1";
        },
        [](TrackerParams &p, const TrackerParams &fb) {
            p.reacquireThreshold = fb.reacquireThreshold;
        }},
    {"lostAfterFrames",
        [](const TrackerParams &p, PixelFormat) {
            return p.lostAfterFrames >= 1
                ? std::string()
                : "lost-after frames " + std::to_string(p.lostAfterFrames) + " is below 1";
        },
        [](TrackerParams &p, const TrackerParams &fb) { p.lostAfterFrames = fb.lostAfterFrames; }},
    {"maxLostFrames",
        [](const TrackerParams &p, PixelFormat) {
            return p.maxLostFrames >= 0
                ? std::string()
                : "max lost frames " + std::to_string(p.maxLostFrames) + " is negative";
        },
        [](TrackerParams &p, const TrackerParams &fb) { p.maxLostFrames = fb.maxLostFrames; }},
    {"borderExit",
        [](const TrackerParams &p, PixelFormat) {
            return inUnit(p.borderExit)
                ? std::string()
                : "border exit share " + num(p.borderExit) + " is outside 0..1";
        },
        [](TrackerParams &p, const TrackerParams &fb) { p.borderExit = fb.borderExit; }},
    {"motionBound",
        [](const TrackerParams &p, PixelFormat) {
            return p.motionBound >= 0.0 && p.motionBound <= 100.0
                ? std::string()
                : "motion bound " + num(p.motionBound) + " is outside 0..100";
        },
        [](TrackerParams &p, const TrackerParams &fb) { p.motionBound = fb.motionBound; }},
    {"exclusionIou",
        [](const TrackerParams &p, PixelFormat) {
            return inUnit(p.exclusionIou)
                ? std::string()
                : "exclusion IoU " + num(p.exclusionIou) + " is outside 0..1";
        },
        [](TrackerParams &p, const TrackerParams &fb) { p.exclusionIou = fb.exclusionIou; }},
    {"particle.count",
        [](const TrackerParams &p, PixelFormat) {
            return p.particle.count >= 1
                ? std::string()
                : "particle count " + std::to_string(p.particle.count) + " is below 1";
        },
        [](TrackerParams &p, const TrackerParams &fb) { p.particle.count = fb.particle.count; }},
    {"templateCue.weight",
        [](const TrackerParams &p, PixelFormat) {
            return inUnit(p.templateCue.weight)
                ? std::string()
                : "template weight " + num(p.templateCue.weight) + " is outside 0..1";
        },
        [](TrackerParams &p, const TrackerParams &fb) {
            p.templateCue.weight = fb.templateCue.weight;
        }},
    {"templateCue.learningRate",
        [](const TrackerParams &p, PixelFormat) {
            return p.templateCue.learningRate > 0.0 && p.templateCue.learningRate <= 1.0
                ? std::string()
                : "template learning rate " + num(p.templateCue.learningRate)
                    + " is outside (0, 1]";
        },
        [](TrackerParams &p, const TrackerParams &fb) {
            p.templateCue.learningRate = fb.templateCue.learningRate;
        }},
    {"templateCue.cell",
        [](const TrackerParams &p, PixelFormat) {
            return p.templateCue.cell >= 1 && p.templateCue.cell <= 16
                ? std::string()
                : "template cell " + std::to_string(p.templateCue.cell) + " is outside 1..16";
        },
        [](TrackerParams &p, const TrackerParams &fb) {
            p.templateCue.cell = fb.templateCue.cell;
        }},
    {"templateCue.padding",
        [](const TrackerParams &p, PixelFormat) {
            return p.templateCue.padding >= 0.0 && p.templateCue.padding <= 4.0
                ? std::string()
                : "template padding " + num(p.templateCue.padding) + " is outside 0..4";
        },
        [](TrackerParams &p, const TrackerParams &fb) {
            p.templateCue.padding = fb.templateCue.padding;
        }},
    {"templateCue.maxUpsample",
        [](const TrackerParams &p, PixelFormat) {
            return p.templateCue.maxUpsample >= 0.0 && p.templateCue.maxUpsample <= 64.0
                ? std::string()
                : "template max upsample " + num(p.templateCue.maxUpsample) + " is outside 0..64";
        },
        [](TrackerParams &p, const TrackerParams &fb) {
            p.templateCue.maxUpsample = fb.templateCue.maxUpsample;
        }},
    {"scale.interval",
        [](const TrackerParams &p, PixelFormat) {
            return p.scale.interval >= 1 && p.scale.interval <= 1000
                ? std::string()
                : "scale interval " + std::to_string(p.scale.interval) + " is outside 1..1000";
        },
        [](TrackerParams &p, const TrackerParams &fb) { p.scale.interval = fb.scale.interval; }},
    {"templateCue.patchArea",
        [](const TrackerParams &p, PixelFormat) {
            return p.templateCue.patchArea >= 32 * 32 && p.templateCue.patchArea <= 512 * 512
                ? std::string()
                : "template patch area " + std::to_string(p.templateCue.patchArea)
                    + " is outside 1024..262144 pixels";
        },
        [](TrackerParams &p, const TrackerParams &fb) {
            p.templateCue.patchArea = fb.templateCue.patchArea;
        }},
    {"templateCue.filter",
        [](const TrackerParams &p, PixelFormat) {
            const CorrelationParams &f = p.templateCue.filter;
            return f.lambda > 0.0 && std::isfinite(f.lambda) && f.sigmaFactor > 0.0
                    && std::isfinite(f.sigmaFactor)
                ? std::string()
                : "correlation filter lambda " + num(f.lambda) + " and sigma factor "
                    + num(f.sigmaFactor) + " must be positive";
        },
        [](TrackerParams &p, const TrackerParams &fb) {
            p.templateCue.filter = fb.templateCue.filter;
        }},
    {"templateCue.colorFloor",
        [](const TrackerParams &p, PixelFormat) {
            return inUnit(p.templateCue.colorFloor)
                ? std::string()
                : "template colour floor " + num(p.templateCue.colorFloor) + " is outside 0..1";
        },
        [](TrackerParams &p, const TrackerParams &fb) {
            p.templateCue.colorFloor = fb.templateCue.colorFloor;
        }},
    {"scale.step",
        [](const TrackerParams &p, PixelFormat) {
            return p.scale.step > 1.0 && p.scale.step <= 1.5
                ? std::string()
                : "scale step " + num(p.scale.step) + " is outside (1, 1.5]";
        },
        [](TrackerParams &p, const TrackerParams &fb) { p.scale.step = fb.scale.step; }},
    {"scale.penalty",
        [](const TrackerParams &p, PixelFormat) {
            return p.scale.penalty > 0.0 && p.scale.penalty <= 1.0
                ? std::string()
                : "scale penalty " + num(p.scale.penalty) + " is outside (0, 1]";
        },
        [](TrackerParams &p, const TrackerParams &fb) { p.scale.penalty = fb.scale.penalty; }},
    {"scale.minSize",
        [](const TrackerParams &p, PixelFormat) {
            return p.scale.minSize >= 1
                ? std::string()
                : "scale min size " + std::to_string(p.scale.minSize) + " is below 1";
        },
        [](TrackerParams &p, const TrackerParams &fb) { p.scale.minSize = fb.scale.minSize; }},
    {"scale.colorCheck",
        [](const TrackerParams &p, PixelFormat) {
            return inUnit(p.scale.colorCheck)
                ? std::string()
                : "scale colour check " + num(p.scale.colorCheck) + " is outside 0..1";
        },
        [](TrackerParams &p, const TrackerParams &fb) {
            p.scale.colorCheck = fb.scale.colorCheck;
        }},
    {"colorLearningRate",
        [](const TrackerParams &p, PixelFormat) {
            return p.colorLearningRate > 0.0 && p.colorLearningRate <= 1.0
                ? std::string()
                : "colour learning rate " + num(p.colorLearningRate) + " is outside (0, 1]";
        },
        [](TrackerParams &p, const TrackerParams &fb) {
            p.colorLearningRate = fb.colorLearningRate;
        }},
    // Contradictory, not out of range: a target lost below lostThreshold but regained at
    // reacquireThreshold < lostThreshold would be lost and regained every frame. Both values
    // are refused together (which one the user meant cannot be known).
    {"lostThreshold",
        [](const TrackerParams &p, PixelFormat) {
            return p.lostThreshold <= p.reacquireThreshold
                ? std::string()
                : "lost threshold " + num(p.lostThreshold) + " is above the reacquire threshold "
                    + num(p.reacquireThreshold)
                    + ": a target would be lost and regained every frame";
        },
        [](TrackerParams &p, const TrackerParams &fb) {
            p.lostThreshold = fb.lostThreshold;
            p.reacquireThreshold = fb.reacquireThreshold;
        }},
};

} // namespace

std::vector<ParamProblem> checkParams(const TrackerParams &params, PixelFormat format)
{
    std::vector<ParamProblem> out;
    for (const Check &c : kChecks)
        if (std::string message = c.problem(params, format); !message.empty())
            out.push_back({c.field, std::move(message)});
    return out;
}

Status validateParams(const TrackerParams &params, PixelFormat format)
{
    for (const Check &c : kChecks)
        if (std::string message = c.problem(params, format); !message.empty())
            return {StatusCode::InvalidArgument, std::move(message)};
    return Status::ok();
}

std::vector<ParamProblem> repairParams(
    TrackerParams *params, PixelFormat format, const TrackerParams &fallback)
{
    std::vector<ParamProblem> out;
    // Checks run in order on the repaired value, so a later check (the pair of thresholds)
    // sees the earlier repairs.
    for (const Check &c : kChecks)
        if (std::string message = c.problem(*params, format); !message.empty()) {
            c.restore(*params, fallback);
            out.push_back({c.field, std::move(message)});
        }
    return out;
}

bool paramsNeedRelearn(const TrackerParams &a, const TrackerParams &b)
{
    return a.colorBits != b.colorBits || a.colorSpace != b.colorSpace
        || a.effectiveBorder() != b.effectiveBorder()
        || a.weights != b.weights
        // The template's grid and filter are built at init.
        || a.templateCue.enabled != b.templateCue.enabled
        || a.templateCue.cell != b.templateCue.cell
        || a.templateCue.padding != b.templateCue.padding
        || a.templateCue.patchArea != b.templateCue.patchArea
        || a.templateCue.maxUpsample != b.templateCue.maxUpsample
        || a.templateCue.filter != b.templateCue.filter;
}

} // namespace cht
