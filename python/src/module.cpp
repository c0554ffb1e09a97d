// The extension module carepath._carepath: the submodules core, mdp and planner, and the version. The package
// carepath (python/carepath/__init__.py) re-exports them, so scripts write `import carepath`.
#include "bindings.hpp"

#include <carepath/version.hpp>

PYBIND11_MODULE(_carepath, m) {
  m.doc() = "carepath: planning and in-process probabilistic verification for an assistive-care robot";
  m.attr("__version__") = carepath::kVersion;
  m.attr("__commit__") = carepath::source_commit();
  auto core = m.def_submodule("core");
  auto mdp = m.def_submodule("mdp");
  auto planner = m.def_submodule("planner");
  carepath::python::bind_core(core);
  carepath::python::bind_mdp(mdp);
  carepath::python::bind_planner(planner);
}
