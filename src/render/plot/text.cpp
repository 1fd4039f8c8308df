#include "text.hpp"

#include <cmath>
#include <map>
#include <mutex>

#include <pango/pangocairo.h>

#include "handles.hpp"

namespace equibal::render {

namespace {

constexpr double kPangoScale = PANGO_SCALE;

FontDescriptionPtr font_description(std::string_view family, double size) {
    FontDescriptionPtr description(pango_font_description_new());
    pango_font_description_set_family(description.get(), std::string(family).c_str());
    pango_font_description_set_absolute_size(description.get(), size * kPangoScale);
    return description;
}

// Points are Cairo units (resolution 72); metrics are not hinted and glyph positions not rounded, so a
// layout has the same geometry under any CTM (PDF, SVG, PNG at any dpi).
void configure_context(PangoContext* context) {
    pango_cairo_context_set_resolution(context, 72.0);
    FontOptionsPtr options(cairo_font_options_create());
    cairo_font_options_set_hint_metrics(options.get(), CAIRO_HINT_METRICS_OFF);
    cairo_font_options_set_hint_style(options.get(), CAIRO_HINT_STYLE_NONE);
    cairo_font_options_set_antialias(options.get(), CAIRO_ANTIALIAS_GRAY);
    pango_cairo_context_set_font_options(context, options.get());
    pango_context_set_round_glyph_positions(context, FALSE);
}

GObjectPtr<PangoLayout> make_layout(cairo_t* cr, std::string_view text, const TextStyle& style) {
    GObjectPtr<PangoLayout> layout(pango_cairo_create_layout(cr));
    configure_context(pango_layout_get_context(layout.get()));
    pango_layout_context_changed(layout.get());
    const FontDescriptionPtr description = font_description(kFontFamily, style.size);
    pango_layout_set_font_description(layout.get(), description.get());
    if (style.format == TextFormat::Markup) {
        const std::string markup = expand_markup(text, style.size);
        pango_layout_set_markup(layout.get(), markup.c_str(), static_cast<int>(markup.size()));
    } else {
        pango_layout_set_text(layout.get(), text.data(), static_cast<int>(text.size()));
    }
    if (style.wrap_width > 0.0) {
        pango_layout_set_width(layout.get(), static_cast<int>(std::lround(style.wrap_width * kPangoScale)));
        pango_layout_set_wrap(layout.get(), PANGO_WRAP_WORD_CHAR);
        pango_layout_set_alignment(layout.get(), style.h == HAlign::Left     ? PANGO_ALIGN_LEFT
                                                 : style.h == HAlign::Centre ? PANGO_ALIGN_CENTER
                                                                             : PANGO_ALIGN_RIGHT);
    }
    if (style.line_spacing > 0.0) pango_layout_set_line_spacing(layout.get(), static_cast<float>(style.line_spacing));
    return layout;
}

// Half the ink height of a digit at `size` [pt], for VAlign::Middle: the same for every label of a size.
double half_digit_height(cairo_t* cr, double size) {
    thread_local std::map<double, double> cache;
    if (auto it = cache.find(size); it != cache.end()) return it->second;
    TextStyle style;
    style.size = size;
    style.format = TextFormat::Plain;
    const GObjectPtr<PangoLayout> layout = make_layout(cr, "0", style);
    PangoRectangle ink, logical;
    pango_layout_get_extents(layout.get(), &ink, &logical);
    const double baseline = pango_layout_get_baseline(layout.get()) / kPangoScale;
    const double height = baseline - ink.y / kPangoScale;  // the digit's height above the baseline
    return cache[size] = 0.5 * height;
}

TextBox box_of(cairo_t* cr, PangoLayout* layout, const TextStyle& style) {
    PangoRectangle ink, logical;
    pango_layout_get_extents(layout, &ink, &logical);
    const double width = logical.width / kPangoScale, height = logical.height / kPangoScale;
    const double baseline = pango_layout_get_baseline(layout) / kPangoScale;
    double left = 0.0, top = 0.0;
    if (style.wrap_width > 0.0) {
        // The layout aligns its lines within the wrap width itself: the box is that width, from the anchor.
        switch (style.v) {
            case VAlign::Top: top = 0.0; break;
            case VAlign::Bottom: top = -height; break;
            case VAlign::Baseline: top = -baseline; break;
            case VAlign::Middle: top = -baseline + half_digit_height(cr, style.size); break;
        }
        return {0.0, top, style.wrap_width, height};
    }
    switch (style.h) {
        case HAlign::Left: left = 0.0; break;
        case HAlign::Centre: left = -0.5 * width; break;
        case HAlign::Right: left = -width; break;
    }
    switch (style.v) {
        case VAlign::Top: top = 0.0; break;
        case VAlign::Bottom: top = -height; break;
        case VAlign::Baseline: top = -baseline; break;
        case VAlign::Middle: top = -baseline + half_digit_height(cr, style.size); break;
    }
    return {left, top, width, height};
}

std::string format_size(double size) { return std::to_string(static_cast<long>(std::lround(size * kPangoScale))); }

}  // namespace

std::string escape_markup(std::string_view text) {
    std::string out;
    out.reserve(text.size());
    for (char c : text) {
        switch (c) {
            case '<': out += "&lt;"; break;
            case '>': out += "&gt;"; break;
            case '&': out += "&amp;"; break;
            default: out += c;
        }
    }
    return out;
}

std::string name_markup(std::string_view name, bool italic) {
    auto escaped = [](std::string_view part) {
        std::string out;
        for (char c : escape_markup(part)) out += c == '{' ? std::string("&#123;") : c == '}' ? std::string("&#125;") : std::string(1, c);
        return out;
    };
    const std::size_t underscore = name.find('_');
    const std::string base = escaped(name.substr(0, underscore));
    const std::string set = italic && !base.empty() ? "<i>" + base + "</i>" : base;
    if (underscore == std::string_view::npos || underscore + 1 == name.size()) return set + escaped(name.substr(std::min(underscore, name.size())));
    return set + "_{" + escaped(name.substr(underscore + 1)) + "}";
}

std::string expand_markup(std::string_view text, double size) {
    // A subscript drops by a third of the text size, a superscript rises by 0.4 of it, as TeX's
    // defaults roughly do; their size is absolute (in Pango units), so no font scale is involved.
    const std::string small = format_size(size * kSubscriptScale);
    const std::string sub_rise = format_size(-0.2 * size), sup_rise = format_size(0.38 * size);
    std::string out;
    out.reserve(text.size() + 32);
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if ((c == '_' || c == '^') && i + 1 < text.size() && text[i + 1] == '{') {
            const std::size_t close = text.find('}', i + 2);
            if (close != std::string_view::npos) {
                out += "<span size=\"" + small + "\" rise=\"" + (c == '_' ? sub_rise : sup_rise) + "\">";
                out += text.substr(i + 2, close - i - 2);
                out += "</span>";
                i = close;
                continue;
            }
        }
        out += c;
    }
    return out;
}

std::string resolved_family(std::string_view family) {
    PangoFontMap* map = pango_cairo_font_map_get_default();  // owned by Pango (one per thread)
    GObjectPtr<PangoContext> context(pango_font_map_create_context(map));
    const FontDescriptionPtr wanted = font_description(family, 10.0);
    GObjectPtr<PangoFont> font(pango_font_map_load_font(map, context.get(), wanted.get()));
    if (!font) return "";
    const FontDescriptionPtr got(pango_font_describe(font.get()));
    const char* name = pango_font_description_get_family(got.get());
    return name != nullptr ? name : "";
}

void require_fonts() {
    static std::once_flag checked;
    static std::string problem;
    std::call_once(checked, [] {
        for (std::string_view family : {kPrimaryFamily, kMathFamily}) {
            const std::string got = resolved_family(family);
            if (got != family) {
                problem = "font \"" + std::string(family) + "\" is not installed (fontconfig gives \"" + got +
                          "\" instead): install the Debian package fonts-lmodern";
                return;
            }
        }
        // The lowercase Greek of the labels comes from the math font: it must have them.
        PangoFontMap* map = pango_cairo_font_map_get_default();
        GObjectPtr<PangoContext> context(pango_font_map_create_context(map));
        const FontDescriptionPtr math = font_description(kMathFamily, 10.0);
        GObjectPtr<PangoFont> font(pango_font_map_load_font(map, context.get(), math.get()));
        for (gunichar c : {0x1D70Fu, 0x1D711u, 0x1D714u, 0x1D708u})
            if (!font || !pango_font_has_char(font.get(), c)) {
                problem = "font \"" + std::string(kMathFamily) + "\" lacks its math italic Greek letters";
                return;
            }
    });
    if (!problem.empty()) throw FontError(problem);
}

TextBox measure_text(cairo_t* cr, std::string_view text, const TextStyle& style) {
    const GObjectPtr<PangoLayout> layout = make_layout(cr, text, style);
    return box_of(cr, layout.get(), style);
}

TextBox measure_ink(cairo_t* cr, std::string_view text, const TextStyle& style) {
    const GObjectPtr<PangoLayout> layout = make_layout(cr, text, style);
    const TextBox logical = box_of(cr, layout.get(), style);
    PangoRectangle ink, unused;
    pango_layout_get_extents(layout.get(), &ink, &unused);
    return {logical.left + ink.x / kPangoScale, logical.top + ink.y / kPangoScale, ink.width / kPangoScale,
            ink.height / kPangoScale};
}

TextBox draw_text(cairo_t* cr, std::string_view text, double x, double y, const TextStyle& style) {
    cairo_save(cr);
    cairo_translate(cr, x, y);
    cairo_rotate(cr, -style.angle);  // Cairo's y points down the page: counter-clockwise is negative
    const GObjectPtr<PangoLayout> layout = make_layout(cr, text, style);
    const TextBox box = box_of(cr, layout.get(), style);
    cairo_set_source_rgb(cr, style.colour.r, style.colour.g, style.colour.b);
    cairo_move_to(cr, box.left, box.top);
    pango_cairo_show_layout(cr, layout.get());
    cairo_restore(cr);
    return box;
}

}  // namespace equibal::render
