// The MCAP reader and `recover` (recording.md 2.11, 5.8). It honours record lengths (unknown
// opcodes and trailing fields are skipped) and checks everything else it can: magic at both
// ends, record bounds, chunk CRCs and sizes, the summary CRC, definitions before use, and that
// the summary's statistics match the messages found. Every error names the file and offset.
#include <filesystem>
#include <fstream>

#include "mcap_format.hpp"

namespace tandem::recorder {

using fmt::In;

namespace {

std::vector<uint8_t> read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary | std::ios::ate);
  if (!f) throw McapError(path + ": cannot open");
  const std::streamsize n = f.tellg();
  if (n < 0) throw McapError(path + ": cannot read its size");
  std::vector<uint8_t> b(static_cast<std::size_t>(n));
  f.seekg(0);
  if (n > 0 && !f.read(reinterpret_cast<char*>(b.data()), n)) throw McapError(path + ": read failed");
  return b;
}

SchemaInfo parse_schema(In& in) {
  SchemaInfo s;
  s.id = in.u16();
  s.name = in.str();
  s.encoding = in.str();
  s.data = in.str();
  if (s.id == 0) in.fail("schema id 0 is reserved");
  return s;
}

ChannelInfo parse_channel(In& in) {
  ChannelInfo c;
  c.id = in.u16();
  c.schema_id = in.u16();
  c.topic = in.str();
  c.message_encoding = in.str();
  c.metadata = in.map();
  return c;
}

bool same(const SchemaInfo& a, const SchemaInfo& b) { return a.name == b.name && a.encoding == b.encoding && a.data == b.data; }
bool same(const ChannelInfo& a, const ChannelInfo& b) {
  return a.schema_id == b.schema_id && a.topic == b.topic && a.message_encoding == b.message_encoding && a.metadata == b.metadata;
}

Statistics parse_statistics(In& in) {
  Statistics s;
  s.message_count = in.u64();
  s.schema_count = in.u16();
  s.channel_count = in.u32();
  s.attachment_count = in.u32();
  s.metadata_count = in.u32();
  s.chunk_count = in.u32();
  s.message_start_time = in.u64();
  s.message_end_time = in.u64();
  const uint32_t n = in.u32();
  in.need(n);
  if (n % 10 != 0) in.fail("channel_message_counts length is not a multiple of 10");
  for (uint32_t i = 0; i < n / 10; ++i) {
    const uint16_t id = in.u16();
    s.channel_message_counts[id] = in.u64();
  }
  return s;
}

}  // namespace

// Walks the data section front to back. `f` (may be empty) receives every message. Records
// definitions, chunks, metadata and counts into the reader. Stops at DataEnd; at a truncated or
// corrupt record it throws, or, if `allow_truncated`, stops and remembers the good prefix.
struct Walker {
  const std::vector<uint8_t>& bytes;
  const std::string& path;
  std::map<uint16_t, SchemaInfo>& schemas;
  std::map<uint16_t, ChannelInfo>& channels;
  bool collect;  // fill chunks/metadata/stats (first walk only)
  std::vector<ChunkInfo>* chunks;
  std::vector<MetadataRecord>* metadata;
  Statistics* stats;
  uint64_t* good_prefix;

  void definition(In& in, uint8_t op) {
    if (op == fmt::kSchema) {
      SchemaInfo s = parse_schema(in);
      auto [it, fresh] = schemas.emplace(s.id, s);
      if (!fresh && !same(it->second, s)) in.fail("schema id " + std::to_string(s.id) + " defined twice differently");
    } else {
      ChannelInfo c = parse_channel(in);
      if (c.schema_id != 0 && schemas.count(c.schema_id) == 0)
        in.fail("channel '" + c.topic + "' refers to schema " + std::to_string(c.schema_id) + " before its definition");
      auto [it, fresh] = channels.emplace(c.id, c);
      if (!fresh && !same(it->second, c)) in.fail("channel id " + std::to_string(c.id) + " defined twice differently");
    }
  }

  void message(In& in, const std::function<void(const MessageView&)>& f) {
    MessageView m;
    m.channel_id = in.u16();
    m.sequence = in.u32();
    m.log_time = in.u64();
    m.publish_time = in.u64();
    m.data = in.p;
    m.size = in.left();
    if (channels.count(m.channel_id) == 0) in.fail("message on channel " + std::to_string(m.channel_id) + " before its Channel record");
    if (collect) {
      if (stats->message_count == 0 || m.log_time < stats->message_start_time) stats->message_start_time = m.log_time;
      stats->message_end_time = std::max(stats->message_end_time, m.log_time);
      ++stats->message_count;
      ++stats->channel_message_counts[m.channel_id];
    }
    if (f) f(m);
  }

  // Returns the offset where the data section ended (the DataEnd record, or the stop point).
  uint64_t walk(uint64_t start, bool allow_truncated, const std::function<void(const MessageView&)>& f) {
    uint64_t pos = start;
    bool after_chunk = false;
    const uint64_t size = bytes.size();
    while (true) {
      if (pos == size) {
        if (allow_truncated) return pos;
        throw McapError(path + ": offset " + std::to_string(pos) + ": file ends without DataEnd (truncated; try `tandem record recover`)");
      }
      if (size - pos < 9) {
        if (allow_truncated) return pos;
        throw McapError(path + ": offset " + std::to_string(pos) + ": truncated record header");
      }
      const uint8_t op = bytes[pos];
      uint64_t len;
      std::memcpy(&len, &bytes[pos + 1], 8);
      if (op == 0) {
        if (allow_truncated) return pos;
        throw McapError(path + ": offset " + std::to_string(pos) + ": invalid opcode 0");
      }
      if (len > size - pos - 9) {
        if (allow_truncated) return pos;
        throw McapError(path + ": offset " + std::to_string(pos) + ": record of " + std::to_string(len) +
                        " bytes runs past the end of the file (truncated or corrupt)");
      }
      In in{bytes.data() + pos + 9, bytes.data() + pos + 9 + len, bytes.data(), path, 0};
      const uint64_t next = pos + 9 + len;
      try {
        switch (op) {
          case fmt::kDataEnd:
            if (collect) *good_prefix = pos;
            return pos;
          case fmt::kHeader: in.fail("second Header record");
          case fmt::kFooter: in.fail("Footer before DataEnd");
          case fmt::kSchema:
          case fmt::kChannel: definition(in, op); break;
          case fmt::kMessage: message(in, f); break;
          case fmt::kChunk: chunk(in, pos, 9 + len, f); break;
          case fmt::kMessageIndex:
            if (!after_chunk) in.fail("MessageIndex not right after a chunk");
            break;
          case fmt::kMetadata:
            if (collect) {
              MetadataRecord m;
              m.name = in.str();
              m.values = in.map();
              metadata->push_back(std::move(m));
            }
            break;
          default: break;  // attachments, summary-only and unknown records are skipped by length
        }
      } catch (const McapError&) {
        if (allow_truncated) return pos;
        throw;
      }
      after_chunk = (op == fmt::kChunk) || (after_chunk && op == fmt::kMessageIndex);
      if (collect && (op == fmt::kChunk || op == fmt::kMessageIndex || op == fmt::kMetadata || op == fmt::kSchema ||
                      op == fmt::kChannel || op == fmt::kMessage))
        *good_prefix = next;
      pos = next;
    }
  }

  void chunk(In& in, uint64_t offset, uint64_t length, const std::function<void(const MessageView&)>& f) {
    ChunkInfo c;
    c.offset = offset;
    c.length = length;
    c.message_start_time = in.u64();
    c.message_end_time = in.u64();
    c.uncompressed_size = in.u64();
    const uint32_t crc = in.u32();
    c.compression = in.str();
    c.compressed_size = in.u64();
    in.need(c.compressed_size);
    const std::string what = path + ": chunk at offset " + std::to_string(offset);
    std::vector<uint8_t> records = fmt::decompress(c.compression, in.p, c.compressed_size, c.uncompressed_size, what);
    if (crc != 0 && crc32(records.data(), records.size()) != crc) throw McapError(what + ": CRC mismatch (corrupt chunk)");
    In rin{records.data(), records.data() + records.size(), records.data(), what + " (uncompressed)", 0};
    while (rin.left() > 0) {
      const uint8_t op = rin.u8();
      const uint64_t len = rin.u64();
      rin.need(len);
      In rec{rin.p, rin.p + len, records.data(), rin.what, 0};
      rin.p += len;
      if (op == fmt::kSchema || op == fmt::kChannel) definition(rec, op);
      else if (op == fmt::kMessage) message(rec, f);
      else if (op < 0x80 && op != 0 && op > fmt::kDataEnd) {}  // future spec records: skip
      else if (op < 0x80) rec.fail("record opcode " + std::to_string(op) + " is not allowed inside a chunk");
    }
    if (collect) {
      ++stats->chunk_count;
      chunks->push_back(c);
    }
  }
};

McapReader McapReader::open(const std::string& path, bool allow_truncated) {
  McapReader r;
  r.path_ = path;
  r.bytes_ = read_file(path);
  const auto& b = r.bytes_;
  if (b.size() < 8 || std::memcmp(b.data(), fmt::kMagic, 8) != 0)
    throw McapError(path + ": not an MCAP file (no MCAP magic at offset 0)");
  if (b.size() < 17 || b[8] != fmt::kHeader) throw McapError(path + ": offset 8: no Header record after the magic");
  uint64_t hlen;
  std::memcpy(&hlen, &b[9], 8);
  if (hlen > b.size() - 17) throw McapError(path + ": offset 8: Header runs past the end of the file");
  In h{b.data() + 17, b.data() + 17 + hlen, b.data(), path, 0};
  r.profile_ = h.str();
  r.library_ = h.str();
  r.scan_data(allow_truncated);
  return r;
}

void McapReader::scan_data(bool allow_truncated) {
  const auto& b = bytes_;
  uint64_t hlen;
  std::memcpy(&hlen, &b[9], 8);
  const uint64_t data_start = 17 + hlen;
  // The footer first: a complete file ends with Footer (29 bytes) + magic.
  bool footer_ok = b.size() >= data_start + 37 && std::memcmp(&b[b.size() - 8], fmt::kMagic, 8) == 0 &&
                   b[b.size() - 37] == fmt::kFooter;
  uint64_t summary_start = 0, summary_offset_start = 0;
  uint32_t summary_crc = 0;
  if (footer_ok) {
    In f{&b[b.size() - 36], &b[b.size() - 8], b.data(), path_, 0};
    footer_ok = f.u64() == 20;
    summary_start = f.u64();
    summary_offset_start = f.u64();
    summary_crc = f.u32();
    const uint64_t footer_at = b.size() - 37;
    if (footer_ok && (summary_start > footer_at || summary_offset_start > footer_at ||
                      (summary_start != 0 && summary_start < data_start + 13)))
      throw McapError(path_ + ": Footer at offset " + std::to_string(footer_at) + " points outside the file");
  }
  if (!footer_ok && !allow_truncated)
    throw McapError(path_ + ": no Footer and trailing magic at the end (" + std::to_string(b.size()) +
                    " bytes): the file is truncated or still being written; try `tandem record recover " + path_ + "`");

  Walker w{b, path_, schemas_, channels_, true, &chunks_, &metadata_, &stats_, &good_prefix_};
  data_end_ = w.walk(data_start, allow_truncated, {});
  complete_ = false;
  if (!footer_ok) return;
  if (summary_start == 0) {
    if (!allow_truncated) throw McapError(path_ + ": the file has no summary (not indexed)");
    return;
  }
  if (allow_truncated) {
    // Salvage mode: a summary that does not check out is ignored, the data scan stands.
    try {
      read_summary(summary_start, summary_offset_start, summary_crc);
    } catch (const McapError&) {
      complete_ = false;
    }
    return;
  }
  read_summary(summary_start, summary_offset_start, summary_crc);
}

void McapReader::read_summary(uint64_t summary_start, uint64_t summary_offset_start, uint32_t summary_crc) {
  const auto& b = bytes_;
  if (data_end_ + 13 != summary_start)
    throw McapError(path_ + ": offset " + std::to_string(summary_start) + ": summary does not follow the DataEnd record at " +
                    std::to_string(data_end_));
  const uint64_t footer_at = b.size() - 37;
  if (summary_crc != 0) {
    const uint32_t crc = crc32(&b[summary_start], footer_at + 25 - summary_start);
    if (crc != summary_crc) throw McapError(path_ + ": summary CRC mismatch (corrupt summary or footer)");
  }
  // Summary: definitions must equal those of the data section; Statistics must match.
  std::map<uint16_t, SchemaInfo> s_schemas;
  std::map<uint16_t, ChannelInfo> s_channels;
  std::optional<Statistics> s_stats;
  uint64_t chunk_indexes = 0;
  uint64_t pos = summary_start;
  const uint64_t end = summary_offset_start ? summary_offset_start : footer_at;
  while (pos < end) {
    if (end - pos < 9) throw McapError(path_ + ": offset " + std::to_string(pos) + ": truncated summary record");
    const uint8_t op = b[pos];
    uint64_t len;
    std::memcpy(&len, &b[pos + 1], 8);
    if (len > end - pos - 9) throw McapError(path_ + ": offset " + std::to_string(pos) + ": summary record runs past its section");
    In in{&b[pos + 9], &b[pos + 9 + len], b.data(), path_, 0};
    if (op == fmt::kSchema) {
      SchemaInfo s = parse_schema(in);
      s_schemas[s.id] = s;
    } else if (op == fmt::kChannel) {
      ChannelInfo c = parse_channel(in);
      s_channels[c.id] = c;
    } else if (op == fmt::kStatistics) {
      if (s_stats) in.fail("second Statistics record");
      s_stats = parse_statistics(in);
    } else if (op == fmt::kChunkIndex) {
      ++chunk_indexes;
    } else if (op == fmt::kHeader || op == fmt::kFooter || op == fmt::kMessage || op == fmt::kChunk ||
               op == fmt::kMessageIndex || op == fmt::kMetadata || op == fmt::kDataEnd || op == 0) {
      in.fail("record opcode " + std::to_string(op) + " is not allowed in the summary");
    }
    pos += 9 + len;
  }
  for (const auto& [id, c] : s_channels)
    if (channels_.count(id) && !same(channels_.at(id), c))
      throw McapError(path_ + ": summary channel " + std::to_string(id) + " differs from the data section's");
  for (const auto& [id, s] : s_schemas)
    if (schemas_.count(id) && !same(schemas_.at(id), s))
      throw McapError(path_ + ": summary schema " + std::to_string(id) + " differs from the data section's");
  if (s_stats) {
    if (s_stats->message_count != stats_.message_count || s_stats->chunk_count != stats_.chunk_count ||
        (!s_stats->channel_message_counts.empty() && s_stats->channel_message_counts != stats_.channel_message_counts))
      throw McapError(path_ + ": summary Statistics (" + std::to_string(s_stats->message_count) + " messages, " +
                      std::to_string(s_stats->chunk_count) + " chunks) disagree with the data section (" +
                      std::to_string(stats_.message_count) + " messages, " + std::to_string(stats_.chunk_count) + " chunks)");
    const uint32_t metadata_count = static_cast<uint32_t>(metadata_.size());
    stats_.schema_count = s_stats->schema_count;
    stats_.channel_count = s_stats->channel_count;
    stats_.metadata_count = metadata_count;
  }
  if (chunk_indexes != chunks_.size())
    throw McapError(path_ + ": summary has " + std::to_string(chunk_indexes) + " ChunkIndex records for " +
                    std::to_string(chunks_.size()) + " chunks");
  for (const auto& [id, s] : s_schemas) schemas_.emplace(id, s);
  for (const auto& [id, c] : s_channels) {
    if (c.schema_id != 0 && schemas_.count(c.schema_id) == 0)
      throw McapError(path_ + ": summary channel '" + c.topic + "' refers to unknown schema " + std::to_string(c.schema_id));
    channels_.emplace(id, c);
  }
  complete_ = true;
}

void McapReader::for_each_message(const std::function<void(const MessageView&)>& f) const {
  std::map<uint16_t, SchemaInfo> schemas;
  std::map<uint16_t, ChannelInfo> channels;
  uint64_t dummy = 0;
  Walker w{bytes_, path_, schemas, channels, false, nullptr, nullptr, nullptr, &dummy};
  uint64_t hlen;
  std::memcpy(&hlen, &bytes_[9], 8);
  // Truncated files were accepted at open(); walk them up to the same stop point.
  w.walk(17 + hlen, !complete_, f);
}

RecoverResult recover(const std::string& input, const std::string& output) {
  McapReader r = McapReader::open(input, /*allow_truncated=*/true);
  RecoverResult res;
  res.output_path = output;
  if (res.output_path.empty()) {
    const std::string suffix = ".active";
    res.output_path = input.size() > suffix.size() && input.compare(input.size() - suffix.size(), suffix.size(), suffix) == 0
                          ? input.substr(0, input.size() - suffix.size())
                          : input + ".recovered.mcap";
  }
  WriterOptions opt;
  opt.library = r.library().empty() ? "tandem-recorder (recovered)" : r.library();
  opt.flush_interval_ns = INT64_MAX;  // chunks by size only
  // Written under a temporary name (the default output's own .active name is the input) and
  // renamed once complete, so no half-written output is ever left under the final name.
  const std::string temp = res.output_path + ".recovering";
  std::filesystem::remove(temp + ".active");
  McapWriter w(temp, opt);
  std::map<uint16_t, uint16_t> schema_ids, channel_ids;
  for (const auto& [id, s] : r.schemas()) schema_ids[id] = w.add_schema(s.name, s.encoding, s.data);
  for (const auto& [id, c] : r.channels()) {
    const auto s = schema_ids.find(c.schema_id);
    channel_ids[id] = w.add_channel(s == schema_ids.end() ? 0 : s->second, c.topic, c.message_encoding, c.metadata);
  }
  for (const auto& m : r.metadata()) w.write_metadata(m.name, m.values);
  r.for_each_message([&](const MessageView& m) {
    const auto c = channel_ids.find(m.channel_id);
    if (c == channel_ids.end()) return;  // only in corrupt input: a channel the scan never defined
    w.write_message(c->second, m.sequence, m.log_time, m.publish_time, m.data, m.size, 0);
    ++res.messages;
  });
  w.write_metadata("recovery", {{"source", input},
                                {"bytes_discarded", std::to_string(r.file_size() - r.good_prefix_bytes())}});
  w.close();
  std::error_code ec;
  std::filesystem::rename(temp, res.output_path, ec);
  if (ec) throw McapError(temp + ": rename to " + res.output_path + " failed: " + ec.message());
  res.chunks = w.statistics().chunk_count;
  res.bytes_discarded = r.complete() ? 0 : r.file_size() - r.good_prefix_bytes();
  return res;
}

}  // namespace tandem::recorder
