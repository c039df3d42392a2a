# SPDX-License-Identifier: LGPL-2.1-or-later
# Two tiers: tests/core (pure GoogleTest) and tests/gst (GoogleTest + GstHarness).
core_tests = {
  'quantize' : 'core/test_quantize.cpp',
  'weights' : 'core/test_weights.cpp',
  'search' : 'core/test_search.cpp',
  'tracker' : 'core/test_tracker.cpp',
  'params' : 'core/test_params.cpp',
  'tiles' : 'core/test_tiles.cpp',
  'boxlist' : 'core/test_boxlist.cpp',
  'multitracker' : 'core/test_multitracker.cpp',
  'budget' : 'core/test_budget.cpp',
  'robust' : 'core/test_robust.cpp',
  'template' : 'core/test_template.cpp',
  'scale' : 'core/test_scale.cpp',
  'metrics' : 'core/test_metrics.cpp',
  'scenes' : 'core/test_scenes.cpp',
  'downscale' : 'core/test_downscale.cpp',
}
foreach name, src : core_tests
  exe = executable('test-core-' + name, src, dependencies : [synth_dep, gtest_dep, metrics_dep])
  test('core-' + name, exe, suite : 'core', timeout : 300)
endforeach

test('core-isolation', find_program('check-core-isolation.sh'),
  args : [meson.project_source_root() / 'core', core_lib.full_path()],
  depends : core_lib, suite : 'core')

test('core-no-fma', find_program('check-no-fma.sh'), args : [core_lib.full_path()],
  depends : core_lib, suite : 'core')

# -Dintrospection=auto without gobject-introspection: the configure summary says the typelib is
# skipped. A second meson configure of the project (plugin only), about 10 s.
if build_gst
  test('introspection-summary', find_program('check-introspection-summary.sh'),
    args : [meson.project_source_root()], suite : 'style', timeout : 120)
endif

# clang's thread-safety analysis over gst/ (whatever compiler built it): a field guarded by a
# mutex (CHT_GUARDED_BY) touched without it fails. About a minute on the loaded 2-core machine.
clang_cxx = find_program('clang++', required : false)
if build_gst and clang_cxx.found()
  test('thread-safety', find_program('check-thread-safety.sh'),
    args : [meson.project_build_root(), clang_cxx.full_path()], suite : 'style', timeout : 600)
endif

clang_format = find_program('clang-format', required : false)
if clang_format.found()
  # clang-format runs once per file: on the loaded 2-core machine that can take over a minute.
  test('format', find_program('check-format.sh'), args : [meson.project_source_root()],
    suite : 'style', timeout : 300)
endif

if build_gst and gstcheck_dep.found()
  subdir('gst')
  subdir('soak')
endif

if build_gst
  subdir('mavlink')
endif

# Docs that cannot drift: every pipeline in the docs runs, and the element reference matches
# the registry (and gst-inspect-1.0 shows every property with its documentation).
debian_python = find_program('/usr/bin/python3', required : false)
if build_gst and debian_python.found() and chtgen.found() and not get_option('docs').disabled()
  docs_env = environment()
  docs_env.set('GST_REGISTRY_1_0', meson.current_build_dir() / 'registry-docs.bin')
  test('doc-pipelines', debian_python,
    args : [files('run-doc-pipelines.py'), meson.project_source_root(), meson.project_build_root()],
    env : docs_env, depends : [gstcolorhisttrack, chtgen], suite : 'docs', timeout : 600)
  test('element-reference', debian_python,
    args : [meson.project_source_root() / 'tools' / 'element-reference.py',
            meson.project_build_root(), '--check', meson.project_source_root() / 'docs' / 'elements.md'],
    env : docs_env, depends : gstcolorhisttrack, suite : 'docs')
  # ninja -C build update-element-reference rewrites docs/elements.md from the registry.
  run_target('update-element-reference',
    command : ['sh', '-c', '"$0" "$1" "$2" > "$3"', debian_python,
               meson.project_source_root() / 'tools' / 'element-reference.py',
               meson.project_build_root(), meson.project_source_root() / 'docs' / 'elements.md'],
    depends : gstcolorhisttrack)
endif

# A smoke run of the benchmark on a few generated frames (no timing is asserted anywhere).
if chtbench.found()
  test('bench-smoke', find_program('check-bench.sh'),
    args : [chtbench.full_path(), meson.current_build_dir() / 'bench-smoke'],
    depends : [chtbench, gstcolorhisttrack], suite : 'bench', timeout : 300)
  # The scoring end to end on a tiny sequence with hand-computed AUC and curves.
  test('bench-scoring', find_program('check-bench-scoring.sh'),
    args : [chtbench.full_path(), meson.current_build_dir() / 'bench-scoring'],
    depends : [chtbench, gstcolorhisttrack], suite : 'bench', timeout : 120)
  # --mot end to end on a tiny MOTChallenge folder with hand-computed identity scores.
  test('bench-mot', find_program('check-bench-mot.sh'),
    args : [chtbench.full_path(), meson.current_build_dir() / 'bench-mot'],
    depends : [chtbench, gstcolorhisttrack], suite : 'bench', timeout : 120)
endif
# The plots' drawing on a hand-made result: zero-AUC bars stay visible.
if debian_python.found()
  test('bench-plots', debian_python, args : [files('check-plots.py'), meson.project_source_root()],
    suite : 'bench', timeout : 60)
endif

# The examples run as a user would run them (no timing asserted).
if build_gst and debian_python.found()
  examples_env = environment()
  examples_env.set('GST_PLUGIN_PATH', meson.project_build_root() / 'gst')
  examples_env.set('GST_REGISTRY_1_0', meson.current_build_dir() / 'registry-examples.bin')
  test('example-read-targets', debian_python,
    args : [meson.project_source_root() / 'examples' / 'read-targets.py'],
    env : examples_env, depends : gstcolorhisttrack, suite : 'examples')
  test('example-servo-latency', servo_latency, args : ['50'],
    env : examples_env, depends : gstcolorhisttrack, suite : 'examples')
  # The flight-control loop in simulation: closed through tileservo on a pty and through
  # mavlinkcamera on UDP, the target stays in the central 3x3 tiles on >= 95% of the frames
  # after the first second; open, it leaves the view.
  if is_variable('closed_loop_sim')
    foreach mode, check : {'tileservo' : 'closed', 'mavlink' : 'closed', 'open' : 'open'}
      test('closed-loop-' + mode, closed_loop_sim,
        args : ['--mode', mode, '--frames', '300', '--check', check],
        env : examples_env, depends : gstcolorhisttrack, suite : 'examples', timeout : 300)
    endforeach
    test('closed-loop-plot', debian_python,
      args : [meson.project_source_root() / 'tools' / 'closed-loop-plot.py',
              meson.project_build_root(), meson.current_build_dir() / 'closed-loop-plot'],
      env : examples_env, depends : [gstcolorhisttrack, closed_loop_sim], suite : 'examples',
      timeout : 300)
  endif
endif

# The published metadata (chtmetapublish) and the Python reader of the tracking meta (GI):
# real pipelines with the build's plugin plus the test-only chtroitotrack helper.
if build_gst and debian_python.found() and is_variable('chttesthelper')
  eco_env = environment()
  eco_env.set('GST_PLUGIN_PATH', meson.project_build_root() / 'gst' + ':' + chttesthelper_dir)
  eco_env.set('GST_REGISTRY_1_0', meson.current_build_dir() / 'registry-eco.bin')
  eco_env.set('GST_DEBUG', '*:1')
  test('metapublish-pipelines', debian_python,
    args : [files('check-metapublish.py'), meson.project_source_root()],
    env : eco_env, depends : [gstcolorhisttrack, chttesthelper], suite : 'pipeline',
    timeout : 300)
  # DL Streamer's Python reads our ROI meta: object_id() is the track id (gstgva's reading).
  test('dlstreamer-roi-reader', debian_python, args : files('check-dlstreamer-roi.py'),
    env : eco_env, depends : gstcolorhisttrack, suite : 'pipeline', timeout : 120)
  if chtmeta_gir.length() > 0
    gi_env = eco_env
    gi_env.set('GI_TYPELIB_PATH', meson.project_build_root() / 'gst')
    gi_env.prepend('LD_LIBRARY_PATH', meson.project_build_root() / 'gst')
    gi_env.set('GST_REGISTRY_1_0', meson.current_build_dir() / 'registry-gi.bin')
    test('example-read-track-meta', find_program('check-read-track-meta.sh'),
      args : [debian_python.full_path(), meson.project_source_root() / 'examples' / 'read-track-meta.py'],
      env : gi_env, depends : [gstcolorhisttrack, chttesthelper, chtmeta_gir], suite : 'examples')
    # Detections pushed from Python are tagged with their track (at full and at quarter size).
    foreach width : ['0', '80']
      test('example-tag-detections-' + width, debian_python,
        args : [meson.project_source_root() / 'examples' / 'tag-detections.py',
                '--frames', '30', '--tracker-width', width],
        env : gi_env, depends : [gstcolorhisttrack, chtmeta_gir], suite : 'examples')
    endforeach
  endif
endif

# chtgen's scene folders: layout, same bytes for a seed, bad input refused, read by chtbench.
if chtgen.found()
  scenes_args = [chtgen.full_path(), meson.current_build_dir() / 'scenes-check']
  scenes_depends = [chtgen]
  if chtbench.found()
    scenes_args += chtbench.full_path()
    scenes_depends += chtbench
  endif
  test('scenes-chtgen', find_program('check-scenes.sh'), args : scenes_args,
    depends : scenes_depends, suite : 'examples', timeout : 300)
endif
