// The point indices of `deixis segment CLOUD --json` against the cloud's own labels, read here
// from the PCD file independently of deixis (header, LZF, the `label` field): each labelled part
// of at least 500 points (mOSD: labels >= 20) is found when one cluster holds >= 80 % of it and is
// >= 80 % that part, as PROVENANCE.md scores. Prints "N/M parts found"; exits 1 below MIN_FOUND,
// or when an index falls outside the cloud or a cluster's indices repeat.
// Usage: node pcd_label_roundtrip.js CLOUD.pcd SEGMENT.json MIN_FOUND
'use strict';
const fs = require('fs');
const [pcdPath, jsonPath, minFoundArg] = process.argv.slice(2);
const fail = (m) => { console.error('pcd_label_roundtrip: ' + m); process.exit(1); };

function lzf(src, outLen) {
  const out = Buffer.alloc(outLen);
  let i = 0, o = 0;
  while (i < src.length) {
    const c = src[i++];
    if (c < 32) {  // a literal run of c + 1 bytes
      if (o + c + 1 > outLen || i + c + 1 > src.length) fail('LZF literal out of bounds');
      src.copy(out, o, i, i + c + 1);
      i += c + 1; o += c + 1;
    } else {  // a back reference
      let len = c >> 5;
      if (len === 7) len += src[i++];
      let ref = o - ((c & 0x1f) << 8) - src[i++] - 1;
      len += 2;
      if (ref < 0 || o + len > outLen) fail('LZF reference out of bounds');
      for (; len > 0; --len) out[o++] = out[ref++];
    }
  }
  if (o !== outLen) fail(`LZF gave ${o} bytes, not ${outLen}`);
  return out;
}

const buf = fs.readFileSync(pcdPath);
const header = {};
let pos = 0;
for (;;) {
  const end = buf.indexOf(0x0a, pos);
  if (end < 0) fail('no DATA line');
  const line = buf.toString('latin1', pos, end).trim();
  pos = end + 1;
  if (line === '' || line.startsWith('#')) continue;
  const [key, ...vals] = line.split(/\s+/);
  header[key] = vals;
  if (key === 'DATA') break;
}
if (header.DATA[0] !== 'binary_compressed') fail('only binary_compressed clouds are read here');
const fields = header.FIELDS, sizes = header.SIZE.map(Number);
const counts = (header.COUNT || fields.map(() => '1')).map(Number);
const n = Number(header.WIDTH[0]) * Number(header.HEIGHT[0]);
const data = lzf(buf.subarray(pos + 8, pos + 8 + buf.readUInt32LE(pos)), buf.readUInt32LE(pos + 4));
// binary_compressed stores each field for every point in turn.
let offset = 0, labels = null;
for (let f = 0; f < fields.length; ++f) {
  if (fields[f] === 'label') {
    if (sizes[f] !== 4 || counts[f] !== 1) fail('label is not one 4-byte value');
    labels = new Uint32Array(n);
    for (let p = 0; p < n; ++p) labels[p] = data.readUInt32LE(offset + 4 * p);
  }
  offset += sizes[f] * counts[f] * n;
}
if (!labels) fail('no label field');

const seg = JSON.parse(fs.readFileSync(jsonPath, 'utf8'));
if (seg.width * seg.height !== n) fail(`the JSON's ${seg.width}x${seg.height} is not the cloud's ${n} points`);
const partSize = new Map();
for (const l of labels) if (l >= 20) partSize.set(l, (partSize.get(l) || 0) + 1);
const inCluster = seg.clusters.map((c) => {
  const seen = new Set(), per = new Map();
  for (const i of c.indices) {
    if (!Number.isInteger(i) || i < 0 || i >= n) fail(`index ${i} outside the cloud`);
    if (seen.has(i)) fail(`index ${i} twice in one cluster`);
    seen.add(i);
    per.set(labels[i], (per.get(labels[i]) || 0) + 1);
  }
  return { size: c.indices.length, per };
});
let parts = 0, found = 0;
for (const [label, size] of partSize) {
  if (size < 500) continue;
  ++parts;
  if (inCluster.some((c) => (c.per.get(label) || 0) >= 0.8 * size && (c.per.get(label) || 0) >= 0.8 * c.size)) ++found;
}
console.log(`${found}/${parts} parts found`);
if (parts === 0) fail('no labelled part to compare with');
if (found < Number(minFoundArg)) fail(`${found} parts found, fewer than ${minFoundArg}`);
