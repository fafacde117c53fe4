// A Lookout recording read with @mcap/core, as Foxglove reads it: the indexed reader (summary,
// chunk indexes, CRCs) and the stream reader (every record in order, chunk CRCs); every channel
// and schema found, the message counts those published; an Image, an OccupancyGrid and a
// SearchStatus decoded with @foxglove/rosmsg2-serialization with ROS 2's own message definitions
// (Humble's, from @foxglove/rosmsg-msgs-common: sensor_msgs/Image, nav_msgs/OccupancyGrid, and the
// std_msgs/Header a SearchStatus holds), as a ROS 2 node would read the bytes, and again from the
// schema text in the file, as Foxglove reads them: the fields those published, both alike.
// Every type's schema parses, and its CDR is what @foxglove/rosmsg2-serialization writes again for
// the message it decoded (the .msg text and the IDL lay the bytes out alike).
//   node mcap_node_test.mjs FILE.mcap EXPECTED.json [ALL_TYPES.mcap]
import assert from "node:assert/strict";
import fs from "node:fs";
import { createRequire } from "node:module";
import path from "node:path";

const [file, expectedFile, allTypesFile] = process.argv.slice(2);
const require = createRequire(path.join(path.dirname(file), "package.json"));
const { McapIndexedReader, McapStreamReader } = require("@mcap/core");
const { parse } = require("@foxglove/rosmsg");
const { MessageReader, MessageWriter } = require("@foxglove/rosmsg2-serialization");
const { ros2humble } = require("@foxglove/rosmsg-msgs-common");

const expected = JSON.parse(fs.readFileSync(expectedFile, "utf8"));
const bytes = new Uint8Array(fs.readFileSync(file));
const failures = [];
function check(name, fn) {
  try {
    fn();
    console.log(`ok: ${name}`);
  } catch (e) {
    failures.push(name);
    console.log(`FAILED: ${name}\n${e.stack}`);
  }
}

// The indexed reader: from the summary, reading chunks through their indexes.
const readable = {
  size: async () => BigInt(bytes.byteLength),
  read: async (offset, length) => bytes.subarray(Number(offset), Number(offset + length)),
};
const indexed = await McapIndexedReader.Initialize({ readable });
const channels = [...indexed.channelsById.values()];
const byTopic = new Map(channels.map((c) => [c.topic, c]));
const indexedCounts = new Map();
const firstMessage = new Map();
for await (const m of indexed.readMessages({ validateCrcs: true })) {
  const topic = indexed.channelsById.get(m.channelId).topic;
  indexedCounts.set(topic, (indexedCounts.get(topic) ?? 0) + 1);
  if (!firstMessage.has(topic)) firstMessage.set(topic, m);
}

check("the header says the ros2 profile", () => {
  assert.equal(indexed.header.profile, "ros2");
});
check("every channel and schema is in the summary", () => {
  assert.deepEqual([...byTopic.keys()].sort(), Object.keys(expected.channels).sort());
  for (const [topic, want] of Object.entries(expected.channels)) {
    const c = byTopic.get(topic);
    const schema = indexed.schemasById.get(c.schemaId);
    assert.equal(schema.name, want.schema, topic);
    assert.equal(schema.encoding, "ros2msg", topic);
    assert.equal(c.messageEncoding, "cdr", topic);
    assert.match(c.metadata.get("offered_qos_profiles"), /^- history: /, topic);
  }
});
check("the indexed reader's message counts are those published", () => {
  for (const [topic, want] of Object.entries(expected.channels)) {
    assert.equal(indexedCounts.get(topic), want.count, topic);
  }
});
check("the statistics count every message and channel", () => {
  const total = Object.values(expected.channels).reduce((n, c) => n + c.count, 0);
  assert.equal(indexed.statistics.messageCount, BigInt(total));
  assert.equal(indexed.statistics.channelCount, channels.length);
  for (const c of channels) {
    assert.equal(indexed.statistics.channelMessageCounts.get(c.id),
                 BigInt(expected.channels[c.topic].count), c.topic);
  }
});

// The stream reader: every record from the start, chunk CRCs validated, to the footer.
check("the stream reader reads every record to the footer with CRCs validated", () => {
  const stream = new McapStreamReader({ validateCrcs: true });
  stream.append(bytes);
  const counts = new Map();
  const types = new Map();
  const streamChannels = new Map();
  const schemas = new Set();
  for (let r; (r = stream.nextRecord()); ) {
    types.set(r.type, (types.get(r.type) ?? 0) + 1);
    if (r.type === "Channel") streamChannels.set(r.id, r);
    if (r.type === "Schema") schemas.add(r.name);
    if (r.type === "Message") {
      const topic = streamChannels.get(r.channelId).topic;
      counts.set(topic, (counts.get(topic) ?? 0) + 1);
    }
  }
  assert.ok(stream.done(), "the stream ended at the footer and magic");
  for (const [topic, want] of Object.entries(expected.channels)) {
    assert.equal(counts.get(topic), want.count, topic);
    assert.ok(schemas.has(want.schema), want.schema);
  }
  for (const t of ["Header", "MessageIndex", "DataEnd", "ChunkIndex", "Statistics",
                   "SummaryOffset"]) {
    assert.ok(types.get(t) > 0, `a ${t} record`);
  }
});

// The same bytes, up to the final padding: Cyclone pads a sample to 4 bytes, the writer not.
function assertReencodes(definitions, message, data, what) {
  const again = new MessageWriter(definitions).writeMessage(message);
  const n = Math.min(again.byteLength, data.byteLength);
  assert.ok(Math.abs(again.byteLength - data.byteLength) < 4,
            `${what}: ${again.byteLength} bytes written again, ${data.byteLength} recorded`);
  assert.deepEqual([...again.subarray(4, n)], [...data.subarray(4, n)], what);
}

// ROS 2's own definitions (Humble) for a message whose root is `root`: a type of ROS 2's by its
// name, or our own type's root definition with what it uses from ROS 2.
function ros2Definitions(root) {
  const own = typeof root === "string" ? ros2humble[root] : root;
  assert.ok(own, `ROS 2 Humble defines ${root}`);
  return [own, ...Object.values(ros2humble).filter((d) => d.name !== own.name)];
}

// Decoding with ROS 2's own definitions, and with the schema text from the file (as Foxglove
// decodes ROS 2 messages): the same message either way.
function decode(topic, ros2Root) {
  const c = byTopic.get(topic);
  const schema = indexed.schemasById.get(c.schemaId);
  const definitions = parse(new TextDecoder().decode(schema.data), { ros2: true });
  const data = firstMessage.get(topic).data;
  const m = new MessageReader(ros2Definitions(ros2Root ?? definitions[0])).readMessage(data);
  assert.deepEqual(new MessageReader(definitions).readMessage(data), m,
                   `${topic}: the file's schema decodes what ROS 2's definitions decode`);
  assertReencodes(definitions, m, data, topic);
  return m;
}
check("a sensor_msgs/Image decodes with ROS 2's own definition, its fields as published", () => {
  const m = decode("/camera/image_raw", "sensor_msgs/Image");
  const want = expected.image;
  assert.equal(m.header.stamp.sec, want.sec);
  // rosmsg2-serialization gives builtin_interfaces/Time as Foxglove's Time: {sec, nsec}.
  assert.equal(m.header.stamp.nsec, want.nanosec);
  assert.equal(m.header.frame_id, want.frame_id);
  assert.equal(m.height, want.height);
  assert.equal(m.width, want.width);
  assert.equal(m.encoding, want.encoding);
  assert.equal(m.is_bigendian, 0);
  assert.equal(m.step, want.step);
  assert.deepEqual([...m.data], want.data);
});
check("a nav_msgs/OccupancyGrid decodes with ROS 2's own definition, its fields as published",
      () => {
  const m = decode("/map", "nav_msgs/OccupancyGrid");
  const want = expected.grid;
  assert.equal(m.header.stamp.sec, want.sec);
  assert.equal(m.header.frame_id, want.frame_id);
  assert.ok(Math.abs(m.info.resolution - want.resolution) < 1e-6);
  assert.equal(m.info.width, want.width);
  assert.equal(m.info.height, want.height);
  assert.equal(m.info.origin.position.x, want.origin_x);
  assert.equal(m.info.origin.position.y, want.origin_y);
  assert.equal(m.info.origin.orientation.w, 1);
  assert.deepEqual([...m.data], want.data);
});
check("a lookout_msgs/SearchStatus (ROS 2's std_msgs/Header) decodes with its fields", () => {
  const m = decode("/search/status");
  const want = expected.status;
  assert.equal(m.header.stamp.sec, want.sec);
  assert.equal(m.header.frame_id, want.frame_id);
  assert.equal(m.request_id, want.request_id);
  assert.equal(m.state, want.state);
  assert.equal(m.room_id, want.room_id);
  assert.equal(m.node_id, want.node_id);
  assert.equal(m.views_done, want.views_done);
  assert.equal(m.views_total, want.views_total);
  assert.deepEqual(m.objects_left, want.objects_left);
  assert.deepEqual(m.objects_found, want.objects_found);
  assert.equal(m.robot_time, want.robot_time);
  assert.equal(m.message, want.message);
});

if (allTypesFile) {
  check("every type's schema parses and lays out its CDR as the IDL does", () => {
    const stream = new McapStreamReader({ validateCrcs: true });
    stream.append(new Uint8Array(fs.readFileSync(allTypesFile)));
    const schemas = new Map();
    const channels = new Map();
    let decoded = 0;
    for (let r; (r = stream.nextRecord()); ) {
      if (r.type === "Schema") schemas.set(r.id, r);
      if (r.type === "Channel") channels.set(r.id, r);
      if (r.type !== "Message") continue;
      const schema = schemas.get(channels.get(r.channelId).schemaId);
      let definitions;
      try {
        definitions = parse(new TextDecoder().decode(schema.data), { ros2: true });
      } catch (e) {
        throw new Error(`${schema.name}: ${e.message}`);
      }
      const m = new MessageReader(definitions).readMessage(r.data);
      assertReencodes(definitions, m, r.data, schema.name);
      ++decoded;
    }
    assert.ok(decoded > 30, `${decoded} types`);
    console.log(`  ${decoded} types`);
  });
}

if (failures.length > 0) {
  console.log(`${failures.length} check(s) failed: ${failures.join("; ")}`);
  process.exit(1);
}
console.log("all checks passed");
