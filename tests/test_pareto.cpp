// The Pareto figure read back from what it drew (ParetoDrawing): every marker where its optimum's RMS
// coefficients put it, no label over another label or over any marker, optima that print alike (six
// significant digits of both coefficients, as Table 4 prints them) under one label and no others, and the
// file's own optimum ringed only when its nu is one of the sweep's, otherwise a point of its own. On the
// paper's case, examples/offset.toml and small made-up fronts.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <catch2/catch.hpp>

#include "core/balance.hpp"
#include "io/mechanism_file.hpp"
#include "render/figures/figures.hpp"
#include "render/figures/label_placement.hpp"
#include "render/plot/handles.hpp"

using namespace equibal;
using namespace equibal::render;

namespace {

// Draws the figure once (into a recording surface) and returns what it drew.
ParetoDrawing drawing_of(const std::vector<ParetoPoint>& front, const ParetoPoint& file) {
    auto drawn = std::make_shared<ParetoDrawing>();
    const Figure f = pareto_figure(front, file, {}, drawn);
    CHECK(f.name == kParetoFigureName);  // the name the output folder is checked against before the sweep
    cairo_surface_t* surface = record(f);
    cairo_surface_destroy(surface);
    REQUIRE(drawn->frame.box.width > 0.0);
    return *drawn;
}

// A coefficient to six significant digits, rounding (below 1e-9 of the largest) as 0: the test's own
// statement of "prints alike".
std::string printed(double value, double largest) {
    if (std::abs(value) <= 1e-9 * largest) return "0";
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.6g", value);
    return buffer;
}

bool overlap(const Rect& a, const Rect& b) {
    return a.x < b.right() && b.x < a.right() && a.y < b.bottom() && b.y < a.bottom();
}

std::pair<double, double> centre(const Rect& r) { return {r.x + 0.5 * r.width, r.y + 0.5 * r.height}; }

const std::string kNu = "\U0001D708";  // the figures' math italic nu

// Everything the figure must get right, for any front and file.
void check_drawing(const std::vector<ParetoPoint>& front, const ParetoPoint& file, const ParetoDrawing& d) {
    const Frame& f = d.frame;
    // One marker per optimum, where its coefficients are, and the file's last.
    REQUIRE(d.markers.size() == front.size() + 1);
    for (std::size_t i = 0; i < front.size(); ++i) {
        INFO("optimum " << i);
        CHECK(centre(d.markers[i]).first == Approx(f.px(front[i].rms_force_coefficient)).margin(1e-9));
        CHECK(centre(d.markers[i]).second == Approx(f.py(front[i].rms_torque_coefficient)).margin(1e-9));
    }
    // Labels: inside the axes, off each other, off every marker.
    for (std::size_t a = 0; a < d.labels.size(); ++a) {
        const Rect& box = d.labels[a].box;
        INFO("label " << d.labels[a].text);
        CHECK(box.x >= f.box.x);
        CHECK(box.right() <= f.box.right());
        CHECK(box.y >= f.box.y);
        CHECK(box.bottom() <= f.box.bottom());
        for (std::size_t b = a + 1; b < d.labels.size(); ++b) {
            INFO("and label " << d.labels[b].text);
            CHECK_FALSE(overlap(box, d.labels[b].box));
        }
        for (std::size_t m = 0; m < d.markers.size(); ++m) {
            INFO("marker " << m);
            CHECK_FALSE(overlap(box, d.markers[m]));
        }
    }
    // Each optimum under exactly one label; within a label they print alike, across labels they do not.
    double largest4 = 0.0, largest5 = 0.0;
    for (const ParetoPoint& q : front)
        largest4 = std::max(largest4, q.rms_force_coefficient), largest5 = std::max(largest5, q.rms_torque_coefficient);
    auto key = [&](std::size_t i) {
        return std::pair(printed(front[i].rms_force_coefficient, largest4),
                         printed(front[i].rms_torque_coefficient, largest5));
    };
    std::vector<int> label_of(front.size(), -1);
    std::set<std::pair<std::string, std::string>> keys;
    for (std::size_t i = 0; i < front.size(); ++i) keys.insert(key(i));
    const bool every_point = keys.size() <= kMostLabels;
    for (std::size_t l = 0; l < d.labels.size(); ++l) {
        REQUIRE_FALSE(d.labels[l].points.empty());
        CHECK(d.labels[l].text.rfind(kNu + " = ", 0) == 0);
        for (std::size_t i : d.labels[l].points) {
            REQUIRE(i < front.size());
            CHECK(label_of[i] == -1);
            label_of[i] = static_cast<int>(l);
            CHECK(key(i) == key(d.labels[l].points.front()));
        }
    }
    // Every optimum labelled when there are at most kMostLabels that print apart; otherwise a subset of
    // that many at most, the two ends of the sweep and the file's optimum among them.
    std::vector<std::size_t> labelled;
    for (std::size_t i = 0; i < front.size(); ++i) {
        if (every_point) CHECK(label_of[i] >= 0);
        if (label_of[i] < 0) continue;
        labelled.push_back(i);
        for (std::size_t k = i + 1; k < front.size(); ++k)
            if (label_of[k] >= 0 && label_of[i] != label_of[k]) {
                INFO("optima " << i << " and " << k);
                CHECK(key(i) != key(k));
            }
    }
    if (!every_point) {
        CHECK(d.labels.size() <= kMostLabels);
        CHECK(d.labels.size() >= 3);
        CHECK(label_of.front() >= 0);
        CHECK(label_of.back() >= 0);
        if (d.file_in_sweep) CHECK(label_of[d.file_index] >= 0);
    }
    // The file's optimum: ringed in the sweep when its nu is one of the sweep's, else its own point.
    std::optional<std::size_t> in_sweep;
    for (std::size_t i = 0; i < front.size(); ++i)
        if (front[i].nu == file.nu) in_sweep = i;
    CHECK(d.file_in_sweep == in_sweep.has_value());
    char nu[32];
    std::snprintf(nu, sizeof nu, "%g", file.nu);
    CHECK(d.file_legend == "this file (" + kNu + " = " + nu + ")");
    const auto [fx, fy] = centre(d.markers.back());
    if (in_sweep) {
        CHECK(d.file_index == *in_sweep);
        CHECK(fx == Approx(centre(d.markers[*in_sweep]).first).margin(1e-9));
        CHECK(fy == Approx(centre(d.markers[*in_sweep]).second).margin(1e-9));
        CHECK(d.markers.back().width > d.markers[*in_sweep].width);  // a ring round the point
    } else {
        CHECK(fx == Approx(f.px(file.rms_force_coefficient)).margin(1e-9));
        CHECK(fy == Approx(f.py(file.rms_torque_coefficient)).margin(1e-9));
    }
}

std::vector<ParetoPoint> sweep_of(const Problem& problem, int steps) { return pareto_front(prepare(problem), steps); }

Problem offset_problem() { return io::read_problem(std::string(EQUIBAL_SOURCE_DIR) + "/examples/offset.toml"); }

// The label that names optimum `i`.
const ParetoDrawing::Label& label_naming(const ParetoDrawing& d, std::size_t i) {
    for (const ParetoDrawing::Label& l : d.labels)
        for (std::size_t k : l.points)
            if (k == i) return l;
    FAIL("no label names optimum " << i);
    throw 0;
}

}  // namespace

TEST_CASE("pareto figure: examples/offset.toml, labels apart, 0.5 and 0.6 apart, the file's 0.5 ringed",
          "[figures][pareto]") {
    const Problem problem = offset_problem();
    const std::vector<ParetoPoint> front = sweep_of(problem, 11);
    REQUIRE(front.size() == 11);
    const ParetoDrawing d = drawing_of(front, front[5]);
    check_drawing(front, front[5], d);
    // Every optimum of offset differs from the others in the printed digits: eleven labels.
    CHECK(d.labels.size() == 11);
    CHECK(&label_naming(d, 5) != &label_naming(d, 6));
    CHECK(d.file_in_sweep);
    CHECK(d.file_index == 5);
}

TEST_CASE("pareto figure: the paper's case, nu = 0.1 to 0.9 coincide and share one label", "[figures][pareto]") {
    const Problem problem = io::paper_problem();
    const std::vector<ParetoPoint> front = sweep_of(problem, 11);
    const ParetoDrawing d = drawing_of(front, front[5]);
    check_drawing(front, front[5], d);
    const ParetoDrawing::Label& middle = label_naming(d, 1);
    CHECK(middle.points == std::vector<std::size_t>{1, 2, 3, 4, 5, 6, 7, 8, 9});
    CHECK(middle.text == kNu + " = 0.1\u20130.9");
    CHECK(&label_naming(d, 0) != &middle);
    CHECK(&label_naming(d, 10) != &middle);
}

TEST_CASE("pareto figure: a file's nu outside the sweep is its own point, never another nu's ring",
          "[figures][pareto]") {
    // run --nu 0.37 --nu-steps 2: the sweep has nu = 0 and 1 only.
    for (const bool offset : {false, true}) {
        INFO((offset ? "offset" : "paper"));
        Problem problem = offset ? offset_problem() : io::paper_problem();
        problem.settings.nu = 0.37;
        const std::vector<ParetoPoint> front = sweep_of(problem, 2);
        const ParetoPoint file = sweep_of(problem, 1).front();
        REQUIRE(file.nu == 0.37);
        const ParetoDrawing d = drawing_of(front, file);
        check_drawing(front, file, d);
        CHECK_FALSE(d.file_in_sweep);
        CHECK(d.file_legend.find("= 0.37)") != std::string::npos);
        CHECK(d.file_legend.find("= 0)") == std::string::npos);
    }
}

TEST_CASE("pareto figure: optima share a label when both coefficients print alike, and only then",
          "[figures][pareto]") {
    // 0 and 1 differ beyond the sixth digit only (alike); 2 differs from 1 in the sixth digit of Pi4 only,
    // 3 from 2 in the sixth digit of Pi5 only; 4 is where 1 is, but not next to it in the sweep.
    const std::vector<ParetoPoint> front = {{0.0, 1, 0.250000, 0.100000, {}, {}, {}, {}, {}}, {0.25, 1, 0.2500004, 0.1000003, {}, {}, {}, {}, {}},
                                            {0.5, 1, 0.250001, 0.100000, {}, {}, {}, {}, {}},  {0.75, 1, 0.250001, 0.100001, {}, {}, {}, {}, {}},
                                            {1.0, 1, 0.250000, 0.100000, {}, {}, {}, {}, {}}};
    const ParetoDrawing d = drawing_of(front, front[1]);
    check_drawing(front, front[1], d);
    CHECK(d.labels.size() == 3);
    CHECK(label_naming(d, 0).points == std::vector<std::size_t>{0, 1, 4});
    CHECK(label_naming(d, 0).text == kNu + " = 0\u20130.25, 1");
    CHECK(label_naming(d, 2).points == std::vector<std::size_t>{2});
    CHECK(label_naming(d, 3).points == std::vector<std::size_t>{3});
    // Values at rounding level print as 0 and coincide whatever their digits.
    const std::vector<ParetoPoint> zeros = {{0.0, 1, 0.3, 2e-17, {}, {}, {}, {}, {}}, {0.5, 1, 0.3, 7e-17, {}, {}, {}, {}, {}}, {1.0, 1, 0.1, 0.2, {}, {}, {}, {}, {}}};
    const ParetoDrawing z = drawing_of(zeros, zeros[2]);
    check_drawing(zeros, zeros[2], z);
    CHECK(label_naming(z, 0).points == std::vector<std::size_t>{0, 1});
}

TEST_CASE("pareto figure: the four-bar's sweeps of 11, 101 and 1001 steps, round values of nu labelled beyond 12",
          "[figures][pareto]") {
    const Problem problem = io::read_problem((std::filesystem::path(EQUIBAL_SOURCE_DIR) / "examples" / "four_bar.toml").string());
    const PreparedProblem prepared = prepare(problem);
    for (const int steps : {11, 101, 1001}) {
        INFO(steps << " steps");
        const std::vector<ParetoPoint> front = pareto_front(prepared, steps);
        const std::size_t file = static_cast<std::size_t>(steps / 2);  // nu = 0.5, the file's
        REQUIRE(front[file].nu == Approx(0.5));
        const ParetoDrawing d = drawing_of(front, front[file]);
        check_drawing(front, front[file], d);
        // Every optimum of this four-bar prints apart from the others: with 101 and 1001 steps, the labels
        // are those of nu = 0, 0.1, ..., 1, as the 11 steps have them all.
        REQUIRE(d.labels.size() == 11);
        for (std::size_t k = 0; k < 11; ++k) {
            REQUIRE(d.labels[k].points.size() == 1);
            CHECK(front[d.labels[k].points.front()].nu == Approx(0.1 * static_cast<double>(k)).margin(1e-12));
        }
    }
}
