# SPDX-License-Identifier: LGPL-2.1-or-later
# Parts used by more than one element: the video frame views, the ROI-meta walker (colorhisttrack,
# tileservo, weightoverlay), the box request and its rounding (colorhisttrack, mavlinkcamera)
# and the serial line (tileservo, mavlinkcamera). A static library that
# each plugin module links once; it registers no GType, so a test binary may link it beside a
# loaded plugin.
chtcommon_lib = static_library('chtcommon',
  'videoview.cpp', 'chtroiwalk.cpp', 'chtboxrequest.cpp', 'chtserial.cpp', 'chtwarnings.cpp',
  dependencies : [core_dep, chtmeta_dep, gst_dep, gstvideo_dep],
  gnu_symbol_visibility : 'hidden',
  pic : true)
chtcommon_dep = declare_dependency(link_with : chtcommon_lib,
  include_directories : include_directories('.'),
  dependencies : [core_dep, chtmeta_dep, gst_dep, gstvideo_dep])
