#pragma once
// The reports of `equibal run` (issue 10): what they say, built once from the description of the solved
// problem, then written as a self-contained HTML page (report_html.hpp, mustache templates in templates/)
// and as an A4 PDF drawn with Cairo (report_pdf.hpp). Both writers lay out the same Report, so the two
// documents carry the same tables, numbers, captions and words.
//
// Like every renderer, this reads the description (core/solution.hpp) and nothing of the solver.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/solution.hpp"
#include "core/values.hpp"
#include "../plot/numbers.hpp"
#include "report_text.hpp"

namespace equibal::render {

// The animation as the reports describe it (captions) and show it: the HTML's <video> with the MP4 and a
// poster frame, the PDF's strip of key frames. The media come from the animation library
// (render/animation.hpp) and may arrive after the rest of the report is laid out.
struct AnimationInfo {
    int frames = 0;
    double fps = 0.0;
    int width = 0, height = 0;  // [px]
};

struct KeyFrame {
    std::vector<std::uint32_t> argb;  // Cairo's ARGB32, width * height, top row first, opaque
    int width = 0, height = 0;
    double crank_angle_deg = 0.0;
};

struct AnimationMedia {
    std::string mp4;         // H.264 in MP4
    std::string poster_png;  // the frame the <video> shows before it plays
};

// What the paper reports for its case (Table 2 and Sec. 4), as printed there, shown beside our numbers
// when the run is the paper's case.
struct PaperReported {
    std::string_view torque_reduction = "99.99", force_x_reduction = "65.93", force_y_reduction = "98.7";  // [%]
    std::vector<std::string_view> optimum = {
        "0.590216198564465", "-0.25", "-0.000000000458085", "0.189067535151063", "0.134781419546191",
        "-0.000000000512467"};  // z* of Table 2, in the order of z
};

struct ReportInputs {
    const Solution* solution = nullptr;
    const std::vector<ParetoPoint>* front = nullptr;  // equibal sweep's optima for nu = 0 ... 1
    std::string input_label;                          // "the paper's case (embedded)" or the file's path
    std::string input_text;                           // the mechanism file, echoed in the report
    bool paper_case = false;                 // the inputs are the paper's: show its reported values beside ours
    std::string version;                     // the tool's
    std::optional<AnimationInfo> animation;  // absent: the reports say that no animation was made
};

// A paragraph, or a display equation with its number (the paper's, where it has one).
struct Block {
    Rich paragraph;
    std::optional<Math> equation;
    std::string equation_number;  // "8", or "" for none
};
inline Block paragraph(Rich text) { return {std::move(text), std::nullopt, ""}; }
inline Block equation(Math formula, std::string number = "") { return {{}, std::move(formula), std::move(number)}; }

struct Table {
    std::string id;     // the HTML anchor
    std::string title;  // plain, for the PDF's outline: "Table 1: the mechanism"
    Rich caption;       // "Table 1. ..."
    std::vector<Rich> header;
    std::string align;  // one letter per column: l, r or c
    struct Row {
        std::vector<Rich> cells;
        bool emphasis = false;  // the row a reader should look at (the chosen nu, a variable without effect)
    };
    std::vector<Row> rows;
    std::vector<Rich> notes;  // under the table
};

// A figure of the run (render::Figure::name) with what to look for in it.
struct FigureItem {
    std::string name;  // "fig3", "mechanism", ...
    Rich caption;      // "Fig. 3. ... : look for ..."
};

struct Section {
    std::string id;     // anchor, also the PDF's outline entry
    std::string title;  // "The mechanism"
    std::vector<Block> text;
};

struct Report {
    std::string name;  // the mechanism's name: user text, escaped by each writer
    std::string linkage;  // "slider-crank", "four-bar": for the PDF's metadata
    std::string version;
    Rich subtitle;
    std::vector<Rich> highlights;  // the results in a few lines, under the title

    Section mechanism;
    Table parameters;  // Table 1
    FigureItem mechanism_figure;

    Section method;  // with Eq. 2-8 as display equations

    Section design;
    Table design_table;  // in the form of Table 2

    Section shaking;
    Table shaking_table;  // peaks and RMS, initial, balanced, reduction (and the paper's)

    Section figures;
    FigureItem fig3;
    std::optional<AnimationInfo> animation;
    Rich animation_caption;
    std::vector<FigureItem> other_figures;

    Section pareto;
    FigureItem pareto_figure;
    Table pareto_table;

    Section loads;
    Table loads_table;
    std::vector<FigureItem> load_figures;

    Section record;
    Table optimizer_table;
    struct File {
        std::string name;  // a file of the run beside the report
        Rich description;
    };
    std::vector<File> files;
    std::string input_label, input_text;  // user text

    // The sections in reading order, for outlines and tables of contents.
    std::vector<const Section*> sections() const {
        return {&mechanism, &method, &design, &shaking, &figures, &pareto, &loads, &record};
    }
};

Report build_report(const ReportInputs& inputs);

// The figures the reports show, by name, in the order they appear: the writers need exactly these.
std::vector<std::string> report_figure_names(const Report& report);

// `digits` significant digits (numbers.hpp); beyond [1e-3, 1e6) as "3.1 x 10^-13" (Rich, with a superscript).
Rich significant(double value, int digits = 6);

}  // namespace equibal::render
