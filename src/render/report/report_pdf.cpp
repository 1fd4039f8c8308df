#include "report_pdf.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <stdexcept>

#include <cairo-pdf.h>
#include <fmt/format.h>

#include "../plot/handles.hpp"
#include "../plot/style.hpp"
#include "../plot/text.hpp"

namespace equibal::render {

namespace {

using std::string;

// ---------------------------------------------------------------------------------------------------------
// The page

// Text width 174 mm: a Springer two-column figure (the figures' default preset) is placed at 100 %.
constexpr double kMargin = mm(18.0);
constexpr double kTextWidth = kA4Width - 2.0 * kMargin;
constexpr double kTopMargin = mm(18.0);
constexpr double kBottomLimit = kA4Height - mm(20.0);  // the text's lowest line; the footer below it
constexpr double kFooterBaseline = kA4Height - mm(11.0);

constexpr double kBodySize = 10.0;
constexpr double kCaptionSize = 8.8;
constexpr double kTableSize = 8.5;
constexpr double kNoteSize = 8.0;
constexpr double kCodeSize = 7.6;
constexpr double kHeadingSize = 13.0;
constexpr double kTitleSize = 20.0;
constexpr double kLineSpacing = 1.12;  // of the font's height: a little air between the lines of a paragraph

constexpr Colour kMutedColour{0.33, 0.33, 0.33};
constexpr Colour kRuleColour{0.13, 0.13, 0.13};
constexpr Colour kTintColour{0.957, 0.945, 0.918};  // the HTML's --tint
constexpr Colour kMarkColour{1.0, 0.953, 0.769};    // the HTML's --mark, rows to look at

void set_colour(cairo_t* cr, const Colour& c) { cairo_set_source_rgb(cr, c.r, c.g, c.b); }

void fill_rect(cairo_t* cr, double x, double y, double w, double h, const Colour& c) {
    cairo_save(cr);
    set_colour(cr, c);
    cairo_rectangle(cr, x, y, w, h);
    cairo_fill(cr);
    cairo_restore(cr);
}

void hline(cairo_t* cr, double x0, double x1, double y, double width, const Colour& c = kRuleColour) {
    cairo_save(cr);
    set_colour(cr, c);
    cairo_set_line_width(cr, width);
    cairo_move_to(cr, x0, y);
    cairo_line_to(cr, x1, y);
    cairo_stroke(cr);
    cairo_restore(cr);
}

TextStyle paragraph_style(double size, double width, HAlign h = HAlign::Left, Colour colour = kTextColour) {
    TextStyle s;
    s.size = size;
    s.h = h;
    s.v = VAlign::Top;
    s.wrap_width = width;
    s.line_spacing = kLineSpacing;
    s.colour = colour;
    return s;
}

string mono(std::string_view plain) {
    return "<span font_family=\"Latin Modern Mono\">" + escape_pango(plain) + "</span>";
}

// ---------------------------------------------------------------------------------------------------------
// Display equations, laid out from the formula tree in the manner of TeX's display style (simplified):
// scripts at 70 %, fractions on the axis, sums with limits above and below, stretched fences drawn.

struct MathBox {
    double width = 0.0, ascent = 0.0, descent = 0.0;
    double ink_top = 0.0;  // where an accent goes: the top of the letters' ink above the baseline
    bool italic = false;   // a slanted letter: its accent and superscript sit a little to the right
    std::function<void(cairo_t*, double x, double baseline)> draw;
};

bool is_fence(const string& op) { return op == "(" || op == ")" || op == "[" || op == "]" || op == "|"; }
bool is_relation(const string& op) { return op == "=" || op == "<=" || op == "\u2264" || op == "\u2248"; }
bool is_binary(const string& op) { return op == "+" || op == "-" || op == "x" || op == "*" || op == "\u2212"; }

class MathLayout {
public:
    explicit MathLayout(cairo_t* cr) : cr_(cr) {}

    MathBox layout(const Math& m, double size, int level) {
        using K = Math::Kind;
        switch (m.kind()) {
            case K::Identifier: {
                const string& v = m.value();
                const bool latin = v.size() == 1 && std::isalpha(static_cast<unsigned char>(v[0]));
                const string markup = latin ? "<i>" + escape_pango(v) + "</i>" : math_letter(v);
                MathBox b = leaf(markup, size);
                b.italic = latin || (markup.size() == 4 && static_cast<unsigned char>(markup[0]) == 0xF0);
                return b;
            }
            case K::Number:
                return leaf(escape_pango(minus(m.value())), size);
            case K::Bold:
                return leaf("<b>" + escape_pango(m.value()) + "</b>", size);
            case K::Text: {
                MathBox b = leaf(escape_pango(m.value()), size);
                return pad(std::move(b), 0.4 * size, 0.4 * size);
            }
            case K::Operator:
                return op(m.value(), size);
            case K::Row:
                return row(m.children(), size, level);
            case K::Sub:
                return scripts(layout(m.children()[0], size, level), &m.children()[1], nullptr, size, level);
            case K::Sup:
                return scripts(layout(m.children()[0], size, level), nullptr, &m.children()[1], size, level);
            case K::SubSup:
                return scripts(layout(m.children()[0], size, level), &m.children()[1], &m.children()[2], size, level);
            case K::Frac:
                return frac(m, size, level);
            case K::Under:
                return under(m, size, level);
            case K::Over:
                return over(m, size, level);
            case K::UnderOver:
                return underover(m, size, level);
            case K::Column:
                return column(m, size, level);
        }
        return {};
    }

private:
    static string minus(const string& s) {
        string out;
        for (char c : s) out += c == '-' ? string("\u2212") : string(1, c);
        return out;
    }

    static TextStyle leaf_style(double size) {
        TextStyle s;
        s.size = size;
        s.v = VAlign::Baseline;
        return s;
    }

    // A run of text on the baseline. Its height is the font's nominal one, not Pango's logical box (the
    // math font's is several times taller), so that scripts and fractions sit where TeX puts them.
    MathBox leaf(const string& markup, double size) {
        const TextStyle style = leaf_style(size);
        const TextBox logical = measure_text(cr_, markup, style);
        const TextBox ink = measure_ink(cr_, markup, style);
        MathBox b;
        b.width = logical.width;
        b.ascent = 0.75 * size;
        b.descent = 0.25 * size;
        b.ink_top = ink.height > 0 ? -ink.top : 0.43 * size;
        b.draw = [markup, style](cairo_t* cr, double x, double baseline) { draw_text(cr, markup, x, baseline, style); };
        return b;
    }

    static MathBox pad(MathBox b, double left, double right) {
        auto inner = b.draw;
        b.width += left + right;
        b.draw = [inner, left](cairo_t* cr, double x, double baseline) { inner(cr, x + left, baseline); };
        return b;
    }

    MathBox op(const string& value, double size) {
        if (value == "\u2009") {  // a thin space between the entries of a row vector
            MathBox b;
            b.width = 0.28 * size;
            b.draw = [](cairo_t*, double, double) {};
            return b;
        }
        string symbol = value;
        if (value == "-")
            symbol = "\u2212";
        else if (value == "<=")
            symbol = "\u2264";
        else if (value == "x")
            symbol = "\u00D7";
        else if (value == "*")
            symbol = "\u2217";
        else if (value == "sum")
            symbol = "\u2211";
        return leaf(escape_pango(symbol), size);
    }

    // A fence as tall as `ascent` + `descent`, drawn (the glyphs do not stretch).
    static MathBox stretched_fence(const string& f, double size, double ascent, double descent) {
        MathBox b;
        const double extra = 0.08 * size;
        b.ascent = ascent + extra;
        b.descent = descent + extra;
        b.width = f == "|" ? 0.3 * size : 0.42 * size;
        const double w = b.width, line = 0.05 * size;
        b.draw = [f, w, line, size, top = b.ascent, bottom = b.descent](cairo_t* cr, double x, double baseline) {
            cairo_save(cr);
            set_colour(cr, kTextColour);
            cairo_set_line_width(cr, line);
            cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
            const double y0 = baseline - top, y1 = baseline + bottom;
            const double inner = x + 0.12 * size, outer = x + w - 0.1 * size;
            if (f == "[" || f == "]") {
                const double stem = f == "[" ? inner : outer, tip = f == "[" ? outer : inner;
                cairo_move_to(cr, tip, y0);
                cairo_line_to(cr, stem, y0);
                cairo_line_to(cr, stem, y1);
                cairo_line_to(cr, tip, y1);
                cairo_stroke(cr);
            } else if (f == "|") {
                cairo_move_to(cr, x + 0.5 * w, y0);
                cairo_line_to(cr, x + 0.5 * w, y1);
                cairo_stroke(cr);
            } else {
                // A parenthesis: a crescent, thicker in the middle as the glyph is.
                const bool open = f == "(";
                const double end = open ? outer : inner, bulge = open ? inner - 0.08 * size : outer + 0.08 * size;
                const double thick = open ? 0.07 * size : -0.07 * size;
                const double h = y1 - y0;
                cairo_move_to(cr, end, y0);
                cairo_curve_to(cr, bulge, y0 + 0.25 * h, bulge, y1 - 0.25 * h, end, y1);
                cairo_curve_to(cr, bulge + thick, y1 - 0.25 * h, bulge + thick, y0 + 0.25 * h, end, y0);
                cairo_close_path(cr);
                cairo_fill(cr);
            }
            cairo_restore(cr);
        };
        return b;
    }

    MathBox row(const std::vector<Math>& items, double size, int level) {
        // First everything but the fences; then each pair of fences takes the height of what it encloses
        // (a "|" opens when none is open and closes otherwise), drawn stretched when that is taller than a
        // line of text, as the glyph otherwise.
        auto fence = [&](std::size_t i) {
            return items[i].kind() == Math::Kind::Operator && is_fence(items[i].value());
        };
        std::vector<MathBox> boxes(items.size());
        for (std::size_t i = 0; i < items.size(); ++i)
            if (!fence(i)) boxes[i] = layout(items[i], size, level);
        std::vector<std::size_t> open;
        std::vector<std::pair<std::size_t, std::size_t>> pairs;
        bool bar_open = false;
        for (std::size_t i = 0; i < items.size(); ++i) {
            if (!fence(i)) continue;
            const string& v = items[i].value();
            const bool opens = v == "(" || v == "[" || (v == "|" && !bar_open);
            if (v == "|") bar_open = !bar_open;
            if (opens) {
                open.push_back(i);
            } else if (!open.empty()) {
                pairs.emplace_back(open.back(), i);
                open.pop_back();
            }
        }
        for (std::size_t i = 0; i < items.size(); ++i)
            if (fence(i)) boxes[i] = op(items[i].value(), size);
        for (const auto& [a, b] : pairs) {
            double ascent = 0.75 * size, descent = 0.25 * size;
            for (std::size_t k = a + 1; k < b; ++k) {
                ascent = std::max(ascent, boxes[k].ascent);
                descent = std::max(descent, boxes[k].descent);
            }
            if (ascent + descent > 1.2 * size) {
                boxes[a] = stretched_fence(items[a].value(), size, ascent, descent);
                boxes[b] = stretched_fence(items[b].value(), size, ascent, descent);
            }
        }
        // Spacing: relations thick, binary operators medium (unless unary), commas thin after.
        std::vector<double> before(items.size(), 0.0), after(items.size(), 0.0);
        const double scale = level == 0 ? 1.0 : 0.6;
        for (std::size_t i = 0; i < items.size(); ++i) {
            if (items[i].kind() != Math::Kind::Operator) continue;
            const string& v = items[i].value();
            const bool first = i == 0;
            const bool after_operator = !first && items[i - 1].kind() == Math::Kind::Operator &&
                                        !(items[i - 1].value() == ")" || items[i - 1].value() == "]" ||
                                          (items[i - 1].value() == "|" && i >= 2));
            if (is_relation(v)) {
                before[i] = after[i] = 0.278 * size * scale;
            } else if (is_binary(v) && !first && !after_operator) {
                before[i] = after[i] = 0.222 * size * scale;
            } else if (v == ",") {
                after[i] = 0.167 * size;
            }
        }
        // An italic letter before an opening fence leans into it: TeX's italic correction.
        for (std::size_t i = 0; i + 1 < items.size(); ++i)
            if (boxes[i].italic && items[i + 1].kind() == Math::Kind::Operator &&
                (items[i + 1].value() == "(" || items[i + 1].value() == "["))
                after[i] += 0.08 * size;
        MathBox b;
        std::vector<double> offsets(items.size());
        double x = 0.0;
        for (std::size_t i = 0; i < items.size(); ++i) {
            x += before[i];
            offsets[i] = x;
            x += boxes[i].width + after[i];
            b.ascent = std::max(b.ascent, boxes[i].ascent);
            b.descent = std::max(b.descent, boxes[i].descent);
            b.ink_top = std::max(b.ink_top, boxes[i].ink_top);
        }
        b.width = x;
        if (items.size() == 1) b.italic = boxes[0].italic;
        b.draw = [boxes, offsets](cairo_t* cr, double x0, double baseline) {
            for (std::size_t i = 0; i < boxes.size(); ++i)
                if (boxes[i].draw) boxes[i].draw(cr, x0 + offsets[i], baseline);
        };
        return b;
    }

    MathBox scripts(MathBox base, const Math* sub, const Math* sup, double size, int level) {
        const double script_size = std::max(size * 0.7, 5.0);
        MathBox lower, upper;
        double sub_shift = 0.0, sup_shift = 0.0;
        if (sub != nullptr) {
            lower = layout(*sub, script_size, level + 1);
            sub_shift = std::max(0.22 * size, base.descent - 0.25 * size + 0.5 * lower.ascent * 0.5);
            if (base.ascent > 1.0 * size) sub_shift = std::max(sub_shift, base.descent + 0.1 * size);
        }
        if (sup != nullptr) {
            upper = layout(*sup, script_size, level + 1);
            sup_shift = std::max(0.38 * size, base.ascent - 0.6 * upper.ascent);
            if (sub != nullptr) sup_shift = std::max(sup_shift, 0.45 * size);
        }
        const double italic_shift = base.italic ? 0.06 * size : 0.0;
        MathBox b;
        b.width = base.width + std::max(sub ? lower.width : 0.0, sup ? upper.width + italic_shift : 0.0) + 0.04 * size;
        b.ascent = std::max(base.ascent, sup ? sup_shift + upper.ascent : 0.0);
        b.descent = std::max(base.descent, sub ? sub_shift + lower.descent : 0.0);
        b.ink_top = base.ink_top;
        b.draw = [base, lower, upper, sub_shift, sup_shift, italic_shift, has_sub = sub != nullptr,
                  has_sup = sup != nullptr](cairo_t* cr, double x, double baseline) {
            base.draw(cr, x, baseline);
            if (has_sub) lower.draw(cr, x + base.width, baseline + sub_shift);
            if (has_sup) upper.draw(cr, x + base.width + italic_shift, baseline - sup_shift);
        };
        return b;
    }

    MathBox frac(const Math& m, double size, int level) {
        const double part = level == 0 ? size : std::max(size * 0.8, 5.0);
        const MathBox num = layout(m.children()[0], part, level + 1), den = layout(m.children()[1], part, level + 1);
        const double axis = 0.25 * size, rule = 0.045 * size, gap = 0.16 * size, side = 0.12 * size;
        const double num_baseline = axis + 0.5 * rule + gap + num.descent;    // above the baseline
        const double den_baseline = -(axis - 0.5 * rule - gap - den.ascent);  // below
        MathBox b;
        b.width = std::max(num.width, den.width) + 2.0 * side;
        b.ascent = num_baseline + num.ascent;
        b.descent = den_baseline + den.descent;
        b.ink_top = b.ascent;
        b.draw = [num, den, axis, rule, side, num_baseline, den_baseline, w = b.width](cairo_t* cr, double x,
                                                                                       double baseline) {
            num.draw(cr, x + 0.5 * (w - num.width), baseline - num_baseline);
            den.draw(cr, x + 0.5 * (w - den.width), baseline + den_baseline);
            cairo_save(cr);
            set_colour(cr, kTextColour);
            cairo_set_line_width(cr, rule);
            cairo_move_to(cr, x + 0.5 * side, baseline - axis);
            cairo_line_to(cr, x + w - 0.5 * side, baseline - axis);
            cairo_stroke(cr);
            cairo_restore(cr);
        };
        return b;
    }

    MathBox under(const Math& m, double size, int level) {
        const MathBox base = layout(m.children()[0], size, level);
        const Math& below = m.children()[1];
        MathBox b = base;
        if (below.kind() == Math::Kind::Operator && below.value() == "_") {  // a lower bound: a bar under
            const double y = 0.16 * size, rule = 0.045 * size;
            b.descent = std::max(base.descent, y + rule);
            b.draw = [base, y, rule](cairo_t* cr, double x, double baseline) {
                base.draw(cr, x, baseline);
                hline(cr, x + 0.05 * base.width, x + 0.95 * base.width, baseline + y, rule, kTextColour);
            };
            return b;
        }
        const MathBox limit = layout(below, std::max(size * 0.7, 5.0), level + 1);
        const double drop = base.descent + 0.05 * size + limit.ascent;
        b.width = std::max(base.width, limit.width);
        b.descent = drop + limit.descent;
        b.draw = [base, limit, drop, w = b.width](cairo_t* cr, double x, double baseline) {
            base.draw(cr, x + 0.5 * (w - base.width), baseline);
            limit.draw(cr, x + 0.5 * (w - limit.width), baseline + drop);
        };
        return b;
    }

    MathBox over(const Math& m, double size, int level) {
        const MathBox base = layout(m.children()[0], size, level);
        const string accent = m.value();
        const double gap = 0.1 * size, slant = base.italic ? 0.07 * size : 0.0;
        MathBox b = base;
        const double height = accent == "\u00AF" ? 0.05 * size : accent == "\u02DC" ? 0.12 * size : 0.11 * size;
        b.ascent = std::max(base.ascent, base.ink_top + gap + height + 0.05 * size);
        b.ink_top = base.ink_top + gap + height;
        b.draw = [base, accent, gap, slant, size, height](cairo_t* cr, double x, double baseline) {
            base.draw(cr, x, baseline);
            const double bottom = baseline - base.ink_top - gap, centre = x + 0.5 * base.width + slant;
            cairo_save(cr);
            set_colour(cr, kTextColour);
            if (accent == "\u00AF") {  // an upper bound: a bar over
                cairo_set_line_width(cr, 0.045 * size);
                cairo_move_to(cr, x + 0.05 * base.width + slant, bottom - 0.5 * height);
                cairo_line_to(cr, x + 0.95 * base.width + slant, bottom - 0.5 * height);
                cairo_stroke(cr);
            } else if (accent == "\u02DC") {  // a tilde: one period of a smooth wave
                const double half = 0.2 * size;
                cairo_set_line_width(cr, 0.05 * size);
                cairo_move_to(cr, centre - half, bottom - 0.2 * height);
                cairo_curve_to(cr, centre - 0.4 * half, bottom - 1.3 * height, centre + 0.4 * half,
                               bottom + 0.3 * height, centre + half, bottom - 0.8 * height);
                cairo_stroke(cr);
            } else {  // one dot (a first derivative) or two (a second)
                const double r = 0.052 * size;
                const bool two = accent == "\u00A8";
                for (double dx : two ? std::vector<double>{-0.12 * size, 0.12 * size} : std::vector<double>{0.0}) {
                    cairo_new_sub_path(cr);
                    cairo_arc(cr, centre + dx, bottom - r, r, 0, 2 * M_PI);
                }
                cairo_fill(cr);
            }
            cairo_restore(cr);
        };
        return b;
    }

    MathBox underover(const Math& m, double size, int level) {
        // The sum sign at display size, centred on the axis, its limits above and below.
        const double op_size = level == 0 ? 1.45 * size : size;
        const string markup = "<span font_family=\"Latin Modern Math\">\u2211</span>";
        TextStyle style = leaf_style(op_size);
        const TextBox ink = measure_ink(cr_, markup, style);
        const TextBox logical = measure_text(cr_, markup, style);
        const double axis = 0.25 * size;
        const double shift = axis - (-(ink.top + 0.5 * ink.height));  // move the ink's centre onto the axis
        const double op_ascent = -ink.top + shift, op_descent = ink.top + ink.height - shift;
        const MathBox below = layout(m.children()[1], std::max(size * 0.7, 5.0), level + 1);
        const MathBox above = layout(m.children()[2], std::max(size * 0.7, 5.0), level + 1);
        const double gap = 0.12 * size;
        MathBox b;
        b.width = std::max({logical.width, below.width, above.width}) + 0.1 * size;
        const double above_baseline = op_ascent + gap + above.descent, below_baseline = op_descent + gap + below.ascent;
        b.ascent = above_baseline + above.ascent;
        b.descent = below_baseline + below.descent;
        b.ink_top = b.ascent;
        b.draw = [markup, style, logical, below, above, shift, above_baseline, below_baseline, w = b.width](
                     cairo_t* cr, double x, double baseline) {
            draw_text(cr, markup, x + 0.5 * (w - logical.width), baseline - shift, style);
            above.draw(cr, x + 0.5 * (w - above.width), baseline - above_baseline);
            below.draw(cr, x + 0.5 * (w - below.width), baseline + below_baseline);
        };
        return b;
    }

    MathBox column(const Math& m, double size, int level) {
        std::vector<MathBox> entries;
        double width = 0.0, pitch = 0.0;
        for (const Math& e : m.children()) {
            entries.push_back(layout(e, size, level));
            width = std::max(width, entries.back().width);
            pitch = std::max(pitch, entries.back().ascent + entries.back().descent);
        }
        pitch += 0.2 * size;
        const double n = static_cast<double>(entries.size());
        const double axis = 0.25 * size, height = n * pitch - 0.2 * size;
        const double top = axis + 0.5 * height;  // above the baseline
        const MathBox open = stretched_fence(m.value(), size, top, height - top);
        const MathBox close = stretched_fence(m.close(), size, top, height - top);
        const double inner = width + 0.3 * size;
        MathBox b;
        b.width = open.width + inner + close.width;
        b.ascent = open.ascent;
        b.descent = open.descent;
        b.ink_top = b.ascent;
        b.draw = [entries, open, close, inner, top, pitch](cairo_t* cr, double x, double baseline) {
            open.draw(cr, x, baseline);
            for (std::size_t i = 0; i < entries.size(); ++i) {
                const MathBox& e = entries[i];
                const double entry_baseline = baseline - top + static_cast<double>(i) * pitch + e.ascent;
                e.draw(cr, x + open.width + 0.5 * (inner - e.width), entry_baseline);
            }
            close.draw(cr, x + open.width + inner, baseline);
        };
        return b;
    }

    cairo_t* cr_;
};

// ---------------------------------------------------------------------------------------------------------
// Tables

struct TableLayout {
    const Table* table = nullptr;
    double size = kTableSize;
    std::vector<double> columns;  // widths [pt], the padding included
    std::vector<double> row_heights;
    double header_height = 0.0, caption_height = 0.0, notes_height = 0.0, width = 0.0;
    std::vector<double> note_heights;
    double height() const {
        double h = caption_height + header_height;
        for (double r : row_heights) h += r;
        return h + notes_height + 4.0;
    }
};

constexpr double kCellPadding = 4.5;  // each side [pt]
constexpr double kRowPadding = 1.8;   // above and below a row's text

HAlign align_of(const Table& t, std::size_t c) {
    const char a = c < t.align.size() ? t.align[c] : 'l';
    return a == 'r' ? HAlign::Right : a == 'c' ? HAlign::Centre : HAlign::Left;
}

TableLayout layout_table(cairo_t* cr, const Table& t, double available) {
    TableLayout l;
    l.table = &t;
    const std::size_t n = t.header.size();
    auto natural = [&](double size) {
        std::vector<double> widths(n, 0.0);
        TextStyle s;
        s.size = size;
        for (std::size_t c = 0; c < n; ++c) {
            s.size = size;
            widths[c] = std::max(widths[c], measure_text(cr, "<b>" + t.header[c].pango() + "</b>", s).width);
            for (const Table::Row& r : t.rows)
                if (c < r.cells.size()) widths[c] = std::max(widths[c], measure_text(cr, r.cells[c].pango(), s).width);
            widths[c] += 2.0 * kCellPadding + 0.5;
        }
        return widths;
    };
    // Wrap the widest left-aligned column first (down to 45 % of its width, at least 80 pt), then shrink the
    // text (not below 7 pt) if the table is still too wide.
    std::vector<double> widths = natural(l.size);
    auto sum = [](const std::vector<double>& w) {
        double t = 0.0;
        for (double x : w) t += x;
        return t;
    };
    std::size_t widest = n;
    for (std::size_t c = 0; c < n; ++c)
        if (align_of(t, c) == HAlign::Left && (widest == n || widths[c] > widths[widest])) widest = c;
    double wrap_floor = widest < n ? std::max(80.0, 0.45 * widths[widest]) : 0.0;
    if (widest < n && sum(widths) > available)
        widths[widest] = std::max(wrap_floor, widths[widest] - (sum(widths) - available));
    if (sum(widths) > available) {
        const double size = std::max(7.0, l.size * available / sum(widths));
        const double wrapped = widest < n ? widths[widest] : 0.0;
        l.size = size;
        widths = natural(size);
        if (widest < n) widths[widest] = std::min(widths[widest], wrapped * size / kTableSize);
    }
    if (widest < n && sum(widths) > available)
        widths[widest] = std::max(40.0, widths[widest] - (sum(widths) - available));
    l.columns = widths;
    l.width = 0.0;
    for (double w : widths) l.width += w;

    auto row_height = [&](const std::vector<Rich>& cells, bool header) {
        double h = 0.0;
        for (std::size_t c = 0; c < cells.size() && c < n; ++c) {
            const string markup = header ? "<b>" + cells[c].pango() + "</b>" : cells[c].pango();
            h = std::max(h, measure_text(cr, markup, paragraph_style(l.size, widths[c] - 2.0 * kCellPadding)).height);
        }
        return h + 2.0 * kRowPadding;
    };
    l.caption_height =
        measure_text(cr, t.caption.pango(), paragraph_style(kCaptionSize, std::max(l.width, available))).height + 4.0;
    l.header_height = row_height(t.header, true) + 1.0;
    for (const Table::Row& r : t.rows) l.row_heights.push_back(row_height(r.cells, false));
    l.notes_height = t.notes.empty() ? 0.0 : 3.0;
    for (const Rich& note : t.notes) {
        const double h =
            measure_text(cr, note.pango(), paragraph_style(kNoteSize, std::max(l.width, available))).height + 1.5;
        l.note_heights.push_back(h);
        l.notes_height += h;
    }
    return l;
}

// What a part of a table drawn on one page shows: rows [first, last), the caption above the first part (a
// "continued" line above the others), the header on every part, the notes below the last.
struct TablePart {
    std::size_t first = 0, last = 0;
    string continued;  // empty: the first part, with the caption
};

// The height of a part (as draw_table_part draws it).
double part_height(const TableLayout& l, const TablePart& p, double continued_height) {
    double h = (p.continued.empty() ? l.caption_height : continued_height) + l.header_height;
    for (std::size_t r = p.first; r < p.last; ++r) h += l.row_heights[r];
    if (p.last == l.row_heights.size()) h += l.notes_height;
    return h + 4.0;
}

// Draws a part of the table with its top-left corner at (x, y); the caption and the notes take `text_width`.
void draw_table_part(cairo_t* cr, const TableLayout& l, const TablePart& part, double continued_height, double x,
                     double y, double text_width) {
    const Table& t = *l.table;
    const double caption_width = std::max(l.width, text_width);
    if (part.continued.empty()) {
        draw_text(cr, t.caption.pango(), x, y, paragraph_style(kCaptionSize, caption_width));
        y += l.caption_height;
    } else {
        draw_text(cr, "<i>" + escape_pango(part.continued) + "</i>", x, y, paragraph_style(kCaptionSize, caption_width));
        y += continued_height;
    }
    hline(cr, x, x + l.width, y, 0.8);
    auto draw_row = [&](const std::vector<Rich>& cells, double top, bool header) {
        double cx = x;
        for (std::size_t c = 0; c < cells.size() && c < l.columns.size(); ++c) {
            const string markup = header ? "<b>" + cells[c].pango() + "</b>" : cells[c].pango();
            draw_text(cr, markup, cx + kCellPadding, top + kRowPadding,
                      paragraph_style(l.size, l.columns[c] - 2.0 * kCellPadding, align_of(t, c)));
            cx += l.columns[c];
        }
    };
    draw_row(t.header, y + 0.5, true);
    y += l.header_height;
    hline(cr, x, x + l.width, y, 0.5);
    for (std::size_t r = part.first; r < part.last; ++r) {
        if (t.rows[r].emphasis) fill_rect(cr, x, y + 0.3, l.width, l.row_heights[r] - 0.6, kMarkColour);
        draw_row(t.rows[r].cells, y, false);
        y += l.row_heights[r];
    }
    if (part.last < t.rows.size()) {
        hline(cr, x, x + l.width, y, 0.5);  // continued on the next page: a light rule, no notes yet
        return;
    }
    hline(cr, x, x + l.width, y, 0.8);
    y += l.notes_height > 0 ? 3.0 : 0.0;
    for (std::size_t i = 0; i < t.notes.size(); ++i) {
        draw_text(cr, t.notes[i].pango(), x, y,
                  paragraph_style(kNoteSize, caption_width, HAlign::Left, {0.2, 0.2, 0.2}));
        y += l.note_heights[i];
    }
}

// The whole table in one piece.
void draw_table(cairo_t* cr, const TableLayout& l, double x, double y, double text_width) {
    draw_table_part(cr, l, {0, l.row_heights.size(), {}}, 0.0, x, y, text_width);
}

// ---------------------------------------------------------------------------------------------------------
// The document

cairo_status_t append_to_string(void* closure, const unsigned char* data, unsigned int length) {
    static_cast<string*>(closure)->append(reinterpret_cast<const char*>(data), length);
    return CAIRO_STATUS_SUCCESS;
}

class Document {
public:
    Document(string& bytes, const Report& report, std::string_view creator) : report_(report) {
        surface_.reset(cairo_pdf_surface_create_for_stream(append_to_string, &bytes, kA4Width, kA4Height));
        if (cairo_surface_status(surface_.get()) != CAIRO_STATUS_SUCCESS)
            throw std::runtime_error(string("report.pdf: ") +
                                     cairo_status_to_string(cairo_surface_status(surface_.get())));
        cairo_pdf_surface_restrict_to_version(surface_.get(), CAIRO_PDF_VERSION_1_5);
        const string title = "Dynamic balancing of " + report.name;
        const string creator_text(creator);
        cairo_pdf_surface_set_metadata(surface_.get(), CAIRO_PDF_METADATA_TITLE, title.c_str());
        cairo_pdf_surface_set_metadata(surface_.get(), CAIRO_PDF_METADATA_AUTHOR, creator_text.c_str());
        const string subject = "Dimensionally consistent dynamic balancing of a " + report.linkage +
                               " mechanism with equimomental point masses, screw theory and Davies' method";
        const string keywords = "dynamic balancing, " + report.linkage +
                                ", equimomental systems, shaking force, shaking moment, screw theory, Davies' method, "
                                "Buckingham pi";
        cairo_pdf_surface_set_metadata(surface_.get(), CAIRO_PDF_METADATA_SUBJECT, subject.c_str());
        cairo_pdf_surface_set_metadata(surface_.get(), CAIRO_PDF_METADATA_KEYWORDS, keywords.c_str());
        cairo_pdf_surface_set_metadata(surface_.get(), CAIRO_PDF_METADATA_CREATOR, creator_text.c_str());
        const string date = source_date_for_pdf();  // "" leaves the date out: the same input, the same bytes
        cairo_pdf_surface_set_metadata(surface_.get(), CAIRO_PDF_METADATA_CREATE_DATE, date.c_str());
        if (!date.empty()) cairo_pdf_surface_set_metadata(surface_.get(), CAIRO_PDF_METADATA_MOD_DATE, date.c_str());
        cr_.reset(cairo_create(surface_.get()));
        begin_page();
    }

    void finish() {
        cr_.reset();
        cairo_surface_finish(surface_.get());
        if (cairo_surface_status(surface_.get()) != CAIRO_STATUS_SUCCESS)
            throw std::runtime_error(string("report.pdf: ") +
                                     cairo_status_to_string(cairo_surface_status(surface_.get())));
    }

    cairo_t* cr() const { return cr_.get(); }
    double y() const { return y_; }
    void advance(double dy) { y_ += dy; }

    // A new page unless `height` still fits on this one.
    void need(double height) {
        if (y_ + height > kBottomLimit && y_ > kTopMargin + 1.0) new_page();
    }

    void new_page() {
        cairo_show_page(cr_.get());
        begin_page();
    }

    // A bookmark to the current position, under `parent` (or at the top level).
    int outline(const string& title, int parent = CAIRO_PDF_OUTLINE_ROOT) {
        const string target = fmt::format("page={} pos=[{:.1f} {:.1f}]", page_, kMargin, std::max(0.0, y_ - 6.0));
        return cairo_pdf_surface_add_outline(surface_.get(), parent, title.c_str(), target.c_str(),
                                             static_cast<cairo_pdf_outline_flags_t>(0));
    }

    double paragraph(const string& markup, double size = kBodySize, double gap_after = 5.0, Colour colour = kTextColour,
                     double x = kMargin, double width = kTextWidth) {
        const TextStyle style = paragraph_style(size, width, HAlign::Left, colour);
        const double h = measure_text(cr_.get(), markup, style).height;
        need(h);
        draw_text(cr_.get(), markup, x, y_, style);
        y_ += h + gap_after;
        return h;
    }

    // The height of paragraphs (no equations) at `width`.
    double blocks_height(const std::vector<Block>& text, double width) {
        double h = 0.0;
        for (const Block& b : text)
            h += measure_text(cr_.get(), b.paragraph.pango(), paragraph_style(kBodySize, width)).height + 5.0;
        return h;
    }

    void equation(const Math& formula, const string& number) {
        MathLayout layout(cr_.get());
        const MathBox box = layout.layout(formula, kBodySize, 0);
        const double above = 4.0, below = 7.0;
        need(above + box.ascent + box.descent + below);
        const double baseline = y_ + above + box.ascent;
        const double number_width = number.empty() ? 0.0 : 30.0;
        double scale = 1.0;
        if (box.width > kTextWidth - 2.0 * number_width) scale = (kTextWidth - 2.0 * number_width) / box.width;
        cairo_save(cr_.get());
        cairo_translate(cr_.get(), kMargin + 0.5 * kTextWidth - 0.5 * box.width * scale, baseline);
        cairo_scale(cr_.get(), scale, scale);
        box.draw(cr_.get(), 0.0, 0.0);
        cairo_restore(cr_.get());
        if (!number.empty()) {
            TextStyle s;
            s.size = kBodySize;
            s.h = HAlign::Right;
            s.v = VAlign::Baseline;
            draw_text(cr_.get(), "(" + escape_pango(number) + ")", kMargin + kTextWidth, baseline, s);
        }
        y_ = baseline + box.descent * scale + below;
    }

    void blocks(const std::vector<Block>& text) {
        for (const Block& b : text) {
            if (b.equation)
                equation(*b.equation, b.equation_number);
            else
                paragraph(b.paragraph.pango());
        }
    }

    // `keep` is the height of what must follow the heading on its page (a heading never ends a page).
    int heading(const Section& s, int number, double keep = 80.0) {
        const string markup = fmt::format("<b>{}  {}</b>", number, escape_pango(s.title));
        TextStyle style = paragraph_style(kHeadingSize, kTextWidth);
        const double h = measure_text(cr_.get(), markup, style).height;
        need(h + 20.0 + std::min(keep, kBottomLimit - kTopMargin - h - 40.0));
        y_ += y_ > kTopMargin + 1.0 ? 10.0 : 0.0;
        const int id = outline(fmt::format("{} {}", number, s.title));
        draw_text(cr_.get(), markup, kMargin, y_, style);
        y_ += h + 2.0;
        hline(cr_.get(), kMargin, kMargin + kTextWidth, y_, 0.5);
        y_ += 7.0;
        return id;
    }

    // A table on this page if it fits, else on the next; one longer than a page continues over pages (issue
    // 14: the rows that did not fit were dropped), its header repeated, "continued" above each later part.
    void table(const Table& t, int parent) {
        const TableLayout l = layout_table(cr_.get(), t, kTextWidth);
        const double page = kBottomLimit - kTopMargin;
        if (l.height() <= page) {
            need(l.height());
            outline(table_label(t), parent);
            draw_table(cr_.get(), l, kMargin, y_, kTextWidth);
            y_ += l.height() + 6.0;
            return;
        }
        const string continued = table_label(t) + " (continued)";
        const double continued_height =
            measure_text(cr_.get(), "<i>" + escape_pango(continued) + "</i>", paragraph_style(kCaptionSize, kTextWidth))
                .height +
            4.0;
        // Start on this page only if the caption, the header and a few rows fit here.
        TablePart part{0, 0, {}};
        const std::size_t rows = l.row_heights.size();
        auto fill = [&](TablePart& p) {
            p.last = p.first;
            while (p.last < rows) {
                TablePart more = p;
                ++more.last;
                if (y_ + part_height(l, more, continued_height) > kBottomLimit && p.last > p.first) break;
                p = more;
            }
        };
        fill(part);
        if (part.last - part.first < std::min<std::size_t>(rows, 3) && y_ > kTopMargin + 1.0) {
            new_page();
            fill(part);
        }
        outline(table_label(t), parent);
        for (;;) {
            draw_table_part(cr_.get(), l, part, continued_height, kMargin, y_, kTextWidth);
            y_ += part_height(l, part, continued_height);
            if (part.last >= rows) break;
            new_page();
            part = {part.last, part.last, continued};
            fill(part);
        }
        y_ += 6.0;
    }

    const Figure& figure_named(const string& name) const {
        for (const Figure& f : *figures_)
            if (f.name == name) return f;
        throw std::runtime_error("report.pdf: figure " + name + " was not rendered");
    }

    // The height a figure and its caption take at `width`.
    double figure_height(const FigureItem& item, double width) {
        const Figure& f = figure_named(item.name);
        const double scale = std::min(1.0, width / f.width_pt);
        return f.height_pt * scale + 4.0 +
               measure_text(cr_.get(), item.caption.pango(), paragraph_style(kCaptionSize, width)).height;
    }

    void draw_figure(const FigureItem& item, double x, double y, double width) {
        const Figure& f = figure_named(item.name);
        const double scale = std::min(1.0, width / f.width_pt);
        const SurfacePtr recording(record(f));
        cairo_t* cr = cr_.get();
        cairo_save(cr);
        cairo_translate(cr, x + 0.5 * (width - f.width_pt * scale), y);
        cairo_scale(cr, scale, scale);
        cairo_set_source_surface(cr, recording.get(), 0, 0);
        cairo_paint(cr);  // replayed as vector drawing, not rasterised
        cairo_restore(cr);
        draw_text(cr, item.caption.pango(), x, y + f.height_pt * scale + 4.0, paragraph_style(kCaptionSize, width));
    }

    // Figures side by side when they fit across the page at their size, else one under the other.
    void figures(const std::vector<const FigureItem*>& items, int parent) {
        std::size_t i = 0;
        while (i < items.size()) {
            std::vector<const FigureItem*> row = {items[i]};
            double used = figure_named(items[i]->name).width_pt;
            constexpr double kGap = 14.0;
            while (i + row.size() < items.size()) {
                const double w = figure_named(items[i + row.size()]->name).width_pt;
                if (used + kGap + w > kTextWidth + 0.5) break;
                used += kGap + w;
                row.push_back(items[i + row.size()]);
            }
            const double gap =
                row.size() > 1 ? (kTextWidth - (used - kGap * (row.size() - 1))) / (row.size() - 1) : 0.0;
            double height = 0.0;
            for (const FigureItem* f : row)
                height = std::max(height, figure_height(*f, std::min(kTextWidth, figure_named(f->name).width_pt)));
            need(height + 10.0);
            double x = kMargin;
            for (const FigureItem* f : row) {
                const double w = std::min(kTextWidth, figure_named(f->name).width_pt);
                outline(figure_named(f->name).title, parent);
                draw_figure(*f, x, y_, w);
                x += w + gap;
            }
            y_ += height + 12.0;
            i += row.size();
        }
    }

    void set_figures(const std::vector<Figure>* figures) { figures_ = figures; }

    static string table_label(const Table& t) { return t.title.empty() ? t.id : t.title; }

private:
    void begin_page() {
        ++page_;
        y_ = kTopMargin;
        // The footer: what this is and the page number, on every page.
        TextStyle s;
        s.size = 7.5;
        s.v = VAlign::Baseline;
        s.colour = kMutedColour;
        s.format = TextFormat::Markup;
        draw_text(cr_.get(), footer_text(s), kMargin, kFooterBaseline, s);
        s.h = HAlign::Right;
        draw_text(cr_.get(), std::to_string(page_), kMargin + kTextWidth, kFooterBaseline, s);
    }

    // "Dynamic balancing of <name>  ·  equibal <version>", the name cut (at a character, with an ellipsis)
    // so that the line keeps clear of the page number: a 255-byte name ran off the page (issue 14).
    string footer_text(const TextStyle& s) {
        if (!footer_.empty()) return footer_;
        const auto line = [&](std::string_view name, bool cut) {
            return "Dynamic balancing of " + escape_pango(string(name)) + (cut ? "\u2026" : "") + "  \u00B7  equibal " +
                   escape_pango(report_.version);
        };
        const double room = kTextWidth - 40.0;  // the page number's place at the right
        std::string_view name = report_.name;
        bool cut = false;
        while (!name.empty() && measure_text(cr_.get(), line(name, cut), s).width > room) {
            std::size_t end = name.size() - 1;
            while (end > 0 && (static_cast<unsigned char>(name[end]) & 0xC0) == 0x80) --end;  // a whole character
            name = name.substr(0, end);
            cut = true;
        }
        footer_ = line(name, cut);
        return footer_;
    }

    const Report& report_;
    string footer_;
    SurfacePtr surface_;
    CairoPtr cr_;
    const std::vector<Figure>* figures_ = nullptr;
    int page_ = 0;
    double y_ = kTopMargin;
};

// A key frame at `width` x `height` points, downsampled to 200 dpi first so that the PDF stays small.
void draw_key_frame(cairo_t* cr, const KeyFrame& frame, double x, double y, double width, double height) {
    const int w = frame.width, h = frame.height;
    if (w <= 0 || h <= 0 || frame.argb.size() != static_cast<std::size_t>(w) * static_cast<std::size_t>(h))
        throw std::runtime_error("report.pdf: a key frame has no pixels");
    const int stride = cairo_format_stride_for_width(CAIRO_FORMAT_ARGB32, w);
    std::vector<unsigned char> pixels(static_cast<std::size_t>(stride) * static_cast<std::size_t>(h));
    for (int row = 0; row < h; ++row)
        std::copy_n(reinterpret_cast<const unsigned char*>(frame.argb.data() + static_cast<std::size_t>(row) * w),
                    static_cast<std::size_t>(w) * 4, pixels.data() + static_cast<std::size_t>(row) * stride);
    const SurfacePtr image(cairo_image_surface_create_for_data(pixels.data(), CAIRO_FORMAT_RGB24, w, h, stride));
    const int target_w = std::min(w, static_cast<int>(std::lround(width / 72.0 * 200.0)));
    const int target_h = std::max(1, static_cast<int>(std::lround(static_cast<double>(h) * target_w / w)));
    const SurfacePtr small(cairo_image_surface_create(CAIRO_FORMAT_RGB24, target_w, target_h));
    {
        const CairoPtr scaler(cairo_create(small.get()));
        cairo_scale(scaler.get(), static_cast<double>(target_w) / w, static_cast<double>(target_h) / h);
        cairo_set_source_surface(scaler.get(), image.get(), 0, 0);
        cairo_pattern_set_filter(cairo_get_source(scaler.get()), CAIRO_FILTER_GOOD);
        cairo_paint(scaler.get());
    }
    cairo_save(cr);
    cairo_translate(cr, x, y);
    cairo_scale(cr, width / target_w, height / target_h);
    cairo_set_source_surface(cr, small.get(), 0, 0);
    cairo_paint(cr);
    cairo_restore(cr);
}

}  // namespace

std::string report_pdf(const Report& r, const std::vector<Figure>& figures, std::string_view creator,
                       const KeyFrameSource& key_frame_source) {
    require_fonts();
    string bytes;
    Document doc(bytes, r, creator);
    doc.set_figures(&figures);
    cairo_t* cr = doc.cr();

    // The title block.
    doc.paragraph("<i>equibal report</i>", 9.0, 2.0, kMutedColour);
    doc.outline("Dynamic balancing of " + r.name);
    doc.paragraph("<b>Dynamic balancing of " + escape_pango(r.name) + "</b>", kTitleSize, 6.0);
    doc.paragraph(r.subtitle.pango(), kBodySize, 8.0, kMutedColour);
    {
        // The results in a few lines, on a tinted box with the balanced design's colour at its edge.
        std::vector<double> heights;
        double total = 8.0;
        for (const Rich& h : r.highlights) {
            heights.push_back(measure_text(cr, h.pango(), paragraph_style(kBodySize, kTextWidth - 26.0)).height + 2.5);
            total += heights.back();
        }
        doc.need(total);
        fill_rect(cr, kMargin, doc.y(), kTextWidth, total, kTintColour);
        fill_rect(cr, kMargin, doc.y(), 2.2, total, kBalancedColour);
        double y = doc.y() + 4.0;
        for (std::size_t i = 0; i < r.highlights.size(); ++i) {
            draw_text(cr, "\u2022", kMargin + 10.0, y, paragraph_style(kBodySize, 10.0));
            draw_text(cr, r.highlights[i].pango(), kMargin + 20.0, y, paragraph_style(kBodySize, kTextWidth - 26.0));
            y += heights[i];
        }
        doc.advance(total + 8.0);
    }

    int number = 0;
    // 1 The mechanism: Table 1 beside the drawing.
    {
        const int id = doc.heading(r.mechanism, ++number);
        doc.blocks(r.mechanism.text);
        const Figure& drawing = doc.figure_named(r.mechanism_figure.name);
        const double figure_width = std::min(drawing.width_pt, 0.5 * kTextWidth);
        const double table_width = kTextWidth - figure_width - 14.0;
        const TableLayout t = layout_table(cr, r.parameters, table_width);
        const double height = std::max(t.height(), doc.figure_height(r.mechanism_figure, figure_width));
        doc.need(height);
        doc.outline(Document::table_label(r.parameters), id);
        draw_table(cr, t, kMargin, doc.y(), table_width);
        doc.outline(drawing.title, id);
        doc.draw_figure(r.mechanism_figure, kMargin + kTextWidth - figure_width, doc.y(), figure_width);
        doc.advance(height + 10.0);
    }
    // 2 The method.
    doc.heading(r.method, ++number);
    doc.blocks(r.method.text);
    // 3 Design variables.
    {
        const int id = doc.heading(
            r.design, ++number,
            doc.blocks_height(r.design.text, kTextWidth) + layout_table(cr, r.design_table, kTextWidth).height());
        doc.blocks(r.design.text);
        doc.table(r.design_table, id);
    }
    // 4 Shaking.
    {
        const int id = doc.heading(r.shaking, ++number, layout_table(cr, r.shaking_table, kTextWidth).height());
        doc.table(r.shaking_table, id);
        doc.blocks(r.shaking.text);
    }
    // 5 Figures, with the key frames instead of the video.
    {
        const int id = doc.heading(
            r.figures, ++number, doc.blocks_height(r.figures.text, kTextWidth) + doc.figure_height(r.fig3, kTextWidth));
        doc.blocks(r.figures.text);
        doc.figures({&r.fig3}, id);
        const std::vector<KeyFrame> frames =
            r.animation && key_frame_source ? key_frame_source() : std::vector<KeyFrame>{};
        if (!frames.empty()) {
            // One frame per row, across the text width: the frame's 7 pt text (its ticks and notes, in a
            // frame 640 of its points wide) prints at 7 x 493 / 640 = 5.4 pt; two per row printed it at 2.6 pt.
            const double gap = 10.0, label = 12.0;
            const double w = kTextWidth;
            const double aspect =
                r.animation->width > 0 ? static_cast<double>(r.animation->height) / r.animation->width : 0.5625;
            const double h = w * aspect;
            Rich caption =
                Rich("Key frames of the animation (animation.mp4, beside this report). ").append(r.animation_caption);
            const double caption_height =
                measure_text(cr, caption.pango(), paragraph_style(kCaptionSize, kTextWidth)).height;
            for (std::size_t k = 0; k < frames.size(); ++k) {
                // The caption stays with the last frame.
                doc.need(h + label + gap + (k + 1 == frames.size() ? caption_height : 0.0));
                if (k == 0) doc.outline("Key frames of the animation", id);
                const double x = kMargin, y = doc.y();
                draw_key_frame(cr, frames[k], x, y, w, h);
                TextStyle s = paragraph_style(kCaptionSize, w, HAlign::Centre);
                draw_text(cr, math_letter("phi") + " = " + fixed(frames[k].crank_angle_deg, 0) + "\u00B0", x,
                          y + h + 2.0, s);
                doc.advance(h + label + gap);
            }
            draw_text(cr, caption.pango(), kMargin, doc.y(), paragraph_style(kCaptionSize, kTextWidth));
            doc.advance(caption_height + 12.0);
        }
        std::vector<const FigureItem*> others;
        for (const FigureItem& f : r.other_figures) others.push_back(&f);
        doc.figures(others, id);
    }
    // 6 The trade-off: the front beside what it says.
    {
        const Figure& front = doc.figure_named(r.pareto_figure.name);
        const double figure_width = std::min(front.width_pt, 0.5 * kTextWidth);
        const double text_x = kMargin + figure_width + 14.0, text_width = kTextWidth - figure_width - 14.0;
        const double figure_height = doc.figure_height(r.pareto_figure, figure_width);
        const double height = std::max(figure_height, doc.blocks_height(r.pareto.text, text_width));
        const int id = doc.heading(r.pareto, ++number, height);
        doc.need(height);
        const double top = doc.y();
        doc.outline(front.title, id);
        doc.draw_figure(r.pareto_figure, kMargin, top, figure_width);
        for (const Block& b : r.pareto.text)
            doc.paragraph(b.paragraph.pango(), kBodySize, 5.0, kTextColour, text_x, text_width);
        doc.advance(std::max(0.0, top + figure_height - doc.y()) + 10.0);
        doc.table(r.pareto_table, id);
    }
    // 7 Loads.
    {
        const int id = doc.heading(r.loads, ++number);
        doc.blocks(r.loads.text);
        doc.table(r.loads_table, id);
        std::vector<const FigureItem*> items;
        for (const FigureItem& f : r.load_figures) items.push_back(&f);
        doc.figures(items, id);
    }
    // 8 The record: the files (linked), the optimiser, the input.
    {
        const int id = doc.heading(r.record, ++number);
        doc.blocks(r.record.text);
        // The files as a list of definitions: the name (a link to the file beside the report), then what it holds.
        double name_width = 0.0;
        for (const Report::File& f : r.files) {
            TextStyle s;
            s.size = kBodySize;
            name_width = std::max(name_width, measure_text(cr, mono(f.name), s).width);
        }
        name_width += 10.0;
        for (const Report::File& f : r.files) {
            const TextStyle style = paragraph_style(kBodySize, kTextWidth - 12.0 - name_width);
            const double h = measure_text(cr, f.description.pango(), style).height;
            doc.need(h);
            draw_text(cr, "\u2022", kMargin + 2.0, doc.y(), paragraph_style(kBodySize, 10.0));
            const string link = "uri='" + f.name + "'";
            cairo_tag_begin(cr, CAIRO_TAG_LINK, link.c_str());
            draw_text(cr, mono(f.name), kMargin + 12.0, doc.y(), paragraph_style(kBodySize, name_width));
            cairo_tag_end(cr, CAIRO_TAG_LINK);
            draw_text(cr, f.description.pango(), kMargin + 12.0 + name_width, doc.y(), style);
            doc.advance(h + 3.0);
        }
        doc.advance(6.0);
        doc.table(r.optimizer_table, id);
        doc.paragraph("<b>The input: " + escape_pango(r.input_label) + "</b>", kBodySize, 4.0);
        doc.outline("The input", id);
        // The mechanism file line by line, in Latin Modern Mono, across pages if it must.
        string line;
        auto flush = [&](const string& text) {
            const TextStyle style = paragraph_style(kCodeSize, kTextWidth - 8.0);
            const string markup = text.empty() ? mono(" ") : mono(text);
            const double h = measure_text(cr, markup, style).height;
            doc.need(h);
            fill_rect(cr, kMargin, doc.y(), 1.2, h, {0.73, 0.73, 0.73});
            draw_text(cr, markup, kMargin + 8.0, doc.y(), style);
            doc.advance(h);
        };
        for (char c : r.input_text) {
            if (c == '\n') {
                flush(line);
                line.clear();
            } else if (c != '\r') {
                line += c;
            }
        }
        if (!line.empty()) flush(line);
        doc.advance(8.0);
        doc.paragraph("Made by equibal " + escape_pango(r.version) +
                          ". The HTML report beside this file (report.html) has the same content, the animation "
                          "and links to the data.",
                      kNoteSize, 0.0, kMutedColour);
    }
    doc.finish();
    return bytes;
}

}  // namespace equibal::render
