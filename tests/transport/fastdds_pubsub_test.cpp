// Real publish/subscribe over the Fast DDS backend, for every topic of idl/topics.json: a writer
// participant and a reader participant (pinned to loopback, same-host paths off: no
// intraprocess delivery, no shared memory, so the samples are serialised and go through UDP on lo), random samples plus one maximum-size sample,
// all delivered bit-exact and in order. One ctest entry per topic.
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "backends.hpp"
#include "fastdds_test_util.hpp"
#include "tandem/msg/messages.hpp"
#include "tandem/transport/random_sample.hpp"
#include "tandem/transport/transport.hpp"
#include "tandem/transport/vendor.hpp"
#include "test_domain.hpp"

namespace {

using namespace tandem;
using namespace std::chrono_literals;

struct TopicRow {
  std::string name;
  std::string type;
};
void PrintTo(const TopicRow& r, std::ostream* os) { *os << r.name << " (" << r.type << ")"; }

std::vector<TopicRow> load_topics() {
  std::ifstream f(TANDEM_TOPICS_JSON);
  if (!f) throw std::runtime_error(std::string("cannot open ") + TANDEM_TOPICS_JSON);
  const auto j = nlohmann::json::parse(f);
  std::vector<TopicRow> rows;
  for (const auto& t : j.at("topics")) rows.push_back({t.at("name").get<std::string>(), t.at("type").get<std::string>()});
  return rows;
}

constexpr int kRandomSamples = 40;

template <class T>
void pubsub(const TopicRow& row) {
  transport::ParticipantOptions opt;
  opt.vendor = transport::Vendor::FastDds;
  opt.domain_id = test::test_domain();
  opt.network.same_host_shared_memory = false;  // the network path, serialised
  opt.name = "fastdds_pubsub_writer";
  auto pw = transport::make_fastdds_participant(opt);
  opt.name = "fastdds_pubsub_reader";
  auto pr = transport::make_fastdds_participant(opt);

  const auto qos = test::reliable_tl(kRandomSamples + 1);
  auto reader = pr->create_reader<T>(row.name, qos);
  auto writer = pw->create_writer<T>(row.name, qos);
  ASSERT_TRUE(test::wait_until([&] { return writer.status().matched_readers == 1 && reader.status().matched_writers == 1; },
                               10s))
      << "no match on " << row.name;
  EXPECT_EQ(reader.status().alive_writers, 1) << "a matched writer with an infinite lease is alive";

  std::mt19937_64 rng(std::hash<std::string>{}(row.name));
  std::vector<T> sent(kRandomSamples + 1);
  for (int i = 0; i < kRandomSamples; ++i) transport::fill_random(sent[i], rng);
  test::fill_max(sent[kRandomSamples], rng);  // the largest sample the IDL allows
  for (auto& s : sent) test::set_keys(s, 3);  // one instance: per-instance order is write order

  std::vector<T> got;
  const uint64_t gen0 = pr->notifier().generation();
  for (const auto& s : sent) writer.write(s);
  // Wake-ups come from the reader listener through the participant's Notifier.
  uint64_t seen = gen0;
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (got.size() < sent.size() && std::chrono::steady_clock::now() < deadline) {
    seen = pr->notifier().wait_for(seen, 200ms);
    for (auto& s : reader.take()) got.push_back(std::move(s));
  }
  EXPECT_GT(pr->notifier().generation(), gen0) << "the reader never signalled the Notifier";
  ASSERT_EQ(got.size(), sent.size()) << row.name << ": samples missing";
  for (std::size_t i = 0; i < sent.size(); ++i) EXPECT_TRUE(transport::bit_equal(sent[i], got[i])) << row.name << " sample " << i;
  EXPECT_EQ(reader.status().samples_rejected_total, 0);
  EXPECT_EQ(reader.status().samples_lost_total, 0);
}

class FastddsPubSub : public ::testing::TestWithParam<TopicRow> {};

TEST_P(FastddsPubSub, EverySampleArrivesBitExact) {
  const TopicRow& row = GetParam();
  bool dispatched = false;
  std::apply(
      [&](auto... t) {
        (
            [&] {
              using T = decltype(t);
              if (!dispatched && row.type == T::kTypeName) {
                dispatched = true;
                pubsub<T>(row);
              }
            }(),
            ...);
      },
      msg::TopicTypes{});
  EXPECT_TRUE(dispatched) << "topics.json type " << row.type << " is not a topic type of the IDL";
}

INSTANTIATE_TEST_SUITE_P(Topics, FastddsPubSub, ::testing::ValuesIn(load_topics()),
                         [](const ::testing::TestParamInfo<TopicRow>& info) {
                           std::string n = info.param.name;
                           for (char& c : n)
                             if (!isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

}  // namespace
