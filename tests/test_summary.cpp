// The one summary of the curves (core/summary.hpp): peak, RMS over one turn with each pose once, and the
// change with one rule for rounding, each against an independent computation.
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "core/balance.hpp"
#include "core/describe.hpp"
#include "core/summary.hpp"
#include "io/mechanism_file.hpp"
#include "io/results.hpp"
#include "examples.hpp"

using namespace equibal;

namespace {

// cos over one turn sampled at 0, 1, ..., 360 degrees: the discrete mean of cos^2 over the 360 distinct
// poses is exactly 1/2, while counting 0 and 360 degrees both gives 181/361.
std::vector<double> cosine_turn(int states) {
    std::vector<double> v;
    for (int j = 0; j < states; ++j) v.push_back(std::cos(2.0 * std::numbers::pi * j / (states - 1)));
    return v;
}

}  // namespace

TEST_CASE("summary: RMS over one turn, each pose once, and the peak the largest magnitude", "[core][summary]") {
    const SeriesStats s = stats_of(cosine_turn(361));
    CHECK(s.rms == Approx(std::sqrt(0.5)).epsilon(1e-13));
    CHECK(std::abs(s.rms - std::sqrt(181.0 / 361.0)) > 9e-4);  // not over all 361 states
    CHECK(s.peak == 1.0);
    const SeriesStats negative = stats_of({-3.0, 1.0, 2.0, -3.0});
    CHECK(negative.peak == 3.0);
    CHECK(negative.rms == Approx(std::sqrt((9.0 + 1.0 + 4.0) / 3.0)));
    CHECK(stats_of({2.0}).rms == 2.0);
    CHECK(stats_of({}).rms == 0.0);
}

TEST_CASE("summary: a change is a fall, a rise or unchanged by one rule", "[core][summary]") {
    const double scale = 1000.0;  // rounding below 1e-6
    Change c = change_of(200.0, 50.0, scale);
    CHECK(c.trend == Trend::Fall);
    CHECK(c.percent == Approx(-75.0));
    CHECK(c.reduction() == Approx(75.0));
    c = change_of(1426.62, 2299.05, scale);
    CHECK(c.trend == Trend::Rise);
    CHECK(c.percent == Approx(100.0 * (2299.05 / 1426.62 - 1.0)));
    // Both rounding (the torque of three states, 1.6e-14 -> 6.8e-14): no change, not a rise of 325 %.
    c = change_of(1.6e-14, 6.8e-14, scale);
    CHECK(c.trend == Trend::Unchanged);
    CHECK(c.percent == 0.0);
    // From rounding to a real value: a rise with no ratio.
    c = change_of(1e-12, 3.0, scale);
    CHECK(c.trend == Trend::Rise);
    CHECK(std::isnan(c.percent));
    // To rounding from a real value: a fall of (almost) 100 %, its ratio kept.
    c = change_of(134.6, 2e-13, scale);
    CHECK(c.trend == Trend::Fall);
    CHECK(c.percent > -100.0);
    // Below 0.01 % a change prints as 0.00 %: unchanged.
    CHECK(change_of(100.0, 100.009, scale).trend == Trend::Unchanged);
    CHECK(change_of(100.0, 100.011, scale).trend == Trend::Rise);
    CHECK(change_of(100.0, 99.989, scale).trend == Trend::Fall);
}

TEST_CASE("summary: the paper's case, every series against the curves of results.json", "[core][summary]") {
    const Problem problem = io::paper_problem();
    const PreparedProblem prepared = prepare(problem);
    const Solution s = describe(prepared, balance(prepared, problem.settings.nu));
    // The figure for the stated rule: the paper's initial torque's RMS over 360 poses.
    CHECK(s.summary.torque.initial.rms == Approx(79.8813).margin(5e-5));
    const nlohmann::json j = nlohmann::json::parse(io::results_json(s));
    const auto& curves = j["curves"];
    const std::size_t n = curves["crank_angle_deg"].size();
    REQUIRE(n == 361);
    // Peak and RMS by hand from the written curves.
    auto by_hand = [n](const std::vector<double>& v) {
        double peak = 0.0, sum = 0.0;
        for (std::size_t k = 0; k < n; ++k) peak = std::max(peak, std::fabs(v[k]));
        for (std::size_t k = 0; k + 1 < n; ++k) sum += v[k] * v[k];
        return std::pair{peak, std::sqrt(sum / static_cast<double>(n - 1))};
    };
    for (const char* design : {"initial", "balanced"}) {
        const bool initial = std::string(design) == "initial";
        for (const auto& [key, q] : {std::pair{"torque", &s.summary.torque}, std::pair{"force_x", &s.summary.force_x},
                                     std::pair{"force_y", &s.summary.force_y},
                                     std::pair{"motor_torque", &s.summary.motor_torque}}) {
            const auto [peak, rms] = by_hand(curves[design][key].get<std::vector<double>>());
            const SeriesStats& got = initial ? q->initial : q->balanced;
            CHECK(got.peak == Approx(peak).epsilon(1e-14));
            CHECK(got.rms == Approx(rms).epsilon(1e-12));
            // results.json's own peak and rms are the summary's.
            if (std::string(key) != "motor_torque") {
                CHECK(j[design]["peak"][key].get<double>() == got.peak);
                CHECK(j[design]["rms"][key].get<double>() == got.rms);
            }
        }
        // Every joint: |(fx, fy)| from its written components, or the motor's torque.
        for (std::size_t k = 0; k < s.joints.size(); ++k) {
            const JointInfo& info = s.joints[k];
            const auto& components = curves[design]["joints"][info.name];
            std::vector<double> magnitude(n);
            for (std::size_t i = 0; i < n; ++i) {
                if (info.kind == "motor") magnitude[i] = components["torque"][i].get<double>();
                else if (info.kind == "revolute")
                    magnitude[i] = std::hypot(components["fx"][i].get<double>(), components["fy"][i].get<double>());
                else magnitude[i] = std::fabs(components["normal_force"][i].get<double>());
            }
            const auto [peak, rms] = by_hand(magnitude);
            const SeriesSummary& q = s.summary.joints[k];
            CHECK(q.name == info.name);
            CHECK((initial ? q.initial : q.balanced).peak == Approx(peak).epsilon(1e-12));
            CHECK((initial ? q.initial : q.balanced).rms == Approx(rms).epsilon(1e-12));
        }
    }
    // The reductions of results.json are the summary's changes, negated; the paper's figures to its digits.
    CHECK(j["reduction_percent"]["force_x"].get<double>() == -s.summary.force_x.peak_change.percent);
    CHECK(j["summary"]["force_x"]["peak_change_percent"].get<double>() == s.summary.force_x.peak_change.percent);
    CHECK(s.summary.force_x.peak_change.percent == Approx(-65.93).margin(0.005));
    CHECK(s.summary.force_y.peak_change.percent == Approx(-98.70).margin(0.005));
    CHECK(s.summary.torque.peak_change.trend == Trend::Fall);
    CHECK(s.summary.torque.peak_change.percent > -100.0);
    // The motor's largest delivered power, max(tau omega) over the turn, by hand.
    double power = 0.0;
    for (double tau : curves["balanced"]["motor_torque"].get<std::vector<double>>()) power = std::max(power, tau * s.omega);
    CHECK(s.summary.peak_power_balanced == Approx(power));
}

namespace {

// Largest |value|, and the RMS over the distinct poses (the last state is the first pose again), by hand.
std::pair<double, double> peak_and_rms(const std::vector<double>& v) {
    double peak = 0.0, sum = 0.0;
    for (double x : v) peak = std::max(peak, std::fabs(x));
    for (std::size_t k = 0; k + 1 < v.size(); ++k) sum += v[k] * v[k];
    return {peak, std::sqrt(sum / static_cast<double>(v.size() - 1))};
}

// A written change (percent and trend) is the one from `initial` to `balanced`, a value at most `limit`
// being rounding: both rounding is unchanged (0), from rounding a rise with no ratio (null), a fall to a
// non-zero value below 100 %, and below 0.01 % unchanged, as it prints.
void check_change(const nlohmann::json& percent, const nlohmann::json& trend, double initial, double balanced,
                  double limit) {
    if (initial <= limit && balanced <= limit) {
        CHECK(percent.get<double>() == 0.0);
        CHECK(trend == "unchanged");
        return;
    }
    if (initial <= limit) {
        CHECK(percent.is_null());
        CHECK(trend == "rise");
        return;
    }
    const double expected = 100.0 * (balanced / initial - 1.0);
    CHECK(percent.get<double>() == Approx(expected).epsilon(1e-10).margin(1e-12));
    if (balanced != 0.0) CHECK(percent.get<double>() > -100.0);
    CHECK(trend == (std::fabs(expected) < 0.01 ? "unchanged" : expected < 0 ? "fall" : "rise"));
}

}  // namespace

TEST_CASE("summary: every number of results.json's summary recomputed from its curves, for every example",
          "[core][summary]") {
    for (const auto& example : test::solved_examples()) {
        INFO(example.file);
        const Solution& s = example.solution;
        const nlohmann::json j = nlohmann::json::parse(io::results_json(s));
        const auto& curves = j["curves"];
        auto curve = [&](const char* design, const std::string& key) {
            return curves[design][key].get<std::vector<double>>();
        };
        // The rounding limits: 1e-9 of m L omega^2 for a force and of m L^2 omega^2 for a moment, L the
        // longest link.
        double longest = 0.0;
        for (const Link& l : s.links) longest = std::max(longest, l.length);
        const double force_limit = 1e-9 * s.total_mass * longest * s.omega * s.omega, torque_limit = force_limit * longest;
        // Every series of the summary, per design, by hand from the curves: the shaking screw's components,
        // |F_sh|, the motor's torque and every joint's load.
        struct Expected {
            std::string name;
            const nlohmann::json* written;
            std::vector<double> initial, balanced;
            double limit;
        };
        std::vector<Expected> series;
        for (const char* key : {"torque", "force_x", "force_y", "motor_torque"})
            series.push_back({key, &j["summary"][key], curve("initial", key), curve("balanced", key),
                              std::string(key) == "force_x" || std::string(key) == "force_y" ? force_limit : torque_limit});
        auto magnitude = [&](const char* design) {
            std::vector<double> fx = curve(design, "force_x"), fy = curve(design, "force_y"), out;
            for (std::size_t i = 0; i < fx.size(); ++i) out.push_back(std::hypot(fx[i], fy[i]));
            return out;
        };
        series.push_back({"force", &j["summary"]["force"], magnitude("initial"), magnitude("balanced"), force_limit});
        REQUIRE(j["summary"]["joints"].size() == s.joints.size());
        for (const JointInfo& joint : s.joints) {
            auto load = [&](const char* design) {
                const auto& c = curves[design]["joints"][joint.name];
                std::vector<double> out;
                for (std::size_t i = 0; i < c.begin()->size(); ++i) {
                    if (joint.kind == "motor") out.push_back(c["torque"][i].get<double>());
                    else if (joint.kind == "revolute") out.push_back(std::hypot(c["fx"][i].get<double>(), c["fy"][i].get<double>()));
                    else out.push_back(std::fabs(c["normal_force"][i].get<double>()));
                }
                return out;
            };
            REQUIRE(j["summary"]["joints"].contains(joint.name));
            series.push_back({"joint " + joint.name, &j["summary"]["joints"][joint.name], load("initial"), load("balanced"),
                              joint.kind == "motor" ? torque_limit : force_limit});
        }
        for (const Expected& e : series) {
            INFO(e.name);
            const nlohmann::json& w = *e.written;
            const auto [peak0, rms0] = peak_and_rms(e.initial);
            const auto [peak1, rms1] = peak_and_rms(e.balanced);
            CHECK(w["initial"]["peak"].get<double>() == Approx(peak0).epsilon(1e-14));
            CHECK(w["balanced"]["peak"].get<double>() == Approx(peak1).epsilon(1e-14));
            CHECK(w["initial"]["rms"].get<double>() == Approx(rms0).epsilon(1e-12));
            CHECK(w["balanced"]["rms"].get<double>() == Approx(rms1).epsilon(1e-12));
            CHECK(w["rounding_below"].get<double>() == Approx(e.limit).epsilon(1e-12));
            check_change(w["peak_change_percent"], w["peak_trend"], peak0, peak1, e.limit);
            check_change(w["rms_change_percent"], w["rms_trend"], rms0, rms1, e.limit);
        }
        // Each design's peaks and RMS of the shaking screw, and the reductions of the peaks.
        for (const char* key : {"torque", "force_x", "force_y"}) {
            INFO(key);
            const double limit = std::string(key) == "torque" ? torque_limit : force_limit;
            const auto [peak0, rms0] = peak_and_rms(curve("initial", key));
            const auto [peak1, rms1] = peak_and_rms(curve("balanced", key));
            CHECK(j["initial"]["peak"][key].get<double>() == Approx(peak0).epsilon(1e-14));
            CHECK(j["balanced"]["peak"][key].get<double>() == Approx(peak1).epsilon(1e-14));
            CHECK(j["initial"]["rms"][key].get<double>() == Approx(rms0).epsilon(1e-12));
            CHECK(j["balanced"]["rms"][key].get<double>() == Approx(rms1).epsilon(1e-12));
            const nlohmann::json& reduction = j["reduction_percent"][key];
            if (peak0 <= limit && peak1 > limit) CHECK(reduction.is_null());
            else if (peak0 <= limit) CHECK(reduction.get<double>() == 0.0);
            else CHECK(reduction.get<double>() == Approx(100.0 * (1.0 - peak1 / peak0)).epsilon(1e-10).margin(1e-12));
        }
        // The motor's largest delivered power, max(tau omega, 0).
        for (const char* design : {"initial", "balanced"}) {
            double power = 0.0;
            for (double tau : curve(design, "motor_torque")) power = std::max(power, tau * s.omega);
            CHECK(j["summary"]["peak_delivered_power_w"][design].get<double>() == Approx(power).epsilon(1e-14));
        }
    }
}
