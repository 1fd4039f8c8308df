#include "shapes.hpp"

namespace equibal::render::gl {

Shape disc(Point centre, float radius, Rgba fill, float outline_width, Rgba outline) {
    Shape s;
    s.kind = ShapeKind::disc;
    s.a = centre;
    s.radius = radius;
    s.fill = fill;
    s.outline = outline;
    s.outline_width = outline_width;
    return s;
}

Shape segment(Point from, Point to, float width, Rgba colour, float dash_on, float dash_off) {
    Shape s;
    s.kind = ShapeKind::segment;
    s.a = from;
    s.b = to;
    s.c = {dash_on, dash_off};
    s.radius = 0.5f * width;
    s.fill = colour;
    return s;
}

Shape arc(Point centre, float radius, float start, float sweep, float width, Rgba colour) {
    Shape s;
    s.kind = ShapeKind::arc;
    s.a = centre;
    s.radius = radius;
    s.b = {0.5f * width, 0.f};
    s.angle = start;
    s.sweep = sweep;
    s.fill = colour;
    return s;
}

Shape triangle(Point a, Point b, Point c, Rgba fill, float outline_width, Rgba outline) {
    Shape s;
    s.kind = ShapeKind::triangle;
    s.a = a;
    s.b = b;
    s.c = c;
    s.fill = fill;
    s.outline = outline;
    s.outline_width = outline_width;
    return s;
}

Shape box(Point centre, float half_length, float half_height, float angle, float corner, Rgba fill,
          float outline_width, Rgba outline) {
    Shape s;
    s.kind = ShapeKind::box;
    s.a = centre;
    s.b = {half_length, half_height};
    s.angle = angle;
    s.radius = corner;
    s.fill = fill;
    s.outline = outline;
    s.outline_width = outline_width;
    return s;
}

Shape quartered_disc(Point centre, float radius, Rgba colour, Rgba other, float ring_width) {
    Shape s = disc(centre, radius, colour, ring_width, other);
    s.kind = ShapeKind::quartered_disc;
    return s;
}

}  // namespace equibal::render::gl
