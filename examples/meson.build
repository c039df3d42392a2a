# SPDX-License-Identifier: LGPL-2.1-or-later
# The sequence generator (used by the demo, the tests and the benchmark) and the examples.
# The generator writes video with OpenCV: not built without it (-Dopencv=disabled, or none found).
if get_option('examples').enabled() and not have_opencv
  error('examples: the sequence generator needs OpenCV (-Dopencv)')
endif
opencv_codecs_dep = have_opencv and not get_option('examples').disabled() ? \
  dependency('opencv4') : dependency('', required : false)
if opencv_codecs_dep.found()
  chtgen = executable('chtgen', 'chtgen.cpp', dependencies : [synth_dep, opencv_codecs_dep])
endif

if build_gst
  gstapp_example_dep = dependency('gstreamer-app-1.0', version : gst_req)
  servo_latency = executable('servo-latency', 'servo-latency.cpp',
    dependencies : [synth_dep, gst_dep, gstapp_example_dep, cpp.find_library('util')])
endif

# The closed flight-control loop in simulation (tileservo on a pty, or mavlinkcamera on UDP).
if build_gst and opencv_codecs_dep.found()
  closed_loop_sim = executable('closed-loop-sim', 'closed-loop-sim.cpp',
    dependencies : [synth_dep, chtmavlink_dep, gst_dep, gstapp_example_dep, opencv_codecs_dep,
                    cpp.find_library('util')])
endif
