// Helpers shared by the transport tests: bounded waits (no test can hang), vendor names for
// parameterised tests, and small QoS builders.
#pragma once
#include <gtest/gtest.h>

#include <cctype>
#include <chrono>
#include <string>
#include <thread>

#include "tandem/transport/transport.hpp"
#include "tandem/transport/vendor.hpp"
#include "test_domain.hpp"

namespace tandem::test {

/// Polls `done` every 5 ms until it holds or `timeout` passes; returns its last value.
template <class Pred>
bool wait_until(Pred done, std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() >= until) return done();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

struct VendorParamName {
  std::string operator()(const testing::TestParamInfo<transport::Vendor>& info) const {
    return transport::to_string(info.param);
  }
};

/// A participant of `vendor` on this process's test domain.
inline std::unique_ptr<transport::Participant> make_test_participant(transport::Vendor vendor, const std::string& name) {
  return transport::make_participant(transport::ParticipantOptions{vendor, test_domain(), name, {}});
}

/// Reliable, KEEP_LAST depth, the given durability, everything else unlimited/infinite.
inline transport::QosProfile reliable_qos(int32_t depth, transport::Durability durability, const std::string& name) {
  transport::QosProfile q;
  q.name = name;
  q.reliability = transport::Reliability::Reliable;
  q.history = transport::HistoryKind::KeepLast;
  q.history_depth = depth;
  q.durability_service_depth = depth;
  q.durability = durability;
  return q;
}

/// A topic name unique to the running test and a role, so no two tests share a topic.
inline std::string unique_topic(const std::string& role) {
  const auto* info = testing::UnitTest::GetInstance()->current_test_info();
  std::string name = std::string("tandem_test/") + info->test_suite_name() + "/" + info->name() + "/" + role;
  for (char& c : name)
    if (c != '/' && c != '_' && !std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return name;
}

}  // namespace tandem::test
