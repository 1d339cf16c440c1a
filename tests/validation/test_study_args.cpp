// The front ends' study arguments (validation/study_args.hpp): one mapping to the static
// study's options for `gyronoise validate` and Python's validate(). The same arguments
// give the same options under either naming, and the same error (rule and value) named
// as each front end names its arguments: the CLI's option ("--ramp-model", the source),
// Python's keyword ("ramp_model", the key).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "gyronoise/core/error.hpp"
#include "gyronoise/validation/study_args.hpp"

namespace {

using namespace gyronoise;
using validation::ArgumentNaming;
using validation::StudyArgs;

/// The mapping reads only the scenario's seed (the study's default seed); the scenario is
/// checked by run_validation.
simulator::Scenario white_rate_scenario() {
  simulator::Scenario s;
  s.seed = 41;
  return s;
}

constexpr ArgumentNaming kBoth[] = {ArgumentNaming::option, ArgumentNaming::keyword};

TEST(StudyArgs, DefaultsAreTheStudysDefaultsWithTheScenariosSeed) {
  const simulator::Scenario scenario = white_rate_scenario();
  const validation::ValidationOptions defaults;
  for (const ArgumentNaming naming : kBoth) {
    const validation::ValidationOptions o = validation::validation_options(StudyArgs{}, scenario, naming);
    EXPECT_EQ(o.trials, 100);  // both front ends' default, not DynamicStudyArgs's 20
    EXPECT_EQ(o.threads, 1);
    EXPECT_EQ(o.seed, 41u);
    EXPECT_EQ(o.methods, defaults.methods);
    EXPECT_EQ(o.estimator, analysis::Estimator::oadev);
    EXPECT_EQ(o.allan.taus.kind, defaults.allan.taus.kind);
    EXPECT_EQ(o.fit.confidence, defaults.fit.confidence);
    EXPECT_EQ(o.fit.max_reweight_iterations, defaults.fit.max_reweight_iterations);
    EXPECT_EQ(o.fit.selection_z, defaults.fit.selection_z);
    EXPECT_EQ(o.fit.misfit_p_value, defaults.fit.misfit_p_value);
    EXPECT_EQ(o.fit.ramp_model, defaults.fit.ramp_model);
    EXPECT_EQ(o.fit.tau_correlation, defaults.fit.tau_correlation);
    EXPECT_EQ(o.terms.mode, validation::ModelTerms::Mode::automatic);
    EXPECT_TRUE(o.axis.empty());
    EXPECT_FALSE(o.duration_s);
    EXPECT_TRUE(o.keep_trials);
  }
}

TEST(StudyArgs, EveryArgumentReachesItsOption) {
  StudyArgs a;
  a.trials = 7;
  a.threads = 3;
  a.seed = 99;
  a.methods = "slopes, ceres";
  a.axis = "y";
  a.duration_s = 30.0;
  a.keep_trials = false;
  a.estimator = "adev";
  a.taus = "decade";
  a.terms = "N,B";
  a.confidence = 0.9;
  a.reweight = 2;
  a.selection_z = 2.5;
  a.misfit_p = 0.05;
  a.ramp_model = "deterministic";
  a.tau_correlation = "ignored";
  for (const ArgumentNaming naming : kBoth) {
    const validation::ValidationOptions o = validation::validation_options(a, white_rate_scenario(), naming);
    EXPECT_EQ(o.trials, 7);
    EXPECT_EQ(o.threads, 3);
    EXPECT_EQ(o.seed, 99u);
    EXPECT_EQ(o.methods, (std::vector{analysis::FitMethod::slopes, analysis::FitMethod::ceres}));
    EXPECT_EQ(o.axis, "y");
    EXPECT_EQ(o.duration_s, 30.0);
    EXPECT_FALSE(o.keep_trials);
    EXPECT_EQ(o.estimator, analysis::Estimator::adev);
    EXPECT_EQ(o.allan.taus.kind, analysis::TauGrid::parse("decade").kind);
    EXPECT_EQ(o.terms.to_string(), "N,B");
    EXPECT_EQ(o.fit.confidence, 0.9);
    EXPECT_EQ(o.fit.max_reweight_iterations, 2);
    EXPECT_EQ(o.fit.selection_z, 2.5);
    EXPECT_EQ(o.fit.misfit_p_value, 0.05);
    EXPECT_EQ(o.fit.ramp_model, analysis::RampModel::deterministic);
    EXPECT_EQ(o.fit.tau_correlation, analysis::TauCorrelation::ignored);
  }
  a.methods = "all";
  EXPECT_EQ(validation::validation_options(a, white_rate_scenario(), ArgumentNaming::keyword).methods.size(), 5u);
}

TEST(StudyArgs, ArgumentContextSpellsTheOptionOrTheKeyword) {
  const ErrorContext option = validation::argument_context(ArgumentNaming::option, "tau_correlation", "x");
  EXPECT_EQ(option.source, "--tau-correlation");
  EXPECT_EQ(option.key, "");
  EXPECT_EQ(option.value, "x");
  const ErrorContext keyword = validation::argument_context(ArgumentNaming::keyword, "tau_correlation", "x");
  EXPECT_EQ(keyword.source, "");
  EXPECT_EQ(keyword.key, "tau_correlation");
  EXPECT_EQ(keyword.value, "x");
}

/// One bad argument: the keyword its error names and the value it quotes.
struct BadArgument {
  const char* label;
  void (*spoil)(StudyArgs&);
  const char* keyword;
  const char* value;
  const char* rule;  // a part of the rule
};

const BadArgument kBadArguments[] = {
    {"unknown fit method", [](StudyArgs& a) { a.methods = "ceres, magic"; }, "methods", "magic", "unknown fit method"},
    {"empty method item", [](StudyArgs& a) { a.methods = "ceres,,slopes"; }, "methods", "ceres,,slopes", "empty"},
    {"method twice", [](StudyArgs& a) { a.methods = "ceres,ceres"; }, "methods", "", "listed twice"},
    {"estimator the fit does not take", [](StudyArgs& a) { a.estimator = "mdev"; }, "estimator", "mdev", "oadev, adev"},
    {"estimator in capitals", [](StudyArgs& a) { a.estimator = "OADEV"; }, "estimator", "OADEV", "oadev, adev"},
    {"grid too dense for a fit", [](StudyArgs& a) { a.taus = "log:200"; }, "taus", "log:200", "a fit takes at most"},
    {"grid not a grid", [](StudyArgs& a) { a.taus = "weekly"; }, "taus", "weekly", ""},
    {"unknown term", [](StudyArgs& a) { a.terms = "N,X"; }, "terms", "N,X", "Q, N, B, K, R"},
    {"confidence below the usable range", [](StudyArgs& a) { a.confidence = 1e-7; }, "confidence", "1e-07",
     "usable range"},
    {"confidence above the usable range", [](StudyArgs& a) { a.confidence = 1.0 - 1e-12; }, "confidence",
     "0.999999999999", "usable range"},
    {"reweight passes", [](StudyArgs& a) { a.reweight = 0; }, "reweight", "0", "[1, 100]"},
    {"selection z", [](StudyArgs& a) { a.selection_z = 0.0; }, "selection_z", "0", "positive"},
    {"misfit p", [](StudyArgs& a) { a.misfit_p = 1.0; }, "misfit_p", "1", "[0, 1)"},
    {"ramp model", [](StudyArgs& a) { a.ramp_model = "linear"; }, "ramp_model", "linear", "rw-fm or deterministic"},
    {"tau correlation", [](StudyArgs& a) { a.tau_correlation = "none"; }, "tau_correlation", "none",
     "modelled, ignored"},
    {"trials", [](StudyArgs& a) { a.trials = 0; }, "trials", "0", "[1, 10000000]"},
    {"threads", [](StudyArgs& a) { a.threads = 257; }, "threads", "257", "[1, 256]"},
    {"duration", [](StudyArgs& a) { a.duration_s = -1.0; }, "duration", "-1", "seconds > 0"},
};

TEST(StudyArgs, BothNamingsGiveTheSameErrorNamedEachWay) {
  for (const BadArgument& bad : kBadArguments) {
    StudyArgs a;
    bad.spoil(a);
    std::string rules[2];
    for (int i = 0; i < 2; ++i) {
      const ArgumentNaming naming = kBoth[i];
      try {
        (void)validation::validation_options(a, white_rate_scenario(), naming);
        ADD_FAILURE() << bad.label << ": accepted";
      } catch (const InputError& e) {
        const ErrorContext expected = validation::argument_context(naming, bad.keyword, bad.value);
        EXPECT_EQ(e.context().source, expected.source) << bad.label;
        EXPECT_EQ(e.context().key, expected.key) << bad.label;
        EXPECT_EQ(e.context().value, expected.value) << bad.label;
        EXPECT_NE(e.rule().find(bad.rule), std::string::npos) << bad.label << ": " << e.rule();
        rules[i] = e.rule();
      }
    }
    EXPECT_EQ(rules[0], rules[1]) << bad.label;
  }
}

TEST(StudyArgs, FitMethodsOfAList) {
  EXPECT_EQ(validation::fit_methods_of("all", ArgumentNaming::option).size(), validation::kAllFitMethods.size());
  EXPECT_EQ(validation::fit_methods_of(" paper ,unweighted", ArgumentNaming::option),
            (std::vector{analysis::FitMethod::paper, analysis::FitMethod::unweighted}));
  EXPECT_THROW((void)validation::fit_methods_of("", ArgumentNaming::keyword), InputError);
}

}  // namespace
