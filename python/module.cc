// The compiled part of the m3po package: m3po._m3po, holding the submodules
// bounds, verify, estimators and envs. Each is also entered in sys.modules under
// its public name, so `import m3po.bounds` and `from m3po.bounds import ...`
// work without a Python file per submodule.
#include <pybind11/pybind11.h>

#include "python/bindings.h"

namespace py = pybind11;

PYBIND11_MODULE(_m3po, m) {
  m.doc() = "Compiled core of the m3po package; import m3po instead.";
  m.attr("__version__") = M3PO_VERSION;
  const py::object modules = py::module_::import("sys").attr("modules");
  const auto submodule = [&](const char* name, const char* doc, void (*bind)(py::module_&)) {
    py::module_ sub = m.def_submodule(name, doc);
    const std::string public_name = std::string("m3po.") + name;
    // Set before binding: functions and classes take their __module__ from it.
    sub.attr("__name__") = public_name;
    bind(sub);
    modules[py::str(public_name)] = sub;
  };
  submodule("bounds",
            "The paper's Theorems 1-7, MBPO's Theorems 4.1-4.3 and the depth-aware discrepancy, "
            "vectorised over numpy arrays, and the branch length k they choose (docs/theory.md).",
            m3po::python::BindBounds);
  submodule("verify",
            "The exact verifier: every theorem's inequality checked on a finite MDP given as numpy "
            "arrays, and the JSON instance format (docs/theory.md, \"Exact verifier\").",
            m3po::python::BindVerify);
  submodule("estimators",
            "eps_m, eps_m', eps_pi, the per-depth errors E_j and the slope d eps_m' / d eps_pi from "
            "arrays of predicted Gaussians (docs/estimators.md).",
            m3po::python::BindEstimators);
  submodule("envs",
            "The environments of `m3po env list` (point-mass, the paper's six MuJoCo tasks, Gymnasium's "
            "HalfCheetah-v4 and Hopper-v4), stepped as Gymnasium's API steps (docs/envs.md).",
            m3po::python::BindEnvs);
}
