// Independent readers over fuzzynav's MCAP files (issue 20): @mcap/core's indexed reader (over a
// file readable) and streaming reader, zstd chunks decompressed by fzstd, every message decoded
// by @foxglove/rosmsg2-serialization with the schema its channel names (parsed by
// @foxglove/rosmsg) and compared with the values fuzzynav-mcap-sample wrote (its formulas are
// repeated below).
//
// node check.mjs --sample PATH/fuzzynav-mcap-sample --workdir DIR
// Writes a zstd file, an uncompressed file and a file whose writer SIGKILLed itself mid-stream;
// exits 1 with the reasons when any check fails.
import { spawnSync } from "node:child_process";
import { mkdirSync, readFileSync } from "node:fs";
import path from "node:path";
import { parseArgs } from "node:util";

import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { parse as parseMsgDefinition } from "@foxglove/rosmsg";
import { MessageReader } from "@foxglove/rosmsg2-serialization";

import { check, decompressHandlers, fileReadable, tally } from "./common.mjs";

const { values: args } = parseArgs({
  options: { sample: { type: "string" }, workdir: { type: "string" } },
});
if (!args.sample || !args.workdir) {
  console.error("usage: node check.mjs --sample PATH --workdir DIR");
  process.exit(2);
}
mkdirSync(args.workdir, { recursive: true });

// --- what fuzzynav-mcap-sample writes ----------------------------------------------------------
const kStartNs = 1_700_000_000_000_000_000n;
const kCycleNs = 10_000_000n;
const f32 = Math.fround;
const STREAMS = {
  "/clock": { schema: "builtin_interfaces/msg/Time", period: 1, lag: 0n },
  "/r1/scan": { schema: "sensor_msgs/msg/LaserScan", period: 1, lag: 1000n },
  "/r1/cmd_vel": { schema: "geometry_msgs/msg/Twist", period: 1, lag: 2000n },
  "/r1/goal_pose": { schema: "geometry_msgs/msg/PoseStamped", period: 25, lag: 3000n },
  "/r1/status_header": { schema: "std_msgs/msg/Header", period: 10, lag: 4000n },
  "/r2/scan": { schema: "sensor_msgs/msg/LaserScan", period: 2, lag: 5000n },
};

function stampOf(t) {
  return { sec: Number(t / 1_000_000_000n), nanosec: Number(t % 1_000_000_000n) };
}

function scan(stamp, frame, angleMin, increment, count, scanTime, rangeMax, range, intensity) {
  const ranges = [];
  const intensities = [];
  for (let k = 0; k < count; k += 1) {
    ranges.push(f32(range(k)));
    if (intensity) intensities.push(f32(intensity(k)));
  }
  return {
    header: { stamp, frame_id: frame },
    angle_min: f32(angleMin),
    angle_max: f32(f32(angleMin) + f32((count - 1) * increment)),
    angle_increment: f32(increment),
    time_increment: 0,
    scan_time: f32(scanTime),
    range_min: f32(0.05),
    range_max: f32(rangeMax),
    ranges,
    intensities,
  };
}

function expected(topic, cycle) {
  const t = kStartNs + BigInt(cycle) * kCycleNs;
  const stamp = stampOf(t);
  const i = cycle;
  switch (topic) {
    case "/clock":
      return stamp;
    case "/r1/scan":
      return scan(stamp, "r1/laser", -2.25, 0.0625, 72, 0.01, 8.0,
                  (k) => 0.5 + ((i * 7 + k) % 40) * 0.125, (k) => k % 3);
    case "/r2/scan":
      return scan(stamp, "r2/sonar", -3.0, 0.375, 16, 0.05, 5.0,
                  (k) => 1.0 + ((i + 3 * k) % 16) * 0.25, null);
    case "/r1/cmd_vel":
      return {
        linear: { x: 0.25 * (i % 5), y: 0, z: 0 },
        angular: { x: 0, y: 0, z: -1.0 + 0.25 * (i % 9) },
      };
    case "/r1/goal_pose": {
      const j = i / 25;
      return {
        header: { stamp, frame_id: "map" + "/g".repeat(j % 4) },
        pose: {
          position: { x: 0.5 * j, y: -0.25 * j, z: 0 },
          orientation: { x: 0, y: 0, z: 0.6, w: 0.8 },
        },
      };
    }
    case "/r1/status_header":
      return { stamp, frame_id: `r1/base${i}` };
    default:
      throw new Error(`unexpected topic ${topic}`);
  }
}

// Deep equality where typed arrays (the decoder's float32[]) equal plain arrays.
function same(a, b) {
  if (ArrayBuffer.isView(a)) a = Array.from(a);
  if (ArrayBuffer.isView(b)) b = Array.from(b);
  if (Array.isArray(a) && Array.isArray(b)) {
    return a.length === b.length && a.every((v, k) => same(v, b[k]));
  }
  if (a !== null && b !== null && typeof a === "object" && typeof b === "object") {
    const ka = Object.keys(a).sort();
    const kb = Object.keys(b).sort();
    return same(ka, kb) && ka.every((k) => same(a[k], b[k]));
  }
  return Object.is(a, b);
}

// Decodes one message with its channel's schema and compares it with the sample's values.
class Decoder {
  constructor() {
    this.readers = new Map();  // schema id → MessageReader
    this.counts = new Map();   // topic → messages seen
  }
  reader(schema) {
    let r = this.readers.get(schema.id);
    if (!r) {
      check(schema.encoding === "ros2msg", `schema ${schema.name} encoding ${schema.encoding}`);
      const text = new TextDecoder().decode(schema.data);
      r = new MessageReader(parseMsgDefinition(text, { ros2: true }));
      this.readers.set(schema.id, r);
    }
    return r;
  }
  message(label, channel, schema, msg) {
    const stream = STREAMS[channel.topic];
    check(stream !== undefined, `${label}: unknown topic ${channel.topic}`);
    if (!stream) return;
    check(channel.messageEncoding === "cdr", `${label}: ${channel.topic} encoding`);
    check(schema.name === stream.schema, `${label}: ${channel.topic} schema ${schema.name}`);
    check(channel.metadata.get("offered_qos_profiles")?.startsWith("- history:"),
          `${label}: ${channel.topic} offered_qos_profiles`);
    const n = this.counts.get(channel.topic) ?? 0;
    this.counts.set(channel.topic, n + 1);
    check(msg.sequence === n, `${label}: ${channel.topic} sequence ${msg.sequence} != ${n}`);
    const cycle = msg.sequence * stream.period;
    const t = kStartNs + BigInt(cycle) * kCycleNs;
    check(msg.logTime === t, `${label}: ${channel.topic}#${n} log time ${msg.logTime}`);
    check(msg.publishTime === t - stream.lag, `${label}: ${channel.topic}#${n} publish time`);
    const reader = this.reader(schema);
    let decoded;
    try {
      decoded = reader.readMessage(msg.data);
    } catch (e) {
      check(false, `${label}: ${channel.topic}#${n} does not decode: ${e.message}`);
      return;
    }
    check(!reader.lastReadHadTrailingBytes(), `${label}: ${channel.topic}#${n} trailing bytes`);
    const want = expected(channel.topic, cycle);
    if (!same(decoded, want)) {
      check(false, `${label}: ${channel.topic}#${n} decoded ${JSON.stringify(decoded)} ` +
                   `expected ${JSON.stringify(want)}`);
    }
  }
  total() {
    let s = 0;
    for (const v of this.counts.values()) s += v;
    return s;
  }
}

function runSample(file, extra) {
  const r = spawnSync(args.sample, [file, ...extra], { encoding: "utf8" });
  if (r.error) throw r.error;
  return { status: r.status, signal: r.signal, out: r.stdout.trim() ? JSON.parse(r.stdout) : {},
           stderr: r.stderr };
}

async function indexedRead(label, file, summary) {
  const readable = await fileReadable(file);
  try {
    const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
    check(reader.header.profile === "ros2", `${label}: profile ${reader.header.profile}`);
    check(reader.chunkIndexes.length === summary.chunks,
          `${label}: ${reader.chunkIndexes.length} chunk indexes, sample wrote ${summary.chunks}`);
    check(reader.statistics?.messageCount === BigInt(summary.messages),
          `${label}: statistics message count ${reader.statistics?.messageCount}`);
    check(reader.channelsById.size === 6, `${label}: ${reader.channelsById.size} channels`);
    check(reader.schemasById.size === 5, `${label}: ${reader.schemasById.size} schemas`);
    const decoder = new Decoder();
    for await (const msg of reader.readMessages({ validateCrcs: true })) {
      const channel = reader.channelsById.get(msg.channelId);
      decoder.message(label, channel, reader.schemasById.get(channel.schemaId), msg);
    }
    check(decoder.total() === summary.messages, `${label}: read ${decoder.total()} messages`);
    for (const [id, count] of reader.statistics.channelMessageCounts) {
      const topic = reader.channelsById.get(id).topic;
      check(BigInt(decoder.counts.get(topic) ?? 0) === count, `${label}: ${topic} count`);
    }
    return decoder.total();
  } finally {
    await readable.handle.close();
  }
}

// The streaming reader, fed in slices as a pipe would; returns messages and whether the file
// ended with a valid footer.
function streamRead(label, file, slice) {
  const bytes = new Uint8Array(readFileSync(file));
  const reader = new McapStreamReader({ decompressHandlers, validateCrcs: true });
  const schemas = new Map();
  const channels = new Map();
  const decoder = new Decoder();
  let header;
  let dataEnd = false;
  for (let at = 0; at < bytes.length; at += slice) {
    reader.append(bytes.subarray(at, Math.min(bytes.length, at + slice)));
    for (let record; (record = reader.nextRecord()); ) {
      switch (record.type) {
        case "Header": header = record; break;
        case "Schema": schemas.set(record.id, record); break;
        case "Channel": channels.set(record.id, record); break;
        case "Message": {
          const channel = channels.get(record.channelId);
          check(channel !== undefined, `${label}: message before its channel`);
          if (channel) decoder.message(label, channel, schemas.get(channel.schemaId), record);
          break;
        }
        case "DataEnd": dataEnd = true; break;
        default: break;
      }
    }
  }
  check(header?.profile === "ros2", `${label}: streamed header`);
  return { messages: decoder.total(), done: reader.done(), dataEnd,
           remaining: reader.bytesRemaining() };
}

async function completeFile(name, extra) {
  const file = path.join(args.workdir, name);
  const r = runSample(file, extra);
  check(r.status === 0, `${name}: fuzzynav-mcap-sample exit ${r.status} ${r.stderr}`);
  check(r.out.chunks > 5, `${name}: only ${r.out.chunks} chunks`);
  const indexed = await indexedRead(`${name} (indexed)`, file, r.out);
  for (const slice of [1 << 20, 4093]) {
    const s = streamRead(`${name} (stream ${slice})`, file, slice);
    check(s.done && s.dataEnd, `${name}: the streaming reader did not reach the footer`);
    check(s.messages === r.out.messages, `${name}: streamed ${s.messages} of ${r.out.messages}`);
  }
  console.log(`${name}: ${r.out.messages} messages in ${r.out.chunks} chunks, ` +
              `indexed ${indexed}, streamed twice`);
}

async function killedFile() {
  const name = "killed.mcap";
  const file = path.join(args.workdir, name);
  const r = runSample(file, ["--kill-after-chunks", "6"]);
  check(r.signal === "SIGKILL", `${name}: the sample ended with ${r.signal ?? r.status}`);
  check(r.out.chunks === 6 && r.out.messages_on_disk < r.out.messages_written,
        `${name}: the sample said ${JSON.stringify(r.out)}`);
  let indexedFailed = false;
  const readable = await fileReadable(file);
  try {
    await McapIndexedReader.Initialize({ readable, decompressHandlers });
  } catch {
    indexedFailed = true;  // no footer: the indexed reader refuses, the streaming one reads
  } finally {
    await readable.handle.close();
  }
  check(indexedFailed, `${name}: the indexed reader opened a file without a footer`);
  const s = streamRead(`${name} (stream)`, file, 4096);
  check(!s.done && !s.dataEnd, `${name}: a killed writer's file looks complete`);
  check(s.remaining === 0, `${name}: ${s.remaining} bytes after the last complete chunk`);
  check(s.messages === r.out.messages_on_disk,
        `${name}: streamed ${s.messages}, the writer had ${r.out.messages_on_disk} on disk`);
  console.log(`${name}: ${s.messages} messages of ${r.out.chunks} complete chunks read back ` +
              `after SIGKILL (${r.out.messages_written - r.out.messages_on_disk} lost in the ` +
              `chunk being filled)`);
}

try {
  await completeFile("zstd.mcap", ["--cycles", "800"]);
  await completeFile("none.mcap", ["--cycles", "300", "--compression", "none",
                                   "--chunk-size", "8192"]);
  await killedFile();
} catch (e) {
  check(false, `exception: ${e.stack ?? e}`);
}
console.log(`${tally.checks - tally.failures} passed, ${tally.failures} failed`);
process.exit(tally.failures === 0 ? 0 : 1);
