// SPDX-License-Identifier: LGPL-2.1-or-later
// The command inbox: coalescing, ids and the checks a command gets before it is queued.
#include "chtinbox.h"

#include <glib.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "colorhisttrack/boxlist.h"

namespace chtgst
{

std::optional<std::vector<BoxRequest>> parseRoi(const std::string &text, std::string *error)
{
    if (text.find('.') == std::string::npos) {
        auto boxes = cht::parseBoxList(text, error);
        if (!boxes)
            return std::nullopt;
        std::vector<BoxRequest> out;
        for (const cht::Box &b : *boxes)
            out.push_back(BoxRequest::pixels(b));
        return out;
    }
    static const char *const kFields[] = {"x", "y", "width", "height"};
    auto fail = [&](int index, const std::string &item, const std::string &why) {
        if (error)
            *error = "box " + std::to_string(index) + " \"" + item + "\": " + why;
        return std::nullopt;
    };
    std::vector<BoxRequest> out;
    gchar **items = g_strsplit(text.c_str(), ";", -1);
    std::vector<std::string> parts;
    for (gchar **i = items; *i; ++i)
        parts.emplace_back(*i);
    g_strfreev(items);
    if (!parts.empty() && g_strstrip(parts.back().data())[0] == '\0')
        parts.pop_back(); // a trailing ';' as the pixel syntax allows
    for (std::size_t n = 0; n < parts.size(); ++n) {
        const int index = static_cast<int>(n) + 1;
        gchar *item = g_strstrip(g_strdup(parts[n].c_str()));
        const std::string itemText = item;
        g_free(item);
        gchar **fields = g_strsplit(itemText.c_str(), ",", -1);
        const guint count = g_strv_length(fields);
        double v[4] = {};
        std::string problem;
        for (guint f = 0; f < count && f < 4 && problem.empty(); ++f) {
            gchar *field = g_strstrip(fields[f]);
            gchar *end = nullptr;
            v[f] = g_ascii_strtod(field, &end);
            if (!*field || *end || !std::isfinite(v[f]))
                problem = std::string(kFields[f]) + " is not a number";
            else if (!std::strchr(field, '.'))
                problem = std::string(kFields[f]) + " " + field
                    + " has no decimal point: pixel and normalised values cannot be mixed";
            else if (v[f] < 0.0 || v[f] > 1.0)
                problem = std::string(kFields[f]) + " " + field + " is outside 0..1";
        }
        g_strfreev(fields);
        if (count != 4)
            return fail(index, itemText, "does not have the form x,y,width,height");
        if (!problem.empty())
            return fail(index, itemText, problem);
        if (v[2] <= 0.0 || v[3] <= 0.0)
            return fail(index, itemText, "width and height must be positive");
        if (v[0] + v[2] > 1.0 + 1e-9 || v[1] + v[3] > 1.0 + 1e-9)
            return fail(
                index, itemText, "the box reaches past the frame (x + width or y + height > 1)");
        out.push_back(BoxRequest{v[0], v[1], v[2], v[3], true});
    }
    return out;
}

void CommandInbox::replace(const std::vector<cht::Box> &boxes, const std::string &origin)
{
    std::vector<BoxRequest> requests;
    for (const cht::Box &b : boxes)
        requests.push_back(BoxRequest::pixels(b));
    replace(std::move(requests), origin);
}

void CommandInbox::replace(std::vector<BoxRequest> boxes, const std::string &origin)
{
    chtgst::MutexLocker lock(mutex_);
    queue_.clear();
    // The ids of a replacement that never reached a frame were seen by nobody: when no id was
    // handed out since, the new replacement takes them again.
    if (replacing_ && nextId_ == replacementFirstId_ + replacement_.size())
        nextId_ = replacementFirstId_;
    replacing_ = true;
    replacement_ = std::move(boxes);
    replacementOrigin_ = origin;
    replacementFirstId_ = nextId_;
    nextId_ += static_cast<std::uint32_t>(replacement_.size());
}

std::uint32_t CommandInbox::add(const BoxRequest &request, const std::string &origin,
    std::string *problem, std::uint32_t requestId)
{
    chtgst::MutexLocker lock(mutex_);
    const bool sized = frameWidth_ > 0 && frameHeight_ > 0;
    // Pixel coordinates must fit an int, normalised ones a sane multiple of the frame.
    const double limit = request.normalized ? 1e3 : 1e9;
    for (double v : {request.x, request.y, request.width, request.height})
        if (!(std::fabs(v) <= limit)) {
            if (problem)
                *problem = "the box has a coordinate (" + std::to_string(v)
                    + ") that is not a number or out of range";
            return 0;
        }
    // A normalised box cannot be checked before the frame size is known; it is checked when
    // it is applied.
    if (!request.normalized || sized) {
        const cht::Box box = request.normalized ? request.toPixels(frameWidth_, frameHeight_)
                                                : request.toPixels(0, 0);
        if (box.empty()) {
            if (problem)
                *problem = "the box " + cht::formatBoxList({box}) + " is empty";
            return 0;
        }
        if (sized && cht::intersect(box, cht::Box{0, 0, frameWidth_, frameHeight_}).empty()) {
            if (problem)
                *problem = "the box " + cht::formatBoxList({box}) + " lies outside the "
                    + std::to_string(frameWidth_) + "x" + std::to_string(frameHeight_) + " frame";
            return 0;
        }
    }
    if (expectedTargets() >= maxTargets_) {
        if (problem)
            *problem = "max-targets (" + std::to_string(maxTargets_)
                + ") targets are tracked or queued already";
        return 0;
    }
    const std::uint32_t id = nextId_++;
    queue_.push_back(Command{Command::Kind::Add, id, request, origin, requestId});
    return id;
}

void CommandInbox::setMaxTargets(std::size_t maxTargets)
{
    chtgst::MutexLocker lock(mutex_);
    maxTargets_ = maxTargets;
}

std::size_t CommandInbox::expectedTargets() const
{
    std::size_t n = replacing_ ? replacement_.size() : published_.size();
    for (const Command &c : queue_) {
        if (c.kind == Command::Kind::Clear)
            n = 0;
        else if (c.kind == Command::Kind::Add)
            ++n;
        else if (n > 0)
            --n;
    }
    return n;
}

bool CommandInbox::remove(std::uint32_t id, const std::string &origin)
{
    chtgst::MutexLocker lock(mutex_);
    bool known = std::any_of(
        published_.begin(), published_.end(), [id](const auto &b) { return b.first == id; });
    // A target still waiting for its first frame is simply taken out of the queue.
    const auto it = std::find_if(queue_.begin(), queue_.end(),
        [id](const Command &c) { return c.kind == Command::Kind::Add && c.id == id; });
    if (it != queue_.end()) {
        queue_.erase(it);
        known = true;
    }
    if (known)
        queue_.push_back(Command{Command::Kind::Remove, id, {}, origin});
    return known;
}

void CommandInbox::clear(const std::string &origin)
{
    chtgst::MutexLocker lock(mutex_);
    // Like a replacement by nothing, except that the roi property is left as it is.
    queue_.clear();
    replacing_ = false;
    replacement_.clear();
    queue_.push_back(Command{Command::Kind::Clear, 0, {}, origin});
}

Drag::Action CommandInbox::pointerPress(int button, double x, double y)
{
    chtgst::MutexLocker lock(mutex_);
    Drag::Action action = drag_.press(button, x, y, published_);
    if (action.kind == Drag::Action::Kind::Remove)
        queue_.push_back(Command{Command::Kind::Remove, action.id, {}, "mouse"});
    return action;
}

Drag::Action CommandInbox::pointerRelease(int button, double x, double y)
{
    chtgst::MutexLocker lock(mutex_);
    Drag::Action action = drag_.release(button, x, y);
    if (action.kind == Drag::Action::Kind::Add) {
        action.id = nextId_++;
        queue_.push_back(
            Command{Command::Kind::Add, action.id, BoxRequest::pixels(action.box), "mouse"});
    }
    return action;
}

std::vector<Command> CommandInbox::take()
{
    chtgst::MutexLocker lock(mutex_);
    std::vector<Command> out;
    if (replacing_) {
        out.reserve(replacement_.size() + 1 + queue_.size());
        out.push_back(Command{Command::Kind::Clear, 0, {}, replacementOrigin_});
        std::uint32_t id = replacementFirstId_;
        for (const BoxRequest &b : replacement_)
            out.push_back(Command{Command::Kind::Add, id++, b, replacementOrigin_});
        replacing_ = false;
        replacement_.clear();
    }
    for (Command &c : queue_)
        out.push_back(std::move(c));
    queue_.clear();
    return out;
}

std::uint32_t CommandInbox::newId()
{
    chtgst::MutexLocker lock(mutex_);
    return nextId_++;
}

void CommandInbox::publish(TargetBoxes boxes, int frameWidth, int frameHeight)
{
    chtgst::MutexLocker lock(mutex_);
    published_ = std::move(boxes);
    frameWidth_ = frameWidth;
    frameHeight_ = frameHeight;
}

std::size_t CommandInbox::targetCount() const
{
    chtgst::MutexLocker lock(mutex_);
    return published_.size();
}

void CommandInbox::reset()
{
    chtgst::MutexLocker lock(mutex_);
    queue_.clear();
    replacing_ = false;
    replacement_.clear();
    nextId_ = 1;
    published_.clear();
    frameWidth_ = frameHeight_ = 0;
    drag_.reset();
}

} // namespace chtgst
