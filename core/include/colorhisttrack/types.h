// SPDX-License-Identifier: LGPL-2.1-or-later
// Basic value types of the tracking core: boxes and the status a core call returns.
#pragma once

#include <climits>
#include <string>
#include <utility>

namespace cht
{

// An axis-aligned box in pixel coordinates, 0-based; covers x..x+width-1 and y..y+height-1.
// In the paper's notation (eq. 2) l = x, r = x + width - 1, u = y, d = y + height - 1.
// Boxes can come from upstream ROI meta with any coordinates: the arithmetic below is done in
// 64 bits, and a result that does not fit an int saturates at its ends instead of wrapping.
struct Box {
    int x = 0;
    int y = 0;
    int width = 0;
    int height = 0;

    int left() const { return x; }
    int top() const { return y; }
    int right() const { return saturate(static_cast<long long>(x) + width - 1); }
    int bottom() const { return saturate(static_cast<long long>(y) + height - 1); }
    bool empty() const { return width <= 0 || height <= 0; }
    long long area() const { return empty() ? 0 : static_cast<long long>(width) * height; }
    double centerX() const { return x + width / 2.0; }
    double centerY() const { return y + height / 2.0; }
    bool operator==(const Box &o) const
    {
        return x == o.x && y == o.y && width == o.width && height == o.height;
    }
    bool operator!=(const Box &o) const { return !(*this == o); }

    static int saturate(long long v)
    {
        return v > INT_MAX ? INT_MAX : v < INT_MIN ? INT_MIN : static_cast<int>(v);
    }
};

// Intersection of two boxes (empty box with width/height 0 if they do not overlap).
Box intersect(const Box &a, const Box &b);
// The box grown by `by` pixels on every side (the outer rectangle of eq. 6); each field
// saturates at the ends of int.
Box expand(const Box &box, int by);
// True if `inner` lies completely inside `outer`.
bool contains(const Box &outer, const Box &inner);
// Intersection over union, 0 when either box is empty.
double overlap(const Box &a, const Box &b);

enum class StatusCode {
    Ok,
    InvalidArgument,
    EmptyBox,
    BoxOutsideImage,
    UnsupportedFormat,
    ImageMismatch,
    NotInitialized,
};

// The result of a core call. No exception leaves the core; failures come back as a Status
// whose message names the offending value.
class Status
{
public:
    Status() = default;
    Status(StatusCode code, std::string message)
        : code_(code)
        , message_(std::move(message))
    {
    }
    static Status ok() { return {}; }

    bool isOk() const { return code_ == StatusCode::Ok; }
    explicit operator bool() const { return isOk(); }
    StatusCode code() const { return code_; }
    const std::string &message() const { return message_; }

private:
    StatusCode code_ = StatusCode::Ok;
    std::string message_;
};

} // namespace cht
