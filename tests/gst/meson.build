# SPDX-License-Identifier: LGPL-2.1-or-later
# Element tests. Harness tests see only this build's plugin (no system plugins) and a private
# registry; pipeline tests add the system plugins they need (decoders, muxers, sinks).
harness_env = environment()
harness_env.set('GST_PLUGIN_SYSTEM_PATH_1_0', '')
harness_env.set('GST_PLUGIN_PATH_1_0', meson.project_build_root() / 'gst')
harness_env.set('GST_PLUGIN_LOADING_WHITELIST', 'gstreamer:colorhisttrack')
harness_env.set('GST_DEBUG', '*:2')

pipeline_env = environment()
pipeline_env.set('GST_PLUGIN_PATH_1_0', meson.project_build_root() / 'gst')
pipeline_env.set('GST_DEBUG', '*:2')

util_dep = cpp.find_library('util')
gst_test_deps = [synth_dep, gtest_dep, gst_dep, gstvideo_dep, gstcheck_dep, chtmeta_dep, util_dep,
  gio_dep, chtparts_dep]
# The element headers the tests name enum values from (never their code: that is the plugin's).
gst_test_inc = [tileservo_inc, metapublish_inc, weightoverlay_inc]

harness_tests = {
  'colorhisttrack' : 'test_colorhisttrack.cpp',
  'tileservo' : 'test_tileservo.cpp',
  'chtmetapublish' : 'test_chtmetapublish.cpp',
  # colorhisttrack's parts on their own: property table, inbox, drag, reporter, ROI walker.
  'parts' : 'test_parts.cpp',
  'chtcommand' : 'test_chtcommand.cpp',
  # seed-roi-type detections tagged with their targets.
  'tagging' : 'test_tagging.cpp',
  # tracker-width / tracker-height and normalised boxes.
  'procsize' : 'test_procsize.cpp',
}
# weightoverlay's module is built only with OpenCV (-Dopencv).
if have_opencv
  harness_tests += {'weightoverlay' : 'test_weightoverlay.cpp'}
endif
foreach name, src : harness_tests
  exe = executable('test-gst-' + name, src, dependencies : gst_test_deps,
    cpp_args : '-DCHT_HAVE_WEIGHTOVERLAY=@0@'.format(have_opencv ? 1 : 0),
    include_directories : gst_test_inc)
  # One registry file per test: tests run in parallel and must not rewrite each other's.
  env = harness_env
  env.set('GST_REGISTRY_1_0', meson.current_build_dir() / 'registry-' + name + '.bin')
  test('gst-' + name, exe, env : env, suite : 'gst', timeout : 300,
    depends : name == 'weightoverlay' ? [gstcolorhisttrack, gstchtoverlay] : gstcolorhisttrack)
endforeach

gstapp_dep = dependency('gstreamer-app-1.0', version : gst_req)
pipeline_tests = {
  'pipelines' : 'test_pipelines.cpp',
  'stress' : 'test_stress.cpp',
  # Live sources: QoS by default, the time budget, bounded lateness at a synchronised sink.
  'live' : 'test_live.cpp',
}
foreach name, src : pipeline_tests
  exe = executable('test-gst-' + name, src, dependencies : gst_test_deps + [gstapp_dep],
    include_directories : gst_test_inc)
  env = pipeline_env
  env.set('GST_REGISTRY_1_0', meson.current_build_dir() / 'registry-' + name + '.bin')
  test('gst-' + name, exe, env : env, suite : 'pipeline', timeout : 600,
    depends : gstcolorhisttrack)
  if name == 'pipelines'
    # Without the plugin a pipeline test must fail in seconds (parse error, pull deadline),
    # not hang in a pull: this run is expected to fail, and a hang is a timeout.
    env = pipeline_env
    env.set('GST_PLUGIN_PATH_1_0', meson.current_build_dir() / 'no-plugins-here')
    env.set('GST_REGISTRY_1_0', meson.current_build_dir() / 'registry-no-plugin.bin')
    test('gst-pipelines-without-plugin', exe, env : env, suite : 'pipeline', timeout : 60,
      args : ['--gtest_filter=Pipelines.DecoderOutputNeedsNoConverter'], should_fail : true)
  endif
endforeach

# The tracking meta: accessors and transforms, and real videoconvert/videoscale pipelines.
trackmeta_env = pipeline_env
trackmeta_env.set('GST_REGISTRY_1_0', meson.current_build_dir() / 'registry-trackmeta.bin')
test('gst-trackmeta', executable('test-gst-trackmeta', 'test_trackmeta.cpp',
    dependencies : [gtest_dep, gst_dep, gstvideo_dep, gstapp_dep, chtmeta_dep]),
  env : trackmeta_env, suite : 'pipeline', timeout : 120)

# colorhisttrack and tileservo must run where OpenCV is not installed: their plugin module does
# not link it (only chtoverlay, which draws, does).
test('plugin-needs-no-opencv', find_program('sh'),
  args : ['-c', 'if ldd "$0" | grep libopencv; then echo "$0 needs OpenCV"; exit 1; fi',
          gstcolorhisttrack.full_path()],
  depends : gstcolorhisttrack, suite : 'gst')

subdir('helper')

# mavlinkcamera: a ground station on loopback UDP and a flight controller on a pty, speaking
# through the protocol library (the node-mavlink test in tests/mavlink is the independent one).
mavlinkcamera_test = executable('test-gst-mavlinkcamera', 'test_mavlinkcamera.cpp',
  dependencies : gst_test_deps + [chtmavlink_dep], include_directories : gst_test_inc)
mavlinkcamera_env = harness_env
mavlinkcamera_env.set('GST_REGISTRY_1_0', meson.current_build_dir() / 'registry-mavlinkcamera.bin')
test('gst-mavlinkcamera', mavlinkcamera_test, env : mavlinkcamera_env, suite : 'gst',
  timeout : 300, depends : gstcolorhisttrack)
