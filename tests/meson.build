# SPDX-License-Identifier: LGPL-2.1-or-later
# Two tiers: tests/core (pure GoogleTest) and tests/gst (GoogleTest + GstHarness).
core_tests = {
  'quantize' : 'core/test_quantize.cpp',
  'weights' : 'core/test_weights.cpp',
  'search' : 'core/test_search.cpp',
  'tracker' : 'core/test_tracker.cpp',
  'tiles' : 'core/test_tiles.cpp',
  'boxlist' : 'core/test_boxlist.cpp',
  'multitracker' : 'core/test_multitracker.cpp',
}
foreach name, src : core_tests
  exe = executable('test-core-' + name, src, dependencies : [synth_dep, gtest_dep])
  test('core-' + name, exe, suite : 'core', timeout : 300)
endforeach

test('core-isolation', find_program('check-core-isolation.sh'),
  args : [meson.project_source_root() / 'core', core_lib.full_path()],
  depends : core_lib, suite : 'core')

clang_format = find_program('clang-format', required : false)
if clang_format.found()
  test('format', find_program('check-format.sh'), args : [meson.project_source_root()],
    suite : 'style')
endif

if build_gst and gstcheck_dep.found()
  subdir('gst')
endif
