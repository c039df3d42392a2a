# SPDX-License-Identifier: LGPL-2.1-or-later
# The GStreamer plugin: links the core through core_dep plus the gst dependencies.
# The fingerprint and tracking metas and the colorhisttrack-command event live in a small shared
# library of their own so that applications can use them (a plugin module cannot be linked
# against). The command event is not part of the introspected API (GstCht-1.0).
chtmeta_sources = files('gstchtfingerprintmeta.cpp', 'gstchttrackmeta.cpp')
chtmeta_headers = files('gstchtfingerprintmeta.h', 'gstchttrackmeta.h')
chtmeta_lib = library('gstcolorhisttrackmeta-1.0', chtmeta_sources, 'chtcommand.cpp',
  dependencies : [gst_dep, gstvideo_dep],
  version : meson.project_version(),
  install : true)
chtmeta_dep = declare_dependency(link_with : chtmeta_lib,
  include_directories : include_directories('.'),
  dependencies : [gst_dep, gstvideo_dep])
pkg = import('pkgconfig')
pkg.generate(chtmeta_lib,
  name : 'gstreamer-colorhisttrack-meta-1.0',
  description : 'Colour fingerprint and tracking metadata of the colorhisttrack GStreamer plugin',
  # Cflags -I${includedir}/gstreamer-1.0, as GStreamer's own libraries: users write
  # #include <gst/colorhisttrack/gstchttrackmeta.h>, never a bare header name.
  subdirs : 'gstreamer-1.0',
  requires : ['gstreamer-1.0', 'gstreamer-video-1.0'])

# The parts the elements are glued from (property table, command inbox, drag logic, reporter,
# ROI-meta walker, frame views): a static library that the unit tests link without a harness.
chtparts_lib = static_library('chtparts',
  'chtdrag.cpp', 'chtinbox.cpp', 'chtproperties.cpp', 'chtreporter.cpp', 'chtroiwalk.cpp',
  'videoview.cpp', 'chtlive.cpp',
  dependencies : [core_dep, chtmeta_dep, gst_dep, gstbase_dep, gstvideo_dep],
  gnu_symbol_visibility : 'hidden',
  pic : true)
chtparts_dep = declare_dependency(link_with : chtparts_lib,
  include_directories : include_directories('.'),
  dependencies : [core_dep, chtmeta_dep, gst_dep, gstbase_dep, gstvideo_dep])

gio_dep = dependency('gio-2.0')
# Two plugin modules: colorhisttrack (colorhisttrack, tileservo, chtmetapublish) needs no OpenCV
# at run time; chtoverlay (weightoverlay) draws with OpenCV.

# The MAVLink 2 framing and messages, and the camera's state machines (track command, ground
# stations, status schedule), without GStreamer, so that they have plain unit tests and a
# fuzz target.
# SHA-256 for message signing comes from GLib's GChecksum.
glib_dep = dependency('glib-2.0')
chtmavlink_lib = static_library('chtmavlink', 'chtmavlink.cpp', 'chtmavlinkcamera.cpp',
  dependencies : [glib_dep],
  pic : true)
chtmavlink_dep = declare_dependency(link_with : chtmavlink_lib, dependencies : [glib_dep],
  include_directories : include_directories('.'))

plugin_sources = files(
  'gstchtmetapublish.cpp',
  'gstcolorhisttrack.cpp',
  'chtserial.cpp',
  'gstmavlinkcamera.cpp',
  'gsttileservo.cpp',
  'plugin.cpp',
)
plugin_cpp_args = [
  '-DPACKAGE_VERSION="@0@"'.format(meson.project_version()),
  '-DPACKAGE="colorhisttrack"',
]
gstcolorhisttrack = library('gstcolorhisttrack', plugin_sources,
  cpp_args : plugin_cpp_args,
  dependencies : [chtparts_dep, chtmavlink_dep, gst_dep, gstbase_dep, gstvideo_dep, gio_dep],
  gnu_symbol_visibility : 'hidden',
  install : true,
  install_dir : plugins_install_dir)
gstchtoverlay = library('gstchtoverlay', 'gstweightoverlay.cpp', 'overlayplugin.cpp',
  cpp_args : plugin_cpp_args,
  dependencies : [chtparts_dep, gst_dep, gstbase_dep, gstvideo_dep, opencv_dep],
  gnu_symbol_visibility : 'hidden',
  install : true,
  install_dir : plugins_install_dir)
chtmeta_include_subdir = 'gstreamer-1.0' / 'gst' / 'colorhisttrack'
install_headers(chtmeta_headers, 'chtcommand.h', subdir : chtmeta_include_subdir)

# GObject introspection of the meta library (GstCht-1.0), so Python and other bindings read
# both metas: `gi.require_version("GstCht", "1.0")`.
gir_dep = dependency('gobject-introspection-1.0', required : get_option('introspection'))
chtmeta_gir = []
if gir_dep.found()
  gnome = import('gnome')
  chtmeta_gir = gnome.generate_gir(chtmeta_lib,
    sources : [chtmeta_headers, chtmeta_sources],
    namespace : 'GstCht',
    nsversion : '1.0',
    identifier_prefix : 'GstCht',
    symbol_prefix : ['gst_cht', 'gst'],
    includes : ['Gst-1.0'],
    header : 'gst/colorhisttrack/gstchttrackmeta.h',
    export_packages : 'gstreamer-colorhisttrack-meta-1.0',
    dependencies : [gst_dep, gstvideo_dep],
    # The scanner's dumper calls the *_get_type functions; meta API types need gst_init first
    # (as GStreamer's own libraries do it).
    extra_args : ['--quiet', '--c-include=gst/colorhisttrack/gstchtfingerprintmeta.h',
                  '--add-init-section=extern void gst_init(gint*,gchar**);' +
                  'g_setenv("GST_REGISTRY_DISABLE", "yes", TRUE); gst_init(NULL,NULL);'],
    fatal_warnings : true,
    install : true)
endif

plugin_dir = meson.current_build_dir()
devenv = environment()
devenv.prepend('GST_PLUGIN_PATH', plugin_dir)
# Python finds the GstCht-1.0 typelib and its library in the build tree:
# meson devenv -C build /usr/bin/python3 examples/read-track-meta.py
devenv.prepend('GI_TYPELIB_PATH', plugin_dir)
devenv.prepend('LD_LIBRARY_PATH', plugin_dir)
meson.add_devenv(devenv)
