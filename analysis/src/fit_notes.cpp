// The fit's notes: their codes' names and the one place their prose is written.
#include <algorithm>
#include <array>
#include <cstdio>
#include <string>
#include <utility>

#include "gyronoise/analysis/fit.hpp"
#include "gyronoise/core/text.hpp"

namespace gyronoise::analysis {
namespace {

constexpr std::array kNoteNames{
    std::pair{FitNoteCode::solver_restarted, "solver_restarted"},
    std::pair{FitNoteCode::solver_not_converged, "solver_not_converged"},
    std::pair{FitNoteCode::reweight_not_settled, "reweight_not_settled"},
    std::pair{FitNoteCode::misfit_widened, "misfit_widened"},
    std::pair{FitNoteCode::no_intervals, "no_intervals"},
    std::pair{FitNoteCode::solvers_disagree, "solvers_disagree"},
    std::pair{FitNoteCode::other_solver_lower, "other_solver_lower"},
    std::pair{FitNoteCode::term_dropped, "term_dropped"},
    std::pair{FitNoteCode::terms_not_supported, "terms_not_supported"},
    std::pair{FitNoteCode::weakly_supported, "weakly_supported"},
    std::pair{FitNoteCode::record_length_unknown, "record_length_unknown"},
    std::pair{FitNoteCode::term_at_zero, "term_at_zero"},
    std::pair{FitNoteCode::no_slope_region, "no_slope_region"},
    std::pair{FitNoteCode::readoff_extrapolated, "readoff_extrapolated"},
    std::pair{FitNoteCode::no_minimum, "no_minimum"},
    std::pair{FitNoteCode::paper_not_positive, "paper_not_positive"},
    std::pair{FitNoteCode::ramp_from_record, "ramp_from_record"},
    std::pair{FitNoteCode::ramp_not_resolved, "ramp_not_resolved"},
};

/// values[i], 0 when the note was made without it (a defect the text then shows).
double value(const FitNote& n, std::size_t i) { return i < n.values.size() ? n.values[i] : 0.0; }

std::string term_name(const std::optional<NoiseTerm>& t) { return t ? std::string(symbol(*t)) : "?"; }

std::string term_list(const std::vector<NoiseTerm>& terms, bool kept) {
  std::string out;
  for (auto t : kAllTerms) {
    const bool in = std::find(terms.begin(), terms.end(), t) != terms.end();
    if (in == kept) out += std::string(out.empty() ? "" : ",") + std::string(symbol(t));
  }
  return out;
}

std::string other_solver(FitMethod m) { return m == FitMethod::nlopt ? "ceres" : "nlopt"; }

}  // namespace

std::string_view name(FitNoteCode c) {
  for (const auto& [code, text] : kNoteNames)
    if (code == c) return text;
  return "?";
}

std::string message(const FitNote& n) {
  const std::string term = "term " + term_name(n.term);
  switch (n.code) {
    case FitNoteCode::solver_restarted:
      return "ceres did not converge from its start (" + n.detail + "); restarted from the NLopt global optimum";
    case FitNoteCode::solver_not_converged:
      return "ceres did not converge: " + n.detail;
    case FitNoteCode::reweight_not_settled:
      return "EDF re-weighting had not settled after " + text::fixed(value(n, 0), 0) +
             " passes (a point's dominant noise type keeps changing)";
    case FitNoteCode::misfit_widened:
      return "the model does not fit the curve (chi2 = " + text::number(value(n, 0), 4) + " against an expected " +
             text::number(value(n, 1), 4) + ", p = " + text::number(value(n, 2), 2) +
             "): intervals widened by a factor " + text::number(value(n, 3), 3);
    case FitNoteCode::no_intervals:
      return "no intervals: the fitted terms are not separable on this curve";
    case FitNoteCode::solvers_disagree: {
      const std::string mine(name(n.solver));
      return mine + " and " + other_solver(n.solver) + " disagree on " + term_name(n.term) + ": " +
             text::number(value(n, 0), 6) + " vs " + text::number(value(n, 1), 6) + " (SI), beyond the " + mine +
             " interval; objective " + text::number(value(n, 2), 8) + " vs " + text::number(value(n, 3), 8);
    }
    case FitNoteCode::other_solver_lower:
      return other_solver(n.solver) + " found a lower objective (" + text::number(value(n, 0), 8) + " < " +
             text::number(value(n, 1), 8) + ") on the same terms";
    case FitNoteCode::term_dropped:
      return term + " dropped: " +
             (n.values.size() >= 2 ? "z = " + text::number(value(n, 0), 3) + " < " + text::number(value(n, 1), 3)
                                   : std::string("singular covariance")) +
             " once " + term_name(n.other_term) + " was added";
    case FitNoteCode::terms_not_supported:
      return "automatic terms: " + term_list(n.terms, true) + " (" + term_list(n.terms, false) +
             " not supported by the curve: z < " + text::number(value(n, 0), 3) + ")";
    case FitNoteCode::weakly_supported:
      return term + " is weakly supported (z = " + text::number(value(n, 0), 2) +
             " < 2: its coefficient is fixed to no better than +-25 %) and not resolved: its interval is the "
             "one-sided " + text::number(100.0 * value(n, 1), 4) + " % upper bound [0, ci_high] (a neighbouring "
             "term left out may be in it)" +
             (n.values.size() >= 3 ? "; its value is the estimate " + text::number(value(n, 2), 4) +
                                         " (SI) corrected for the selection that kept it"
                                   : std::string());
    case FitNoteCode::record_length_unknown:
      return "the record length is unknown: the correlation between taus is not "
             "modelled and the intervals assume independent points";
    case FitNoteCode::term_at_zero:
      return term + " not fitted: it ends at zero";
    case FitNoteCode::no_slope_region:
      return term + " not fitted: no part of the curve has its slope";
    case FitNoteCode::readoff_extrapolated:
      return term + ": the read-off tau " + text::fixed(value(n, 0), 6) +
             " s is outside its slope region; the line was extrapolated";
    case FitNoteCode::no_minimum:
      return "term B not fitted: the curve has no minimum inside its tau range";
    case FitNoteCode::paper_not_positive:
      return term + " not fitted: its A_" + text::fixed(value(n, 0), 0) + " of Eq. (9) is not positive";
    case FitNoteCode::ramp_from_record:
      return "term R from the record's rate trend (|slope| / se = " + text::number(value(n, 0), 3) +
             "); the other terms from the Allan curve of the detrended record";
    case FitNoteCode::ramp_not_resolved:
      return "no rate ramp: the record's rate trend is not significant (|slope| / se = " + text::number(value(n, 0), 3) +
             " < " + text::number(value(n, 1), 3) + ")";
  }
  return "?";
}

}  // namespace gyronoise::analysis
