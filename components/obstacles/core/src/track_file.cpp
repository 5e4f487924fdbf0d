#include "tandem/obstacles/track_file.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tandem/common/json_reader.hpp"

namespace tandem::obstacles {

namespace {

constexpr const char* kColumns[] = {"t_s", "source_id", "track_id", "x_m",  "y_m",  "z_m",     "vx_m_s",
                                    "vy_m_s", "vz_m_s", "ex_m",  "ey_m", "ez_m", "stamp_s", "valid_s"};
constexpr std::size_t kRequired = 12, kAll = 14;

int64_t seconds_to_ns(double s) { return static_cast<int64_t>(std::llround(s * 1e9)); }

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

TrackFileError field_error(const std::string& where, const std::string& field, const std::string& what) {
  return TrackFileError(where + ": field " + field + ": " + what);
}

/// A row's times in seconds as written: the row's time, its stamp and how long it stays valid.
struct RowTimes {
  double t_s = 0, stamp_s = 0, valid_s = 1.0;
};

/// A JSON-lines row ({"t_s": ..., "source_id": ..., ...}); t_s optional (default 0) unless
/// `t_s_required`.
RowTimes read_json_row(const std::string& text, const std::string& where, TrackRow& row, bool t_s_required = true) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // parse_error, and out_of_range for a number like 1e400
    throw TrackFileError(where + ": invalid JSON: " + e.what());
  }
  try {
    config::JsonReader r(j, where);
    auto vec = [&](const std::string& key, bool required) {
      Eigen::Vector3d v = Eigen::Vector3d::Zero();
      if (!required && !r.has(key)) return v;
      auto a = r.child(key);
      if (a.array_size() != 3) a.fail("expected 3 numbers");
      for (std::size_t i = 0; i < 3; ++i) v[static_cast<Eigen::Index>(i)] = a.element(i).as_number_in(-1e300, 1e300);
      return v;
    };
    RowTimes t;
    t.t_s = t_s_required ? r.number_in("t_s", 0.0, 1e7) : r.number_in("t_s", 0.0, 1e7, 0.0);
    row.source_id = static_cast<uint32_t>(r.integer_in("source_id", 0, 4294967295LL));
    row.track_id = static_cast<uint32_t>(r.integer_in("track_id", 0, 4294967295LL));
    row.p_world_m = vec("p_world_m", true);
    row.v_world_m_s = vec("v_world_m_s", false);
    row.extent_m = vec("extent_m", false);
    t.stamp_s = r.number_in("stamp_s", -1e7, 1e7, t.t_s);
    t.valid_s = r.number_in("valid_s", 0.0, 1e7, 1.0);
    r.done();
    return t;
  } catch (const config::ConfigError& e) {
    throw TrackFileError(e.what());
  }
}

/// A CSV row in the columns kColumns; nullopt for the header line, which must name the columns
/// in their order.
std::optional<RowTimes> read_csv_row(const std::string& text, const std::string& where, TrackRow& row) {
  std::vector<std::string> cells;
  std::stringstream ss(text);
  std::string cell;
  while (std::getline(ss, cell, ',')) cells.push_back(trim(cell));
  if (!text.empty() && text.back() == ',') cells.emplace_back();
  if (cells[0] == "t_s") {
    for (std::size_t i = 0; i < cells.size(); ++i)
      if (i >= kAll || cells[i] != kColumns[i])
        throw field_error(where, std::to_string(i + 1),
                          "header column '" + cells[i] + "', expected '" + (i < kAll ? kColumns[i] : "(none)") + "'");
    return std::nullopt;
  }
  if (cells.size() < kRequired || cells.size() > kAll)
    throw TrackFileError(where + ": " + std::to_string(cells.size()) + " fields, expected " + std::to_string(kRequired) +
                         " to " + std::to_string(kAll) + " (" + kColumns[0] + ",...)");
  auto number = [&](std::size_t i) {
    const std::string& c = cells[i];
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(c.c_str(), &end);
    if (c.empty() || end != c.c_str() + c.size()) throw field_error(where, kColumns[i], "'" + c + "' is not a number");
    return v;
  };
  auto integer = [&](std::size_t i) {
    const std::string& c = cells[i];
    char* end = nullptr;
    errno = 0;
    const unsigned long long v = std::strtoull(c.c_str(), &end, 10);
    if (c.empty() || c[0] == '-' || end != c.c_str() + c.size() || errno == ERANGE || v > 0xffffffffULL)
      throw field_error(where, kColumns[i], "'" + c + "' is not an unsigned 32-bit integer");
    return static_cast<uint32_t>(v);
  };
  RowTimes t;
  t.t_s = number(0);
  if (!std::isfinite(t.t_s) || t.t_s < 0) throw field_error(where, "t_s", "must be a finite time >= 0");
  row.source_id = integer(1);
  row.track_id = integer(2);
  for (int a = 0; a < 3; ++a) {
    row.p_world_m[a] = number(3 + a);
    row.v_world_m_s[a] = number(6 + a);
    row.extent_m[a] = number(9 + a);
  }
  t.stamp_s = cells.size() > 12 ? number(12) : t.t_s;
  if (!std::isfinite(t.stamp_s)) throw field_error(where, "stamp_s", "must be finite");
  if (cells.size() > 13) {
    t.valid_s = number(13);
    if (!std::isfinite(t.valid_s) || t.valid_s < 0) throw field_error(where, "valid_s", "must be a finite duration >= 0");
  }
  return t;
}

}  // namespace

std::optional<TrackRow> TrackReader::next() {
  std::string raw;
  while (std::getline(in_, raw)) {
    ++line_;
    const std::string text = trim(raw);
    if (text.empty() || text[0] == '#') continue;
    const std::string where = name_ + ":" + std::to_string(line_);
    TrackRow row;
    row.line = line_;
    const std::optional<RowTimes> t = text[0] == '{' ? read_json_row(text, where, row) : read_csv_row(text, where, row);
    if (!t) continue;  // the CSV header
    row.t_ns = seconds_to_ns(t->t_s);
    if (row.t_ns < last_t_ns_)
      throw field_error(where, "t_s",
                        "goes back in time (" + std::to_string(t->t_s) + " s after " + std::to_string(last_t_ns_ * 1e-9) + " s)");
    last_t_ns_ = row.t_ns;
    row.stamp_ns = seconds_to_ns(t->stamp_s);
    row.valid_ns = seconds_to_ns(t->valid_s);
    return row;
  }
  return std::nullopt;
}

TrackRow read_json_track(const std::string& text, const std::string& where) {
  TrackRow row;
  const RowTimes t = read_json_row(trim(text), where, row, /*t_s_required=*/false);
  row.t_ns = seconds_to_ns(t.t_s);
  row.stamp_ns = seconds_to_ns(t.stamp_s);
  row.valid_ns = seconds_to_ns(t.valid_s);
  return row;
}

std::vector<TrackRow> read_track_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw TrackFileError(path + ": cannot open file");
  TrackReader reader(in, path);
  std::vector<TrackRow> rows;
  while (auto r = reader.next()) rows.push_back(*r);
  return rows;
}

std::vector<TrackRow> constant_velocity_rows(uint32_t source_id, uint32_t track_id, const Eigen::Vector3d& p0_world_m,
                                             const Eigen::Vector3d& v_world_m_s, const Eigen::Vector3d& extent_m,
                                             double rate_hz, double duration_s, double valid_s) {
  std::vector<TrackRow> rows;
  const auto n = static_cast<int64_t>(std::floor(duration_s * rate_hz + 1e-9));
  for (int64_t i = 0; i <= n; ++i) {
    TrackRow r;
    r.line = static_cast<std::size_t>(i + 1);
    r.t_ns = static_cast<int64_t>(std::llround(static_cast<double>(i) * 1e9 / rate_hz));
    const double t_s = static_cast<double>(r.t_ns) * 1e-9;
    r.source_id = source_id;
    r.track_id = track_id;
    r.p_world_m = p0_world_m + v_world_m_s * t_s;
    r.v_world_m_s = v_world_m_s;
    r.extent_m = extent_m;
    r.stamp_ns = r.t_ns;
    r.valid_ns = seconds_to_ns(valid_s);
    rows.push_back(r);
  }
  return rows;
}

}  // namespace tandem::obstacles
