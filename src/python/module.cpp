// The Python module `equibal` (issue 24): mechanisms in (load, loads, paper, with_values), the solve and
// the sweep, and solve_many on every core with the GIL released. The Solution and its outputs are in
// solution.cpp.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "worker_pool.hpp"
#include "cli/commands.hpp"
#include "core/balance.hpp"
#include "core/describe.hpp"
#include "io/mechanism_file.hpp"
#include "io/messages.hpp"
#include "io/results.hpp"
#include "render/figures/figures.hpp"

namespace equibal::python {

std::shared_ptr<const Solved> solve_document(std::shared_ptr<const io::MechanismDocument> document) {
    const Problem& problem = document->problem();
    const PreparedProblem prepared = prepare(problem);
    auto solved = std::make_shared<Solved>();
    solved->solution = describe(prepared, balance(prepared, problem.settings.nu));
    solved->document = std::move(document);
    return solved;
}

namespace {

// ---------------------------------------------------------------------------------------------------------
// Values between Python and the mechanism file

[[noreturn]] void refuse_value(const PyMechanism& m, const std::string& key, std::string_view problem) {
    throw io::InputError(fmt::format("{}: {}: {}", io::escaped_path(m.document->source()), io::escaped(key), problem));
}

// A Python value as a TOML value: bool, int, float (NumPy's scalars too), str, or a sequence of them.
io::TomlValue toml_value(const PyMechanism& m, const std::string& key, py::handle value) {
    if (PyBool_Check(value.ptr())) return {value.cast<bool>()};
    if (py::isinstance<py::int_>(value)) {
        try {
            return {value.cast<std::int64_t>()};
        } catch (const py::cast_error&) {
            refuse_value(m, key, fmt::format("the integer {} does not fit in 64 bits", py::str(value).cast<std::string>()));
        }
    }
    if (py::isinstance<py::float_>(value)) return {value.cast<double>()};
    if (py::isinstance<py::str>(value)) return {value.cast<std::string>()};
    // A NumPy scalar (numpy.int64, numpy.bool_, ...) or a 0-d array: its Python value.
    if (py::hasattr(value, "dtype") && py::hasattr(value, "item") && py::hasattr(value, "ndim") &&
        value.attr("ndim").cast<int>() == 0)
        return toml_value(m, key, value.attr("item")());
    if (py::isinstance<py::sequence>(value) || py::hasattr(value, "__array__")) {
        std::vector<io::TomlValue> elements;
        for (py::handle element : py::iter(value)) elements.push_back(toml_value(m, key, element));
        return {std::move(elements)};
    }
    refuse_value(m, key,
                 fmt::format("cannot be set to a {} (a number, a string, a boolean or a list of them)",
                             py::str(py::type::handle_of(value).attr("__name__")).cast<std::string>()));
}

py::object python_value(const io::TomlValue& v) {
    return std::visit(
        [](const auto& x) -> py::object {
            using T = std::decay_t<decltype(x)>;
            if constexpr (std::is_same_v<T, std::vector<io::TomlValue>>) {
                py::list out;
                for (const io::TomlValue& element : x) out.append(python_value(element));
                return std::move(out);
            } else {
                return py::cast(x);
            }
        },
        v.value);
}

std::string fspath(const py::object& path) { return py::module_::import("os").attr("fspath")(path).cast<std::string>(); }

PyMechanism with_values(const PyMechanism& m, const py::dict& values) {
    std::vector<std::pair<std::string, io::TomlValue>> changes;
    for (auto [key, value] : values) {
        if (!py::isinstance<py::str>(key))
            throw py::type_error("with_values: the keys are key paths as strings, like \"mechanism.coupler_length\"");
        const std::string path = key.cast<std::string>();
        changes.emplace_back(path, toml_value(m, path, value));
    }
    return {std::make_shared<const io::MechanismDocument>(m.document->with_values(changes))};
}

std::string mechanism_repr(const PyMechanism& m) {
    return fmt::format("<equibal.Mechanism '{}' from {} (nu = {}, {} states)>", io::escaped(m.document->problem().mechanism.name),
                       io::escaped_path(m.document->source()), m.document->problem().settings.nu,
                       m.document->problem().settings.states);
}

// ---------------------------------------------------------------------------------------------------------
// Solving

std::vector<std::shared_ptr<const io::MechanismDocument>> documents_of(const py::iterable& mechanisms) {
    std::vector<std::shared_ptr<const io::MechanismDocument>> documents;
    for (py::handle item : mechanisms) {
        if (!py::isinstance<PyMechanism>(item))
            throw py::type_error("solve_many: every element must be an equibal.Mechanism (from load, loads, paper "
                                 "or with_values)");
        documents.push_back(item.cast<const PyMechanism&>().document);
    }
    return documents;
}

// Solves every document on `threads` threads (0: one per core), each taking the next unsolved index, so
// that the solutions are in the order given whatever the threads' speeds. The first failure (by index) is
// rethrown once every thread has stopped.
std::vector<std::shared_ptr<const Solved>> solve_all(const std::vector<std::shared_ptr<const io::MechanismDocument>>& documents,
                                                     int threads) {
    const std::size_t n = documents.size();
    std::vector<std::shared_ptr<const Solved>> solved(n);
    std::vector<std::exception_ptr> failures(n);
    std::atomic<std::size_t> next{0};
    const auto work = [&] {
        for (std::size_t i = next++; i < n; i = next++) {
            try {
                solved[i] = solve_document(documents[i]);
            } catch (...) {
                failures[i] = std::current_exception();
            }
        }
    };
    const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
    run_on_threads(std::min<std::size_t>(n, threads == 0 ? cores : static_cast<unsigned>(threads)), work);
    for (const std::exception_ptr& failure : failures)
        if (failure) std::rethrow_exception(failure);
    return solved;
}

// The force-moment trade-off, as `equibal sweep` computes it, with the file's own optimum for its figure.
struct PyParetoFront {
    std::vector<ParetoPoint> points;
    ParetoPoint file_optimum;
    std::vector<std::string> design_names;
};

PyParetoFront sweep(const PyMechanism& m, int nu_steps) {
    io::check_nu_steps(nu_steps);
    const Problem& problem = m.document->problem();
    py::gil_scoped_release unlocked;
    const PreparedProblem prepared = prepare(problem);
    PyParetoFront front{pareto_front(prepared, nu_steps), {}, design_variable_names(problem.mechanism)};
    front.file_optimum = cli::file_optimum(prepared, front.points);
    return front;
}

template <class Get>
py::array_t<double> column(const std::vector<ParetoPoint>& points, Get get) {
    py::array_t<double> out(static_cast<py::ssize_t>(points.size()));
    auto view = out.mutable_unchecked<1>();
    for (std::size_t i = 0; i < points.size(); ++i) view(static_cast<py::ssize_t>(i)) = get(points[i]);
    return out;
}

void bind_inputs(py::module_& m) {
    py::class_<PyMechanism>(m, "Mechanism", R"doc(
An immutable mechanism: a validated mechanism file (any linkage the file format describes).

Make one with equibal.load(path), equibal.loads(text) or equibal.paper(); make a changed copy with
with_values(). Solve it with equibal.solve(m), many at once with equibal.solve_many([...]).
)doc")
        .def("with_values", &with_values, py::arg("values"), R"doc(
A copy with values changed by the file's own key paths, validated again as a file.

    m.with_values({"mechanism.coupler_length": 0.45, "balancing.nu": 0.3})
    m.with_values({"design.upper[0]": 0.5, "mechanism.crank_pivot": [0.0, 0.02]})

A key path is dotted table names and a key ("balancing.states"), optionally with one index into an array
the file has ("design.initial[3]"). Values are numbers, integers, strings, booleans or lists of them.
Any key of any linkage's schema works: the same reader as the command line's checks the changed
document, and a refusal raises equibal.InputError with its one line (file, key, problem).
)doc")
        .def(
            "get",
            [](const PyMechanism& self, const std::string& key, py::object fallback) {
                const std::optional<io::TomlValue> v = self.document->value(key);
                return v ? python_value(*v) : fallback;
            },
            py::arg("key"), py::arg("default") = py::none(),
            "The value the mechanism's document holds at a key path (\"mechanism.coupler_length\", "
            "\"design.initial[0]\"), or `default` where it has none (then the reader's default applies).")
        .def_property_readonly(
            "name", [](const PyMechanism& self) { return self.document->problem().mechanism.name; },
            "The mechanism's name (its output folder's under output/).")
        .def_property_readonly(
            "source", [](const PyMechanism& self) { return self.document->source(); },
            "Where it came from: the file's path, or the name given to loads(); messages name it.")
        .def_property_readonly(
            "nu", [](const PyMechanism& self) { return self.document->problem().settings.nu; },
            "balancing.nu: the weight of the shaking moment in Eq. 8, in [0, 1].")
        .def_property_readonly(
            "states", [](const PyMechanism& self) { return self.document->problem().settings.states; },
            "balancing.states: the crank angles over one turn, 0 to 360 degrees inclusive.")
        .def_property_readonly(
            "toml", [](const PyMechanism& self) { return self.document->toml(); },
            "The mechanism as TOML: the file's own text, or after with_values() the changed document "
            "(`equibal solve` on it gives the same results).")
        .def("__repr__", &mechanism_repr);

    m.def(
        "load", [](const py::object& path) {
            return PyMechanism{std::make_shared<const io::MechanismDocument>(io::MechanismDocument::read(fspath(path)))};
        },
        py::arg("path"), R"doc(
Reads and validates a mechanism file (TOML, the format of `equibal solve FILE`; "-" reads standard
input). Bad input raises equibal.InputError with the command line's one line.
)doc");
    m.def(
        "loads",
        [](const std::string& text, const std::string& source) {
            return PyMechanism{std::make_shared<const io::MechanismDocument>(
                io::MechanismDocument::parse(text, source, "mechanism"))};
        },
        py::arg("text"), py::arg("source") = "<string>", R"doc(
Parses and validates a mechanism file given as text; `source` names it in messages. Without a `name`
key the mechanism is named "mechanism".
)doc");
    m.def(
        "paper", [] { return PyMechanism{std::make_shared<const io::MechanismDocument>(io::MechanismDocument::paper())}; },
        "The paper's case (examples/paper.toml, embedded): the mechanism of `equibal solve` without a file.");

    m.def(
        "solve",
        [](const PyMechanism& mechanism) {
            std::shared_ptr<const Solved> solved;
            {
                py::gil_scoped_release unlocked;
                solved = solve_document(mechanism.document);
            }
            return PySolution{std::move(solved)};
        },
        py::arg("mechanism"), R"doc(
Balances a mechanism as `equibal solve` does: kinematics (Eq. 3-4), Davies' method (Eq. 2, 5), the
optimum of Eq. 8 within the bounds. Returns a Solution whose numbers are those of results.json.
The GIL is released while it works.
)doc");
    m.def(
        "solve_many",
        [](const py::iterable& mechanisms, int threads) {
            if (threads < 0) throw py::value_error("solve_many: threads must be >= 0 (0: one per core)");
            const auto documents = documents_of(mechanisms);
            std::vector<std::shared_ptr<const Solved>> solved;
            {
                py::gil_scoped_release unlocked;
                solved = solve_all(documents, threads);
            }
            py::list out;
            for (auto& s : solved) out.append(PySolution{std::move(s)});
            return out;
        },
        py::arg("mechanisms"), py::arg("threads") = 0, R"doc(
Solves a list of mechanisms on `threads` threads (0: one per core) with the GIL released, so that other
Python threads run meanwhile. Returns the solutions in the order given, each equal to solve(m).
)doc");

    py::class_<PyParetoFront>(m, "ParetoFront", R"doc(
The force-moment trade-off of `equibal sweep`: the optimum for nu = 0, 1/(n-1), ..., 1. Each column is a
NumPy array, one entry per nu; z has one row per nu.
)doc")
        .def("__len__", [](const PyParetoFront& f) { return f.points.size(); })
        .def_property_readonly("nu", [](const PyParetoFront& f) { return column(f.points, [](const ParetoPoint& p) { return p.nu; }); }, "nu of each optimum.")
        .def_property_readonly("objective", [](const PyParetoFront& f) { return column(f.points, [](const ParetoPoint& p) { return p.objective; }); }, "Eq. 8 at each optimum.")
        .def_property_readonly("rms_force_coefficient", [](const PyParetoFront& f) { return column(f.points, [](const ParetoPoint& p) { return p.rms_force_coefficient; }); }, "RMS Pi4 over the states of Eq. 8.")
        .def_property_readonly("rms_torque_coefficient", [](const PyParetoFront& f) { return column(f.points, [](const ParetoPoint& p) { return p.rms_torque_coefficient; }); }, "RMS Pi5 over the states of Eq. 8.")
        .def_property_readonly(
            "reduction_percent",
            [](const PyParetoFront& f) {
                py::dict out;
                out["torque"] = column(f.points, [](const ParetoPoint& p) { return p.reduction_percent.torque; });
                out["force_x"] = column(f.points, [](const ParetoPoint& p) { return p.reduction_percent.force_x; });
                out["force_y"] = column(f.points, [](const ParetoPoint& p) { return p.reduction_percent.force_y; });
                return out;
            },
            "The peaks' reductions [%] from the initial design, by series (NaN: a rise from zero to rounding).")
        .def_property_readonly(
            "z",
            [](const PyParetoFront& f) {
                const std::size_t cols = f.design_names.size();
                py::array_t<double> out({static_cast<py::ssize_t>(f.points.size()), static_cast<py::ssize_t>(cols)});
                auto view = out.mutable_unchecked<2>();
                for (std::size_t i = 0; i < f.points.size(); ++i)
                    for (std::size_t c = 0; c < cols; ++c)
                        view(static_cast<py::ssize_t>(i), static_cast<py::ssize_t>(c)) = f.points[i].z[c];
                return out;
            },
            "The optimum design vectors, one row per nu, columns in the order of design_variables.")
        .def_property_readonly("design_variables", [](const PyParetoFront& f) { return f.design_names; }, "The names of z's columns.")
        .def("to_csv", [](const PyParetoFront& f) { return io::pareto_csv(f.points, f.design_names); }, "pareto.csv's text, as `equibal sweep` writes it.")
        .def(
            "write",
            [](const PyParetoFront& f, const py::object& folder) {
                const std::string out = folder_path(folder);
                std::vector<io::OutputFile> files;
                {
                    py::gil_scoped_release unlocked;
                    io::check_output_folder(out, cli::sweep_file_names());
                    files = cli::sweep_files(f.points, f.file_optimum, f.design_names);
                    io::write_files(out, files);
                }
                py::list names;
                for (const io::OutputFile& file : files) names.append(file.name);
                return names;
            },
            py::arg("folder"),
            "Writes what `equibal sweep` writes (pareto.csv, pareto.pdf, pareto.svg, pareto.png) into `folder`, in "
            "one transaction. Returns the files' names.")
        .def(
            "figure",
            [](const PyParetoFront& f) { return make_figure(render::pareto_figure(f.points, f.file_optimum)); },
            "The trade-off figure of `equibal sweep` (pareto.*), the file's own optimum marked.");

    m.def("sweep", &sweep, py::arg("mechanism"), py::arg("nu_steps") = 11, R"doc(
The force-moment trade-off (`equibal sweep`): the optimum for nu_steps values of nu from 0 to 1, as a
ParetoFront. The GIL is released while it works.
)doc");
}

}  // namespace

}  // namespace equibal::python

PYBIND11_MODULE(equibal, m) {
    using namespace equibal;
    using namespace equibal::python;
    m.doc() = R"doc(
equibal from Python: dimensionally consistent dynamic balancing of planar mechanisms (slider-cranks,
four-bars), after "Dimensionally Consistent Optimal Dynamic Balancing of Slider-Crank Mechanisms Using
Equimomental Systems and Screw Theory". The same solver, checks and writers as the command line.

    import equibal
    m = equibal.load("examples/paper.toml")            # or equibal.paper(), equibal.loads(text)
    sol = equibal.solve(m.with_values({"balancing.nu": 0.3}))
    sol.balanced.objective, sol.balanced.peak["torque"], sol.balanced.torque   # results.json's numbers
    sol.plot("output/study")                            # the files of `equibal plot`
    sols = equibal.solve_many([m.with_values({"mechanism.coupler_length": l}) for l in (0.4, 0.5)])
)doc";
    py::register_exception<io::InputError>(m, "InputError", PyExc_ValueError);
    m.attr("InputError").attr("__doc__") =
        "Bad input (a mechanism file, a value, an option): the command line's one line naming the file, the key "
        "and the problem. A ValueError.";
    py::register_exception<io::OutputError>(m, "OutputError", PyExc_OSError);
    m.attr("OutputError").attr("__doc__") =
        "An output folder that cannot be written; nothing of the output was written. An OSError.";
    m.attr("__version__") = EQUIBAL_VERSION;
    bind_solution(m);
    bind_inputs(m);
}
