// The MCAP writer: recording.md 2.8 (data section), 2.9 (summary), 5.2 (algorithm), 5.7
// (crash safety, full disk).
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "mcap_format.hpp"

namespace tandem::recorder {

using fmt::Out;

struct McapWriter::Impl {
  int fd = -1;
  bool failed = false;
  bool closed = false;
  bool finishing_after_failure = false;
  uint64_t good_pos = 0;  // end of the last complete chunk group (or of the header)
  Statistics good_stats;  // the statistics of the file up to good_pos
  // open chunk
  std::string records;
  std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> index;  // channel -> (log_time, offset)
  uint64_t chunk_start = UINT64_MAX, chunk_end = 0;
  int64_t chunk_oldest_mono = 0;
  // definitions
  std::vector<SchemaInfo> schemas;
  std::vector<ChannelInfo> channels;
  std::vector<bool> schema_written, channel_written;
  // summary material
  std::string chunk_indexes;   // ChunkIndex records, serialised as they are produced
  std::string metadata_indexes;
};

namespace {

std::string schema_record(const SchemaInfo& s) {
  std::string b;
  Out o{b};
  const auto at = o.begin_record(fmt::kSchema);
  o.u16(s.id);
  o.str(s.name);
  o.str(s.encoding);
  o.str(s.data);
  o.end_record(at);
  return b;
}

std::string channel_record(const ChannelInfo& c) {
  std::string b;
  Out o{b};
  const auto at = o.begin_record(fmt::kChannel);
  o.u16(c.id);
  o.u16(c.schema_id);
  o.str(c.topic);
  o.str(c.message_encoding);
  o.map(c.metadata);
  o.end_record(at);
  return b;
}

/// The summary's Statistics record (no attachments).
std::string statistics_record(const Statistics& st) {
  std::string statistics;
  Out s{statistics};
  const auto at = s.begin_record(fmt::kStatistics);
  s.u64(st.message_count);
  s.u16(st.schema_count);
  s.u32(st.channel_count);
  s.u32(0);
  s.u32(st.metadata_count);
  s.u32(st.chunk_count);
  s.u64(st.message_count ? st.message_start_time : 0);
  s.u64(st.message_end_time);
  s.u32(static_cast<uint32_t>(st.channel_message_counts.size() * 10));
  for (const auto& [id, n] : st.channel_message_counts) {
    s.u16(id);
    s.u64(n);
  }
  s.end_record(at);
  return statistics;
}

}  // namespace

McapWriter::McapWriter(std::string path, WriterOptions options)
    : path_(std::move(path)), options_(std::move(options)), impl_(std::make_unique<Impl>()) {
  const std::string active = active_path();
  impl_->fd = ::open(active.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (impl_->fd < 0) throw McapError(active + ": cannot create: " + std::strerror(errno));
  std::string b(reinterpret_cast<const char*>(fmt::kMagic), 8);
  Out o{b};
  const auto at = o.begin_record(fmt::kHeader);
  o.str("");  // profile: not ros2 (recording.md 3.1)
  o.str(options_.library);
  o.end_record(at);
  try {
    write_out(b);
  } catch (...) {
    ::close(impl_->fd);
    impl_->fd = -1;
    throw;
  }
  impl_->good_pos = pos_;
}

McapWriter::~McapWriter() {
  if (impl_->fd < 0) return;
  try {
    if (!impl_->closed) close();
  } catch (...) {
  }
  if (impl_->fd >= 0) ::close(impl_->fd);
}

void McapWriter::write_out(const std::string& bytes) {
  if (impl_->failed) throw McapError(active_path() + ": an earlier write failed; the file is closed");
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(impl_->fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const std::string why = std::strerror(errno);
      impl_->failed = true;
      if (impl_->finishing_after_failure) throw McapError(active_path() + ": write failed: " + why);
      fail_and_close(why);
    }
    done += static_cast<std::size_t>(n);
    pos_ += static_cast<uint64_t>(n);
  }
}

// A write failed (typically ENOSPC): cut the file back to its last complete chunk group, try to
// finish it validly (the summary is small, and the cut freed the failed chunk's bytes), and
// report the cause. The open chunk and anything after it are lost, and say so.
void McapWriter::fail_and_close(const std::string& why) {
  const std::string active = active_path();
  std::string outcome;
  if (::ftruncate(impl_->fd, static_cast<off_t>(impl_->good_pos)) == 0 &&
      ::lseek(impl_->fd, static_cast<off_t>(impl_->good_pos), SEEK_SET) >= 0) {
    pos_ = impl_->good_pos;
    stats_ = impl_->good_stats;  // the lost chunk's messages are not in the file
    impl_->failed = false;
    impl_->records.clear();
    impl_->index.clear();
    impl_->finishing_after_failure = true;
    try {
      finish(/*rename_after=*/true);
      outcome = "; the file was cut back to its last complete chunk and closed as " + path_;
    } catch (const McapError& e) {
      outcome = std::string("; closing it failed too (") + e.what() + "); run `tandem record recover " + active + "`";
    }
  } else {
    outcome = "; run `tandem record recover " + active + "`";
  }
  impl_->failed = true;
  impl_->closed = true;
  throw McapError(active + ": write failed: " + why + outcome);
}

uint16_t McapWriter::add_schema(const std::string& name, const std::string& encoding, const std::string& data) {
  for (const auto& s : impl_->schemas)
    if (s.name == name && s.encoding == encoding && s.data == data) return s.id;
  if (impl_->schemas.size() >= 65535) throw McapError(path_ + ": more than 65535 schemas");
  SchemaInfo s{static_cast<uint16_t>(impl_->schemas.size() + 1), name, encoding, data};
  impl_->schemas.push_back(s);
  impl_->schema_written.push_back(false);
  return s.id;
}

uint16_t McapWriter::add_channel(uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                                 const StringMap& metadata) {
  if (schema_id > impl_->schemas.size()) throw McapError(path_ + ": channel '" + topic + "' names unknown schema id " + std::to_string(schema_id));
  if (impl_->channels.size() >= 65535) throw McapError(path_ + ": more than 65535 channels");
  ChannelInfo c{static_cast<uint16_t>(impl_->channels.size() + 1), schema_id, topic, message_encoding, metadata};
  impl_->channels.push_back(c);
  impl_->channel_written.push_back(false);
  return c.id;
}

void McapWriter::write_metadata(const std::string& name, const StringMap& values) {
  flush();
  std::string b;
  Out o{b};
  const auto at = o.begin_record(fmt::kMetadata);
  o.str(name);
  o.map(values);
  o.end_record(at);
  const uint64_t offset = pos_;
  write_out(b);
  impl_->good_pos = pos_;
  ++stats_.metadata_count;
  impl_->good_stats = stats_;
  Out mi{impl_->metadata_indexes};
  const auto at2 = mi.begin_record(fmt::kMetadataIndex);
  mi.u64(offset);
  mi.u64(b.size());
  mi.str(name);
  mi.end_record(at2);
}

void McapWriter::write_message(uint16_t channel_id, uint32_t sequence, uint64_t log_time_ns, uint64_t publish_time_ns,
                               const uint8_t* data, std::size_t size, int64_t now_mono_ns) {
  if (impl_->closed) throw McapError(path_ + ": write after close");
  if (channel_id == 0 || channel_id > impl_->channels.size())
    throw McapError(path_ + ": message on unknown channel id " + std::to_string(channel_id));
  Impl& m = *impl_;
  // Definitions go into the chunk of the channel's first message, so a streaming reader of a
  // truncated file finds them before use (recording.md 2.8 rule 3).
  if (!m.channel_written[channel_id - 1]) {
    const ChannelInfo& c = m.channels[channel_id - 1];
    if (c.schema_id != 0 && !m.schema_written[c.schema_id - 1]) {
      m.records += schema_record(m.schemas[c.schema_id - 1]);
      m.schema_written[c.schema_id - 1] = true;
    }
    m.records += channel_record(c);
    m.channel_written[channel_id - 1] = true;
  }
  if (m.index.empty() && m.chunk_start == UINT64_MAX) m.chunk_oldest_mono = now_mono_ns;
  m.index[channel_id].emplace_back(log_time_ns, m.records.size());
  Out o{m.records};
  o.u8(fmt::kMessage);
  o.u64(22 + size);
  o.u16(channel_id);
  o.u32(sequence);
  o.u64(log_time_ns);
  o.u64(publish_time_ns);
  o.raw(data, size);
  m.chunk_start = std::min(m.chunk_start, log_time_ns);
  m.chunk_end = std::max(m.chunk_end, log_time_ns);
  ++stats_.message_count;
  ++stats_.channel_message_counts[channel_id];
  if (stats_.message_count == 1 || log_time_ns < stats_.message_start_time) stats_.message_start_time = log_time_ns;
  stats_.message_end_time = std::max(stats_.message_end_time, log_time_ns);
  if (m.records.size() >= options_.chunk_target_bytes ||
      now_mono_ns - m.chunk_oldest_mono >= options_.flush_interval_ns)
    flush();
}

void McapWriter::flush_if_due(int64_t now_mono_ns) {
  if (!impl_->index.empty() && now_mono_ns - impl_->chunk_oldest_mono >= options_.flush_interval_ns) flush();
}

void McapWriter::flush() {
  Impl& m = *impl_;
  if (m.index.empty()) {
    m.records.clear();  // never an empty chunk
    return;
  }
  const auto* raw = reinterpret_cast<const uint8_t*>(m.records.data());
  const uint32_t crc = crc32(raw, m.records.size());
  Compression used = options_.compression;
  std::string stored;
  if (used != Compression::None) {
    stored = fmt::compress(used, options_.zstd_level, m.records);
    if (stored.size() >= m.records.size()) used = Compression::None;  // as the reference writer does
  }
  const std::string& body = used == Compression::None ? m.records : stored;
  std::string b;
  Out o{b};
  const auto at = o.begin_record(fmt::kChunk);
  o.u64(m.chunk_start);
  o.u64(m.chunk_end);
  o.u64(m.records.size());
  o.u32(crc);
  o.str(to_string(used));
  o.u64(body.size());
  o.raw(body.data(), body.size());
  o.end_record(at);
  const uint64_t chunk_offset = pos_;
  const uint64_t chunk_length = b.size();
  std::map<uint16_t, uint64_t> mi_offsets;
  for (const auto& [channel, entries] : m.index) {
    mi_offsets[channel] = chunk_offset + b.size();
    const auto at2 = o.begin_record(fmt::kMessageIndex);
    o.u16(channel);
    o.u32(static_cast<uint32_t>(entries.size() * 16));
    for (const auto& [t, off] : entries) {
      o.u64(t);
      o.u64(off);
    }
    o.end_record(at2);
  }
  const uint64_t mi_length = b.size() - chunk_length;
  write_out(b);  // one write(2) per chunk group; nothing is buffered in user space after this
  m.good_pos = pos_;
  Out ci{m.chunk_indexes};
  const auto at3 = ci.begin_record(fmt::kChunkIndex);
  ci.u64(m.chunk_start);
  ci.u64(m.chunk_end);
  ci.u64(chunk_offset);
  ci.u64(chunk_length);
  ci.u32(static_cast<uint32_t>(mi_offsets.size() * 10));
  for (const auto& [channel, off] : mi_offsets) {
    ci.u16(channel);
    ci.u64(off);
  }
  ci.u64(mi_length);
  ci.str(to_string(used));
  ci.u64(body.size());
  ci.u64(m.records.size());
  ci.end_record(at3);
  ++stats_.chunk_count;
  m.good_stats = stats_;
  m.records.clear();
  m.index.clear();
  m.chunk_start = UINT64_MAX;
  m.chunk_end = 0;
}

void McapWriter::close() {
  if (impl_->closed) return;
  flush();
  finish(/*rename_after=*/true);
}

void McapWriter::finish(bool rename_after) {
  Impl& m = *impl_;
  std::string b;
  Out o{b};
  {
    const auto at = o.begin_record(fmt::kDataEnd);
    o.u32(0);  // data-section CRC not computed (recording.md 5.3)
    o.end_record(at);
  }
  const uint64_t summary_start = pos_ + b.size();
  struct Group {
    uint8_t op;
    uint64_t start, length;
  };
  std::vector<Group> groups;
  auto group = [&](uint8_t op, const std::string& records) {
    if (records.empty()) return;
    groups.push_back({op, pos_ + b.size(), records.size()});
    b += records;
  };
  std::string schemas, channels;
  uint16_t schema_count = 0;
  for (std::size_t i = 0; i < m.schemas.size(); ++i)
    if (m.schema_written[i]) {
      schemas += schema_record(m.schemas[i]);
      ++schema_count;
    }
  uint32_t channel_count = 0;
  for (std::size_t i = 0; i < m.channels.size(); ++i)
    if (m.channel_written[i]) {
      channels += channel_record(m.channels[i]);
      ++channel_count;
    }
  stats_.schema_count = schema_count;
  stats_.channel_count = channel_count;
  const std::string statistics = statistics_record(stats_);
  group(fmt::kSchema, schemas);
  group(fmt::kChannel, channels);  // before Statistics (recording.md 2.5)
  group(fmt::kStatistics, statistics);
  group(fmt::kChunkIndex, m.chunk_indexes);
  group(fmt::kMetadataIndex, m.metadata_indexes);
  const uint64_t summary_offset_start = pos_ + b.size();
  for (const auto& g : groups) {
    const auto at = o.begin_record(fmt::kSummaryOffset);
    o.u8(g.op);
    o.u64(g.start);
    o.u64(g.length);
    o.end_record(at);
  }
  o.u8(fmt::kFooter);
  o.u64(20);
  o.u64(summary_start);
  o.u64(summary_offset_start);
  const std::size_t crc_from = summary_start - pos_;
  const uint32_t crc = crc32(reinterpret_cast<const uint8_t*>(b.data()) + crc_from, b.size() - crc_from);
  o.u32(crc);
  o.raw(fmt::kMagic, 8);
  write_out(b);
  if (::fsync(impl_->fd) != 0) throw McapError(active_path() + ": fsync failed: " + std::strerror(errno));
  ::close(impl_->fd);
  impl_->fd = -1;
  impl_->closed = true;
  if (rename_after) {
    std::error_code ec;
    std::filesystem::rename(active_path(), path_, ec);
    if (ec) throw McapError(active_path() + ": rename to " + path_ + " failed: " + ec.message());
  }
}

}  // namespace tandem::recorder
