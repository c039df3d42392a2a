// SPDX-License-Identifier: LGPL-2.1-or-later
// Checks every message chtmavlink packs and unpacks against npm mavlink-mappings (the
// definitions generated from mavlink's XML, as node-mavlink uses them): CRC_EXTRA, the length
// with and without extensions, a frame packed by chtmavlink decoded by node-mavlink field by
// field, and a frame packed by node-mavlink unpacked by chtmavlink.
// Usage: node check-layouts.cjs PATH/TO/mavlink-layouts   (NODE_PATH names node-mavlink)
'use strict';

const { execFileSync } = require('child_process');
const {
  MavLinkPacketSplitter, MavLinkPacketParser, MavLinkProtocolV2, minimal, common,
} = require('node-mavlink');

const tool = process.argv[2];
const REGISTRY = { ...minimal.REGISTRY, ...common.REGISTRY };
const SIZES = { uint8_t: 1, int8_t: 1, char: 1, uint16_t: 2, int16_t: 2, uint32_t: 4, int32_t: 4,
  float: 4, uint64_t: 8, int64_t: 8, double: 8, uint8_t_mavlink_version: 1 };
let failures = 0;
const fail = (m) => { console.error(`FAIL: ${m}`); ++failures; };

function fieldSize(f) {
  const base = SIZES[f.type.replace('[]', '')];
  return f.length ? base * f.length : base;
}

// node-mavlink gives uint8_t[] text fields as byte arrays, char[] as strings.
function normal(v) {
  if (Array.isArray(v)) v = Buffer.from(v.filter((x) => x !== 0)).toString('latin1');
  if (typeof v === 'string') return v.replace(/\0+$/, '');
  if (typeof v === 'bigint') return Number(v);
  return v;
}

function same(a, b) {
  a = normal(a); b = normal(b);
  if (typeof a === 'number' && typeof b === 'number')
    return a === b || Math.abs(a - b) <= 1e-6 * Math.max(1, Math.abs(a)) || (isNaN(a) && isNaN(b));
  return a === b;
}

function decodeWithNode(hex) {
  return new Promise((resolve) => {
    const got = [];
    const splitter = new MavLinkPacketSplitter();
    const parser = splitter.pipe(new MavLinkPacketParser());
    parser.on('data', (packet) => got.push(packet));
    splitter.on('end', () => {});
    splitter.write(Buffer.from(hex, 'hex'));
    setImmediate(() => resolve({ got, invalid: splitter.invalidPackages }));
  });
}

async function main() {
  const rows = execFileSync(tool, { encoding: 'utf8' }).trim().split('\n').map((l) => JSON.parse(l));
  let checked = 0;
  for (const row of rows) {
    const clazz = REGISTRY[row.id];
    if (!clazz) {
      // PROTOCOL_VERSION (300) is missing from mavlink-mappings; its CRC_EXTRA 217 and length 22
      // are c_library_v2's MAVLINK_MSG_ID_300_CRC and _LEN.
      if (row.id === 300 && row.crcExtra === 217 && row.length === 22 && row.baseLength === 22) {
        console.log(`${row.name}: not in mavlink-mappings; matches c_library_v2 (217, 22)`);
        continue;
      }
      fail(`${row.name} (${row.id}) is not in mavlink-mappings`);
      continue;
    }
    const base = clazz.FIELDS.filter((f) => !f.extension).reduce((n, f) => n + fieldSize(f), 0);
    if (clazz.MSG_NAME !== row.name) fail(`${row.id}: name ${row.name}, mappings ${clazz.MSG_NAME}`);
    if (clazz.MAGIC_NUMBER !== row.crcExtra)
      fail(`${row.name}: CRC_EXTRA ${row.crcExtra}, mappings ${clazz.MAGIC_NUMBER}`);
    if (clazz.PAYLOAD_LENGTH !== row.length)
      fail(`${row.name}: length ${row.length}, mappings ${clazz.PAYLOAD_LENGTH}`);
    if (base !== row.baseLength) fail(`${row.name}: base length ${row.baseLength}, mappings ${base}`);
    for (const f of clazz.FIELDS)
      if (!(f.name in row.fields)) fail(`${row.name}: field ${f.name} (${f.source}) not packed here`);

    // chtmavlink -> node-mavlink.
    const { got, invalid } = await decodeWithNode(row.frame);
    if (invalid || got.length !== 1) { fail(`${row.name}: node-mavlink did not take our frame`); continue; }
    const message = got[0].protocol.data(got[0].payload, clazz);
    for (const [name, want] of Object.entries(row.fields))
      if (!same(message[name], want)) fail(`${row.name}.${name}: packed ${want}, node-mavlink read ${message[name]}`);

    // node-mavlink -> chtmavlink.
    const theirs = new clazz();
    for (const [name, value] of Object.entries(row.fields)) {
      const field = clazz.FIELDS.find((f) => f.name === name);
      theirs[name] = field && field.type === 'uint8_t[]' ? [...Buffer.from(value, 'latin1')] : value;
    }
    const frame = new MavLinkProtocolV2(1, 100).serialize(theirs, 2).toString('hex');
    const back = JSON.parse(execFileSync(tool, ['decode', frame], { encoding: 'utf8' }).trim());
    if (back.error) { fail(`${row.name}: ${back.error}`); continue; }
    for (const [name, want] of Object.entries(row.fields))
      if (!same(back.fields[name], want)) fail(`${row.name}.${name}: node-mavlink packed ${want}, unpacked ${back.fields[name]}`);
    ++checked;
    console.log(`${row.name}: CRC_EXTRA ${row.crcExtra}, length ${row.baseLength}..${row.length}, `
      + `${clazz.FIELDS.length} fields both ways`);
  }
  if (failures) process.exit(1);
  console.log(`ok: ${checked} messages match mavlink-mappings`);
}

main().catch((e) => { console.error(e.stack || String(e)); process.exit(1); });
