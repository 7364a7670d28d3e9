// fuzzynav-viz seen by the Foxglove WebSocket client of @foxglove/ws-protocol (issue 21).
//   node check_foxglove.mjs --url ws://127.0.0.1:PORT --robot ROBOT [--timeout-s S]
// 1. One client: serverInfo, then every channel of the robot advertised; it subscribes to all
//    of them and decodes every message for a few seconds: cdr channels with a MessageReader of
//    @foxglove/rosmsg2-serialization built from the advertised ros2msg schema (parsed by
//    @foxglove/rosmsg), json channels by JSON.parse, each checked against the required fields
//    and types of its advertised JSON schema; then checks of the values (frames, counts,
//    ranges in bounds, the robot moving, dangerousness seen).
// 2. 50 clients at once, each subscribed to /fuzzynav/robots and /ROBOT/planner: every one
//    receives both.
// 3. Bad input on a raw WebSocket (package ws): malformed JSON, an unknown op, a subscription to
//    an unknown channel, a binary frame, each answered by a status message of level error while
//    the connection stays usable (a subscription afterwards still delivers); an oversized
//    frame closes that connection (1009) while another client goes on receiving.
// Exit 0 when everything holds; each failure is printed.
import { parse } from "@foxglove/rosmsg";
import { MessageReader } from "@foxglove/rosmsg2-serialization";
import wsProtocol from "@foxglove/ws-protocol"; // CommonJS: its exports via the default
import WebSocket from "ws";

import { checker, parseArgs, sleep } from "./common.mjs";

const { FoxgloveClient } = wsProtocol;

const args = parseArgs();
const url = args.url;
const robot = args.robot ?? "robot1";
const timeoutMs = Number(args["timeout-s"] ?? 60) * 1000;
const check = checker("check_foxglove", timeoutMs);
const { fail, left } = check;

function client() {
  return new FoxgloveClient({ ws: new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
}

const robotTopics = ["scan", "pose", "path", "cmd_vel", "goal", "status", "planner"].map(
  (t) => `/${robot}/${t}`,
);
const wanted = ["/tf", "/fuzzynav/robots", ...robotTopics];

// The required fields and their JSON types, recursively where the schema nests objects.
function checkJson(value, schema, where) {
  const type = schema.type;
  const okType = {
    object: (v) => v !== null && typeof v === "object" && !Array.isArray(v),
    array: Array.isArray,
    number: (v) => typeof v === "number" && Number.isFinite(v),
    integer: Number.isInteger,
    string: (v) => typeof v === "string",
    boolean: (v) => typeof v === "boolean",
    null: (v) => v === null,
  };
  if (schema.oneOf) {
    if (!schema.oneOf.some((s) => checkJson(value, s, null))) {
      if (where) fail(`${where}: matches none of its schema's oneOf`);
      return false;
    }
    return true;
  }
  if (type && !okType[type](value)) {
    if (where) fail(`${where}: ${JSON.stringify(value)?.slice(0, 80)} is not ${type}`);
    return false;
  }
  let ok = true;
  if (type === "object") {
    for (const key of schema.required ?? []) {
      if (!(key in value)) {
        if (where) fail(`${where}: required field ${key} missing`);
        ok = false;
      }
    }
    for (const [key, sub] of Object.entries(schema.properties ?? {})) {
      if (key in value) ok = checkJson(value[key], sub, where && `${where}.${key}`) && ok;
    }
  } else if (type === "array" && schema.items) {
    // Every element of short arrays, a sample of long ones.
    const step = Math.max(1, Math.floor(value.length / 50));
    for (let i = 0; i < value.length; i += step) {
      ok = checkJson(value[i], schema.items, where && `${where}[${i}]`) && ok;
    }
  }
  return ok;
}

async function mainClient() {
  const c = client();
  const channels = new Map(); // topic -> channel
  let info;
  const statuses = [];
  c.on("serverInfo", (i) => (info = i));
  c.on("advertise", (list) => list.forEach((ch) => channels.set(ch.topic, ch)));
  c.on("unadvertise", (ids) => {
    for (const [topic, ch] of channels) if (ids.includes(ch.id)) channels.delete(topic);
  });
  c.on("status", (s) => statuses.push(s));
  c.on("error", (e) => fail(`client error: ${e?.message ?? e}`));
  while (left() > 0 && !(info && wanted.every((t) => channels.has(t)))) await sleep(100);
  if (!info) return fail("no serverInfo");
  console.log(
    `check_foxglove: serverInfo name=${info.name} capabilities=[${info.capabilities}] ` +
      `supportedEncodings=[${info.supportedEncodings ?? ""}]`,
  );
  const missing = wanted.filter((t) => !channels.has(t));
  if (missing.length) return fail(`channels never advertised: ${missing.join(", ")}`);

  const decoders = new Map(); // subscription id -> {topic, decode}
  const got = new Map(wanted.map((t) => [t, []]));
  for (const topic of wanted) {
    const ch = channels.get(topic);
    let decode;
    if (ch.encoding === "cdr") {
      if (ch.schemaEncoding !== "ros2msg") fail(`${topic}: cdr with schemaEncoding ${ch.schemaEncoding}`);
      const reader = new MessageReader(parse(ch.schema, { ros2: true }));
      decode = (data) => reader.readMessage(data);
    } else if (ch.encoding === "json") {
      if (ch.schemaEncoding !== "jsonschema") fail(`${topic}: json with schemaEncoding ${ch.schemaEncoding}`);
      const schema = JSON.parse(ch.schema);
      const text = new TextDecoder();
      decode = (data) => {
        const v = JSON.parse(text.decode(data));
        checkJson(v, schema, `${topic} message`);
        return v;
      };
    } else {
      fail(`${topic}: unexpected encoding ${ch.encoding}`);
      continue;
    }
    decoders.set(c.subscribe(ch.id), { topic, decode, schemaName: ch.schemaName });
  }
  c.on("message", ({ subscriptionId, data }) => {
    const d = decoders.get(subscriptionId);
    if (!d) return fail(`a message for unknown subscription ${subscriptionId}`);
    try {
      const bytes = new Uint8Array(data.buffer, data.byteOffset, data.byteLength);
      got.get(d.topic).push(d.decode(bytes));
    } catch (e) {
      fail(`${d.topic} (${d.schemaName}): undecodable message: ${e.message}`);
    }
  });
  // Collect until each channel has spoken (the goal repeats every 2 s, the path every 1 s) and
  // the planner view has shown some dangerousness, for 12 s at most.
  const collectUntil = Date.now() + Math.min(12000, left());
  const enough = () =>
    wanted.every((t) => got.get(t).length >= (t.endsWith("/planner") ? 10 : 2)) &&
    got.get(`/${robot}/planner`).some((v) => v.rays.some((r) => r.danger > 0));
  while (Date.now() < collectUntil && !enough()) await sleep(100);
  await sleep(500);
  for (const [t, list] of got) console.log(`check_foxglove: ${t}: ${list.length} messages decoded`);
  for (const t of wanted) if (got.get(t).length === 0) fail(`${t}: no message`);

  // Values.
  const scans = got.get(`/${robot}/scan`);
  for (const s of scans) {
    if (s.header.frame_id !== `${robot}/base_link`) fail(`scan frame_id ${s.header.frame_id}`);
    if (s.ranges.length !== 360) fail(`scan of ${s.ranges.length} bins, expected 360`);
  }
  if (scans.length && !scans.some((s) => s.ranges.some((r) => Number.isFinite(r) && r > 0)))
    fail("no scan with a finite range");
  const poses = got.get(`/${robot}/pose`);
  for (const p of poses) if (p.header.frame_id !== "map") fail(`pose frame_id ${p.header.frame_id}`);
  if (poses.length >= 2) {
    const a = poses[0].pose.position;
    const b = poses[poses.length - 1].pose.position;
    if (Math.hypot(b.x - a.x, b.y - a.y) < 0.05) fail("the robot's pose did not change");
  }
  const tf = got.get("/tf");
  if (!tf.some((m) => m.transforms.some((t) => t.child_frame_id === `${robot}/base_link`)))
    fail("no /tf transform to the robot's base_link");
  const paths = got.get(`/${robot}/path`);
  if (paths.length && paths[paths.length - 1].poses.length < 2) fail("the path has fewer than 2 poses");
  for (const t of got.get(`/${robot}/cmd_vel`))
    if (![t.linear.x, t.angular.z].every(Number.isFinite)) fail("a non-finite cmd_vel");
  const views = got.get(`/${robot}/planner`);
  for (const v of views) {
    if (v.robot_id !== robot) fail(`planner view of ${v.robot_id}`);
    for (const r of v.rays)
      if (!(r.danger >= 0 && r.danger <= 1) || !(r.steering >= -1 && r.steering <= 1))
        fail(`a ray's danger ${r.danger} or steering ${r.steering} out of bounds`);
    if (!(v.goal_attention >= 0 && v.goal_attention <= 1)) fail(`goal_attention ${v.goal_attention}`);
  }
  if (views.length) {
    const last = views[views.length - 1];
    console.log(
      `check_foxglove: planner view: ${last.rays.length} rays, ${last.memory.cells.length} memory ` +
        `cells, mode ${last.planner_mode}, subgoal ${JSON.stringify(last.subgoal)}, ` +
        `lateness ${last.lateness_us} us, compute ${last.compute_us} us`,
    );
    if (!views.some((v) => v.rays.length === 16)) fail("no planner view with the 16 sonar rays");
    if (!views.some((v) => v.rays.some((r) => r.danger > 0))) fail("no ray with dangerousness > 0");
    if (!views.some((v) => v.memory.cells.length > 0)) fail("no obstacle memory cell (mode navigator)");
    if (!views.some((v) => v.subgoal !== null)) fail("no subgoal (mode navigator)");
    const seqs = views.map((v) => v.seq);
    if (seqs.some((s, i) => i > 0 && s <= seqs[i - 1])) fail("planner view seq not increasing");
  }
  const robots = got.get("/fuzzynav/robots");
  const rows = robots.flatMap((m) => m.robots.filter((r) => r.id === robot));
  if (!rows.length) fail(`/fuzzynav/robots never listed ${robot}`);
  if (!rows.some((r) => r.state === "active")) fail(`/fuzzynav/robots never showed ${robot} active`);
  if (!got.get(`/${robot}/status`).some((s) => s.state === "active")) fail("no status with state active");
  if (statuses.some((s) => s.level === 2)) fail(`status errors to a well-behaved client: ${JSON.stringify(statuses)}`);
  // Unsubscribing stops the messages of that subscription.
  const [subId] = [...decoders.entries()].find(([, d]) => d.topic === "/fuzzynav/robots");
  c.unsubscribe(subId);
  await sleep(300);
  const before = got.get("/fuzzynav/robots").length;
  await sleep(1500);
  if (got.get("/fuzzynav/robots").length !== before) fail("messages after unsubscribe");
  c.close();
  return channels;
}

async function manyClients(channels, n) {
  const topics = ["/fuzzynav/robots", `/${robot}/planner`];
  const counts = [];
  const clients = [];
  for (let i = 0; i < n; ++i) {
    const c = client();
    const count = new Map(topics.map((t) => [t, 0]));
    const subs = new Map();
    counts.push(count);
    c.on("error", (e) => fail(`client ${i}: ${e?.message ?? e}`));
    c.on("advertise", (list) => {
      for (const ch of list) if (topics.includes(ch.topic) && ![...subs.values()].includes(ch.topic)) subs.set(c.subscribe(ch.id), ch.topic);
    });
    c.on("message", ({ subscriptionId }) => {
      const t = subs.get(subscriptionId);
      if (t) count.set(t, count.get(t) + 1);
    });
    clients.push(c);
  }
  const until = Date.now() + Math.min(15000, left());
  const done = () => counts.every((m) => topics.every((t) => m.get(t) > 0));
  while (Date.now() < until && !done()) await sleep(100);
  const served = counts.filter((m) => topics.every((t) => m.get(t) > 0)).length;
  console.log(`check_foxglove: ${served} of ${n} clients at once received both channels`);
  if (served !== n) fail(`only ${served} of ${n} simultaneous clients were served`);
  clients.forEach((c) => c.close());
}

// A raw WebSocket speaking the protocol by hand, to send what a well-behaved client never does.
function rawSocket() {
  return new Promise((resolve, reject) => {
    const ws = new WebSocket(url, ["foxglove.websocket.v1"]);
    const texts = [];
    const binaries = [];
    ws.on("message", (data, isBinary) => (isBinary ? binaries : texts).push(isBinary ? data : JSON.parse(data.toString())));
    ws.on("open", () => resolve({ ws, texts, binaries }));
    ws.on("error", reject);
  });
}

async function badInput() {
  const { ws, texts, binaries } = await rawSocket();
  while (left() > 0 && !texts.some((m) => m.op === "advertise")) await sleep(50);
  const channel = texts.filter((m) => m.op === "advertise").flatMap((m) => m.channels).find((ch) => ch.topic === "/fuzzynav/robots");
  const errors = () => texts.filter((m) => m.op === "status" && m.level === 2).length;
  const cases = [
    ["malformed JSON", () => ws.send("{not json")],
    ["a JSON array", () => ws.send("[1,2,3]")],
    ["an unknown op", () => ws.send(JSON.stringify({ op: "fly" }))],
    ["subscribe without subscriptions", () => ws.send(JSON.stringify({ op: "subscribe" }))],
    ["an unknown channel", () => ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 7, channelId: 999999 }] }))],
    ["unsubscribing an unknown id", () => ws.send(JSON.stringify({ op: "unsubscribe", subscriptionIds: [4242] }))],
    ["a binary frame", () => ws.send(Buffer.from([1, 0, 0, 0, 0, 9, 9]))],
  ];
  for (const [what, send] of cases) {
    const before = errors();
    send();
    const until = Date.now() + 3000;
    while (Date.now() < until && errors() === before) await sleep(20);
    if (errors() === before) fail(`${what}: no status error`);
    else console.log(`check_foxglove: ${what}: status error "${texts.filter((m) => m.op === "status").at(-1).message}"`);
  }
  // Still usable.
  ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 1, channelId: channel.id }] }));
  const until = Date.now() + 5000;
  while (Date.now() < until && binaries.length === 0) await sleep(50);
  if (!binaries.length) fail("no message after the bad input");
  else if (binaries[0][0] !== 1 || binaries[0].readUInt32LE(1) !== 1) fail("a message frame with a wrong opcode or subscription id");
  ws.close();

  // An oversized frame: that connection is closed (1009), another one keeps receiving.
  const other = await rawSocket();
  while (left() > 0 && !other.texts.some((m) => m.op === "advertise")) await sleep(50);
  other.ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 3, channelId: channel.id }] }));
  const big = await rawSocket();
  const closed = new Promise((r) => big.ws.on("close", (code) => r(code)));
  big.ws.send("x".repeat(96 << 10)); // over the 64 KiB a client frame may have
  const code = await Promise.race([closed, sleep(5000).then(() => "open")]);
  if (code !== 1009) fail(`an oversized frame: close code ${code}, expected 1009`);
  else console.log("check_foxglove: an oversized frame: closed with 1009");
  const n = other.binaries.length;
  const until2 = Date.now() + 5000;
  while (Date.now() < until2 && other.binaries.length === n) await sleep(50);
  if (other.binaries.length === n) fail("another client stopped receiving after the oversized frame");
  other.ws.close();
}

try {
  const channels = await mainClient();
  if (channels) {
    await manyClients(channels, 50);
    await badInput();
  }
} catch (e) {
  fail(`exception: ${e.stack ?? e}`);
}
check.finish();
