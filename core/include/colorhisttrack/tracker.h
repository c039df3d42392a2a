// SPDX-License-Identifier: LGPL-2.1-or-later
// The tracker: init(image, box) learns the colour fingerprint, update(image) finds the target.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "colorhisttrack/histogram.h"
#include "colorhisttrack/image.h"
#include "colorhisttrack/quantize.h"
#include "colorhisttrack/types.h"
#include "colorhisttrack/weights.h"

namespace cht
{

struct TrackerParams {
    int colorBits = 4; // k (eq. 3)
    ColorSpace colorSpace = ColorSpace::RGB;
    int searchRadius = 50; // m (eq. 16)
    int backgroundBorder = -1; // b (eq. 6); negative: b = m, as the paper suggests
    WeightParams weights; // w_max and gauss sigma

    int effectiveBorder() const { return backgroundBorder < 0 ? searchRadius : backgroundBorder; }
};

// Checks every parameter for a format: k against the channel count, m >= 0, w_max > 0,
// sigma > 0. The message names the bad value.
Status validateParams(const TrackerParams &params, PixelFormat format);

// The learned model of one target: H_T and the weighting vector w of the last frame.
struct ColorModel {
    Histogram target; // H_T
    Histogram background; // H_B
    std::vector<double> weights; // w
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
    double confidence = 0.0;
};

class Tracker
{
public:
    explicit Tracker(const TrackerParams &params = {});

    const TrackerParams &params() const { return params_; }

    // Learns the model from `box` in `image`. A box partly outside the image is clipped to it;
    // one wholly outside, or empty, is refused.
    Status init(const ImageView &image, const Box &box);
    // Finds the target in the next frame (same format and size as init's) and relearns the model
    // there.
    Status update(const ImageView &image, TrackResult *result);

    bool initialized() const { return initialized_; }
    const Box &box() const { return box_; }
    const ColorModel &model() const { return model_; }

private:
    void learn(const ImageView &image);

    TrackerParams params_;
    bool initialized_ = false;
    Box box_;
    PixelFormat format_ = PixelFormat::RGB;
    int width_ = 0;
    int height_ = 0;
    std::unique_ptr<ColorQuantizer> quantizer_;
    ColorModel model_;
    IndexMap scratch_;
};

} // namespace cht
