#include "pdf_math.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>
#include <vector>

#include "../plot/style.hpp"
#include "../plot/text.hpp"
#include "pdf_draw.hpp"

namespace equibal::render {

namespace {

using std::string;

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

}  // namespace

MathBox layout_display_math(cairo_t* cr, const Math& formula, double size) { return MathLayout(cr).layout(formula, size, 0); }

}  // namespace equibal::render
