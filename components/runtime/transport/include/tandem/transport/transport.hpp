// The middleware-free transport API: participants, writers and readers of the project's own
// message structs (tandem/msg/messages.hpp). Components and executors see only this header;
// vendor headers and vendor facts live inside the backends (components/runtime/transports/).
// Which backends a binary holds, and how one is chosen at run time (--dds / TANDEM_DDS), is
// tandem/transport/vendor.hpp.
//
// Lifetimes: writers and readers must be destroyed before the participant that made them.
// Threading: write() and take() may be called from any one thread per entity; the
// participant's Notifier is signalled from vendor threads.
#pragma once
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstring>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "tandem/transport/qos.hpp"
#include "tandem/transport/security.hpp"
#include "tandem/transport/xcdr1.hpp"

namespace tandem::transport {

class TransportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The backend a participant belongs to; its enumerators, names and the selection functions are
/// in tandem/transport/vendor.hpp.
enum class Vendor : int;

/// Where the participant's traffic may go. The default pins everything to loopback: out of the
/// box, DDS implementations multicast on every interface (dds-runtime.md, Network hygiene).
/// Only a deployment that names real hosts sets another interface and its peers.
/// A deployment's host (deploy/README.md) sets interface_address to the host's address, peers
/// to its own and its peers' addresses, and multicast_on_interface to false: discovery then
/// goes only by unicast to the peers, and no multicast leaves the host.
struct NetworkConfig {
  std::string interface_address = "127.0.0.1";
  std::vector<std::string> peers = {"127.0.0.1"};  // unicast discovery peers
  /// Participant discovery may also multicast, on the pinned interface only (loopback
  /// included); each backend configures its vendor to do so. False: unicast to `peers` alone.
  bool multicast_on_interface = true;
  /// Same-host shared memory: a backend whose vendor has a shared-memory path between the
  /// processes of one machine may use it beside the pinned interface (and deliver a
  /// process's own samples in-process); it never leaves the machine, so the pinning holds. A deployment that names
  /// hosts turns it off, so that its processes talk through their interfaces (a test's
  /// namespaces share /dev/shm), as does TANDEM_SHARED_MEMORY=off (the benchmark's control).
  bool same_host_shared_memory = true;
  /// A shared-memory daemon runs on this machine for the run (iceoryx's RouDi, which tandem
  /// launch starts or finds): a backend whose shared memory needs one
  /// (VendorCapabilities::shared_memory_needs_roudi) may use it, together with
  /// same_host_shared_memory. A lone `tandem run` has none.
  bool shared_memory_daemon = false;
};

struct ParticipantOptions {
  Vendor vendor{};  // Vendor{} is the in-process backend (vendor.hpp)
  uint32_t domain_id = 0;
  std::string name = "tandem";  // participant / entity name, shown in vendor tools
  NetworkConfig network;
  /// DDS Security: when set, the participant authenticates with this identity, is access
  /// controlled by its permissions and protects traffic as the governance says (builtin
  /// PKI-DH, Permissions, AES-GCM-GMAC plugins). Unset: an unsecured participant. The local
  /// backend has no network and refuses it.
  std::optional<IdentityFiles> security;
  /// Write batching: a backend that can batch holds a writer's samples
  /// and sends them together at flush_writes(), which the lock-step executor calls once per
  /// round of steps; every wait on the participant's Notifier flushes first, so nothing waits
  /// on a sample still held. Backends that cannot batch ignore it. The same samples arrive in
  /// the same order either way: only the packets differ.
  bool batch_writes = false;
};

struct TopicSpec {
  std::string name;       // e.g. "tandem/vehicle_state" (from idl/topics.json)
  std::string type_name;  // e.g. "tandem::msg::VehicleState"
  /// Another convention's name for the same payload (a ROS 2 bridge's type names of the
  /// generated tandem_msgs package): set, the topic's DDS type is announced under this
  /// name and is keyless; samples are still type_name's structs, and their CDR is the same
  /// (keys do not change the data of a @final struct). Each vendor backend holds the foreign
  /// types it knows (tandem/ros2/ros2_types.hpp); the local backend, which has no network, none.
  std::string foreign_type_name;
  /// The type name on the wire: foreign_type_name if set, else type_name.
  const std::string& wire_type_name() const { return foreign_type_name.empty() ? type_name : foreign_type_name; }
};

struct WriterStatus {
  int32_t matched_readers = 0;
  int32_t incompatible_qos_total = 0;
  int32_t deadline_missed_total = 0;
  int32_t liveliness_lost_total = 0;
};

struct ReaderStatus {
  int32_t matched_writers = 0;
  int32_t alive_writers = 0;             // liveliness: writers currently alive
  int32_t not_alive_writers_total = 0;   // liveliness: writers that went not-alive, cumulative
  int32_t incompatible_qos_total = 0;
  int32_t deadline_missed_total = 0;
  int32_t samples_lost_total = 0;
  int32_t samples_rejected_total = 0;
};

/// Signalled whenever one of the participant's readers gets data or a status change, so an
/// executor can wait on one condition for all its inputs. Spurious wake-ups are allowed.
class Notifier {
 public:
  void notify() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++generation_;
    }
    cv_.notify_all();
  }
  uint64_t generation() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return generation_;
  }
  /// Waits until the generation differs from `seen` or the timeout passes; returns the
  /// current generation. Runs the before-wait hook first (a batching participant's flush).
  uint64_t wait_for(uint64_t seen, std::chrono::nanoseconds timeout) {
    if (before_wait_) before_wait_();
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait_for(lock, timeout, [&] { return generation_ != seen; });
    return generation_;
  }
  /// Set once by the participant that owns the Notifier, before any wait.
  void set_before_wait(std::function<void()> hook) { before_wait_ = std::move(hook); }

 private:
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  uint64_t generation_ = 0;
  std::function<void()> before_wait_;
};

/// Copy and destroy operations of one message type, for backends that hold samples
/// without serialising them (local). Vendor backends find their converters by type name.
struct TypeOps {
  std::string type_name;
  void* (*clone)(const void*);
  void (*destroy)(void*);
  /// The instance key: the bytes of the @key fields in IDL order, packed little end first into
  /// an integer (0 for unkeyed types). of<T>() refuses a type whose key fields exceed 8 bytes.
  uint64_t (*key)(const void*);
  /// Copy-assigns the sample at src onto the one at dst (a backend reusing a sample's storage).
  void (*assign)(void* dst, const void* src);
  /// The sample's wire payload (XCDR1, encapsulation header included; tandem/transport/xcdr1.hpp),
  /// for backends that never serialise (local) when a reader asks for raw samples.
  void (*to_cdr)(const void*, std::vector<uint8_t>&);

  template <class T>
  static TypeOps of() {
    static const std::size_t key_bytes = [] {
      std::size_t n = 0;
      const T probe{};
      T::visit(probe, [&](const auto& info, const auto& field) {
        using F = std::decay_t<decltype(field)>;
        if constexpr (std::is_arithmetic_v<F>) {
          if (info.key) n += sizeof(F);
        }
      });
      return n;
    }();
    if (key_bytes > sizeof(uint64_t)) {
      throw TransportError(std::string("type ") + T::kTypeName + ": its @key fields take " +
                           std::to_string(key_bytes) + " bytes; the transport packs keys into 8");
    }
    return TypeOps{T::kTypeName, [](const void* p) -> void* { return new T(*static_cast<const T*>(p)); },
                   [](void* p) { delete static_cast<T*>(p); },
                   [](const void* p) {
                     uint64_t k = 0;
                     std::size_t at = 0;
                     T::visit(*static_cast<const T*>(p), [&](const auto& info, const auto& field) {
                       using F = std::decay_t<decltype(field)>;
                       if constexpr (std::is_arithmetic_v<F>) {
                         if (info.key) {
                           uint64_t bits = 0;
                           std::memcpy(&bits, &field, sizeof(F));
                           k |= bits << (8 * at);
                           at += sizeof(F);
                         }
                       }
                     });
                     return k;
                   },
                   [](void* dst, const void* src) { *static_cast<T*>(dst) = *static_cast<const T*>(src); },
                   [](const void* p, std::vector<uint8_t>& out) { xcdr1::encode(*static_cast<const T*>(p), out); }};
  }
};

class ErasedWriter {
 public:
  virtual ~ErasedWriter() = default;
  /// Publishes one sample (a pointer to the project struct named by the topic's type).
  /// Throws TransportError if the vendor refuses it (e.g. a sequence over its bound).
  virtual void write(const void* sample) = 0;
  virtual WriterStatus status() = 0;
  /// The QoS of the vendor's created entity, read back through the vendor's own API.
  virtual QosProfile qos_readback() = 0;
  virtual void assert_liveliness() = 0;
};

/// One sample as serialized bytes: the 4-byte encapsulation header and the CDR body, exactly
/// as the vendor received them (local transport: as xcdr1::encode produces them, the same
/// bytes), with its timestamps. `data` is valid only during the sink call.
struct RawSample {
  const uint8_t* data = nullptr;
  std::size_t size = 0;
  int64_t source_timestamp_ns = -1;  // [ns, Unix epoch] the writer's source timestamp; -1 = unknown
  int64_t reception_timestamp_ns = 0;  // [ns, Unix epoch] when the backend received it, or, for
                                       // a backend whose vendor does not say, realtime_ns() at take
};

class ErasedReader {
 public:
  virtual ~ErasedReader() = default;
  /// Takes up to `max_samples` valid data samples, oldest first per instance, and passes each
  /// to `sink` as a pointer to the project struct. Returns how many were taken.
  virtual std::size_t take(const std::function<void(const void*)>& sink, std::size_t max_samples) = 0;
  /// As take(), but hands over each sample's serialized payload untouched (for recorders).
  /// A reader is used either with take() or with take_raw(), not both.
  virtual std::size_t take_raw(const std::function<void(const RawSample&)>& sink, std::size_t max_samples) = 0;
  virtual ReaderStatus status() = 0;
  virtual QosProfile qos_readback() = 0;
};

template <class T>
class Writer {
 public:
  Writer() = default;
  explicit Writer(std::unique_ptr<ErasedWriter> w) : impl_(std::move(w)) {}
  void write(const T& sample) { impl_->write(&sample); }
  WriterStatus status() { return impl_->status(); }
  QosProfile qos_readback() { return impl_->qos_readback(); }
  void assert_liveliness() { impl_->assert_liveliness(); }
  explicit operator bool() const { return static_cast<bool>(impl_); }

 private:
  std::unique_ptr<ErasedWriter> impl_;
};

template <class T>
class Reader {
 public:
  Reader() = default;
  explicit Reader(std::unique_ptr<ErasedReader> r) : impl_(std::move(r)) {}
  /// Takes every available sample.
  std::vector<T> take(std::size_t max_samples = SIZE_MAX) {
    std::vector<T> out;
    impl_->take([&](const void* p) { out.push_back(*static_cast<const T*>(p)); }, max_samples);
    return out;
  }
  /// Takes samples into a callback without copying into a vector.
  std::size_t take_each(const std::function<void(const T&)>& sink, std::size_t max_samples = SIZE_MAX) {
    return impl_->take([&](const void* p) { sink(*static_cast<const T*>(p)); }, max_samples);
  }
  /// Takes samples as their wire payloads (see ErasedReader::take_raw).
  std::size_t take_raw(const std::function<void(const RawSample&)>& sink, std::size_t max_samples = SIZE_MAX) {
    return impl_->take_raw(sink, max_samples);
  }
  ReaderStatus status() { return impl_->status(); }
  QosProfile qos_readback() { return impl_->qos_readback(); }
  explicit operator bool() const { return static_cast<bool>(impl_); }

 private:
  std::unique_ptr<ErasedReader> impl_;
};

class Participant {
 public:
  virtual ~Participant() = default;
  virtual Vendor vendor() const = 0;
  virtual uint32_t domain_id() const = 0;
  /// Signalled on data and status changes of every reader of this participant.
  virtual Notifier& notifier() = 0;

  virtual std::unique_ptr<ErasedWriter> create_writer_erased(const TopicSpec& topic, const TypeOps& ops,
                                                             const QosProfile& qos) = 0;
  virtual std::unique_ptr<ErasedReader> create_reader_erased(const TopicSpec& topic, const TypeOps& ops,
                                                             const QosProfile& qos) = 0;
  /// The end of a step: sends what this participant's writers hold back under
  /// ParticipantOptions::batch_writes (nothing to do without it, or on a backend that cannot batch).
  virtual void flush_writes() {}

  template <class T>
  Writer<T> create_writer(const std::string& topic_name, const QosProfile& qos) {
    return Writer<T>(create_writer_erased(TopicSpec{topic_name, T::kTypeName}, TypeOps::of<T>(), qos));
  }
  template <class T>
  Reader<T> create_reader(const std::string& topic_name, const QosProfile& qos) {
    return Reader<T>(create_reader_erased(TopicSpec{topic_name, T::kTypeName}, TypeOps::of<T>(), qos));
  }
};

/// Creates a participant of the chosen vendor. Throws TransportError naming the vendor and
/// the reason (vendor not compiled in, domain id out of range, vendor refused).
std::unique_ptr<Participant> make_participant(const ParticipantOptions& options);

}  // namespace tandem::transport
