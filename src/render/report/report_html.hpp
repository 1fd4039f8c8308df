#pragma once
// report.html: one self-contained page (figures as inline SVG, the animation as a data: URI, Latin Modern
// embedded with @font-face, formulas as MathML, no script and no external request), filled from the
// mustache template templates/report.html.mustache and its style sheet templates/report.css, which are
// compiled into the binary.
//
// Escaping: every value a user chose (the mechanism's name, the input file) goes through mustache's {{ }},
// which escapes & < > " '. Triple braces {{{ }}} carry only markup this code made and escaped itself: the
// style sheet, the fonts, the figures' SVG, data: URIs and the Rich fragments (keys ending in _html).
#include <map>
#include <string>
#include <string_view>

#include "report.hpp"

namespace equibal::render {

struct HtmlFigure {
    std::string svg;        // inline SVG (no XML declaration), its ids prefixed with the figure's name
    double width_pt = 0.0;  // its printed size
};

// On a phone (a page narrower than 36rem) Fig. 3's panels are stacked, each this many times its printed
// size (scrolled sideways where the screen is narrower): its 7 pt tick labels' digits (0.644 em in Latin
// Modern) are then 7 x 96/72 x 0.644 x 1.35 = 8.1 CSS px tall.
inline constexpr double kPhonePanelScale = 1.35;

struct HtmlAssets {
    std::map<std::string, HtmlFigure> figures;  // by Figure::name: every name of report_figure_names()
    std::string font_css;                       // @font-face rules, latin_modern_font_faces()
    const AnimationMedia* animation = nullptr;  // needed when the report has an animation
};

// @font-face rules embedding Latin Modern Roman (regular, italic, bold) and Latin Modern Math as data:
// URIs, read from the files fontconfig finds for those families (fonts-lmodern). FontError when
// fontconfig gives another family or the file cannot be read.
std::string latin_modern_font_faces();

// The whole page. Throws std::runtime_error when a figure the report shows is missing from `assets` or
// the template does not parse (a build error: the template is compiled in).
std::string report_html(const Report& report, const HtmlAssets& assets);

// The report's title, subtitle and highlights, its shaking table and Fig. 3 (`fig3`: report.fig3's figure)
// as an HTML fragment with its own scoped style and no fonts: how a solution shows itself in a notebook.
std::string report_summary_html(const Report& report, const HtmlFigure& fig3);

// An SVG file's bytes without their XML declaration, for inlining.
std::string inline_svg(std::string_view svg_file);

// RFC 4648 base64, for data: URIs.
std::string base64(std::string_view bytes);

// The template and the style sheet as compiled in (for tests).
std::string_view report_template();
std::string_view report_css();

}  // namespace equibal::render
