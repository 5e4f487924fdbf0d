// A helper process for the Fast DDS pinning tests (fastdds_pinning_test.cpp), one mode per run:
//
//   xml-check            make a participant through the backend with a stray Fast DDS XML in
//                        the environment and the working directory; exit 0 iff none of it was
//                        loaded and the participant is pinned (prints what it found).
//   xml-control          the positive control: load profiles the way plain Fast DDS does,
//                        without the backend's set-up; exit 0 iff the stray XML WAS loaded.
//   talk DOMAIN N [IFACE] a writer and a reader participant in this process exchange N samples
//                        (reliable, transient-local) through UDP (same-host paths off: the test
//                        counts the packets); IFACE pins both to that address instead of the
//                        loopback default. Exit 0 iff all N arrived.
//   send DOMAIN N shm|net  one writer participant: waits for its reader, writes N samples, then
//                        stays until the reader has left (or 30 s). shm = the default network
//                        (same-host shared memory allowed), net = same_host_shared_memory off.
//                        Prints "TRANSPORTS udp[+shm]" (what the participant was given).
//   receive DOMAIN N shm|net  one reader participant: exit 0 iff N samples arrived in 30 s.
//   roster DOMAIN ID COUNT [nomcast]
//                        one participant publishing Progress{component_id = ID} and reading all;
//                        prints "SEEN COUNT" once it has heard COUNT distinct ids, then keeps
//                        running (so late joiners still find it) until SIGTERM or 90 s.
//
// Output lines are for the test's messages; the exit code is the verdict.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>
#include <thread>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>

#include "backends.hpp"
#include "fastdds_internal.hpp"
#include "fastdds_test_util.hpp"
#include "tandem_fastdds_knobs.hpp"
#include "tandem/msg/messages.hpp"
#include "tandem/transport/transport.hpp"
#include "tandem/transport/vendor.hpp"

namespace {

using namespace tandem;
using namespace tandem::transport;
using namespace std::chrono_literals;
namespace dds = eprosima::fastdds::dds;

// Names of the profiles the stray XML defines (fastdds_pinning_test.cpp writes it).
constexpr const char* kEnvProfile = "tandem_stray_env_participant";
constexpr const char* kCwdProfile = "tandem_stray_cwd_participant";

std::atomic<bool> g_stop{false};

constexpr bool kFastKnobsShm = fastdds_gen::kFastKnobs.shared_memory;

bool profile_loaded(const char* name) {
  dds::DomainParticipantQos q;
  return dds::DomainParticipantFactory::get_instance()->get_participant_qos_from_profile(name, q) ==
         eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
}

int xml_check() {
  ParticipantOptions o;
  o.vendor = Vendor::FastDds;
  o.domain_id = 0;  // never enabled traffic beyond loopback; the check is about configuration
  if (const char* d = std::getenv("TANDEM_TEST_DOMAIN")) o.domain_id = static_cast<uint32_t>(std::atoi(d));
  auto p = make_fastdds_participant(o);
  int failures = 0;
  auto fail = [&](const std::string& what) {
    std::printf("FAIL %s\n", what.c_str());
    ++failures;
  };
  if (profile_loaded(kEnvProfile)) fail("the $FASTRTPS_DEFAULT_PROFILES_FILE profile was loaded");
  if (profile_loaded(kCwdProfile)) fail("./DEFAULT_FASTRTPS_PROFILES.xml was loaded");
  if (std::getenv("FASTRTPS_DEFAULT_PROFILES_FILE") != nullptr) fail("FASTRTPS_DEFAULT_PROFILES_FILE still set");
  const char* skip = std::getenv("SKIP_DEFAULT_XML_FILE");
  if (skip == nullptr || std::string(skip) != "1") fail("SKIP_DEFAULT_XML_FILE is not 1");
  const dds::DomainParticipantQos q = fastdds_detail::participant_qos(*p);
  if (q.transport().use_builtin_transports) fail("builtin transports are on");
  // The pinned UDPv4 transport first, and beside it only Fast DDS's same-host shared memory
  // (the default network allows it), which never leaves the machine.
  const std::size_t expected = kFastKnobsShm ? 2 : 1;
  if (q.transport().user_transports.size() != expected) {
    fail("expected " + std::to_string(expected) + " user transport(s), found " +
         std::to_string(q.transport().user_transports.size()));
  } else {
    if (expected == 2 && !std::dynamic_pointer_cast<eprosima::fastdds::rtps::SharedMemTransportDescriptor>(
                             q.transport().user_transports[1]))
      fail("the second transport is not Fast DDS's shared memory");
    auto udp = std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(q.transport().user_transports[0]);
    if (!udp) {
      fail("the transport is not UDPv4");
    } else if (udp->interfaceWhiteList != std::vector<std::string>{"127.0.0.1"}) {
      fail("the UDPv4 whitelist is not exactly {127.0.0.1}");
    }
  }
  if (std::string(q.name().c_str()) != "tandem") fail(std::string("participant name is '") + q.name().c_str() + "'");
  std::printf("%s\n", failures == 0 ? "OK pinned, no stray XML" : "FAILED");
  return failures == 0 ? 0 : 1;
}

int xml_control() {
  auto* f = dds::DomainParticipantFactory::get_instance();
  f->load_profiles();
  const bool env = profile_loaded(kEnvProfile);
  const bool cwd = profile_loaded(kCwdProfile);
  std::printf("control: env profile %s, cwd profile %s\n", env ? "loaded" : "not loaded", cwd ? "loaded" : "not loaded");
  return env && cwd ? 0 : 1;
}

// Writes steps 0..n-1 of vehicle 1.
template <class Writer>
void write_steps(Writer& w, int n) {
  for (int i = 0; i < n; ++i) {
    msg::VehicleState s{};
    s.vehicle_id = 1;
    s.header.step = static_cast<uint64_t>(i);
    w.write(s);
  }
}

// Takes until n samples arrived or `limit` passed; prints the count; 0 when all n arrived.
template <class Reader>
int take_steps(Reader& r, int n, std::chrono::seconds limit) {
  int got = 0;
  test::wait_until(
      [&] {
        got += static_cast<int>(r.take().size());
        return got >= n;
      },
      limit);
  std::printf("received %d/%d\n", got, n);
  return got == n ? 0 : 1;
}

int talk(uint32_t domain, int n, const std::string& iface) {
  ParticipantOptions o;
  o.vendor = Vendor::FastDds;
  o.domain_id = domain;
  o.network.same_host_shared_memory = false;  // the packets are what the test counts
  if (!iface.empty()) {
    o.network.interface_address = iface;
    o.network.peers = {iface};
  }
  o.name = "probe_writer";
  auto pw = make_fastdds_participant(o);
  o.name = "probe_reader";
  auto pr = make_fastdds_participant(o);
  const auto qos = test::reliable_tl(n, "probe::talk");
  auto r = pr->create_reader<msg::VehicleState>("probe/talk", qos);
  auto w = pw->create_writer<msg::VehicleState>("probe/talk", qos);
  if (!test::wait_until([&] { return w.status().matched_readers == 1 && r.status().matched_writers == 1; }, 15s)) {
    std::printf("no match\n");
    return 1;
  }
  write_steps(w, n);
  return take_steps(r, n, 15s);
}

ParticipantOptions one_side(uint32_t domain, const std::string& path, const char* name) {
  if (path != "shm" && path != "net") throw std::runtime_error("path must be shm or net, not '" + path + "'");
  ParticipantOptions o;
  o.vendor = Vendor::FastDds;
  o.domain_id = domain;
  o.name = name;
  o.network.same_host_shared_memory = path == "shm";
  return o;
}

int send(uint32_t domain, int n, const std::string& path) {
  auto p = make_fastdds_participant(one_side(domain, path, "probe_sender"));
  const auto q = fastdds_detail::participant_qos(*p);
  bool shm = false;
  for (const auto& t : q.transport().user_transports)
    shm |= std::dynamic_pointer_cast<eprosima::fastdds::rtps::SharedMemTransportDescriptor>(t) != nullptr;
  std::printf("TRANSPORTS udp%s\n", shm ? "+shm" : "");
  auto w = p->create_writer<msg::VehicleState>("probe/send", test::reliable_tl(n, "probe::send"));
  if (!test::wait_until([&] { return w.status().matched_readers == 1; }, 30s)) {
    std::printf("no reader\n");
    return 1;
  }
  write_steps(w, n);
  test::wait_until([&] { return w.status().matched_readers == 0; }, 30s);
  return 0;
}

int receive(uint32_t domain, int n, const std::string& path) {
  auto p = make_fastdds_participant(one_side(domain, path, "probe_receiver"));
  auto r = p->create_reader<msg::VehicleState>("probe/send", test::reliable_tl(n, "probe::send"));
  return take_steps(r, n, 30s);
}

int roster(uint32_t domain, uint32_t id, uint32_t count, bool multicast) {
  std::signal(SIGTERM, [](int) { g_stop = true; });
  ParticipantOptions o;
  o.vendor = Vendor::FastDds;
  o.domain_id = domain;
  o.name = "probe_roster_" + std::to_string(id);
  o.network.multicast_on_interface = multicast;
  auto p = make_fastdds_participant(o);
  QosProfile q = test::reliable_tl(1, "probe::roster");
  auto r = p->create_reader<msg::Progress>("probe/roster", q);
  auto w = p->create_writer<msg::Progress>("probe/roster", q);
  msg::Progress me{};
  me.component_id = id;
  me.state = msg::ProgressState::PROGRESS_READY;
  w.write(me);
  std::set<uint32_t> seen;
  bool announced = false;
  const auto give_up = std::chrono::steady_clock::now() + 90s;
  uint64_t gen = p->notifier().generation();
  while (!g_stop && std::chrono::steady_clock::now() < give_up) {
    gen = p->notifier().wait_for(gen, 100ms);
    for (const auto& s : r.take()) seen.insert(s.component_id);
    if (!announced && seen.size() >= count) {
      std::printf("SEEN %zu\n", seen.size());
      std::fflush(stdout);
      announced = true;
    }
  }
  if (!announced) {
    std::printf("SAW %zu of %u\n", seen.size(), count);
    std::fflush(stdout);
  }
  return announced ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  try {
    const std::string mode = argc > 1 ? argv[1] : "";
    if (mode == "xml-check" && argc == 2) return xml_check();
    if (mode == "xml-control" && argc == 2) return xml_control();
    if (mode == "talk" && (argc == 4 || argc == 5))
      return talk(static_cast<uint32_t>(std::stoul(argv[2])), std::stoi(argv[3]), argc == 5 ? argv[4] : "");
    if ((mode == "send" || mode == "receive") && argc == 5)
      return (mode == "send" ? send : receive)(static_cast<uint32_t>(std::stoul(argv[2])), std::stoi(argv[3]), argv[4]);
    if (mode == "roster" && (argc == 5 || argc == 6))
      return roster(static_cast<uint32_t>(std::stoul(argv[2])), static_cast<uint32_t>(std::stoul(argv[3])),
                    static_cast<uint32_t>(std::stoul(argv[4])), !(argc == 6 && std::string(argv[5]) == "nomcast"));
    std::fprintf(stderr, "usage: see the comment at the top of fastdds_probe.cpp\n");
    return 2;
  } catch (const std::exception& e) {
    std::printf("ERROR %s\n", e.what());
    return 3;
  }
}
