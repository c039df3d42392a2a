// SPDX-License-Identifier: LGPL-2.1-or-later
// The single-target tracker: learn the fingerprint, search, relearn.
#include "colorhisttrack/tracker.h"

#include <cmath>
#include <string>

#include "colorhisttrack/search.h"

namespace cht
{

Status validateParams(const TrackerParams &params, PixelFormat format)
{
    if (Status s = ColorQuantizer::validate(format, params.colorBits, params.colorSpace); !s)
        return s;
    if (params.searchRadius < 0)
        return {StatusCode::InvalidArgument,
            "search radius m = " + std::to_string(params.searchRadius) + " is negative"};
    if (!(params.weights.wMax > 0.0) || !std::isfinite(params.weights.wMax))
        return {StatusCode::InvalidArgument,
            "w_max = " + std::to_string(params.weights.wMax) + " must be a positive number"};
    if (!(params.weights.gaussSigma > 0.0) || !std::isfinite(params.weights.gaussSigma))
        return {StatusCode::InvalidArgument,
            "gauss sigma = " + std::to_string(params.weights.gaussSigma)
                + " must be a positive number"};
    return Status::ok();
}

Tracker::Tracker(const TrackerParams &params)
    : params_(params)
{
}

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
    learn(image);
    initialized_ = true;
    return Status::ok();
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

    const int m = params_.searchRadius;
    quantizer_->quantize(image, expand(box_, m), &scratch_);
    const SearchResult found
        = exhaustiveSearch(scratch_, box_, m, image.bounds(), model_.target, model_.weightsFixed);

    TrackResult out;
    out.box = found.box;
    out.dx = found.dx;
    out.dy = found.dy;
    out.merit = fixedToDouble(found.merit);
    out.confidence = model_.selfMerit > 0
        ? static_cast<double>(found.merit) / static_cast<double>(model_.selfMerit)
        : 0.0;
    box_ = found.box;
    learn(image);
    if (result)
        *result = out;
    return Status::ok();
}

void Tracker::learn(const ImageView &image)
{
    const int b = params_.effectiveBorder();
    quantizer_->quantize(image, expand(box_, b), &scratch_);
    ModelHistograms hist
        = computeModelHistograms(scratch_, box_, b, image.bounds(), quantizer_->binCount());
    model_.colorBits = params_.colorBits;
    model_.channels = quantizer_->channels();
    model_.colorSpace = params_.colorSpace;
    model_.weights = computeWeights(
        hist.target, hist.background, params_.colorBits, model_.channels, params_.weights);
    model_.weightsFixed = toFixedWeights(model_.weights);
    model_.target = std::move(hist.target);
    model_.background = std::move(hist.background);
    model_.selfMerit = meritFixed(model_.weightsFixed, model_.target, model_.target);
}

} // namespace cht
