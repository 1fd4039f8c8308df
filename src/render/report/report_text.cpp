#include "report_text.hpp"

#include <algorithm>
#include <array>
#include <memory>

#include <glib.h>

namespace equibal::render {

namespace {

using std::string;
using std::string_view;

// The lowercase Greek alphabet in Unicode order (U+03B1 ... U+03C9, final sigma included), which is also
// the order of the math italic letters U+1D6FC ... U+1D714.
constexpr std::array<string_view, 25> kGreekNames = {
    "alpha", "beta",   "gamma",   "delta", "epsilon", "zeta",    "eta",  "theta", "iota",
    "kappa", "lambda", "mu",      "nu",    "xi",      "omicron", "pi",   "rho",   "varsigma",
    "sigma", "tau",    "upsilon", "phi",   "chi",     "psi",     "omega"};
constexpr std::array<std::pair<string_view, string_view>, 6> kGreekCapitals = {{{"Pi", "\u03A0"},
                                                                                {"Phi", "\u03A6"},
                                                                                {"Sigma", "\u03A3"},
                                                                                {"Delta", "\u0394"},
                                                                                {"Omega", "\u03A9"},
                                                                                {"Psi", "\u03A8"}}};

string utf8(char32_t c) {
    string out;
    if (c < 0x80) {
        out += static_cast<char>(c);
    } else if (c < 0x800) {
        out += static_cast<char>(0xC0 | (c >> 6));
        out += static_cast<char>(0x80 | (c & 0x3F));
    } else if (c < 0x10000) {
        out += static_cast<char>(0xE0 | (c >> 12));
        out += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
        out += static_cast<char>(0x80 | (c & 0x3F));
    } else {
        out += static_cast<char>(0xF0 | (c >> 18));
        out += static_cast<char>(0x80 | ((c >> 12) & 0x3F));
        out += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
        out += static_cast<char>(0x80 | (c & 0x3F));
    }
    return out;
}

// The one code point of `s`, or 0 when `s` is not exactly one.
char32_t single_code_point(string_view s) {
    if (s.empty()) return 0;
    const auto b = static_cast<unsigned char>(s[0]);
    const std::size_t length = b < 0x80 ? 1 : (b >> 5) == 0x6 ? 2 : (b >> 4) == 0xE ? 3 : (b >> 3) == 0x1E ? 4 : 0;
    if (length == 0 || length != s.size()) return 0;
    if (length == 1) return b;
    char32_t c = b & (0x7F >> length);
    for (std::size_t i = 1; i < length; ++i) c = (c << 6) | (static_cast<unsigned char>(s[i]) & 0x3F);
    return c;
}

// A Greek letter's name or character as the plain Unicode letter (for MathML, which italicises it
// itself), or "" when it is not one.
string greek_letter(string_view s) {
    for (std::size_t i = 0; i < kGreekNames.size(); ++i)
        if (s == kGreekNames[i]) return utf8(0x03B1 + static_cast<char32_t>(i));
    for (const auto& [name, letter] : kGreekCapitals)
        if (s == name) return string(letter);
    const char32_t c = single_code_point(s);
    if ((c >= 0x03B1 && c <= 0x03C9) || (c >= 0x0391 && c <= 0x03A9)) return string(s);
    return "";
}

bool is_latin_letter(string_view s) {
    return s.size() == 1 && ((s[0] >= 'a' && s[0] <= 'z') || (s[0] >= 'A' && s[0] <= 'Z'));
}

// A real minus sign for a leading hyphen-minus.
string with_minus(string_view s) {
    string out;
    for (char c : s) {
        if (c == '-')
            out += "\u2212";
        else
            out += c;
    }
    return out;
}

// Unicode's mathematical bold (U+1D400 A, U+1D41A a), which MathML Core needs instead of mathvariant.
string math_bold(string_view s) {
    string out;
    for (char c : s) {
        if (c >= 'A' && c <= 'Z')
            out += utf8(0x1D400 + static_cast<char32_t>(c - 'A'));
        else if (c >= 'a' && c <= 'z')
            out += utf8(0x1D41A + static_cast<char32_t>(c - 'a'));
        else
            out += c;
    }
    return out;
}

string operator_symbol(string_view op) {
    if (op == "sum") return "\u2211";
    if (op == "-") return "\u2212";
    if (op == "<=") return "\u2264";
    if (op == "*") return "\u22C5";
    if (op == "x") return "\u00D7";
    return string(op);
}

bool is_spaced_operator(string_view op) {
    return op == "=" || op == "+" || op == "-" || op == "<=" || op == "\u2264" || op == "x" || op == "\u2212" ||
           op == "\u2248";
}

bool is_fence_operator(const Math& m) {
    if (m.kind() != Math::Kind::Operator) return false;
    const string& v = m.value();
    return v == "(" || v == ")" || v == "[" || v == "]" || v == "|";
}

// Whether a formula is taller than a line of text (a fraction, a sum with limits, a column), so that
// fences around it must stretch.
bool is_tall(const Math& m) {
    using K = Math::Kind;
    switch (m.kind()) {
        case K::Frac:
        case K::UnderOver:
        case K::Column:
            return true;
        case K::Row:
            return std::any_of(m.children().begin(), m.children().end(), [](const Math& c) { return is_tall(c); });
        case K::Sub:
        case K::Sup:
        case K::SubSup:
        case K::Over:
        case K::Under:
            return is_tall(m.children()[0]);
        default:
            return false;
    }
}

string fence_mathml(const Math& fence, bool stretchy) {
    return string(stretchy ? "<mo>" : "<mo stretchy=\"false\">") + escape_html(fence.value()) + "</mo>";
}

// A row's MathML with each pair of fences and what they enclose in an <mrow> of its own, so that the
// fences stretch to their content only (not to a sum beside them), and only when that content is tall:
// a stretchy fence takes the math font's size variant, wider than the text's parenthesis.
string row_mathml(const std::vector<Math>& items) {
    struct Group {
        const Math* open = nullptr;
        string inner;
        bool tall = false;
    };
    std::vector<Group> stack(1);
    bool bar_open = false;
    for (std::size_t i = 0; i < items.size(); ++i) {
        const Math& m = items[i];
        // A minus after a relation or at the start is unary: in an <mrow> with its operand it is a prefix
        // operator, without the spaces of a binary one.
        if (m.kind() == Math::Kind::Operator && m.value() == "-" && i + 1 < items.size() &&
            (i == 0 || (items[i - 1].kind() == Math::Kind::Operator && !is_fence_operator(items[i - 1]))) &&
            !is_fence_operator(items[i + 1])) {
            stack.back().inner += "<mrow>" + m.mathml() + items[i + 1].mathml() + "</mrow>";
            stack.back().tall = stack.back().tall || is_tall(items[i + 1]);
            ++i;
            continue;
        }
        if (!is_fence_operator(m)) {
            stack.back().inner += m.mathml();
            stack.back().tall = stack.back().tall || is_tall(m);
            continue;
        }
        const string& v = m.value();
        const bool opens = v == "(" || v == "[" || (v == "|" && !bar_open);
        if (v == "|") bar_open = !bar_open;
        if (opens) {
            stack.push_back({&m, "", false});
        } else if (stack.size() > 1) {
            const Group g = stack.back();
            stack.pop_back();
            stack.back().inner +=
                "<mrow>" + fence_mathml(*g.open, g.tall) + g.inner + fence_mathml(m, g.tall) + "</mrow>";
            stack.back().tall = stack.back().tall || g.tall;
        } else {
            stack.back().inner += fence_mathml(m, false);
        }
    }
    while (stack.size() > 1) {  // an unclosed fence: kept as it was
        const Group g = stack.back();
        stack.pop_back();
        stack.back().inner += fence_mathml(*g.open, g.tall) + g.inner;
    }
    return "<mrow>" + stack.front().inner + "</mrow>";
}

string element(string_view tag, const std::vector<Math>& children) {
    string out = "<" + string(tag) + ">";
    for (const Math& c : children) out += c.mathml();
    return out + "</" + string(tag) + ">";
}

// The linear form; inside a script (depth > 0) nested scripts are run together (x_{C2}), since the text
// layer's shorthands do not nest.
string linear(const Math& m, int depth) {
    using K = Math::Kind;
    const auto& c = m.children();
    auto script = [&](const char* mark, const Math& s) {
        return depth == 0 ? string(mark) + "{" + linear(s, depth + 1) + "}" : linear(s, depth + 1);
    };
    auto grouped = [&](const Math& x) {
        const bool compound = x.kind() == K::Row && x.children().size() > 1;
        return compound ? "(" + linear(x, depth) + ")" : linear(x, depth);
    };
    switch (m.kind()) {
        case K::Identifier:
            if (is_latin_letter(m.value())) return "<i>" + m.value() + "</i>";
            return math_letter(m.value());
        case K::Number:
            return escape_pango(with_minus(m.value()));
        case K::Operator: {
            // No line break at a relation or an operator: spaces that do not break.
            const string symbol = escape_pango(operator_symbol(m.value()));
            if (m.value() == ",") return ", ";
            if (m.value() == "_") return "";  // a lower bound's bar: the combining low line, after the base
            return is_spaced_operator(m.value()) ? "\u00A0" + symbol + "\u00A0" : symbol;
        }
        case K::Text:
            return " " + escape_pango(m.value()) + " ";
        case K::Bold:
            return "<b>" + escape_pango(m.value()) + "</b>";
        case K::Row: {
            string out;
            for (const Math& x : c) out += linear(x, depth);
            return out;
        }
        case K::Sub:
            return linear(c[0], depth) + script("_", c[1]);
        case K::Sup:
            return linear(c[0], depth) + script("^", c[1]);
        case K::SubSup:
            return linear(c[0], depth) + script("_", c[1]) + script("^", c[2]);
        case K::Frac:
            return grouped(c[0]) + "/" + grouped(c[1]);
        case K::Under:
            if (c[1].kind() == Math::Kind::Operator && c[1].value() == "_") return linear(c[0], depth) + "\u0332";
            return linear(c[0], depth) + script("_", c[1]) + " ";
        case K::Over: {
            // A combining accent after the letter (U+0307 dot, U+0308 two dots, U+0305 bar): Pango places it.
            const string& a = m.value();
            const string combining = a == "\u02D9" ? "\u0307" : a == "\u00A8" ? "\u0308" : "\u0305";
            return linear(c[0], depth) + combining;
        }
        case K::UnderOver:
            return linear(c[0], depth) + script("_", c[1]) + script("^", c[2]) + " ";
        case K::Column: {
            string out = escape_pango(m.value());
            for (std::size_t i = 0; i < c.size(); ++i) out += (i == 0 ? "" : "; ") + linear(c[i], depth);
            return out + escape_pango(m.close());
        }
    }
    return "";
}

}  // namespace

std::string escape_html(std::string_view text) {
    string out;
    out.reserve(text.size() + text.size() / 8);
    for (char c : text) {
        switch (c) {
            case '&':
                out += "&amp;";
                break;
            case '<':
                out += "&lt;";
                break;
            case '>':
                out += "&gt;";
                break;
            case '"':
                out += "&quot;";
                break;
            case '\'':
                out += "&#39;";
                break;
            default:
                out += c;
        }
    }
    return out;
}

std::string escape_pango(std::string_view text) {
    const std::unique_ptr<gchar, decltype(&g_free)> escaped(
        g_markup_escape_text(text.data(), static_cast<gssize>(text.size())), &g_free);
    string out;
    for (const char* p = escaped.get(); *p != '\0'; ++p) {
        if (*p == '{')
            out += "&#123;";  // the text layer's "_{" and "^{" must stay text
        else
            out += *p;
    }
    return out;
}

std::string math_letter(std::string_view letter) {
    const string greek = greek_letter(letter);
    if (greek.empty()) return escape_pango(letter);
    const char32_t c = single_code_point(greek);
    if (c >= 0x03B1 && c <= 0x03C9) return utf8(0x1D6FC + (c - 0x03B1));
    return greek;  // capitals stay upright, as LaTeX's \Pi
}

Math Math::mi(std::string_view text) {
    Math m;
    m.kind_ = Kind::Identifier;
    m.text_ = text;
    return m;
}
Math Math::mn(std::string_view text) {
    Math m;
    m.kind_ = Kind::Number;
    m.text_ = text;
    return m;
}
Math Math::mo(std::string_view text) {
    Math m;
    m.kind_ = Kind::Operator;
    m.text_ = text;
    return m;
}
Math Math::text(std::string_view text) {
    Math m;
    m.kind_ = Kind::Text;
    m.text_ = text;
    return m;
}
Math Math::bold(std::string_view text) {
    Math m;
    m.kind_ = Kind::Bold;
    m.text_ = text;
    return m;
}
Math Math::row(std::vector<Math> items) {
    Math m;
    m.kind_ = Kind::Row;
    m.children_ = std::move(items);
    return m;
}
Math Math::sub(Math base, Math script) {
    Math m;
    m.kind_ = Kind::Sub;
    m.children_ = {std::move(base), std::move(script)};
    return m;
}
Math Math::sup(Math base, Math script) {
    Math m;
    m.kind_ = Kind::Sup;
    m.children_ = {std::move(base), std::move(script)};
    return m;
}
Math Math::subsup(Math base, Math sub, Math sup) {
    Math m;
    m.kind_ = Kind::SubSup;
    m.children_ = {std::move(base), std::move(sub), std::move(sup)};
    return m;
}
Math Math::frac(Math numerator, Math denominator) {
    Math m;
    m.kind_ = Kind::Frac;
    m.children_ = {std::move(numerator), std::move(denominator)};
    return m;
}
Math Math::under(Math base, Math below) {
    Math m;
    m.kind_ = Kind::Under;
    m.children_ = {std::move(base), std::move(below)};
    return m;
}
Math Math::over(Math base, std::string_view accent) {
    Math m;
    m.kind_ = Kind::Over;
    m.children_ = {std::move(base)};
    m.text_ = accent;
    return m;
}
Math Math::underover(Math op, Math below, Math above) {
    Math m;
    m.kind_ = Kind::UnderOver;
    m.children_ = {std::move(op), std::move(below), std::move(above)};
    return m;
}
Math Math::column(std::vector<Math> entries, std::string_view open, std::string_view close) {
    Math m;
    m.kind_ = Kind::Column;
    m.children_ = std::move(entries);
    m.text_ = open;
    m.close_ = close;
    return m;
}

Math Math::sym(std::string_view base, std::string_view subscript) {
    const bool numeric = !subscript.empty() && subscript.find_first_not_of("0123456789") == std::string_view::npos;
    return sub(mi(base), numeric ? mn(subscript) : mi(subscript));
}

Math Math::named(std::string_view name) {
    const std::size_t underscore = name.find('_');
    if (underscore == std::string_view::npos || underscore == 0 || underscore + 1 == name.size()) return mi(name);
    return sym(name.substr(0, underscore), name.substr(underscore + 1));
}

std::string Math::mathml() const {
    switch (kind_) {
        case Kind::Identifier: {
            const string greek = greek_letter(text_);
            if (!greek.empty()) {
                const char32_t c = single_code_point(greek);
                const bool capital = c >= 0x0391 && c <= 0x03A9;
                return string(capital ? "<mi mathvariant=\"normal\">" : "<mi>") + greek + "</mi>";
            }
            return "<mi>" + escape_html(text_) + "</mi>";
        }
        case Kind::Number:
            return "<mn>" + escape_html(with_minus(text_)) + "</mn>";
        case Kind::Operator:
            if (text_ == "\u2009") return "<mspace width=\"0.1667em\"/>";
            return "<mo>" + escape_html(operator_symbol(text_)) + "</mo>";
        case Kind::Text:
            return "<mtext>\u00A0" + escape_html(text_) + "\u00A0</mtext>";
        case Kind::Bold:
            return "<mi>" + math_bold(text_) + "</mi>";
        case Kind::Row:
            return row_mathml(children_);
        case Kind::Sub:
            return element("msub", children_);
        case Kind::Sup:
            return element("msup", children_);
        case Kind::SubSup:
            return element("msubsup", children_);
        case Kind::Frac:
            return element("mfrac", children_);
        case Kind::Under:
            // A lower bound's bar: U+203E, which Chromium and Firefox draw as a bar the base's width.
            if (children_[1].kind() == Kind::Operator && children_[1].value() == "_")
                return "<munder>" + children_[0].mathml() + "<mo>\u203E</mo></munder>";
            return element("munder", children_);
        case Kind::Over:
            return "<mover accent=\"true\">" + children_[0].mathml() + "<mo>" +
                   escape_html(text_ == "\u00AF" ? string("\u203E") : text_) + "</mo></mover>";
        case Kind::UnderOver:
            return element("munderover", children_);
        case Kind::Column: {
            string out = "<mrow><mo>" + escape_html(text_) + "</mo><mtable>";
            for (const Math& c : children_) out += "<mtr><mtd>" + c.mathml() + "</mtd></mtr>";
            return out + "</mtable><mo>" + escape_html(close_) + "</mo></mrow>";
        }
    }
    return "";
}

std::string Math::pango() const { return linear(*this, 0); }

Rich& Rich::text(std::string_view plain) {
    html_ += escape_html(plain);
    pango_ += escape_pango(plain);
    return *this;
}

Rich& Rich::italic(std::string_view plain) {
    html_ += "<i>" + escape_html(plain) + "</i>";
    pango_ += "<i>" + escape_pango(plain) + "</i>";
    return *this;
}

Rich& Rich::bold(std::string_view plain) {
    html_ += "<b>" + escape_html(plain) + "</b>";
    pango_ += "<b>" + escape_pango(plain) + "</b>";
    return *this;
}

Rich& Rich::math(const Math& formula) {
    html_ += "<math>" + formula.mathml() + "</math>";
    pango_ += formula.pango();
    return *this;
}

Rich& Rich::number(std::string_view formatted) {
    html_ += "<span class=\"num\">" + escape_html(formatted) + "</span>";
    pango_ += escape_pango(formatted);
    return *this;
}

Rich& Rich::append(const Rich& other) {
    html_ += other.html_;
    pango_ += other.pango_;
    return *this;
}

}  // namespace equibal::render
