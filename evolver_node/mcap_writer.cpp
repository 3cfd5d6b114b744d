#include "evolver_node/mcap_writer.hpp"

#include <array>
#include <stdexcept>
#include <system_error>

#include "society/input_error.hpp"

namespace ihu::evolver {
namespace {

constexpr char kMagic[] = {'\x89', 'M', 'C', 'A', 'P', '0', '\r', '\n'};

// record opcodes (the specification's table)
enum Opcode : uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

// little-endian primitives, strings and maps as the specification lays them out
void u8(std::string& b, uint8_t v) { b.push_back(static_cast<char>(v)); }
template <class T>
void le(std::string& b, T v) {
  for (std::size_t i = 0; i < sizeof(T); ++i) b.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}
void u16(std::string& b, uint16_t v) { le(b, v); }
void u32(std::string& b, uint32_t v) { le(b, v); }
void u64(std::string& b, uint64_t v) { le(b, v); }
void str(std::string& b, std::string_view s) {
  u32(b, static_cast<uint32_t>(s.size()));
  b.append(s);
}
void string_map(std::string& b, const std::map<std::string, std::string>& m) {
  std::string entries;
  for (const auto& [k, v] : m) {
    str(entries, k);
    str(entries, v);
  }
  u32(b, static_cast<uint32_t>(entries.size()));
  b += entries;
}
template <class K>
void u64_map(std::string& b, const std::map<K, uint64_t>& m) {
  std::string entries;
  for (const auto& [k, v] : m) {
    le(entries, k);
    u64(entries, v);
  }
  u32(b, static_cast<uint32_t>(entries.size()));
  b += entries;
}
// opcode, content length, content
std::string record(Opcode op, const std::string& content) {
  std::string r;
  r.reserve(9 + content.size());
  u8(r, op);
  u64(r, content.size());
  r += content;
  return r;
}

std::string schema_record(uint16_t id, std::string_view name, std::string_view encoding,
                          std::string_view data) {
  std::string c;
  u16(c, id);
  str(c, name);
  str(c, encoding);
  str(c, data);  // uint32 length-prefixed bytes
  return record(kSchema, c);
}

std::string channel_record(uint16_t id, uint16_t schema, std::string_view topic,
                           std::string_view encoding, const std::map<std::string, std::string>& meta) {
  std::string c;
  u16(c, id);
  u16(c, schema);
  str(c, topic);
  str(c, encoding);
  string_map(c, meta);
  return record(kChannel, c);
}

const std::array<uint32_t, 256>& crc_table() {
  static const std::array<uint32_t, 256> table = [] {
    std::array<uint32_t, 256> t{};
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  return table;
}

}  // namespace

uint32_t crc32_update(uint32_t crc, std::string_view bytes) {
  const auto& t = crc_table();
  uint32_t c = ~crc;
  for (const char ch : bytes) c = t[(c ^ static_cast<uint8_t>(ch)) & 0xFF] ^ (c >> 8);
  return ~c;
}

McapWriter::McapWriter(std::filesystem::path path, std::string library, std::string flag)
    : path_(std::move(path)), tmp_(path_.string() + ".tmp"), flag_(std::move(flag)), data_crc_(0) {
  file_.open(tmp_, std::ios::binary | std::ios::trunc);
  if (!file_) throw InputError("command line", flag_, "cannot write the file", path_.string());
  emit(std::string(kMagic, sizeof kMagic));
  std::string header;
  str(header, "");  // profile: none of the specification's well-known ones
  str(header, library);
  emit(record(kHeader, header));
}

McapWriter::~McapWriter() {
  if (closed_) return;
  file_.close();
  std::error_code ignored;
  std::filesystem::remove(tmp_, ignored);
}

void McapWriter::emit(const std::string& bytes) {
  file_.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  data_crc_ = crc32_update(data_crc_, bytes);
  offset_ += bytes.size();
}

uint16_t McapWriter::add_schema(std::string_view name, std::string_view encoding,
                                std::string_view data) {
  const auto id = static_cast<uint16_t>(schemas_.size() + 1);
  schemas_.push_back({id, std::string(name), std::string(encoding), std::string(data)});
  emit(schema_record(id, name, encoding, data));
  return id;
}

uint16_t McapWriter::add_channel(uint16_t schema, std::string_view topic,
                                 std::string_view message_encoding,
                                 const std::map<std::string, std::string>& metadata) {
  if (schema > schemas_.size()) throw std::logic_error("McapWriter: no schema " + std::to_string(schema));
  const auto id = static_cast<uint16_t>(channels_.size() + 1);
  channels_.push_back({id, schema, std::string(topic), std::string(message_encoding), metadata});
  emit(channel_record(id, schema, topic, message_encoding, metadata));
  return id;
}

void McapWriter::add_metadata(std::string_view name,
                              const std::map<std::string, std::string>& values) {
  std::string c;
  str(c, name);
  string_map(c, values);
  const std::string r = record(kMetadata, c);
  metadata_indexes_.push_back({offset_, r.size(), std::string(name)});
  emit(r);
}

void McapWriter::write(uint16_t channel, uint64_t log_time_ns, std::string_view data) {
  if (channel == 0 || channel > channels_.size())
    throw std::logic_error("McapWriter: no channel " + std::to_string(channel));
  if (chunk_records_.empty()) {
    chunk_start_ns_ = chunk_end_ns_ = log_time_ns;
  }
  chunk_start_ns_ = std::min(chunk_start_ns_, log_time_ns);
  chunk_end_ns_ = std::max(chunk_end_ns_, log_time_ns);
  if (message_count_ == 0) start_ns_ = end_ns_ = log_time_ns;
  start_ns_ = std::min(start_ns_, log_time_ns);
  end_ns_ = std::max(end_ns_, log_time_ns);

  chunk_messages_[channel].emplace_back(log_time_ns, chunk_records_.size());
  std::string c;
  u16(c, channel);
  u32(c, sequence_[channel]++);
  u64(c, log_time_ns);
  u64(c, log_time_ns);  // publish time: the simulation's, as the log time
  c.append(data);
  chunk_records_ += record(kMessage, c);
  ++channel_counts_[channel];
  ++message_count_;
  if (chunk_records_.size() >= kChunkBytes) flush_chunk();
}

void McapWriter::flush_chunk() {
  if (chunk_records_.empty()) return;
  std::string c;
  u64(c, chunk_start_ns_);
  u64(c, chunk_end_ns_);
  u64(c, chunk_records_.size());                 // uncompressed size
  u32(c, crc32_update(0, chunk_records_));       // uncompressed CRC
  str(c, "");                                    // compression: none
  u64(c, chunk_records_.size());                 // records, uint64 length-prefixed
  c += chunk_records_;
  const std::string chunk = record(kChunk, c);

  ChunkIndex index{chunk_start_ns_, chunk_end_ns_, offset_, chunk.size(), {}, 0,
                   chunk_records_.size()};
  emit(chunk);
  const uint64_t indexes_start = offset_;
  for (const auto& [channel, entries] : chunk_messages_) {
    std::string m;
    u16(m, channel);
    u32(m, static_cast<uint32_t>(entries.size() * 16));
    for (const auto& [time, at] : entries) {
      u64(m, time);
      u64(m, at);
    }
    index.message_index_offsets[channel] = offset_;
    emit(record(kMessageIndex, m));
  }
  index.message_index_length = offset_ - indexes_start;
  chunk_indexes_.push_back(std::move(index));
  chunk_records_.clear();
  chunk_messages_.clear();
}

void McapWriter::close() {
  if (closed_) return;
  flush_chunk();
  std::string data_end;
  u32(data_end, data_crc_);
  emit(record(kDataEnd, data_end));

  // the summary: one group per record kind, each found by a Summary Offset record
  const uint64_t summary_start = offset_;
  std::string summary;
  struct Group {
    Opcode op;
    uint64_t start, length;
  };
  std::vector<Group> groups;
  const auto group = [&](Opcode op, const std::vector<std::string>& records) {
    if (records.empty()) return;
    const uint64_t start = summary_start + summary.size();
    for (const std::string& r : records) summary += r;
    groups.push_back({op, start, summary_start + summary.size() - start});
  };
  std::vector<std::string> rs;
  for (const Schema& s : schemas_) rs.push_back(schema_record(s.id, s.name, s.encoding, s.data));
  group(kSchema, rs);
  rs.clear();
  for (const Channel& ch : channels_)
    rs.push_back(channel_record(ch.id, ch.schema, ch.topic, ch.encoding, ch.metadata));
  group(kChannel, rs);
  {
    std::string s;
    u64(s, message_count_);
    u16(s, static_cast<uint16_t>(schemas_.size()));
    u32(s, static_cast<uint32_t>(channels_.size()));
    u32(s, 0);  // attachments
    u32(s, static_cast<uint32_t>(metadata_indexes_.size()));
    u32(s, static_cast<uint32_t>(chunk_indexes_.size()));
    u64(s, start_ns_);
    u64(s, end_ns_);
    u64_map(s, channel_counts_);
    group(kStatistics, {record(kStatistics, s)});
  }
  rs.clear();
  for (const ChunkIndex& ci : chunk_indexes_) {
    std::string s;
    u64(s, ci.start_ns);
    u64(s, ci.end_ns);
    u64(s, ci.offset);
    u64(s, ci.length);
    u64_map(s, ci.message_index_offsets);
    u64(s, ci.message_index_length);
    str(s, "");
    u64(s, ci.records_size);  // compressed size: as stored
    u64(s, ci.records_size);  // uncompressed size
    rs.push_back(record(kChunkIndex, s));
  }
  group(kChunkIndex, rs);
  rs.clear();
  for (const MetadataIndex& mi : metadata_indexes_) {
    std::string s;
    u64(s, mi.offset);
    u64(s, mi.length);
    str(s, mi.name);
    rs.push_back(record(kMetadataIndex, s));
  }
  group(kMetadataIndex, rs);

  const uint64_t summary_offset_start = summary_start + summary.size();
  for (const Group& g : groups) {
    std::string s;
    u8(s, g.op);
    u64(s, g.start);
    u64(s, g.length);
    summary += record(kSummaryOffset, s);
  }
  // the footer's CRC covers the summary and its own first fields
  std::string footer_prefix;
  u8(footer_prefix, kFooter);
  u64(footer_prefix, 8 + 8 + 4);
  u64(footer_prefix, summary_start);
  u64(footer_prefix, summary_offset_start);
  const uint32_t summary_crc = crc32_update(crc32_update(0, summary), footer_prefix);
  std::string tail = summary + footer_prefix;
  u32(tail, summary_crc);
  tail.append(kMagic, sizeof kMagic);
  emit(tail);

  file_.close();
  if (!file_) throw std::runtime_error("cannot write " + tmp_.string());
  std::filesystem::rename(tmp_, path_);
  closed_ = true;
}

}  // namespace ihu::evolver
