// SPDX-License-Identifier: LGPL-2.1-or-later
// The scale estimate: three sizes of the template's patch, the best peak wins.
#include "colorhisttrack/scale.h"

#include <algorithm>
#include <utility>
#include <vector>

namespace cht
{

bool ScaleEstimator::countFrame(const ScaleParams &params)
{
    const bool due = params.interval <= 1 || framesSince_ + 1 >= params.interval;
    ++framesSince_;
    return due;
}

ScaleEstimate ScaleEstimator::estimate(const ImageView &image, const CorrelationFilter &filter,
    const PatchGeometry &unit, double scale, const ScaleParams &params, PatchFeatures *stay)
{
    framesSince_ = 0;
    ScaleEstimate best;
    best.penalty = params.penalty;
    const double steps[3] = {1.0 / params.step, 1.0, params.step};
    double bestPeak = -1e300;
    for (double s : steps) {
        PatchGeometry geometry = unit;
        geometry.width = unit.width * (scale * s);
        geometry.height = unit.height * (scale * s);
        // The search read this patch already when the box stayed where it was searched.
        const bool searched = s == 1.0 && stay && stay->valid && geometry == stay->geometry;
        FeatureMap features;
        CorrelationFilter::Spectra spectra;
        if (!searched) {
            extractFeatures(image, geometry, &features);
            filter.transform(features, &spectra);
        }
        std::vector<float> response;
        filter.respond(searched ? stay->spectra : spectra, &response);
        if (s == 1.0 && stay && !searched) {
            // Learning at this size and place reads the same patch.
            stay->geometry = geometry;
            stay->features = std::move(features);
            stay->spectra = std::move(spectra);
            stay->valid = true;
        }
        double peak = *std::max_element(response.begin(), response.end());
        if (s != 1.0)
            peak *= params.penalty;
        else
            best.stayPeak = peak;
        if (peak > bestPeak) {
            bestPeak = peak;
            best.factor = s;
        }
    }
    best.peak = bestPeak;
    return best;
}

bool ScaleEstimator::fits(
    const ScaleParams &params, double sizeW, double sizeH, double factor, int frameW, int frameH)
{
    const double minSide = std::min(sizeW, sizeH) * factor;
    return minSide >= params.minSize && sizeW * factor <= frameW && sizeH * factor <= frameH;
}

} // namespace cht
