// The four submodules of the m3po Python module (docs/python.md), each
// filled in by its own file.
#pragma once

#include <pybind11/pybind11.h>

namespace m3po::python {

namespace py = pybind11;

void BindBounds(py::module_& m);      // m3po.bounds: bounds/theorems, choose_k, depth_aware
void BindVerify(py::module_& m);      // m3po.verify: bounds/finite_mdp, verifier, instance_io
void BindEstimators(py::module_& m);  // m3po.estimators: estimators/
void BindEnvs(py::module_& m);        // m3po.envs: envs/

}  // namespace m3po::python
