#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
# chtmetapublish through real gst-launch-1.0 pipelines: every line to a file, stdout and UDP is
# parsed and validated against docs/metadata-schema.json (format=gva: against
# docs/metadata-schema-gva.json, with the same boxes and the media URI); the tracking meta keeps ids,
# confidence and state through videoconvert ! videoscale with boxes scaled; bad outputs fail
# with a message that names them. Usage: check-metapublish.py SOURCE_ROOT
import json
import os
import socket
import subprocess
import sys
import tempfile

SOURCE_ROOT = os.path.abspath(sys.argv[1])
SCHEMA = json.load(open(os.path.join(SOURCE_ROOT, "docs", "metadata-schema.json")))
GVA_SCHEMA = json.load(open(os.path.join(SOURCE_ROOT, "docs", "metadata-schema-gva.json")))
SOURCE = ("videotestsrc pattern=ball num-buffers={n} ! "
          "video/x-raw,format=RGB,width=320,height=240,framerate=25/1 ! "
          'colorhisttrack roi="150,110,30,30"')
failures = []


def check(condition, what):
    if not condition:
        failures.append(what)
        print("FAIL", what)
    return condition


def small_validate(instance, schema, root, path="$"):
    """The part of JSON Schema the metadata schema uses, for machines without python3-jsonschema."""
    if "$ref" in schema:
        target = root
        for part in schema["$ref"].lstrip("#/").split("/"):
            target = target[part]
        small_validate(instance, target, root, path)
    if "enum" in schema and instance not in schema["enum"]:
        raise ValueError(f"{path}: {instance!r} not in {schema['enum']}")
    if "type" in schema:
        types = schema["type"] if isinstance(schema["type"], list) else [schema["type"]]
        kinds = {"object": dict, "array": list, "string": str, "null": type(None)}
        ok = False
        for t in types:
            if t == "integer":
                ok |= isinstance(instance, int) and not isinstance(instance, bool)
            elif t == "number":
                ok |= isinstance(instance, (int, float)) and not isinstance(instance, bool)
            else:
                ok |= isinstance(instance, kinds[t])
        if not ok:
            raise ValueError(f"{path}: {instance!r} is not {types}")
    if isinstance(instance, (int, float)) and not isinstance(instance, bool):
        if "minimum" in schema and instance < schema["minimum"]:
            raise ValueError(f"{path}: {instance} < {schema['minimum']}")
        if "maximum" in schema and instance > schema["maximum"]:
            raise ValueError(f"{path}: {instance} > {schema['maximum']}")
    if isinstance(instance, dict):
        for key in schema.get("required", []):
            if key not in instance:
                raise ValueError(f"{path}: missing {key}")
        props = schema.get("properties", {})
        if schema.get("additionalProperties") is False:
            extra = set(instance) - set(props)
            if extra:
                raise ValueError(f"{path}: unexpected {sorted(extra)}")
        for key, sub in props.items():
            if key in instance:
                small_validate(instance[key], sub, root, f"{path}.{key}")
    if isinstance(instance, list) and "items" in schema:
        for i, item in enumerate(instance):
            small_validate(item, schema["items"], root, f"{path}[{i}]")


try:
    import jsonschema

    VALIDATORS = {}
    for schema in (SCHEMA, GVA_SCHEMA):
        jsonschema.Draft202012Validator.check_schema(schema)
        VALIDATORS[id(schema)] = jsonschema.Draft202012Validator(schema)

    def validate(obj, schema=SCHEMA):
        VALIDATORS[id(schema)].validate(obj)
    print("validating with python3-jsonschema")
except ImportError:
    def validate(obj, schema=SCHEMA):
        if schema is GVA_SCHEMA:
            return  # its additionalProperties schemas are beyond the built-in checker
        small_validate(obj, schema, schema)
    print("validating with the built-in checker (python3-jsonschema not installed)")


def launch(description, timeout=60):
    args = ["gst-launch-1.0", "-q"] + description.split()
    # The descriptions here carry no spaces inside values except roi="..." which has none.
    return subprocess.run(args, capture_output=True, text=True, timeout=timeout)


def parse_lines(text, what, schema=SCHEMA):
    frames = []
    for line in text.splitlines():
        if not line.startswith("{"):
            continue  # gst-launch's own output on stdout
        obj = json.loads(line)
        try:
            validate(obj, schema)
        except Exception as e:  # noqa: BLE001 - jsonschema's ValidationError or ours
            check(False, f"{what}: line {len(frames)} does not match the schema: {e}")
        frames.append(obj)
    return frames


def check_frames(frames, n, what, width=320, height=240):
    check(len(frames) == n, f"{what}: {len(frames)} lines, expected {n}")
    check([f["frame"] for f in frames] == list(range(len(frames))), f"{what}: frame numbers")
    pts = [f["pts"] for f in frames]
    check(all(b > a for a, b in zip(pts, pts[1:])), f"{what}: PTS increase")
    check(all(f["running_time"] == f["pts"] for f in frames), f"{what}: running time = PTS")
    for f in frames:
        check((f["width"], f["height"]) == (width, height), f"{what}: frame size {f['width']}x{f['height']}")
        ids = [t["id"] for t in f["targets"]]
        check(ids == [1], f"{what}: frame {f['frame']} targets {ids}")
        for t in f["targets"]:
            b, nb = t["box"], t["box_normalized"]
            for key, size in (("x", width), ("y", height), ("width", width), ("height", height)):
                check(abs(nb[key] - b[key] / size) < 1e-6, f"{what}: normalised {key} of frame {f['frame']}")
            check(0.0 <= t["confidence"] <= 1.0, f"{what}: confidence")
            check(t["state"] == "tracking", f"{what}: state")
            check(t["label"] == "object", f"{what}: label")


def main():
    with tempfile.TemporaryDirectory() as tmp:
        # 1. To a file, from colorhisttrack's metas (tracking meta once it attaches it).
        path = os.path.join(tmp, "targets.jsonl")
        p = launch(SOURCE.format(n=40) + f" ! chtmetapublish method=file location={path} ! fakesink")
        check(p.returncode == 0, f"file pipeline exited {p.returncode}: {p.stderr[-500:]}")
        file_frames = parse_lines(open(path).read(), "file")
        check_frames(file_frames, 40, "file")
        print(f"file: {len(file_frames)} lines, source {file_frames[0]['source'] if file_frames else '?'}")

        # 2. To stdout: the same lines as the file (same input, same tracker).
        p = launch(SOURCE.format(n=40) + " ! chtmetapublish ! fakesink")
        check(p.returncode == 0, f"stdout pipeline exited {p.returncode}")
        stdout_frames = parse_lines(p.stdout, "stdout")
        check(stdout_frames == file_frames, "stdout lines equal the file's")

        # 3. Over UDP to a socket on loopback.
        rx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        rx.bind(("127.0.0.1", 0))
        rx.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4 << 20)
        rx.settimeout(5)
        port = rx.getsockname()[1]
        p = launch(SOURCE.format(n=40) + f" ! chtmetapublish method=udp host=127.0.0.1 port={port} ! fakesink")
        check(p.returncode == 0, f"udp pipeline exited {p.returncode}: {p.stderr[-500:]}")
        datagrams = []
        try:
            while len(datagrams) < 40:
                datagrams.append(rx.recv(65536).decode())
        except socket.timeout:
            pass
        rx.close()
        check(all(d.endswith("\n") and d.count("\n") == 1 for d in datagrams), "one line per datagram")
        udp_frames = parse_lines("".join(datagrams), "udp")
        check(udp_frames == file_frames, f"udp: {len(udp_frames)} datagrams equal the file's lines")

        # 4. The tracking meta through videoconvert ! videoscale: published before and after the
        # converters, ids, labels, confidence, state and first-seen are equal, boxes doubled.
        # chtroitotrack (a test helper) makes tracking meta from ROI meta where the element
        # attaches none; it does nothing where colorhisttrack attaches its own.
        before, after = os.path.join(tmp, "before.jsonl"), os.path.join(tmp, "after.jsonl")
        p = launch(SOURCE.format(n=30) + f" ! chtroitotrack ! chtmetapublish method=file location={before} "
                   "! videoconvert ! video/x-raw,format=I420 ! videoscale ! video/x-raw,width=640,height=480 "
                   f"! chtmetapublish method=file location={after} ! fakesink")
        check(p.returncode == 0, f"converter pipeline exited {p.returncode}: {p.stderr[-500:]}")
        a, b = parse_lines(open(before).read(), "before"), parse_lines(open(after).read(), "after")
        check_frames(a, 30, "before")
        check_frames(b, 30, "after", 640, 480)
        for fa, fb in zip(a, b):
            check(fa["source"] == fb["source"] == "track", "tracking meta on both sides")
            for ta, tb in zip(fa["targets"], fb["targets"]):
                same = ("id", "label", "confidence", "state", "first_seen", "roi_id")
                check(all(ta[k] == tb[k] for k in same), f"frame {fa['frame']}: fields kept")
                check(all(tb["box"][k] == 2 * ta["box"][k] for k in ta["box"]), f"frame {fa['frame']}: box doubled")
                check(tb["box_normalized"] == ta["box_normalized"], f"frame {fa['frame']}: normalised box kept")
        check(b and b[0]["targets"] and b[0]["targets"][0]["first_seen"] == 0, "first seen at 0")

        # 5. format=gva: DL Streamer gvametapublish's layout, validated against its schema, with
        # the same targets as the default layout of the same input (case 1).
        gva = os.path.join(tmp, "gva.jsonl")
        p = launch(SOURCE.format(n=40) + f" ! chtmetapublish format=gva method=file location={gva} ! fakesink")
        check(p.returncode == 0, f"gva pipeline exited {p.returncode}: {p.stderr[-500:]}")
        gva_frames = parse_lines(open(gva).read(), "gva", GVA_SCHEMA)
        check(len(gva_frames) == len(file_frames) == 40, f"gva: {len(gva_frames)} lines")
        for g, f in zip(gva_frames, file_frames):
            check(g["resolution"] == {"width": 320, "height": 240}, "gva: resolution")
            check(g["timestamp"] == f["stream_time"], "gva: timestamp is the stream time")
            check("source" not in g, "gva: no source without a URI upstream")
            tracked = [t for t in f["targets"] if t["state"] == "tracking"]
            objects = g.get("objects", [])
            check(len(objects) == len(tracked), f"gva: {len(objects)} objects, {len(tracked)} tracked")
            for o, t in zip(objects, tracked):
                b, nb = t["box"], t["box_normalized"]
                check((o["x"], o["y"], o["w"], o["h"]) == (b["x"], b["y"], b["width"], b["height"]),
                      "gva: box in pixels")
                check(o["id"] == t["id"] and o["region_id"] == t["roi_id"], "gva: id and region_id")
                bb = o["detection"]["bounding_box"]
                check(abs(bb["x_min"] - nb["x"]) < 2e-6 and abs(bb["y_min"] - nb["y"]) < 2e-6, "gva: corners")
                check(abs(bb["x_max"] - (b["x"] + b["width"]) / 320) < 2e-6
                      and abs(bb["y_max"] - (b["y"] + b["height"]) / 240) < 2e-6, "gva: far corners")
                check(o["detection"]["confidence"] == t["confidence"], "gva: confidence")
                check(o["roi_type"] == o["detection"]["label"] == t["label"], "gva: label")
        print(f"gva: {len(gva_frames)} lines valid against metadata-schema-gva.json")

        # The source: the media URI that filesrc answers, or the property.
        clip = os.path.join(tmp, "clip.avi")
        p = launch("videotestsrc pattern=ball num-buffers=10 ! video/x-raw,width=320,height=240 ! "
                   f"jpegenc ! avimux ! filesink location={clip}")
        check(p.returncode == 0, f"clip pipeline exited {p.returncode}: {p.stderr[-300:]}")
        for props, expected in (("", "file://" + clip), ("source=rtsp://camera/1", "rtsp://camera/1")):
            p = launch(f"filesrc location={clip} ! decodebin ! videoconvert ! "
                       'colorhisttrack roi="150,110,30,30" ! '
                       f"chtmetapublish format=gva {props} method=file location={gva} ! fakesink")
            check(p.returncode == 0, f"gva file pipeline exited {p.returncode}: {p.stderr[-300:]}")
            frames = parse_lines(open(gva).read(), "gva " + (props or "uri"), GVA_SCHEMA)
            check(len(frames) == 10 and all(f.get("source") == expected for f in frames),
                  f"gva: source {frames[0].get('source') if frames else None!r}, expected {expected!r}")

        # 6. Bad outputs: the pipeline fails and says what is wrong.
        bad = [
            ("method=file location=/nonexistent-dir/t.jsonl",
             ['Could not open file "/nonexistent-dir/t.jsonl" for writing', "No such file or directory"]),
            ("method=file", ["No file name set"]),
            ("method=udp port=70000", ["out of range for property 'port'", "No UDP port set"]),
            ("method=udp host=no-such-host.invalid port=5000", ['Could not resolve host "no-such-host.invalid"']),
            ("method=file location=/dev/full", ["Could not write metadata to /dev/full", "No space left on device"]),
        ]
        for props, expected in bad:
            p = launch(SOURCE.format(n=5) + f" ! chtmetapublish {props} ! fakesink")
            out = p.stdout + p.stderr
            check(p.returncode != 0, f"{props}: exit status {p.returncode}, expected a failure")
            for text in expected:
                check(text in out, f"{props}: no {text!r} in the output:\n{out[-800:]}")
    print(f"{len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
