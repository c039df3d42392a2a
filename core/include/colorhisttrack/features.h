// SPDX-License-Identifier: LGPL-2.1-or-later
// Grey-level and gradient-orientation features of an image patch, for the template cue: the patch
// is resampled to a fixed grid of cells so that the correlation filter keeps one size.
#pragma once

#include <vector>

#include "colorhisttrack/image.h"

namespace cht
{

// Where a patch lies in the image (centre and size in pixels, fractional) and the grid of cells it
// is resampled to (each cell `cell` x `cell` resampled pixels).
struct PatchGeometry {
    double centerX = 0, centerY = 0;
    double width = 0, height = 0;
    int gridWidth = 0, gridHeight = 0;
    int cell = 4;

    bool operator==(const PatchGeometry &o) const
    {
        return centerX == o.centerX && centerY == o.centerY && width == o.width
            && height == o.height && gridWidth == o.gridWidth && gridHeight == o.gridHeight
            && cell == o.cell;
    }
};

// Channel-major features: channel c, cell (x, y) at data[(c * height + y) * width + x].
struct FeatureMap {
    int width = 0, height = 0, channels = 0;
    std::vector<float> data;
    float *channel(int c) { return data.data() + static_cast<std::size_t>(c) * width * height; }
    const float *channel(int c) const
    {
        return data.data() + static_cast<std::size_t>(c) * width * height;
    }
};

// Nine unsigned gradient orientations (0..180 degrees) and the mean grey level per cell.
constexpr int kOrientationBins = 9;
constexpr int kFeatureChannels = kOrientationBins + 1;

// The luma of pixel (x, y), 0..255 full range, for every format: BT.601 from RGB, Y expanded from
// video range (16..235) for I420 and NV12, the value itself for GRAY8. (x, y) must be inside.
float pixelLuma(const ImageView &image, int x, int y);
// Bilinear luma at (x, y) (pixel centres at integer coordinates); outside the image the nearest
// edge pixel is repeated.
float sampleLuma(const ImageView &image, double x, double y);

// The gradient's orientation folded onto [0, pi) (unsigned, as HOG), within 0.01 rad of atan2.
float unsignedGradientAngle(float gy, float gx);

// Resamples the patch's luma (standardised to zero mean, unit deviation, so that a decoder's range
// or a change of brightness does not matter), and computes per cell: the orientation histogram of
// the gradients (each pixel votes its gradient magnitude into the two nearest of kOrientationBins
// bins), normalised by the gradient energy of the 3x3 neighbouring cells and clipped at 0.2, and
// the cell's mean standardised luma scaled by 0.2 (channel kOrientationBins).
// Each source row's luma is computed once for the whole row when the row is at most twice as
// wide as the resampled patch (Auto), else only at the pixels the samples read; Always and
// Never force one way, for the tests, which check that every choice gives the same features.
enum class LumaCache { Auto, Always, Never };
void extractFeatures(const ImageView &image, const PatchGeometry &patch, FeatureMap *out,
    LumaCache cache = LumaCache::Auto);

} // namespace cht
