#include "analysis/output.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "io/atomic_file.h"

namespace polygran::analysis {

Metric metric(const std::string& name, double value, const std::string& unit) {
  Metric m;
  m.name = name;
  m.value = std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
  m.unit = unit;
  return m;
}

Metric flag_metric(const std::string& name, bool value) {
  Metric m;
  m.name = name;
  m.value = value;
  m.unit = "bool";
  return m;
}

nlohmann::json metrics_json(const MetricList& metrics) {
  nlohmann::json j = nlohmann::json::object();
  for (const Metric& m : metrics) {
    if (j.contains(m.name)) throw std::invalid_argument("metrics_json: metric '" + m.name + "' twice");
    j[m.name] = {{"value", m.value}, {"unit", m.unit}};
  }
  return j;
}

void write_json(const std::string& path, const nlohmann::json& json) {
  write_file_atomically(path, json.dump(2) + "\n");
}

void write_metrics_json(const std::string& path, const MetricList& metrics) {
  write_json(path, metrics_json(metrics));
}

std::string csv_text(const std::vector<CsvColumn>& columns) {
  std::size_t rows = columns.empty() ? 0 : columns.front().values.size();
  for (const CsvColumn& c : columns)
    if (c.values.size() != rows)
      throw std::invalid_argument("csv: column '" + c.name + "' has " +
                                  std::to_string(c.values.size()) + " rows, expected " +
                                  std::to_string(rows));
  std::ostringstream out;
  out.precision(std::numeric_limits<double>::max_digits10);
  for (std::size_t k = 0; k < columns.size(); ++k) out << (k ? "," : "") << columns[k].name;
  out << "\n";
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t k = 0; k < columns.size(); ++k) {
      const double v = columns[k].values[r];
      if (k) out << ",";
      if (std::isfinite(v))
        out << v;
      else
        out << (std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf"));
    }
    out << "\n";
  }
  return out.str();
}

void write_csv(const std::string& path, const std::vector<CsvColumn>& columns) {
  write_file_atomically(path, csv_text(columns));
}

void write_time_series_csv(const std::string& path, Span<double> t,
                           const std::vector<CsvColumn>& columns) {
  std::vector<CsvColumn> all;
  all.reserve(columns.size() + 1);
  all.push_back({"t[s]", std::vector<double>(t.begin(), t.end())});
  for (const CsvColumn& c : columns) all.push_back(c);
  write_csv(path, all);
}

}  // namespace polygran::analysis
