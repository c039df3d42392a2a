// SPDX-License-Identifier: LGPL-2.1-or-later
// An element's enum GType, registered the GLib way (once, thread-safe, g_enum_register_static)
// from its values, so that no element writes the registration out by hand:
//   CHT_DEFINE_ENUM_TYPE(gst_foo_mode_get_type, "GstFooMode",
//       {GST_FOO_MODE_A, "What A does", "a"}, {GST_FOO_MODE_B, "What B does", "b"})
// Each value is {value, description (gst-inspect-1.0's text), nick (what a launch line says)}.
#pragma once

#include <glib-object.h>

#define CHT_DEFINE_ENUM_TYPE(function, typeName, ...)                                              \
    GType function(void)                                                                           \
    {                                                                                              \
        static GType type = 0;                                                                     \
        static const GEnumValue values[] = {__VA_ARGS__, {0, nullptr, nullptr}};                   \
        if (g_once_init_enter(&type))                                                              \
            g_once_init_leave(&type, g_enum_register_static(typeName, values));                    \
        return type;                                                                               \
    }
