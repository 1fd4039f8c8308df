#include "animation_frame.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <stdexcept>


#include "../figures/figures.hpp"
#include "../plot/numbers.hpp"
#include "../plot/text.hpp"

namespace equibal::render {
namespace {

using std::string;

constexpr double kPi = std::numbers::pi;

const string kTau(greek::kTau);
const string kVarphi(greek::kVarphi);
const string kNu(greek::kNu);
const string kNm = "N" + string(kThinSpace) + "m";
// The shaking moment about the origin, as the strip's first panel names it.
const string kShakingMoment = kTau + "_{sh}";

// A peak as the reports print it, with its relation: "= 134.6", or "≈ 0" when it is rounding (summary.hpp).
string peak_text(const SeriesSummary& series, double peak) {
    return series.rounding(peak) ? string("\u2248 0") : "= " + significant_markup(peak, 4);
}

// 1, 2 or 5 times a power of ten, the nearest at or below `value`.
double round_down_nice(double value) {
    const double power = std::pow(10.0, std::floor(std::log10(value)));
    for (double m : {5.0, 2.0, 1.0})
        if (m * power <= value) return m * power;
    return power;
}

// A load as the frame prints it: three significant digits, a power of ten beyond 1e-3 ... 1e6, its unit.
string load_text(double value, const string& unit) { return significant_markup(value, 3) + string(kThinSpace) + unit; }

// The strip's panels: Fig. 3's, with short axis labels (the strip is short) and no legend or notes of their
// own (the frame's legend names the designs).
Plot strip_panel(const Solution& s, int component) {
    Plot p = fig3_panel(s, component);
    p.legend = false;
    p.notes.clear();
    static const string labels[3] = {kShakingMoment + " [" + kNm + "]", "<i>F</i>_{sh,<i>x</i>} [N]",
                                     "<i>F</i>_{sh,<i>y</i>} [N]"};
    p.y.label = labels[component];
    p.x.label = kVarphi + " [" + string(kDegree) + "]";
    return p;
}

double shaking_component(const Screw& w, int component) { return w[component]; }

}  // namespace

FrameRenderer::FrameRenderer(const Solution& solution, const FrameSettings& settings)
    : scene_(solution, settings.frames, settings.width, settings.height),
      context_(gl::open_context(settings.backend, settings.libraries)),
      shapes_(std::make_unique<gl::ShapeRenderer>(*context_.context, settings.width, settings.height,
                                                  settings.antialiasing)),
      points_to_pixels_(2.0 * scene_.unit()) {
    require_fonts();
    const int w = scene_.width(), h = scene_.height();
    std::vector<std::uint32_t> background(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
    const Colour& b = kBackgroundColour;
    shapes_->render(scene_.background_shapes(), {float(b.r), float(b.g), float(b.b), 1.0f}, background.data());
    {
        SurfacePtr surface(cairo_image_surface_create_for_data(reinterpret_cast<unsigned char*>(background.data()),
                                                               CAIRO_FORMAT_ARGB32, w, h, w * 4));
        CairoPtr cr(cairo_create(surface.get()));
        cairo_scale(cr.get(), points_to_pixels_, points_to_pixels_);
        draw_background_text(cr.get());
        cr.reset();
        cairo_surface_flush(surface.get());
    }
    shapes_->set_background_image(background.data());
}

FrameRenderer::~FrameRenderer() = default;

PixelBox FrameRenderer::pixel_box(double x, double y, const TextBox& box) const {
    const double k = points_to_pixels_;
    return {(x + box.left) * k, (y + box.top) * k, box.width * k, box.height * k};
}

std::vector<PixelBox> FrameRenderer::number_boxes() const {
    std::vector<PixelBox> boxes = background_number_boxes_;
    boxes.insert(boxes.end(), frame_number_boxes_.begin(), frame_number_boxes_.end());
    return boxes;
}

void FrameRenderer::render_mechanism(int frame, std::uint32_t* pixels) {
    const Colour& b = kBackgroundColour;
    shapes_->render(scene_.shapes(frame), {float(b.r), float(b.g), float(b.b), 1.0f}, pixels);
}

void FrameRenderer::render(int frame, std::uint32_t* pixels) {
    if (frame < 0 || frame >= scene_.frames()) throw std::out_of_range("no such frame");
    render_mechanism(frame, pixels);
    const int w = scene_.width(), h = scene_.height();
    SurfacePtr target(cairo_image_surface_create_for_data(reinterpret_cast<unsigned char*>(pixels), CAIRO_FORMAT_ARGB32,
                                                          w, h, w * 4));
    CairoPtr cr(cairo_create(target.get()));
    cairo_scale(cr.get(), points_to_pixels_, points_to_pixels_);
    draw_frame_text(cr.get(), frame);
    cr.reset();
    cairo_surface_flush(target.get());
}

SurfacePtr FrameRenderer::render_surface(int frame) {
    SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, scene_.width(), scene_.height()));
    if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS) throw std::bad_alloc();
    cairo_surface_flush(surface.get());
    if (cairo_image_surface_get_stride(surface.get()) != scene_.width() * 4)
        throw std::runtime_error("unexpected Cairo stride");
    render(frame, reinterpret_cast<std::uint32_t*>(cairo_image_surface_get_data(surface.get())));
    cairo_surface_mark_dirty(surface.get());
    return surface;
}

// Titles, the separator between the panels, the legend and the strip's plots: the same in every frame.
void FrameRenderer::draw_background_text(cairo_t* cr) {
    const Solution& s = scene_.solution();
    const double k = points_to_pixels_;
    auto pt = [k](double pixels) { return pixels / k; };

    // Panel titles in the design's colour, centred over their panel (the crank angle sits between them),
    // each design's peaks under its title.
    for (int panel : {kInitialPanel, kBalancedPanel}) {
        const PixelBox& box = scene_.panel(panel);
        const double centre = pt(box.x + 0.5 * box.width);
        TextStyle title;
        title.size = 11.0;
        title.colour = text_colour(scene_.colour(panel));  // the design's colour, dark enough for text
        title.h = HAlign::Centre;
        title.v = VAlign::Baseline;
        const string name = panel == kInitialPanel ? "Initial design <i>z</i>_{0}"
                                                   : "Balanced design (" + kNu + " = " + significant_markup(s.nu, 3) + ")";
        draw_text(cr, name, centre, pt(scene_.title_band().bottom()) - 8, title);
        // The peaks of the summary, as the reports print them.
        auto peak = [panel](const SeriesSummary& q) { return panel == kInitialPanel ? q.initial.peak : q.balanced.peak; };
        const double peak_force = peak(s.summary.force), peak_torque = peak(s.summary.torque);
        TextStyle note;
        note.size = kTickLabelSize;
        note.colour = kLinkageColour;
        note.h = HAlign::Centre;
        note.v = VAlign::Top;
        const double note_y = pt(scene_.title_band().bottom()) - 4;
        const TextBox peaks = draw_text(cr,
                                        "peak |<i>F</i>_{sh}| " + peak_text(s.summary.force, peak_force) + string(kThinSpace) +
                                            "N, peak |" + kTau + "_{sh}| " + peak_text(s.summary.torque, peak_torque) +
                                            string(kThinSpace) + kNm,
                                        centre, note_y, note);
        background_number_boxes_.push_back(pixel_box(centre, note_y, peaks));
    }
    // A hairline between the panels.
    set_colour(cr, kGridColour);
    cairo_set_line_width(cr, 0.6);
    const double middle = pt(scene_.panel(kBalancedPanel).x);
    cairo_move_to(cr, middle, pt(scene_.panel(0).y) + 14);
    cairo_line_to(cr, middle, pt(scene_.panel(0).bottom()) - 4);
    cairo_stroke(cr);

    // The legend: each symbol of the panels and the strip's two line styles, spread across the band.
    {
        const PixelBox& band = scene_.legend_band();
        const double y = pt(band.y + 0.5 * band.height);
        const double u = scene_.unit();
        TextStyle text;
        text.size = kTickLabelSize + 0.5;
        text.v = VAlign::Middle;
        struct Item {
            double symbol_width;  // [pt]
            std::function<void(double x)> symbol;
            string label;
            double label_width = 0;  // [pt], room kept for the label; 0: its own width
            bool number = false;     // the label prints a load
        };
        std::vector<Item> items;
        const double disc = pt(scene_.disc_radius(scene_.heaviest_point_mass()));
        items.push_back({4 * disc + 3,
                         [&, disc](double x) {
                             set_colour(cr, kLinkageColour);
                             cairo_set_line_width(cr, 0.8);
                             cairo_new_sub_path(cr);
                             cairo_arc(cr, x + disc, y, disc, 0, 2 * kPi);
                             cairo_stroke(cr);
                             cairo_new_sub_path(cr);
                             cairo_arc(cr, x + 3 * disc + 3, y, disc, 0, 2 * kPi);
                             cairo_fill(cr);
                         },
                         "point masses (<i>m</i>/3)"});
        items.push_back({pt(10 * u),
                         [&](double x) { draw_marker(cr, Marker::CentreOfMass, x + pt(5 * u), y, pt(10 * u), kLinkageColour, true); },
                         "link's centre of mass"});
        items.push_back({pt(36 * u),
                         [&](double x) {
                             const Colour locus{0.75, 0.75, 0.75};
                             set_colour(cr, locus);
                             cairo_set_line_width(cr, pt(1.8 * u));
                             cairo_move_to(cr, x, y);
                             cairo_line_to(cr, x + pt(36 * u), y);
                             cairo_stroke(cr);
                             draw_marker(cr, Marker::CentreOfMass, x + pt(18 * u), y, pt(16 * u), kLinkageColour, true);
                         },
                         "mechanism's centre of mass, its locus"});
        if (scene_.force_scale() > 0) {
            const double newtons = round_down_nice(45.0 * u / scene_.force_scale());
            const double length = pt(newtons * scene_.force_scale());
            const double head = pt(13 * u), half = pt(6 * u);
            items.push_back({length,
                             [&, length, head, half](double x) {
                                 set_colour(cr, kTextColour);
                                 cairo_set_line_width(cr, pt(3.2 * u));
                                 cairo_move_to(cr, x, y);
                                 cairo_line_to(cr, x + length - head, y);
                                 cairo_stroke(cr);
                                 cairo_move_to(cr, x + length, y);
                                 cairo_line_to(cr, x + length - head, y - half);
                                 cairo_line_to(cr, x + length - head, y + half);
                                 cairo_close_path(cr);
                                 cairo_fill(cr);
                             },
                             "shaking force <i>F</i>_{sh} (" + load_text(newtons, "N") + ")"});
            // Room for the widest scale the label could print, so that nothing else in the legend moves
            // with the unit of mass.
            double widest = 0.0;
            for (double sample : {500000.0, 5e-88, newtons})
                widest = std::max(widest, measure_text(cr, "shaking force <i>F</i>_{sh} (" + load_text(sample, "N") + ")", text).width);
            items.back().label_width = widest;
            items.back().number = true;
        }
        const double radius = pt(8 * u);
        items.push_back({2 * radius + 2,
                         [&, radius](double x) {
                             // A counter-clockwise arc with its head, as the panels draw the moment.
                             const double cx = x + radius + 1, start = 0.5 * kPi, end = 1.9 * kPi;
                             set_colour(cr, kTextColour);
                             cairo_set_line_width(cr, pt(2.4 * u));
                             cairo_new_sub_path(cr);
                             cairo_arc_negative(cr, cx, y, radius, -start, -end + 0.5);
                             cairo_stroke(cr);
                             const double tip = -end, tx = std::sin(tip), ty = -std::cos(tip);  // along the travel
                             const double bx = cx + radius * std::cos(tip + 0.5), by = y + radius * std::sin(tip + 0.5);
                             const double h = pt(8 * u), w = pt(4 * u);
                             cairo_move_to(cr, bx + tx * h, by + ty * h);
                             cairo_line_to(cr, bx - ty * w, by + tx * w);
                             cairo_line_to(cr, bx + ty * w, by - tx * w);
                             cairo_close_path(cr);
                             cairo_fill(cr);
                         },
                         "shaking moment " + kShakingMoment});
        const std::vector<LegendEntry> designs = {{"initial", kInitialColour, kInitialDash},
                                                  {"balanced", kBalancedColour, kBalancedDash}};
        PlotStyle style;
        style.label_size = text.size;
        const Rect design_size = legend_size(cr, designs, true, style);

        auto label_width = [&](const Item& item) {
            return item.label_width > 0 ? item.label_width : measure_text(cr, item.label, text).width;
        };
        double used = design_size.width;
        for (const Item& item : items) used += item.symbol_width + 3 + label_width(item);
        const double left = 10, right = pt(band.right()) - 10;
        const double gap = std::max(6.0, (right - left - used) / static_cast<double>(items.size()));
        double x = left;
        for (const Item& item : items) {
            item.symbol(x);
            x += item.symbol_width + 3;
            const TextBox box = draw_text(cr, item.label, x, y, text);
            if (item.number) background_number_boxes_.push_back(pixel_box(x, y, box));
            x += label_width(item) + gap;
        }
        draw_legend(cr, designs, x - 4, y - 0.5 * design_size.height, true, style);
    }

    // The strip: Fig. 3's three panels, their axes aligned.
    {
        const PixelBox& strip = scene_.strip();
        const double pad = 6, gap = 14;
        const double width = (pt(strip.width) - 2 * pad - 2 * gap) / 3;
        std::vector<Plot> plots;
        std::vector<Rect> outer;
        Margins margins{0, 0, 0, 0};
        for (int c = 0; c < 3; ++c) {
            plots.push_back(strip_panel(s, c));
            outer.push_back({pad + c * (width + gap), pt(strip.y) + 2, width, pt(strip.height) - 6});
            const Margins m = plot_margins(cr, plots.back(), outer.back());
            margins = {std::max(margins.left, m.left), std::max(margins.right, m.right), std::max(margins.top, m.top),
                       std::max(margins.bottom, m.bottom)};
        }
        strip_axes_.clear();
        PlotRecorder recorder;  // where the axes set their powers of ten
        for (int c = 0; c < 3; ++c) strip_axes_.push_back(draw_plot(cr, plots[c], outer[c], PlotStyle{}, margins));
        for (const DrawnPlot& drawn : recorder.plots())
            for (const Rect& r : drawn.exponent_boxes) background_number_boxes_.push_back(pixel_box(r.x, r.y, {0, 0, r.width, r.height}));
    }
}

// The crank angle, each panel's current loads, the strip's cursor and current values.
void FrameRenderer::draw_frame_text(cairo_t* cr, int frame) {
    frame_number_boxes_.clear();
    const double k = points_to_pixels_;
    auto pt = [k](double pixels) { return pixels / k; };
    const double angle = scene_.crank_angle_deg(frame);

    TextStyle big;
    big.size = 12.0;
    big.v = VAlign::Baseline;
    const double centre = pt(0.5 * scene_.width()), baseline = pt(scene_.title_band().bottom()) - 8;
    big.h = HAlign::Right;
    draw_text(cr, kVarphi + " = ", centre, baseline, big);
    big.h = HAlign::Left;
    draw_text(cr, fixed(angle, angle == std::round(angle) ? 0 : 1) + string(kDegree), centre, baseline, big);

    for (int panel : {kInitialPanel, kBalancedPanel}) {
        const PixelBox& box = scene_.panel(panel);
        const DesignPose pose = scene_.pose(panel, frame);
        TextStyle text;
        text.size = kLabelSize;
        text.v = VAlign::Baseline;
        const double x = pt(box.x) + 10, y = pt(box.bottom()) - 6;
        const TextBox force = draw_text(cr, "|<i>F</i>_{sh}| = " + load_text(pose.force.norm(), "N"), x, y - 11, text);
        const TextBox moment = draw_text(cr, kShakingMoment + " = " + load_text(pose.moment, kNm), x, y, text);
        frame_number_boxes_.push_back(pixel_box(x, y - 11, force));
        frame_number_boxes_.push_back(pixel_box(x, y, moment));
    }

    // The cursor through the strip at the current angle, a dot on each curve at its current value.
    for (std::size_t c = 0; c < strip_axes_.size(); ++c) {
        const Frame& f = strip_axes_[c];
        const double x = f.px(angle);
        set_colour(cr, kTextColour);
        cairo_set_line_width(cr, 0.6);
        cairo_move_to(cr, x, f.box.y);
        cairo_line_to(cr, x, f.box.bottom());
        cairo_stroke(cr);
        for (int panel : {kInitialPanel, kBalancedPanel}) {
            const double value = shaking_component(scene_.pose(panel, frame).shaking, static_cast<int>(c));
            const double y = std::clamp(f.py(value), f.box.y, f.box.bottom());
            cairo_new_sub_path(cr);
            cairo_arc(cr, x, y, 2.2, 0, 2 * kPi);
            set_colour(cr, kBackgroundColour);
            cairo_fill_preserve(cr);
            set_colour(cr, scene_.colour(panel));
            cairo_set_line_width(cr, 1.0);
            if (panel == kBalancedPanel) cairo_fill_preserve(cr);
            cairo_stroke(cr);
        }
    }
}

}  // namespace equibal::render
