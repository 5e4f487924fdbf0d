// The cross-vendor wire matrix (tests/interop/wire_matrix.json), run as separate processes.
//
// WireMatrixData.*: the matrix itself is checked (valid, covers every topic in both directions
// with both profile libraries, has a deliberate mismatch, and every expected outcome follows
// from the profiles' request-vs-offered rules).
// WireMatrix.Row/<row>: one ctest entry per expanded row. The driver starts the subscriber
// probe, then the publisher probe, relays the subscriber's "MATCHED" to the publisher as "go"
// (dds-runtime.md A.2.1: the reader side matches up to ~1 s after the writer side across
// vendors, so nothing is written before both sides have matched) and its "SYNCED" as
// "synced" (a sync sample got through, so the reliable session is up: tandem_wire_probe.cpp),
// and closes the publisher's stdin once the subscriber has finished. Every row has a bounded time; on timeout both
// children are killed.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "sample_plan.hpp"
#include "tandem/transport/qos_loader.hpp"
#include "tandem/transport/qos_rules.hpp"
#include "tandem/transport/topics.hpp"
#include "tandem/transport/vendor.hpp"
#include "test_domain.hpp"

namespace tandem::test {
namespace {

using transport::QosProfile;
using transport::Vendor;

struct Row {
  std::string id;  // gtest name
  std::string writer, reader, topic, writer_profile, reader_profile, expect, mode;
  std::size_t count = 0, instances = 1;
  uint64_t seed = 0;
  double timeout_s = 20;
  std::string error;  // the matrix file is invalid: this says why
};

std::string sanitize(const std::string& s) {
  std::string out;
  for (char c : s) {
    const char x = std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
    if (x != '_' || out.empty() || out.back() != '_') out += x;
  }
  return out;
}

using nlohmann::json;

// A matrix error; load_matrix turns it into the one invalid row.
struct BadMatrix : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Row `r` (number `index`, from 1) expanded to one row per topic, without count and instances.
std::vector<Row> expand_row(const json& r, const json& d, const std::string& where, std::size_t index) {
  for (const auto& [k, v] : r.items()) {
    static const std::set<std::string> known{"writer", "reader", "topics", "mode", "topic", "writer_profile",
                                             "reader_profile", "expect", "why", "count"};
    if (!known.count(k)) throw BadMatrix(where + ": unknown field '" + k + "'");
  }
  Row base;
  base.writer = r.at("writer").get<std::string>();
  base.reader = r.at("reader").get<std::string>();
  base.expect = r.at("expect").get<std::string>();
  for (const std::string& v : {base.writer, base.reader}) {
    if (v != "fastdds" && v != "cyclonedds")
      throw BadMatrix(where + ": vendor '" + v + "' (a wire row needs fastdds or cyclonedds: separate processes)");
  }
  if (base.expect != "delivered" && base.expect != "no_match") throw BadMatrix(where + ": expect must be delivered or no_match");
  base.seed = d.at("seed").get<uint64_t>() + index * 1000;
  base.timeout_s = base.expect == "no_match" ? d.at("no_match_timeout_s").get<double>() : d.at("timeout_s").get<double>();
  const auto& topics = transport::default_topic_table();
  std::vector<Row> expanded;
  if (r.contains("topics")) {
    if (r["topics"] != "all" || !r.contains("mode") || r.contains("topic"))
      throw BadMatrix(where + ": use \"topics\": \"all\" with a \"mode\", or one \"topic\" with two profiles");
    const auto mode = transport::parse_run_mode(r["mode"].get<std::string>());
    if (!mode) throw BadMatrix(where + ": unknown mode");
    for (const auto& t : topics.topics()) {
      Row x = base;
      x.mode = transport::to_string(*mode);
      x.topic = t.name;
      x.writer_profile = x.reader_profile = t.qos_profile(*mode);
      expanded.push_back(x);
    }
  } else {
    Row x = base;
    x.topic = r.at("topic").get<std::string>();
    x.writer_profile = r.at("writer_profile").get<std::string>();
    x.reader_profile = r.at("reader_profile").get<std::string>();
    if (!topics.find(x.topic)) throw BadMatrix(where + ": unknown topic '" + x.topic + "'");
    expanded.push_back(x);
  }
  return expanded;
}

// Sets x's count, instances and id. Both probes must derive the same sample stream: instances
// and count within both profiles' guarantees.
void plan_row(Row& x, const json& d, std::size_t wanted, const std::string& where) {
  const auto& profiles = transport::default_qos_profiles();
  const QosProfile* wq = profiles.find(x.writer_profile);
  const QosProfile* rq = profiles.find(x.reader_profile);
  if (!wq || !rq) throw BadMatrix(where + ": unknown profile in " + x.writer_profile + " / " + x.reader_profile);
  const bool keyed = transport::default_topic_table().at(x.topic).keyed();
  std::size_t inst = d.at("instances").get<std::size_t>();
  const auto wp = transport::detail::plan_samples(keyed, *wq, wanted, inst);
  const auto rp = transport::detail::plan_samples(keyed, *rq, wanted, inst);
  inst = std::min(wp.instances, rp.instances);
  x.count = std::min(transport::detail::plan_samples(keyed, *wq, wanted, inst).count,
                     transport::detail::plan_samples(keyed, *rq, wanted, inst).count);
  x.instances = keyed ? std::min(inst, std::max<std::size_t>(x.count, 1)) : 1;
  x.id = sanitize(x.writer + "_to_" + x.reader + "_" +
                  (x.mode.empty() ? x.writer_profile + "_vs_" + x.reader_profile : x.mode) + "_" +
                  x.topic.substr(x.topic.find('/') + 1));
}

// Reads and expands the matrix; a bad file becomes one row whose `error` says why.
std::vector<Row> load_matrix() {
  const std::string path = TANDEM_WIRE_MATRIX;
  auto bad = [&](const std::string& why) { return std::vector<Row>{Row{"invalid_matrix", {}, {}, {}, {}, {}, {}, {}, 0, 1, 0, 0, path + ": " + why}}; };
  std::ifstream in(path);
  if (!in) return bad("cannot open");
  json doc;
  try {
    doc = json::parse(in);
  } catch (const std::exception& e) {
    return bad(std::string("malformed JSON: ") + e.what());
  }
  try {
    const json& d = doc.at("defaults");
    std::vector<Row> rows;
    std::size_t index = 0;
    for (const json& r : doc.at("rows")) {
      const std::string where = "rows[" + std::to_string(index++) + "]";
      std::vector<Row> expanded = expand_row(r, d, where, index);
      const std::size_t wanted = r.contains("count") ? r["count"].get<std::size_t>() : d.at("count").get<std::size_t>();
      for (Row& x : expanded) {
        plan_row(x, d, wanted, where);
        rows.push_back(x);
      }
    }
    std::set<std::string> ids;
    for (const Row& x : rows)
      if (!ids.insert(x.id).second) return bad("row " + x.id + " appears twice");
    return rows;
  } catch (const std::exception& e) {
    return bad(e.what());
  }
}

// gtest prints parameters of failing tests: the row id, not its bytes.
void PrintTo(const Row& r, std::ostream* os) { *os << r.id; }

const std::vector<Row>& matrix() {
  static const std::vector<Row> rows = load_matrix();
  return rows;
}

// --- the data ---------------------------------------------------------------------------------

TEST(WireMatrixData, FileIsValid) {
  for (const Row& r : matrix()) EXPECT_TRUE(r.error.empty()) << r.error;
}

TEST(WireMatrixData, CoversEveryTopicInBothDirectionsWithBothLibraries) {
  std::set<std::tuple<std::string, std::string, std::string, std::string>> delivered;  // w, r, topic, library
  for (const Row& r : matrix()) {
    if (r.expect != "delivered") continue;
    const std::string lib = r.writer_profile.substr(0, r.writer_profile.find("::"));
    if (lib == r.reader_profile.substr(0, r.reader_profile.find("::"))) {
      delivered.insert({r.writer, r.reader, r.topic, lib});
    }
  }
  for (const auto& t : transport::default_topic_table().topics()) {
    for (const auto& [w, rd] : {std::pair{"fastdds", "cyclonedds"}, std::pair{"cyclonedds", "fastdds"}}) {
      for (const char* lib : {"lockstep", "async"}) {
        EXPECT_TRUE(delivered.count({w, rd, t.name, lib})) << t.name << " " << w << " -> " << rd << " " << lib;
      }
    }
  }
}

TEST(WireMatrixData, HasDeliberateMismatchesInBothDirections) {
  std::set<std::pair<std::string, std::string>> dirs;
  for (const Row& r : matrix())
    if (r.expect == "no_match") dirs.insert({r.writer, r.reader});
  EXPECT_TRUE(dirs.count({"fastdds", "cyclonedds"}));
  EXPECT_TRUE(dirs.count({"cyclonedds", "fastdds"}));
}

TEST(WireMatrixData, ExpectationsFollowFromTheProfiles) {
  const auto& profiles = transport::default_qos_profiles();
  for (const Row& r : matrix()) {
    if (!r.error.empty()) continue;
    const auto why = transport::rxo_mismatch(profiles.at(r.writer_profile), profiles.at(r.reader_profile));
    EXPECT_EQ(r.expect == "no_match", why.has_value())
        << r.id << ": expects " << r.expect << " but the profiles say " << (why ? *why : std::string("compatible"));
    if (r.expect == "delivered") {
      EXPECT_GT(r.count, 0u) << r.id;
    }
  }
}

// --- the rows: two processes each -------------------------------------------------------------

struct Child {
  pid_t pid = -1;
  int stdin_fd = -1;
  int stdout_fd = -1;
  std::string out;
  bool exited = false;
  int status = 0;

  void close_stdin() {
    if (stdin_fd >= 0) ::close(stdin_fd);
    stdin_fd = -1;
  }
  bool reap() {
    if (!exited && pid > 0 && ::waitpid(pid, &status, WNOHANG) == pid) exited = true;
    return exited;
  }
  void drain() {
    char buf[4096];
    for (;;) {
      const ssize_t n = stdout_fd >= 0 ? ::read(stdout_fd, buf, sizeof buf) : 0;
      if (n <= 0) break;
      out.append(buf, static_cast<std::size_t>(n));
    }
  }
  int exit_code() const { return exited && WIFEXITED(status) ? WEXITSTATUS(status) : -1; }
  std::string result_line() const {
    const auto p = out.find("RESULT");
    return p == std::string::npos ? "(no RESULT line)" : out.substr(p, out.find('\n', p) - p);
  }
  ~Child() {
    if (pid > 0 && !exited) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
    }
    close_stdin();
    if (stdout_fd >= 0) ::close(stdout_fd);
  }
};

void spawn(Child& c, const std::vector<std::string>& args, bool with_stdin) {
  int out[2], in[2] = {-1, -1};
  ASSERT_EQ(::pipe2(out, O_CLOEXEC), 0);
  if (with_stdin) {
    ASSERT_EQ(::pipe2(in, O_CLOEXEC), 0);
  }
  c.pid = ::fork();
  ASSERT_GE(c.pid, 0);
  if (c.pid == 0) {
    ::dup2(out[1], STDOUT_FILENO);
    if (with_stdin) {
      ::dup2(in[0], STDIN_FILENO);
    } else {
      const int devnull = ::open("/dev/null", O_RDONLY);
      ::dup2(devnull, STDIN_FILENO);
    }
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(out[1]);
  c.stdout_fd = out[0];
  ::fcntl(c.stdout_fd, F_SETFL, O_NONBLOCK);
  if (with_stdin) {
    ::close(in[0]);
    c.stdin_fd = in[1];
  }
}

std::vector<std::string> probe_args(const Row& r, const char* role, uint32_t domain) {
  const bool pub = std::string(role) == "pub";
  return {TANDEM_WIRE_PROBE,
          role,
          "--dds",
          pub ? r.writer : r.reader,
          "--topic",
          r.topic,
          "--profile",
          pub ? r.writer_profile : r.reader_profile,
          "--count",
          std::to_string(r.count),
          "--instances",
          std::to_string(r.instances),
          "--seed",
          std::to_string(r.seed),
          "--domain",
          std::to_string(domain),
          "--timeout-s",
          std::to_string(r.timeout_s),
          "--expect",
          r.expect,
          "--handshake"};
}

class WireMatrix : public testing::TestWithParam<Row> {};

TEST_P(WireMatrix, Row) {
  const Row& r = GetParam();
  ASSERT_TRUE(r.error.empty()) << r.error;
  const auto vs = transport::available_vendors();
  for (const std::string& v : {r.writer, r.reader}) {
    if (std::find(vs.begin(), vs.end(), *transport::parse_vendor(v)) == vs.end())
      GTEST_SKIP() << v << " is not built into this tree: the row cannot run";
  }
  ::signal(SIGPIPE, SIG_IGN);
  const uint32_t domain = test_domain();
  const auto start = std::chrono::steady_clock::now();
  const auto deadline = start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                    std::chrono::duration<double>(r.timeout_s + 10));
  Child sub, pub;
  spawn(sub, probe_args(r, "sub", domain), false);
  spawn(pub, probe_args(r, "pub", domain), true);
  bool go_sent = false, synced_sent = false;
  bool timed_out = false;
  while (!(sub.reap() && pub.reap())) {
    if (std::chrono::steady_clock::now() > deadline) {
      timed_out = true;
      break;
    }
    pollfd fds[2] = {{sub.stdout_fd, POLLIN, 0}, {pub.stdout_fd, POLLIN, 0}};
    ::poll(fds, 2, 20);
    sub.drain();
    pub.drain();
    if (!go_sent && sub.out.find("MATCHED\n") != std::string::npos && pub.stdin_fd >= 0) {
      go_sent = ::write(pub.stdin_fd, "go\n", 3) == 3;
    }
    if (go_sent && !synced_sent && sub.out.find("SYNCED\n") != std::string::npos && pub.stdin_fd >= 0) {
      synced_sent = ::write(pub.stdin_fd, "synced\n", 7) == 7;
    }
    if (sub.reap()) pub.close_stdin();  // the reader is done: the writer may leave
  }
  sub.drain();
  pub.drain();
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("row %s (%.2f s)\n  %s\n  %s\n", r.id.c_str(), secs, sub.result_line().c_str(), pub.result_line().c_str());
  ASSERT_FALSE(timed_out) << "row exceeded " << r.timeout_s + 10 << " s; children killed\nsub:\n" << sub.out << "\npub:\n" << pub.out;
  EXPECT_EQ(sub.exit_code(), 0) << sub.out;
  EXPECT_EQ(pub.exit_code(), 0) << pub.out;
  EXPECT_NE(sub.result_line().find("outcome=" + r.expect), std::string::npos) << sub.result_line();
}

INSTANTIATE_TEST_SUITE_P(Rows, WireMatrix, testing::ValuesIn(matrix()),
                         [](const testing::TestParamInfo<Row>& info) { return info.param.id; });

}  // namespace
}  // namespace tandem::test
