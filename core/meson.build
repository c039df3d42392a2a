# SPDX-License-Identifier: LGPL-2.1-or-later
# The tracking core: plain C++17, no GStreamer and no GLib. Only thread_dep is linked.
core_inc = include_directories('include')
core_sources = files(
  'src/adapt.cpp',
  'src/boxlist.cpp',
  'src/correlation.cpp',
  'src/downscale.cpp',
  'src/features.cpp',
  'src/fft.cpp',
  'src/histogram.cpp',
  'src/multitracker.cpp',
  'src/params.cpp',
  'src/particle.cpp',
  'src/scale.cpp',
  'src/threadpool.cpp',
  'src/tiles.cpp',
  'src/image.cpp',
  'src/quantize.cpp',
  'src/search.cpp',
  'src/tracker.cpp',
  'src/types.cpp',
  'src/weights.cpp',
)
# Floating-point flags that change no result (no reassociation, no fast-math):
# - -fcx-limited-range: the template cue's FFT and filter multiply std::complex<float> values;
#   without it GCC checks each product for NaN and calls __mulsc3 (always, for a conjugated
#   twiddle), which made the inverse transform 3x slower. The products never meet infinities or
#   NaNs (finite features). Compilers that lack it (clang 14) keep the checked products.
# - -fno-math-errno, -fno-trapping-math: nothing reads errno or traps on FP exceptions; with
#   them the compiler may turn the feature loop's sqrt and selects into vector code.
core_cpp_args = meson.get_compiler('cpp').get_supported_arguments(
  '-fcx-limited-range', '-fno-math-errno', '-fno-trapping-math')
core_lib = static_library('colorhisttrack-core', core_sources,
  include_directories : core_inc,
  cpp_args : core_cpp_args,
  dependencies : [thread_dep],
  pic : true)
core_dep = declare_dependency(link_with : core_lib, include_directories : core_inc,
  dependencies : [thread_dep])

synth_lib = static_library('colorhisttrack-synth', 'synth/synth.cpp', 'synth/scenes.cpp',
  dependencies : core_dep,
  pic : true)
synth_dep = declare_dependency(link_with : synth_lib,
  include_directories : include_directories('synth'),
  dependencies : core_dep)
