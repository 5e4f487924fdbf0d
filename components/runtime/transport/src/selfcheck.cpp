// The bus self-check (see selfcheck.hpp).
#include "tandem/transport/selfcheck.hpp"

#include <algorithm>
#include <cstdio>
#include <memory>
#include <sstream>
#include <thread>

#include "sample_plan.hpp"
#include "tandem/transport/topic_types.hpp"
#include "tandem/transport/vendor.hpp"

namespace tandem::transport {

namespace {

using Clock = std::chrono::steady_clock;

// One topic's writer, reader and checker, for one vendor pair.
class TopicRun {
 public:
  virtual ~TopicRun() = default;
  virtual bool matched() = 0;
  virtual void write_sync() = 0;
  virtual bool synced() const = 0;
  virtual void publish() = 0;
  virtual void poll() = 0;
  virtual bool complete() const = 0;
  virtual SelfCheckRow row() = 0;
};

template <class T>
class TypedRun final : public TopicRun {
 public:
  TypedRun(Participant& writer_p, Participant& reader_p, const TopicInfo& topic, const QosProfile& qos, uint64_t seed,
           detail::SamplePlan plan, SelfCheckRow row)
      : plan_(plan), seed_(seed), checker_(seed, plan), row_(std::move(row)) {
    // Reader first, so nothing depends on transient-local replay.
    reader_ = reader_p.create_reader<T>(topic.name, qos);
    writer_ = writer_p.create_writer<T>(topic.name, qos);
  }
  ~TypedRun() override {
    writer_ = Writer<T>();
    reader_ = Reader<T>();
  }
  bool matched() override {
    if (!matched_) matched_ = writer_.status().matched_readers > 0 && reader_.status().matched_writers > 0;
    return matched_;
  }
  void write_sync() override {
    try {
      writer_.write(detail::make_sync_sample<T>(seed_));
    } catch (const std::exception& e) {
      row_.error = std::string("write failed: ") + e.what();
    }
  }
  bool synced() const override { return checker_.synced(); }
  void publish() override {
    try {
      for (std::size_t i = 0; i < plan_.count; ++i) writer_.write(detail::make_sample<T>(seed_, i, plan_.instances));
    } catch (const std::exception& e) {
      row_.error = std::string("write failed: ") + e.what();
    }
  }
  void poll() override {
    reader_.take_each([&](const T& s) { checker_.consume(s); });
  }
  bool complete() const override { return checker_.complete(); }
  SelfCheckRow row() override {
    SelfCheckRow r = row_;
    r.matched = matched_;
    r.sent = plan_.count;
    r.received = checker_.received();
    r.valid = checker_.valid();
    if (r.error.empty() && !checker_.first_error().empty()) r.error = checker_.first_error();
    if (r.error.empty() && !matched_) r.error = "writer and reader did not match";
    if (r.error.empty() && !checker_.synced()) r.error = "no sync sample arrived: the planned samples were not sent";
    if (r.error.empty() && !checker_.exact())
      r.error = "received " + std::to_string(r.received) + " of " + std::to_string(r.sent);
    return r;
  }

 private:
  detail::SamplePlan plan_;
  uint64_t seed_;
  detail::SampleChecker<T> checker_;
  SelfCheckRow row_;
  Writer<T> writer_;
  Reader<T> reader_;
  bool matched_ = false;
};

// One vendor pair's participants and one TopicRun per topic. Members are destroyed in reverse
// order: the runs (writers and readers) before their participants.
struct PairRuns {
  std::unique_ptr<Participant> writer_side, reader_side;
  std::vector<std::unique_ptr<TopicRun>> runs;
};

// Creates both participants and every topic's run; throws what the vendors throw.
void open_runs(Vendor wv, Vendor rv, const SelfCheckOptions& o, const TopicTable& table, const QosProfiles& qos,
               PairRuns& p) {
  p.writer_side = make_participant(ParticipantOptions{wv, o.domain_id, "tandem_bus_check_writer", {}});
  p.reader_side = make_participant(ParticipantOptions{rv, o.domain_id, "tandem_bus_check_reader", {}});
  for (const TopicInfo& t : table.topics()) {
    const QosProfile& q = table.qos(t.name, o.mode, qos);
    SelfCheckRow row;
    row.writer = wv;
    row.reader = rv;
    row.topic = t.name;
    row.profile = q.name;
    const auto plan = detail::plan_samples(t.keyed(), q, o.samples_per_topic, o.instances);
    // Each pair and topic gets its own sample stream, so a sample can never be mistaken
    // for one of another run.
    const uint64_t seed = o.seed * 1'000'003u + static_cast<uint64_t>(wv) * 101u + static_cast<uint64_t>(rv) * 7u +
                          static_cast<uint64_t>(p.runs.size()) * 65'537u;
    with_topic_type(t.type_name, [&](auto tag) {
      using T = typename decltype(tag)::type;
      p.runs.push_back(std::make_unique<TypedRun<T>>(*p.writer_side, *p.reader_side, t, q, seed, plan, row));
    });
  }
}

// The phases of one pair's check, all bounded by `deadline`: both sides matched (dds-runtime.md
// A.2.1: reader-side matching lags writer-side matching across vendors), then a sync sample
// through (make_sync_sample says why), so that from then on nothing written is missed, even by
// volatile readers; then every planned sample written and taken until each run is complete.
void drive_runs(std::vector<std::unique_ptr<TopicRun>>& runs, Notifier& reader_notifier, Clock::time_point deadline) {
  while (Clock::now() < deadline) {
    bool all = true;
    for (auto& r : runs) all = r->matched() && all;
    if (all) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  uint64_t gen = reader_notifier.generation();
  for (bool all = false; !all && Clock::now() < deadline;) {
    all = true;
    for (auto& r : runs) {
      if (!r->matched() || r->synced()) continue;
      r->write_sync();
      all = false;
    }
    const auto next_sync = Clock::now() + std::chrono::milliseconds(50);
    while (!all && Clock::now() < next_sync) {
      gen = reader_notifier.wait_for(gen, std::chrono::milliseconds(10));
      for (auto& r : runs) r->poll();
    }
  }
  for (auto& r : runs)
    if (r->matched() && r->synced()) r->publish();
  while (Clock::now() < deadline) {
    bool all = true;
    for (auto& r : runs) {
      r->poll();
      all = all && (r->complete() || !r->matched());
    }
    if (all) break;
    gen = reader_notifier.wait_for(gen, std::chrono::milliseconds(50));
  }
  // A short grace period, so duplicates would show up as extra samples.
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  for (auto& r : runs) r->poll();
}

void check_pair(Vendor wv, Vendor rv, const SelfCheckOptions& o, const TopicTable& table, const QosProfiles& qos,
                std::vector<SelfCheckRow>& rows) {
  PairRuns p;
  try {
    open_runs(wv, rv, o, table, qos, p);
  } catch (const std::exception& e) {
    p.runs.clear();
    for (const TopicInfo& t : table.topics()) {
      SelfCheckRow r;
      r.writer = wv;
      r.reader = rv;
      r.topic = t.name;
      r.profile = t.qos_profile(o.mode);
      r.error = e.what();
      rows.push_back(r);
    }
    return;
  }
  drive_runs(p.runs, p.reader_side->notifier(), Clock::now() + o.timeout);
  for (auto& r : p.runs) rows.push_back(r->row());
}

}  // namespace

bool SelfCheckReport::ok() const {
  return !rows.empty() && std::all_of(rows.begin(), rows.end(), [](const SelfCheckRow& r) { return r.ok(); });
}

std::string SelfCheckReport::to_text() const {
  std::ostringstream o;
  o << "bus self-check: mode " << to_string(mode) << ", domain " << domain_id << ", vendors";
  for (Vendor v : vendors) o << " " << to_string(v);
  o << "\n";
  char line[512];
  std::snprintf(line, sizeof line, "%-11s %-11s %-28s %-19s %5s %9s %6s  %s\n", "writer", "reader", "topic", "profile",
                "sent", "received", "valid", "result");
  o << line;
  std::size_t good = 0;
  for (const auto& r : rows) {
    good += r.ok() ? 1 : 0;
    std::snprintf(line, sizeof line, "%-11s %-11s %-28s %-19s %5zu %9zu %6zu  %s\n", to_string(r.writer),
                  to_string(r.reader), r.topic.c_str(), r.profile.c_str(), r.sent, r.received, r.valid,
                  r.ok() ? "ok" : ("FAIL: " + r.error).c_str());
    o << line;
  }
  std::snprintf(line, sizeof line, "summary: %zu/%zu topic checks ok in %.1f s: %s\n", good, rows.size(), wall_seconds,
                ok() ? "PASS" : "FAIL");
  o << line;
  return o.str();
}

SelfCheckReport run_bus_selfcheck(const SelfCheckOptions& options) {
  const auto start = Clock::now();
  SelfCheckReport report;
  report.mode = options.mode;
  report.domain_id = options.domain_id;
  const std::vector<Vendor> compiled = available_vendors();
  report.vendors = options.vendors.empty() ? compiled : options.vendors;
  for (Vendor v : report.vendors) {
    if (std::find(compiled.begin(), compiled.end(), v) == compiled.end())
      throw TransportError(std::string("bus self-check: vendor ") + to_string(v) + " is not compiled into this binary");
  }
  const TopicTable table = options.topics_file ? load_topic_table(*options.topics_file) : default_topic_table();
  const QosProfiles qos = load_qos_or_default(options.qos_file);
  table.check_profiles(qos);

  std::vector<std::pair<Vendor, Vendor>> pairs;
  for (Vendor v : report.vendors) pairs.emplace_back(v, v);
  if (options.cross_vendor) {
    for (Vendor a : report.vendors)
      for (Vendor b : report.vendors)
        if (a != b && a != Vendor::Local && b != Vendor::Local) pairs.emplace_back(a, b);
  }
  for (auto [w, r] : pairs) check_pair(w, r, options, table, qos, report.rows);
  report.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return report;
}

}  // namespace tandem::transport
