// Independent readers over recordings of fuzzynav-sim run --record and of fuzzynavd's record:
// section (issue 20): @mcap/core's indexed reader (summary, indexes, CRCs) and streaming reader
// (fed in slices) read each file; every message of every channel is decoded by
// @foxglove/rosmsg2-serialization with the ros2msg schema its channel names
// (fuzzynav_msgs/msg/PlannerCycle, geometry_msgs/msg/Twist, geometry_msgs/msg/PoseStamped), with
// no trailing bytes; per robot the three channels agree cycle by cycle, and the Metadata record
// fuzzynav/planner_config holds planner.yaml and the rules.
// A file of a SIGKILLed daemon (--killed) has no summary: the streaming reader alone reads it,
// up to its last complete chunk, with the same checks.
//
// node check_recording.mjs [--file RUN.mcap]... [--killed CUT.mcap]...
// Exits 1 with the reasons when a check fails.
import { readFile } from "node:fs/promises";
import { parseArgs } from "node:util";

import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { parse as parseMsgDefinition } from "@foxglove/rosmsg";
import { MessageReader } from "@foxglove/rosmsg2-serialization";

import { check, decompressHandlers, fileReadable, tally } from "./common.mjs";

const { values: args } = parseArgs({
  options: { file: { type: "string", multiple: true }, killed: { type: "string", multiple: true } },
});
const files = args.file ?? [];
const killedFiles = args.killed ?? [];
if (files.length + killedFiles.length === 0) {
  console.error("usage: node check_recording.mjs [--file RUN.mcap]... [--killed CUT.mcap]...");
  process.exit(2);
}

const KINDS = {
  planner_cycle: "fuzzynav_msgs/msg/PlannerCycle",
  cmd_vel: "geometry_msgs/msg/Twist",
  pose: "geometry_msgs/msg/PoseStamped",
};
const CALL_STOPPED = 8;
const CALL_STEP = 16;

function makeDecoder() {
  const readers = new Map();
  return (label, schema, data) => {
    let r = readers.get(schema.name);
    if (!r) {
      check(schema.encoding === "ros2msg", `${label}: schema ${schema.name} encoding`);
      r = new MessageReader(parseMsgDefinition(new TextDecoder().decode(schema.data),
                                               { ros2: true }));
      readers.set(schema.name, r);
    }
    const m = r.readMessage(data);
    check(!r.lastReadHadTrailingBytes(), `${label}: trailing bytes`);
    return m;
  };
}

// Checks the messages of one file, per robot: [{ channel, schema, msg }] in file order.
function checkMessages(file, messages) {
  const decode = makeDecoder();
  const robots = new Map();  // robot -> { planner_cycle: [], cmd_vel: Map, pose: Map }
  for (const { channel, schema, msg } of messages) {
    const parts = channel.topic.split("/");
    const robot = parts[1];
    const kind = parts[2];
    const label = `${file}: ${channel.topic}#${msg.sequence}`;
    check(parts.length === 3 && parts[0] === "" && KINDS[kind] !== undefined,
          `${label}: unexpected topic`);
    check(schema?.name === KINDS[kind], `${label}: schema ${schema?.name}`);
    check(channel.messageEncoding === "cdr", `${label}: encoding ${channel.messageEncoding}`);
    let m;
    try {
      m = decode(label, schema, msg.data);
    } catch (e) {
      check(false, `${label} does not decode: ${e.message}`);
      continue;
    }
    if (!robots.has(robot)) {
      robots.set(robot, { planner_cycle: [], cmd_vel: new Map(), pose: new Map() });
    }
    const r = robots.get(robot);
    if (kind === "planner_cycle") r.planner_cycle.push({ msg, m });
    else r[kind].set(msg.sequence, m);
  }
  let cycles = 0;
  let goals = 0;  // a robot may end without a goal (fuzzynav-sim clears it when an episode ends)
  for (const [robot, r] of robots) {
    let previous = -1;
    r.planner_cycle.forEach(({ msg, m }) => {
      const label = `${file}: /${robot}/planner_cycle#${msg.sequence}`;
      check(m.cycle === msg.sequence && m.cycle > previous, `${label}: cycle ${m.cycle}`);
      previous = m.cycle;
      check(typeof m.now_ns === "bigint" && m.now_ns === msg.logTime, `${label}: now_ns`);
      check(BigInt(m.header.stamp.sec) * 1_000_000_000n + BigInt(m.header.stamp.nanosec) ===
            m.now_ns, `${label}: header stamp`);
      check(m.robot_id === robot, `${label}: robot_id ${m.robot_id}`);
      const stepped = (m.planner_calls & CALL_STEP) !== 0;
      check(!(stepped && (m.planner_calls & CALL_STOPPED) !== 0) && m.planner_calls < 32,
            `${label}: planner_calls ${m.planner_calls}`);
      check(!stepped || (m.readings.length > 0 &&
                         m.readings.every((x) => typeof x.valid === "boolean" &&
                                                 Number.isFinite(x.max_range_m))),
            `${label}: readings of a step`);
      check(m.point_danger.length === m.point_count &&
            m.point_steering.length === m.point_count &&
            m.point_steering.every((t) => t >= -1 && t <= 1), `${label}: point_danger, point_steering`);
      check(m.robot_state <= 7, `${label}: robot_state ${m.robot_state}`);
      goals += m.goal_active ? 1 : 0;
      const cmd = r.cmd_vel.get(msg.sequence);
      check(cmd && Object.is(cmd.linear.x, m.sent_linear_mps) &&
            Object.is(cmd.angular.z, m.sent_angular_radps), `${label}: cmd_vel agrees`);
      const pose = r.pose.get(msg.sequence);
      check(pose && Object.is(pose.pose.position.x, m.pose_x_m) &&
            Object.is(pose.pose.position.y, m.pose_y_m) && pose.header.frame_id === "map",
            `${label}: pose agrees`);
    });
    check(r.planner_cycle.length > 10, `${file}: /${robot}: ${r.planner_cycle.length} cycles`);
    check(r.cmd_vel.size === r.planner_cycle.length && r.pose.size === r.planner_cycle.length,
          `${file}: /${robot}: one cmd_vel and one pose per cycle`);
    cycles += r.planner_cycle.length;
  }
  check(goals > 0, `${file}: no cycle with a goal`);
  check(robots.size > 0, `${file}: no robot`);
  return { robots: robots.size, cycles };
}

function checkConfigMetadata(file, metadata) {
  check(metadata !== null, `${file}: Metadata fuzzynav/planner_config`);
  const values = metadata?.metadata ?? new Map();
  check((values.get("planner.yaml") ?? "").includes("kind:"), `${file}: metadata planner.yaml`);
  for (const key of ["level1_rules", "level2_rules", "goal_level1_rules", "goal_level2_rules"]) {
    check((values.get(`rules.fuzzy.${key}`) ?? "").includes("RuleBlock"),
          `${file}: metadata rules.fuzzy.${key} text`);
  }
  check(/^0x|^-0x/.test(values.get("limits.radius_m") ?? ""), `${file}: limits as hex floats`);
}

// The streaming reader, fed in 4 kB slices: every record up to where the bytes end.
async function streamFile(file) {
  const bytes = new Uint8Array(await readFile(file));
  const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
  const schemas = new Map();
  const channels = new Map();
  const messages = [];
  let config = null;
  let error = null;
  try {
    for (let at = 0; at < bytes.length; at += 4096) {
      stream.append(bytes.subarray(at, Math.min(bytes.length, at + 4096)));
      for (let rec; (rec = stream.nextRecord()) !== undefined;) {
        if (rec.type === "Schema") schemas.set(rec.id, rec);
        if (rec.type === "Channel") channels.set(rec.id, rec);
        if (rec.type === "Metadata" && rec.name === "fuzzynav/planner_config") config = rec;
        if (rec.type === "Message") {
          const channel = channels.get(rec.channelId);
          messages.push({ channel, schema: schemas.get(channel?.schemaId), msg: rec });
        }
      }
    }
  } catch (e) {
    error = e;
  }
  return { done: stream.done(), messages, config, error };
}

for (const file of files) {
  const readable = await fileReadable(file);
  const indexed = await McapIndexedReader.Initialize({ readable, decompressHandlers });
  check(indexed.metadataIndexes.some((m) => m.name === "fuzzynav/planner_config"),
        `${file}: a Metadata Index of fuzzynav/planner_config`);
  const messages = [];
  for await (const msg of indexed.readMessages()) {
    const channel = indexed.channelsById.get(msg.channelId);
    messages.push({ channel, schema: indexed.schemasById.get(channel.schemaId), msg });
  }
  await readable.handle.close();
  const { robots, cycles } = checkMessages(file, messages);
  const streamed = await streamFile(file);
  check(streamed.error === null, `${file}: streaming reader: ${streamed.error?.message}`);
  check(streamed.done, `${file}: streaming reader reached the end`);
  check(streamed.messages.length === messages.length,
        `${file}: streamed ${streamed.messages.length} messages, indexed ${messages.length}`);
  checkConfigMetadata(file, streamed.config);
  console.log(`check_recording: ${file}: ${robots} robot(s), ${cycles} cycles, ` +
              `${messages.length} messages decoded by both readers`);
}

for (const file of killedFiles) {
  // No summary: the indexed reader must refuse it, the streaming reader reads what is there.
  const readable = await fileReadable(file);
  let indexedError = null;
  try {
    await McapIndexedReader.Initialize({ readable, decompressHandlers });
  } catch (e) {
    indexedError = e;
  }
  await readable.handle.close();
  check(indexedError !== null, `${file}: the indexed reader accepted a file without a footer`);
  const streamed = await streamFile(file);
  check(streamed.error === null, `${file}: streaming reader: ${streamed.error?.message}`);
  check(!streamed.done, `${file}: a killed writer's file should end early`);
  checkConfigMetadata(file, streamed.config);
  const { robots, cycles } = checkMessages(file, streamed.messages);
  console.log(`check_recording: ${file} (killed writer): ${robots} robot(s), ${cycles} cycles ` +
              `in its complete chunks, decoded by the streaming reader`);
}

console.log(`check_recording: ${tally.checks} checks, ${tally.failures} failed`);
process.exit(tally.failures === 0 ? 0 : 1);
