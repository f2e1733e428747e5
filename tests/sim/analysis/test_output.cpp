// metrics.json and the CSV tables.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/crater.h"
#include "analysis/output.h"
#include "analysis_test_support.h"

namespace polygran::analysis {
namespace {

namespace fs = std::filesystem;
using test::kPi;
using test::PolygonSoup;

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct OutputFixture : ::testing::Test {
  fs::path dir;
  void SetUp() override {
    dir = fs::temp_directory_path() /
          ("polygran_analysis_" + std::to_string(::getpid()) + "_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
};

// A crater with a 30 degree slope in A, a 40 degree slope in B, and a heap in C.
CraterMeasurements small_crater() {
  const CraterGeometry g = test::test_crater();
  const double d = 0.004;
  PolygonSoup s = test::right_triangle(0.0, 0.1, 0.06, 0.06 * std::tan(kPi / 6), +1.0, 4);
  s.append(test::right_triangle(0.2, 0.1, 0.08, 0.08 * std::tan(2 * kPi / 9), -1.0, 4));
  s.add(test::heap_triangle(0.101, 0.0, 0.041, 0.041, 0.02));
  const std::vector<ContactSample> contacts = {{0, 1, 0.02 * d, 1e-4 * d * d},
                                               {1, 2, 0.04 * d, 3e-4 * d * d}};
  CraterAnalysisOptions o;
  o.diameter = d;
  return measure_crater(s.view(), contacts, g, o);
}

TEST_F(OutputFixture, MetricsJsonRoundTripsWithValuesAndUnits) {
  const CraterMeasurements m = small_crater();
  PersistenceResult p;
  p.contact_all = {10, 7};
  p.max_gap = m.diameter;
  OutflowMeasurements o;
  o.rate.valid = true;
  o.rate.rate = 123.5;
  o.stop.stopped = o.stop.clogged = true;
  o.stop.t_stop = 1.25;
  const MetricList list = crater_metrics(m, &p, &o);
  const fs::path path = dir / "metrics.json";
  write_metrics_json(path.string(), list);
  const nlohmann::json j = nlohmann::json::parse(read_text(path));
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j.size(), list.size());
  for (const Metric& e : list) {
    ASSERT_TRUE(j.contains(e.name)) << e.name;
    const nlohmann::json& v = j.at(e.name);
    ASSERT_TRUE(v.contains("value") && v.contains("unit")) << e.name;
    EXPECT_TRUE(v["unit"].is_string());
    EXPECT_FALSE(v["unit"].get<std::string>().empty()) << e.name;
    EXPECT_EQ(v["unit"], e.unit);
    if (e.value.is_number())
      EXPECT_DOUBLE_EQ(v["value"].get<double>(), e.value.get<double>()) << e.name;
    else
      EXPECT_EQ(v["value"], e.value) << e.name;
  }
  EXPECT_EQ(j["angle_of_repose_A"]["unit"], "deg");
  EXPECT_DOUBLE_EQ(j["angle_of_repose_A"]["value"].get<double>(), m.slope_A.angle * 180 / kPi);
  EXPECT_NEAR(j["angle_of_repose_A"]["value"].get<double>(), 30.0, 30.0 * 2 * 0.002 / 0.06);
  EXPECT_EQ(j["contact_length_mean"]["unit"], "d");
  EXPECT_NEAR(j["contact_length_mean"]["value"].get<double>(), 0.03, 1e-12);
  EXPECT_EQ(j["overlap_area_mean"]["unit"], "d^2");
  EXPECT_EQ(j["outflow_rate"]["unit"], "particles/s");
  EXPECT_DOUBLE_EQ(j["outflow_rate"]["value"].get<double>(), 123.5);
  EXPECT_EQ(j["clogged"]["value"], true);
  EXPECT_EQ(j["clogged"]["unit"], "bool");
  EXPECT_DOUBLE_EQ(j["contact_persistence_all"]["value"].get<double>(), 0.7);
  // A quantity that could not be measured (no region-C pair) is null, not NaN.
  EXPECT_TRUE(j["contact_persistence_C"]["value"].is_null());
}

TEST_F(OutputFixture, CraterOutputsAreWrittenAtomicallyWithHeaders) {
  const CraterMeasurements m = small_crater();
  OutflowSeries series{{0.0, 0.1, 0.2}, {0, 5, 10}, {3, 3, 2}};
  const OutflowMeasurements o = measure_outflow(series);
  write_crater_outputs(dir.string(), m, nullptr, &o, &series);
  for (const char* name : {"metrics.json", "profile.csv", "spectrum.csv",
                           "contact_length_histogram.csv", "overlap_area_histogram.csv",
                           "contacts_per_particle.csv", "outflow.csv"})
    EXPECT_TRUE(fs::exists(dir / name)) << name;
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos)
        << "left over: " << entry.path();
  const std::string profile = read_text(dir / "profile.csv");
  EXPECT_EQ(profile.substr(0, profile.find('\n')),
            "region,bin,x_lo[m],x_hi[m],x_centre[m],top[m],height[d]");
  const long rows = std::count(profile.begin(), profile.end(), '\n') - 1;
  EXPECT_EQ(rows, m.profile_A.size() + m.profile_outlet.size() + m.profile_B.size() +
                      m.profile_C.size());
  EXPECT_NE(profile.find(",nan,"), std::string::npos);  // empty bins
  const std::string spectrum = read_text(dir / "spectrum.csv");
  EXPECT_EQ(spectrum.substr(0, spectrum.find('\n')),
            "mode,wavenumber[1/l],power_A[d^2],power_B[d^2],power_AB[d^2]");
  EXPECT_EQ(read_text(dir / "outflow.csv"), "t[s],below,above\n0,0,3\n0.10000000000000001,5,3\n"
                                            "0.20000000000000001,10,2\n");
  const nlohmann::json j = nlohmann::json::parse(read_text(dir / "metrics.json"));
  EXPECT_TRUE(j.contains("outflow_rate"));
  EXPECT_FALSE(j.contains("contact_persistence_all"));  // not given
}

TEST(Csv, ColumnsOfUnequalLengthAreRejected) {
  EXPECT_THROW(csv_text({{"a", {1, 2}}, {"b", {1}}}), std::invalid_argument);
  EXPECT_EQ(csv_text({{"a[m]", {1.5, std::nan("")}}}), "a[m]\n1.5\nnan\n");
}

TEST(Metrics, NamesAreUnique) {
  const MetricList list = crater_metrics(small_crater());
  EXPECT_NO_THROW(metrics_json(list));
  MetricList twice = {metric("x", 1, "m"), metric("x", 2, "m")};
  EXPECT_THROW(metrics_json(twice), std::invalid_argument);
}

}  // namespace
}  // namespace polygran::analysis
