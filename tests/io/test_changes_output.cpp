// The writers of `gyronoise changes` (io/changes_output.hpp) on a hand-built report: the
// unit in every column name and JSON key, one CSV row per segment with the edge it starts
// at, conventional units of the coefficients, empty cells and JSON nulls (never "nan")
// where a segment has no value, the truth's columns only with a truth, and the refusal of
// an inconsistent report.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "gyronoise/core/error.hpp"
#include "gyronoise/core/units.hpp"
#include "gyronoise/io/changes_output.hpp"

namespace {

using namespace gyronoise;
using ::testing::HasSubstr;
using ::testing::Not;

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::vector<std::string> cells_of(const std::string& line) {
  std::vector<std::string> cells;
  std::istringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

analysis::TermEstimate term(NoiseTerm t, double value, double low, double high, bool resolved) {
  return {.term = t, .fitted = true, .value = value, .ci_low = low, .ci_high = high, .has_interval = true,
          .z_score = resolved ? 5.0 : 1.0, .resolved = resolved};
}

/// One method (pelt) with one onset at 40.5 s on a 100 s record at 100 Hz: segment 0
/// fitted (N resolved at 1.5 deg/sqrt(h), B an upper bound of 20 deg/h), segment 1 failed.
io::ChangesReport report() {
  io::ChangesReport r;
  r.source = "rec.csv";
  r.data_column = "x";
  r.samples = 10'000;
  r.sample_interval_s = 0.01;
  io::ChangesMethodResult m;
  m.method = "pelt";
  m.penalty = 27.6;
  m.edges = {{.time_s = 40.5, .ci_low_s = 40.3, .ci_high_s = 40.8, .direction = analysis::EdgeDirection::onset,
              .contrast = 4.0}};
  io::ChangesSegment s0{.start_s = 0, .end_s = 40.5, .fit_start_s = 0, .fit_end_s = 40.3, .fit_samples = 4030,
                        .fit_ok = true, .chi2_per_dof = 1.1};
  s0.terms[1] = term(NoiseTerm::N, units::arw_from_deg_per_sqrt_h(1.5), units::arw_from_deg_per_sqrt_h(1.4),
                     units::arw_from_deg_per_sqrt_h(1.6), true);
  s0.terms[2] = term(NoiseTerm::B, units::bias_from_deg_per_h(5.0), 0.0, units::bias_from_deg_per_h(20.0), false);
  s0.terms[3] = term(NoiseTerm::K, 0.0, 0.0, 1e-6, false);
  io::ChangesSegment s1{.start_s = 40.5, .end_s = 100, .fit_start_s = 40.8, .fit_end_s = 100, .fit_samples = 5920,
                        .fit_ok = false, .failure = "no curve"};
  m.segments = {s0, s1};
  r.methods.push_back(m);
  return r;
}

io::ChangesReport with_truth() {
  io::ChangesReport r = report();
  r.truth_source = "truth.json";
  r.truth_axis = "x";
  io::ChangesMethodResult& m = r.methods.front();
  m.reference = {{.time_s = 40.5 + 0.1, .direction = analysis::EdgeDirection::onset}};
  m.score = validation::score_record_edges(m.edges, m.reference, 100.0);
  return r;
}

TEST(ChangesOutput, CsvHasOneRowPerSegmentWithUnitsInTheHeader) {
  const auto lines = lines_of(io::changes_csv(report()));
  ASSERT_EQ(lines.size(), 3u);
  const auto header = cells_of(lines[0]);
  EXPECT_EQ(header[0], "method");
  EXPECT_THAT(lines[0], HasSubstr("N [deg/sqrt(h)],N_ci_low [deg/sqrt(h)],N_ci_high [deg/sqrt(h)],N_resolved"));
  EXPECT_THAT(lines[0], HasSubstr("B [deg/h]"));
  EXPECT_THAT(lines[0], HasSubstr("K [deg/h/sqrt(h)]"));
  EXPECT_THAT(lines[0], Not(HasSubstr("reference_s")));  // no truth, no truth columns
  for (std::size_t i = 1; i < lines.size(); ++i) EXPECT_EQ(cells_of(lines[i]).size(), header.size()) << lines[i];
  const auto row0 = cells_of(lines[1]), row1 = cells_of(lines[2]);
  auto at = [&](const std::vector<std::string>& row, const std::string& name) {
    for (std::size_t k = 0; k < header.size(); ++k)
      if (header[k] == name) return row[k];
    ADD_FAILURE() << "no column " << name;
    return std::string();
  };
  EXPECT_NEAR(std::stod(at(row0, "N [deg/sqrt(h)]")), 1.5, 1e-12);
  EXPECT_EQ(at(row0, "N_resolved"), "1");
  EXPECT_EQ(at(row0, "B_resolved"), "0");
  EXPECT_NEAR(std::stod(at(row0, "B_ci_high [deg/h]")), 20.0, 1e-9);
  EXPECT_EQ(at(row0, "edge_time_s"), "");  // the first segment starts at no edge
  EXPECT_EQ(at(row1, "edge_time_s"), "40.5");
  EXPECT_EQ(at(row1, "edge_direction"), "onset");
  EXPECT_EQ(at(row1, "N [deg/sqrt(h)]"), "");  // failed fit: empty, never nan
  EXPECT_EQ(at(row1, "fit_ok"), "0");
  EXPECT_THAT(io::changes_csv(report()), Not(HasSubstr("nan")));
}

TEST(ChangesOutput, CsvWithTruthNamesTheMatchedReference) {
  const auto lines = lines_of(io::changes_csv(with_truth()));
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_THAT(lines[0], HasSubstr(",reference_s,error_s,covered"));
  const auto header = cells_of(lines[0]), row1 = cells_of(lines[2]);
  ASSERT_EQ(row1.size(), header.size());
  EXPECT_EQ(row1[header.size() - 3], "40.6");
  EXPECT_NEAR(std::stod(row1[header.size() - 2]), -0.1, 1e-12);
  EXPECT_EQ(row1[header.size() - 1], "1");  // 40.3 <= 40.6 <= 40.8
  EXPECT_EQ(cells_of(lines[1]).size(), header.size());
}

TEST(ChangesOutput, JsonKeysCarryTheirUnitsAndMissingValuesAreNull) {
  const auto j = nlohmann::json::parse(io::changes_json(with_truth()));
  EXPECT_EQ(j["samples"], 10'000);
  const auto& m = j["methods"][0];
  EXPECT_EQ(m["method"], "pelt");
  EXPECT_DOUBLE_EQ(m["penalty"].get<double>(), 27.6);
  EXPECT_DOUBLE_EQ(m["edges"][0]["time_s"].get<double>(), 40.5);
  EXPECT_EQ(m["edges"][0]["direction"], "onset");
  const auto& s0 = m["segments"][0];
  EXPECT_NEAR(s0["N_deg_per_sqrt_h"]["value"].get<double>(), 1.5, 1e-12);
  EXPECT_EQ(s0["B_deg_per_h"]["resolved"], false);
  EXPECT_TRUE(m["segments"][1]["N_deg_per_sqrt_h"].is_null());
  EXPECT_EQ(m["segments"][1]["failure"], "no curve");
  const auto& score = m["score"];
  EXPECT_EQ(score["reference_edges"], 1);
  ASSERT_EQ(score["matches"].size(), 1u);
  EXPECT_NEAR(score["matches"][0]["error_s"].get<double>(), -0.1, 1e-12);
  EXPECT_EQ(score["margins"].size(), 5u);
  EXPECT_DOUBLE_EQ(score["margins"][1]["f1"].get<double>(), 1.0);  // the 0.2 s margin holds |-0.1|
}

TEST(ChangesOutput, TableListsEdgesSegmentsAndScores) {
  const std::string t = io::changes_table(with_truth());
  EXPECT_THAT(t, HasSubstr("# method pelt, penalty 27.6 per change"));
  EXPECT_THAT(t, HasSubstr("N [deg/sqrt(h)]"));
  EXPECT_THAT(t, HasSubstr("1.5 [1.4, 1.6]"));
  EXPECT_THAT(t, HasSubstr("< 20"));  // an unresolved B as its bound
  EXPECT_THAT(t, HasSubstr("not fitted: no curve"));
  EXPECT_THAT(t, HasSubstr("-0.100"));  // the signed error
  EXPECT_THAT(t, HasSubstr("F1"));
  EXPECT_THAT(t, Not(HasSubstr("nan")));
}

TEST(ChangesOutput, FormatsParseAndInconsistentReportsAreRefused) {
  EXPECT_EQ(io::parse_changes_output_format("csv"), io::ChangesOutputFormat::csv);
  EXPECT_EQ(io::name(io::ChangesOutputFormat::json), "json");
  EXPECT_THROW(io::parse_changes_output_format("xml"), InputError);
  io::ChangesReport r = report();
  r.methods.front().segments.pop_back();  // one segment for one edge
  EXPECT_THROW(io::changes_csv(r), std::logic_error);
  r = with_truth();
  r.methods.front().score.reset();  // a truth without a score
  EXPECT_THROW(io::changes_json(r), std::logic_error);
}

}  // namespace
