#pragma once
// Draws a ShapeList into an off-screen framebuffer of the current context and reads it back.
//
// Two ways to smooth edges, measured against each other (README, "Animations"):
//   analytic  one sample per pixel, coverage from the signed distance in the fragment shader;
//   msaa4     a 4x multisampled framebuffer with per-sample shading of hard edges, resolved by a blit
//             (an EGL_SAMPLES config does nothing here: the default framebuffer is never drawn to).
// The animation uses analytic: smoother (a continuous coverage instead of 5 levels) and several times faster.
#include <cstdint>
#include <memory>

#include "context.hpp"
#include "shapes.hpp"

namespace equibal::render::gl {

enum class Antialiasing { analytic, msaa4 };

class ShapeRenderer {
public:
    // Compiles the shaders and makes the framebuffers; throws std::runtime_error with the driver's log.
    ShapeRenderer(const Context& context, int width, int height, Antialiasing antialiasing = Antialiasing::analytic);
    ~ShapeRenderer();
    ShapeRenderer(const ShapeRenderer&) = delete;
    ShapeRenderer& operator=(const ShapeRenderer&) = delete;

    int width() const { return width_; }
    int height() const { return height_; }
    Antialiasing antialiasing() const { return antialiasing_; }

    // Clears to `background` (opaque), or copies the background image when one is set, draws `shapes` in
    // order and reads the image into `pixels`: width * height values in Cairo's CAIRO_FORMAT_ARGB32
    // (premultiplied 0xAARRGGBB in native byte order), top row first, stride width * 4 bytes.
    void render(const ShapeList& shapes, Rgba background, std::uint32_t* pixels);

    // An image (same layout as render's) that every render starts from: the parts of a frame that never
    // change, drawn once. A copy inside the driver costs a fraction of drawing them again.
    void set_background_image(const std::uint32_t* pixels);

private:
    struct Objects;
    const Functions& gl_;
    int width_, height_;
    Antialiasing antialiasing_;
    std::unique_ptr<Objects> objects_;
};

}  // namespace equibal::render::gl
