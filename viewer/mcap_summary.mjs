// Reads an MCAP recording with @mcap/core (an independent reader, not this project's writer)
// and prints what it holds, one fact a line, for people and for tests:
//   file PATH bytes N
//   schema ID NAME ENCODING            (its data parsed as JSON Schema)
//   channel ID TOPIC ENCODING schema ID messages N
//   statistics messages N schemas N channels N chunks N metadata N start_ns S end_ns E
//   metadata NAME key=value ...
//   indexed TOPIC N                    (messages the seeking reader returns per topic)
//   stream records N messages N        (the whole file front to back, every CRC checked and
//                                       every message parsed as JSON)
//   data_crc ok                        (Data End's CRC of the data section, recomputed)
//   message TOPIC INDEX JSON           (for each --message TOPIC:INDEX, INDEX from 0)
// Exits 1 with one line on a malformed file, 2 on a bad command line.
//   node viewer/mcap_summary.mjs FILE.mcap [--message /trunk_pose:99 ...]

import { open } from "node:fs/promises";
import { crc32 } from "@foxglove/crc";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";

function usage(why) {
  console.error(`mcap_summary: ${why} (usage: node mcap_summary.mjs FILE.mcap [--message TOPIC:INDEX ...])`);
  process.exit(2);
}

const args = process.argv.slice(2);
let file;
const wanted = [];
for (let i = 0; i < args.length; ++i) {
  if (args[i] === "--message") {
    const spec = args[++i];
    const at = spec ? spec.lastIndexOf(":") : -1;
    if (at <= 0 || !/^[0-9]+$/.test(spec.slice(at + 1))) usage(`--message: want TOPIC:INDEX (value '${spec ?? ""}')`);
    wanted.push({ topic: spec.slice(0, at), index: Number(spec.slice(at + 1)) });
  } else if (file === undefined) {
    file = args[i];
  } else {
    usage(`one file only (value '${args[i]}')`);
  }
}
if (file === undefined) usage("no file");

const decoder = new TextDecoder();

async function main() {
  const handle = await open(file, "r");
  const { size } = await handle.stat();
  const readable = {
    size: async () => BigInt(size),
    read: async (offset, length) => {
      const buffer = new Uint8Array(Number(length));
      await handle.read(buffer, 0, buffer.length, Number(offset));
      return buffer;
    },
  };
  console.log(`file ${file} bytes ${size}`);

  // the seeking reader: summary, indexes, messages by topic
  const reader = await McapIndexedReader.Initialize({ readable });
  for (const [id, schema] of reader.schemasById) {
    JSON.parse(decoder.decode(schema.data));
    console.log(`schema ${id} ${schema.name} ${schema.encoding}`);
  }
  const stats = reader.statistics;
  for (const [id, channel] of reader.channelsById) {
    const count = stats?.channelMessageCounts.get(id) ?? 0n;
    console.log(`channel ${id} ${channel.topic} ${channel.messageEncoding} schema ${channel.schemaId} messages ${count}`);
  }
  if (stats) {
    console.log(
      `statistics messages ${stats.messageCount} schemas ${stats.schemaCount} channels ${stats.channelCount}` +
        ` chunks ${stats.chunkCount} metadata ${stats.metadataCount} start_ns ${stats.messageStartTime}` +
        ` end_ns ${stats.messageEndTime}`,
    );
  }
  for await (const m of reader.readMetadata()) {
    const pairs = [...m.metadata].map(([k, v]) => `${k}=${v}`).join(" ");
    console.log(`metadata ${m.name} ${pairs}`);
  }
  const byTopic = new Map();
  for (const channel of reader.channelsById.values()) byTopic.set(channel.topic, []);
  for await (const message of reader.readMessages()) {
    const topic = reader.channelsById.get(message.channelId).topic;
    byTopic.get(topic).push(message);
  }
  for (const [topic, messages] of byTopic) console.log(`indexed ${topic} ${messages.length}`);

  // the streaming reader: every record in order, chunk CRCs checked
  const stream = new McapStreamReader({ validateCrcs: true });
  stream.append(await readable.read(0n, BigInt(size)));
  let records = 0;
  let messages = 0;
  const whole = await readable.read(0n, BigInt(size));
  let dataCrc;
  for (let r; (r = stream.nextRecord()); ) {
    ++records;
    if (r.type === "Message") {
      JSON.parse(decoder.decode(r.data));
      ++messages;
    }
    if (r.type === "DataEnd") dataCrc = r.dataSectionCrc;
  }
  if (!stream.done()) throw new Error("the stream reader did not reach the file's end");
  console.log(`stream records ${records} messages ${messages}`);
  // the data section: from the leading magic to the record before Data End (13 bytes long)
  const summaryStart = Number(reader.footer.summaryStart);
  const computed = crc32(whole.subarray(0, summaryStart - 13));
  if (dataCrc !== computed) throw new Error(`data section CRC ${computed}, Data End says ${dataCrc}`);
  console.log("data_crc ok");

  for (const { topic, index } of wanted) {
    const messages = byTopic.get(topic);
    if (!messages) throw new Error(`no topic ${topic}`);
    if (index >= messages.length) throw new Error(`${topic} has ${messages.length} messages, not ${index + 1}`);
    console.log(`message ${topic} ${index} ${decoder.decode(messages[index].data)}`);
  }
  await handle.close();
}

main().catch((e) => {
  console.error(`mcap_summary: ${file}: ${e.message}`);
  process.exit(1);
});
