// SPDX-License-Identifier: LGPL-2.1-or-later
// Generated video sequences with exact ground truth: a textured background, multi-coloured
// targets moving with known motion, and noise. Used by the tests, the demo and the benchmark.
#pragma once

#include <cstdint>
#include <vector>

#include "colorhisttrack/image.h"
#include "colorhisttrack/types.h"

namespace cht::synth
{

struct Rgb8 {
    std::uint8_t r, g, b;
};

struct TargetSpec {
    int width = 40;
    int height = 60;
    double x0 = 60; // top-left corner at frame 0
    double y0 = 60;
    double vx = 2.0; // pixels per frame
    double vy = 1.0;
    double wobbleX = 0.0; // amplitude of a sinusoid added to the motion, pixels
    double wobbleY = 0.0;
    double wobblePeriod = 50.0; // frames
    // Size over time: scale(t) = 1 + growth * sin(pi t / frames) (grows and shrinks back),
    // applied to width and height with separate factors so the aspect can change too.
    double growthX = 0.0;
    double growthY = 0.0;
    // Horizontal bands of colour from top to bottom.
    std::vector<Rgb8> colors = {{210, 40, 40}, {245, 205, 40}, {40, 70, 210}};
    // true: the target bounces off the frame's edges; false: it may leave the frame (its
    // ground truth is then the part inside, or empty).
    bool bounce = true;
    // Frames [occludedFrom, occludedTo) the target is hidden (not drawn).
    int occludedFrom = -1;
    int occludedTo = -1;
};

struct SequenceSpec {
    int width = 360;
    int height = 288;
    int frames = 60;
    std::uint32_t seed = 1;
    int noise = 6; // amplitude of per-frame pixel noise, grey levels
    int backgroundCell = 24; // size of the background's texture cells, pixels
    std::vector<TargetSpec> targets;
};

// A scene with `count` targets of different colours spread over the frame.
SequenceSpec defaultScene(int width, int height, int frames, int count, std::uint32_t seed);

// The long-term scenes (the benchmark's gen-leave and gen-hide), made of a one-target
// defaultScene of 360x288 and 120 frames: its target becomes 40x60 and a look-alike of the
// same colours is added as target 1.
// Leaving and coming back: the target swings out of the right edge (about 13 frames wholly
// outside) and back, while the look-alike stands still in the top left corner.
void makeLeaveAndReturn(SequenceSpec &spec);
// Hidden while a look-alike passes: the target, moving right at 1 px a frame, vanishes for
// frames 40-59, and during them the look-alike crosses its place right to left at 4 px a frame.
void makeHiddenLookalike(SequenceSpec &spec);

class SequenceGenerator
{
public:
    explicit SequenceGenerator(SequenceSpec spec);

    const SequenceSpec &spec() const { return spec_; }
    // Ground-truth box of target `target` in frame `frame` (empty while it is occluded).
    Box truth(int target, int frame) const;
    // Packed RGB, stride 3 * width.
    void render(int frame, std::vector<std::uint8_t> &rgb) const;

private:
    Box geometry(int target, int frame) const;

    SequenceSpec spec_;
    std::vector<std::uint8_t> background_;
};

// Converts a packed RGB frame to another layout. For I420 and NV12 the planes are stored
// one after another with strides width and (width + 1) / 2 (I420) or width (NV12 UV);
// BT.601 limited range.
void convertFrame(const std::vector<std::uint8_t> &rgb, int width, int height, PixelFormat format,
    std::vector<std::uint8_t> &out);
// A view of a frame produced by convertFrame.
ImageView viewFrame(
    const std::vector<std::uint8_t> &data, int width, int height, PixelFormat format);

} // namespace cht::synth
