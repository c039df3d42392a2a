// SPDX-License-Identifier: LGPL-2.1-or-later
// Opening a serial line the way the elements want it: non-blocking, raw 8N1, no flow control,
// at a standard baud rate (shared by tileservo and mavlinkcamera).
#pragma once

#include <string>

namespace chtserial
{

// The slowest and fastest standard rates, bit/s.
inline constexpr unsigned kMinRate = 1200;
inline constexpr unsigned kMaxRate = 921600;

// Whether `rate` (bit/s) is one of the standard rates below.
bool isStandardRate(unsigned rate);

// The standard rates as a human-readable list, for error messages.
const char *standardRates();

// Opens `path` non-blocking with `accessMode` (O_WRONLY or O_RDWR); a terminal is set to raw
// 8N1 without flow control at `rate`, which must be standard. Returns the descriptor, or -1
// with errno set and `call` naming the call that failed.
int openSerial(const std::string &path, int accessMode, unsigned rate, const char **call);

} // namespace chtserial
