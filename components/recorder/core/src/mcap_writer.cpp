// The MCAP writer: recording.md 2.8 (data section), 2.9 (summary), 5.2 (algorithm), 5.7
// (crash safety, full disk).
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <filesystem>
#include <mutex>
#include <thread>

#include "mcap_format.hpp"

namespace tandem::recorder {

using fmt::Out;

// A unit of work for the file's side, in the order the caller sealed it.
struct McapWriter::Job {
  enum Kind { Chunk, Metadata, Close } kind = Chunk;
  std::string bytes;  // Chunk: the uncompressed message records; Metadata: the whole record
  std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> index;  // Chunk: channel -> (log_time, offset)
  uint64_t chunk_start = 0, chunk_end = 0;
  std::string name;                   // Metadata: its name, for the MetadataIndex
  Statistics stats;                   // the file's statistics once this job is in it
  std::vector<SchemaInfo> schemas;    // Chunk: definitions first written in this chunk
  std::vector<ChannelInfo> channels;
};

// The file's side: everything that needs the file offset (chunk and index records, the
// summary) and the file itself. Run by the background thread when there is one, else inline.
struct FileSide {
  std::string path, active;
  const WriterOptions* options = nullptr;
  int fd = -1;
  bool failed = false;
  bool closed = false;
  bool finishing_after_failure = false;
  std::atomic<uint64_t> pos{0};
  uint64_t good_pos = 0;  // end of the last complete chunk group (or of the header)
  Statistics good_stats;  // the statistics of the file up to good_pos
  Statistics final_stats; // what the summary says (set by finish)
  std::map<uint16_t, SchemaInfo> schemas;    // definitions in the file so far, by id
  std::map<uint16_t, ChannelInfo> channels;
  std::string chunk_indexes;     // ChunkIndex records, serialised as they are produced
  std::string metadata_indexes;

  void write_out(const std::string& bytes);
  [[noreturn]] void fail_and_close(const std::string& why);
  void write_chunk(McapWriter::Job& job);
  void write_metadata(const McapWriter::Job& job);
  void finish(Statistics st, bool rename_after);
  void run(McapWriter::Job& job);
};

struct McapWriter::Impl {
  // The caller's side: definitions and the open chunk.
  bool closed = false;
  std::string records;
  std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> index;  // channel -> (log_time, offset)
  uint64_t chunk_start = UINT64_MAX, chunk_end = 0;
  int64_t chunk_oldest_mono = 0;
  std::vector<SchemaInfo> schemas;
  std::vector<ChannelInfo> channels;
  std::vector<bool> schema_written, channel_written;
  std::vector<SchemaInfo> new_schemas;  // written into the open chunk, not yet handed over
  std::vector<ChannelInfo> new_channels;

  FileSide file;

  // The queue to the background thread (empty and unused without one).
  std::mutex mu;
  std::condition_variable work_cv, room_cv;
  std::deque<Job> jobs;
  uint64_t queued_bytes = 0;  // of the queued jobs and the one being written
  bool busy = false, stop = false;
  std::exception_ptr error;   // the background thread's failure, rethrown to the caller once
  WriterQueueStats queue_stats;
  std::thread thread;

  void loop();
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
  FileSide& f = impl_->file;
  f.path = path_;
  f.active = active_path();
  f.options = &options_;
  f.fd = ::open(f.active.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (f.fd < 0) throw McapError(f.active + ": cannot create: " + std::strerror(errno));
  std::string b(reinterpret_cast<const char*>(fmt::kMagic), 8);
  Out o{b};
  const auto at = o.begin_record(fmt::kHeader);
  o.str("");  // profile: not ros2 (recording.md 3.1)
  o.str(options_.library);
  o.end_record(at);
  try {
    f.write_out(b);
  } catch (...) {
    ::close(f.fd);
    f.fd = -1;
    throw;
  }
  f.good_pos = f.pos;
  // Room for a full chunk, so the open chunk is not regrown after every hand-over.
  impl_->records.reserve(std::min<uint64_t>(options_.chunk_target_bytes, 64u << 20) + 4096);
  if (options_.writer_queue_bytes > 0) impl_->thread = std::thread([this] { impl_->loop(); });
}

McapWriter::~McapWriter() {
  try {
    if (!impl_->closed) close();
  } catch (...) {
  }
  if (impl_->thread.joinable()) {  // close() failed before it could stop the thread
    {
      std::lock_guard<std::mutex> l(impl_->mu);
      impl_->stop = true;
    }
    impl_->work_cv.notify_all();
    impl_->thread.join();
  }
  if (impl_->file.fd >= 0) ::close(impl_->file.fd);
}

uint64_t McapWriter::bytes_written() const { return impl_->file.pos; }

WriterQueueStats McapWriter::queue_stats() const {
  std::lock_guard<std::mutex> l(impl_->mu);
  return impl_->queue_stats;
}

void McapWriter::Impl::loop() {
  std::unique_lock<std::mutex> l(mu);
  while (true) {
    work_cv.wait(l, [&] { return stop || !jobs.empty(); });
    if (jobs.empty()) return;  // stop, with nothing left to write
    Job job = std::move(jobs.front());
    jobs.pop_front();
    busy = true;
    const uint64_t bytes = job.bytes.size();
    const bool last = job.kind == Job::Close;
    l.unlock();
    std::exception_ptr failed;
    try {
      file.run(job);
    } catch (...) {
      failed = std::current_exception();
    }
    l.lock();
    busy = false;
    queued_bytes -= bytes;
    if (failed) {
      // The file is closed (fail_and_close) or unusable: what is still queued is lost with the
      // open chunk, as it would be without a queue; the caller learns it at its next call.
      error = failed;
      for (const Job& j : jobs) queued_bytes -= j.bytes.size();
      jobs.clear();
    }
    room_cv.notify_all();
    if (last || failed) return;
  }
}

// Without a queue the job runs here; with one it is queued, waiting while the queue is full.
void McapWriter::submit(Job job) {
  Impl& m = *impl_;
  if (!m.thread.joinable()) {
    try {
      m.file.run(job);
    } catch (...) {
      after_failure();
      throw;
    }
    return;
  }
  std::unique_lock<std::mutex> l(m.mu);
  const uint64_t bytes = job.bytes.size();
  if (!m.error && m.queued_bytes > 0 && m.queued_bytes + bytes > options_.writer_queue_bytes) {
    ++m.queue_stats.waits;
    m.room_cv.wait(l, [&] { return m.error || m.queued_bytes == 0 || m.queued_bytes + bytes <= options_.writer_queue_bytes; });
  }
  if (m.error) {
    const std::exception_ptr e = m.error;
    l.unlock();
    after_failure();
    std::rethrow_exception(e);
  }
  m.queued_bytes += bytes;
  m.queue_stats.max_queued_bytes = std::max(m.queue_stats.max_queued_bytes, m.queued_bytes);
  m.jobs.push_back(std::move(job));
  l.unlock();
  m.work_cv.notify_one();
}

// The file side failed and closed the file as well as it could: the caller's view follows.
void McapWriter::after_failure() {
  Impl& m = *impl_;
  if (m.thread.joinable()) m.thread.join();  // it returned after the failure
  m.closed = true;
  m.records.clear();
  m.index.clear();
  stats_ = m.file.final_stats;
}

void McapWriter::sync() {
  Impl& m = *impl_;
  if (!m.thread.joinable()) return;
  std::unique_lock<std::mutex> l(m.mu);
  m.room_cv.wait(l, [&] { return m.error || (m.jobs.empty() && !m.busy); });
  if (m.error) {
    const std::exception_ptr e = m.error;
    l.unlock();
    after_failure();
    std::rethrow_exception(e);
  }
}

void FileSide::write_out(const std::string& bytes) {
  if (failed) throw McapError(active + ": an earlier write failed; the file is closed");
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const std::string why = std::strerror(errno);
      failed = true;
      if (finishing_after_failure) throw McapError(active + ": write failed: " + why);
      fail_and_close(why);
    }
    done += static_cast<std::size_t>(n);
    pos += static_cast<uint64_t>(n);
  }
}

// A write failed (typically ENOSPC): cut the file back to its last complete chunk group, try to
// finish it validly (the summary is small, and the cut freed the failed chunk's bytes), and
// report the cause. The open chunk and anything after it are lost, and say so.
void FileSide::fail_and_close(const std::string& why) {
  std::string outcome;
  final_stats = good_stats;  // the lost chunk's messages are not in the file
  if (::ftruncate(fd, static_cast<off_t>(good_pos)) == 0 && ::lseek(fd, static_cast<off_t>(good_pos), SEEK_SET) >= 0) {
    pos = good_pos;
    failed = false;
    finishing_after_failure = true;
    try {
      finish(good_stats, /*rename_after=*/true);
      outcome = "; the file was cut back to its last complete chunk and closed as " + path;
    } catch (const McapError& e) {
      outcome = std::string("; closing it failed too (") + e.what() + "); run `tandem record recover " + active + "`";
    }
  } else {
    outcome = "; run `tandem record recover " + active + "`";
  }
  failed = true;
  closed = true;
  throw McapError(active + ": write failed: " + why + outcome);
}

void FileSide::run(McapWriter::Job& job) {
  switch (job.kind) {
    case McapWriter::Job::Chunk: write_chunk(job); break;
    case McapWriter::Job::Metadata: write_metadata(job); break;
    case McapWriter::Job::Close: finish(job.stats, /*rename_after=*/true); break;
  }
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
  if (impl_->closed) throw McapError(path_ + ": write after close");
  flush();
  Job job;
  job.kind = Job::Metadata;
  Out o{job.bytes};
  const auto at = o.begin_record(fmt::kMetadata);
  o.str(name);
  o.map(values);
  o.end_record(at);
  job.name = name;
  ++stats_.metadata_count;
  job.stats = stats_;
  submit(std::move(job));
}

void FileSide::write_metadata(const McapWriter::Job& job) {
  const uint64_t offset = pos;
  write_out(job.bytes);
  good_pos = pos;
  good_stats = job.stats;
  Out mi{metadata_indexes};
  const auto at2 = mi.begin_record(fmt::kMetadataIndex);
  mi.u64(offset);
  mi.u64(job.bytes.size());
  mi.str(job.name);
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
      m.new_schemas.push_back(m.schemas[c.schema_id - 1]);
    }
    m.records += channel_record(c);
    m.channel_written[channel_id - 1] = true;
    m.new_channels.push_back(c);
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
  if (!impl_->closed && !impl_->index.empty() && now_mono_ns - impl_->chunk_oldest_mono >= options_.flush_interval_ns) flush();
}

void McapWriter::flush() {
  Impl& m = *impl_;
  if (m.closed) return;
  if (m.index.empty()) {
    m.records.clear();  // never an empty chunk
    return;
  }
  Job job;
  job.kind = Job::Chunk;
  job.bytes = std::move(m.records);
  job.index = std::move(m.index);
  job.chunk_start = m.chunk_start;
  job.chunk_end = m.chunk_end;
  job.schemas = std::move(m.new_schemas);
  job.channels = std::move(m.new_channels);
  ++stats_.chunk_count;
  job.stats = stats_;
  m.records = std::string();
  m.records.reserve(std::min<uint64_t>(options_.chunk_target_bytes, 64u << 20) + 4096);
  m.index.clear();
  m.new_schemas.clear();
  m.new_channels.clear();
  m.chunk_start = UINT64_MAX;
  m.chunk_end = 0;
  submit(std::move(job));
}

void FileSide::write_chunk(McapWriter::Job& job) {
  for (auto& s : job.schemas) schemas.emplace(s.id, std::move(s));
  for (auto& c : job.channels) channels.emplace(c.id, std::move(c));
  const std::string& records = job.bytes;
  const auto* raw = reinterpret_cast<const uint8_t*>(records.data());
  const uint32_t crc = crc32(raw, records.size());
  Compression used = options->compression;
  std::string stored;
  if (used != Compression::None) {
    stored = fmt::compress(used, options->zstd_level, records);
    if (stored.size() >= records.size()) used = Compression::None;  // as the reference writer does
  }
  const std::string& body = used == Compression::None ? records : stored;
  std::string b;
  Out o{b};
  const auto at = o.begin_record(fmt::kChunk);
  o.u64(job.chunk_start);
  o.u64(job.chunk_end);
  o.u64(records.size());
  o.u32(crc);
  o.str(to_string(used));
  o.u64(body.size());
  o.raw(body.data(), body.size());
  o.end_record(at);
  const uint64_t chunk_offset = pos;
  const uint64_t chunk_length = b.size();
  std::map<uint16_t, uint64_t> mi_offsets;
  for (const auto& [channel, entries] : job.index) {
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
  good_pos = pos;
  Out ci{chunk_indexes};
  const auto at3 = ci.begin_record(fmt::kChunkIndex);
  ci.u64(job.chunk_start);
  ci.u64(job.chunk_end);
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
  ci.u64(records.size());
  ci.end_record(at3);
  good_stats = job.stats;
}

void McapWriter::close() {
  Impl& m = *impl_;
  if (m.closed) return;
  flush();
  Job job;
  job.kind = Job::Close;
  job.stats = stats_;
  submit(std::move(job));
  sync();
  if (m.thread.joinable()) m.thread.join();  // it returns after the close
  m.closed = true;
  stats_ = m.file.final_stats;
}

void FileSide::finish(Statistics st, bool rename_after) {
  std::string b;
  Out o{b};
  {
    const auto at = o.begin_record(fmt::kDataEnd);
    o.u32(0);  // data-section CRC not computed (recording.md 5.3)
    o.end_record(at);
  }
  const uint64_t base = pos;
  const uint64_t summary_start = base + b.size();
  struct Group {
    uint8_t op;
    uint64_t start, length;
  };
  std::vector<Group> groups;
  auto group = [&](uint8_t op, const std::string& records) {
    if (records.empty()) return;
    groups.push_back({op, base + b.size(), records.size()});
    b += records;
  };
  std::string schema_records, channel_records;
  for (const auto& [id, s] : schemas) schema_records += schema_record(s);
  for (const auto& [id, c] : channels) channel_records += channel_record(c);
  st.schema_count = static_cast<uint16_t>(schemas.size());
  st.channel_count = static_cast<uint32_t>(channels.size());
  final_stats = st;
  const std::string statistics = statistics_record(st);
  group(fmt::kSchema, schema_records);
  group(fmt::kChannel, channel_records);  // before Statistics (recording.md 2.5)
  group(fmt::kStatistics, statistics);
  group(fmt::kChunkIndex, chunk_indexes);
  group(fmt::kMetadataIndex, metadata_indexes);
  const uint64_t summary_offset_start = base + b.size();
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
  const std::size_t crc_from = summary_start - base;
  const uint32_t crc = crc32(reinterpret_cast<const uint8_t*>(b.data()) + crc_from, b.size() - crc_from);
  o.u32(crc);
  o.raw(fmt::kMagic, 8);
  write_out(b);
  if (::fsync(fd) != 0) throw McapError(active + ": fsync failed: " + std::strerror(errno));
  ::close(fd);
  fd = -1;
  closed = true;
  if (rename_after) {
    std::error_code ec;
    std::filesystem::rename(active, path, ec);
    if (ec) throw McapError(active + ": rename to " + path + " failed: " + ec.message());
  }
}

}  // namespace tandem::recorder
