// equibal.Solution: the description of a solved problem (core/solution.hpp) under results.json's keys, and
// its outputs. Every output goes through the command line's own stages (src/cli: commands.hpp, run.hpp)
// with the command line's option parser, so that its files, its checks and its messages are the
// command line's, in the same output transaction.
#include <algorithm>
#include <atomic>
#include <cmath>

#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "cli/command_line.hpp"
#include "cli/commands.hpp"
#include "cli/run.hpp"
#include "io/mechanism_file.hpp"
#include "io/messages.hpp"
#include "io/results.hpp"
#include "render/figures/figures.hpp"
#include "render/plot/text.hpp"
#include "render/report/report.hpp"
#include "render/report/report_html.hpp"

namespace equibal::python {

namespace {

// ---------------------------------------------------------------------------------------------------------
// Arrays

py::array_t<double> array(const std::vector<double>& values) {
    return py::array_t<double>(static_cast<py::ssize_t>(values.size()), values.data());
}

py::array_t<double> point(const Vector2d& p) {
    const double xy[2] = {p.x(), p.y()};
    return py::array_t<double>(2, xy);
}

// One row per state: (states, 2).
py::array_t<double> points(const std::vector<Vector2d>& positions) {
    py::array_t<double> out({static_cast<py::ssize_t>(positions.size()), py::ssize_t{2}});
    auto view = out.mutable_unchecked<2>();
    for (std::size_t j = 0; j < positions.size(); ++j) {
        view(static_cast<py::ssize_t>(j), 0) = positions[j].x();
        view(static_cast<py::ssize_t>(j), 1) = positions[j].y();
    }
    return out;
}

template <class T, class Get>
py::array_t<double> per_state(const std::vector<T>& states, Get get) {
    py::array_t<double> out(static_cast<py::ssize_t>(states.size()));
    auto view = out.mutable_unchecked<1>();
    for (std::size_t j = 0; j < states.size(); ++j) view(static_cast<py::ssize_t>(j)) = get(states[j]);
    return out;
}

// A percentage, or None where it has no value (a rise from zero to rounding), as results.json writes null.
py::object percent(double value) { return std::isnan(value) ? py::none() : py::object(py::float_(value)); }

const char* trend_name(Trend t) { return t == Trend::Fall ? "fall" : t == Trend::Rise ? "rise" : "unchanged"; }

py::dict series_summary(const SeriesSummary& s) {
    auto stats = [](const SeriesStats& v) {
        py::dict d;
        d["peak"] = v.peak;
        d["rms"] = v.rms;
        return d;
    };
    py::dict d;
    d["unit"] = s.unit;
    d["rounding_below"] = kRoundingFraction * s.scale;
    d["initial"] = stats(s.initial);
    d["balanced"] = stats(s.balanced);
    d["peak_change_percent"] = percent(s.peak_change.percent);
    d["peak_trend"] = trend_name(s.peak_change.trend);
    d["rms_change_percent"] = percent(s.rms_change.percent);
    d["rms_trend"] = trend_name(s.rms_change.trend);
    return d;
}

// ---------------------------------------------------------------------------------------------------------
// One design (the initial guess or the optimum)

struct PyDesign {
    std::shared_ptr<const Solved> solved;
    bool balanced = false;
    const DesignSolution& design() const { return balanced ? solved->solution.balanced : solved->solution.initial; }
    const SeriesStats& stats(const SeriesSummary& s) const { return balanced ? s.balanced : s.initial; }
};

py::dict shaking_stats(const PyDesign& d, double SeriesStats::*field) {
    const Summary& s = d.solved->solution.summary;
    py::dict out;
    out["torque"] = d.stats(s.torque).*field;
    out["force_x"] = d.stats(s.force_x).*field;
    out["force_y"] = d.stats(s.force_y).*field;
    return out;
}

py::dict design_joints(const PyDesign& d) {
    const Solution& s = d.solved->solution;
    py::dict out;
    for (std::size_t k = 0; k < s.joints.size(); ++k) {
        const std::vector<std::vector<double>>& components = d.design().joint_loads[k].components;
        const std::size_t states = s.crank_angle_deg.size();
        py::array_t<double> rows({static_cast<py::ssize_t>(states), static_cast<py::ssize_t>(components.size())});
        auto view = rows.mutable_unchecked<2>();
        for (std::size_t j = 0; j < states; ++j)
            for (std::size_t c = 0; c < components.size(); ++c)
                view(static_cast<py::ssize_t>(j), static_cast<py::ssize_t>(c)) = components[c][j];
        out[py::str(s.joints[k].name)] = rows;
    }
    return out;
}

py::list design_point_masses(const PyDesign& d) {
    const Solution& s = d.solved->solution;
    py::list out;
    for (const PointMassTrack& t : d.design().point_masses) {
        py::dict mass;
        mass["link"] = s.links[static_cast<std::size_t>(t.link)].name;
        mass["mass"] = t.mass;
        mass["positions"] = points(t.positions);
        out.append(mass);
    }
    return out;
}

void bind_design(py::module_& m) {
    using D = PyDesign;
    py::class_<D>(m, "Design", R"doc(
One design of a Solution: sol.initial (the file's z0) or sol.balanced (the optimum). Its numbers are
results.json's "initial"/"balanced" and, for the curves, "curves"."initial"/"balanced": one entry per
state, in the order of sol.crank_angle_deg.
)doc")
        .def_property_readonly("label", [](const D& d) { return d.design().label; }, "\"initial\" or \"balanced\".")
        .def_property_readonly("z", [](const D& d) { return array(d.design().z); },
                               "The design vector, in the order of Solution.design_variables [m].")
        .def_property_readonly("objective", [](const D& d) { return d.design().objective; }, "Eq. 8 summed over the states.")
        .def_property_readonly("peak", [](const D& d) { return shaking_stats(d, &SeriesStats::peak); },
                               "Largest |value| of the shaking torque [N m] and force components [N]: "
                               "{\"torque\", \"force_x\", \"force_y\"}.")
        .def_property_readonly("rms", [](const D& d) { return shaking_stats(d, &SeriesStats::rms); },
                               "RMS over one turn (each pose once) of the same series.")
        .def_property_readonly("rms_force_coefficient", [](const D& d) { return d.design().rms_force_coefficient; },
                               "sqrt(mean Pi4^2) over all states, as Eq. 8 sums them.")
        .def_property_readonly("rms_torque_coefficient", [](const D& d) { return d.design().rms_torque_coefficient; },
                               "sqrt(mean Pi5^2) over all states.")
        .def_property_readonly("torque", [](const D& d) { return per_state(d.design().shaking, [](const Screw& w) { return w(0); }); },
                               "The shaking moment on the base about the origin, per state (Eq. 5) [N m].")
        .def_property_readonly("force_x", [](const D& d) { return per_state(d.design().shaking, [](const Screw& w) { return w(1); }); },
                               "The shaking force's x component, per state [N].")
        .def_property_readonly("force_y", [](const D& d) { return per_state(d.design().shaking, [](const Screw& w) { return w(2); }); },
                               "The shaking force's y component, per state [N].")
        .def_property_readonly("motor_torque", [](const D& d) { return array(d.design().motor_torque); },
                               "The motor's couple on the driven link, per state [N m].")
        .def_property_readonly("force_coefficient", [](const D& d) { return per_state(d.design().coefficients, [](const DimensionlessState& x) { return x.Pi4; }); },
                               "Pi4 per state (Eq. 6).")
        .def_property_readonly("torque_coefficient", [](const D& d) { return per_state(d.design().coefficients, [](const DimensionlessState& x) { return x.Pi5; }); },
                               "Pi5 per state (Eq. 7).")
        .def_property_readonly("joints", &design_joints,
                               "Every joint's load by name: an array with one row per state and one column per "
                               "component, named by Solution.joint_components (\"fx\", \"fy\" for a revolute) [N, N m].")
        .def_property_readonly("point_masses", &design_point_masses,
                               "The equimomental point masses (Sec. 2) and point links: a list of {\"link\", "
                               "\"mass\" [kg], \"positions\" (one row per state) [m]}.")
        .def_property_readonly("centre_of_mass", [](const D& d) { return points(d.design().centre_of_mass); },
                               "The moving mechanism's centre of mass, one row per state [m].")
        .def("__repr__", [](const D& d) {
            return fmt::format("<equibal.Design {}: objective {:.6g}>", d.design().label, d.design().objective);
        });
}

// ---------------------------------------------------------------------------------------------------------
// Options as the command line's: keyword arguments become the command's arguments and go through its parser,
// so that a value is checked, and refused, exactly as on the command line.

// The arguments of `equibal <command> --out <folder>` with each keyword argument as its option (--gif-width for
// gif_width). Flags (`flags`) are given when True; `negated` names a flag given as --no-<name> when False.
std::vector<std::string> arguments(const char* command, const std::string& folder, const py::kwargs& options,
                                   std::initializer_list<std::string_view> values,
                                   std::initializer_list<std::string_view> flags = {}, std::string_view negated = {}) {
    std::vector<std::string> args = {"equibal", command, "--out", folder};
    for (auto [key, value] : options) {
        const std::string name = key.cast<std::string>();
        std::string option = "--" + name;
        std::replace(option.begin(), option.end(), '_', '-');
        const auto known = [&](std::initializer_list<std::string_view> names) {
            return std::find(names.begin(), names.end(), name) != names.end();
        };
        if (name == negated) {
            if (!value.cast<bool>()) args.push_back("--no-" + name);
        } else if (known(flags)) {
            if (value.cast<bool>()) args.push_back(option);
        } else if (known(values)) {
            args.push_back(option);
            args.push_back(py::str(value).cast<std::string>());
        } else {
            std::string accepted;
            for (auto list : {values, flags})
                for (std::string_view n : list) accepted += (accepted.empty() ? "" : ", ") + std::string(n);
            if (!negated.empty()) accepted += ", " + std::string(negated);
            throw py::type_error(fmt::format("{}() got an unexpected keyword argument '{}' (it takes {})",
                                             command == std::string_view("run") ? "report" : command, name, accepted));
        }
    }
    return args;
}

cli::CommandLine parse(const std::vector<std::string>& args) {
    std::vector<const char*> argv;
    for (const std::string& a : args) argv.push_back(a.c_str());
    return cli::parse_command_line(static_cast<int>(argv.size()), argv.data());
}

py::list names(const std::vector<io::OutputFile>& files) {
    py::list out;
    for (const io::OutputFile& f : files) out.append(f.name);
    return out;
}

// ---------------------------------------------------------------------------------------------------------
// Figures

// SVG ids unique across everything a notebook shows: two solutions' fig3 would otherwise share glyph ids.
std::string unique_ids(std::string svg) {
    static std::atomic<int> shown{0};
    return render::prefix_svg_ids(svg, fmt::format("equibal{}-", ++shown));
}

constexpr int kNotebookDpi = 110;  // a 174 mm figure is 750 px wide

struct PyFigure {
    std::shared_ptr<const render::Figure> figure;
};

py::bytes bytes_of(std::string s) { return py::bytes(s); }

void bind_figure(py::module_& m) {
    py::class_<PyFigure>(m, "Figure", R"doc(
A figure of a solution (the files of `equibal plot`, e.g. "fig3"), drawn on demand: svg(), png(dpi),
pdf(). In a notebook it shows itself (_repr_svg_, _repr_png_).
)doc")
        .def_property_readonly("name", [](const PyFigure& f) { return f.figure->name; }, "The files' stem: \"fig3\", ...")
        .def_property_readonly("title", [](const PyFigure& f) { return f.figure->title; }, "The PDF's title.")
        .def_property_readonly("width_pt", [](const PyFigure& f) { return f.figure->width_pt; }, "Printed width [pt].")
        .def_property_readonly("height_pt", [](const PyFigure& f) { return f.figure->height_pt; }, "Printed height [pt].")
        .def(
            "svg",
            [](const PyFigure& f) {
                py::gil_scoped_release unlocked;
                return render::svg_bytes(*f.figure);
            },
            "The SVG file's text, as `equibal plot` writes <name>.svg.")
        .def(
            "png",
            [](const PyFigure& f, int dpi) {
                if (dpi < cli::kMinDpi || dpi > cli::kMaxDpi)
                    throw io::InputError(fmt::format("dpi: must be an integer in [{}, {}], got {}", cli::kMinDpi, cli::kMaxDpi, dpi));
                std::string png;
                {
                    py::gil_scoped_release unlocked;
                    png = render::png_bytes(*f.figure, dpi);
                }
                return bytes_of(std::move(png));
            },
            py::arg("dpi") = render::kDefaultDpi, "The PNG file's bytes at `dpi`, as `equibal plot --dpi` writes it.")
        .def(
            "pdf",
            [](const PyFigure& f) {
                std::string pdf;
                {
                    py::gil_scoped_release unlocked;
                    pdf = render::pdf_bytes(*f.figure, cli::creator());
                }
                return bytes_of(std::move(pdf));
            },
            "The PDF file's bytes, as `equibal plot` writes <name>.pdf.")
        .def(
            "_repr_svg_",
            [](const PyFigure& f) {
                py::gil_scoped_release unlocked;
                return unique_ids(render::svg_bytes(*f.figure, render::SvgMode::Inline));
            },
            "The figure as inline SVG, for Jupyter.")
        .def(
            "_repr_png_",
            [](const PyFigure& f) {
                std::string png;
                {
                    py::gil_scoped_release unlocked;
                    png = render::png_bytes(*f.figure, kNotebookDpi);
                }
                return bytes_of(std::move(png));
            },
            "The figure as a PNG at 110 dpi, for Jupyter.")
        .def("__repr__", [](const PyFigure& f) {
            return fmt::format("<equibal.Figure {} ({:.0f} x {:.0f} pt)>", f.figure->name, f.figure->width_pt,
                               f.figure->height_pt);
        });
}

// ---------------------------------------------------------------------------------------------------------
// The solution

using S = PySolution;
const Solution& of(const S& s) { return s.solved->solution; }

py::dict geometry(const S& self) {
    const Solution& s = of(self);
    py::dict joints;
    for (const NamedPoint& p : s.points) joints[py::str(p.name)] = points(p.positions);
    py::list links;
    for (const Link& l : s.links) {
        py::dict link;
        link["name"] = l.name;
        link["joints"] = l.joints;
        links.append(link);
    }
    py::dict out;
    out["joints"] = joints;
    out["links"] = links;
    // As results.json's geometry: a fixed guide's line; a slot's carrier and the two of its points its line
    // runs through.
    for (const Guide& g : s.guides) {
        py::dict guide;
        if (g.fixed()) {
            guide["point"] = point(g.point);
            guide["direction"] = point(g.direction);
        } else {
            guide["carrier"] = g.carrier;
            guide["line_points"] = g.line_points;
        }
        out[py::str(g.name)] = guide;
    }
    return out;
}

py::dict summary(const S& self) {
    const Summary& s = of(self).summary;
    py::dict joints;
    for (const SeriesSummary& j : s.joints) joints[py::str(j.name)] = series_summary(j);
    py::dict power;
    power["initial"] = s.peak_power_initial;
    power["balanced"] = s.peak_power_balanced;
    py::dict out;
    out["torque"] = series_summary(s.torque);
    out["force_x"] = series_summary(s.force_x);
    out["force_y"] = series_summary(s.force_y);
    out["force"] = series_summary(s.force);
    out["motor_torque"] = series_summary(s.motor_torque);
    out["joints"] = joints;
    out["peak_delivered_power_w"] = power;
    return out;
}

py::dict optimizer(const S& self) {
    const OptimizerReport& r = of(self).optimizer;
    py::dict d;
    d["algorithm"] = r.algorithm;
    d["status"] = r.status;
    d["evaluations"] = r.evaluations;
    d["starts"] = r.starts;
    d["seconds"] = r.seconds;
    d["objective"] = r.objective;
    d["projected_gradient_norm"] = r.projected_gradient_norm;
    d["global"] = r.global;
    d["flat_directions"] = r.flat_directions;
    return d;
}

py::dict mechanism_parameters(const S& self) {
    py::dict d;
    for (const Parameter& p : of(self).parameters)
        d[py::str(p.key)] = p.values.size() == 1 ? py::object(py::float_(p.values[0])) : py::object(array(p.values));
    return d;
}

py::dict dimensionless(const S& self) {
    const auto& c = of(self).initial.coefficients;  // Pi1..Pi3 depend on the kinematics only
    py::dict d;
    d["Pi1"] = per_state(c, [](const DimensionlessState& x) { return x.Pi1; });
    d["Pi2"] = per_state(c, [](const DimensionlessState& x) { return x.Pi2; });
    d["Pi3"] = per_state(c, [](const DimensionlessState& x) { return x.Pi3; });
    return d;
}

py::dict kinematic_groups(const S& self) {
    py::dict d;
    for (const KinematicGroup& g : of(self).kinematic_groups) d[py::str(g.name)] = array(g.values);
    return d;
}

// What each group is, as results.json's curves.kinematic_groups says it beside its values.
py::dict kinematic_group_info(const S& self) {
    py::dict d;
    for (const KinematicGroup& g : of(self).kinematic_groups) {
        py::dict info;
        info["link"] = g.link;
        info["kind"] = g.kind;
        info["description"] = g.description;
        if (!g.angular()) info["carrier"] = g.carrier.empty() ? std::string("ground") : g.carrier;
        if (!g.paper.empty()) info["paper"] = g.paper;
        d[py::str(g.name)] = info;
    }
    return d;
}

py::dict figures(const S& self, const py::kwargs& options) {
    const cli::PlotOptions plot = parse(arguments("plot", "unused", options, {"size", "pose"})).plot;
    std::vector<render::Figure> made;
    {
        py::gil_scoped_release unlocked;
        made = render::solution_figures(of(self), {*plot.preset, plot.pose_deg});
    }
    py::dict out;
    for (render::Figure& f : made) {
        const std::string name = f.name;
        out[py::str(name)] = make_figure(std::move(f));
    }
    return out;
}

py::list write(const S& self, const py::object& folder) {
    const cli::SolveOptions options = parse(arguments("solve", folder_path(folder), py::kwargs(), {})).solve;
    std::vector<io::OutputFile> files;
    {
        py::gil_scoped_release unlocked;
        io::check_output_folder(options.out, cli::solve_file_names());
        files = cli::solve_files(of(self));
        io::write_files(options.out, files);
    }
    return names(files);
}

py::list plot(const S& self, const py::object& folder, const py::kwargs& kwargs) {
    const cli::PlotOptions options =
        parse(arguments("plot", folder_path(folder), kwargs, {"size", "format", "dpi", "pose", "max_output"})).plot;
    std::vector<io::OutputFile> files;
    {
        py::gil_scoped_release unlocked;
        cli::check_plot(options, of(self).states, options.out);
        files = cli::plot_files(of(self), options);
        io::write_files(options.out, files);
    }
    return names(files);
}

py::dict animate(const S& self, const py::object& folder, const py::kwargs& kwargs) {
    const cli::AnimateOptions options =
        parse(arguments("animate", folder_path(folder), kwargs,
                        {"frames", "resolution", "fps", "gif_width", "gl", "max_output"}, {"quiet"}))
            .animate;
    cli::AnimationWritten written;
    std::string backend;
    {
        py::gil_scoped_release unlocked;
        cli::check_animate(options, of(self).states, options.out);
        io::OutputTransaction transaction(options.out);
        transaction.scratch_folder();
        written = cli::write_animation(transaction, of(self), options, [&](const render::FrameRenderer& renderer) {
            backend = renderer.context().description();
        });
    }
    py::dict out;
    out["frames"] = written.frames;
    out["seconds"] = written.seconds;
    out["backend"] = backend;
    return out;
}

// The input's name in the reports: the command line's for the paper's case and for a file as read; a study's
// copy says which keys it set, so that a report never passes a changed mechanism off as the file.
std::string input_label(const io::MechanismDocument& document) {
    if (document.is_embedded_paper()) return cli::source_label("");
    std::string label = io::escaped_path(document.source());
    const std::vector<std::string> keys = document.changed_keys();
    for (std::size_t k = 0; k < keys.size(); ++k)
        label += (k == 0 ? " with " : k + 1 == keys.size() ? " and " : ", ") + io::escaped(keys[k]);
    return keys.empty() ? label : label + " set from Python";
}

py::list report(const S& self, const py::object& folder, const py::kwargs& kwargs) {
    const cli::RunOptions options =
        parse(arguments("run", folder_path(folder), kwargs, {"nu_steps", "max_output"}, {"frames"}, "animation")).run;
    cli::SolvedInput input;
    input.problem = self.solved->document->problem();
    input.input_text = self.solved->document->toml();
    input.source = input_label(*self.solved->document);
    input.solution = of(self);
    cli::RunSummary summary;
    {
        py::gil_scoped_release unlocked;
        cli::Progress progress(cli::Progress::Mode::Quiet, {});
        summary = cli::run(options, progress, {}, &input);
    }
    py::list out;
    for (const std::string& f : summary.files) out.append(f);
    return out;
}

std::string summary_html(const S& self) {
    py::gil_scoped_release unlocked;
    const Solution& s = of(self);
    const io::MechanismDocument& document = *self.solved->document;
    render::ReportInputs inputs;
    inputs.solution = &s;
    inputs.input_label = input_label(document);
    inputs.input_text = document.toml();
    inputs.paper_case = io::is_paper_case(document.problem());
    inputs.version = EQUIBAL_VERSION;
    const render::Report report = render::build_report(inputs);
    const render::Figure fig3 = render::fig3_figure(s);
    const render::HtmlFigure svg{unique_ids(render::svg_bytes(fig3, render::SvgMode::Inline)), fig3.width_pt};
    return render::report_summary_html(report, svg);
}

std::string solution_repr(const S& self) {
    const Solution& s = of(self);
    return fmt::format("<equibal.Solution of '{}' ({}, nu = {}, {} states): objective {:.6g} -> {:.6g}, {}>", s.name,
                       s.linkage, s.nu, s.states, s.initial.objective, s.balanced.objective,
                       s.optimizer.global.rfind("certified", 0) == 0 ? "certified global" : "not certified global");
}

}  // namespace

py::object make_figure(render::Figure figure) {
    return py::cast(PyFigure{std::make_shared<const render::Figure>(std::move(figure))});
}

void bind_solution(py::module_& m) {
    bind_design(m);
    bind_figure(m);
    py::class_<S>(m, "Solution", R"doc(
A solved mechanism (equibal.solve): every number of `equibal solve`'s results.json, named by its keys.
sol.initial and sol.balanced are the two designs (objective, z, peak, rms, the curves as NumPy arrays,
joints["B"] with one row per state); beside them the crank angles, the certificate, the variables without
effect and the summary. Outputs (write, plot, animate, report) are the command line's files, written
in one transaction; in a notebook a Solution shows the report's summary with Fig. 3.
)doc")
        .def_property_readonly("name", [](const S& s) { return of(s).name; }, "The mechanism's name.")
        .def_property_readonly("linkage", [](const S& s) { return of(s).linkage; }, "\"slider-crank\", \"four-bar\", ...")
        .def_property_readonly(
            "design_variables",
            [](const S& s) {
                std::vector<std::string> names;
                for (const DesignVariable& v : of(s).design) names.push_back(v.name);
                return names;
            },
            "The names of z's entries: r1, xC1, yC1, ...")
        .def_property_readonly("nu", [](const S& s) { return of(s).nu; }, "The weight of the shaking moment in Eq. 8.")
        .def_property_readonly("states", [](const S& s) { return of(s).states; }, "The number of states.")
        .def_property_readonly("initial", [](const S& s) { return PyDesign{s.solved, false}; }, "The initial design (z0).")
        .def_property_readonly("balanced", [](const S& s) { return PyDesign{s.solved, true}; }, "The optimum.")
        .def_property_readonly(
            "bounds",
            [](const S& s) {
                std::vector<double> lower, upper;
                for (const DesignVariable& v : of(s).design) {
                    lower.push_back(v.lower);
                    upper.push_back(v.upper);
                }
                py::dict d;
                d["lower"] = array(lower);
                d["upper"] = array(upper);
                return d;
            },
            "{\"lower\", \"upper\"}: z's bounds [m].")
        .def_property_readonly(
            "reduction_percent",
            [](const S& s) {
                const Summary& q = of(s).summary;
                py::dict d;
                d["torque"] = percent(q.torque.peak_change.reduction());
                d["force_x"] = percent(q.force_x.peak_change.reduction());
                d["force_y"] = percent(q.force_y.peak_change.reduction());
                return d;
            },
            "The peaks' reductions [%] (None: a rise from zero to rounding, which has no ratio).")
        .def_property_readonly("summary", &summary,
                               "Peak, RMS and change of every series (results.json's \"summary\"): torque, force_x, "
                               "force_y, force, motor_torque, joints, peak_delivered_power_w.")
        .def_property_readonly(
            "no_effect",
            [](const S& s) {
                std::vector<std::string> names;
                for (const DesignVariable& v : of(s).design)
                    if (v.no_effect) names.push_back(v.name);
                return names;
            },
            "The design variables without effect on the objective (kept at z0).")
        .def_property_readonly("optimizer", &optimizer, "results.json's \"optimizer\": algorithm, status, starts, ...")
        .def_property_readonly("certificate", [](const S& s) { return of(s).optimizer.global; },
                               "Why the optimum is global (\"certified: ...\"), or how it was searched.")
        .def_property_readonly("certified", [](const S& s) { return of(s).optimizer.global.rfind("certified", 0) == 0; },
                               "Whether the optimum is certified global.")
        .def_property_readonly("mechanism", &mechanism_parameters,
                               "The mechanism's inputs (results.json's \"mechanism\"), units in the keys.")
        .def_property_readonly("crank_angle_deg", [](const S& s) { return array(of(s).crank_angle_deg); },
                               "The driver's angle per state [deg].")
        .def_property_readonly("dimensionless", &dimensionless, "Pi1, Pi2, Pi3 per state (the kinematics' groups).")
        .def_property_readonly("kinematic_groups", &kinematic_groups,
                               "Every kinematic group of Sec. 3.1 per state, by name (results.json's "
                               "curves.kinematic_groups): '<link>_angular_velocity' (omega_i / omega) and "
                               "'<link>_angular_acceleration' (alpha_i / omega^2) for each moving link with two or "
                               "more points but the driver; '<block>_velocity_along_line' (v / (x omega)) and "
                               "'<block>_acceleration_along_line' (a / (x omega^2)) for each slide's block, along its "
                               "line relative to the line's carrier. Pi1..Pi3 (dimensionless) are three of them.")
        .def_property_readonly("kinematic_group_info", &kinematic_group_info,
                               "What each of kinematic_groups is, by the same names: its 'link', 'kind' and "
                               "'description'; a block's 'carrier' (the link that carries its line, or 'ground'); "
                               "'paper' ('Pi1', 'Pi2' or 'Pi3') on the three that dimensionless holds.")
        .def_property_readonly(
            "joint_components",
            [](const S& s) {
                py::dict d;
                for (const JointInfo& j : of(s).joints) d[py::str(j.name)] = j.components;
                return d;
            },
            "Each joint's components, the columns of Design.joints[name].")
        .def_property_readonly("geometry", &geometry,
                               "Joint positions per state, the links, and each guide as results.json's geometry has it (a fixed guide's point and direction, a slot's carrier and line points).")
        .def_property_readonly(
            "input", [](const S& s) { return PyMechanism{s.solved->document}; }, "The Mechanism it solves.")
        .def("to_json", [](const S& s) { return io::results_json(of(s)); }, "results.json's text.")
        .def("curves_csv", [](const S& s) { return io::curves_csv(of(s)); }, "curves.csv's text.")
        .def("figures", &figures, R"doc(
Every figure `equibal plot` draws, by name ("fig3", "fig3a_torque", ..., "mechanism"), as Figures.
Keyword arguments as equibal plot's options: size="springer"|"ieee"|"elsevier"|"slide", pose=60.
)doc")
        .def("write", &write, py::arg("folder"),
             "Writes what `equibal solve` writes (results.json, curves.csv) into `folder`, in one transaction. "
             "Returns the files' names.")
        .def("plot", &plot, py::arg("folder"), R"doc(
Writes what `equibal plot` writes (every figure as PDF, SVG and PNG, fig3.tex, curves.csv) into `folder`,
in one transaction. Keyword arguments are its options: size, format ("pdf,svg,png"), dpi, pose,
max_output ("2GB"); refused values raise InputError with its message. Returns the files' names.
The GIL is released while it draws.
)doc")
        .def("animate", &animate, py::arg("folder"), R"doc(
Writes what `equibal animate` writes (frames/frame_NNNN.png, animation.mp4, animation.gif) into
`folder`, in one transaction. Keyword arguments are its options: frames, resolution ("1280x720"), fps,
gif_width, gl ("auto", "egl", "osmesa"), max_output, quiet. Returns {"frames", "seconds", "backend"}.
The GIL is released while it renders.
)doc")
        .def("report", &report, py::arg("folder"), R"doc(
Writes everything `equibal run` writes (results, sweep, figures, animation, report.html and report.pdf)
into `folder`, in one transaction, for this solution. Keyword arguments are its options: nu_steps,
animation (False: --no-animation), frames, max_output. Returns the files' names. The GIL is released
while it works.
)doc")
        .def("_repr_html_", &summary_html, "The report's summary with Fig. 3 inline as SVG, for Jupyter.")
        .def("__repr__", &solution_repr);
}

std::string folder_path(const py::object& folder) {
    return py::module_::import("os").attr("fspath")(folder).cast<std::string>();
}

}  // namespace equibal::python
