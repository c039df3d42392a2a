// SPDX-License-Identifier: LGPL-2.1-or-later
// colorhisttrack's command inbox: target changes from any thread (the roi property, action
// signals, the mouse, upstream command events) wait here, under a short lock of their own,
// until the streaming thread takes them at the start of the next frame. No call waits for a
// frame to be tracked.
#pragma once

#include <cstddef>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "chtboxrequest.h"
#include "chtdrag.h"
#include "chtmutex.h"
#include "colorhisttrack/types.h"

namespace chtgst
{

// Parses the roi property: boxes "x,y,width,height" separated by ';', either all in pixels
// (integers, cht::parseBoxList) or all normalised to the frame: every value written with a
// decimal point and within 0..1, x + width and y + height at most 1 ("0.25,0.4,0.1,0.2").
// A string mixing the two is refused. On failure returns nullopt with `error` saying which box
// and which value is wrong.
std::optional<std::vector<BoxRequest>> parseRoi(const std::string &text, std::string *error);

struct Command {
    enum class Kind { Add, Remove, Clear } kind = Kind::Add;
    std::uint32_t id = 0; // Add: the new target's id; Remove: the target's
    BoxRequest box; // Add
    std::string origin; // for the log: "roi", "signal", "mouse", "event", ...
    std::uint32_t requestId = 0; // Add: the sender's request id to echo back (0 = none)
};

using TargetBoxes = std::vector<std::pair<std::uint32_t, cht::Box>>;

class CommandInbox
{
public:
    // Replaces every target with `boxes` (the roi property), which get the next ids. Only the
    // latest replacement counts: commands queued before it are dropped, since it would undo
    // them, and nothing is learned for a replacement that was replaced before a frame came.
    void replace(std::vector<BoxRequest> boxes, const std::string &origin = "roi");
    void replace(const std::vector<cht::Box> &boxes, const std::string &origin = "roi");
    // Queues a new target; returns its id, or 0 with `problem` set when the box is empty,
    // (once a frame has been seen) lies outside the frame, or the targets present and queued
    // already reach the max-targets bound. `requestId` travels with the command to the
    // streaming thread (see Command).
    std::uint32_t add(const BoxRequest &box, const std::string &origin, std::string *problem,
        std::uint32_t requestId = 0);
    // The max-targets bound add() checks. The element checks it again when it applies the
    // commands (a drag is only checked there, and a queued removal may not take place).
    void setMaxTargets(std::size_t maxTargets);
    // Queues the removal of target `id`; false when no such target exists or waits.
    bool remove(std::uint32_t id, const std::string &origin);
    void clear(const std::string &origin);

    // A mouse button event (navigation), in frame pixels. Returns the command it queued, if
    // any, for the log.
    Drag::Action pointerPress(int button, double x, double y);
    Drag::Action pointerRelease(int button, double x, double y);

    // Streaming thread: the queued commands in order, a replacement expanded into Clear and
    // Adds. The queue is empty afterwards.
    std::vector<Command> take();
    // Streaming thread: a fresh id for a target it starts itself (an upstream seed).
    std::uint32_t newId();
    // Streaming thread, after each frame: the targets now present and the frame size, which
    // remove(), right-clicks and targetCount() go by.
    void publish(TargetBoxes boxes, int frameWidth, int frameHeight);
    std::size_t targetCount() const;
    // Nothing queued, nothing known, ids from 1 again (stream stopped).
    void reset();

private:
    mutable Mutex mutex_; // guards everything below; never held while tracking or posting
    std::vector<Command> queue_ CHT_GUARDED_BY(mutex_);
    bool replacing_ CHT_GUARDED_BY(mutex_) = false; // queue_ starts with the latest replacement ...
    std::vector<BoxRequest> replacement_ CHT_GUARDED_BY(mutex_); // ... of these boxes
    std::string replacementOrigin_ CHT_GUARDED_BY(mutex_);
    std::uint32_t replacementFirstId_ CHT_GUARDED_BY(mutex_) = 1; // the id of replacement_[0]
    std::uint32_t nextId_ CHT_GUARDED_BY(mutex_)
        = 1; // ids count up from 1 and are never reused within a stream
    TargetBoxes published_ CHT_GUARDED_BY(mutex_);
    int frameWidth_ CHT_GUARDED_BY(mutex_) = 0;
    int frameHeight_ CHT_GUARDED_BY(mutex_) = 0;
    std::size_t maxTargets_ CHT_GUARDED_BY(mutex_) = SIZE_MAX;
    Drag drag_ CHT_GUARDED_BY(mutex_);

    // The targets there will be once the queue is applied (mutex_ held).
    std::size_t expectedTargets() const CHT_REQUIRES(mutex_);
};

} // namespace chtgst
