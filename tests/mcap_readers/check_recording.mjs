// Independent readers over a recording of fuzzynav-sim run --record (issue 20): @mcap/core's
// indexed reader (summary, indexes, CRCs) and streaming reader (fed in slices) read the file;
// every message of every channel is decoded by @foxglove/rosmsg2-serialization with the
// ros2msg schema its channel names (fuzzynav_msgs/msg/PlannerCycle, geometry_msgs/msg/Twist,
// geometry_msgs/msg/PoseStamped), with no trailing bytes; the three channels agree cycle by
// cycle, and the Metadata record fuzzynav/planner_config holds planner.yaml and the rules.
//
// node check_recording.mjs --file RUN.mcap; exits 1 with the reasons when a check fails.
import { readFile } from "node:fs/promises";
import { parseArgs } from "node:util";

import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { parse as parseMsgDefinition } from "@foxglove/rosmsg";
import { MessageReader } from "@foxglove/rosmsg2-serialization";

import { check, decompressHandlers, fileReadable, tally } from "./common.mjs";

const { values: args } = parseArgs({ options: { file: { type: "string" } } });
if (!args.file) {
  console.error("usage: node check_recording.mjs --file RUN.mcap");
  process.exit(2);
}

const readers = new Map();
function decode(label, schema, data) {
  let r = readers.get(schema.name);
  if (!r) {
    check(schema.encoding === "ros2msg", `${label}: schema ${schema.name} encoding`);
    r = new MessageReader(parseMsgDefinition(new TextDecoder().decode(schema.data), { ros2: true }));
    readers.set(schema.name, r);
  }
  const m = r.readMessage(data);
  check(!r.lastReadHadTrailingBytes(), `${label}: trailing bytes`);
  return m;
}

const KINDS = {
  planner_cycle: "fuzzynav_msgs/msg/PlannerCycle",
  cmd_vel: "geometry_msgs/msg/Twist",
  pose: "geometry_msgs/msg/PoseStamped",
};

// --- indexed reader ------------------------------------------------------------------------
const readable = await fileReadable(args.file);
const indexed = await McapIndexedReader.Initialize({ readable, decompressHandlers });
const topics = new Map();  // kind -> channel
for (const channel of indexed.channelsById.values()) {
  const kind = channel.topic.split("/").pop();
  const schema = indexed.schemasById.get(channel.schemaId);
  check(KINDS[kind] !== undefined, `unexpected topic ${channel.topic}`);
  check(schema?.name === KINDS[kind], `${channel.topic}: schema ${schema?.name}`);
  check(channel.messageEncoding === "cdr", `${channel.topic}: encoding ${channel.messageEncoding}`);
  topics.set(kind, channel);
}
check(topics.size === 3, `channels: ${[...topics.keys()]}`);
check(indexed.metadataIndexes.length === 1 &&
      indexed.metadataIndexes[0].name === "fuzzynav/planner_config",
      "one Metadata Index, fuzzynav/planner_config");

const byKind = { planner_cycle: [], cmd_vel: [], pose: [] };
let indexedCount = 0;
for await (const msg of indexed.readMessages()) {
  indexedCount += 1;
  const channel = indexed.channelsById.get(msg.channelId);
  const kind = channel.topic.split("/").pop();
  const label = `${channel.topic}#${msg.sequence}`;
  let m;
  try {
    m = decode(label, indexed.schemasById.get(channel.schemaId), msg.data);
  } catch (e) {
    check(false, `${label} does not decode: ${e.message}`);
    continue;
  }
  byKind[kind].push({ msg, m });
}
const cycles = byKind.planner_cycle;
check(cycles.length > 10, `${cycles.length} planner cycles`);
check(byKind.cmd_vel.length === cycles.length && byKind.pose.length === cycles.length,
      "one cmd_vel and one pose per cycle");
cycles.forEach(({ msg, m }, i) => {
  const label = `planner_cycle#${i}`;
  check(m.cycle === i && msg.sequence === i, `${label}: cycle ${m.cycle}`);
  check(typeof m.now_ns === "bigint" && m.now_ns === msg.logTime, `${label}: now_ns ${m.now_ns}`);
  check(BigInt(m.header.stamp.sec) * 1_000_000_000n + BigInt(m.header.stamp.nanosec) === m.now_ns,
        `${label}: header stamp`);
  check(m.robot_id === channel_robot(), `${label}: robot_id ${m.robot_id}`);
  check(m.readings.length > 0 && m.readings.every((r) => typeof r.valid === "boolean" &&
                                                        Number.isFinite(r.max_range_m)),
        `${label}: readings`);
  check(m.point_danger.length === m.point_count, `${label}: point_danger`);
  check(m.goal_active === true, `${label}: goal_active`);
  const cmd = byKind.cmd_vel[i]?.m;
  check(cmd && Object.is(cmd.linear.x, m.cmd_linear_mps) &&
        Object.is(cmd.angular.z, m.cmd_angular_radps), `${label}: cmd_vel agrees`);
  const pose = byKind.pose[i]?.m;
  check(pose && Object.is(pose.pose.position.x, m.pose_x_m) &&
        Object.is(pose.pose.position.y, m.pose_y_m) && pose.header.frame_id === "map",
        `${label}: pose agrees`);
});
function channel_robot() {
  return topics.get("planner_cycle").topic.split("/")[1];
}
await readable.handle.close();

// --- streaming reader, fed in slices ---------------------------------------------------------
const bytes = new Uint8Array(await readFile(args.file));
const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
let streamed = 0;
let metadata = null;
for (let at = 0; at < bytes.length; at += 4096) {
  stream.append(bytes.subarray(at, Math.min(bytes.length, at + 4096)));
  for (let rec; (rec = stream.nextRecord()) !== undefined;) {
    if (rec.type === "Message") streamed += 1;
    if (rec.type === "Metadata") metadata = rec;
  }
}
check(stream.done(), "streaming reader reached the end");
check(streamed === indexedCount, `streamed ${streamed} messages, indexed ${indexedCount}`);
check(metadata?.name === "fuzzynav/planner_config", "Metadata fuzzynav/planner_config");
const values = metadata?.metadata ?? new Map();
check((values.get("planner.yaml") ?? "").includes("kind:"), "metadata: planner.yaml text");
for (const key of ["level1_rules", "level2_rules", "goal_level1_rules", "goal_level2_rules"]) {
  check((values.get(`rules.fuzzy.${key}`) ?? "").includes("RuleBlock"),
        `metadata: rules.fuzzy.${key} text`);
}
check(/^0x|^-0x/.test(values.get("limits.radius_m") ?? ""), "metadata: limits as hex floats");

console.log(`check_recording: ${args.file}: ${cycles.length} cycles, ${indexedCount} messages ` +
            `decoded by both readers; ${tally.checks} checks, ${tally.failures} failed`);
process.exit(tally.failures === 0 ? 0 : 1);
