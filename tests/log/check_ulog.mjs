// Reads a Windhover .ulg with @foxglove/ulog (Foxglove's reader: no one here wrote it) and checks
// it against the CSV the same run wrote (docs/ulog.md, "Checked by another reader"):
//   node check_ulog.mjs ULG TOPIC CSV [--info KEY=VALUE]... [--param NAME=VALUE]... [--min-params N]
// Every data message of TOPIC is one CSV row, in order; its timestamp is the CSV's first column
// (seconds) in microseconds; every other field equals the CSV's value of the same name, read as
// the float32 the file holds. Exits 1 naming the first difference; prints a summary when all agree.
import { readFileSync } from "node:fs";
import { createRequire } from "node:module";

const require = createRequire(process.env.WINDHOVER_NPM_PREFIX ? `${process.env.WINDHOVER_NPM_PREFIX}/` : import.meta.url);
const { ULog } = require("@foxglove/ulog");
const { FileReader } = require("@foxglove/ulog/node");

function fail(message) {
  console.error(`check_ulog: FAIL: ${message}`);
  process.exit(1);
}

const [ulgPath, topic, csvPath, ...rest] = process.argv.slice(2);
if (!ulgPath || !topic || !csvPath) fail("usage: check_ulog.mjs ULG TOPIC CSV [--info K=V]... [--param N=V]... [--min-params N]");
const expectInfo = [];
const expectParams = [];
let minParams = 0;
for (let i = 0; i < rest.length; i += 2) {
  const [key, value] = rest[i + 1].split(/=(.*)/s);
  if (rest[i] === "--info") expectInfo.push([key, value]);
  else if (rest[i] === "--param") expectParams.push([key, Number(value)]);
  else if (rest[i] === "--min-params") minParams = Number(rest[i + 1]);
  else fail(`unknown option ${rest[i]}`);
}

const ulog = new ULog(new FileReader(ulgPath));
await ulog.open();
const header = ulog.header;
if (header.version !== 1) fail(`version ${header.version}, expected 1`);

for (const [key, value] of expectInfo) {
  const got = header.information.get(key);
  if (got !== value) fail(`information '${key}' is ${JSON.stringify(got)}, expected ${JSON.stringify(value)}`);
}
if (header.parameters.size < minParams) fail(`${header.parameters.size} parameters, expected at least ${minParams}`);
for (const [name, value] of expectParams) {
  const got = header.parameters.get(name);
  if (got === undefined) fail(`no parameter '${name}'`);
  if (got.value !== Math.fround(value) && got.value !== value) fail(`parameter '${name}' = ${got.value}, expected ${value}`);
}

let msgId;
for (const [id, sub] of ulog.subscriptions) if (sub.name === topic) msgId = id;
if (msgId === undefined) fail(`no subscription to '${topic}' (have: ${[...ulog.subscriptions.values()].map((s) => s.name).join(", ")})`);

const lines = readFileSync(csvPath, "utf8").trim().split("\n");
const columns = lines[0].split(",");
const rows = lines.slice(1).map((l) => l.split(","));

let index = 0;
let dropouts = 0;
for await (const msg of ulog.readMessages()) {
  if (msg.type === 0x4f) dropouts += 1;  // 'O'
  if (msg.type !== 0x44 || msg.msgId !== msgId) continue;  // 'D' of the topic
  if (index >= rows.length) fail(`more messages than the CSV's ${rows.length} rows`);
  const row = rows[index];
  const value = msg.value;
  const t_us = BigInt(Math.round(Number(row[0]) * 1e6));
  if (value.timestamp !== t_us) fail(`row ${index + 1}: timestamp ${value.timestamp}, CSV ${columns[0]} ${row[0]}`);
  for (let c = 1; c < columns.length; ++c) {
    const got = value[columns[c]];
    if (got === undefined) fail(`the topic has no field '${columns[c]}'`);
    const want = Math.fround(Number(row[c]));
    if (!(got === want || (Number.isNaN(got) && Number.isNaN(want)))) {
      fail(`row ${index + 1}, ${columns[c]}: ULog ${got}, CSV ${row[c]} (${want} as float32)`);
    }
  }
  index += 1;
}
if (dropouts > 0) fail(`${dropouts} dropouts: the file lost rows the CSV has`);
if (index !== rows.length) fail(`${index} messages, the CSV has ${rows.length} rows`);
console.log(`check_ulog: ${ulgPath}: ${index} messages of ${topic} equal the CSV's rows (${columns.length} columns); ` +
            `${header.information.size} information, ${header.parameters.size} parameters`);
