#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
# Reads colorhisttrack's ROI meta the way DL Streamer's Python API does (gstgva's
# RegionOfInterest: the meta found with gst_buffer_iterate_meta_filtered on
# GstVideoRegionOfInterestMetaAPI, its params list walked as C structures, object_id() = the gint
# "id" of the structure named "object_id", tensors() = every other structure, region_id() = the
# meta's id, detection() = the structure named "detection" with the normalised corners and the
# confidence) and checks that every tracked target's object id is its track id and its detection
# tensor its box. Written from that documented API with ctypes and python3-gi; DL Streamer itself
# is not needed.
# Usage: check-dlstreamer-roi.py
import ctypes
import sys

import gi

gi.require_version("Gst", "1.0")
gi.require_version("GstVideo", "1.0")
from gi.repository import GLib, GObject, Gst, GstVideo  # noqa: E402

Gst.init(None)
libgst = ctypes.CDLL("libgstreamer-1.0.so.0")


class GList(ctypes.Structure):
    pass


GList._fields_ = [("data", ctypes.c_void_p), ("next", ctypes.POINTER(GList)),
                  ("prev", ctypes.POINTER(GList))]


class RoiMeta(ctypes.Structure):
    """GstVideoRegionOfInterestMeta (gst/video/gstvideometa.h), as DL Streamer's util.py maps it."""
    _fields_ = [("flags", ctypes.c_int), ("info", ctypes.c_void_p),  # GstMeta
                ("roi_type", ctypes.c_uint32), ("id", ctypes.c_int), ("parent_id", ctypes.c_int),
                ("x", ctypes.c_uint), ("y", ctypes.c_uint), ("w", ctypes.c_uint), ("h", ctypes.c_uint),
                ("params", ctypes.POINTER(GList))]


libgst.gst_buffer_iterate_meta_filtered.restype = ctypes.c_void_p
libgst.gst_buffer_iterate_meta_filtered.argtypes = [ctypes.c_void_p, ctypes.POINTER(ctypes.c_void_p),
                                                   ctypes.c_size_t]
libgst.gst_structure_has_name.restype = ctypes.c_int
libgst.gst_structure_has_name.argtypes = [ctypes.c_void_p, ctypes.c_char_p]
libgst.gst_structure_get_name.restype = ctypes.c_char_p
libgst.gst_structure_get_name.argtypes = [ctypes.c_void_p]
libgst.gst_structure_get_field_type.restype = ctypes.c_size_t
libgst.gst_structure_get_field_type.argtypes = [ctypes.c_void_p, ctypes.c_char_p]
libgst.gst_structure_get_int.restype = ctypes.c_int
libgst.gst_structure_get_int.argtypes = [ctypes.c_void_p, ctypes.c_char_p, ctypes.POINTER(ctypes.c_int)]
libgst.gst_structure_get_double.restype = ctypes.c_int
libgst.gst_structure_get_double.argtypes = [ctypes.c_void_p, ctypes.c_char_p, ctypes.POINTER(ctypes.c_double)]


def structures(roi):
    node = roi.params
    while node:
        yield node.contents.data
        node = node.contents.next


def object_id(roi):
    """RegionOfInterest.object_id(): the object_id structure's "id" read as a G_TYPE_INT, else None."""
    for s in structures(roi):
        if libgst.gst_structure_has_name(s, b"object_id"):
            if libgst.gst_structure_get_field_type(s, b"id") != hash(GObject.TYPE_INT):
                return None  # Tensor.__getitem__ would not give an int
            value = ctypes.c_int()
            return value.value if libgst.gst_structure_get_int(s, b"id", ctypes.byref(value)) else None
    return None


def detection(roi):
    """RegionOfInterest.detection(): the structure named "detection", its doubles as a dict."""
    for s in structures(roi):
        if libgst.gst_structure_has_name(s, b"detection"):
            out = {}
            for key in ("x_min", "x_max", "y_min", "y_max", "confidence"):
                value = ctypes.c_double()
                if (libgst.gst_structure_get_field_type(s, key.encode()) == hash(GObject.TYPE_DOUBLE)
                        and libgst.gst_structure_get_double(s, key.encode(), ctypes.byref(value))):
                    out[key] = value.value
            return out
    return None


def tensor_names(roi):
    """RegionOfInterest.tensors(): every parameter structure but object_id."""
    return [libgst.gst_structure_get_name(s).decode() for s in structures(roi)
            if not libgst.gst_structure_has_name(s, b"object_id")]


def regions(buffer):
    """RegionOfInterest._iterate(buffer)."""
    api = hash(GObject.GType.from_name("GstVideoRegionOfInterestMetaAPI"))
    state = ctypes.c_void_p()
    while True:
        meta = libgst.gst_buffer_iterate_meta_filtered(hash(buffer), ctypes.byref(state), api)
        if not meta:
            return
        yield ctypes.cast(meta, ctypes.POINTER(RoiMeta)).contents


# The reader itself, on hand-made metas: gvatrack's param is read, a missing one or a guint id is
# None (as in gstgva), the other structures are tensors.
buf = Gst.Buffer.new()
for roi_id, param in ((7, "object_id, id=(int)7"), (8, "object_id, id=(uint)8"), (9, "detection, confidence=(double)0.5")):
    meta = GstVideo.buffer_add_video_region_of_interest_meta(buf, "car", 0, 0, 4, 4)
    meta.id = roi_id
    meta.add_param(Gst.Structure.from_string(param)[0])
got = [(r.id, object_id(r), tensor_names(r)) for r in regions(buf)]
assert got == [(7, 7, []), (8, None, []), (9, None, ["detection"])], got

FRAMES = 30
# Two targets on two colour bars, so ids 1 and 2 are both read.
pipeline = Gst.parse_launch(
    f"videotestsrc pattern=smpte num-buffers={FRAMES} ! video/x-raw,format=RGB,width=320,height=240 ! "
    'colorhisttrack roi="25,40,20,40;120,40,20,40" ! fakesink name=s')
seen = []
failures = []


def probe(pad, info):
    frame = []
    for roi in regions(info.get_buffer()):
        frame.append((roi.id, object_id(roi), tensor_names(roi), GLib.quark_to_string(roi.roi_type),
                      (roi.x, roi.y, roi.w, roi.h), detection(roi)))
    seen.append(frame)
    return Gst.PadProbeReturn.OK


pipeline.get_by_name("s").get_static_pad("sink").add_probe(Gst.PadProbeType.BUFFER, probe)
pipeline.set_state(Gst.State.PLAYING)
msg = pipeline.get_bus().timed_pop_filtered(30 * Gst.SECOND, Gst.MessageType.EOS | Gst.MessageType.ERROR)
pipeline.set_state(Gst.State.NULL)
if not msg or msg.type != Gst.MessageType.EOS:
    print("FAIL: the pipeline did not reach EOS:", msg.parse_error() if msg else "timeout")
    sys.exit(1)
if len(seen) != FRAMES:
    failures.append(f"{len(seen)} buffers, expected {FRAMES}")
read = 0
for n, frame in enumerate(seen):
    for region_id, oid, tensors, roi_type, (x, y, w, h), det in frame:
        read += 1
        # RegionOfInterest.normalized_rect() and confidence() read the detection tensor.
        want = {"x_min": x / 320, "x_max": (x + w) / 320, "y_min": y / 240, "y_max": (y + h) / 240}
        if not det or any(abs(det.get(k, -1) - v) > 1e-9 for k, v in want.items()) \
                or not 0 <= det.get("confidence", -1) <= 1:
            failures.append(f"frame {n}: detection tensor {det}, box {x},{y} {w}x{h}")
        if oid != region_id:
            failures.append(f"frame {n}: object_id() = {oid}, region_id() = {region_id}")
        if "colorhisttrack" not in tensors or "detection" not in tensors:
            failures.append(f"frame {n}: no colorhisttrack parameters among {tensors}")
        if roi_type != "object":
            failures.append(f"frame {n}: label {roi_type}")
ids = sorted({r[1] for frame in seen for r in frame if r[1] is not None})
if ids != [1, 2]:
    failures.append(f"object ids seen: {ids}, expected [1, 2]")
for f in failures[:20]:
    print("FAIL", f)
print(f"{read} regions read over {len(seen)} frames; object ids {ids}; {len(failures)} failures")
sys.exit(1 if failures else 0)
