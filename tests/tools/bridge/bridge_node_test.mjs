// lookout bridge as Foxglove meets it: @foxglove/ws-protocol's FoxgloveClient (over the `ws`
// package) connects with the token, gets serverInfo and the advertisements (cdr, ros2msg schemas
// that are the recording's own), subscribes to the camera, the search status and the latched
// map, and decodes what arrives with @foxglove/rosmsg2-serialization: each message is one that
// `lookout play` published from the recording (read here with @mcap/core). A client without the
// token is refused; bad client messages get an error status and the bridge keeps streaming; after
// unsubscribe no more images come. Images and the map decode alike with ROS 2's own definitions
// (@foxglove/rosmsg-msgs-common). When lookout play (PLAY_PID) ends, its topics are unadvertised.
//   node bridge_node_test.mjs WS_URL TOKEN FILE.mcap EXPECTED.json PLAY_PID
import assert from "node:assert/strict";
import fs from "node:fs";
import { createRequire } from "node:module";
import path from "node:path";

const [url, token, file, expectedFile, playPid] = process.argv.slice(2);
const require = createRequire(path.join(path.dirname(file), "package.json"));
const { FoxgloveClient } = require("@foxglove/ws-protocol");
const { WebSocket } = require("ws");
const { McapIndexedReader } = require("@mcap/core");
const { parse } = require("@foxglove/rosmsg");
const { MessageReader } = require("@foxglove/rosmsg2-serialization");
const { ros2humble } = require("@foxglove/rosmsg-msgs-common");

const expected = JSON.parse(fs.readFileSync(expectedFile, "utf8"));
const failures = [];
async function check(name, fn) {
  try {
    await fn();
    console.log(`ok: ${name}`);
  } catch (e) {
    failures.push(name);
    console.log(`FAILED: ${name}\n${e.stack}`);
  }
}
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
async function until(what, condition, ms = 30000) {
  const end = Date.now() + ms;
  while (!condition()) {
    if (Date.now() > end) throw new Error(`timed out waiting for ${what}`);
    await sleep(20);
  }
}

// What was published: every message of the recording, decoded with its schema from the file.
const bytes = new Uint8Array(fs.readFileSync(file));
const mcap = await McapIndexedReader.Initialize({
  readable: {
    size: async () => BigInt(bytes.byteLength),
    read: async (offset, length) => bytes.subarray(Number(offset), Number(offset + length)),
  },
});
const recordedSchema = new Map();
const recorded = new Map();
for (const c of mcap.channelsById.values()) {
  recordedSchema.set(c.topic, new TextDecoder().decode(mcap.schemasById.get(c.schemaId).data));
  recorded.set(c.topic, []);
}
for await (const m of mcap.readMessages()) {
  const topic = mcap.channelsById.get(m.channelId).topic;
  const reader = new MessageReader(parse(recordedSchema.get(topic), { ros2: true }));
  recorded.get(topic).push(reader.readMessage(m.data));
}

await check("a client without the token is refused", async () => {
  const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  const outcome = await new Promise((resolve) => {
    ws.on("open", () => resolve("open"));
    ws.on("error", () => resolve("refused"));
    ws.on("close", () => resolve("refused"));
  });
  ws.terminate();
  assert.equal(outcome, "refused");
});

const ws = new WebSocket(`${url}?token=${token}`, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
const client = new FoxgloveClient({ ws });
let serverInfo = null;
const channels = new Map();
const statuses = [];
const received = new Map();
const subscriptionTopic = new Map();
client.on("serverInfo", (i) => (serverInfo = i));
client.on("advertise", (list) => list.forEach((c) => channels.set(c.topic, c)));
client.on("status", (s) => statuses.push(s));
const unadvertised = [];
client.on("unadvertise", (ids) => unadvertised.push(...ids));
client.on("error", (e) => console.log(`client error: ${e}`));
client.on("message", (m) => {
  const topic = subscriptionTopic.get(m.subscriptionId);
  if (!received.has(topic)) received.set(topic, []);
  received.get(topic).push(m);
});

const topics = ["/camera/image_raw", "/search/status", "/map"];
await check("serverInfo, then the recording's topics advertised", async () => {
  await until("serverInfo", () => serverInfo !== null);
  assert.equal(ws.protocol, "foxglove.websocket.v1");
  assert.deepEqual(serverInfo.capabilities, []);
  await until("the advertisements", () => topics.every((t) => channels.has(t)));
});
await check("each channel is cdr with the recording's ros2msg schema", () => {
  for (const t of topics) {
    const c = channels.get(t);
    assert.equal(c.encoding, "cdr", t);
    assert.equal(c.schemaEncoding, "ros2msg", t);
    assert.equal(c.schema, recordedSchema.get(t), t);
    assert.equal(c.schemaName, expected.channels[t].schema, t);
  }
});

for (const t of topics) subscriptionTopic.set(client.subscribe(channels.get(t).id), t);
const decoded = (t) =>
  (received.get(t) ?? []).map((m) =>
    new MessageReader(parse(channels.get(t).schema, { ros2: true })).readMessage(
      new Uint8Array(m.data.buffer, m.data.byteOffset, m.data.byteLength)));

await check("images, statuses and the latched map arrive and decode as published", async () => {
  await until("messages on every subscribed topic",
              () => topics.every((t) => (received.get(t)?.length ?? 0) >= (t === "/map" ? 1 : 3)));
  for (const t of topics) {
    for (const m of decoded(t)) {
      assert.ok(recorded.get(t).some((r) => {
        try {
          assert.deepEqual(m, r);
          return true;
        } catch {
          return false;
        }
      }), `${t}: a message that was not published: ${JSON.stringify(m).slice(0, 200)}`);
    }
  }
  const im = decoded("/camera/image_raw")[0];
  assert.equal(im.header.frame_id, expected.image.frame_id);
  assert.equal(im.width, expected.image.width);
  assert.equal(im.height, expected.image.height);
  assert.equal(im.encoding, expected.image.encoding);
  assert.equal(im.data.length, expected.image.step * expected.image.height);
  const st = decoded("/search/status")[0];
  assert.equal(st.request_id, expected.status.request_id);
  assert.ok(Array.isArray(st.objects_left));
  const g = decoded("/map")[0];
  assert.equal(g.info.width, expected.grid.width);
  assert.deepEqual([...g.data], expected.grid.data);
  // What ROS 2's own definitions read from the same bytes.
  for (const [t, root] of [["/camera/image_raw", "sensor_msgs/Image"],
                           ["/map", "nav_msgs/OccupancyGrid"]]) {
    const reader = new MessageReader(
      [ros2humble[root], ...Object.values(ros2humble).filter((d) => d.name !== root)]);
    const m = received.get(t)[0];
    assert.deepEqual(
      reader.readMessage(new Uint8Array(m.data.buffer, m.data.byteOffset, m.data.byteLength)),
      decoded(t)[0], `${t} with ROS 2's ${root}`);
  }
  const now = BigInt(Date.now()) * 1000000n;
  for (const m of received.get("/camera/image_raw")) {
    assert.ok(m.timestamp > now - 600n * 1000000000n && m.timestamp <= now + 1000000000n,
              `receive time ${m.timestamp} is not now`);
  }
});

await check("bad client messages get an error status, and the bridge keeps streaming", async () => {
  const raw = new WebSocket(`${url}?token=${token}`, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  const replies = [];
  raw.on("message", (data, isBinary) => {
    if (!isBinary) replies.push(JSON.parse(data.toString()));
  });
  await new Promise((resolve, reject) => {
    raw.on("open", resolve);
    raw.on("error", reject);
  });
  raw.send("{not json");
  raw.send(JSON.stringify({ op: "fly" }));
  raw.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 1, channelId: 9999 }] }));
  raw.send(JSON.stringify({ op: "unsubscribe", subscriptionIds: [42] }));
  raw.send(Buffer.from([0x01, 0, 0, 0, 0]));
  const errors = () => replies.filter((r) => r.op === "status" && r.level === 2);
  await until("five error statuses", () => errors().length >= 5);
  const text = errors().map((r) => r.message).join("\n");
  for (const want of ["not JSON", "op 'fly'", "no channel 9999", "no subscription 42", "opcode 1"]) {
    assert.ok(text.includes(want), `no status says '${want}':\n${text}`);
  }
  raw.close();
  const before = received.get("/camera/image_raw").length;
  await until("more images after the bad messages",
              () => received.get("/camera/image_raw").length > before);
});

await check("after unsubscribe no more images come", async () => {
  const [id] = [...subscriptionTopic].find(([, t]) => t === "/camera/image_raw");
  client.unsubscribe(id);
  await sleep(1000);  // what was already on its way
  const settled = received.get("/camera/image_raw").length;
  const statusBefore = received.get("/search/status").length;
  await until("more statuses (still subscribed)",
              () => received.get("/search/status").length > statusBefore + 2);
  assert.equal(received.get("/camera/image_raw").length, settled);
});

await check("when lookout play ends, its topics are unadvertised", async () => {
  process.kill(Number(playPid), "SIGTERM");
  const ids = topics.map((t) => channels.get(t).id);
  await until("the unadvertisements", () => ids.every((id) => unadvertised.includes(id)));
});

client.close();
if (failures.length) {
  console.log(`${failures.length} check(s) failed: ${failures.join("; ")}`);
  process.exit(1);
}
console.log("all checks passed");
process.exit(0);
