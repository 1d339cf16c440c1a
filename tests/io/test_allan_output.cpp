// Writers of Allan results: the JSON keys exactly as documented (parsed back with
// nlohmann-json), the numbers round-tripped bit-exactly through JSON and CSV, and the
// unit in every table header.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "gyronoise/core/error.hpp"
#include "gyronoise/io/allan_output.hpp"

namespace gyronoise::io {
namespace {

using analysis::AllanPoint;
using analysis::Estimator;
using ::testing::HasSubstr;

// Numbers chosen to need all 17 significant digits, so a lossy writer would fail.
AllanReport sample_report() {
  AllanReport r;
  r.source = "records/x.csv";
  r.data_column = "rate_x_rad_s";
  r.input_kind = SampleKind::rate;
  r.input_unit = "rad/s";
  r.samples = 1000;
  r.sample_interval_s = 0.01;
  r.confidence = 0.683;
  ReportedCurve oadev;
  oadev.curve.estimator = Estimator::oadev;
  oadev.unit = "deg/h";
  oadev.curve.points = {
      AllanPoint{0.01, 1, 998, 0.29223190000000001, 0.28515123456789012, 0.29987111111111111, 983.5, 0},
      AllanPoint{0.02, 2, 996, 0.20102987654321, 0.19520000000000004, 0.20738000000000003, 501.25, -1},
  };
  ReportedCurve tdev;
  tdev.curve.estimator = Estimator::tdev;
  tdev.unit = "deg";
  tdev.curve.points = {AllanPoint{0.01, 1, 998, 1.6872021e-3, 1.6e-3, 1.78e-3, 990.0, 2}};
  r.curves = {oadev, tdev};
  return r;
}

TEST(AllanJson, KeysExactlyAsDocumented) {
  const AllanReport report = sample_report();
  const auto j = nlohmann::json::parse(format_allan_json(report));
  EXPECT_EQ(j.at("source"), "records/x.csv");
  EXPECT_EQ(j.at("input_kind"), "rate");
  EXPECT_EQ(j.at("input_unit"), "rad/s");
  EXPECT_EQ(j.at("samples"), 1000);
  EXPECT_EQ(j.at("sample_interval_s"), 0.01);
  EXPECT_EQ(j.at("confidence"), 0.683);
  EXPECT_EQ(j.at("noise_id"), "auto");
  ASSERT_EQ(j.at("estimators").size(), 2u);
  const std::set<std::string> point_keys{"tau_s", "m", "n", "deviation", "ci_low", "ci_high", "edf", "alpha"};
  for (const auto& c : report.curves) {
    const auto& entry = j.at("estimators").at(std::string(analysis::name(c.curve.estimator)));
    EXPECT_EQ(entry.at("unit"), c.unit);
    ASSERT_EQ(entry.at("points").size(), c.curve.points.size());
    for (std::size_t i = 0; i < c.curve.points.size(); ++i) {
      const auto& jp = entry.at("points")[i];
      std::set<std::string> keys;
      for (const auto& [k, v] : jp.items()) keys.insert(k);
      EXPECT_EQ(keys, point_keys);
      const AllanPoint& p = c.curve.points[i];
      // Bit-exact round trip of every number.
      EXPECT_EQ(jp.at("tau_s").get<double>(), p.tau_s);
      EXPECT_EQ(jp.at("m").get<long>(), p.m);
      EXPECT_EQ(jp.at("n").get<long>(), p.n_terms);
      EXPECT_EQ(jp.at("deviation").get<double>(), p.deviation);
      EXPECT_EQ(jp.at("ci_low").get<double>(), p.ci_low);
      EXPECT_EQ(jp.at("ci_high").get<double>(), p.ci_high);
      EXPECT_EQ(jp.at("edf").get<double>(), p.edf);
      EXPECT_EQ(jp.at("alpha").get<int>(), p.alpha);
    }
  }
}

TEST(AllanJson, EstimatorsInTheOrderAskedAndFixedAlphaStated) {
  AllanReport report = sample_report();
  report.noise_id = gyronoise::analysis::NoiseIdPolicy::Mode::fixed;
  report.fixed_alpha = -1;
  const std::string text = format_allan_json(report);
  EXPECT_LT(text.find("\"oadev\""), text.find("\"tdev\""));
  const auto j = nlohmann::json::parse(text);
  EXPECT_EQ(j.at("noise_id"), "fixed");
  EXPECT_EQ(j.at("alpha"), -1);
}

TEST(AllanCsv, HeaderAndRowsRoundTrip) {
  const AllanReport report = sample_report();
  std::istringstream in(format_allan_csv(report));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "estimator,unit,tau_s,m,n,deviation,ci_low,ci_high,edf,alpha");
  std::vector<std::vector<std::string>> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::istringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    ASSERT_EQ(cells.size(), 10u) << line;
    rows.push_back(cells);
  }
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0][0], "oadev");
  EXPECT_EQ(rows[0][1], "deg/h");
  EXPECT_EQ(rows[2][0], "tdev");
  EXPECT_EQ(rows[2][1], "deg");
  EXPECT_EQ(std::strtod(rows[0][5].c_str(), nullptr), report.curves[0].curve.points[0].deviation);
  EXPECT_EQ(std::strtod(rows[1][6].c_str(), nullptr), report.curves[0].curve.points[1].ci_low);
  EXPECT_EQ(rows[1][9], "-1");
}

TEST(AllanTable, HeadersNameTheUnits) {
  const std::string table = format_allan_table(sample_report());
  EXPECT_THAT(table, HasSubstr("deviation [deg/h]"));
  EXPECT_THAT(table, HasSubstr("ci_low [deg/h]"));
  EXPECT_THAT(table, HasSubstr("deviation [deg]"));
  EXPECT_THAT(table, HasSubstr("tau [s]"));
  EXPECT_THAT(table, HasSubstr("rate record in rad/s"));
  EXPECT_THAT(table, HasSubstr("2.9223e-01"));  // five significant digits, as Stable32
  EXPECT_THAT(table, HasSubstr("records/x.csv"));
}

TEST(AllanOutput, NonFiniteIsAProgrammerErrorNotPrinted) {
  AllanReport report = sample_report();
  report.curves[0].curve.points[1].ci_high = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(format_allan_json(report), std::logic_error);
  EXPECT_THROW(format_allan_csv(report), std::logic_error);
  EXPECT_THROW(format_allan_table(report), std::logic_error);
}

TEST(AllanOutput, FormatNames) {
  EXPECT_EQ(parse_allan_output_format("json"), AllanOutputFormat::json);
  EXPECT_EQ(parse_allan_output_format("csv"), AllanOutputFormat::csv);
  EXPECT_EQ(parse_allan_output_format("table"), AllanOutputFormat::table);
  EXPECT_THROW(parse_allan_output_format("xml"), InputError);
}

}  // namespace
// Each way of choosing alpha is named in the JSON and the table header; only a fixed
// alpha writes "alpha".
TEST(AllanJson, NoiseIdModeNamed) {
  using Mode = gyronoise::analysis::NoiseIdPolicy::Mode;
  for (const auto& [mode, key, header] : {std::tuple{Mode::automatic, "auto", "never above the shorter taus' alpha"},
                                          std::tuple{Mode::stable32, "stable32", "Stable32's"}}) {
    AllanReport report = sample_report();
    report.noise_id = mode;
    const auto j = nlohmann::json::parse(format_allan_json(report));
    EXPECT_EQ(j.at("noise_id"), key);
    EXPECT_FALSE(j.contains("alpha"));
    EXPECT_NE(format_allan_table(report).find(header), std::string::npos) << key;
  }
}

}  // namespace gyronoise::io
