// _changes: where the noise of a record changes, by penalised segmentation of the record
// itself (analysis/changes.hpp, segment_record; docs/changes.md; python/gyronoise/__init__.py:
// changes()). The edges-on-a-DAVAR-trace detector (detect_edges_on_trace) is not bound yet.
#include <optional>
#include <string>
#include <vector>

#include <pybind11/stl.h>

#include "arrays.hpp"
#include "bindings.hpp"
#include "gyronoise/analysis/changes.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/text.hpp"
#include "options.hpp"

namespace gyronoise::python {
namespace {

analysis::SegmentationOptions segmentation_options(const std::string& method, const std::string& cost,
                                                   const py::handle& penalty, long min_segment, long block,
                                                   double confidence, int max_changes, bool refine,
                                                   double max_transition_s) {
  analysis::SegmentationOptions o;
  o.method = choice(method, "method", {"pelt", "binseg"}) == "binseg" ? analysis::SegmentationMethod::binseg
                                                                     : analysis::SegmentationMethod::pelt;
  o.cost = choice(cost, "cost", {"variance", "mean_variance"}) == "mean_variance"
               ? analysis::SegmentCost::mean_variance
               : analysis::SegmentCost::variance;
  if (py::isinstance<py::str>(penalty)) {
    o.penalty = choice(penalty.cast<std::string>(), "penalty", {"mbic", "bic"}) == "bic" ? analysis::PenaltyKind::bic
                                                                                        : analysis::PenaltyKind::mbic;
  } else if (py::isinstance<py::float_>(penalty) || (py::isinstance<py::int_>(penalty) && !py::isinstance<py::bool_>(penalty))) {
    o.penalty = analysis::PenaltyKind::manual;
    o.penalty_value = penalty.cast<double>();
  } else {
    throw InputError("expected 'mbic', 'bic' or a penalty per change (a number > 0)",
                     {.key = "penalty", .value = std::string(py::repr(penalty))});
  }
  o.min_segment = min_segment;
  o.block = block;
  o.confidence = confidence;
  o.max_changes = max_changes;
  o.refine_transitions = refine;
  o.max_transition_s = max_transition_s;
  o.validate();
  return o;
}

py::dict changes(const py::handle& data, double rate_hz, double t0_s, const std::string& method,
                 const std::string& cost, const py::handle& penalty, long min_segment, long block, double confidence,
                 int max_changes, bool refine, double max_transition_s) {
  // Rate samples only: the segmentation's costs are about the samples' variance.
  const ArrayRecord record = array_record(data, rate_hz, "rate", "");
  if (!std::isfinite(t0_s)) throw InputError("must be finite", {.key = "t0", .value = text::number(t0_s)});
  const analysis::SegmentationOptions o =
      segmentation_options(method, cost, penalty, min_segment, block, confidence, max_changes, refine, max_transition_s);
  analysis::Segmentation s;
  {
    py::gil_scoped_release free_interpreter;
    s = analysis::segment_record(record.samples.values, record.tau0_s, t0_s, o);
  }
  std::vector<std::int64_t> at(s.change_samples.begin(), s.change_samples.end());
  std::vector<double> time(s.edges.size()), low(s.edges.size()), high(s.edges.size()), contrast(s.edges.size());
  py::list direction;
  for (std::size_t i = 0; i < s.edges.size(); ++i) {
    time[i] = s.edges[i].time_s;
    low[i] = s.edges[i].ci_low_s;
    high[i] = s.edges[i].ci_high_s;
    contrast[i] = s.edges[i].contrast;
    direction.append(std::string(analysis::name(s.edges[i].direction)));
  }
  py::dict d;
  d["change_samples"] = to_int_array(at);
  d["time_s"] = to_array(time);
  d["ci_low_s"] = to_array(low);
  d["ci_high_s"] = to_array(high);
  d["direction"] = direction;
  d["contrast"] = to_array(contrast);
  d["penalty"] = s.penalty;
  d["cost"] = s.cost;
  return d;
}

}  // namespace

void bind_changes(py::module_& m) {
  m.def("_changes", &changes, py::arg("data"), py::arg("rate"), py::arg("t0"), py::arg("method"), py::arg("cost"),
        py::arg("penalty"), py::arg("min_segment"), py::arg("block"), py::arg("confidence"), py::arg("max_changes"),
        py::arg("refine_transitions"), py::arg("max_transition"),
        "Internal: the changes of a record by penalised segmentation; see gyronoise.changes.");
}

}  // namespace gyronoise::python
