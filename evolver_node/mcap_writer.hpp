#pragma once
// An MCAP file writer (format version 0, https://mcap.dev/spec), written from the published
// specification: magic, Header, a data section of Schema, Channel, Metadata records and
// uncompressed Chunks of Messages, each Chunk followed by one Message Index per channel in it,
// Data End, then the summary (every Schema and Channel, Statistics, a Chunk Index per chunk, a
// Metadata Index per metadata record), the Summary Offset section, Footer and magic. Readers
// that seek (Foxglove, Lichtblick, @mcap/core's McapIndexedReader) go straight to a time;
// streaming readers read it front to back. CRC-32s: each chunk's records, the data section
// (from the leading magic to the record before Data End) and the summary (from its start to
// the Footer's summary_offset_start field), as the specification defines them.
//
//   McapWriter w(path, "ihu_society");
//   const uint16_t s = w.add_schema("foxglove.PoseInFrame", "jsonschema", schema_json);
//   const uint16_t c = w.add_channel(s, "/trunk_pose", "json");
//   w.write(c, log_time_ns, message_json);
//   w.close();  // writes the summary; the file appears whole under `path` only now
//
// Nothing half-written: records go to `path`.tmp, renamed onto `path` by close(). A writer
// destroyed without close() removes its temporary file.

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace ihu::evolver {

class McapWriter {
 public:
  // Opens `path`.tmp; throws InputError (`flag`, the path) if it cannot be written.
  McapWriter(std::filesystem::path path, std::string library, std::string flag = "--record");
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  // ids from 1 (0 is "no schema" in the format)
  uint16_t add_schema(std::string_view name, std::string_view encoding, std::string_view data);
  uint16_t add_channel(uint16_t schema, std::string_view topic, std::string_view message_encoding,
                       const std::map<std::string, std::string>& metadata = {});
  // A named set of key/value strings (the run, the robot, the champion).
  void add_metadata(std::string_view name, const std::map<std::string, std::string>& values);
  // One message; log_time and publish_time in ns. Times need not grow, but the indexes are
  // best when they do.
  void write(uint16_t channel, uint64_t log_time_ns, std::string_view data);
  // Flushes the last chunk, writes the summary and renames the file into place; throws
  // std::runtime_error if the disk refused a write.
  void close();

  uint64_t message_count() const { return message_count_; }

  // Chunks close once their records reach this many bytes.
  static constexpr std::size_t kChunkBytes = 1 << 20;

 private:
  struct Schema {
    uint16_t id;
    std::string name, encoding, data;
  };
  struct Channel {
    uint16_t id, schema;
    std::string topic, encoding;
    std::map<std::string, std::string> metadata;
  };
  struct ChunkIndex {
    uint64_t start_ns, end_ns, offset, length;
    std::map<uint16_t, uint64_t> message_index_offsets;
    uint64_t message_index_length, records_size;
  };
  struct MetadataIndex {
    uint64_t offset, length;
    std::string name;
  };

  void emit(const std::string& bytes);  // to the file, counted and CRC'd as the data section
  void flush_chunk();

  std::filesystem::path path_, tmp_;
  std::string flag_;
  std::ofstream file_;
  bool closed_ = false;
  uint64_t offset_ = 0;
  uint32_t data_crc_;  // running CRC-32 state of the data section

  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  std::vector<ChunkIndex> chunk_indexes_;
  std::vector<MetadataIndex> metadata_indexes_;

  // the open chunk
  std::string chunk_records_;
  uint64_t chunk_start_ns_ = 0, chunk_end_ns_ = 0;
  std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> chunk_messages_;  // time, offset

  std::map<uint16_t, uint64_t> channel_counts_;
  std::map<uint16_t, uint32_t> sequence_;
  uint64_t message_count_ = 0;
  uint64_t start_ns_ = 0, end_ns_ = 0;
};

// CRC-32 (ISO-HDLC: the polynomial zlib and MCAP use) of `bytes`, continuing from `crc`
// (0 for a first block): crc32_update(crc32_update(0, a), b) == crc32 of a then b.
uint32_t crc32_update(uint32_t crc, std::string_view bytes);

}  // namespace ihu::evolver
