// An independent ROS 2 peer on Fast DDS: C++, built in the tests only from the IDL that ROS 2's
// own msg2idl makes of the generated tandem_msgs .msg files, compiled with `fastddsgen -typeros2`
// (type names tandem_msgs::msg::dds_::X_, as rmw_fastrtps announces them), linked to libfastrtps
// and libfastcdr alone, nothing of tandem. It is what a ROS 2 node on rmw_fastrtps sees.
//
// usage:
//   ros2_fastdds_peer echo DOMAIN SECONDS
//     subscribes to rt/tandem/vehicle_1/state, rt/tandem/vehicle_2/state (VehicleState) and
//     rt/tandem/payload_state (PayloadState), reliable and volatile as ROS 2's default QoS but
//     keeping the last 1,000 (a lock-step run is faster than real time: a reader of depth 10
//     that prints every sample falls behind) and prints one line per sample: "topic step x y z" (p_world_m, %.17g); stops
//     after SECONDS, or 3 s after the last sample once one arrived.
//   ros2_fastdds_peer obstacles DOMAIN SOURCE_ID SECONDS X0 Y0 Z0 X1 Y1 Z1 MOVE_S
//     publishes tandem_msgs/msg/ObstacleTrackSet on rt/tandem/external/obstacle_tracks at 20 Hz
//     (ROS 2's default QoS): one track (track_id 1) moving from (X0, Y0, Z0) to (X1, Y1, Z1)
//     during the first MOVE_S seconds, then staying, stamped CLOCK_REALTIME, valid 0.5 s
//     (tests/external/fastdds_obstacle_client.cpp's pattern, on the ROS 2 topic).
// The participant is pinned to loopback as every tandem participant (dds-runtime.md, "Network
// hygiene"). Exit 0 when done, 1 on a DDS error, 2 on bad arguments.
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <memory>
#include <string>
#include <thread>

#include "ObstacleTrackSetPubSubTypes.h"
#include "PayloadStatePubSubTypes.h"
#include "VehicleStatePubSubTypes.h"
#include "fastdds_loopback_qos.hpp"

namespace fdds = eprosima::fastdds::dds;

namespace {

int64_t realtime_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

bool parse_double(const char* s, double& out) {
  char* end = nullptr;
  out = std::strtod(s, &end);
  return end != s && *end == '\0';
}

// Discovery events on stderr with their CLOCK_REALTIME second, for a test that failed to see a run.
class DiscoveryLog final : public fdds::DomainParticipantListener {
 public:
  void on_participant_discovery(fdds::DomainParticipant*, eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    if (info.status == eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT)
      std::fprintf(stderr, "ros2_fastdds_peer: %.3f discovered participant %s\n", realtime_ns() * 1e-9,
                   info.info.m_participantName.c_str());
  }
  void on_subscription_matched(fdds::DataReader* r, const fdds::SubscriptionMatchedStatus& s) override {
    if (s.current_count_change > 0)
      std::fprintf(stderr, "ros2_fastdds_peer: %.3f %s matched a writer\n", realtime_ns() * 1e-9,
                   r->get_topicdescription()->get_name().c_str());
  }
};

fdds::DomainParticipant* make_participant(uint32_t domain) {
  fdds::DomainParticipantQos pq = tandem_test::loopback_participant_qos("ros2-fastdds-peer", domain);
  static DiscoveryLog log;
  return fdds::DomainParticipantFactory::get_instance()->create_participant(domain, pq, &log, fdds::StatusMask::subscription_matched());
}

// ROS 2's default QoS (rmw_qos_profile_default); a writer writes XCDR1, as rmw_fastrtps does.
template <class Q>
void ros2_default(Q& q) {
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = 10;
  q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
}

int echo(uint32_t domain, double seconds) {
  fdds::DomainParticipant* participant = make_participant(domain);
  if (participant == nullptr) return std::fprintf(stderr, "create_participant failed\n"), 1;
  fdds::TypeSupport vs(new tandem_msgs::msg::VehicleStatePubSubType());
  fdds::TypeSupport ps(new tandem_msgs::msg::PayloadStatePubSubType());
  if (vs.register_type(participant) != ReturnCode_t::RETCODE_OK || ps.register_type(participant) != ReturnCode_t::RETCODE_OK)
    return std::fprintf(stderr, "register_type failed\n"), 1;
  std::fprintf(stderr, "ros2_fastdds_peer: types %s, %s\n", vs.get_type_name().c_str(), ps.get_type_name().c_str());
  fdds::Subscriber* sub = participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  fdds::DataReaderQos rq = fdds::DATAREADER_QOS_DEFAULT;
  ros2_default(rq);
  rq.history().depth = 1000;
  struct In {
    std::string name;
    fdds::DataReader* reader;
    bool vehicle;
  };
  std::vector<In> ins;
  for (const char* name : {"rt/tandem/vehicle_1/state", "rt/tandem/vehicle_2/state", "rt/tandem/payload_state"}) {
    const bool vehicle = std::strstr(name, "vehicle") != nullptr;
    fdds::Topic* t = participant->create_topic(name, vehicle ? vs.get_type_name() : ps.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    fdds::DataReader* r = t ? sub->create_datareader(t, rq) : nullptr;
    if (r == nullptr) return std::fprintf(stderr, "create_datareader failed for %s\n", name), 1;
    ins.push_back({name, r, vehicle});
  }
  const auto start = std::chrono::steady_clock::now();
  auto last = start;
  long n = 0;
  while (std::chrono::steady_clock::now() - start < std::chrono::duration<double>(seconds)) {
    if (n > 0 && std::chrono::steady_clock::now() - last > std::chrono::seconds(3)) break;
    bool any = false;
    for (auto& in : ins) {
      fdds::SampleInfo info;
      if (in.vehicle) {
        tandem_msgs::msg::VehicleState m;
        while (in.reader->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
          if (!info.valid_data) continue;
          std::printf("%s %llu %.17g %.17g %.17g\n", in.name.c_str(), static_cast<unsigned long long>(m.header().step()),
                      m.p_world_m()[0], m.p_world_m()[1], m.p_world_m()[2]);
          ++n;
          any = true;
        }
      } else {
        tandem_msgs::msg::PayloadState m;
        while (in.reader->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
          if (!info.valid_data) continue;
          std::printf("%s %llu %.17g %.17g %.17g\n", in.name.c_str(), static_cast<unsigned long long>(m.header().step()),
                      m.p_world_m()[0], m.p_world_m()[1], m.p_world_m()[2]);
          ++n;
          any = true;
        }
      }
    }
    if (any) last = std::chrono::steady_clock::now();
    else std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  std::fflush(stdout);
  std::fprintf(stderr, "ros2_fastdds_peer: %ld samples\n", n);
  participant->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant);
  return 0;
}

int obstacles(uint32_t domain, uint32_t source_id, double seconds, const double* a, double move_s) {
  fdds::DomainParticipant* participant = make_participant(domain);
  if (participant == nullptr) return std::fprintf(stderr, "create_participant failed\n"), 1;
  fdds::TypeSupport type(new tandem_msgs::msg::ObstacleTrackSetPubSubType());
  if (type.register_type(participant) != ReturnCode_t::RETCODE_OK) return std::fprintf(stderr, "register_type failed\n"), 1;
  fdds::Topic* topic = participant->create_topic("rt/tandem/external/obstacle_tracks", type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  fdds::Publisher* publisher = participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  fdds::DataWriterQos wq = fdds::DATAWRITER_QOS_DEFAULT;
  ros2_default(wq);
  wq.representation().m_value.clear();
  wq.representation().m_value.push_back(fdds::XCDR_DATA_REPRESENTATION);
  fdds::DataWriter* writer = topic && publisher ? publisher->create_datawriter(topic, wq) : nullptr;
  if (writer == nullptr) return std::fprintf(stderr, "create_datawriter failed\n"), 1;
  tandem_msgs::msg::ObstacleTrackSet set;
  set.source_id(source_id);
  set.tracks().resize(1);
  tandem_msgs::msg::ObstacleTrack& track = set.tracks()[0];
  const int64_t t0 = realtime_ns();
  long written = 0;
  for (;;) {
    const int64_t now = realtime_ns();
    const double t = static_cast<double>(now - t0) * 1e-9;
    if (t > seconds) break;
    const double f = t < move_s ? t / move_s : 1.0, v = t < move_s ? 1.0 / move_s : 0.0;
    track.source_id(source_id);
    track.track_id(1);
    track.p_world_m().x(a[0] + f * (a[3] - a[0]));
    track.p_world_m().y(a[1] + f * (a[4] - a[1]));
    track.p_world_m().z(a[2] + f * (a[5] - a[2]));
    track.v_world_m_s().x(v * (a[3] - a[0]));
    track.v_world_m_s().y(v * (a[4] - a[1]));
    track.v_world_m_s().z(v * (a[5] - a[2]));
    track.stamp_ns(now);
    track.valid_from_ns(now);
    track.valid_until_ns(now + 500000000LL);
    track.varsigma(0.0);
    track.source("ros2-fastdds-peer");
    if (!writer->write(&set)) return std::fprintf(stderr, "write failed\n"), 1;
    ++written;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  std::printf("ros2_fastdds_peer: %ld ObstacleTrackSets written on domain %u\n", written, domain);
  participant->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  double d = 0, s = 0;
  if (argc == 4 && std::strcmp(argv[1], "echo") == 0 && parse_double(argv[2], d) && parse_double(argv[3], s) && d >= 0 &&
      d <= 232 && s > 0)
    return echo(static_cast<uint32_t>(d), s);
  if (argc == 12 && std::strcmp(argv[1], "obstacles") == 0) {
    double src = 0, secs = 0, move_s = 0, a[6];
    bool ok = parse_double(argv[2], d) && parse_double(argv[3], src) && parse_double(argv[4], secs) &&
              parse_double(argv[11], move_s);
    for (int i = 0; i < 6; ++i) ok = ok && parse_double(argv[5 + i], a[i]);
    if (ok && d >= 0 && d <= 232 && src >= 0 && secs > 0 && move_s > 0)
      return obstacles(static_cast<uint32_t>(d), static_cast<uint32_t>(src), secs, a, move_s);
  }
  std::fprintf(stderr,
               "usage: %s echo DOMAIN SECONDS\n"
               "       %s obstacles DOMAIN SOURCE_ID SECONDS X0 Y0 Z0 X1 Y1 Z1 MOVE_S\n",
               argv[0], argv[0]);
  return 2;
}
