// gyronoise._gyronoise: the extension behind `import gyronoise` (python/gyronoise/__init__.py).
#include "bindings.hpp"

PYBIND11_MODULE(_gyronoise, m) {
  namespace gp = gyronoise::python;
  m.doc() = "gyronoise's engine (C++): Allan analysis, fits, simulation and validation on NumPy arrays. "
            "Use the package gyronoise, which wraps these functions.";
  m.attr("__version__") = GYRONOISE_VERSION_STRING;
  gp::bind_errors(m);
  gp::bind_allan(m);
  gp::bind_simulate(m);
  gp::bind_fit(m);
  gp::bind_validate(m);
  gp::bind_davar(m);
  gp::bind_changes(m);
}
