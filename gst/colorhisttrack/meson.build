# SPDX-License-Identifier: LGPL-2.1-or-later
# The colorhisttrack element and the parts it is glued from (property table, command inbox, drag
# logic, reporter, live-source budget): the parts are a static library that the unit tests link
# without a harness; the element's own file goes into the plugin module (gst/meson.build).
chtparts_lib = static_library('chtparts',
  'chtdebug.cpp', 'chtdrag.cpp', 'chtinbox.cpp', 'chtproperties.cpp', 'chtreporter.cpp', 'chtlive.cpp',
  dependencies : [chtcommon_dep, gstbase_dep],
  gnu_symbol_visibility : 'hidden',
  pic : true)
chtparts_dep = declare_dependency(link_with : chtparts_lib,
  include_directories : include_directories('.'),
  dependencies : [chtcommon_dep, gstbase_dep])
colorhisttrack_sources = files('gstcolorhisttrack.cpp')
