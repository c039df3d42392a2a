// SPDX-License-Identifier: LGPL-2.1-or-later
// The scale estimate: three sizes of the template's patch, the best peak wins.
#include "colorhisttrack/scale.h"

#include "colorhisttrack/threadpool.h"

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
    const PatchGeometry &unit, double scale, const ScaleParams &params, PatchFeatures *stay,
    ThreadPool *pool)
{
    framesSince_ = 0;
    const double steps[3] = {1.0 / params.step, 1.0, params.step};
    Probe *probes = probes_;
    auto run = [&](std::size_t i) {
        Probe &p = probes[i];
        p.factor = steps[i];
        p.geometry = unit;
        p.geometry.width = unit.width * (scale * steps[i]);
        p.geometry.height = unit.height * (scale * steps[i]);
        // The search read this patch already when the box stayed where it was searched.
        p.searched = steps[i] == 1.0 && stay && stay->valid && p.geometry == stay->geometry;
        if (!p.searched) {
            extractFeatures(image, p.geometry, &p.features);
            filter.transform(p.features, &p.spectra);
        }
        filter.respond(p.searched ? stay->spectra : p.spectra, &p.response);
        p.peak = *std::max_element(p.response.begin(), p.response.end());
    };
    if (pool && pool->size() > 1)
        pool->parallelFor(3, run);
    else
        for (std::size_t i = 0; i < 3; ++i)
            run(i);

    ScaleEstimate best;
    best.penalty = params.penalty;
    double bestPeak = -1e300;
    for (std::size_t i = 0; i < 3; ++i) {
        const double s = steps[i];
        Probe &p = probes[i];
        if (s == 1.0 && stay && !p.searched) {
            // Learning at this size and place reads the same patch.
            stay->geometry = p.geometry;
            // Swapped: the probe keeps the storage of the same size for the next frame.
            std::swap(stay->features, p.features);
            std::swap(stay->spectra, p.spectra);
            stay->valid = true;
        }
        double peak = p.peak;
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

void ScaleEstimator::adopt(double factor, PatchFeatures *stay)
{
    for (Probe &p : probes_)
        if (p.factor == factor && factor != 1.0) {
            stay->geometry = p.geometry;
            std::swap(stay->features, p.features);
            std::swap(stay->spectra, p.spectra);
            stay->valid = true;
            p.factor = 0.0; // given away: no second adoption of this frame's patch
            return;
        }
}

bool ScaleEstimator::fits(
    const ScaleParams &params, double sizeW, double sizeH, double factor, int frameW, int frameH)
{
    const double minSide = std::min(sizeW, sizeH) * factor;
    return minSide >= params.minSize && sizeW * factor <= frameW && sizeH * factor <= frameH;
}

} // namespace cht
