#!/usr/bin/python3
# SPDX-License-Identifier: LGPL-2.1-or-later
# Runs every gst-launch-1.0 line of README.md, docs/*.md and the elements' doc blocks, with the
# substitutions listed in docs/cookbook.md: a camera becomes videotestsrc, a window fakesink, a
# serial port a real pseudo-terminal, an RTSP camera a real gst-rtsp-server on loopback, and a
# MAVLink ground station a UDP socket on loopback that must receive the camera's heartbeats.
# The lines run in a folder holding what scripts/demo.sh leaves behind (out/demo/input.avi and
# out/demo/ground-truth.txt, made the same way); a line that tracks boxes of that clip must keep
# them on the ground truth, the README's "Using it" lines with a mean IoU of at least 0.6.
import json
import os
import re
import shlex
import socket
import subprocess
import sys
import tempfile
import threading
import time

import gi

gi.require_version("Gst", "1.0")
gi.require_version("GstRtspServer", "1.0")
from gi.repository import GLib, Gst, GstRtspServer  # noqa: E402

SOURCE_ROOT, BUILD_ROOT = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
CHTGEN = os.path.join(BUILD_ROOT, "examples", "chtgen")


def launch_lines():
    """Yields (origin, line) for every gst-launch-1.0 line in the docs and doc blocks."""
    docs = [os.path.join(SOURCE_ROOT, "README.md")]
    docs += sorted(os.path.join(SOURCE_ROOT, "docs", f)
                   for f in os.listdir(os.path.join(SOURCE_ROOT, "docs")) if f.endswith(".md"))
    for path in docs:
        text = open(path, encoding="utf-8").read()
        for block in re.findall(r"```(?:sh|bash|shell)\n(.*?)```", text, re.S):
            for line in block.replace("\\\n", " ").splitlines():
                line = line.strip()
                if line.startswith("gst-launch-1.0"):
                    yield os.path.relpath(path, SOURCE_ROOT), line
    # The element doc blocks, in each element's folder under gst/.
    gst_dir = os.path.join(SOURCE_ROOT, "gst")
    sources = sorted(os.path.relpath(os.path.join(d, f), gst_dir)
                     for d, _, files in os.walk(gst_dir) for f in files if f.endswith(".cpp"))
    for name in sources:
        text = open(os.path.join(gst_dir, name), encoding="utf-8").read()
        for block in re.findall(r"\|\[\n(.*?)\]\|", text, re.S):
            # The formatter wraps long comment lines at spaces: join them again.
            line = " ".join(part.strip(" *") for part in block.splitlines()).strip()
            if line.startswith("gst-launch-1.0"):
                yield "gst/" + name, line


DEMO_CLIP = os.path.join("out", "demo", "input.avi")
DEMO_TRUTH = os.path.join("out", "demo", "ground-truth.txt")
# The least mean IoU with the demo's ground truth that a README "Using it" line must keep.
README_MIN_IOU = 0.6


def make_clip(workdir):
    """out/demo/input.avi and ground-truth.txt as scripts/demo.sh makes them."""
    demo = os.path.join(workdir, "out", "demo")
    os.makedirs(demo)
    raw = os.path.join(demo, "clip.rgb")
    subprocess.run([CHTGEN, "--width", "640", "--height", "480", "--frames", "150",
                    "--targets", "3", "--seed", "8", "--raw", raw], check=True)
    subprocess.run(["gst-launch-1.0", "-q", "filesrc", "location=" + raw, "!", "rawvideoparse",
                    "width=640", "height=480", "format=rgb", "framerate=25/1", "!",
                    "videoconvert", "!", "video/x-raw,format=I420", "!", "jpegenc", "quality=90",
                    "!", "avimux", "!",
                    "filesink", "location=" + os.path.join(workdir, DEMO_CLIP)], check=True)
    os.unlink(raw)
    os.rename(raw + ".gt", os.path.join(workdir, DEMO_TRUTH))


def read_truth(path):
    """{target id: {frame: (x, y, w, h)}} from a ground-truth.txt."""
    truth = {}
    for line in open(path):
        f, i, x, y, w, h = (int(v) for v in line.split())
        truth.setdefault(i, {})[f] = (x, y, w, h)
    return truth


def iou(a, b):
    ix = max(0, min(a[0] + a[2], b[0] + b[2]) - max(a[0], b[0]))
    iy = max(0, min(a[1] + a[3], b[1] + b[3]) - max(a[1], b[1]))
    inter = ix * iy
    union = a[2] * a[3] + b[2] * b[3] - inter
    return inter / union if union > 0 else 0.0


def with_publisher(cmd, jsonl):
    """cmd with a chtmetapublish writing `jsonl` right after colorhisttrack, or None."""
    parts = cmd.split(" ! ")
    for i, part in enumerate(parts):
        if part.lstrip().startswith("colorhisttrack ") and "roi=" in part:
            return " ! ".join(parts[:i + 1] + [f"chtmetapublish method=file location={jsonl}"]
                              + parts[i + 1:])
    return None


def mean_ious(cmd, jsonl, workdir):
    """Per target started by the line's roi: (ground-truth id, mean IoU over the clip)."""
    roi = re.search(r'roi="([^"]*)"', cmd)
    if not roi:
        return []
    starts = [tuple(int(v) for v in box.split(",")) for box in roi.group(1).split(";") if box]
    truth = read_truth(os.path.join(workdir, DEMO_TRUTH))
    frames = len(next(iter(truth.values())))
    boxes = {}  # target id -> {frame: box}
    for line in open(os.path.join(workdir, jsonl)):
        record = json.loads(line)
        for t in record["targets"]:
            b = t["box"]
            boxes.setdefault(t["id"], {})[record["frame"]] = (b["x"], b["y"], b["width"],
                                                              b["height"])
    out = []
    for target_id, start in enumerate(starts, 1):
        # The ground-truth target the start box was taken from: the best IoU at frame 0.
        gt_id = max(truth, key=lambda i: iou(truth[i][0], start))
        if iou(truth[gt_id][0], start) < 0.5:
            continue  # not a box of the demo's targets
        track = boxes.get(target_id, {})
        total = sum(iou(track[f], truth[gt_id][f]) if f in track else 0.0 for f in range(frames))
        out.append((gt_id, total / frames))
    return out


class RtspServer:
    """A real RTSP server on loopback serving input.avi as MJPEG over RTP at /stream."""

    def __init__(self, clip):
        self.context = GLib.MainContext()
        self.loop = GLib.MainLoop(self.context)
        self.server = GstRtspServer.RTSPServer()
        self.server.set_address("127.0.0.1")
        self.server.set_service("0")
        factory = GstRtspServer.RTSPMediaFactory()
        factory.set_launch(f"( filesrc location={clip} ! avidemux ! jpegparse ! "
                           "rtpjpegpay name=pay0 pt=26 )")
        factory.set_shared(False)
        self.server.get_mount_points().add_factory("/stream", factory)
        self.server.attach(self.context)
        self.port = self.server.get_bound_port()
        self.thread = threading.Thread(target=self.loop.run, daemon=True)
        self.thread.start()

    def stop(self):
        self.loop.quit()
        self.thread.join(timeout=5)


def mavlink_heartbeats(chunks):
    """Counts MAVLink 2 HEARTBEAT frames (magic 0xFD, message id 0) in the bytes."""
    count = 0
    for data in chunks:
        for start in (i for i, b in enumerate(data) if b == 0xFD):
            if (len(data) >= start + 12 and data[start + 1] == 9
                    and data[start + 7:start + 10] == b"\0\0\0"):
                count += 1
    return count


def run_line(origin, line, workdir, rtsp):
    cmd = line
    jsonl = None
    if DEMO_CLIP in cmd:
        jsonl = f"doc-line-{abs(hash(line))}.jsonl"
        cmd = with_publisher(cmd, jsonl) or cmd
        if jsonl not in cmd:
            jsonl = None
    cmd = re.sub(r"\bv4l2src(\s+device=\S+)?", "videotestsrc pattern=ball is-live=true num-buffers=60", cmd)
    cmd = cmd.replace("autovideosink", "fakesink")
    cmd = cmd.replace("rtsp://127.0.0.1:8554/", f"rtsp://127.0.0.1:{rtsp.port}/")
    master = None
    if "/dev/ttyUSB0" in cmd:
        master, slave = os.openpty()
        cmd = cmd.replace("/dev/ttyUSB0", os.ttyname(slave))
        os.set_blocking(master, False)
    gcs = None
    if "mavlinkcamera" in cmd and "transport=serial" not in cmd:
        gcs = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        gcs.bind(("127.0.0.1", 0))
        gcs.setblocking(False)
        cmd = re.sub(r"remote-port=\d+", f"remote-port={gcs.getsockname()[1]}", cmd)
        cmd = re.sub(r"bind-port=\d+", "bind-port=0", cmd)
    args = shlex.split(cmd)
    if "-m" not in args[1:2]:
        args.insert(1, "-m")
    started = time.monotonic()
    try:
        proc = subprocess.run(args, cwd=workdir, capture_output=True, text=True, timeout=120)
    except subprocess.TimeoutExpired:
        return f"timed out: {line}"
    out = proc.stdout + proc.stderr
    if proc.returncode != 0 or "ERROR" in out:
        return f"exit {proc.returncode}: {line}\n{out[-2000:]}"
    if "colorhisttrack " in line and "colorhisttrack roi" in line and "targets=" not in out:
        return f"no colorhisttrack message with targets: {line}"
    if master is not None:
        got = b""
        try:
            while True:
                chunk = os.read(master, 4096)
                if not chunk:
                    break
                got += chunk
        except BlockingIOError:
            pass
        # tileservo writes a byte a frame; mavlinkcamera, idle, only its heartbeats (checked below).
        if len(got) < 50 and "mavlinkcamera" not in line:
            return f"only {len(got)} servo bytes arrived: {line}"
        if "mavlinkcamera" in line and not mavlink_heartbeats([got]):
            return f"no MAVLink heartbeat on the serial line: {line}"
    if gcs is not None:
        datagrams = []
        try:
            while True:
                datagrams.append(gcs.recv(4096))
        except BlockingIOError:
            pass
        gcs.close()
        if not mavlink_heartbeats(datagrams):
            return f"no MAVLink heartbeat reached the ground station: {line}"
    on_truth = ""
    if jsonl:
        ious = mean_ious(line, jsonl, workdir)
        on_truth = ", mean IoU with the demo's ground truth: " + (
            " ".join(f"target {i} {v:.2f}" for i, v in ious) or "no demo target")
        if origin == "README.md":
            if not ious:
                return f"starts none of the demo's targets: {line}"
            low = [(i, v) for i, v in ious if v < README_MIN_IOU]
            if low:
                return (f"boxes off the demo's ground truth (mean IoU "
                        + ", ".join(f"target {i} {v:.2f}" for i, v in low)
                        + f" < {README_MIN_IOU}): {line}")
    print(f"ok   {origin}: {line[:90]}... ({time.monotonic() - started:.1f} s{on_truth})")
    return None


def main():
    plugin_dir = os.path.join(BUILD_ROOT, "gst")
    os.environ["GST_PLUGIN_PATH"] = plugin_dir + os.pathsep + os.environ.get("GST_PLUGIN_PATH", "")
    Gst.init(None)
    lines = list(launch_lines())
    if not lines:
        print("no gst-launch-1.0 lines found")
        return 1
    failures = []
    with tempfile.TemporaryDirectory() as workdir:
        make_clip(workdir)
        rtsp = RtspServer(os.path.join(workdir, DEMO_CLIP))
        try:
            for origin, line in lines:
                problem = run_line(origin, line, workdir, rtsp)
                if problem:
                    print(f"FAIL {origin}: {problem}")
                    failures.append(problem)
        finally:
            rtsp.stop()
    print(f"{len(lines) - len(failures)} passed, {len(failures)} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
