// Writes Foxglove's visualization schemas as flatbuffers .fbs files into a folder, from the npm
// package @foxglove/schemas (its own generator), for flatc to compile at build time. Nothing it
// writes is committed. Usage: DEIXIS_NODE_DIR=DIR node foxglove_fbs.mjs OUT_DIR
import { createRequire } from "node:module";
import { mkdirSync, writeFileSync } from "node:fs";

const require = createRequire(`${process.env.DEIXIS_NODE_DIR}/`);
const { foxgloveMessageSchemas, foxgloveEnumSchemas } = require("@foxglove/schemas/internal");
const fb = require("@foxglove/schemas/dist/internal/generateFlatbufferSchema.js");

const out = process.argv[2];
mkdirSync(out, { recursive: true });
writeFileSync(`${out}/Time.fbs`, fb.TIME_FB);
writeFileSync(`${out}/Duration.fbs`, fb.DURATION_FB);
writeFileSync(`${out}/ByteVector.fbs`, fb.BYTE_VECTOR_FB);
let n = 0;
for (const schema of Object.values(foxgloveMessageSchemas)) {
  if (schema.name === "Timestamp" || schema.name === "Duration") continue;  // Time.fbs, Duration.fbs
  const enums = Object.values(foxgloveEnumSchemas).filter((e) => e.parentSchemaName === schema.name);
  writeFileSync(`${out}/${fb.flatbufferMessageSchemaName(schema)}.fbs`, fb.generateFlatbuffers(schema, enums));
  n++;
}
console.log(`foxglove_fbs: ${n} schemas in ${out}`);
