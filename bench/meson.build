# SPDX-License-Identifier: LGPL-2.1-or-later
# The benchmark: OTB metrics (a plain library, unit-tested) and chtbench, which runs the
# colorhisttrack element and cvtracker through GStreamer decode paths and OpenCV's trackers on
# the imread path. bench/plots.py draws the plots from chtbench's JSON.
metrics_lib = static_library('chtbench-metrics', 'metrics.cpp', dependencies : core_dep)
metrics_dep = declare_dependency(link_with : metrics_lib,
  include_directories : include_directories('.'), dependencies : core_dep)

if get_option('bench').enabled() and not have_opencv
  error('bench: needs OpenCV (-Dopencv)')
endif
bench_opencv = have_opencv and not get_option('bench').disabled() ? \
  dependency('opencv4', version : '>= 4.5') : dependency('', required : false)
has_tracking = bench_opencv.found() and cpp.has_header('opencv2/tracking.hpp',
  dependencies : bench_opencv)
if get_option('bench').enabled() and not has_tracking
  error('bench: OpenCV has no tracking module (install libopencv-contrib-dev)')
endif
if get_option('bench').enabled() and not build_gst
  error('bench: needs the GStreamer plugin (-Dgst=enabled)')
endif
chtbench = disabler()
if has_tracking and build_gst
  gstapp_bench_dep = dependency('gstreamer-app-1.0', version : gst_req)
  chtbench = executable('chtbench', 'chtbench.cpp', 'gstrun.cpp',
    cpp_args : [
      '-DCHTBENCH_PLUGIN_DIR="@0@"'.format(meson.project_build_root() / 'gst'),
      '-DCHTBENCH_REGISTRY="@0@"'.format(meson.current_build_dir() / 'registry.bin'),
      '-DCHTBENCH_PLOTS="@0@"'.format(meson.current_source_dir() / 'plots.py'),
    ],
    # json.h writes its values with gst/common/chtjson.h (standard C++ only), as chtmetapublish.
    include_directories : include_directories('../gst/common'),
    dependencies : [metrics_dep, synth_dep, bench_opencv, thread_dep, gst_dep, gstvideo_dep,
      gstapp_bench_dep])
endif

# chtcost: the core alone on a crowd (no GStreamer, no OpenCV), for callgrind's instruction
# counts per frame and for comparing two builds' boxes (bench/README.md).
chtcost = executable('chtcost', 'chtcost.cpp', dependencies : [synth_dep, thread_dep])
