#pragma once
// Renders the frames of an animation: the mechanism through OpenGL (an off-screen context, gl/), then the
// text and the strip of Fig. 3 curves over it through Cairo and Pango in the figures' fonts and palette
// (text.hpp, plot.hpp, style.hpp). Everything that does not change from frame to frame (the guide, the ground
// pivot, the loci; titles, legend, the strip's axes and curves) is drawn once into a background image that
// the GL renderer copies at the start of every frame; a frame then draws the moving mechanism and its loads
// (GL) and the crank angle, the current loads and the strip's cursor (Cairo).
//
// Use one FrameRenderer on one thread: its GL context is current there.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "animation_scene.hpp"
#include "gl/context.hpp"
#include "gl/shape_renderer.hpp"
#include "../plot/handles.hpp"
#include "../plot/plot.hpp"
#include "../plot/text.hpp"

namespace equibal::render {

struct FrameSettings {
    int frames = 72;  // over one turn
    int width = 1280, height = 720;
    gl::Backend backend = gl::Backend::automatic;
    gl::Antialiasing antialiasing = gl::Antialiasing::analytic;
    gl::Libraries libraries;
};

class FrameRenderer {
public:
    // Opens the GL context (gl::ContextError when no backend starts), checks the fonts (FontError) and
    // draws the background image.
    FrameRenderer(const Solution& solution, const FrameSettings& settings);
    ~FrameRenderer();
    FrameRenderer(const FrameRenderer&) = delete;
    FrameRenderer& operator=(const FrameRenderer&) = delete;

    const AnimationScene& scene() const { return scene_; }
    const gl::Context& context() const { return *context_.context; }
    // Why the backends tried before the one in use did not start (under auto), one line each.
    const std::vector<std::string>& backend_failures() const { return context_.failures; }

    // Frame k into `pixels`: width * height words of Cairo's ARGB32 (opaque), top row first.
    void render(int frame, std::uint32_t* pixels);
    // Frame k as a new Cairo image surface (ARGB32), e.g. the report's poster frame or a strip of key frames.
    SurfacePtr render_surface(int frame);

    // The GL part alone (the background and the mechanism), before the frame's text: for tests and for
    // timing the two parts apart.
    void render_mechanism(int frame, std::uint32_t* pixels);

    // Where the texts that print a load were set, in pixels: the background's (the peaks, the force
    // arrow's scale, the strip's powers of ten) and the last rendered frame's. Nothing else in a frame
    // changes with the unit of mass (issue 21).
    std::vector<PixelBox> number_boxes() const;

private:
    PixelBox pixel_box(double x, double y, const TextBox& box) const;  // a text's box, points to pixels
    void draw_background_text(cairo_t* cr);
    void draw_frame_text(cairo_t* cr, int frame);

    AnimationScene scene_;
    gl::OpenedContext context_;
    std::unique_ptr<gl::ShapeRenderer> shapes_;  // uses the context: declared after it, destroyed before
    double points_to_pixels_;  // the text's user space is points, as the figures'
    std::vector<render::Frame> strip_axes_;  // the strip's three panels, data to points
    std::vector<PixelBox> background_number_boxes_, frame_number_boxes_;
};

}  // namespace equibal::render
