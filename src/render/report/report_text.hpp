#pragma once
// Text and formulas for both reports, written once and given in two forms: HTML (escaped, with <i>, <b>,
// <sub> and inline MathML) for report.html, and Pango markup (escaped, with <i>, <b> and the text layer's
// _{ } and ^{ } shorthands, text.hpp) for report.pdf. The two reports then say the same words.
//
// Every string that goes in is escaped for both forms here, so a fragment is safe to paste into either
// document as markup. Names a user chose (the mechanism's name, the input file) never go into a fragment:
// the HTML template and the PDF writer escape those themselves.
#include <string>
#include <string_view>
#include <vector>

namespace equibal::render {

// A formula as a tree: MathML for the HTML report, a linear Pango form for running text in the PDF, and
// the tree itself for the PDF's display equations (report_pdf.cpp lays out fractions, sums and vectors).
class Math {
public:
    enum class Kind {
        Identifier,
        Number,
        Operator,
        Text,
        Bold,
        Row,
        Sub,
        Sup,
        SubSup,
        Frac,
        Under,
        Over,
        UnderOver,
        Column
    };

    static Math mi(std::string_view text);    // an identifier: one letter is italic (x, nu), more upright (sh)
    static Math mn(std::string_view text);    // a number, upright
    static Math mo(std::string_view text);    // an operator or a fence: "=", "+", "(", "[", "sum"
    static Math text(std::string_view text);  // words inside a formula, upright
    static Math bold(std::string_view text);  // a vector or matrix: bold upright (z, q, E)
    static Math row(std::vector<Math> items);
    static Math sub(Math base, Math script);
    static Math sup(Math base, Math script);
    static Math subsup(Math base, Math sub, Math sup);
    static Math frac(Math numerator, Math denominator);
    static Math under(Math base, Math below);                // "minimize" with z below it; a lower bound z with "_"
    static Math over(Math base, std::string_view accent);    // dots of time derivatives, the upper bound's bar
    static Math underover(Math op, Math below, Math above);  // a sum with its limits
    static Math column(std::vector<Math> entries, std::string_view open = "[", std::string_view close = "]");

    // A symbol with a subscript, the common case: sym("Pi", "4") is Pi_4, sym("x", "C", "2") is x_{C_2}.
    static Math sym(std::string_view base, std::string_view subscript);
    // A name from the input (a joint's) as a symbol: up to its first underscore the base, the rest its
    // subscript, so that a compound hinge "B_coupler" reads B with "coupler" under it and a slide "P_ram" P
    // with "ram"; a name without an underscore is mi(name).
    static Math named(std::string_view name);

    Kind kind() const { return kind_; }
    const std::string& value() const { return text_; }  // leaves; fences of Column
    const std::string& close() const { return close_; }
    const std::vector<Math>& children() const { return children_; }

    std::string mathml() const;  // the element(s), without the enclosing <math>
    std::string pango() const;   // linear, for a line of text: "Pi_{4} = F / (m x omega^{2})"

private:
    Kind kind_ = Kind::Row;
    std::string text_, close_;
    std::vector<Math> children_;
};

// The letter as it is typeset in a formula: Latin letters italic, lowercase Greek as Latin Modern Math's
// math italic (U+1D6FC...), as LaTeX and the figures do; anything else unchanged. Names of Greek letters
// ("nu", "omega", "Pi") are accepted too.
std::string math_letter(std::string_view letter);

// A run of text for either report.
class Rich {
public:
    Rich() = default;
    explicit Rich(std::string_view plain) { text(plain); }

    Rich& text(std::string_view plain);  // escaped
    Rich& italic(std::string_view plain);
    Rich& bold(std::string_view plain);
    Rich& math(const Math& formula);           // inline: <math> in HTML, linear in Pango
    Rich& number(std::string_view formatted);  // a formatted number: kept on one line
    Rich& append(const Rich& other);

    const std::string& html() const { return html_; }
    const std::string& pango() const { return pango_; }
    bool empty() const { return html_.empty(); }

private:
    std::string html_, pango_;
};

// Escaping, exposed for tests and for the writers' user strings.
std::string escape_html(std::string_view text);   // & < > " '
std::string escape_pango(std::string_view text);  // g_markup_escape_text, and "{" so that "_{" stays text

}  // namespace equibal::render
