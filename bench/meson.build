# SPDX-License-Identifier: LGPL-2.1-or-later
# The benchmark: OTB metrics (a plain library, unit-tested) and chtbench, which needs OpenCV
# with the tracking module for the trackers it compares against.
metrics_lib = static_library('chtbench-metrics', 'metrics.cpp', dependencies : core_dep)
metrics_dep = declare_dependency(link_with : metrics_lib,
  include_directories : include_directories('.'), dependencies : core_dep)

bench_opencv = dependency('opencv4', version : '>= 4.5', required : get_option('bench'))
has_tracking = bench_opencv.found() and cpp.has_header('opencv2/tracking.hpp',
  dependencies : bench_opencv)
if get_option('bench').enabled() and not has_tracking
  error('bench: OpenCV has no tracking module (install libopencv-contrib-dev)')
endif
chtbench = disabler()
if has_tracking
  chtbench = executable('chtbench', 'chtbench.cpp',
    dependencies : [metrics_dep, synth_dep, bench_opencv, thread_dep])
endif
