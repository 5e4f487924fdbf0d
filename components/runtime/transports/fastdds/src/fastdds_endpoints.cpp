// The Fast DDS backend's writers and readers (fastdds_endpoints.hpp): sample conversion through
// the generated registry, statuses from the listeners, and the raw-sample path (raw_capture.hpp).
#include "fastdds_endpoints.hpp"

#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "fastdds_qos.hpp"
#include "raw_capture.hpp"

namespace tandem::transport::fastdds_detail {

const char* rc_name(const ReturnCode_t& rc) {
  switch (rc()) {
    case ReturnCode_t::RETCODE_OK: return "OK";
    case ReturnCode_t::RETCODE_ERROR: return "ERROR";
    case ReturnCode_t::RETCODE_UNSUPPORTED: return "UNSUPPORTED";
    case ReturnCode_t::RETCODE_BAD_PARAMETER: return "BAD_PARAMETER";
    case ReturnCode_t::RETCODE_PRECONDITION_NOT_MET: return "PRECONDITION_NOT_MET";
    case ReturnCode_t::RETCODE_OUT_OF_RESOURCES: return "OUT_OF_RESOURCES";
    case ReturnCode_t::RETCODE_NOT_ENABLED: return "NOT_ENABLED";
    case ReturnCode_t::RETCODE_IMMUTABLE_POLICY: return "IMMUTABLE_POLICY";
    case ReturnCode_t::RETCODE_INCONSISTENT_POLICY: return "INCONSISTENT_POLICY";
    case ReturnCode_t::RETCODE_ALREADY_DELETED: return "ALREADY_DELETED";
    case ReturnCode_t::RETCODE_TIMEOUT: return "TIMEOUT";
    case ReturnCode_t::RETCODE_NO_DATA: return "NO_DATA";
    case ReturnCode_t::RETCODE_ILLEGAL_OPERATION: return "ILLEGAL_OPERATION";
    case ReturnCode_t::RETCODE_NOT_ALLOWED_BY_SECURITY: return "NOT_ALLOWED_BY_SECURITY";
  }
  return "unknown return code";
}

void FastWriter::write(const void* sample) {
  const std::string err = entry_->check_project(sample);
  if (!err.empty())
    throw TransportError("fastdds: topic '" + topic_ + "' (" + entry_->wire_name + "): sample not written: " + err);
  std::lock_guard<std::mutex> lock(mutex_);
  entry_->to_fast(sample, fast_sample_);
  const ReturnCode_t rc = entity_->write(fast_sample_, dds::HANDLE_NIL);
  if (rc != ReturnCode_t::RETCODE_OK)
    throw TransportError("fastdds: topic '" + topic_ + "' (" + entry_->wire_name + "): DataWriter::write failed: " +
                         rc_name(rc));
}

WriterStatus FastWriter::status() {
  WriterStatus s;
  s.matched_readers = listener_.matched.load();
  s.incompatible_qos_total = listener_.incompatible_total.load();
  s.deadline_missed_total = listener_.deadline_total.load();
  s.liveliness_lost_total = listener_.liveliness_lost_total.load();
  return s;
}

QosProfile FastWriter::qos_readback() {
  QosProfile p = from_writer_qos(entity_->get_qos(), profile_);
  p.partitions = group_->get_qos().partition().names();  // a publisher policy
  return p;
}

void FastWriter::assert_liveliness() {
  if (entity_->get_qos().liveliness().kind == dds::AUTOMATIC_LIVELINESS_QOS) return;  // Fast asserts it itself
  const ReturnCode_t rc = entity_->assert_liveliness();
  if (rc != ReturnCode_t::RETCODE_OK)
    throw TransportError("fastdds: topic '" + topic_ + "': assert_liveliness failed: " + rc_name(rc));
}

void FastReader::attach(dds::DataReader* r) {
  entity_ = r;
  infinite_lease_ = r->get_qos().liveliness().lease_duration.is_infinite();
}

std::size_t FastReader::take(const std::function<void(const void*)>& sink, std::size_t max_samples) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::size_t taken = 0;
  dds::SampleInfo info;
  // Payloads that do not decode are dropped inside take_next_sample and counted into this
  // reader's rejections (raw_capture.hpp, RawCapture::deserialize), also when a sink throws.
  struct CountDecodeFailures {
    std::atomic<int32_t>& total;
    int32_t n = 0;
    int32_t* previous = decode_failure_slot();
    explicit CountDecodeFailures(std::atomic<int32_t>& t) : total(t) { decode_failure_slot() = &n; }
    ~CountDecodeFailures() {
      decode_failure_slot() = previous;
      total += n;
    }
  } count_decode_failures(rejected_by_backend_);
  while (taken < max_samples) {
    const ReturnCode_t rc = entity_->take_next_sample(fast_sample_, &info);
    if (rc == ReturnCode_t::RETCODE_NO_DATA) break;
    if (rc != ReturnCode_t::RETCODE_OK)
      throw TransportError("fastdds: topic '" + topic_ + "': take_next_sample failed: " + rc_name(rc));
    if (!info.valid_data) continue;  // dispose / unregister notifications carry no sample
    entry_->from_fast(fast_sample_, project_sample_);
    // A remote writer (another vendor, a foreign tool) may put a sample on the wire that does
    // not fit the IDL; it is rejected and counted, never delivered.
    if (!entry_->check_project(project_sample_).empty()) {
      ++rejected_by_backend_;
      continue;
    }
    sink(project_sample_);
    ++taken;
  }
  return taken;
}

// The payload comes from the registered type's deserialize(), armed for this thread
// (raw_capture.hpp); the timestamps from SampleInfo.
std::size_t FastReader::take_raw(const std::function<void(const RawSample&)>& sink, std::size_t max_samples) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::size_t taken = 0;
  dds::SampleInfo info;
  struct Arm {
    std::vector<uint8_t>* previous;
    explicit Arm(std::vector<uint8_t>* slot) : previous(raw_capture_slot()) { raw_capture_slot() = slot; }
    ~Arm() { raw_capture_slot() = previous; }
  };
  while (taken < max_samples) {
    ReturnCode_t rc;
    {
      Arm arm(&raw_buffer_);
      raw_buffer_.clear();
      rc = entity_->take_next_sample(fast_sample_, &info);
    }
    if (rc == ReturnCode_t::RETCODE_NO_DATA) break;
    if (rc != ReturnCode_t::RETCODE_OK)
      throw TransportError("fastdds: topic '" + topic_ + "': take_next_sample failed: " + rc_name(rc));
    if (!info.valid_data) continue;
    // On the wire (UDP and SHM) Fast DDS pads a payload with zeros to a multiple of 4 bytes;
    // intraprocess delivery hands over the writer's payload as serialised, without that
    // padding. Padded here, every path gives the same bytes (the options byte stays 0).
    raw_buffer_.resize((raw_buffer_.size() + 3) & ~static_cast<std::size_t>(3), 0);
    RawSample r;
    r.data = raw_buffer_.data();
    r.size = raw_buffer_.size();
    r.source_timestamp_ns = info.source_timestamp.to_ns();
    r.reception_timestamp_ns = info.reception_timestamp.to_ns();
    ++taken;
    sink(r);
  }
  return taken;
}

ReaderStatus FastReader::status() {
  ReaderStatus s;
  s.matched_writers = listener_.matched.load();
  // Fast DDS tracks writer liveliness only for readers with a finite lease
  // (StatefulReader::matched_writer_add registers writers with the liveliness manager only
  // then); with an infinite requested lease it never reports a change, and every matched
  // writer counts as alive.
  s.alive_writers = infinite_lease_ ? s.matched_writers : listener_.alive.load();
  s.not_alive_writers_total = listener_.not_alive_total.load();
  s.incompatible_qos_total = listener_.incompatible_total.load();
  s.deadline_missed_total = listener_.deadline_total.load();
  s.samples_lost_total = listener_.lost_total.load();
  s.samples_rejected_total = listener_.rejected_total.load() + rejected_by_backend_.load();
  return s;
}

QosProfile FastReader::qos_readback() {
  QosProfile p = from_reader_qos(entity_->get_qos(), profile_);
  p.partitions = group_->get_qos().partition().names();  // a subscriber policy
  return p;
}

}  // namespace tandem::transport::fastdds_detail
