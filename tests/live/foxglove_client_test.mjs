// End-to-end check of GridFuse's live view with Foxglove's own libraries: a session runs with a
// foxglove sink; Foxglove's WebSocket client (@foxglove/ws-protocol over ws) subscribes, and
// Foxglove's ROS 1 decoder (@foxglove/rosmsg + @foxglove/rosmsg-serialization) reads the maps
// with the schema the server advertised. The last map must equal the map the run wrote.
// A second run is recorded with Foxglove's mcap-record and read back with @mcap/core.
//
// The shipped Foxglove layout must name only topics the server advertises and message paths the
// measures messages have.
//
// Usage: node foxglove_client_test.mjs GRIDFUSE SESSION WORKDIR [LAYOUT.json]
import { spawn } from "node:child_process";
import fs from "node:fs";
import path from "node:path";
import { createRequire } from "node:module";
import WebSocket from "ws";

const require = createRequire(import.meta.url);
const { FoxgloveClient } = require("@foxglove/ws-protocol");
const { parse: parseDefinition } = require("@foxglove/rosmsg");
const { MessageReader } = require("@foxglove/rosmsg-serialization");
const { McapIndexedReader } = require("@mcap/core");
const [gridfuse, session, work, layoutFile] = process.argv.slice(2);
if (!work) {
  console.error("usage: node foxglove_client_test.mjs GRIDFUSE SESSION WORKDIR");
  process.exit(2);
}
fs.rmSync(work, { recursive: true, force: true });
fs.mkdirSync(work, { recursive: true });

let failures = 0;
function check(ok, what) {
  console.log(`${ok ? "ok  " : "FAIL"} ${what}`);
  if (!ok) failures += 1;
}
function deadline(seconds, what) {
  return setTimeout(() => {
    console.error(`FAIL timed out after ${seconds} s: ${what}`);
    process.exit(1);
  }, seconds * 1000);
}

// Runs `gridfuse run SESSION --live 127.0.0.1:0` with the sink waiting for a client, sending
// every cycle and lingering 1 s; resolves with the server's address once it is printed.
function startRun(out, extra = []) {
  const args = ["run", session, "--out", out, "--force", "--live", "127.0.0.1:0",
    "--set", "sinks[live].params.wait_for_client_s=30", "--set", "sinks[live].params.max_rate_hz=0",
    "--set", "sinks[live].params.linger_s=1", "--set", "sinks[live].when_full=wait", ...extra];
  const child = spawn(gridfuse, args, { stdio: ["ignore", "pipe", "pipe"] });
  let stderr = "";
  const exited = new Promise((resolve) => child.on("exit", (code) => resolve({ code, stderr })));
  const address = new Promise((resolve, reject) => {
    child.stderr.on("data", (chunk) => {
      stderr += chunk;
      const m = /live view 'live': (ws:\/\/[0-9.]+:[0-9]+)/.exec(stderr);
      if (m) resolve(m[1]);
    });
    child.on("exit", (code) => reject(new Error(`gridfuse exited (${code}) before serving:\n${stderr}`)));
  });
  child.stdout.resume();
  return { address, exited };
}

// The decision map the run wrote (global/<name>.csv, rows along x) as ROS occupancy, x fastest.
function expectedOccupancy(csvFile) {
  const rows = fs.readFileSync(csvFile, "utf8").trim().split("\n").map((l) => l.split(",").map(Number));
  const width = rows.length, height = rows[0].length;
  const data = new Int8Array(width * height);
  for (let j = 0; j < height; j++)
    for (let i = 0; i < width; i++) {
      const v = rows[i][j];
      data[j * width + i] = v > 0 ? 100 : v < 0 ? 0 : -1;
    }
  return { width, height, data };
}

async function liveClientRun() {
  const out = path.join(work, "live");
  const run = startRun(out);
  const url = await run.address;
  const timer = deadline(120, "the live run");
  const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  const client = new FoxgloveClient({ ws });
  const seen = { info: null, channels: [], maps: [], tf: [], measures: [], close: null };
  const readers = new Map();
  const subscriptions = new Map();
  client.on("serverInfo", (info) => { seen.info = info; });
  client.on("advertise", (channels) => {
    seen.channels.push(...channels);
    for (const c of channels) {
      if (c.topic === "/gridfuse/OR/map" || c.topic === "/tf" || c.topic === "/gridfuse/measures") {
        if (c.encoding === "ros1") readers.set(c.id, new MessageReader(parseDefinition(c.schema)));
        subscriptions.set(client.subscribe(c.id), c);
      }
    }
  });
  client.on("message", ({ subscriptionId, data }) => {
    const c = subscriptions.get(subscriptionId);
    const bytes = new Uint8Array(data.buffer, data.byteOffset, data.byteLength);
    if (c.topic === "/gridfuse/measures") seen.measures.push(JSON.parse(new TextDecoder().decode(bytes)));
    else if (c.topic === "/tf") seen.tf.push(readers.get(c.id).readMessage(bytes));
    else seen.maps.push(readers.get(c.id).readMessage(bytes));
  });
  const closed = new Promise((resolve) => client.on("close", (e) => { seen.close = e; resolve(); }));
  await closed;
  const { code, stderr } = await run.exited;
  clearTimeout(timer);
  check(code === 0, `gridfuse run --live exits 0 (${code})${code ? "\n" + stderr : ""}`);
  check(seen.info?.name === "gridfuse live", "serverInfo names the server");

  const topics = seen.channels.map((c) => c.topic);
  const manifest = JSON.parse(fs.readFileSync(path.join(out, "manifest.json"), "utf8"));
  const fusions = manifest.fusion.map((f) => f.name);
  const sensors = manifest.logical_sensors.map((s) => s.name);
  const wanted = [...fusions.map((f) => `/gridfuse/${f}/map`), ...sensors.map((s) => `/gridfuse/ls/${s}/map`),
    "/tf", "/gridfuse/measures"];
  check(JSON.stringify(topics) === JSON.stringify(wanted), `channels advertised: ${topics.join(" ")}`);
  const map = seen.channels.find((c) => c.topic === "/gridfuse/OR/map");
  check(map?.encoding === "ros1" && map?.schemaName === "nav_msgs/OccupancyGrid", "maps are ros1 nav_msgs/OccupancyGrid");

  check(seen.maps.length >= 3, `${seen.maps.length} OccupancyGrid messages decoded (at least 3)`);
  const mapYaml = fs.readFileSync(path.join(out, "global", "OR.yaml"), "utf8");
  const resolution = Number(/resolution: *([0-9.e-]+)/.exec(mapYaml)[1]);
  const expected = expectedOccupancy(path.join(out, "global", "OR.csv"));
  const last = seen.maps[seen.maps.length - 1];
  check(last.info.width === expected.width && last.info.height === expected.height,
    `map size ${last.info.width} x ${last.info.height} = the session's ${expected.width} x ${expected.height}`);
  check(Math.abs(last.info.resolution - resolution) < 1e-6, `resolution ${last.info.resolution} m = ${resolution} m`);
  check(last.header.frame_id === "map", "maps are in frame 'map'");
  check(Buffer.from(last.data).equals(Buffer.from(expected.data)), "the last map equals global/OR.csv cell for cell");
  const seqs = seen.maps.map((m) => m.header.seq);
  check(seqs.every((s, k) => k === 0 || s > seqs[k - 1]), "map sequence numbers increase");

  check(seen.tf.length >= 3 && seen.tf[0].transforms[0].child_frame_id === "base_link", "/tf carries map → base_link");
  const lastTf = seen.tf[seen.tf.length - 1].transforms[0].transform.translation;
  check(Math.abs(lastTf.x - manifest.distance_cm / 100) < 0.06, `final robot x ${lastTf.x} m ≈ distance ${manifest.distance_cm / 100} m`);

  check(seen.measures.length >= 3, `${seen.measures.length} measures messages`);
  const m = seen.measures[seen.measures.length - 1];
  check(m.cycle === manifest.cycles, `last measures are of cycle ${m.cycle} of ${manifest.cycles}`);
  check(Object.keys(m.fusion).length === fusions.length &&
    Object.keys(m.fusion.AdpWA1).length === sensors.length &&
    typeof m.fusion.AdpWA1.US1.weight === "number" && typeof m.fusion.OR.US1.um === "number",
  "measures hold every fusion instance and sensor, with UM and the weight used");

  if (layoutFile) {
    const layout = JSON.parse(fs.readFileSync(layoutFile, "utf8"));
    for (const [id, config] of Object.entries(layout.configById)) {
      for (const topic of Object.keys(config.topics ?? {}))
        check(topics.includes(topic), `layout ${id} shows ${topic}, which the server advertises`);
      for (const { value } of config.paths ?? []) {
        const [topic, ...fields] = value.split(".");
        let v = topic === "/gridfuse/measures" ? m : undefined;
        for (const f of fields) v = v?.[f];
        check(typeof v === "number", `layout ${id} plots ${value} (${v} in the last message)`);
      }
    }
  }
  check(seen.close?.code === 1000, `the server closed with a close handshake (code ${seen.close?.code})`);
  const sink = manifest.sinks?.[0];
  check(sink?.failed === false && sink?.frames_delivered === manifest.cycles && sink?.counters?.clients >= 1,
    `manifest: sink delivered ${sink?.frames_delivered} frames of ${manifest.cycles}, ${sink?.counters?.clients} client(s)`);
  client.close();
}

// mcap-record (Foxglove's recorder) on a second run; the file read back with @mcap/core.
async function mcapRecordRun() {
  const out = path.join(work, "recorded");
  const file = path.join(work, "live.mcap");
  const run = startRun(out);
  const url = await run.address;
  const timer = deadline(120, "the recorded run");
  const examples = require.resolve("@foxglove/ws-protocol-examples/dist/cjs/ws-protocol-examples/src/index.js");
  const recorder = spawn(process.execPath, [examples, "mcap-record", url, "-o", file, "--no-compression"],
    { stdio: ["ignore", "ignore", "pipe"] });
  let recorderErr = "";
  recorder.stderr.on("data", (c) => { recorderErr += c; });
  const recorded = new Promise((resolve) => recorder.on("exit", resolve));
  const { code } = await run.exited;
  const rc = await recorded;
  clearTimeout(timer);
  check(code === 0 && rc === 0, `run and mcap-record exit 0 (${code}, ${rc})${rc ? "\n" + recorderErr : ""}`);

  const bytes = fs.readFileSync(file);
  const readable = {
    size: async () => BigInt(bytes.length),
    read: async (offset, length) => new Uint8Array(bytes.buffer, bytes.byteOffset + Number(offset), Number(length)),
  };
  const reader = await McapIndexedReader.Initialize({ readable });
  const byTopic = new Map();
  for (const [id, ch] of reader.channelsById) byTopic.set(ch.topic, { ch, count: 0, last: null });
  for await (const msg of reader.readMessages()) {
    const t = byTopic.get(reader.channelsById.get(msg.channelId).topic);
    t.count += 1;
    t.last = msg;
  }
  const or = byTopic.get("/gridfuse/OR/map");
  check(or && or.count >= 3, `MCAP holds ${or?.count} messages on /gridfuse/OR/map`);
  const schema = reader.schemasById.get(or.ch.schemaId);
  check(schema.encoding === "ros1msg" && schema.name === "nav_msgs/OccupancyGrid", "MCAP schema is ros1msg nav_msgs/OccupancyGrid");
  const decoded = new MessageReader(parseDefinition(new TextDecoder().decode(schema.data))).readMessage(or.last.data);
  const expected = expectedOccupancy(path.join(out, "global", "OR.csv"));
  check(Buffer.from(decoded.data).equals(Buffer.from(expected.data)), "the recorded last map equals global/OR.csv");
  check((byTopic.get("/gridfuse/measures")?.count ?? 0) >= 3, "MCAP holds the measures");
}

await liveClientRun();
await mcapRecordRun();
console.log(failures ? `${failures} check(s) failed` : "all checks passed");
process.exit(failures ? 1 : 0);
