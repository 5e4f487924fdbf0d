// Campaigns (scenarios/wind-sweep.json, scenarios/gust-monte-carlo.json; docs/campaigns.md):
// many runs of one scenario that differ in values at scenario paths (the paths `--set` takes),
// and what is measured across them. Plain data and pure functions, no process or clock:
//  - the loader is as strict as the scenario's (an unknown key, a missing key, a wrong type or
//    a bad value names the file and the JSON path), and every parameter and `set` path is
//    checked against the base scenario before any run starts;
//  - the points: the Cartesian product of the grid parameters (`values`, `linspace`; the first
//    parameter varies slowest), each cell `samples` times; point i gets the seed
//    point_seed(campaign seed, i), and its distribution parameters (`uniform`, `normal`,
//    `lognormal`, `choice`) are drawn, in file order, from a generator seeded with it alone, so
//    a point can be rerun by itself;
//  - the measures come from a run's summary.json (dotted paths) or from expressions over
//    earlier measures; the failure predicate is an expression too; an aborted run always fails;
//  - the aggregation (per grid cell: mean, spread, quantiles, failure fraction; optionally a
//    knee along one grid parameter) reads only per-point results, so its output does not depend
//    on which engine (tandem campaign --executor local|slurm) ran the points.
#pragma once
#include <cstdint>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace tandem::scenario {

/// A small arithmetic expression over named numbers: + - * / ^, unary - and !, comparisons
/// (< <= > >= == !=, 1 or 0), && ||, parentheses, the constant pi and the functions sqrt abs exp
/// log sin cos tan atan2 hypot min max pow floor isnan. A missing value is NaN.
class Expression {
 public:
  struct Node;
  /// Throws std::invalid_argument naming the position on a syntax error or an unknown name or
  /// function (`names`: the names the expression may use).
  static Expression parse(const std::string& text, const std::vector<std::string>& names);
  double eval(const std::map<std::string, double>& vars) const;
  const std::string& text() const { return text_; }

 private:
  std::string text_;
  std::shared_ptr<const Node> root_;
};

enum class ParameterKind { Values, Linspace, Uniform, Normal, Lognormal, Choice };

struct CampaignParameter {
  std::string name;                  // its name in expressions and tables (default: path, '.' -> '_')
  std::optional<std::string> path;   // scenario path it sets (dotted, as --set), if any
  ParameterKind kind = ParameterKind::Values;
  std::vector<nlohmann::json> values;  // grid values (Values, Linspace) or the options (Choice)
  std::vector<std::string> labels;     // Values: one per value, or empty
  double a = 0, b = 0;                 // Uniform [a, b); Normal mean a, sd b; Lognormal mu a, sigma b
  bool grid() const { return kind == ParameterKind::Values || kind == ParameterKind::Linspace; }
};

/// One more value every point gets at a scenario path: a JSON value in which strings starting
/// with '=' are expressions over the parameters (and `seed`, the point's seed) that are
/// evaluated per point.
struct CampaignSet {
  std::string path;
  nlohmann::json value;
};

struct CampaignMeasure {
  std::string name;
  std::optional<std::string> summary_path;  // dotted path in summary.json (null there = missing)
  std::optional<Expression> expr;           // or an expression over the measures before it
  std::string format = "%.4g";              // printf format of the tables: %.<digit>[fge]
};

/// Where a measure first reaches `factor` times its value at the lowest level of a grid
/// parameter, interpolated between levels; one knee per cell of the other grid parameters.
struct CampaignKnee {
  std::string along;    // grid parameter
  std::string measure;  // measure (the cell mean when a cell has several samples)
  double factor = 2.0;
  std::string unit;     // of the knee parameter's levels, for the tables ("km/h"); default its name
  std::string note;     // e.g. "paper: about 40 km/h"
  std::optional<double> reference;  // drawn on the plot at this level
};

struct Campaign {
  std::string file;           // as loaded (errors name it)
  /// The paths the outputs show: the campaign file as the user gave it, and the scenario and
  /// deployment relative to that (set_display_paths); by default the loaded paths.
  std::string file_shown, scenario_shown, deploy_shown;
  std::string name;
  std::string description;
  std::string scenario_path;  // base scenario, resolved against the campaign file
  std::string deploy_path;    // deployment of every run, likewise
  std::optional<double> duration_s;
  std::string dds = "local";  // local | cyclonedds | fastdds
  uint32_t domain_base = 0;   // DDS runs: point i gets domain domain_base + i
  uint32_t workers = 2;       // local executor: runs at once
  double run_timeout_s = 1800;
  uint64_t seed = 1;                          // campaign seed
  std::optional<std::string> point_seed_path;  // scenario path given each point's seed (e.g. "seed")
  std::size_t samples = 1;                    // points per grid cell
  std::vector<std::string> overrides;         // --set applied to the base scenario before loading
  std::vector<CampaignParameter> parameters;
  std::vector<CampaignSet> sets;
  std::vector<CampaignMeasure> measures;
  std::vector<double> quantiles = {0.05, 0.5, 0.95};
  std::optional<Expression> failed_when;  // over the measures; true = the point failed
  std::string failed_when_note;           // what it means, for the tables ("payload lost")
  std::optional<CampaignKnee> knee;
  std::optional<std::string> plot_measure;  // the SVG: this measure against the knee's parameter
  bool plot_log_y = false;

  std::size_t grid_cells() const;
  std::size_t point_count() const { return grid_cells() * samples; }
};

/// Overrides of a quick run (tandem campaign --samples / --duration-s).
struct CampaignOverrides {
  std::optional<std::size_t> samples;
  std::optional<double> duration_s;
};

/// Loads and checks a campaign file; with `base_effective` (the base scenario's effective
/// configuration) also checks that every parameter and set path exists in it.
Campaign load_campaign(const std::string& path, const CampaignOverrides& o = {});
/// Shows the campaign file as `given` (e.g. relative to where the user ran tandem) in the
/// outputs, and the scenario and deployment relative to it, whatever path it was loaded from.
void set_display_paths(Campaign& c, const std::string& given);
/// The base scenario's effective configuration (overrides and duration applied); throws if a
/// parameter or `set` path is not in it, naming the campaign file and its JSON path.
nlohmann::json campaign_base_config(const Campaign& c);

struct CampaignPoint {
  std::size_t index = 0;
  std::size_t cell = 0, sample = 0;   // index = cell * samples + sample
  uint64_t seed = 0;                  // point_seed(campaign seed, index)
  std::vector<nlohmann::json> values;  // per parameter
  std::string name;                   // "p0007": sorts in index order
};

/// The point seed: splitmix64 of the campaign seed and the index, 63 bits (a scenario seed).
uint64_t point_seed(uint64_t campaign_seed, std::size_t index);
CampaignPoint campaign_point(const Campaign& c, std::size_t index);
std::vector<CampaignPoint> campaign_points(const Campaign& c);
/// A point's parameter values by name (numbers only), with `seed`.
std::map<std::string, double> point_variables(const Campaign& c, const CampaignPoint& p);
/// The configuration of one point: the base effective configuration with its values set.
/// Throws ConfigError naming the campaign file and the parameter or set at fault.
nlohmann::json campaign_point_config(const Campaign& c, const nlohmann::json& base_effective, const CampaignPoint& p);

/// What one point gave: read from its summary.json, or why it has none.
struct PointResult {
  CampaignPoint point;
  bool completed = false;  // the run ended with exit "done" and its summary was read
  std::string failure;     // why not completed ("the run was aborted: ...", "no result")
  std::vector<std::optional<double>> measures;  // per measure; nullopt = missing
  bool predicate_failed = false;  // failed_when held
  std::string final_digest;
  bool failed() const { return !completed || predicate_failed; }
};

/// Reads the measures from a run's summary.json (throws on a summary that is not a finished run
/// or lacks a path: the point failed).
PointResult point_result_from_summary(const Campaign& c, const CampaignPoint& p, const nlohmann::json& summary);
PointResult point_result_failed(const CampaignPoint& p, const std::string& why);
/// point.json, the one record of a point both engines write (and collect reads).
nlohmann::json point_result_json(const Campaign& c, const PointResult& r);
PointResult point_result_from_json(const Campaign& c, const CampaignPoint& p, const nlohmann::json& j);

struct MeasureStats {
  std::size_t n = 0;  // points with the measure
  double mean = 0, sd = 0, min = 0, max = 0;
  std::vector<double> quantiles;  // at Campaign::quantiles (linear between order statistics)
};
struct CellAggregate {
  std::size_t cell = 0;
  std::vector<nlohmann::json> grid_values;  // per grid parameter
  std::size_t points = 0, failed = 0, aborted = 0;
  std::vector<MeasureStats> measures;
};
struct KneeResult {
  std::size_t series_cell = 0;        // first cell of the series (its grid values name it)
  std::string label;                  // the other grid parameters' values
  std::optional<double> at;           // level of the knee parameter; nullopt: not reached
  double reference_value = 0;         // the measure at the lowest level
  std::string note;
};
struct CampaignSummary {
  std::vector<CellAggregate> cells;
  std::vector<KneeResult> knees;
  std::size_t points = 0, failed = 0, aborted = 0;
};
CampaignSummary summarize_campaign(const Campaign& c, const std::vector<PointResult>& results);
/// quantile q (0..1) of sorted values, linear between order statistics (R's type 7).
double quantile_sorted(const std::vector<double>& sorted, double q);

/// Outputs of `tandem campaign` and `tandem campaign collect`: the same for any engine (nothing
/// of an engine, a host or a wall time is in them).
nlohmann::json campaign_json(const Campaign& c, const std::vector<PointResult>& results, const CampaignSummary& s);
std::string campaign_markdown(const Campaign& c, const std::vector<PointResult>& results, const CampaignSummary& s);
std::string campaign_svg(const Campaign& c, const std::vector<PointResult>& results, const CampaignSummary& s);

}  // namespace tandem::scenario
