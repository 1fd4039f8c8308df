// The animation's frames: the point masses drawn where the solution puts them, the loads' arrow where the
// shaking force points, world up is image up, smooth edges, frames that differ, and the same pixels from
// both GL backends. The solution's own per-state data is the reference: frame k of 72 is state 5 k of 361.
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include <catch2/catch.hpp>

#include "core/balance.hpp"
#include "core/describe.hpp"
#include "gl_support.hpp"
#include "render/animation/animation_frame.hpp"

using namespace equibal;
using namespace equibal::render;

namespace {

const Solution& paper_solution() {
    static const Solution solution = [] {
        const PreparedProblem p = prepare(Problem{});
        return describe(p, balance(p, p.problem.settings.nu));
    }();
    return solution;
}

struct Rgb {
    int r, g, b;
};
Rgb rgb_of(std::uint32_t p) {
    return {static_cast<int>((p >> 16) & 0xFF), static_cast<int>((p >> 8) & 0xFF), static_cast<int>(p & 0xFF)};
}
Rgb rgb_of(const Colour& c) {
    return {static_cast<int>(std::lround(c.r * 255)), static_cast<int>(std::lround(c.g * 255)),
            static_cast<int>(std::lround(c.b * 255))};
}
int distance(const Rgb& a, const Rgb& b) { return std::max({std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b)}); }

class Frames {
public:
    explicit Frames(gl::Backend backend = gl::Backend::automatic) {
        FrameSettings settings;
        settings.backend = backend;
        renderer = std::make_unique<FrameRenderer>(paper_solution(), settings);
    }
    std::vector<std::uint32_t> frame(int k) {
        std::vector<std::uint32_t> pixels(static_cast<std::size_t>(1280 * 720));
        renderer->render(k, pixels.data());
        return pixels;
    }
    std::unique_ptr<FrameRenderer> renderer;
};

Rgb pixel(const std::vector<std::uint32_t>& image, double x, double y) {
    return rgb_of(image[static_cast<std::size_t>(static_cast<int>(std::floor(y)) * 1280 + static_cast<int>(std::floor(x)))]);
}

// Whether a point mass's disc is drawn at pixel (x, y) of `image`: a filled disc (balanced) has its colour
// all round its centre, an open one (initial) white inside a ring of its colour. Two triangle edges end at
// each vertex, so a lone edge cannot pass for a disc: six of eight probes must agree.
bool disc_at(const std::vector<std::uint32_t>& image, double x, double y, double radius, const Colour& colour,
             bool filled) {
    const Rgb want = rgb_of(colour);
    const double probe = filled ? 0.55 * radius : radius - 0.8;
    int hits = 0;
    for (int k = 0; k < 8; ++k) {
        const double a = k * std::atan(1.0);
        hits += distance(pixel(image, x + probe * std::cos(a), y + probe * std::sin(a)), want) <= (filled ? 0 : 60);
    }
    if (!filled && distance(pixel(image, x, y), rgb_of(kBackgroundColour)) > 2) return false;
    return hits >= 6;
}

}  // namespace

TEST_CASE("the projection keeps the world's proportions, with y up", "[animation]") {
    const AnimationScene scene(paper_solution(), 72, 1280, 720);
    for (int panel : {kInitialPanel, kBalancedPanel}) {
        const gl::Point o = scene.to_pixel(panel, {0, 0}), x = scene.to_pixel(panel, {0.1, 0}),
                        y = scene.to_pixel(panel, {0, 0.1});
        CHECK(x.x - o.x == Approx(0.1 * scene.pixels_per_metre()).epsilon(1e-5));
        CHECK(x.y == Approx(o.y));
        CHECK(o.y - y.y == Approx(0.1 * scene.pixels_per_metre()).epsilon(1e-5));  // up in the world, up the image
        CHECK(y.x == Approx(o.x));
        // Both panels show the same place at the same scale, side by side.
        const PixelBox& box = scene.panel(panel);
        CHECK(o.x > box.x);
        CHECK(o.x < box.right());
    }
    CHECK(scene.to_pixel(kBalancedPanel, {0, 0}).x - scene.to_pixel(kInitialPanel, {0, 0}).x == Approx(640.0));
}

TEST_CASE("every frame draws each point mass where the solution puts it, at that frame's crank angle", "[animation]") {
    EQUIBAL_REQUIRE_GL(gl::Backend::automatic);
    Frames frames;
    const Solution& s = paper_solution();
    const AnimationScene& scene = frames.renderer->scene();
    REQUIRE(s.crank_angle_deg.size() == 361);
    for (int k : {0, 7, 18, 41, 66}) {
        const std::size_t state = static_cast<std::size_t>(5 * k);
        REQUIRE(s.crank_angle_deg[state] == Approx(scene.crank_angle_deg(k)));
        const std::vector<std::uint32_t> image = frames.frame(k);
        for (int panel : {kInitialPanel, kBalancedPanel}) {
            const DesignSolution& d = panel == kInitialPanel ? s.initial : s.balanced;
            const Colour& colour = panel == kInitialPanel ? kInitialColour : kBalancedColour;
            REQUIRE(d.point_masses.size() == 6);  // three per designed link; the paper's slider has no mass
            int drawn = 0, drawn_elsewhere = 0;
            for (const PointMassTrack& t : d.point_masses) {
                const gl::Point p = scene.to_pixel(panel, t.positions[state]);
                const double r = scene.disc_radius(t.mass);
                drawn += disc_at(image, p.x, p.y, r, colour, panel == kBalancedPanel);
                // The same test a few disc widths away must fail: the probe can tell.
                drawn_elsewhere += disc_at(image, p.x + 3 * r, p.y - 2 * r, r, colour, panel == kBalancedPanel);
            }
            INFO("frame " << k << ", panel " << panel);
            // A disc can be covered now and then by a load's arrow or the mechanism's centre of mass.
            CHECK(drawn >= 5);
            CHECK(drawn_elsewhere <= 1);
        }
    }
}

TEST_CASE("the shaking force's arrow points along the force, at the ground pivot, to scale", "[animation]") {
    EQUIBAL_REQUIRE_GL(gl::Backend::automatic);
    Frames frames;
    const Solution& s = paper_solution();
    const AnimationScene& scene = frames.renderer->scene();
    for (int k : {0, 9, 30, 50}) {
        const std::vector<std::uint32_t> image = frames.frame(k);
        const Screw& w = s.initial.shaking[static_cast<std::size_t>(5 * k)];
        const gl::Point o = scene.to_pixel(kInitialPanel, s.point("O").positions[0]);
        const double length = std::hypot(w[1], w[2]) * scene.force_scale();
        REQUIRE(length > 40);
        const double ux = w[1] / std::hypot(w[1], w[2]), uy = -w[2] / std::hypot(w[1], w[2]);
        // Along the shaft, between the pivot's symbols and the head: black. Across it, off the shaft: not.
        for (double f : {0.45, 0.6}) {
            INFO("frame " << k << " at " << f << " of the arrow");
            CHECK(distance(pixel(image, o.x + f * length * ux, o.y + f * length * uy), {0, 0, 0}) <= 8);
            CHECK(distance(pixel(image, o.x + f * length * ux - 6 * uy, o.y + f * length * uy + 6 * ux), {0, 0, 0}) > 60);
        }
    }
}

TEST_CASE("frames differ from one to the next and the crank turns once", "[animation]") {
    EQUIBAL_REQUIRE_GL(gl::Backend::automatic);
    Frames frames;
    const std::vector<std::uint32_t> first = frames.frame(0), second = frames.frame(1), last = frames.frame(71);
    CHECK(first != second);
    CHECK(second != last);
    // Frame 71 is one step before frame 0: B is on the same side of the slide line, just behind.
    const Solution& s = paper_solution();
    const AnimationScene& scene = frames.renderer->scene();
    const gl::Point b0 = scene.to_pixel(kInitialPanel, s.point("B").positions[0]);
    const gl::Point b71 = scene.to_pixel(kInitialPanel, s.point("B").positions[355]);
    CHECK(b71.y > b0.y);  // 355 degrees: just below the x axis, so lower in the image
    CHECK(std::abs(b71.x - b0.x) < 2);
}

TEST_CASE("a frame's edges are smooth: intermediate values across a disc's edge", "[animation]") {
    EQUIBAL_REQUIRE_GL(gl::Backend::automatic);
    Frames frames;
    const std::vector<std::uint32_t> image = frames.frame(18);
    const Solution& s = paper_solution();
    const AnimationScene& scene = frames.renderer->scene();
    // Walk right from a balanced (filled) point mass's centre to the background: at least one pixel must be
    // between the two colours on every channel that differs.
    int smooth = 0;
    for (const PointMassTrack& t : s.balanced.point_masses) {
        const gl::Point p = scene.to_pixel(kBalancedPanel, t.positions[90]);
        const Rgb inside = rgb_of(kBalancedColour), outside = rgb_of(kBackgroundColour);
        for (int dx = 0; dx < 12; ++dx) {
            const Rgb q = pixel(image, p.x + dx, p.y);
            if (q.r > inside.r + 10 && q.r < outside.r - 10 && q.g > inside.g + 10 && q.g < outside.g - 10) {
                ++smooth;
                break;
            }
        }
    }
    CHECK(smooth >= 4);
}

TEST_CASE("EGL and OSMesa render the same frame", "[animation]") {
    EQUIBAL_REQUIRE_GL(gl::Backend::egl);
    EQUIBAL_REQUIRE_GL(gl::Backend::osmesa);
    const std::vector<std::uint32_t> egl = Frames(gl::Backend::egl).frame(13);
    const std::vector<std::uint32_t> osmesa = Frames(gl::Backend::osmesa).frame(13);
    CHECK(egl == osmesa);
}

TEST_CASE("a frame as a Cairo surface for the report", "[animation]") {
    EQUIBAL_REQUIRE_GL(gl::Backend::automatic);
    Frames frames;
    const SurfacePtr surface = frames.renderer->render_surface(5);
    REQUIRE(cairo_surface_status(surface.get()) == CAIRO_STATUS_SUCCESS);
    CHECK(cairo_image_surface_get_width(surface.get()) == 1280);
    CHECK(cairo_image_surface_get_height(surface.get()) == 720);
    const auto* data = reinterpret_cast<const std::uint32_t*>(cairo_image_surface_get_data(surface.get()));
    const std::vector<std::uint32_t> copy(data, data + 1280 * 720);
    CHECK(copy == frames.frame(5));
    CHECK_THROWS_AS(frames.renderer->render_surface(72), std::out_of_range);
}
