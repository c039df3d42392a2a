// SPDX-License-Identifier: LGPL-2.1-or-later
// The scale estimate (as CSRT keeps DSST apart from its tracker): the template's peak at one step
// smaller and larger than the current size, and when the next estimate is due.
#pragma once

#include "colorhisttrack/correlation.h"
#include "colorhisttrack/features.h"
#include "colorhisttrack/image.h"
#include "colorhisttrack/params.h"

namespace cht
{

class ThreadPool;

// One patch's features and their spectra, kept so that learning at the same place and size
// reads the patch once.
struct PatchFeatures {
    PatchGeometry geometry;
    FeatureMap features;
    CorrelationFilter::Spectra spectra;
    bool valid = false;
};

// What one estimate found: the best of the three sizes.
struct ScaleEstimate {
    double factor = 1.0; // the chosen size over the current one (1: stay)
    double peak = 0.0; // its peak response, penalised when factor != 1
    double stayPeak = 0.0; // the current size's peak
    double penalty = 1.0; // ScaleParams::penalty of the estimate

    // A change that beats staying by the penalty twice over: clear enough without the colours.
    bool clear() const { return factor != 1.0 && peak * penalty > stayPeak; }
};

class ScaleEstimator
{
public:
    // Starts afresh (a new target): the next tracked frame counts as the first after an estimate.
    void reset() { framesSince_ = 0; }

    // Counts one tracked frame; true when an estimate is due in it (every interval-th frame
    // while the size holds, every frame after a change).
    bool countFrame(const ScaleParams &params);

    // The template's peak over the patch `unit` (its size at scale 1, its centre the new place)
    // at scale * {1 / step, 1, step}; a change must beat staying by the penalty. The patch of
    // the current size goes to `stay`, for learning; a valid `stay` of that very geometry (the
    // search's patch, when the box stayed) is read instead of extracted again. Starts a new
    // interval. With a pool the three sizes are probed in parallel (the same result).
    ScaleEstimate estimate(const ImageView &image, const CorrelationFilter &filter,
        const PatchGeometry &unit, double scale, const ScaleParams &params, PatchFeatures *stay,
        ThreadPool *pool = nullptr);

    // A size that changed is estimated again in the next frame.
    void changed(const ScaleParams &params) { framesSince_ = params.interval; }

    // After the last estimate chose `factor` (!= 1) and the size was changed by it: that size's
    // patch (of this frame) goes to `stay`, so that learning at the new size reads it rather
    // than extracting it again.
    void adopt(double factor, PatchFeatures *stay);

    // Whether a box of sizeW x sizeH resized by `factor` keeps at least the smallest size on
    // its shorter side and fits a frame of frameW x frameH.
    static bool fits(const ScaleParams &params, double sizeW, double sizeH, double factor,
        int frameW, int frameH);

private:
    int framesSince_ = 0; // tracked frames since the last estimate
    // Each size's patch, kept so that no frame allocates them again.
    struct Probe {
        PatchGeometry geometry;
        bool searched = false;
        FeatureMap features;
        CorrelationFilter::Spectra spectra;
        std::vector<float> response;
        double peak = 0.0;
        double factor = 1.0; // the size over the current one
    };
    Probe probes_[3];
};

} // namespace cht
