// Is FILE valid Chrome trace event JSON (the format Perfetto and chrome://tracing open)?
// {"traceEvents": [...]} where every event has ph, pid, tid; complete events (ph X) a name,
// ts and dur >= 0 in microseconds; metadata events (ph M) name a thread or process.
import { readFileSync } from "node:fs";
const t = JSON.parse(readFileSync(process.argv[2], "utf8"));
let bad = 0, slices = 0, tracks = new Set();
const fail = (e, why) => { if (bad++ < 5) console.log(`FAIL ${why}: ${JSON.stringify(e)}`); };
if (!Array.isArray(t.traceEvents)) { console.log("FAIL no traceEvents array"); process.exit(1); }
for (const e of t.traceEvents) {
  if (typeof e.ph !== "string" || !Number.isInteger(e.pid) || !Number.isInteger(e.tid)) { fail(e, "ph/pid/tid"); continue; }
  if (e.ph === "X") {
    slices++;
    if (typeof e.name !== "string" || typeof e.ts !== "number" || typeof e.dur !== "number" || e.dur < 0) fail(e, "complete event");
  } else if (e.ph === "M") {
    if (!["thread_name", "process_name"].includes(e.name) || typeof e.args?.name !== "string") fail(e, "metadata");
    if (e.name === "thread_name") tracks.add(e.tid);
  } else fail(e, "phase");
}
console.log(`${t.traceEvents.length} events: ${slices} slices on ${tracks.size} operator tracks, ${bad} malformed`);
process.exit(bad || slices === 0 ? 1 : 0);
