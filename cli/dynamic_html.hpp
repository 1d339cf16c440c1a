#pragma once
// report.html of a dynamic study: the report's tables and the pictures inline (base64
// PNGs drawn by the plots library), one self-contained file (docs/dynamic-validation.md).
#include <filesystem>
#include <string>

#include "gyronoise/simulator/scenario.hpp"
#include "gyronoise/validation/dynamic_study.hpp"

namespace gyronoise::cli {

/// The check of the output before the study (io/output_target.hpp's rule).
void check_dynamic_html(const std::filesystem::path& directory);

/// Draws the pictures (trial 0's DAVAR surface and, for davar:adaptive, its window trace,
/// both from trial 0's record simulated again from `scenario` (the study's, before its
/// duration override) by the study's seed rule (dynamic_surface.hpp); trial 0's traces with
/// the edges, its N tracks with the truth, the edge-error histograms of every trial) in a
/// private scratch directory and writes directory/report.html atomically around
/// `report_markdown`. Throws InputError when gnuplot fails (naming the picture) or the file
/// cannot be written.
void write_dynamic_html(const std::filesystem::path& directory, const simulator::Scenario& scenario,
                        const validation::DynamicStudyResult& result, const std::string& report_markdown);

}  // namespace gyronoise::cli
