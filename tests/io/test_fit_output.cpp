// Writers of a fit: JSON keys and units, the table, the Kalibr YAML conversion.
#include <gtest/gtest.h>

#include <string>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "gyronoise/core/coefficients.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/io/fit_output.hpp"

using namespace gyronoise;

namespace {

/// The one note of report(): B weakly supported.
analysis::FitNote f_note() {
  return {.code = analysis::FitNoteCode::weakly_supported, .term = NoiseTerm::B, .values = {1.5}};
}

/// A report with N and K fitted with intervals, B fitted without, Q and R not fitted.
io::FitReport report() {
  io::FitReport r;
  r.source = "gyro.csv";
  r.points = 3;
  r.n_phase_points = 60001;
  r.sample_interval_s = 0.01;
  r.taus_s = {0.01, 0.02, 0.04};
  analysis::FitResult& f = r.result;
  f.method = analysis::FitMethod::ceres;
  f.confidence = 0.9;
  for (auto t : kAllTerms) f.terms[static_cast<std::size_t>(t)].term = t;
  auto set = [&](NoiseTerm t, double v, bool interval) {
    auto& e = f.terms[static_cast<std::size_t>(t)];
    e.fitted = true;
    e.value = v;
    e.ci_low = interval ? 0.9 * v : v;
    e.ci_high = interval ? 1.1 * v : v;
    e.has_interval = interval;
    e.z_score = interval ? 12.0 : 0.0;
  };
  set(NoiseTerm::N, 5e-4, true);   // rad/sqrt(s)
  set(NoiseTerm::K, 2e-5, true);   // rad/s^1.5
  set(NoiseTerm::B, 9e-5, false);  // rad/s
  f.chi2 = 2.5;
  f.degrees_of_freedom = 1;
  f.chi2_per_dof = 2.5;
  f.chi2_expected = 0.8;
  f.p_value = 0.2;
  f.residuals = {0.01, -0.02, 0.005};
  f.edf = {100, 50, 20};
  f.alpha = {0, 0, -2};
  f.notes = {f_note()};
  return r;
}

}  // namespace

TEST(FitOutput, JsonHasEveryTermWithTheSpecifiedKeys) {
  const auto j = nlohmann::json::parse(io::format_fit_json(report()));
  EXPECT_EQ(j.at("method"), "ceres");
  EXPECT_DOUBLE_EQ(j.at("confidence").get<double>(), 0.9);
  for (const char* t : {"Q", "N", "B", "K", "R"}) ASSERT_TRUE(j.at("coefficients").contains(t)) << t;
  EXPECT_EQ(j["coefficients"]["Q"], nlohmann::json({{"fitted", false}}));
  EXPECT_EQ(j["coefficients"]["R"], nlohmann::json({{"fitted", false}}));
  const auto& n = j["coefficients"]["N"];
  for (const char* key : {"value", "unit", "ci_low", "ci_high", "si_value"}) EXPECT_TRUE(n.contains(key)) << key;
  EXPECT_EQ(n["unit"], "deg/sqrt(h)");
  EXPECT_NEAR(n["value"].get<double>(), to_conventional(NoiseTerm::N, 5e-4), 1e-12);
  EXPECT_NEAR(n["value"].get<double>(), 1.7188733853924696, 1e-12);  // 5e-4 * 60 * 180 / pi
  EXPECT_NEAR(n["ci_low"].get<double>(), to_conventional(NoiseTerm::N, 4.5e-4), 1e-12);
  EXPECT_DOUBLE_EQ(n["si_value"].get<double>(), 5e-4);
  EXPECT_EQ(n["si_unit"], "rad/sqrt(s)");
  EXPECT_EQ(j["coefficients"]["K"]["unit"], "deg/h/sqrt(h)");
  const auto& b = j["coefficients"]["B"];  // no interval: null bounds
  EXPECT_EQ(b["unit"], "deg/h");
  EXPECT_TRUE(b["ci_low"].is_null());
  EXPECT_TRUE(b["ci_high"].is_null());
  const auto& q = j.at("quality");
  for (const char* key : {"chi2", "degrees_of_freedom", "chi2_per_dof", "chi2_expected", "p_value", "residuals"})
    EXPECT_TRUE(q.contains(key)) << key;
  ASSERT_EQ(q["residuals"].size(), 3u);
  EXPECT_DOUBLE_EQ(q["residuals"][2]["tau_s"].get<double>(), 0.04);
  EXPECT_EQ(q["residuals"][2]["alpha"], -2);
  EXPECT_EQ(j["warnings"][0], analysis::message(f_note()));
  EXPECT_EQ(j["notes"][0]["code"], "weakly_supported");
  EXPECT_EQ(j["notes"][0]["term"], "B");
  EXPECT_EQ(j["notes"][0]["message"], j["warnings"][0]);
}

TEST(FitOutput, RefusesNonFiniteNumbers) {
  io::FitReport r = report();
  r.result.chi2 = std::nan("");
  EXPECT_THROW(io::format_fit_json(r), std::logic_error);
}

TEST(FitOutput, TableShowsUnitsAndUnfittedTerms) {
  const std::string t = io::format_fit_table(report());
  EXPECT_NE(t.find("deg/sqrt(h)"), std::string::npos);
  EXPECT_NE(t.find("not fitted"), std::string::npos);
  EXPECT_NE(t.find("intervals at 90 %"), std::string::npos);
  EXPECT_NE(t.find("# warning: " + analysis::message(f_note()) + "\n"), std::string::npos);
}

TEST(FitOutput, KalibrGetsNAndKNeverB) {
  // Kalibr's gyroscope_noise_density [rad/s/sqrt(Hz)] is N [rad/sqrt(s)]; its
  // gyroscope_random_walk [rad/s^2/sqrt(Hz)] is K [rad/s^1.5], the rate random walk.
  const std::string text = io::kalibr_yaml(report());
  const YAML::Node y = YAML::Load(text);
  EXPECT_DOUBLE_EQ(y["gyroscope_noise_density"].as<double>(), 5e-4);
  EXPECT_DOUBLE_EQ(y["gyroscope_random_walk"].as<double>(), 2e-5);
  EXPECT_EQ(y.size(), 2u);  // B (9e-5) is not written anywhere
  EXPECT_EQ(text.find("9e-05"), std::string::npos);
  EXPECT_NE(text.find("rad/s/sqrt(Hz)"), std::string::npos);

  io::FitReport no_k = report();
  no_k.result.terms[static_cast<std::size_t>(NoiseTerm::K)].fitted = false;
  EXPECT_THROW(io::kalibr_yaml(no_k), InputError);
}

TEST(FitOutput, KalibrRefusesAnUnresolvedCoefficientUnlessAskedForItsUpperBound) {
  // A coefficient the fit marks unresolved (TermEstimate::resolved false: an automatic
  // term kept with z = a / se(a) < 2, whose interval is a one-sided upper bound) is not
  // handed to the filter as a value; asked, its upper bound is written with a comment.
  // A term at zero (z = 0) counts as unresolved too.
  struct Case {
    NoiseTerm term;
    double z;
    const char* field;
  };
  for (const Case& c : {Case{NoiseTerm::K, 1.3, "gyroscope_random_walk"}, Case{NoiseTerm::N, 1.99, "gyroscope_noise_density"},
                        Case{NoiseTerm::K, 0.0, "gyroscope_random_walk"}}) {
    io::FitReport r = report();
    auto& e = r.result.terms[static_cast<std::size_t>(c.term)];
    e.z_score = c.z;
    e.resolved = false;
    try {
      io::kalibr_yaml(r);
      ADD_FAILURE() << c.field << " z " << c.z << ": not refused";
    } catch (const InputError& error) {
      const std::string what = error.what();
      EXPECT_NE(what.find(std::string(symbol(c.term)) + " (" + c.field + ")"), std::string::npos) << what;
      EXPECT_NE(what.find("gyro.csv"), std::string::npos) << what;
      EXPECT_NE(what.find("--kalibr-allow-unresolved"), std::string::npos) << what;
    }
    const std::string text = io::kalibr_yaml(r, io::UnresolvedKalibr::upper_bound);
    const YAML::Node y = YAML::Load(text);
    EXPECT_DOUBLE_EQ(y[c.field].as<double>(), e.ci_high) << c.field;
    EXPECT_NE(text.find(std::string("# ") + c.field + " is NOT an estimate"), std::string::npos) << text;
    EXPECT_NE(text.find("90 % one-sided upper bound"), std::string::npos) << text;  // the report's confidence
  }
  // z = 2 is resolved: the estimate, no comment, whatever is asked. A method without
  // intervals gives no such signal and is written as it is.
  io::FitReport r = report();
  r.result.terms[static_cast<std::size_t>(NoiseTerm::K)].z_score = 2.0;
  for (auto mode : {io::UnresolvedKalibr::refuse, io::UnresolvedKalibr::upper_bound}) {
    const std::string text = io::kalibr_yaml(r, mode);
    EXPECT_DOUBLE_EQ(YAML::Load(text)["gyroscope_random_walk"].as<double>(), 2e-5);
    EXPECT_EQ(text.find("NOT an estimate"), std::string::npos);
  }
  auto& k = r.result.terms[static_cast<std::size_t>(NoiseTerm::K)];
  k.has_interval = false;
  k.z_score = 0.0;
  k.ci_low = k.ci_high = k.value;
  EXPECT_DOUBLE_EQ(YAML::Load(io::kalibr_yaml(r))["gyroscope_random_walk"].as<double>(), 2e-5);
}

TEST(FitOutput, FormatNames) {
  EXPECT_EQ(io::parse_fit_output_format("json"), io::FitOutputFormat::json);
  EXPECT_EQ(io::name(io::parse_fit_output_format("table")), "table");
  EXPECT_THROW(io::parse_fit_output_format("csv"), InputError);
}

TEST(FitOutput, NoDegreesOfFreedomPrintNoPValue) {
  io::FitReport r = report();
  r.result.degrees_of_freedom = 0;
  r.result.p_value = 1.0;
  const auto j = nlohmann::json::parse(io::format_fit_json(r));
  EXPECT_TRUE(j["quality"]["p_value"].is_null());
  const std::string table = io::format_fit(r, io::FitOutputFormat::table);
  EXPECT_NE(table.find("p = none (no degrees of freedom left to test the fit)"), std::string::npos) << table;
  // With degrees of freedom the p-value is printed as computed.
  EXPECT_NE(io::format_fit(report(), io::FitOutputFormat::table).find("p = 0.2"), std::string::npos);
}
