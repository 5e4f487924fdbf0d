// Multi-process tests of the Cyclone backend, through the cyclonedds_probe helper:
// - every topic type between two processes over UDP loopback (multicast on lo, and unicast-only);
// - 13 participants in 13 processes discover each other on one domain (>= 12 required);
// - pinning: inside a network namespace that also has a veth NIC, a pinned pair of participants
//   talks over lo and sends not one packet on the veth (packet counters), while a participant
//   that names the veth address does put traffic on it (so the counters can see DDS traffic).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "test_domain.hpp"

namespace tandem {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

// A child process with a pipe to its stdin and from its stdout. The destructor kills it (by
// its pid) and reaps it if it is still running, so a failing test leaves nothing behind.
class Child {
 public:
  explicit Child(const std::vector<std::string>& argv) {
    int in[2], out[2];
    if (::pipe2(in, O_CLOEXEC) != 0 || ::pipe2(out, O_CLOEXEC) != 0) throw std::runtime_error("pipe failed");
    const std::string domain = std::to_string(test::test_domain());
    pid_ = ::fork();
    if (pid_ < 0) throw std::runtime_error("fork failed");
    if (pid_ == 0) {
      ::dup2(in[0], 0);
      ::dup2(out[1], 1);
      ::setenv("TANDEM_TEST_DOMAIN", domain.c_str(), 1);
      std::vector<char*> args;
      for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      ::execvp(args[0], args.data());
      std::perror("execvp");
      ::_exit(127);
    }
    ::close(in[0]);
    ::close(out[1]);
    in_ = in[1];
    out_ = out[0];
  }
  ~Child() {
    if (in_ >= 0) ::close(in_);
    if (pid_ > 0 && !reaped_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
    if (out_ >= 0) ::close(out_);
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  /// Reads stdout until a line starts with `prefix` (true), EOF, or the deadline (false).
  bool wait_line(const std::string& prefix, Clock::time_point deadline) {
    for (;;) {
      std::size_t pos = 0;
      while (pos < output_.size()) {
        const std::size_t nl = output_.find('\n', pos);
        if (nl == std::string::npos) break;
        if (output_.compare(pos, prefix.size(), prefix) == 0) return true;
        pos = nl + 1;
      }
      const auto now = Clock::now();
      if (now >= deadline) return false;
      pollfd p{out_, POLLIN, 0};
      const int ms = static_cast<int>(std::chrono::duration_cast<std::chrono::milliseconds>(deadline - now).count());
      if (::poll(&p, 1, std::max(1, ms)) <= 0) continue;
      char buf[512];
      const ssize_t n = ::read(out_, buf, sizeof buf);
      if (n <= 0) return false;
      output_.append(buf, static_cast<std::size_t>(n));
    }
  }
  /// Closes its stdin (the probe's signal to exit) and waits for its exit code (-1: killed).
  int finish(std::chrono::milliseconds timeout) {
    if (in_ >= 0) ::close(in_);
    in_ = -1;
    const auto deadline = Clock::now() + timeout;
    int status = 0;
    while (Clock::now() < deadline) {
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        reaped_ = true;
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      }
      std::this_thread::sleep_for(5ms);
    }
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
    reaped_ = true;
    return -1;
  }
  const std::string& output() const { return output_; }

 private:
  pid_t pid_ = -1;
  int in_ = -1, out_ = -1;
  bool reaped_ = false;
  std::string output_;
};

std::vector<std::string> probe(std::vector<std::string> args, const std::vector<std::string>& prefix = {}) {
  std::vector<std::string> v = prefix;
  v.push_back(TANDEM_CYCLONEDDS_PROBE);
  v.insert(v.end(), args.begin(), args.end());
  return v;
}

void pub_sub_every_topic(const std::vector<std::string>& net, const std::vector<std::string>& prefix = {}) {
  std::vector<std::string> sub_args = {"sub", "--seed", "11", "--count", "25"};
  std::vector<std::string> pub_args = {"pub", "--seed", "11", "--count", "25"};
  sub_args.insert(sub_args.end(), net.begin(), net.end());
  pub_args.insert(pub_args.end(), net.begin(), net.end());
  Child sub(probe(sub_args, prefix));
  Child pub(probe(pub_args, prefix));
  const auto deadline = Clock::now() + 30s;
  EXPECT_TRUE(pub.wait_line("WROTE", deadline)) << "pub: " << pub.output();
  EXPECT_TRUE(sub.wait_line("OK ", deadline)) << "sub: " << sub.output();
  EXPECT_EQ(sub.finish(5s), 0) << sub.output();
  EXPECT_EQ(pub.finish(5s), 0) << pub.output();
}

TEST(CycloneProcesses, EveryTopicBetweenTwoProcessesOverLoopback) { pub_sub_every_topic({}); }

TEST(CycloneProcesses, EveryTopicBetweenTwoProcessesUnicastOnly) { pub_sub_every_topic({"--unicast"}); }

TEST(CycloneProcesses, ThirteenParticipantsDiscoverEachOther) {
  constexpr int kCount = 13;
  for (const char* mode : {"multicast", "unicast"}) {
    SCOPED_TRACE(mode);
    std::vector<std::unique_ptr<Child>> kids;
    for (int i = 0; i < kCount; ++i) {
      std::vector<std::string> a = {"mesh", "--id", std::to_string(i), "--expect", std::to_string(kCount),
                                    "--timeout-ms", "30000"};
      if (std::string(mode) == "unicast") a.push_back("--unicast");
      kids.push_back(std::make_unique<Child>(probe(a)));
    }
    const auto deadline = Clock::now() + 40s;
    for (int i = 0; i < kCount; ++i)
      EXPECT_TRUE(kids[i]->wait_line("SEEN-ALL", deadline)) << "participant " << i << ": " << kids[i]->output();
    for (auto& k : kids) EXPECT_EQ(k->finish(10s), 0) << k->output();
  }
}

// ---- pinning, proven in a network namespace ----

int sh(const std::string& cmd) {
  const int rc = std::system((cmd + " >/dev/null 2>&1").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string capture(const std::string& cmd) {
  std::string out;
  if (FILE* f = ::popen(cmd.c_str(), "r")) {
    char buf[4096];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) out.append(buf, n);
    ::pclose(f);
  }
  return out;
}

struct Counters {
  uint64_t rx_packets = 0, tx_packets = 0;
};

// /proc/net/dev as seen inside namespace `ns`.
std::map<std::string, Counters> read_counters(const std::string& ns) {
  std::map<std::string, Counters> m;
  std::istringstream in(capture("ip netns exec " + ns + " cat /proc/net/dev"));
  std::string line;
  while (std::getline(in, line)) {
    const auto colon = line.find(':');
    if (colon == std::string::npos || line.find('|') != std::string::npos) continue;
    std::string name = line.substr(0, colon);
    name.erase(0, name.find_first_not_of(' '));
    std::istringstream f(line.substr(colon + 1));
    uint64_t v[16] = {};
    for (auto& x : v) f >> x;
    m[name] = Counters{v[1], v[9]};
  }
  return m;
}

// Two namespaces joined by a veth pair: "in" (lo + vA 10.231.0.1/24) where the participants run,
// and "out" (vB 10.231.0.2/24), the outside world. IPv6 is off so that nothing but DDS could
// ever move the counters. Removed in the destructor, and stale ones of dead test processes at
// construction, so a failure (even a kill) does not leave namespaces behind for long.
class NetnsPair {
 public:
  NetnsPair() {
    remove_stale();
    const std::string tag = "tandem-cyc-" + std::to_string(::getpid());
    in_ = tag + "-in";
    out_ = tag + "-out";
    for (const std::string& cmd : {
             "ip netns add " + in_,
             "ip netns add " + out_,
             "ip netns exec " + in_ + " sysctl -qw net.ipv6.conf.all.disable_ipv6=1 net.ipv6.conf.default.disable_ipv6=1",
             "ip netns exec " + out_ + " sysctl -qw net.ipv6.conf.all.disable_ipv6=1 net.ipv6.conf.default.disable_ipv6=1",
             "ip -n " + in_ + " link set lo up",
             "ip -n " + in_ + " link add vA type veth peer name vB netns " + out_,
             "ip -n " + in_ + " addr add 10.231.0.1/24 dev vA",
             "ip -n " + out_ + " addr add 10.231.0.2/24 dev vB",
             "ip -n " + in_ + " link set vA up",
             "ip -n " + out_ + " link set vB up",
         }) {
      if (sh(cmd) != 0) {
        error_ = "setup command failed: " + cmd;
        return;
      }
    }
  }
  ~NetnsPair() {
    sh("ip netns del " + in_);
    sh("ip netns del " + out_);
  }
  const std::string& error() const { return error_; }
  const std::string& in() const { return in_; }
  const std::string& out() const { return out_; }
  std::vector<std::string> exec_in() const { return {"ip", "netns", "exec", in_}; }

 private:
  static void remove_stale() {
    std::istringstream list(capture("ip netns list"));
    std::string line;
    while (std::getline(list, line)) {
      const std::string name = line.substr(0, line.find(' '));
      unsigned long pid = 0;
      if (std::sscanf(name.c_str(), "tandem-cyc-%lu-", &pid) == 1 && pid > 0 &&
          ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH)
        sh("ip netns del " + name);
    }
  }
  std::string in_, out_, error_;
};

TEST(CyclonePinning, PinnedParticipantsSendNothingOnTheVeth) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root to create network namespaces (ip netns add); not run";
  if (sh("ip -V") != 0) GTEST_SKIP() << "iproute2 'ip' not found; not run";
  NetnsPair ns;
  ASSERT_TRUE(ns.error().empty()) << ns.error();
  std::this_thread::sleep_for(300ms);  // let the links settle
  const auto in0 = read_counters(ns.in());
  const auto out0 = read_counters(ns.out());
  ASSERT_TRUE(in0.count("vA") && in0.count("lo") && out0.count("vB")) << capture("ip netns exec " + ns.in() + " cat /proc/net/dev");

  // Pinned (the defaults): every topic type between two processes, over lo.
  pub_sub_every_topic({}, ns.exec_in());
  const auto in1 = read_counters(ns.in());
  const auto out1 = read_counters(ns.out());
  std::cout << "pinned run: lo tx +" << in1.at("lo").tx_packets - in0.at("lo").tx_packets << " packets, vA tx +"
            << in1.at("vA").tx_packets - in0.at("vA").tx_packets << ", vB rx +"
            << out1.at("vB").rx_packets - out0.at("vB").rx_packets << std::endl;
  EXPECT_GT(in1.at("lo").tx_packets - in0.at("lo").tx_packets, 100u) << "the pinned pair did not talk over lo";
  EXPECT_EQ(in1.at("vA").tx_packets - in0.at("vA").tx_packets, 0u) << "a pinned participant sent on the veth";
  EXPECT_EQ(out1.at("vB").rx_packets - out0.at("vB").rx_packets, 0u) << "packets arrived outside";

  // Control: a participant that names the veth address (multicast on it) is seen by the same
  // counters within a few seconds; without this the check above could never fail.
  Child unpinned(probe({"mesh", "--id", "0", "--expect", "2", "--interface", "10.231.0.1", "--timeout-ms", "8000"},
                       ns.exec_in()));
  bool seen = false;
  const auto deadline = Clock::now() + 8s;
  while (!seen && Clock::now() < deadline) {
    std::this_thread::sleep_for(100ms);
    seen = read_counters(ns.in()).at("vA").tx_packets > in1.at("vA").tx_packets &&
           read_counters(ns.out()).at("vB").rx_packets > out1.at("vB").rx_packets;
  }
  std::cout << "control (interface 10.231.0.1): vA tx +"
            << read_counters(ns.in()).at("vA").tx_packets - in1.at("vA").tx_packets << ", vB rx +"
            << read_counters(ns.out()).at("vB").rx_packets - out1.at("vB").rx_packets << std::endl;
  EXPECT_TRUE(seen) << "a participant on 10.231.0.1 put no packet on the veth: the counters prove nothing";
  unpinned.finish(100ms);  // still waiting for a peer that never comes: killed
}

}  // namespace
}  // namespace tandem
