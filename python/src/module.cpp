// forcenet._core: the compiled half of the forcenet package. The Python half
// (python/forcenet/*.py) gives it its documented names and defaults.
#include <new>

#include "bindings.hpp"
#include "forcenet/error.hpp"
#include "forcenet/version.hpp"

PYBIND11_MODULE(_core, m) {
  namespace fp = forcenet::python;
  m.doc() = "forcenet's C++ library (bindings; use the forcenet package)";
  m.attr("__version__") = FORCENET_VERSION;  // forcenet/version.hpp, from project(VERSION)
  // Bad input is a ValueError carrying the library's one-line message, the
  // line pd-tool prints after "pd-tool: ".
  pybind11::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const forcenet::InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const forcenet::Error& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    }
  });
  fp::bind_network(m);
  fp::bind_analysis(m);
  fp::bind_dem(m);
#ifdef FORCENET_PYTHON_WITH_DEM
  m.attr("with_dem") = true;
#else
  m.attr("with_dem") = false;
#endif
}
