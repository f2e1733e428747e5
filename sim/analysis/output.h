// Writers of the analysis results: metrics.json and CSV tables.
//
// metrics.json is one JSON object with one member per scalar:
//     { "angle_of_repose_A": { "value": 23.1, "unit": "deg" }, ... }
// "value" is a number (a non-finite value is written as null, JSON has no
// NaN), or true/false for a flag (unit "bool"); "unit" is the unit of the
// value: "deg", "s", "1/s", "d" (particle diameters), "d^2", "m", "1"
// (dimensionless: fractions, mean counts), "count". Members are sorted by name.
//
// CSV: one header line of column names with the unit in brackets, e.g.
// `x_centre[m]`, then one row per record; numbers with 17 significant digits,
// NaN as `nan`, infinities as `inf` / `-inf`.
//
// Every file is written atomically: to a temporary file in the same folder
// (`<name>.tmp.<pid>.<n>`), which is flushed, closed and then renamed over the
// final name, so a reader sees either the old complete file or the new one.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/inputs.h"

namespace polygran::analysis {

struct Metric {
  std::string name;
  nlohmann::json value;  // number, null or bool
  std::string unit;
};
using MetricList = std::vector<Metric>;

// A metric with a double value (non-finite -> null).
Metric metric(const std::string& name, double value, const std::string& unit);
Metric flag_metric(const std::string& name, bool value);

nlohmann::json metrics_json(const MetricList& metrics);

// Written atomically (io/atomic_file.h); throw std::runtime_error naming the
// file if it cannot be written.
void write_json(const std::string& path, const nlohmann::json& json);
void write_metrics_json(const std::string& path, const MetricList& metrics);

// A table of numeric columns of equal length (std::invalid_argument if not).
struct CsvColumn {
  std::string name;  // with its unit, e.g. "t[s]"
  std::vector<double> values;
};
std::string csv_text(const std::vector<CsvColumn>& columns);
void write_csv(const std::string& path, const std::vector<CsvColumn>& columns);

// A time series: t[s] followed by the named columns (same length as t).
void write_time_series_csv(const std::string& path, Span<double> t,
                           const std::vector<CsvColumn>& columns);

}  // namespace polygran::analysis
