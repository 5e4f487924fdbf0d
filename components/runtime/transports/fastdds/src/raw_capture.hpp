// The raw-sample path of the Fast DDS backend (ErasedReader::take_raw), and the count of
// payloads that do not decode (ErasedReader::take).
//
// Fast DDS 2.9 has no public call that hands a reader's serialized payload to the application:
// DataReader::take_next_sample passes the SerializedPayload_t to the registered type's
// deserialize() on the calling thread. Every registered type is therefore a RawCapture of its
// fastddsgen PubSubType: while a take_raw on this thread has armed the capture slot, deserialize
// copies the payload (encapsulation header included, byte for byte) instead of decoding it;
// otherwise it is the generated deserialize. Deserialisations on Fast DDS's own threads (key
// computation) never see an armed slot.
//
// A payload the generated deserialize cannot read (a remote writer outside any type support:
// cut short, an unknown encapsulation id, a sequence longer than the bytes left) is refused
// here: fastddsgen's deserialize returns false only for NotEnoughMemoryException and lets every
// other exception escape (an unknown encapsulation id throws BadParamException from
// Cdr::read_encapsulation), which would unwind through take_next_sample into the component.
// Every refusal returns false, which makes Fast DDS drop the sample (DataReaderImpl removes a
// change that does not deserialize and takes the next one), and is counted in the failure slot
// that FastReader::take arms for its thread, so the reader reports it (samples_rejected_total).
#pragma once
#include <cstdint>
#include <vector>

#include <fastdds/rtps/common/SerializedPayload.h>

namespace tandem::transport::fastdds_detail {

/// The capture slot of the current thread; non-null only inside FastReader::take_raw.
inline std::vector<uint8_t>*& raw_capture_slot() {
  thread_local std::vector<uint8_t>* slot = nullptr;
  return slot;
}

/// The undecodable-payload counter of the current thread; non-null only inside FastReader::take.
inline int32_t*& decode_failure_slot() {
  thread_local int32_t* slot = nullptr;
  return slot;
}

template <class PubSubType>
class RawCapture final : public PubSubType {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    if (std::vector<uint8_t>* slot = raw_capture_slot()) {
      slot->assign(payload->data, payload->data + payload->length);
      return true;
    }
    bool ok = false;
    try {
      ok = PubSubType::deserialize(payload, data);
    } catch (...) {  // fastcdr's BadParamException and the rest: the payload is not a sample of the type
      ok = false;
    }
    if (!ok)
      if (int32_t* failures = decode_failure_slot()) ++*failures;
    return ok;
  }
};

}  // namespace tandem::transport::fastdds_detail
