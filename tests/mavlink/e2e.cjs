// SPDX-License-Identifier: LGPL-2.1-or-later
// End to end against node-mavlink (an implementation nobody here wrote): a real pipeline
// tracks a generated moving target as a MAVLink camera on loopback UDP; this ground station
// asks for the camera information, starts tracking with TRACK_RECTANGLE, checks that the
// decoded CAMERA_TRACKING_IMAGE_STATUS boxes follow the ground truth, goes away and comes
// back on another port, sends STOP and sees the status go IDLE; a second ground station is
// served beside it; COMMAND_INT, MESSAGE_INTERVAL both ways and VIDEO_STREAM_INFORMATION.
// Then a second camera with a signing key: good key, bad key, replayed timestamp, and a
// 10,000-packet hostile burst on loopback while it tracks (frames keep flowing, memory and CPU
// of the camera process measured).
// Usage: node e2e.cjs BUILD_ROOT   (NODE_PATH names the node_modules holding node-mavlink)
'use strict';

const { spawn, execFileSync } = require('child_process');
const dgram = require('dgram');
const fs = require('fs');
const os = require('os');
const path = require('path');
const {
  MavLinkPacketSplitter, MavLinkPacketParser, MavLinkProtocolV2, MavLinkPacketSignature, minimal,
  common,
} = require('node-mavlink');

const BUILD = path.resolve(process.argv[2]);
const W = 320, H = 240, STILL = 75, MOVING = 200, RATE = 20;
const REGISTRY = { ...minimal.REGISTRY, ...common.REGISTRY };
const deadline = setTimeout(() => fail('deadline of 150 s passed'), 150000);
const KEY = MavLinkPacketSignature.key('colorhisttrack e2e'); // sha256 of a passphrase
const VIDEO_URI = 'rtsp://127.0.0.1:8554/cam';

let gst = null;
function fail(message) {
  console.error(`FAIL: ${message}`);
  if (gst) gst.kill('SIGKILL');
  process.exit(1);
}
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

// The clip: STILL copies of frame 0 (the ground station picks the target while it stands),
// then the generated motion. Ground truth per output frame.
function makeClip(dir) {
  const raw = path.join(dir, 'gen.rgb');
  execFileSync(path.join(BUILD, 'examples', 'chtgen'), ['--width', `${W}`, '--height', `${H}`,
    '--frames', `${MOVING}`, '--targets', '1', '--seed', '4', '--raw', raw]);
  const truth = [];
  for (const line of fs.readFileSync(`${raw}.gt`, 'utf8').split('\n')) {
    const v = line.trim().split(/\s+/).map(Number);
    if (v.length === 6) truth[v[0]] = { x: v[2], y: v[3], w: v[4], h: v[5] };
  }
  const frameBytes = W * H * 3;
  const data = fs.readFileSync(raw);
  const out = fs.openSync(path.join(dir, 'clip.rgb'), 'w');
  for (let i = 0; i < STILL; ++i) fs.writeSync(out, data, 0, frameBytes);
  fs.writeSync(out, data);
  fs.closeSync(out);
  const clipTruth = [];
  for (let i = 0; i < STILL; ++i) clipTruth.push(truth[0]);
  for (let i = 0; i < MOVING; ++i) clipTruth.push(truth[i]);
  return { clip: path.join(dir, 'clip.rgb'), truth: clipTruth };
}

function iou(a, b) {
  const x0 = Math.max(a.x, b.x), y0 = Math.max(a.y, b.y);
  const x1 = Math.min(a.x + a.w, b.x + b.w), y1 = Math.min(a.y + a.h, b.y + b.h);
  const inter = Math.max(0, x1 - x0) * Math.max(0, y1 - y0);
  return inter / (a.w * a.h + b.w * b.h - inter);
}

async function freePort() {
  const s = dgram.createSocket('udp4');
  await new Promise((r) => s.bind(0, '127.0.0.1', r));
  const port = s.address().port;
  await new Promise((r) => s.close(r));
  return port;
}

// A ground station socket: decodes what arrives with node-mavlink, sends with it.
class Station {
  constructor(cameraPort, { key = null, sysid = 255 } = {}) {
    this.cameraPort = cameraPort;
    this.key = key;
    this.protocol = new MavLinkProtocolV2(sysid, 190, key ? MavLinkProtocolV2.IFLAG_SIGNED : 0);
    this.seq = 0;
    this.lastMs = 0;
    this.socket = dgram.createSocket('udp4');
    this.splitter = new MavLinkPacketSplitter();
    this.handlers = [];
    this.splitter.pipe(new MavLinkPacketParser()).on('data', (packet) => {
      const clazz = REGISTRY[packet.header.msgid];
      if (!clazz) return;
      const message = packet.protocol.data(packet.payload, clazz);
      this.lastPacket = packet;
      for (const h of this.handlers) h(packet.header, message, clazz, packet);
    });
    this.socket.on('message', (buf) => this.splitter.write(buf));
  }
  async open() {
    await new Promise((r) => this.socket.bind(0, '127.0.0.1', r));
    return this;
  }
  on(handler) { this.handlers.push(handler); }
  // The bytes sent (signed with `key`, default the station's, with a timestamp that always
  // moves forward: one millisecond is the resolution node-mavlink signs with).
  send(message, key = this.key) {
    let buf = this.protocol.serialize(message, this.seq++ & 255);
    if (key) {
      this.lastMs = Math.max(Date.now(), this.lastMs + 1);
      buf = this.protocol.sign(buf, 0, key, this.lastMs);
    }
    this.socket.send(buf, this.cameraPort, '127.0.0.1');
    return buf;
  }
  sendRaw(buffer) { this.socket.send(buffer, this.cameraPort, '127.0.0.1'); }
  hello() {
    const hb = new minimal.Heartbeat();
    hb.type = minimal.MavType.GCS;
    hb.autopilot = minimal.MavAutopilot.INVALID;
    hb.mavlinkVersion = 3;
    this.send(hb);
  }
  wait(predicate, ms, what) {
    return new Promise((resolve) => {
      const timer = setTimeout(() => fail(`no ${what} within ${ms} ms`), ms);
      const h = (header, message, clazz) => {
        if (predicate(header, message, clazz)) {
          clearTimeout(timer);
          this.handlers = this.handlers.filter((x) => x !== h);
          resolve(message);
        }
      };
      this.on(h);
    });
  }
  ack(command, ms = 3000) {
    return this.wait((h, m, c) => c === common.CommandAck && m.command === command, ms,
      `COMMAND_ACK for ${command}`);
  }
  // Whether a message `predicate` accepts arrives within `ms` (no failure when none does).
  arrives(predicate, ms) {
    return new Promise((resolve) => {
      const h = (header, message, clazz) => {
        if (predicate(header, message, clazz)) done(true);
      };
      const timer = setTimeout(() => done(false), ms);
      const done = (v) => {
        clearTimeout(timer);
        this.handlers = this.handlers.filter((x) => x !== h);
        resolve(v);
      };
      this.on(h);
    });
  }
  close() { return new Promise((r) => this.socket.close(r)); }
}

function command(clazz, fields) {
  const c = new clazz();
  c.targetSystem = 1;
  c.targetComponent = 100;
  Object.assign(c, fields);
  return c;
}

async function main() {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'cht-mavlink-'));
  const { clip, truth } = makeClip(dir);
  const cameraPort = await freePort();
  const pipeline = [
    '-q', 'filesrc', `location=${clip}`, '!', 'rawvideoparse', `width=${W}`, `height=${H}`,
    'format=rgb', 'framerate=25/1', '!', 'clocksync', '!', 'colorhisttrack', '!',
    'mavlinkcamera', 'bind-address=127.0.0.1', `bind-port=${cameraPort}`, `status-rate=${RATE}`,
    `video-uri=${VIDEO_URI}`, '!', 'fakesink',
  ];
  gst = spawn('gst-launch-1.0', pipeline, { stdio: ['ignore', 'inherit', 'inherit'] });
  let gstExit = null;
  gst.on('exit', (code) => { gstExit = code; });

  // No remote-host: the camera serves whoever talks to it. Say hello until it answers.
  let station = await new Station(cameraPort).open();
  const heartbeat = station.wait((h, m, c) => c === minimal.Heartbeat, 20000, 'camera HEARTBEAT');
  const hello = setInterval(() => station.hello(), 200);
  const hb = await heartbeat;
  clearInterval(hello);
  const started = Date.now(); // frames flow from about now (the camera starts with the pipeline)
  if (hb.type !== minimal.MavType.CAMERA) fail(`heartbeat type ${hb.type}, not CAMERA`);

  // Garbage and a corrupted frame first: ignored, the camera keeps answering.
  station.sendRaw(Buffer.from([0x00, 0xfd, 0x03, 0x55]));
  const bad = station.protocol.serialize(command(common.RequestMessageCommand,
    { messageId: common.CameraInformation.MSG_ID }), 99);
  bad[bad.length - 1] ^= 0xff;
  station.sendRaw(bad);

  const info = station.wait((h, m, c) => c === common.CameraInformation, 3000,
    'CAMERA_INFORMATION');
  station.send(command(common.RequestMessageCommand, { messageId: common.CameraInformation.MSG_ID }));
  const infoAck = await station.ack(common.MavCmd.REQUEST_MESSAGE);
  if (infoAck.result !== common.MavResult.ACCEPTED) fail(`REQUEST_MESSAGE result ${infoAck.result}`);
  const ci = await info;
  const caps = common.CameraCapFlags.HAS_TRACKING_POINT | common.CameraCapFlags.HAS_TRACKING_RECTANGLE
    | common.CameraCapFlags.HAS_VIDEO_STREAM;
  if ((ci.flags & caps) !== caps) fail(`camera flags ${ci.flags} lack the tracking and video flags`);
  if (ci.resolutionH !== W || ci.resolutionV !== H) fail(`resolution ${ci.resolutionH}x${ci.resolutionV}`);
  if (!Number.isNaN(ci.focalLength) || !Number.isNaN(ci.sensorSizeH)) fail('focal length or sensor size not NaN');
  console.log(`camera information: flags ${ci.flags}, ${ci.resolutionH}x${ci.resolutionV}`);

  // "Sent while in active tracking": nothing while idle, unasked.
  if (await station.arrives((h, m, c) => c === common.CameraTrackingImageStatus, 300))
    fail('a status stream while idle');

  // Track the target while it stands still (the first STILL frames).
  const t0 = truth[0];
  for (;;) {
    station.send(command(common.CameraTrackRectangleCommand, {
      topLeftCornerX: t0.x / W, topLeftCornerY: t0.y / H,
      bottomRightCornerX: (t0.x + t0.w) / W, bottomRightCornerY: (t0.y + t0.h) / H,
    }));
    const ack = await station.ack(common.MavCmd.CAMERA_TRACK_RECTANGLE);
    if (ack.result === common.MavResult.ACCEPTED) break;
    if (ack.result !== common.MavResult.TEMPORARILY_REJECTED) fail(`TRACK_RECTANGLE result ${ack.result}`);
    await sleep(100);
  }
  const trackedAt = Date.now();
  if (trackedAt - started > (STILL / 25) * 1000 * 0.8)
    fail(`tracking started ${trackedAt - started} ms after the first heartbeat: the target moved`);

  const statuses = [];
  const collect = (h, m, c) => {
    if (c === common.CameraTrackingImageStatus) statuses.push({ at: Date.now(), s: m });
  };
  station.on(collect);
  await sleep(3000);

  // The ground station goes away, and comes back on another port: served again.
  await station.close();
  const before = statuses.length;
  await sleep(300);
  station = await new Station(cameraPort).open();
  station.on(collect);
  station.hello();
  await station.wait((h, m, c) => c === common.CameraTrackingImageStatus, 3000,
    'status after coming back');
  await sleep(2500);
  if (statuses.length <= before + 10) fail('the ground station that came back is not served');

  station.send(command(common.CameraStopTrackingCommand, {}));
  const stopAck = await station.ack(common.MavCmd.CAMERA_STOP_TRACKING);
  if (stopAck.result !== common.MavResult.ACCEPTED) fail(`STOP result ${stopAck.result}`);
  const stoppedAt = Date.now();
  await station.wait((h, m, c) => c === common.CameraTrackingImageStatus
    && m.trackingStatus === common.CameraTrackingStatusFlags.IDLE, 2000, 'IDLE after STOP');

  // The boxes follow the target: each one matches the truth of some frame, and those frames
  // move forward through the clip.
  const active = statuses.filter((x) => x.at < stoppedAt
    && x.s.trackingStatus === common.CameraTrackingStatusFlags.ACTIVE);
  if (active.length < 30) fail(`only ${active.length} ACTIVE statuses`);
  let matched = 0, backwards = 0, last = -1;
  const frames = [];
  for (const { s } of active) {
    const box = { x: s.recTopX * W, y: s.recTopY * H, w: (s.recBottomX - s.recTopX) * W,
      h: (s.recBottomY - s.recTopY) * H };
    let best = -1, bestIou = 0;
    truth.forEach((t, i) => { const v = iou(box, t); if (v > bestIou) { bestIou = v; best = i; } });
    if (bestIou >= 0.5) {
      ++matched;
      if (last >= 0 && best < last - 5) ++backwards;
      last = Math.max(last, best);
      frames.push(best);
    }
  }
  const moved = Math.max(...frames) - Math.min(...frames.filter((f) => f >= STILL), STILL);
  const spanSeconds = (active[active.length - 1].at - active[0].at) / 1000;
  const rate = (active.length - 1) / spanSeconds;
  console.log(`statuses: ${active.length} ACTIVE over ${spanSeconds.toFixed(1)} s = ${rate.toFixed(1)} Hz`
    + ` (status-rate=${RATE}); ${matched} match the truth (IoU >= 0.5); `
    + `they follow ${moved} frames of motion; ${backwards} step back`);
  console.log(`node-mavlink splitter: ${station.splitter.validPackages} valid, `
    + `${station.splitter.invalidPackages} invalid packets`);
  if (station.splitter.invalidPackages !== 0) fail('node-mavlink found invalid packets (CRC)');
  if (matched < 0.9 * active.length) fail(`only ${matched} of ${active.length} boxes match the truth`);
  if (moved < 40) fail(`the boxes followed only ${moved} frames of motion`);
  if (backwards > 0.1 * matched) fail(`${backwards} boxes step back in time`);

  await protocolChecks(station);
  await station.close();
  gst.kill('SIGINT');
  await sleep(200);
  if (gstExit !== null && gstExit !== 0) fail(`gst-launch-1.0 exited with ${gstExit}`);
  gst.kill('SIGKILL');

  await signedAndHostile(clip, truth);
  fs.rmSync(dir, { recursive: true, force: true });
  clearTimeout(deadline);
  console.log('ok');
  process.exit(0);
}

// COMMAND_INT, MESSAGE_INTERVAL both ways, VIDEO_STREAM_INFORMATION, a second ground station.
async function protocolChecks(station) {
  const ci = new common.CommandInt();
  ci.targetSystem = 1;
  ci.targetComponent = 100;
  ci.command = common.MavCmd.REQUEST_MESSAGE;
  ci._param1 = common.CameraInformation.MSG_ID;
  const info = station.wait((h, m, c) => c === common.CameraInformation, 3000, 'CAMERA_INFORMATION (COMMAND_INT)');
  station.send(ci);
  const ciAck = await station.ack(common.MavCmd.REQUEST_MESSAGE);
  if (ciAck.result !== common.MavResult.ACCEPTED) fail(`COMMAND_INT REQUEST_MESSAGE result ${ciAck.result}`);
  await info;
  console.log('COMMAND_INT: acked ACCEPTED, CAMERA_INFORMATION sent');

  const interval = async (clazz, fields, what) => {
    const reply = station.wait((h, m, c) => c === common.MessageInterval, 3000, `MESSAGE_INTERVAL after ${what}`);
    const c = command(clazz, fields);
    station.send(c);
    const ack = await station.ack(c.command);
    if (ack.result !== common.MavResult.ACCEPTED) fail(`${what} result ${ack.result}`);
    return reply;
  };
  const status = common.CameraTrackingImageStatus.MSG_ID;
  let mi = await interval(common.GetMessageIntervalCommand, { messageId: status }, 'GET_MESSAGE_INTERVAL');
  if (mi.messageId !== status || mi.intervalUs !== 1e6 / RATE) fail(`MESSAGE_INTERVAL ${mi.messageId} ${mi.intervalUs}`);
  mi = await interval(common.SetMessageIntervalCommand, { messageId: status, interval: 100000 }, 'SET_MESSAGE_INTERVAL');
  if (mi.intervalUs !== 100000) fail(`SET_MESSAGE_INTERVAL then MESSAGE_INTERVAL ${mi.intervalUs}`);
  // The interval asks for the stream even while idle.
  let n = 0;
  const count = (h, m, c) => { if (c === common.CameraTrackingImageStatus) ++n; };
  station.on(count);
  await sleep(1000);
  station.handlers = station.handlers.filter((x) => x !== count);
  if (n < 7 || n > 13) fail(`${n} statuses in 1 s at an interval of 100 ms`);
  const huge = command(common.SetMessageIntervalCommand, { messageId: status, interval: 9.3e15 });
  station.send(huge);
  const hugeAck = await station.ack(common.MavCmd.SET_MESSAGE_INTERVAL);
  if (hugeAck.result !== common.MavResult.DENIED) fail(`an interval of 9.3e15 us: result ${hugeAck.result}`);
  console.log(`MESSAGE_INTERVAL: GET ${1e6 / RATE} us, SET 100000 us -> ${n} statuses/s, 9.3e15 us DENIED`);

  const video = station.wait((h, m, c) => c === common.VideoStreamInformation, 3000, 'VIDEO_STREAM_INFORMATION');
  station.send(command(common.RequestMessageCommand, { messageId: common.VideoStreamInformation.MSG_ID }));
  await station.ack(common.MavCmd.REQUEST_MESSAGE);
  const v = await video;
  if (v.uri !== VIDEO_URI || v.type !== common.VideoStreamType.RTSP || v.resolutionH !== W)
    fail(`VIDEO_STREAM_INFORMATION ${v.uri} type ${v.type} ${v.resolutionH}x${v.resolutionV}`);
  console.log(`VIDEO_STREAM_INFORMATION: ${v.uri}, ${v.resolutionH}x${v.resolutionV} at ${v.framerate} fps`);

  // A second ground station: both are served (no remote-host), neither takes the other's stream.
  const second = await new Station(station.cameraPort, { sysid: 250 }).open();
  const got = [0, 0], beats = [0, 0];
  [station, second].forEach((s, i) => s.on((h, m, c) => {
    if (c === common.CameraTrackingImageStatus) ++got[i];
    if (c === minimal.Heartbeat) ++beats[i];
  }));
  second.hello();
  await sleep(2200);
  if (got[0] < 15 || got[1] < 15 || beats[0] < 2 || beats[1] < 2)
    fail(`two ground stations: statuses ${got}, heartbeats ${beats} in 2.2 s`);
  console.log(`two ground stations: statuses ${got.join(' and ')}, heartbeats ${beats.join(' and ')} in 2.2 s`);
  await second.close();
}

function usage(pid) {
  const status = fs.readFileSync(`/proc/${pid}/status`, 'utf8');
  const rss = Number(/VmRSS:\s+(\d+)/.exec(status)[1]) / 1024;
  const stat = fs.readFileSync(`/proc/${pid}/stat`, 'utf8').split(') ')[1].split(' ');
  const ticks = Number(stat[11]) + Number(stat[12]); // utime + stime
  return { rss, cpu: ticks / 100, at: Date.now() }; // USER_HZ is 100 on Linux
}

// A camera with a signing key: the good key, a bad key and a replay; then a hostile burst.
async function signedAndHostile(clip, truth) {
  const port = await freePort();
  const camera = spawn('gst-launch-1.0', [
    '-q', '-e', 'filesrc', `location=${clip}`, '!', 'rawvideoparse', `width=${W}`, `height=${H}`,
    'format=rgb', 'framerate=25/1', '!', 'clocksync', '!', 'colorhisttrack', '!',
    'mavlinkcamera', 'bind-address=127.0.0.1', `bind-port=${port}`, `status-rate=${RATE}`,
    `signing-key=${KEY.toString('hex')}`, '!', 'fakesink',
  ], { stdio: ['ignore', 'inherit', 'pipe'], env: { ...process.env, GST_DEBUG: '*:1,mavlinkcamera:4' } });
  gst = camera;
  let log = '';
  camera.stderr.on('data', (d) => { log = (log + d.toString()).slice(-20000); });
  const exited = new Promise((r) => camera.on('exit', r));
  const gcs = await new Station(port, { key: KEY }).open();
  const hb = gcs.wait((h, m, c) => c === minimal.Heartbeat, 20000, 'signed camera HEARTBEAT');
  const hello = setInterval(() => gcs.hello(), 200);
  await hb;
  clearInterval(hello);
  const sig = gcs.lastPacket.signature;
  if (!sig || !sig.matches(KEY)) fail('the camera heartbeat is not signed with the key');

  const t0 = truth[0];
  const track = command(common.CameraTrackRectangleCommand, {
    topLeftCornerX: t0.x / W, topLeftCornerY: t0.y / H,
    bottomRightCornerX: (t0.x + t0.w) / W, bottomRightCornerY: (t0.y + t0.h) / H,
  });
  for (;;) {
    gcs.send(track);
    const ack = await gcs.ack(common.MavCmd.CAMERA_TRACK_RECTANGLE);
    if (ack.result === common.MavResult.ACCEPTED) break;
    if (ack.result !== common.MavResult.TEMPORARILY_REJECTED) fail(`signed TRACK_RECTANGLE result ${ack.result}`);
    await sleep(100);
  }
  const request = command(common.RequestMessageCommand, { messageId: common.CameraInformation.MSG_ID });
  const isAck = (h, m, c) => c === common.CommandAck && m.command === common.MavCmd.REQUEST_MESSAGE;
  gcs.send(request, null);
  if (await gcs.arrives(isAck, 500)) fail('an unsigned command was obeyed');
  gcs.send(request, MavLinkPacketSignature.key('not the key'));
  if (await gcs.arrives(isAck, 500)) fail('a command signed with another key was obeyed');
  const good = gcs.send(request);
  if (!(await gcs.arrives(isAck, 2000))) fail('a command signed with the key was not answered');
  gcs.sendRaw(good);
  if (await gcs.arrives(isAck, 500)) fail('a replayed signed command was obeyed');
  console.log('signing: good key answered; unsigned, bad key and replayed timestamp refused');

  // The hostile burst: 10,000 datagrams on loopback, in 50 batches of 200, 20 ms apart:
  // unsigned and forged track commands, replays of the good frame, garbage, strangers'
  // heartbeats and a huge SET_MESSAGE_INTERVAL.
  const hostile = await new Station(port, { sysid: 66 }).open();
  const forged = [];
  for (let i = 0; i < 10; ++i) {
    const x = 0.05 * i;
    const t = command(common.CameraTrackRectangleCommand, { topLeftCornerX: x, topLeftCornerY: 0.1,
      bottomRightCornerX: x + 0.3, bottomRightCornerY: 0.5 });
    forged.push(hostile.protocol.serialize(t, i));
    forged.push(new MavLinkProtocolV2(66, 190, MavLinkProtocolV2.IFLAG_SIGNED).sign(
      new MavLinkProtocolV2(66, 190, MavLinkProtocolV2.IFLAG_SIGNED).serialize(t, i), 0,
      MavLinkPacketSignature.key('forged'), Date.now()));
  }
  const hb66 = new minimal.Heartbeat();
  hb66.type = minimal.MavType.GCS;
  forged.push(hostile.protocol.serialize(hb66, 1));
  forged.push(hostile.protocol.serialize(command(common.SetMessageIntervalCommand,
    { messageId: common.CameraTrackingImageStatus.MSG_ID, interval: 1e30 }), 2));
  const garbage = Buffer.alloc(64);
  const statuses = [];
  gcs.on((h, m, c) => { if (c === common.CameraTrackingImageStatus) statuses.push({ at: Date.now(), s: m }); });
  await sleep(1000);
  const before = usage(camera.pid);
  const burstStart = Date.now();
  let sent = 0;
  for (let batch = 0; batch < 50; ++batch) {
    for (let i = 0; i < 200; ++i, ++sent) {
      const k = sent % 25;
      if (k < forged.length) hostile.sendRaw(forged[k]);
      else if (k === 22) hostile.sendRaw(good);
      else { for (let j = 0; j < 64; ++j) garbage[j] = (sent * 31 + j * 7) & 255; hostile.sendRaw(garbage); }
    }
    await sleep(20);
  }
  const burstEnd = Date.now();
  await sleep(500);
  const after = usage(camera.pid);
  const during = statuses.filter((x) => x.at >= burstStart && x.at <= burstEnd + 500);
  const boxes = new Set(during.map((x) => `${x.s.recTopX.toFixed(4)},${x.s.recTopY.toFixed(4)}`));
  const active = during.filter((x) => x.s.trackingStatus === common.CameraTrackingStatusFlags.ACTIVE
    || x.s.trackingStatus === common.CameraTrackingStatusFlags.COASTING);
  const seconds = (after.at - before.at) / 1000;
  const cpu = (100 * (after.cpu - before.cpu)) / seconds;
  console.log(`hostile burst: ${sent} datagrams in ${((burstEnd - burstStart) / 1000).toFixed(2)} s; `
    + `camera RSS ${before.rss.toFixed(1)} -> ${after.rss.toFixed(1)} MiB, CPU ${cpu.toFixed(0)} % of a core `
    + `over ${seconds.toFixed(2)} s; the ground station got ${during.length} statuses `
    + `(${active.length} tracking, ${boxes.size} distinct boxes)`);
  if (sent !== 10000) fail(`sent ${sent}`);
  if (after.rss - before.rss > 20) fail(`RSS grew by ${(after.rss - before.rss).toFixed(1)} MiB`);
  if (cpu > 150) fail(`the camera took ${cpu.toFixed(0)} % CPU during the burst`);
  if (during.length < 0.5 * RATE * (burstEnd + 500 - burstStart) / 1000) fail(`only ${during.length} statuses during the burst`);
  if (active.length !== during.length) fail('the forged commands changed the tracking');
  if (boxes.size < 5) fail(`the box moved only ${boxes.size} times: frames stalled`);
  // Still answering the ground station, still tracking its target.
  gcs.send(command(common.GetMessageIntervalCommand, { messageId: common.CameraTrackingImageStatus.MSG_ID }));
  const last = await gcs.ack(common.MavCmd.GET_MESSAGE_INTERVAL);
  if (last.result !== common.MavResult.ACCEPTED) fail(`after the burst: result ${last.result}`);
  await hostile.close();
  await gcs.close();
  // gst-launch -e: EOS, then the element stops and logs its counters.
  camera.kill('SIGINT');
  await Promise.race([exited, sleep(3000)]);
  camera.kill('SIGKILL');
  const counters = /stopped: (.*)/.exec(log);
  console.log(`signed camera: ${counters ? counters[1] : '(no counters logged)'}`);
}

main().catch((e) => fail(e.stack || String(e)));
