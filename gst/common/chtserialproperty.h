// SPDX-License-Identifier: LGPL-2.1-or-later
// The baud-rate property of the serial elements (tileservo, mavlinkcamera): a guint of the
// standard rates only, 1200 to 921600. One row for both: the same range, the same check, the
// same refusal ("baud-rate N refused: not a standard rate; keeping M", detail the rates).
#pragma once

#include <string>

#include "chtproperty.h"
#include "chtserial.h"

namespace chtgst
{

template <typename S, typename F> PropertyRow<S> baudRateRow(const char *blurb, F field)
{
    return {"baud-rate", "Baud rate", blurb,
        [=](const char *n, const char *k, const char *b, GParamFlags flags) {
            return g_param_spec_uint(n, k, b, chtserial::kMinRate, chtserial::kMaxRate,
                field(rows::defaults<S>()), flags);
        },
        [=](S &s, const GValue *v, Refusal *refusal) {
            const guint rate = g_value_get_uint(v);
            if (!chtserial::isStandardRate(rate)) {
                refusal->text = "baud-rate " + std::to_string(rate)
                    + " refused: not a standard rate; keeping " + std::to_string(field(s));
                refusal->detail = std::string("use ") + chtserial::standardRates();
                return false;
            }
            field(s) = rate;
            return true;
        },
        [=](const S &s, GValue *v) { g_value_set_uint(v, field(s)); }, {}};
}

} // namespace chtgst
