# SPDX-License-Identifier: LGPL-2.1-or-later
# colorhisttrack: colour-histogram tracking (Mueller & Mueller, Fraunhofer IOSB) as GStreamer elements.
project('colorhisttrack', 'cpp',
  version : '0.1.0',
  license : 'LGPL-2.1-or-later',
  meson_version : '>= 0.63',
  default_options : [
    'cpp_std=c++17',
    'warning_level=2',
    'buildtype=release',
    'b_ndebug=if-release',
  ])

cpp = meson.get_compiler('cpp')
# No fused multiply-add contraction anywhere (GCC's default for C++ is -ffp-contract=fast): on
# aarch64, which has FMA, GCC fused a*b+c differently in an optimised path and its plain
# reference, and the tests that compare them exactly failed under qemu. x86-64 without -mfma
# has no FMA, so nothing changes there; every architecture now rounds the same products.
add_project_arguments(cpp.get_supported_arguments('-ffp-contract=off'), language : 'cpp')
thread_dep = dependency('threads')

# The core comes first, before any GStreamer or GLib dependency object exists, so that
# core/meson.build cannot link one by accident (meson rejects an unknown variable).
subdir('core')

# libFuzzer targets over the core alone (scripts/fuzz.sh).
if get_option('fuzz').enabled()
  subdir('tests/fuzz')
endif

gst_req = '>= 1.22'
gst_dep = dependency('gstreamer-1.0', version : gst_req, required : get_option('gst'))
gstbase_dep = dependency('gstreamer-base-1.0', version : gst_req, required : get_option('gst'))
gstvideo_dep = dependency('gstreamer-video-1.0', version : gst_req, required : get_option('gst'))
gstcheck_dep = dependency('gstreamer-check-1.0', version : gst_req,
  required : get_option('tests').enabled() and get_option('gst').enabled())
gtest_dep = dependency('gtest', main : true, required : get_option('tests'))
# OpenCV is for weightoverlay (its own module), the sequence generator and the benchmark only;
# the plugin with the four other elements builds without it (-Dopencv=disabled, or none found).
# Without it opencv_dep is a disabler: the chtoverlay module and every target or test that
# names it drop out of the build, and no gst/ file needs to know.
opencv_dep = dependency('opencv4', version : '>= 4.5', required : get_option('opencv'))
have_opencv = opencv_dep.found()
if not have_opencv
  opencv_dep = disabler()
endif

build_gst = gst_dep.found() and gstbase_dep.found() and gstvideo_dep.found()
plugins_install_dir = get_option('libdir') / 'gstreamer-1.0'

if build_gst
  subdir('gst')
endif

subdir('bench')

chtgen = disabler()
if not get_option('examples').disabled()
  subdir('examples')
endif

if gtest_dep.found()
  subdir('tests')
endif

# The typelib is optional under -Dintrospection=auto: say so when it is skipped, and why.
if not build_gst
  introspection_summary = 'no (no GStreamer plugin)'
elif chtmeta_gir.length() > 0
  introspection_summary = 'yes (GstCht-1.0 .gir and .typelib)'
elif get_option('introspection').disabled()
  introspection_summary = 'no (-Dintrospection=disabled)'
else
  introspection_summary = 'no: gobject-introspection-1.0 not found, GstCht-1.0 typelib skipped (install gobject-introspection and libgirepository1.0-dev)'
endif

summary({
  'GStreamer plugin' : build_gst,
  'Introspection' : introspection_summary,
  'OpenCV (weightoverlay, generator)' : have_opencv ? 'yes' : 'no: weightoverlay, the sequence generator and the tests that need them skipped',
  'Tests (GoogleTest)' : gtest_dep.found(),
  'Element tests (gstreamer-check)' : gstcheck_dep.found(),
  'Benchmark (OpenCV tracking)' : has_tracking,
  'Plugin install dir' : get_option('prefix') / plugins_install_dir,
}, section : 'colorhisttrack')
