# SPDX-License-Identifier: LGPL-2.1-or-later
# MAVLink: the protocol's unit tests and fuzz replay, the element over UDP and a pty, and the
# end-to-end test against node-mavlink.
mavlink_protocol = executable('test-mavlink-protocol', 'test_mavlink_protocol.cpp',
  dependencies : [chtmavlink_dep, gtest_dep])
test('mavlink-protocol', mavlink_protocol, suite : 'mavlink')
mavlink_camera_state = executable('test-mavlink-camera-state', 'test_mavlink_camera.cpp',
  dependencies : [chtmavlink_dep, gtest_dep])
test('mavlink-camera-state', mavlink_camera_state, suite : 'mavlink')
mavlink_fuzz_replay = executable('mavlink-fuzz-replay', 'fuzz_parse.cpp', 'fuzz_replay.cpp',
  dependencies : [chtmavlink_dep])
test('mavlink-fuzz-replay', mavlink_fuzz_replay, args : ['100000'], suite : 'mavlink',
  timeout : 300)

mavlink_layouts = executable('mavlink-layouts', 'layouts.cpp', dependencies : [chtmavlink_dep])

# End to end against node-mavlink over loopback UDP (installs the npm package into the build
# tree; skips only when the registry cannot be reached).
node = find_program('node', required : false)
if node.found() and chtgen.found()
  e2e_env = environment()
  e2e_env.set('GST_REGISTRY_1_0', meson.current_build_dir() / 'registry-e2e.bin')
  e2e_env.set('GST_DEBUG', '*:2')
  test('mavlink-node-e2e', find_program('run-node-e2e.sh'),
    args : [meson.project_source_root(), meson.project_build_root()],
    env : e2e_env, depends : [gstcolorhisttrack, chtgen, mavlink_layouts], suite : 'mavlink',
    timeout : 300)
endif
