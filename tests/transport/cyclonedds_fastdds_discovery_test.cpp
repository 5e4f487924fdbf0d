// A Cyclone backend participant (pinned by default) and a Fast DDS 2.9 participant pinned the way
// the Fast backend pins it (builtin transports off, one UDPv4 transport whitelisted to
// 127.0.0.1, initial peers 127.0.0.1; dds-runtime.md "Network hygiene"), in one executable
// (A.3): they discover each other, match in both directions, and exchange samples bit-exact.
//
// The Fast side's type is a TopicDataType written here from the project struct's `visit`
// (classic CDR through Fast CDR) under the wire name "tandem::msg::Progress"; it stands in for
// the Fast backend's fastddsgen type so that this test depends on nothing but the two vendors.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <mutex>
#include <random>
#include <thread>
#include <vector>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include "backends.hpp"
#include "cyclonedds_test_util.hpp"
#include "tandem/transport/random_sample.hpp"
#include "tandem/transport/vendor.hpp"
#include "test_domain.hpp"

namespace tandem {
namespace {

using namespace std::chrono_literals;
namespace fdds = eprosima::fastdds::dds;
namespace frtps = eprosima::fastrtps;

// ---- classic CDR of a project struct, via its visit ----
struct CdrOut {
  eprosima::fastcdr::Cdr& c;
  template <class T>
  void put(const T& v) {
    if constexpr (std::is_enum_v<T>) {
      c << static_cast<int32_t>(v);
    } else if constexpr (std::is_arithmetic_v<T> || std::is_same_v<T, std::string>) {
      c << v;
    } else if constexpr (transport::is_message<T>::value) {
      T::visit(v, [&](const auto&, const auto& f) { put(f); });
    } else if constexpr (cyctest::is_vector<T>::value) {
      c << static_cast<uint32_t>(v.size());
      for (const auto& e : v) put(e);
    } else {
      for (const auto& e : v) put(e);
    }
  }
};
struct CdrIn {
  eprosima::fastcdr::Cdr& c;
  template <class T>
  void get(T& v) {
    if constexpr (std::is_enum_v<T>) {
      int32_t i;
      c >> i;
      v = static_cast<T>(i);
    } else if constexpr (std::is_arithmetic_v<T> || std::is_same_v<T, std::string>) {
      c >> v;
    } else if constexpr (transport::is_message<T>::value) {
      T::visit(v, [&](const auto&, auto& f) { get(f); });
    } else if constexpr (cyctest::is_vector<T>::value) {
      uint32_t n;
      c >> n;
      v.resize(n);
      for (auto& e : v) get(e);
    } else {
      for (auto& e : v) get(e);
    }
  }
};

template <class T>
class VisitorType : public fdds::TopicDataType {
 public:
  explicit VisitorType(uint32_t max_size) {
    setName(T::kTypeName);
    m_typeSize = max_size + 4;
    m_isGetKeyDefined = T::kKeyed;
  }
  bool serialize(void* data, frtps::rtps::SerializedPayload_t* payload) override {
    eprosima::fastcdr::FastBuffer fb(reinterpret_cast<char*>(payload->data), payload->max_size);
    eprosima::fastcdr::Cdr ser(fb, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
    payload->encapsulation = ser.endianness() == eprosima::fastcdr::Cdr::BIG_ENDIANNESS ? CDR_BE : CDR_LE;
    try {
      ser.serialize_encapsulation();
      CdrOut{ser}.put(*static_cast<T*>(data));
    } catch (...) {
      return false;
    }
    payload->length = static_cast<uint32_t>(ser.getSerializedDataLength());
    return true;
  }
  bool deserialize(frtps::rtps::SerializedPayload_t* payload, void* data) override {
    eprosima::fastcdr::FastBuffer fb(reinterpret_cast<char*>(payload->data), payload->length);
    eprosima::fastcdr::Cdr deser(fb, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
    try {
      deser.read_encapsulation();
      payload->encapsulation = deser.endianness() == eprosima::fastcdr::Cdr::BIG_ENDIANNESS ? CDR_BE : CDR_LE;
      CdrIn{deser}.get(*static_cast<T*>(data));
    } catch (...) {
      return false;
    }
    return true;
  }
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override {
    return [data] {
      cyctest::Xcdr1 x;
      x.put(*static_cast<T*>(data));
      return static_cast<uint32_t>(x.bytes().size() + 4 + 3);
    };
  }
  void* createData() override { return new T(); }
  void deleteData(void* data) override { delete static_cast<T*>(data); }
  bool getKey(void* data, frtps::rtps::InstanceHandle_t* handle, bool) override {
    // Key hash: the @key fields in big-endian CDR, zero-padded to 16 bytes (all our keys are
    // at most 8 bytes, so no MD5).
    uint8_t key[16] = {};
    std::size_t at = 0;
    bool ok = true;
    T::visit(*static_cast<T*>(data), [&](const auto& info, const auto& f) {
      using F = std::decay_t<decltype(f)>;
      if (!info.key) return;
      if constexpr (std::is_integral_v<F>) {
        at = (at + sizeof(F) - 1) / sizeof(F) * sizeof(F);
        if (at + sizeof(F) > 16) {
          ok = false;
          return;
        }
        for (std::size_t i = 0; i < sizeof(F); ++i)
          key[at + i] = static_cast<uint8_t>(static_cast<uint64_t>(f) >> (8 * (sizeof(F) - 1 - i)));
        at += sizeof(F);
      } else {
        ok = false;
      }
    });
    for (int i = 0; i < 16; ++i) handle->value[i] = key[i];
    return ok;
  }
};

class DiscoveryCounter : public fdds::DomainParticipantListener {
 public:
  void on_participant_discovery(fdds::DomainParticipant*, frtps::rtps::ParticipantDiscoveryInfo&& info) override {
    if (info.status == frtps::rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT) ++discovered;
  }
  std::atomic<int> discovered{0};
};

// Pinned exactly as the spec and the Fast backend do it.
fdds::DomainParticipantQos pinned_fast_qos() {
  fdds::DomainParticipantQos q = fdds::PARTICIPANT_QOS_DEFAULT;
  q.name("fast-peer");
  q.transport().use_builtin_transports = false;
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList.push_back("127.0.0.1");
  q.transport().user_transports.push_back(udp);
  frtps::rtps::Locator_t peer;
  frtps::rtps::IPLocator::setIPv4(peer, 127, 0, 0, 1);
  q.wire_protocol().builtin.initialPeersList.push_back(peer);
  return q;
}

// The writer or reader QoS both sides of the test use: reliable, transient-local, keep-all.
template <class Q>
Q reliable_keep_all(Q q) {
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  q.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  q.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
  return q;
}

// 20 samples each way between matched endpoints, compared bit for bit in write order.
void exchange_both_ways(transport::Writer<msg::Progress>& cyc_writer, transport::Reader<msg::Progress>& cyc_reader,
                        fdds::DataWriter* fast_writer, fdds::DataReader* fast_reader) {
  // Samples, both ways (transient-local on both sides covers the reader-side match lag, A.2.2).
  std::mt19937_64 rng(5);
  std::vector<msg::Progress> c2f, f2c;
  for (int i = 0; i < 20; ++i) {
    msg::Progress a{}, b{};
    transport::fill_random(a, rng);
    transport::fill_random(b, rng);
    a.component_id = 7;  // one instance each way: order is the write order
    b.component_id = 8;
    c2f.push_back(a);
    f2c.push_back(b);
    cyc_writer.write(a);
    ASSERT_EQ(fast_writer->write(&b), true);
  }
  std::vector<msg::Progress> got_fast, got_cyc;
  const auto deadline2 = std::chrono::steady_clock::now() + 10s;
  while (std::chrono::steady_clock::now() < deadline2 && (got_fast.size() < 20 || got_cyc.size() < 20)) {
    msg::Progress s{};
    fdds::SampleInfo info;
    while (fast_reader->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK)
      if (info.valid_data) got_fast.push_back(s);
    for (auto& g : cyc_reader.take()) got_cyc.push_back(g);
    std::this_thread::sleep_for(5ms);
  }
  ASSERT_EQ(got_fast.size(), 20u) << "Cyclone -> Fast";
  ASSERT_EQ(got_cyc.size(), 20u) << "Fast -> Cyclone";
  for (int i = 0; i < 20; ++i) {
    EXPECT_TRUE(transport::bit_equal(got_fast[i], c2f[i])) << "Cyclone -> Fast sample " << i;
    EXPECT_TRUE(transport::bit_equal(got_cyc[i], f2c[i])) << "Fast -> Cyclone sample " << i;
  }
}

TEST(CycloneFastDds, PinnedParticipantsDiscoverEachOtherAndExchangeBothWays) {
  ::setenv("SKIP_DEFAULT_XML_FILE", "1", 1);  // no stray Fast DDS XML
  ::unsetenv("FASTRTPS_DEFAULT_PROFILES_FILE");
  const uint32_t domain = test::test_domain();

  // Cyclone first: the case in which an unpinned pair would need ~8 s (A.2.1).
  transport::ParticipantOptions o;
  o.vendor = transport::Vendor::CycloneDds;
  o.domain_id = domain;
  o.name = "cyclone-peer";
  auto cyc = transport::make_cyclonedds_participant(o);
  const transport::QosProfile qos = cyctest::reliable_keep_all("test::CrossVendor");
  auto cyc_writer = cyc->create_writer<msg::Progress>("test/cross/c2f", qos);
  auto cyc_reader = cyc->create_reader<msg::Progress>("test/cross/f2c", qos);

  auto* factory = fdds::DomainParticipantFactory::get_instance();
  ASSERT_EQ(factory->load_profiles(), ReturnCode_t::RETCODE_OK);
  DiscoveryCounter listener;
  fdds::DomainParticipant* fast = factory->create_participant(domain, pinned_fast_qos(), &listener);
  ASSERT_NE(fast, nullptr);
  fdds::TypeSupport type(new VisitorType<msg::Progress>(512));
  ASSERT_EQ(type.register_type(fast), ReturnCode_t::RETCODE_OK);
  fdds::Topic* t_c2f = fast->create_topic("test/cross/c2f", "tandem::msg::Progress", fdds::TOPIC_QOS_DEFAULT);
  fdds::Topic* t_f2c = fast->create_topic("test/cross/f2c", "tandem::msg::Progress", fdds::TOPIC_QOS_DEFAULT);
  ASSERT_TRUE(t_c2f && t_f2c);
  fdds::Publisher* pub = fast->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  fdds::Subscriber* sub = fast->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  fdds::DataWriter* fast_writer = pub->create_datawriter(t_f2c, reliable_keep_all(fdds::DATAWRITER_QOS_DEFAULT));
  fdds::DataReader* fast_reader = sub->create_datareader(t_c2f, reliable_keep_all(fdds::DATAREADER_QOS_DEFAULT));
  ASSERT_TRUE(fast_writer && fast_reader);

  // Discovery and matching, both directions, seen from both vendors.
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  auto fast_matched = [&] {
    fdds::PublicationMatchedStatus pm;
    fdds::SubscriptionMatchedStatus sm;
    fast_writer->get_publication_matched_status(pm);
    fast_reader->get_subscription_matched_status(sm);
    return pm.current_count == 1 && sm.current_count == 1;
  };
  while (std::chrono::steady_clock::now() < deadline &&
         !(listener.discovered >= 1 && fast_matched() && cyc_writer.status().matched_readers == 1 &&
           cyc_reader.status().matched_writers == 1))
    std::this_thread::sleep_for(10ms);
  EXPECT_GE(listener.discovered.load(), 1) << "Fast DDS did not discover the Cyclone participant";
  EXPECT_EQ(cyc_writer.status().matched_readers, 1) << "Cyclone writer did not match the Fast reader";
  EXPECT_EQ(cyc_reader.status().matched_writers, 1) << "Cyclone reader did not match the Fast writer";
  ASSERT_TRUE(fast_matched()) << "Fast endpoints did not match the Cyclone endpoints";

  exchange_both_ways(cyc_writer, cyc_reader, fast_writer, fast_reader);

  fast->delete_contained_entities();
  factory->delete_participant(fast);
}

}  // namespace
}  // namespace tandem
