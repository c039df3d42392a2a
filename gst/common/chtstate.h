// SPDX-License-Identifier: LGPL-2.1-or-later
// A target's state by name, one place for every output (the tracking meta, the bus message, the
// ROI parameters, the published JSON): the nick of the meta's registered GstChtTrackState,
// "tracking" or "lost".
#pragma once

#include "colorhisttrack/tracker.h"
#include "gstchttrackmeta.h"

namespace chtgst
{

inline GstChtTrackState trackState(cht::TargetState state)
{
    return state == cht::TargetState::Lost ? GST_CHT_TRACK_STATE_LOST
                                           : GST_CHT_TRACK_STATE_TRACKING;
}

inline const char *trackStateName(GstChtTrackState state)
{
    auto *klass = static_cast<GEnumClass *>(g_type_class_ref(GST_TYPE_CHT_TRACK_STATE));
    const GEnumValue *value = g_enum_get_value(klass, state);
    const char *nick = value ? value->value_nick : nullptr; // static strings: outlive the ref
    g_type_class_unref(klass);
    return nick ? nick : "tracking";
}

inline const char *trackStateName(cht::TargetState state)
{
    return trackStateName(trackState(state));
}

} // namespace chtgst
