#pragma once
// 2-D shapes for the GL renderer, in pixel coordinates of the image: x to the right, y down, pixel (i, j)
// covering [i, i+1] x [j, j+1] (Cairo's convention, so that GL shapes and Cairo overlays line up).
//
// Every shape is drawn as a tight quad around it (an arc as several, one per sector); its fragment shader
// evaluates the shape's signed distance d (negative inside, in pixels) and takes clamp(0.5 - d, 0, 1) as
// the pixel's coverage:
// the exact area of a pixel cut by a straight edge through its centre, and a smooth edge everywhere else
// (analytic antialiasing, no multisampling). A shape has a fill and an outline: the outline is the band
// -outline_width < d < 0 just inside the edge.
#include <cstdint>
#include <vector>

namespace equibal::render::gl {

struct Point {
    float x = 0.f, y = 0.f;
};

// Straight (not premultiplied) sRGB colour with alpha, components in [0, 1].
struct Rgba {
    float r = 0.f, g = 0.f, b = 0.f, a = 1.f;
};

enum class ShapeKind : std::int32_t {
    disc = 0,      // centre a, radius
    segment = 1,   // from a to b, round caps; `radius` is half the width; dashed when c.y (gap) > 0: c.x on
                   // and c.y off, from a
    arc = 2,       // centre a, radius, half width `b.x`, from angle `angle` sweeping `sweep` [rad], round caps
    triangle = 3,  // vertices a, b, c
    box = 4,       // centre a, half sides (b.x, b.y), rotated by `angle`, corners rounded by `radius`
    quartered_disc = 5,  // the centre-of-mass symbol (plot.hpp's Marker::CentreOfMass): quarters up-right and
                         // down-left and the ring in the fill colour, the other two quarters in the outline colour
};

// The pixel-space box a shape's quad covers (its extent plus a pixel for the antialiased edge).
struct Bounds {
    float x0, y0, x1, y1;
};

struct Shape {
    ShapeKind kind = ShapeKind::disc;
    Point a, b, c;
    float radius = 0.f;
    float angle = 0.f, sweep = 0.f;  // [rad] in the image's frame (y down: positive turns clockwise on screen)
    Rgba fill;
    Rgba outline{0.f, 0.f, 0.f, 0.f};
    float outline_width = 0.f;  // [px]
    // Nothing is drawn outside this box (the shape's quad is cut to it): keeps a panel's shapes in their panel.
    Bounds clip{-1e30f, -1e30f, 1e30f, 1e30f};
};

// Shapes are drawn in order, each over the ones before (premultiplied "over" blending).
using ShapeList = std::vector<Shape>;

Shape disc(Point centre, float radius, Rgba fill, float outline_width = 0.f, Rgba outline = {0, 0, 0, 0});
Shape segment(Point from, Point to, float width, Rgba colour, float dash_on = 0.f, float dash_off = 0.f);
// An arc of a circle as a stroke of `width`, from `start` turning by `sweep` (image frame, y down).
Shape arc(Point centre, float radius, float start, float sweep, float width, Rgba colour);
Shape triangle(Point a, Point b, Point c, Rgba fill, float outline_width = 0.f, Rgba outline = {0, 0, 0, 0});
Shape box(Point centre, float half_length, float half_height, float angle, float corner, Rgba fill,
          float outline_width = 0.f, Rgba outline = {0, 0, 0, 0});
Shape quartered_disc(Point centre, float radius, Rgba colour, Rgba other, float ring_width);

}  // namespace equibal::render::gl
