// SPDX-License-Identifier: LGPL-2.1-or-later
// chtbench's GStreamer side: decodes a sequence once per path (jpegdec/pngdec, videoconvert,
// an H.264 round trip) into buffers in memory, then runs a tracker element over them from an
// appsrc, timing it with pad probes and reading its boxes from the ROI meta.
#pragma once

#include <gst/gst.h>

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "metrics.h"

namespace chtbench
{

// Sets up GStreamer with this build's plugin (pluginDir first on the plugin path) and a
// private registry; checks that every element named in `needed` exists.
bool gstSetup(int *argc, char ***argv, const std::string &pluginDir, const std::string &registry,
    const std::vector<std::string> &needed, std::string *error);

// Encoded still images of one sequence, in order ("image/jpeg" or "image/png").
struct EncodedSequence {
    std::vector<std::vector<std::uint8_t>> images;
    std::string mime;
    int width = 0, height = 0;
};

// Decoded frames of one path, owned (unreffed on destruction).
class Frames
{
public:
    Frames() = default;
    Frames(const Frames &) = delete;
    Frames &operator=(const Frames &) = delete;
    Frames(Frames &&o) noexcept { *this = std::move(o); }
    Frames &operator=(Frames &&o) noexcept;
    ~Frames() { clear(); }
    void clear();

    GstCaps *caps = nullptr;
    std::vector<GstBuffer *> buffers;
    std::string format; // e.g. "RGB", "I420"
    int width = 0, height = 0;
    double decodeSeconds = 0;
};

// The GStreamer decode paths. "rgb", "i420", "nv12": the decoder's output through videoconvert
// into that format; "h264": RGB after an x264enc (tune=zerolatency, `kbps`) / avdec_h264 round
// trip. Frames [first, end) only.
bool isGstPath(const std::string &path);
int h264Kbps(int width, int height); // about 2 Mbit/s at 1280x720, scaled by the pixel count
std::string decodeDescription(const std::string &path, const EncodedSequence &seq);
std::optional<Frames> decode(
    const EncodedSequence &seq, const std::string &path, std::size_t first, std::string *error);

// Frames from a file through decodebin (e.g. vtest.avi), at most `maxFrames`, as RGB.
std::optional<Frames> decodeFile(const std::string &file, int maxFrames, std::string *error);
// Frames from packed RGB images in memory.
Frames fromRgb(const std::vector<std::vector<std::uint8_t>> &rgb, int width, int height);

// One tracker element with its properties ("name=value" pairs, GStreamer's string syntax).
struct ElementSpec {
    std::string factory; // "colorhisttrack" or "cvtracker"
    std::vector<std::pair<std::string, std::string>> props;
    bool needsRgb = false; // insert videoconvert ! video/x-raw,format=RGB before it
    // Called just before frame n is pushed (e.g. to emit add-target for a person first seen
    // on frame n); may be empty.
    std::function<void(GstElement *tracker, std::size_t n)> beforeFrame;
};

// One ROI meta of an output frame: its box and the track id colorhisttrack put in its
// "colorhisttrack" parameters (0 when it has none).
struct TaggedBox {
    unsigned id = 0;
    RectF box;
    double confidence = -1; // its "confidence" parameter, -1 when it has none
};

// Splits "a=1 b=two" into pairs; false (and `error`) on a word without '='.
bool parseProps(const std::string &text, std::vector<std::pair<std::string, std::string>> *out,
    std::string *error);

struct ElementRun {
    // One entry per frame pushed: the first ROI meta's box on the element's output buffer,
    // invalid when the buffer had none (or never came out).
    std::vector<RectF> boxes;
    std::vector<double> confidences; // of those boxes (-1 without a box or a confidence)
    std::vector<double> ms; // element time per frame: sink-pad probe to src-pad probe
    int boxesPerFrameMax = 0;
    std::vector<std::vector<TaggedBox>> all; // every ROI meta of each frame
};

// Runs `spec` over `frames` (appsrc ! [videoconvert ! RGB !] element ! fakesink), one buffer
// at a time. `timeoutSeconds` bounds the whole run.
std::optional<ElementRun> runElement(
    const Frames &frames, const ElementSpec &spec, double timeoutSeconds, std::string *error);

} // namespace chtbench
