// Reads a Windhover .ulg with @foxglove/ulog (Foxglove's reader: no one here wrote it) and checks
// it against the CSV the same run wrote (docs/ulog.md, "Checked by another reader"):
//   node check_ulog.mjs ULG TOPIC CSV [--info KEY=VALUE]... [--param NAME=VALUE]... [--min-params N]
//                       [--time-column NAME|none] [--digits N] [--text LEVEL:TEXT@WHEN]...
// Every data message of TOPIC is one CSV row, in order; its timestamp is the time column's value
// (seconds; default the CSV's first column, "none": not compared) in microseconds; every other CSV
// column is a field of the topic with an equal value: float fields read as the float32 the file
// holds (or, with --digits N, for a CSV printed with N significant digits, the ULog value rounded
// to N significant digits), integer fields exactly. --text: a logged-text message ('L') TEXT at
// LEVEL (0..7, written as the ASCII digit, as PX4 writes it) whose timestamp is WHEN: microseconds,
// or "first", the first message of TOPIC (e.g. "5:armed@first": the flight's arming at its first
// flown step). Exits 1 naming the first difference; prints a summary when all agree.
import { readFileSync } from "node:fs";
import { createRequire } from "node:module";
import { resolve } from "node:path";

// WINDHOVER_NPM_PREFIX: the folder whose node_modules holds the reader (install_reader.sh's).
const prefix = process.env.WINDHOVER_NPM_PREFIX;
const require = createRequire(prefix ? `${resolve(prefix)}/` : import.meta.url);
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
let timeColumn;
let digits;
const expectText = [];
for (let i = 0; i < rest.length; i += 2) {
  const [key, value] = rest[i + 1].split(/=(.*)/s);
  if (rest[i] === "--info") expectInfo.push([key, value]);
  else if (rest[i] === "--param") expectParams.push([key, Number(value)]);
  else if (rest[i] === "--min-params") minParams = Number(rest[i + 1]);
  else if (rest[i] === "--time-column") timeColumn = rest[i + 1];
  else if (rest[i] === "--digits") digits = Number(rest[i + 1]);
  else if (rest[i] === "--text") {
    const m = /^([0-7]):(.*)@(first|[0-9]+)$/s.exec(rest[i + 1]);
    if (!m) fail(`--text ${rest[i + 1]}: expected LEVEL:TEXT@WHEN (LEVEL 0..7, WHEN microseconds or first)`);
    expectText.push({ level: Number(m[1]), text: m[2], when: m[3] });
  }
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
const timeIndex = timeColumn === "none" ? -1 : timeColumn === undefined ? 0 : columns.indexOf(timeColumn);
if (timeColumn !== undefined && timeColumn !== "none" && timeIndex < 0) fail(`the CSV has no column '${timeColumn}'`);
const fieldType = new Map(ulog.subscriptions.get(msgId).fields.map((f) => [f.name, f.type]));
for (let c = 0; c < columns.length; ++c) {
  if (c !== timeIndex && !fieldType.has(columns[c])) fail(`the topic has no field '${columns[c]}'`);
}

function equal(type, got, text) {
  if (type === "float" || type === "double") {
    if (Number.isNaN(got) || text === "nan" || text === "-nan") return Number.isNaN(got) && Number.isNaN(Number(text));
    if (digits !== undefined) {
      // Within half a unit of the N-th significant digit: the CSV's rounding of this value (C's
      // printf breaks ties to even, JavaScript's toPrecision up, so compare by distance).
      if (got === 0) return Number(text) === 0;
      const half = 0.5 * 10 ** (Math.floor(Math.log10(Math.abs(got))) - (digits - 1));
      return Math.abs(got - Number(text)) <= half * (1 + 1e-12);
    }
    const want = type === "float" ? Math.fround(Number(text)) : Number(text);
    return got === want;
  }
  return BigInt(got) === BigInt(text);  // integers (and bool) exactly, whatever their width
}

let index = 0;
let dropouts = 0;
let lastTimestamp = -1n;
let firstTimestamp;
const texts = [];
for await (const msg of ulog.readMessages()) {
  if (msg.type === 0x4f) dropouts += 1;  // 'O'
  if (msg.type === 0x4c) texts.push(msg);  // 'L'
  if (msg.type !== 0x44 || msg.msgId !== msgId) continue;  // 'D' of the topic
  if (index >= rows.length) fail(`more messages than the CSV's ${rows.length} rows`);
  const row = rows[index];
  const value = msg.value;
  if (value.timestamp <= lastTimestamp) fail(`row ${index + 1}: timestamp ${value.timestamp} after ${lastTimestamp}`);
  lastTimestamp = value.timestamp;
  if (firstTimestamp === undefined) firstTimestamp = value.timestamp;
  if (timeIndex >= 0) {
    const t_us = BigInt(Math.round(Number(row[timeIndex]) * 1e6));
    if (value.timestamp !== t_us) fail(`row ${index + 1}: timestamp ${value.timestamp}, CSV ${columns[timeIndex]} ${row[timeIndex]}`);
  }
  for (let c = 0; c < columns.length; ++c) {
    if (c === timeIndex) continue;
    const got = value[columns[c]];
    if (!equal(fieldType.get(columns[c]), got, row[c])) {
      fail(`row ${index + 1}, ${columns[c]} (${fieldType.get(columns[c])}): ULog ${got}, CSV ${row[c]}`);
    }
  }
  index += 1;
}
if (dropouts > 0) fail(`${dropouts} dropouts: the file lost rows the CSV has`);
if (index !== rows.length) fail(`${index} messages, the CSV has ${rows.length} rows`);
for (const { level, text, when } of expectText) {
  const at = when === "first" ? firstTimestamp : BigInt(when);
  const found = texts.filter((t) => t.message === text);
  if (found.length === 0) fail(`no logged text '${text}' (have ${texts.length}: ${texts.slice(0, 8).map((t) => JSON.stringify(t.message)).join(", ")})`);
  const match = found.find((t) => t.timestamp === at && t.logLevel === 0x30 + level);
  if (!match) {
    const t = found[0];
    fail(`logged text '${text}': level ${String.fromCharCode(t.logLevel)} at ${t.timestamp} us, expected level ${level} at ${at} us`);
  }
  console.log(`check_ulog: logged text '${text}' at level ${level}, ${at} us`);
}
console.log(`check_ulog: ${ulgPath}: ${index} messages of ${topic} equal the CSV's rows (${columns.length} columns); ` +
            `${header.information.size} information, ${header.parameters.size} parameters, ${texts.length} logged texts`);
