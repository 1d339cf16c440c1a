// The selection-corrected value of a weakly supported term (fit_selection_adjusted.cpp).
#pragma once

namespace gyronoise::analysis::fit_detail {

/// The coefficient `value` (> 0) of a term kept by the automatic selection at
/// z = a / se(a) = `z` (> 0) against `selection_z`, corrected for that selection: the
/// square root of a's mean under its likelihood given that it was kept
/// (docs/validation.md, "An unresolved term's value: corrected for its selection").
double selection_adjusted_value(double value, double z, double selection_z);

}  // namespace gyronoise::analysis::fit_detail
