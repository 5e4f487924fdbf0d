// The MCAP core of the recorder (specs/recording.md): a chunked, indexed MCAP writer, a reader
// that streams or uses the summary, and `recover` for files that lost their end.
//
// Middleware-free and clock-free: it knows bytes, schemas, channels and messages, never DDS.
// The caller passes every timestamp, including the monotonic "now" that decides when an open
// chunk is old enough to be flushed (so at most flush_interval of data is lost on a hard kill).
//
// Layout written (recording.md 2.8, 2.9): Magic, Header(profile ""), Metadata..., then chunks,
// each followed by one MessageIndex per channel in it; a channel's Schema and Channel records
// go into the chunk of its first message; at close Metadata..., DataEnd, the summary (Schema,
// Channel, Statistics, ChunkIndex, MetadataIndex groups), one SummaryOffset per group, Footer
// with the summary CRC, Magic. The file is written as `<path>.active` and renamed to `<path>`
// by close().
//
// Threads (WriterOptions::writer_queue_bytes): the caller's thread always builds the open chunk
// (message records, index, times) and decides when it is sealed, by size or by the age the
// caller's clock gives. With a queue, a sealed chunk, a Metadata record and the close go to a
// background thread that computes the CRC, compresses, writes and builds the summary, in the
// order they were sealed; so the file is byte for byte the one the caller's thread would write.
// The queue holds at most writer_queue_bytes of sealed records: beyond that the caller waits
// (nothing is dropped). A write error there surfaces at the caller's next call, or at close().
#pragma once
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace tandem::recorder {

/// A file that cannot be written or read; the message names the file and the byte offset.
class McapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Compression { None, Lz4, Zstd };
const char* to_string(Compression c);  // "", "lz4", "zstd" (the MCAP names)
/// "none" | "lz4" | "zstd" -> Compression; nullopt otherwise.
std::optional<Compression> parse_compression(std::string_view text);

using StringMap = std::map<std::string, std::string>;

struct WriterOptions {
  Compression compression = Compression::Zstd;
  int zstd_level = 1;
  uint64_t chunk_target_bytes = 1u << 20;     // flush when the open chunk holds this much
  int64_t flush_interval_ns = 1'000'000'000;  // ... or when its oldest message is this old
  std::string library = "tandem-recorder/0.1";
  /// [bytes] 0: the caller's thread compresses and writes each sealed chunk. Above 0: a
  /// background thread does, and the caller waits while this much is queued (never drops).
  uint64_t writer_queue_bytes = 0;
};

/// What a background writer did so far (all zero without one).
struct WriterQueueStats {
  uint64_t waits = 0;             // times the caller waited for room in the queue
  uint64_t max_queued_bytes = 0;  // most bytes queued (sealed, not yet written) at once
};

struct SchemaInfo {
  uint16_t id = 0;
  std::string name, encoding, data;
};

struct ChannelInfo {
  uint16_t id = 0;
  uint16_t schema_id = 0;
  std::string topic, message_encoding;
  StringMap metadata;
};

struct Statistics {
  uint64_t message_count = 0;
  uint16_t schema_count = 0;
  uint32_t channel_count = 0, attachment_count = 0, metadata_count = 0, chunk_count = 0;
  uint64_t message_start_time = 0, message_end_time = 0;
  std::map<uint16_t, uint64_t> channel_message_counts;
};

class McapWriter {
 public:
  /// Creates `<path>.active` (it must not exist: O_EXCL) and writes Magic and Header (on the
  /// caller's thread, so a file that cannot be made fails here).
  McapWriter(std::string path, WriterOptions options = {});
  /// Closes the file if close() was not called; never throws (an error is then lost, so call close()).
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  uint16_t add_schema(const std::string& name, const std::string& encoding, const std::string& data);
  uint16_t add_channel(uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                       const StringMap& metadata);
  /// A Metadata record in the data section (the open chunk is flushed first).
  void write_metadata(const std::string& name, const StringMap& values);
  /// Appends one message to the open chunk; flushes it when it is full or older than
  /// flush_interval (measured with `now_mono_ns`, the caller's monotonic clock).
  void write_message(uint16_t channel_id, uint32_t sequence, uint64_t log_time_ns, uint64_t publish_time_ns,
                     const uint8_t* data, std::size_t size, int64_t now_mono_ns);
  /// Flushes the open chunk if its oldest message is older than flush_interval (for quiet times).
  void flush_if_due(int64_t now_mono_ns);
  /// Seals the open chunk now (and, without a queue, writes it).
  void flush();
  /// Returns once everything sealed so far is in the file (at once without a queue); throws
  /// McapError if a queued write failed.
  void sync();
  /// Writes the summary and the footer, syncs, renames `<path>.active` to `<path>`.
  /// After a write error (e.g. a full disk) the file is cut back to its last complete chunk,
  /// closed validly if the space allows, and McapError is thrown naming the cause.
  void close();

  /// The messages, chunks and metadata given so far (sealed or open); after close(), the file's.
  const Statistics& statistics() const { return stats_; }
  /// Bytes in the file so far (with a queue: written by the background thread).
  uint64_t bytes_written() const;
  WriterQueueStats queue_stats() const;
  const std::string& path() const { return path_; }
  std::string active_path() const { return path_ + ".active"; }

 private:
  friend struct FileSide;
  struct Impl;
  struct Job;
  void submit(Job job);
  void after_failure();
  std::string path_;
  WriterOptions options_;
  std::unique_ptr<Impl> impl_;
  Statistics stats_;
};

/// One message as read back; `data` points into the reader's buffers and is valid during the callback.
struct MessageView {
  uint16_t channel_id = 0;
  uint32_t sequence = 0;
  uint64_t log_time = 0, publish_time = 0;
  const uint8_t* data = nullptr;
  std::size_t size = 0;
};

struct ChunkInfo {
  uint64_t offset = 0, length = 0;
  uint64_t message_start_time = 0, message_end_time = 0;
  std::string compression;
  uint64_t compressed_size = 0, uncompressed_size = 0;
};

struct MetadataRecord {
  std::string name;
  StringMap values;
};

/// Reads a whole file into memory and parses it. Throws McapError naming the file and the
/// offset for anything that is not a well-formed MCAP file: foreign files, bad magic, records
/// that run past the end, bad CRCs, undecompressable chunks, a summary that disagrees with the
/// data.
class McapReader {
 public:
  /// Requires a complete file (Footer + trailing magic, summary with a valid CRC) unless
  /// `allow_truncated`, in which case it stops quietly at the first incomplete record.
  static McapReader open(const std::string& path, bool allow_truncated = false);

  const std::string& path() const { return path_; }
  const std::string& profile() const { return profile_; }
  const std::string& library() const { return library_; }
  /// true when the file ended with a valid Footer and summary.
  bool complete() const { return complete_; }
  const std::map<uint16_t, SchemaInfo>& schemas() const { return schemas_; }
  const std::map<uint16_t, ChannelInfo>& channels() const { return channels_; }
  const std::vector<ChunkInfo>& chunks() const { return chunks_; }
  const std::vector<MetadataRecord>& metadata() const { return metadata_; }
  /// The summary's Statistics (complete files) or the counts of the data scan (truncated ones).
  const Statistics& statistics() const { return stats_; }
  /// Bytes after the last complete chunk group (truncated files): what recover discards.
  uint64_t good_prefix_bytes() const { return good_prefix_; }
  uint64_t file_size() const { return bytes_.size(); }

  /// Every message in file order (chunks decompressed and CRC-checked).
  void for_each_message(const std::function<void(const MessageView&)>& f) const;

 private:
  void scan_data(bool allow_truncated);
  void read_summary(uint64_t summary_start, uint64_t summary_offset_start, uint32_t summary_crc);
  std::string path_;
  std::vector<uint8_t> bytes_;
  std::string profile_, library_;
  bool complete_ = false;
  std::map<uint16_t, SchemaInfo> schemas_;
  std::map<uint16_t, ChannelInfo> channels_;
  std::vector<ChunkInfo> chunks_;
  std::vector<MetadataRecord> metadata_;
  Statistics stats_;
  uint64_t good_prefix_ = 0;
  uint64_t data_end_ = 0;  // offset where the data scan stopped
};

struct RecoverResult {
  std::string output_path;
  uint64_t messages = 0, chunks = 0;
  uint64_t bytes_discarded = 0;  // bytes of the input after its last complete chunk group
};

/// Salvages every message of every complete chunk of `input` (typically `<name>.mcap.active`
/// left by a killed recorder) into a new valid file at `output` (default: `input` without
/// `.active`, or `<input>.recovered.mcap`). Throws McapError if the input is not MCAP at all.
RecoverResult recover(const std::string& input, const std::string& output = {});

/// CRC-32 (ISO-HDLC / zlib), as MCAP uses it.
uint32_t crc32(const uint8_t* data, std::size_t size, uint32_t crc = 0);

}  // namespace tandem::recorder
