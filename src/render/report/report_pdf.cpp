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
#include "pdf_draw.hpp"
#include "pdf_math.hpp"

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
constexpr Colour kTintColour{0.957, 0.945, 0.918};  // the HTML's --tint
constexpr Colour kMarkColour{1.0, 0.953, 0.769};    // the HTML's --mark, rows to look at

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
        const MathBox box = layout_display_math(cr_.get(), formula, kBodySize);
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
