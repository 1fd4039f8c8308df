// The off-screen GL layer: both backends, their failures, and the shape renderer's pixels (row order,
// analytic coverage against closed-form areas, agreement with 4x MSAA and between the backends).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "gl_support.hpp"
#include "render/animation/gl/context.hpp"
#include "render/animation/gl/shape_renderer.hpp"

using namespace equibal::render::gl;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

namespace {

constexpr Rgba kWhite{1, 1, 1, 1};
constexpr Rgba kBlack{0, 0, 0, 1};

// The backend's context; the tests check first (EQUIBAL_REQUIRE_GL) that this machine has it.
std::unique_ptr<Context> open(Backend backend) { return open_context(backend).context; }

struct Image {
    int width, height;
    std::vector<std::uint32_t> pixels;
    std::uint32_t at(int x, int y) const { return pixels[static_cast<std::size_t>(y * width + x)]; }
    int red(int x, int y) const { return static_cast<int>((at(x, y) >> 16) & 0xFF); }
    int green(int x, int y) const { return static_cast<int>((at(x, y) >> 8) & 0xFF); }
    int blue(int x, int y) const { return static_cast<int>(at(x, y) & 0xFF); }
    int alpha(int x, int y) const { return static_cast<int>(at(x, y) >> 24); }
};

Image draw(const Context& context, const ShapeList& shapes, int width, int height,
           Antialiasing antialiasing = Antialiasing::analytic) {
    ShapeRenderer renderer(context, width, height, antialiasing);
    Image image{width, height, std::vector<std::uint32_t>(static_cast<std::size_t>(width * height))};
    renderer.render(shapes, kWhite, image.pixels.data());
    return image;
}

// Black on white: the covered area in pixels is the sum of (255 - red) / 255.
double covered_area(const Image& image) {
    double area = 0.0;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) area += (255 - image.red(x, y)) / 255.0;
    return area;
}

int partly_covered_pixels(const Image& image) {
    int count = 0;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) count += image.red(x, y) > 8 && image.red(x, y) < 247;
    return count;
}

}  // namespace

TEST_CASE("backend options parse and print back", "[gl]") {
    for (Backend b : {Backend::automatic, Backend::egl, Backend::osmesa}) CHECK(parse_backend(backend_option(b)) == b);
    CHECK_THROWS_AS(parse_backend("glx"), std::invalid_argument);
}

TEST_CASE("each backend gives a 3.3+ core context and says what it is", "[gl]") {
    EQUIBAL_REQUIRE_GL(Backend::egl);
    EQUIBAL_REQUIRE_GL(Backend::osmesa);
    for (Backend b : {Backend::egl, Backend::osmesa}) {
        auto context = open(b);
        CHECK(context->backend() == b);
        CHECK_THAT(context->description(), StartsWith(std::string(backend_name(b))));
        CHECK_THAT(context->description(), Contains("OpenGL"));
        GLint major = 0;
        context->gl().GetIntegerv(GL_MAJOR_VERSION, &major);
        CHECK(major >= 3);
    }
}

TEST_CASE("a backend that cannot start fails with one line naming it", "[gl]") {
    const Libraries missing{"libEGL-not-here.so.1", "libOSMesa-not-here.so.8"};
    try {
        open_context(Backend::egl, missing);
        FAIL("EGL started without its library");
    } catch (const ContextError& e) {
        const std::string message = e.what();
        CHECK_THAT(message, StartsWith("EGL: "));
        CHECK_THAT(message, Contains("libEGL-not-here.so.1"));
        CHECK(message.find('\n') == std::string::npos);
    }
    try {
        open_context(Backend::osmesa, missing);
        FAIL("OSMesa started without its library");
    } catch (const ContextError& e) {
        CHECK_THAT(std::string(e.what()), StartsWith("OSMesa: "));
        CHECK_THAT(std::string(e.what()), Contains("libOSMesa-not-here.so.8"));
    }
    try {
        open_context(Backend::automatic, missing);
        FAIL("a backend started without any library");
    } catch (const ContextError& e) {
        const std::string message = e.what();
        CHECK_THAT(message, StartsWith("no OpenGL backend could start: EGL: "));
        CHECK_THAT(message, Contains("; OSMesa: "));
        CHECK(message.find('\n') == std::string::npos);
    }
}

TEST_CASE("auto tries EGL first and falls back to OSMesa", "[gl]") {
    EQUIBAL_REQUIRE_GL(Backend::osmesa);
    EQUIBAL_REQUIRE_GL(Backend::egl);
    Libraries no_egl;
    no_egl.egl = "libEGL-not-here.so.1";
    const OpenedContext opened = open_context(Backend::automatic, no_egl);
    CHECK(opened.context->backend() == Backend::osmesa);
    REQUIRE(opened.failures.size() == 1);
    CHECK_THAT(opened.failures[0], StartsWith("EGL: "));

    const OpenedContext first = open_context(Backend::automatic);
    CHECK(first.context->backend() == Backend::egl);
    CHECK(first.failures.empty());
}

TEST_CASE("rows come back top row first", "[gl]") {
    EQUIBAL_REQUIRE_GL(Backend::automatic);
    auto context = open(Backend::automatic);
    // An asymmetric scene: a red square at the top left, a blue one at the bottom right, in image pixels.
    const ShapeList shapes = {box({10, 8}, 6, 4, 0, 0, {1, 0, 0, 1}), box({50, 30}, 5, 5, 0, 0, {0, 0, 1, 1})};
    const Image image = draw(*context, shapes, 64, 40);
    CHECK(image.red(10, 8) == 255);
    CHECK(image.blue(10, 8) == 0);
    CHECK(image.blue(50, 30) == 255);
    CHECK(image.red(50, 30) == 0);
    CHECK(image.at(10, 31) == 0xFFFFFFFFu);  // where the red square would be if rows were bottom-up
    CHECK(image.at(50, 9) == 0xFFFFFFFFu);
    CHECK(image.alpha(0, 0) == 255);
}

TEST_CASE("analytic coverage gives each shape its area and smooth edges", "[gl]") {
    EQUIBAL_REQUIRE_GL(Backend::automatic);
    auto context = open(Backend::automatic);
    const double pi = std::numbers::pi;
    struct Case {
        const char* name;
        Shape shape;
        double area;      // closed form [px^2]
        double boundary;  // length of the outline [px]
    };
    const float r = 23.3f, w = 4.6f, R = 30.0f;
    const Case cases[] = {
        {"disc", disc({50.3f, 48.7f}, r, kBlack), pi * r * r, 2 * pi * r},
        // A capsule: a 2w x L rectangle and two half discs.
        {"segment", segment({20.2f, 30.9f}, {80.6f, 70.1f}, 2 * w, kBlack),
         2 * w * std::hypot(60.4, 39.2) + pi * w * w, 2 * std::hypot(60.4, 39.2) + 2 * pi * w},
        // A ring sector of width 2w over 200 degrees and its two round caps.
        {"arc", arc({50.5f, 50.5f}, R, 0.3f, static_cast<float>(200 * pi / 180), 2 * w, kBlack),
         200 * pi / 180 * R * 2 * w + pi * w * w, 2 * 200 * pi / 180 * R + 2 * pi * w},
        {"triangle", triangle({12.5f, 80.2f}, {88.1f, 70.3f}, {40.7f, 10.9f}, kBlack),
         0.5 * std::abs((88.1 - 12.5) * (10.9 - 80.2) - (40.7 - 12.5) * (70.3 - 80.2)), 0.0},
        // A 60 x 30 box turned by 0.4 rad, corners rounded by 5: the rectangle less (4 - pi) 5^2.
        {"box", box({50.0f, 50.0f}, 30, 15, 0.4f, 5, kBlack), 60.0 * 30.0 - (4 - pi) * 25, 2 * (60 + 30) - 8 * 5 + 2 * pi * 5},
        // Dashes of 10 px every 15 px along 88 px: six dashes (a seventh would start at 90), each a 10 x 4 box
        // with round ends.
        {"dashed segment", segment({5.0f, 50.5f}, {93.0f, 50.5f}, 4.0f, kBlack, 10.0f, 5.0f), 6 * (10 * 4 + pi * 4),
         6 * (2 * 10 + 2 * pi * 2)},
    };
    for (const Case& c : cases) {
        INFO(c.name);
        const Image image = draw(*context, {c.shape}, 100, 100);
        CHECK(covered_area(image) == Approx(c.area).epsilon(0.002));
        // Edge pixels carry intermediate values: about one per pixel of outline, not zero (aliased), not
        // several (blurred).
        if (c.boundary > 0) {
            const double edge = partly_covered_pixels(image) / c.boundary;
            CHECK(edge > 0.6);
            CHECK(edge < 1.6);
        }
    }
}

TEST_CASE("a disc's edge goes from inside to outside through intermediate values within a pixel or two", "[gl]") {
    EQUIBAL_REQUIRE_GL(Backend::automatic);
    auto context = open(Backend::automatic);
    const Image image = draw(*context, {disc({40.0f, 20.5f}, 15.25f, kBlack)}, 80, 41);
    // Along row 20 (centre at y = 20.5) the edge crosses x = 24.75 and x = 55.25.
    std::vector<int> row;
    for (int x = 20; x < 30; ++x) row.push_back(image.red(x, 20));
    for (std::size_t k = 1; k < row.size(); ++k) CHECK(row[k] <= row[k - 1]);  // monotone, light to dark
    CHECK(row[0] == 255);
    CHECK(row.back() == 0);
    // Pixel 24 spans [24, 25]: a quarter of it inside, so 75 % white.
    CHECK(image.red(24, 20) == Approx(0.75 * 255).margin(6));
    CHECK(image.red(55, 20) == Approx(0.75 * 255).margin(6));
}

TEST_CASE("the centre-of-mass symbol fills the quarters up-right and down-left", "[gl]") {
    EQUIBAL_REQUIRE_GL(Backend::automatic);
    auto context = open(Backend::automatic);
    const Image image = draw(*context, {quartered_disc({20, 20}, 12, {0, 0, 1, 1}, kWhite, 3.0f)}, 40, 40);
    CHECK(image.at(26, 14) == 0xFF0000FFu);  // up-right on the page
    CHECK(image.at(14, 26) == 0xFF0000FFu);  // down-left
    CHECK(image.at(14, 14) == 0xFFFFFFFFu);  // up-left: the other colour
    CHECK(image.at(24, 24) == 0xFFFFFFFFu);
    CHECK(image.at(12, 12) == 0xFF0000FFu);  // the ring (radius 9 to 12) crossing the up-left quarter
    CHECK(image.at(27, 27) == 0xFF0000FFu);
    CHECK(image.at(5, 5) == 0xFFFFFFFFu);    // outside
}

TEST_CASE("analytic coverage matches 4x multisampling", "[gl]") {
    EQUIBAL_REQUIRE_GL(Backend::automatic);
    auto context = open(Backend::automatic);
    const ShapeList shapes = {disc({30.4f, 31.1f}, 17.0f, {0.0f, 0.45f, 0.7f, 1}, 2.0f, kBlack),
                              segment({5, 60}, {95, 70}, 3.0f, {0.84f, 0.37f, 0, 1}),
                              triangle({60, 10}, {95, 20}, {70, 45}, {0, 0, 0, 0.5f}),
                              arc({70, 75}, 15, 0, 4.0f, 2.5f, kBlack)};
    const Image analytic = draw(*context, shapes, 100, 90);
    const Image msaa = draw(*context, shapes, 100, 90, Antialiasing::msaa4);
    double total = 0.0;
    int largest = 0;
    for (int y = 0; y < 90; ++y)
        for (int x = 0; x < 100; ++x)
            for (int channel : {0, 8, 16}) {
                const int a = static_cast<int>((analytic.at(x, y) >> channel) & 0xFF);
                const int m = static_cast<int>((msaa.at(x, y) >> channel) & 0xFF);
                total += std::abs(a - m);
                largest = std::max(largest, std::abs(a - m));
            }
    // Four samples resolve coverage to steps of 1/4: edge pixels differ by up to about half a step.
    CHECK(total / (100 * 90 * 3) < 1.5);
    CHECK(largest < 110);
    CHECK(largest > 0);  // they are two different methods
}

TEST_CASE("EGL and OSMesa draw the same pixels", "[gl]") {
    const ShapeList shapes = {disc({30.4f, 31.1f}, 17.0f, {0.0f, 0.45f, 0.7f, 0.8f}, 2.0f, kBlack),
                              segment({5, 60}, {95, 70}, 3.0f, {0.84f, 0.37f, 0, 1}),
                              quartered_disc({70, 30}, 8, kBlack, kWhite, 1.0f)};
    EQUIBAL_REQUIRE_GL(Backend::egl);
    EQUIBAL_REQUIRE_GL(Backend::osmesa);
    const std::vector<std::uint32_t> egl_pixels = draw(*open(Backend::egl), shapes, 100, 90).pixels;
    const std::vector<std::uint32_t> osmesa_pixels = draw(*open(Backend::osmesa), shapes, 100, 90).pixels;
    CHECK(egl_pixels == osmesa_pixels);
}

TEST_CASE("the binary links neither libGL, libOpenGL, libEGL nor libOSMesa", "[gl]") {
    // Both backends are opened with dlopen; the GL entry points come from their get-proc-address. ldd lists
    // every library the binary loads at start, its dependencies' dependencies included.
    const std::string command = "ldd '" + std::string(EQUIBAL_EXECUTABLE) + "'";
    std::FILE* pipe = popen(command.c_str(), "r");
    REQUIRE(pipe != nullptr);
    std::string needed;
    char buffer[512];
    while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) needed += buffer;
    REQUIRE(pclose(pipe) == 0);
    CHECK_THAT(needed, Contains("libc.so"));  // the listing is there
    for (const char* library : {"libGL.so", "libOpenGL.so", "libEGL.so", "libOSMesa.so", "libGLX", "libGLdispatch"}) {
        INFO(library);
        CHECK(needed.find(library) == std::string::npos);
    }
}
