// PLACEHOLDER (part "edges"): name(EdgeDirection) belongs to the segmentation part
// (segmentation.cpp); defined here only so that this branch links before the merge.
// The integrator deletes this file.
#include "gyronoise/analysis/changes.hpp"

namespace gyronoise::analysis {

std::string_view name(EdgeDirection d) { return d == EdgeDirection::onset ? "onset" : "rest"; }

}  // namespace gyronoise::analysis
