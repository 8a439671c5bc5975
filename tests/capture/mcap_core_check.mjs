// An independent reader of the project's captures: Foxglove's @mcap/core (npm), run by Node.js.
// Usage: DEIXIS_NODE_DIR=DIR node mcap_core_check.mjs CAPTURE EXPECTED.json (DIR holds node_modules)
// EXPECTED.json is `deixis inspect CAPTURE --json`: the channels, with messages and bytes each.
// Reads the file twice, with the indexed reader (summary, chunk indexes, message indexes: seeking
// by time) and the streaming reader (record by record, CRCs checked), and fails unless both agree
// with EXPECTED on the channels, their schemas and encodings, and every channel's count and bytes.
import { createRequire } from "node:module";
import { open, readFile } from "node:fs/promises";

const require = createRequire(`${process.env.DEIXIS_NODE_DIR}/`);
const { McapIndexedReader, McapStreamReader } = require("@mcap/core");

const [capture, expectedPath] = process.argv.slice(2);
const expected = JSON.parse(await readFile(expectedPath, "utf8"));
let failures = 0;
const fail = (what) => { console.log(`FAIL ${what}`); failures++; };

// Indexed.
const fh = await open(capture, "r");
const size = (await fh.stat()).size;
const readable = {
  size: async () => BigInt(size),
  read: async (offset, length) => {
    const buf = new Uint8Array(Number(length));
    await fh.read(buf, 0, Number(length), Number(offset));
    return buf;
  },
};
const indexed = await McapIndexedReader.Initialize({ readable });
const byTopic = new Map();
for (const ch of indexed.channelsById.values()) byTopic.set(ch.topic, { channel: ch, messages: 0, bytes: 0 });
let last = -1n;
for await (const m of indexed.readMessages({ validateCrcs: true })) {
  const ch = indexed.channelsById.get(m.channelId);
  const t = byTopic.get(ch.topic);
  t.messages++;
  t.bytes += m.data.byteLength;
  if (m.logTime < last) fail(`messages out of time order at ${m.logTime}`);
  last = m.logTime;
}
// Seeking: the second half of the capture by time, through the chunk indexes.
const stats = indexed.statistics;
if (stats && stats.messageCount > 0n) {
  const mid = stats.messageStartTime + (stats.messageEndTime - stats.messageStartTime) / 2n;
  let n = 0;
  for await (const m of indexed.readMessages({ startTime: mid })) { if (m.logTime < mid) fail("seek returned an earlier message"); n++; }
  console.log(`seek from ${mid}: ${n} messages`);
}
await fh.close();

// Streaming.
const stream = new McapStreamReader({ validateCrcs: true });
stream.append(await readFile(capture));
const streamed = new Map();
const channels = new Map();
let records = 0;
for (let rec; (rec = stream.nextRecord()); ) {
  records++;
  if (rec.type === "Channel") channels.set(rec.id, rec.topic);
  if (rec.type === "Message") {
    const topic = channels.get(rec.channelId);
    const s = streamed.get(topic) ?? { messages: 0, bytes: 0 };
    s.messages++;
    s.bytes += rec.data.byteLength;
    streamed.set(topic, s);
  }
}
if (!stream.done()) fail("the streaming reader did not reach the end magic");

const want = expected.channels;
if (Object.keys(want).length !== byTopic.size) fail(`channels: deixis ${Object.keys(want).length}, @mcap/core ${byTopic.size}`);
for (const [topic, w] of Object.entries(want)) {
  const got = byTopic.get(topic);
  if (!got) { fail(`channel ${topic} missing`); continue; }
  const schema = indexed.schemasById.get(got.channel.schemaId);
  if (got.channel.messageEncoding !== w.encoding) fail(`${topic}: message encoding ${got.channel.messageEncoding}, deixis ${w.encoding}`);
  if (w.encoding === "deixis.invocations.v1") {
    // An operator's invocation log: no schema (schema id 0, as MCAP has it for schemaless channels).
    if (got.channel.schemaId !== 0) fail(`${topic}: an invocation log with schema id ${got.channel.schemaId}`);
  } else {
    if (got.channel.messageEncoding !== "flatbuffer") fail(`${topic}: message encoding ${got.channel.messageEncoding}`);
    if (!schema || schema.encoding !== "flatbuffer" || schema.name !== w.schema) fail(`${topic}: schema ${schema?.name} / ${schema?.encoding}`);
    if (schema && new TextDecoder().decode(schema.data.slice(4, 8)) !== "BFBS") fail(`${topic}: schema data is not a binary flatbuffers schema`);
  }
  if (got.messages !== w.messages || got.bytes !== w.bytes) fail(`${topic}: deixis ${w.messages} messages / ${w.bytes} bytes, indexed ${got.messages} / ${got.bytes}`);
  const s = streamed.get(topic) ?? { messages: 0, bytes: 0 };
  if (s.messages !== w.messages || s.bytes !== w.bytes) fail(`${topic}: deixis ${w.messages} / ${w.bytes}, streamed ${s.messages} / ${s.bytes}`);
}
if (stats && Number(stats.messageCount) !== expected.messages) fail(`statistics: ${stats.messageCount} messages, deixis ${expected.messages}`);
console.log(`@mcap/core: ${byTopic.size} channels, ${expected.messages} messages, ${indexed.chunkIndexes.length} chunks, ${records} records streamed`);
process.exit(failures ? 1 : 0);
