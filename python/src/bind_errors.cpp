// gyronoise.InputError: the library's InputError (core/error.hpp) as a ValueError that
// carries its context. Attributes: key, value, source, line (0 when none) and rule;
// str() is the library's message ("source:line: key 'k': value 'v': rule").
// A UsageError (a rule between options) becomes an InputError too: in Python both are
// a bad argument. std::bad_alloc stays MemoryError (pybind11's own translation).
#include <Python.h>

#include "arrays.hpp"
#include "bindings.hpp"
#include "gyronoise/core/error.hpp"

namespace gyronoise::python {
namespace {

/// The exception class, created once at import and kept for the interpreter's life.
PyObject* g_input_error = nullptr;

void raise_input_error(const std::string& message, const ErrorContext& context, const std::string& rule) {
  py::object cls = py::reinterpret_borrow<py::object>(g_input_error);
  py::object error = cls(message);
  error.attr("key") = context.key;
  error.attr("value") = context.value;
  error.attr("source") = context.source;
  error.attr("line") = context.line;
  error.attr("rule") = rule;
  PyErr_SetObject(g_input_error, error.ptr());
}

}  // namespace

void bind_errors(py::module_& m) {
  g_input_error = PyErr_NewExceptionWithDoc(
      "gyronoise.InputError",
      "An input broke one of gyronoise's rules (a ValueError). Attributes: key (the argument or "
      "YAML key), value (the offending value as text, may be empty), source (a file or option, may "
      "be empty), line (1-based, 0 when none), rule (what was broken).",
      PyExc_ValueError, nullptr);
  if (g_input_error == nullptr) throw py::error_already_set();
  // Class defaults, so that an InputError raised by the Python side has every attribute.
  py::handle cls(g_input_error);
  cls.attr("key") = "";
  cls.attr("value") = "";
  cls.attr("source") = "";
  cls.attr("line") = 0;
  cls.attr("rule") = "";
  m.add_object("InputError", py::handle(g_input_error));
  py::register_exception_translator([](std::exception_ptr p) {
    if (!p) return;
    try {
      std::rethrow_exception(p);
    } catch (const InputError& e) {
      raise_input_error(e.what(), e.context(), e.rule());
    } catch (const UsageError& e) {
      raise_input_error(e.what(), {}, e.what());
    }
  });
  // Proof hook of the zero-copy rule (python/tests/test_core_arrays.py): the address the
  // engine reads `data` at, and whether a float64 copy was made.
  m.def(
      "_samples_address",
      [](const py::handle& data) {
        const Samples s = samples_from(data, "data");
        return py::make_tuple(reinterpret_cast<std::uintptr_t>(s.values.data()), s.converted);
      },
      py::arg("data"), "Internal: (address of the float64 buffer the engine reads, whether it is a copy).");
}

}  // namespace gyronoise::python
