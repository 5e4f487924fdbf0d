// The raw-sample path of the Fast DDS backend (ErasedReader::take_raw).
//
// Fast DDS 2.9 has no public call that hands a reader's serialized payload to the application:
// DataReader::take_next_sample passes the SerializedPayload_t to the registered type's
// deserialize() on the calling thread. Every registered type is therefore a RawCapture of its
// fastddsgen PubSubType: while a take_raw on this thread has armed the capture slot, deserialize
// copies the payload (encapsulation header included, byte for byte) instead of decoding it;
// otherwise it is the generated deserialize, untouched. Deserialisations on Fast DDS's own
// threads (key computation) never see an armed slot.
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

template <class PubSubType>
class RawCapture final : public PubSubType {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    if (std::vector<uint8_t>* slot = raw_capture_slot()) {
      slot->assign(payload->data, payload->data + payload->length);
      return true;
    }
    return PubSubType::deserialize(payload, data);
  }
};

}  // namespace tandem::transport::fastdds_detail
