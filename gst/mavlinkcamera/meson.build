# SPDX-License-Identifier: LGPL-2.1-or-later
# mavlinkcamera, and the MAVLink 2 framing and messages with the camera's state machines (track
# command, ground stations, status schedule) without GStreamer, so that they have plain unit
# tests and a fuzz target. SHA-256 for message signing comes from GLib's GChecksum.
glib_dep = dependency('glib-2.0')
chtmavlink_lib = static_library('chtmavlink', 'chtmavlink.cpp', 'chtmavlinkcamera.cpp',
  dependencies : [glib_dep],
  pic : true)
chtmavlink_dep = declare_dependency(link_with : chtmavlink_lib, dependencies : [glib_dep],
  include_directories : include_directories('.'))
mavlinkcamera_sources = files('gstmavlinkcamera.cpp')
