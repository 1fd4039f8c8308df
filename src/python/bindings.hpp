#pragma once
// The Python module `equibal` (issue 24), shared between its two files: module.cpp binds the inputs (the
// io layer's mechanism documents) and the core's entry points (prepare, balance, describe, pareto_front);
// solution.cpp binds the description of a solved problem (core/solution.hpp) and its outputs, which go
// through the command line's own stages (src/cli) and output transaction.
//
// Nothing here reads the solver's internals: the model may change behind prepare()/describe().
#include <memory>
#include <string>

#include <pybind11/pybind11.h>

#include "core/solution.hpp"
#include "io/mechanism_document.hpp"
#include "render/figures/figure.hpp"

namespace equibal::python {

namespace py = pybind11;

// An immutable mechanism: the validated document it came from.
struct PyMechanism {
    std::shared_ptr<const io::MechanismDocument> document;
};

// A solved mechanism: the description, and the mechanism it describes (for the reports' echo of the input).
struct Solved {
    Solution solution;
    std::shared_ptr<const io::MechanismDocument> document;
};
struct PySolution {
    std::shared_ptr<const Solved> solved;
};

// prepare -> balance -> describe, the solve of `equibal solve` (no Python object touched: call it with the
// GIL released).
std::shared_ptr<const Solved> solve_document(std::shared_ptr<const io::MechanismDocument> document);

// A folder argument (str or os.PathLike) as a path.
std::string folder_path(const py::object& folder);

// An equibal.Figure of a figure (it owns its data).
py::object make_figure(render::Figure figure);

void bind_solution(py::module_& m);

}  // namespace equibal::python
