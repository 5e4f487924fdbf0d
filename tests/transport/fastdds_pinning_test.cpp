// Pinning and discovery of the Fast DDS backend, each case in fresh child processes
// (tandem_fastdds_probe), because Fast DDS reads its configuration once per process:
// - a stray Fast DDS XML (via $FASTRTPS_DEFAULT_PROFILES_FILE and ./DEFAULT_FASTRTPS_PROFILES.xml)
//   is ignored, with a positive control showing plain Fast DDS does load it;
// - in a network namespace with a multicast-capable veth, a pinned participant pair talks over lo
//   and sends not one packet on the veth (kernel packet counters), with a positive control pinned
//   to the veth address that does show packets there;
// - same-host shared memory: in a network namespace of its own (so that only these processes
//   move its lo counters), a writer process and a reader process exchange N samples with
//   shared memory allowed and, as the control, with it off; the packets on lo with it allowed
//   stay below a third of those with it off (at least N: the control), so the samples went
//   through /dev/shm;
// - the shared-memory segment of a dead participant (its lock file not held) is removed when a
//   Fast DDS process starts; a live one's (lock held) stays;
// - 12 participants in 12 processes on one domain all discover each other, with SPDP multicast on
//   lo and, separately, with unicast peers only.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "test_domain.hpp"

namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

const char* const kProbe = TANDEM_FASTDDS_PROBE;

struct Child {
  pid_t pid = -1;
  int out_fd = -1;
  std::string output;
  bool exited = false;
  int status = 0;
};

// fork + exec with stdout/stderr into a pipe, extra environment and an optional working dir.
Child spawn(const std::vector<std::string>& argv, const std::map<std::string, std::string>& env_set = {},
            const std::vector<std::string>& env_unset = {}, const std::string& cwd = "") {
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error("pipe failed");
  Child c;
  c.pid = fork();
  if (c.pid < 0) throw std::runtime_error("fork failed");
  if (c.pid == 0) {
    dup2(fds[1], 1);
    dup2(fds[1], 2);
    close(fds[0]);
    close(fds[1]);
    for (const auto& [k, v] : env_set) setenv(k.c_str(), v.c_str(), 1);
    for (const auto& k : env_unset) unsetenv(k.c_str());
    if (!cwd.empty() && chdir(cwd.c_str()) != 0) _exit(126);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execvp(args[0], args.data());
    _exit(127);
  }
  close(fds[1]);
  c.out_fd = fds[0];
  fcntl(c.out_fd, F_SETFL, O_NONBLOCK);
  return c;
}

void drain(Child& c) {
  char buf[4096];
  for (;;) {
    const ssize_t n = read(c.out_fd, buf, sizeof buf);
    if (n <= 0) break;
    c.output.append(buf, static_cast<std::size_t>(n));
  }
}

// Waits (bounded) for the child to exit; kills it on timeout. Returns the exit code, or -1.
int finish(Child& c, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!c.exited) {
    drain(c);
    const pid_t r = waitpid(c.pid, &c.status, WNOHANG);
    if (r == c.pid) {
      c.exited = true;
      break;
    }
    if (std::chrono::steady_clock::now() > deadline) {
      kill(c.pid, SIGKILL);
      waitpid(c.pid, &c.status, 0);
      c.exited = true;
      c.output += "\n[killed: timeout]";
      drain(c);
      close(c.out_fd);
      return -1;
    }
    pollfd p{c.out_fd, POLLIN, 0};
    poll(&p, 1, 20);
  }
  drain(c);
  close(c.out_fd);
  return WIFEXITED(c.status) ? WEXITSTATUS(c.status) : -1;
}

int run(const std::vector<std::string>& argv, std::string& output, std::chrono::milliseconds timeout,
        const std::map<std::string, std::string>& env_set = {}, const std::vector<std::string>& env_unset = {},
        const std::string& cwd = "") {
  Child c = spawn(argv, env_set, env_unset, cwd);
  const int rc = finish(c, timeout);
  output = c.output;
  return rc;
}

std::string domain_str() { return std::to_string(tandem::test::test_domain()); }
std::map<std::string, std::string> domain_env() { return {{"TANDEM_TEST_DOMAIN", domain_str()}}; }

// ---------------------------------------------------------------------------------------------

std::string stray_xml(const char* profile) {
  return std::string(R"(<?xml version="1.0" encoding="UTF-8" ?>
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <participant profile_name=")") +
         profile + R"(" is_default_profile="true">
    <rtps>
      <name>stray</name>
      <useBuiltinTransports>true</useBuiltinTransports>
    </rtps>
  </participant>
</profiles>
)";
}

struct TempDir {
  fs::path path;
  TempDir() {
    char tmpl[] = "/tmp/tandem-fastdds-XXXXXX";
    if (mkdtemp(tmpl) == nullptr) throw std::runtime_error("mkdtemp failed");
    path = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

TEST(FastddsPinning, StrayXmlIsIgnored) {
  TempDir dir;
  const fs::path env_xml = dir.path / "stray_env.xml";
  std::ofstream(env_xml) << stray_xml("tandem_stray_env_participant");
  std::ofstream(dir.path / "DEFAULT_FASTRTPS_PROFILES.xml") << stray_xml("tandem_stray_cwd_participant");
  const std::map<std::string, std::string> env = {{"FASTRTPS_DEFAULT_PROFILES_FILE", env_xml.string()},
                                                  {"TANDEM_TEST_DOMAIN", domain_str()}};
  std::string out;

  // Positive control: plain Fast DDS in the same environment loads both files, so the check
  // below could fail if the backend's set-up did not work.
  EXPECT_EQ(run({kProbe, "xml-control"}, out, 30s, env, {"SKIP_DEFAULT_XML_FILE"}, dir.path.string()), 0) << out;

  EXPECT_EQ(run({kProbe, "xml-check"}, out, 30s, env, {"SKIP_DEFAULT_XML_FILE"}, dir.path.string()), 0) << out;
}

TEST(FastddsPinning, DeadSharedMemorySegmentsAreRemovedLiveOnesKept) {
  const fs::path shm = "/dev/shm";
  const std::string tag = "fastrtps_tandemtest" + std::to_string(getpid());
  const fs::path dead = shm / (tag + "dead"), dead_lock = shm / (tag + "dead_el");
  const fs::path live = shm / (tag + "live"), live_lock = shm / (tag + "live_el");
  for (const auto& f : {dead, dead_lock, live, live_lock}) std::ofstream(f) << "x";
  const int held = open(live_lock.c_str(), O_RDONLY);  // "alive": this process holds the lock
  ASSERT_GE(held, 0);
  ASSERT_EQ(flock(held, LOCK_EX | LOCK_NB), 0);
  std::string out;
  EXPECT_EQ(run({kProbe, "xml-check"}, out, 30s, domain_env()), 0) << out;
  EXPECT_FALSE(fs::exists(dead)) << "a dead participant's segment was left";
  EXPECT_FALSE(fs::exists(dead_lock));
  EXPECT_TRUE(fs::exists(live)) << "a live participant's segment was removed";
  EXPECT_TRUE(fs::exists(live_lock));
  close(held);
  std::error_code ec;
  for (const auto& f : {dead, dead_lock, live, live_lock}) fs::remove(f, ec);
}

// ---------------------------------------------------------------------------------------------

std::string sh(const std::string& cmd, int* rc = nullptr) {
  std::string out;
  FILE* f = popen((cmd + " 2>&1").c_str(), "r");
  if (f == nullptr) throw std::runtime_error("popen failed: " + cmd);
  char buf[512];
  while (fgets(buf, sizeof buf, f) != nullptr) out += buf;
  const int status = pclose(f);
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (rc != nullptr) {
    *rc = code;
  } else if (code != 0) {
    throw std::runtime_error("command failed (" + std::to_string(code) + "): " + cmd + "\n" + out);
  }
  return out;
}

// Two network namespaces joined by a veth pair: ns_a (where the probe runs) holds veth end
// "tva" with 10.213.77.1/24 and a multicast route, ns_b holds "tvb" with 10.213.77.2. Removed in
// the destructor, which runs on every test outcome (ASSERTs return normally); namespaces left by
// a killed run are removed by the next run (stale_cleanup).
class NetnsPair {
 public:
  static constexpr const char* kPrefix = "tandem_fdds_";
  NetnsPair() {
    stale_cleanup();
    a_ = std::string(kPrefix) + std::to_string(getpid()) + "_a";
    b_ = std::string(kPrefix) + std::to_string(getpid()) + "_b";
    try {
      sh("ip netns add " + a_);
      sh("ip netns add " + b_);
      for (const auto& ns : {a_, b_}) {
        // No IPv6: a fresh interface would otherwise send router solicitations and DAD probes
        // on its own, which are not DDS traffic but would move the counters.
        sh("ip netns exec " + ns + " sysctl -qw net.ipv6.conf.all.disable_ipv6=1");
        sh("ip netns exec " + ns + " sysctl -qw net.ipv6.conf.default.disable_ipv6=1");
        sh("ip -n " + ns + " link set lo up");
      }
      sh("ip -n " + a_ + " link add tva type veth peer name tvb netns " + b_);
      sh("ip -n " + a_ + " addr add 10.213.77.1/24 dev tva");
      sh("ip -n " + b_ + " addr add 10.213.77.2/24 dev tvb");
      sh("ip -n " + a_ + " link set tva up");
      sh("ip -n " + b_ + " link set tvb up");
      // Like a host NIC: multicast may leave through the veth unless a participant is pinned.
      sh("ip -n " + a_ + " route add 224.0.0.0/4 dev tva");
    } catch (...) {
      remove();
      throw;
    }
  }
  ~NetnsPair() { remove(); }
  const std::string& a() const { return a_; }
  const std::string& b() const { return b_; }

  // tx/rx packets of an interface, read from /proc/net/dev inside its namespace.
  std::pair<uint64_t, uint64_t> counters(const std::string& ns, const std::string& dev) const {
    std::istringstream in(sh("ip netns exec " + ns + " cat /proc/net/dev"));
    std::string line;
    while (std::getline(in, line)) {
      const auto colon = line.find(':');
      if (colon == std::string::npos) continue;
      std::string name = line.substr(0, colon);
      name.erase(0, name.find_first_not_of(' '));
      if (name != dev) continue;
      std::istringstream f(line.substr(colon + 1));
      uint64_t v[16] = {};
      for (auto& x : v) f >> x;
      return {v[9], v[1]};  // transmit packets, receive packets
    }
    throw std::runtime_error("no interface " + dev + " in namespace " + ns);
  }

 private:
  void remove() {
    int rc = 0;
    if (!a_.empty()) sh("ip netns del " + a_, &rc);
    if (!b_.empty()) sh("ip netns del " + b_, &rc);
  }
  static void stale_cleanup() {
    int rc = 0;
    std::istringstream in(sh("ip netns list", &rc));
    std::string line;
    while (std::getline(in, line)) {
      const std::string name = line.substr(0, line.find(' '));
      if (name.rfind(kPrefix, 0) != 0) continue;
      const std::string pid = name.substr(std::strlen(kPrefix), name.find('_', std::strlen(kPrefix)) - std::strlen(kPrefix));
      if (kill(static_cast<pid_t>(std::stol(pid)), 0) != 0) sh("ip netns del " + name, &rc);
    }
  }
  std::string a_, b_;
};

TEST(FastddsPinning, NoPacketLeavesLoopbackInANetworkNamespace) {
  if (geteuid() != 0) GTEST_SKIP() << "needs root to create network namespaces (ip netns add); not run";
  NetnsPair ns;
  std::string out;
  const std::string domain = domain_str();

  // Pinned (the default NetworkConfig): talks over lo, nothing on the veth.
  std::this_thread::sleep_for(200ms);  // let the links settle before the baseline
  const auto veth0 = ns.counters(ns.a(), "tva");
  const auto peer0 = ns.counters(ns.b(), "tvb");
  const auto lo0 = ns.counters(ns.a(), "lo");
  EXPECT_EQ(run({"ip", "netns", "exec", ns.a(), kProbe, "talk", domain, "50"}, out, 60s), 0) << out;
  std::this_thread::sleep_for(300ms);
  const auto veth1 = ns.counters(ns.a(), "tva");
  const auto peer1 = ns.counters(ns.b(), "tvb");
  const auto lo1 = ns.counters(ns.a(), "lo");
  EXPECT_GT(lo1.first - lo0.first, 50u) << "the pinned pair must have talked over lo";
  EXPECT_EQ(veth1.first - veth0.first, 0u) << "pinned participants sent packets on the veth";
  EXPECT_EQ(peer1.second - peer0.second, 0u) << "the far end of the veth received packets";

  // Positive control: the same probe pinned to the veth's address does put packets on it, so
  // the counters above can see DDS traffic.
  const auto veth2 = ns.counters(ns.a(), "tva");
  EXPECT_EQ(run({"ip", "netns", "exec", ns.a(), kProbe, "talk", domain, "10", "10.213.77.1"}, out, 60s), 0) << out;
  const auto veth3 = ns.counters(ns.a(), "tva");
  EXPECT_GT(veth3.first - veth2.first, 0u) << "control: a participant pinned to the veth sent nothing on it";
  std::printf("[ counters ] pinned to lo: lo tx +%llu, veth tx +%llu, far end rx +%llu; control pinned to veth: veth tx +%llu\n",
              static_cast<unsigned long long>(lo1.first - lo0.first),
              static_cast<unsigned long long>(veth1.first - veth0.first),
              static_cast<unsigned long long>(peer1.second - peer0.second),
              static_cast<unsigned long long>(veth3.first - veth2.first));
}

// One writer process and one reader process in namespace ns over `path` (shm or net); returns
// the packets lo sent meanwhile.
uint64_t exchange(const NetnsPair& pair, const std::string& path, int n, std::string& report) {
  const std::string domain = domain_str();
  const auto lo0 = pair.counters(pair.a(), "lo");
  Child reader = spawn({"ip", "netns", "exec", pair.a(), kProbe, "receive", domain, std::to_string(n), path});
  Child writer = spawn({"ip", "netns", "exec", pair.a(), kProbe, "send", domain, std::to_string(n), path});
  const int rr = finish(reader, 60s);
  const int rw = finish(writer, 60s);
  const auto lo1 = pair.counters(pair.a(), "lo");
  report += path + ": reader rc=" + std::to_string(rr) + " " + reader.output + "; writer rc=" + std::to_string(rw) +
            " " + writer.output + "\n";
  EXPECT_EQ(rr, 0) << report;
  EXPECT_EQ(rw, 0) << report;
  return lo1.first - lo0.first;
}

TEST(FastddsPinning, SameHostSharedMemoryCarriesTheSamples) {
  if (geteuid() != 0) GTEST_SKIP() << "needs root to create network namespaces (ip netns add); not run";
  NetnsPair ns;
  constexpr int kSamples = 4000;
  std::string report;
  const uint64_t net = exchange(ns, "net", kSamples, report);
  const uint64_t shm = exchange(ns, "shm", kSamples, report);
  std::printf("[ counters ] %d samples between two processes: lo tx +%llu packets over UDP, +%llu with shared memory\n",
              kSamples, static_cast<unsigned long long>(net), static_cast<unsigned long long>(shm));
  // Control: over UDP every sample is at least one datagram on lo (the counters see them).
  EXPECT_GE(net, static_cast<uint64_t>(kSamples)) << report;
  EXPECT_NE(report.find("TRANSPORTS udp+shm"), std::string::npos) << report;
  // With shared memory the samples do not use UDP: what stays there is mostly discovery (SPDP,
  // SEDP, liveliness: about 400 packets for this pair with 10 samples, 980 with 8000 against
  // 9100 over UDP, on the development VM).
  EXPECT_LT(shm * 3, net) << report;
}

// ---------------------------------------------------------------------------------------------

void roster_discovery(bool multicast) {
  constexpr int kCount = 12;
  const std::string domain = domain_str();
  std::vector<Child> kids;
  for (int i = 0; i < kCount; ++i) {
    std::vector<std::string> argv = {kProbe, "roster", domain, std::to_string(i), std::to_string(kCount)};
    if (!multicast) argv.push_back("nomcast");
    kids.push_back(spawn(argv, domain_env()));
    std::this_thread::sleep_for(50ms);  // staggered starts, as processes of a run start
  }
  const auto deadline = std::chrono::steady_clock::now() + 45s;
  auto all_seen = [&] {
    for (auto& k : kids) {
      drain(k);
      if (k.output.find("SEEN " + std::to_string(kCount)) == std::string::npos) return false;
    }
    return true;
  };
  while (!all_seen() && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(50ms);
  const bool ok = all_seen();
  for (auto& k : kids) kill(k.pid, SIGTERM);
  std::string report;
  for (int i = 0; i < kCount; ++i) {
    const int rc = finish(kids[static_cast<std::size_t>(i)], 15s);
    report += "participant " + std::to_string(i) + " rc=" + std::to_string(rc) + ": " + kids[i].output + "\n";
  }
  EXPECT_TRUE(ok) << report;
}

TEST(FastddsPinning, TwelveProcessesDiscoverEachOtherWithMulticastOnLo) { roster_discovery(true); }

TEST(FastddsPinning, TwelveProcessesDiscoverEachOtherWithUnicastPeersOnly) { roster_discovery(false); }

}  // namespace
