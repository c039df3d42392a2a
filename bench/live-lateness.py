#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
# The live-lateness figures of docs/benchmarks.md ("Staying live"): 200 targets of 30x30 on a
# grid at 1280x720, 30 fps, videotestsrc is-live=true ! colorhisttrack ! appsink sync=true
# qos=true, for QoS off/on and time-budget 0/20 ms. Lateness = the clock's running time when a
# buffer reaches the sink minus the buffer's running time, largest and mean per second of wall
# time since the first buffer. A measurement, not a test (tests/gst/test_live.cpp asserts that
# the lateness stays bounded). Usage, from the source tree after a build:
#   GST_PLUGIN_PATH=build/gst bench/live-lateness.py [--seconds 10] [--base "template=false ..."]
# --base default uses the element's defaults.
import argparse
import threading

import gi

gi.require_version("Gst", "1.0")
gi.require_version("GstApp", "1.0")
from gi.repository import Gst, GstApp  # noqa: E402,F401

HEAVY = "template=false search-radius=32"
COMBINATIONS = ["qos=false", "qos=true", "qos=false time-budget=20", "qos=true time-budget=20"]


def roi():
    return ";".join(f"{20 + (i % 20) * 62},{20 + (i // 20) * 68},30,30" for i in range(200))


def run(options, seconds, base):
    launch = (f"videotestsrc is-live=true pattern=ball num-buffers={seconds * 30}"
              " ! video/x-raw,format=RGB,width=1280,height=720,framerate=30/1"
              f' ! colorhisttrack name=t updates=none {base} roi="{roi()}" {options}'
              " ! appsink name=sink sync=true qos=true max-buffers=4 emit-signals=false")
    pipeline = Gst.parse_launch(launch)
    sink = pipeline.get_by_name("sink")
    samples, lock, first = [], threading.Lock(), [None]

    def on_buffer(pad, info):
        clock = sink.get_clock()
        segment = pad.get_sticky_event(Gst.EventType.SEGMENT, 0)
        if clock and segment:
            now = clock.get_time() - sink.get_base_time()
            rt = segment.parse_segment().to_running_time(Gst.Format.TIME, info.get_buffer().pts)
            with lock:
                if first[0] is None:
                    first[0] = now
                samples.append(((now - first[0]) / Gst.SECOND, (now - rt) / Gst.SECOND))
        return Gst.PadProbeReturn.OK

    sink.get_static_pad("sink").add_probe(Gst.PadProbeType.BUFFER, on_buffer)
    pipeline.set_state(Gst.State.PLAYING)
    frames = 0
    while sink.try_pull_sample(30 * Gst.SECOND):
        frames += 1
    qos = budget = 0
    updated = skipped = 0
    bus = pipeline.get_bus()
    tracker = pipeline.get_by_name("t")
    while (m := bus.pop()) is not None:
        if m.type == Gst.MessageType.QOS and m.src == tracker:
            qos += 1
        s = m.get_structure()
        if m.type == Gst.MessageType.ELEMENT and s and s.get_name() == "colorhisttrack-budget":
            budget += 1
            updated = s.get_value("updated")
            skipped = s.get_value("skipped")
    pipeline.set_state(Gst.State.NULL)
    seconds_seen = int(samples[-1][0]) + 1 if samples else 0
    largest, mean = [], []
    for second in range(seconds_seen):
        values = [late for at, late in samples if second <= at < second + 1]
        largest.append(max(values, default=0.0))
        mean.append(sum(values) / len(values) if values else 0.0)
    print(f"{options:26} frames at the sink {frames:3d}, qos messages {qos:3d}, budget messages "
          f"{budget:2d} (last: {updated} updated, {skipped} skipped)")
    print("  largest lateness per second: " + " ".join(f"{v:.3f}" for v in largest))
    print("  mean lateness per second:    " + " ".join(f"{v:.3f}" for v in mean), flush=True)


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--seconds", type=int, default=10)
    parser.add_argument("--base", default=HEAVY)
    args = parser.parse_args()
    base = "" if args.base == "default" else args.base
    Gst.init(None)
    print(f'200 targets, 1280x720 at 30 fps live, {args.seconds} s each, tracker options "{base}"')
    for options in COMBINATIONS:
        run(options, args.seconds, base)


if __name__ == "__main__":
    main()
