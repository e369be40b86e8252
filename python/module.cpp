// _atlas_bench, the C++ core of the atlas_bench package: the harness's work items with numpy arrays
// and JSON text across the boundary (the package's Python modules give them their signatures).
// C++ errors become Python exceptions with the command line's message: a mesh or value that cannot
// be used is a ValueError, a file that cannot be read or written an OSError.
#include <filesystem>
#include <ios>
#include <nanobind/nanobind.h>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "engine/io/file_error.h"
#include "engine/mesh/mesh_error.h"
#include "engine/sim/no_verdict.h"
#include "harness/run/provenance.h"
#include "python/bindings.h"
#include "python/json_arguments.h"

namespace nb = nanobind;

namespace atlas::python {
namespace {

/// Raises `type` with `message`; bytes that are not UTF-8 (from file names) become U+FFFD, as
/// the result files write them.
void raise(PyObject* type, const char* message) {
  PyObject* text = PyUnicode_DecodeUTF8(message, Py_ssize_t(std::char_traits<char>::length(message)), "replace");
  if (text == nullptr) return;  // the decoding's own error stands
  PyErr_SetObject(type, text);
  Py_DECREF(text);
}

void translate(const std::exception_ptr& p, void*) {
  try {
    std::rethrow_exception(p);
  } catch (const MeshError& e) {
    raise(PyExc_ValueError, e.what());
  } catch (const FileError& e) {
    raise(PyExc_OSError, e.what());
  } catch (const std::filesystem::filesystem_error& e) {
    raise(PyExc_OSError, e.what());
  } catch (const std::ios_base::failure& e) {
    raise(PyExc_OSError, e.what());
  } catch (const ScaleError& e) {
    raise(PyExc_ValueError, e.what());
  } catch (const IntegrationUnstable& e) {
    raise(PyExc_ValueError, e.what());
  } catch (const std::invalid_argument& e) {
    raise(PyExc_ValueError, e.what());
  } catch (const std::out_of_range& e) {
    raise(PyExc_ValueError, e.what());
  } catch (const nlohmann::json::exception& e) {
    raise(PyExc_ValueError, e.what());
  }
}

}  // namespace
}  // namespace atlas::python

NB_MODULE(_atlas_bench, m) {
  m.doc() = "atlas-bench's C++ core; use the atlas_bench package";
  nb::register_exception_translator(atlas::python::translate);
  m.def(
      "provenance", [] { return atlas::python::json_bytes(atlas::provenance("python")); },
      "The tool's version, commit and build as JSON (what every result file records).");
  atlas::python::bind_mesh(m);
  atlas::python::bind_evaluate(m);
  atlas::python::bind_losses(m);
  atlas::python::bind_refine(m);
  atlas::python::bind_render(m);
  atlas::python::bind_store(m);
}
