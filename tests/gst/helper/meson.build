# SPDX-License-Identifier: LGPL-2.1-or-later
# A test-only plugin (never installed): chtroitotrack, tracking meta from ROI meta.
chttesthelper = library('gstchttesthelper', 'gstchttesthelper.cpp',
  cpp_args : ['-DPACKAGE="colorhisttrack-tests"', '-DPACKAGE_ORIGIN="@0@"'.format(plugin_origin)],
  dependencies : [chtmeta_dep, gst_dep, gstbase_dep, gstvideo_dep],
  gnu_symbol_visibility : 'hidden')
chttesthelper_dir = meson.current_build_dir()
