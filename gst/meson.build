# SPDX-License-Identifier: LGPL-2.1-or-later
# The GStreamer side, one folder per piece (docs/layout in README.md):
#   meta/            the installed meta library: fingerprint and tracking metas, command event
#   common/          parts more than one element uses: frame views, ROI walker, serial line
#   colorhisttrack/  the tracker element and its parts (property table, inbox, drag, reporter)
#   tileservo/, metapublish/, mavlinkcamera/ (with the MAVLink library), weightoverlay/
# Dependencies run one way: meta <- common <- element parts <- element <- plugin module. The
# installed outputs (meta library, typelib, the two plugin modules) are declared here, so that
# they land in build/gst (GST_PLUGIN_PATH=build/gst, GI_TYPELIB_PATH=build/gst).
subdir('meta')
chtmeta_lib = library('gstcolorhisttrackmeta-1.0', chtmeta_sources, chtmeta_command_sources,
  dependencies : [gst_dep, gstvideo_dep],
  include_directories : chtmeta_inc,
  version : meson.project_version(),
  install : true)
chtmeta_dep = declare_dependency(link_with : chtmeta_lib,
  include_directories : chtmeta_inc,
  dependencies : [gst_dep, gstvideo_dep])
pkg = import('pkgconfig')
pkg.generate(chtmeta_lib,
  name : 'gstreamer-colorhisttrack-meta-1.0',
  description : 'Colour fingerprint and tracking metadata of the colorhisttrack GStreamer plugin',
  # Cflags -I${includedir}/gstreamer-1.0, as GStreamer's own libraries: users write
  # #include <gst/colorhisttrack/gstchttrackmeta.h>, never a bare header name.
  subdirs : 'gstreamer-1.0',
  requires : ['gstreamer-1.0', 'gstreamer-video-1.0'])

subdir('common')
subdir('colorhisttrack')
subdir('tileservo')
subdir('metapublish')
subdir('mavlinkcamera')
subdir('weightoverlay')

gio_dep = dependency('gio-2.0')
# Two plugin modules: colorhisttrack (colorhisttrack, tileservo, mavlinkcamera, chtmetapublish;
# plugin.cpp) needs no OpenCV at run time; chtoverlay (weightoverlay) draws with OpenCV.
plugin_sources = [files('plugin.cpp'), colorhisttrack_sources, tileservo_sources,
  metapublish_sources, mavlinkcamera_sources]
# The plugins' origin (gst-inspect-1.0's "Origin URL"), in one place: the project's home. It has
# no public one yet (README and debian/control name none), so GStreamer's own words for that
# rather than the address of the institute whose paper it implements; set it here once it has.
plugin_origin = 'Unknown package origin'
plugin_cpp_args = [
  '-DPACKAGE_VERSION="@0@"'.format(meson.project_version()),
  '-DPACKAGE="colorhisttrack"',
  '-DPACKAGE_ORIGIN="@0@"'.format(plugin_origin),
]
gstcolorhisttrack = library('gstcolorhisttrack', plugin_sources,
  cpp_args : plugin_cpp_args,
  include_directories : [tileservo_inc, metapublish_inc],
  dependencies : [chtparts_dep, chtmavlink_dep, gst_dep, gstbase_dep, gstvideo_dep, gio_dep],
  gnu_symbol_visibility : 'hidden',
  install : true,
  install_dir : plugins_install_dir)
# The overlay needs only the common parts (roisOf, the frame views), not colorhisttrack's.
gstchtoverlay = library('gstchtoverlay', weightoverlay_sources,
  cpp_args : plugin_cpp_args,
  dependencies : [chtcommon_dep, gst_dep, gstbase_dep, gstvideo_dep, opencv_dep],
  gnu_symbol_visibility : 'hidden',
  install : true,
  install_dir : plugins_install_dir)
chtmeta_include_subdir = 'gstreamer-1.0' / 'gst' / 'colorhisttrack'
install_headers(chtmeta_headers, chtmeta_command_headers, subdir : chtmeta_include_subdir)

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
