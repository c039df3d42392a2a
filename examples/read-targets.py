#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
# How an application reads colorhisttrack's results: the per-frame bus message and the ROI meta
# on each buffer (through an appsink). Usage: read-targets.py [FILE] ["x,y,w,h;..."]
# Without arguments it tracks videotestsrc's ball.
import sys

import gi

gi.require_version("Gst", "1.0")
gi.require_version("GstVideo", "1.0")
from gi.repository import Gst, GstVideo  # noqa: E402


def main():
    Gst.init(None)
    if len(sys.argv) >= 3:
        source = f"filesrc location={sys.argv[1]} ! decodebin"
        roi = sys.argv[2]
    else:
        source = "videotestsrc pattern=ball num-buffers=40 ! video/x-raw,width=320,height=240"
        roi = "150,110,30,30"
    pipeline = Gst.parse_launch(
        f'{source} ! colorhisttrack name=tracker roi="{roi}" ! appsink name=sink emit-signals=true sync=false')
    ids = set()
    frames_with_meta = 0

    def on_sample(sink):
        nonlocal frames_with_meta
        sample = sink.emit("pull-sample")
        buf = sample.get_buffer()
        for target_id in sorted(ids):
            meta = GstVideo.buffer_get_video_region_of_interest_meta_id(buf, target_id)
            if meta:
                params = meta.get_param("colorhisttrack")
                confidence = params.get_double("confidence")[1] if params else float("nan")
                print(f"  meta  pts={buf.pts / Gst.SECOND:6.3f}s id={meta.id} "
                      f"type={GLib_quark(meta.roi_type)} box={meta.x},{meta.y},{meta.w},{meta.h} "
                      f"confidence={confidence:.2f}")
                frames_with_meta += 1
        return Gst.FlowReturn.OK

    pipeline.get_by_name("sink").connect("new-sample", on_sample)
    pipeline.set_state(Gst.State.PLAYING)
    bus = pipeline.get_bus()
    messages = 0
    while True:
        msg = bus.timed_pop_filtered(10 * Gst.SECOND, Gst.MessageType.ELEMENT | Gst.MessageType.EOS |
                                     Gst.MessageType.ERROR | Gst.MessageType.WARNING)
        if msg is None or msg.type == Gst.MessageType.EOS:
            break
        if msg.type == Gst.MessageType.ERROR:
            print("error:", msg.parse_error()[0].message)
            return 1
        if msg.type == Gst.MessageType.WARNING:
            print("warning:", msg.parse_warning()[0].message)
            continue
        s = msg.get_structure()
        if s.get_name() != "colorhisttrack":
            print(f"event {s.get_name()}: {s.to_string()}")
            continue
        messages += 1
        targets = s.get_value("targets")
        for t in targets:
            ids.add(t.get_value("id"))
        summary = " ".join(f"{t.get_value('id')}@{t.get_value('x')},{t.get_value('y')}"
                           f"({t.get_value('confidence'):.2f},{t.get_value('state')})" for t in targets)
        print(f"message running-time={s.get_value('running-time') / Gst.SECOND:6.3f}s {summary}")
    pipeline.set_state(Gst.State.NULL)
    print(f"{messages} messages, {frames_with_meta} ROI metas read")
    return 0 if messages > 0 and frames_with_meta > 0 else 1


def GLib_quark(q):
    from gi.repository import GLib
    return GLib.quark_to_string(q)


if __name__ == "__main__":
    sys.exit(main())
