// The fit's typed notes: each code's prose (the text the table and JSON print, which
// must stay as it was when the notes were strings) and the codes' names.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "gyronoise/analysis/fit.hpp"

using namespace gyronoise;
using namespace gyronoise::analysis;

namespace {

struct ProseCase {
  FitNote note;
  std::string text;
};

}  // namespace

TEST(FitNotes, EachCodeKeepsItsProse) {
  // The texts below are the prose the fit wrote before its notes had a type (weakly_supported
  // since it states the one-sided bound; the ramp notes are new with fit_record).
  const ProseCase cases[] = {
      {{.code = FitNoteCode::solver_restarted, .detail = "NO_CONVERGENCE"},
       "ceres did not converge from its start (NO_CONVERGENCE); restarted from the NLopt global optimum"},
      {{.code = FitNoteCode::solver_not_converged, .detail = "x"}, "ceres did not converge: x"},
      {{.code = FitNoteCode::reweight_not_settled, .values = {5}},
       "EDF re-weighting had not settled after 5 passes (a point's dominant noise type keeps changing)"},
      {{.code = FitNoteCode::misfit_widened, .values = {123.456, 10.5, 0.00123, 3.42884}},
       "the model does not fit the curve (chi2 = 123.5 against an expected 10.5, p = 0.0012): intervals "
       "widened by a factor 3.43"},
      {{.code = FitNoteCode::no_intervals}, "no intervals: the fitted terms are not separable on this curve"},
      {{.code = FitNoteCode::solvers_disagree, .term = NoiseTerm::K, .solver = FitMethod::ceres,
        .values = {1.5e-5, 1.7e-5, 3.25, 3.5}},
       "ceres and nlopt disagree on K: 1.5e-05 vs 1.7e-05 (SI), beyond the ceres interval; objective 3.25 vs 3.5"},
      {{.code = FitNoteCode::other_solver_lower, .solver = FitMethod::nlopt, .values = {1.0, 2.0}},
       "ceres found a lower objective (1 < 2) on the same terms"},
      {{.code = FitNoteCode::term_dropped, .term = NoiseTerm::B, .other_term = NoiseTerm::K, .values = {0.5, 1.0}},
       "term B dropped: z = 0.5 < 1 once K was added"},
      {{.code = FitNoteCode::term_dropped, .term = NoiseTerm::B, .other_term = NoiseTerm::K},
       "term B dropped: singular covariance once K was added"},
      {{.code = FitNoteCode::terms_not_supported, .terms = {NoiseTerm::N, NoiseTerm::K}, .values = {1.0}},
       "automatic terms: N,K (Q,B,R not supported by the curve: z < 1)"},
      {{.code = FitNoteCode::weakly_supported, .term = NoiseTerm::K, .values = {1.234, 0.95}},
       "term K is weakly supported (z = 1.2 < 2: its coefficient is fixed to no better than +-25 %) and not "
       "resolved: its interval is the one-sided 95 % upper bound [0, ci_high] (a neighbouring term left out may "
       "be in it)"},
      {{.code = FitNoteCode::record_length_unknown},
       "the record length is unknown: the correlation between taus is not modelled and the intervals assume "
       "independent points"},
      {{.code = FitNoteCode::term_at_zero, .term = NoiseTerm::R}, "term R not fitted: it ends at zero"},
      {{.code = FitNoteCode::no_slope_region, .term = NoiseTerm::Q},
       "term Q not fitted: no part of the curve has its slope"},
      {{.code = FitNoteCode::readoff_extrapolated, .term = NoiseTerm::K, .values = {3.0}},
       "term K: the read-off tau 3.000000 s is outside its slope region; the line was extrapolated"},
      {{.code = FitNoteCode::no_minimum, .term = NoiseTerm::B},
       "term B not fitted: the curve has no minimum inside its tau range"},
      {{.code = FitNoteCode::paper_not_positive, .term = NoiseTerm::N, .values = {-1}},
       "term N not fitted: its A_-1 of Eq. (9) is not positive"},
      {{.code = FitNoteCode::ramp_from_record, .term = NoiseTerm::R, .values = {12.345}},
       "term R from the record's rate trend (|slope| / se = 12.3); the other terms from the Allan curve of the "
       "detrended record"},
      {{.code = FitNoteCode::ramp_not_resolved, .values = {0.5, 2.0}},
       "no rate ramp: the record's rate trend is not significant (|slope| / se = 0.5 < 2)"},
  };
  std::set<FitNoteCode> seen;
  for (const auto& c : cases) {
    EXPECT_EQ(message(c.note), c.text) << name(c.note.code);
    seen.insert(c.note.code);
  }
  EXPECT_EQ(seen.size(), static_cast<std::size_t>(FitNoteCode::ramp_not_resolved) + 1) << "a code without a case";
}

TEST(FitNotes, NamesAreDistinctAndKnown) {
  std::set<std::string> names;
  for (int i = 0; i <= static_cast<int>(FitNoteCode::ramp_not_resolved); ++i) {
    const auto n = std::string(name(static_cast<FitNoteCode>(i)));
    EXPECT_NE(n, "?") << i;
    names.insert(n);
  }
  EXPECT_EQ(names.size(), static_cast<std::size_t>(FitNoteCode::ramp_not_resolved) + 1);
}
