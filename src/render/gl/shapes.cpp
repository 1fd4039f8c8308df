#include "shapes.hpp"

#include <algorithm>
#include <cmath>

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

Bounds bounds(const Shape& s) {
    constexpr float kEdge = 1.5f;  // the antialiased edge reaches half a pixel out; one more for safety
    auto around = [&](std::initializer_list<Point> points, float grow) {
        Bounds b{points.begin()->x, points.begin()->y, points.begin()->x, points.begin()->y};
        for (const Point& p : points) {
            b.x0 = std::min(b.x0, p.x);
            b.y0 = std::min(b.y0, p.y);
            b.x1 = std::max(b.x1, p.x);
            b.y1 = std::max(b.y1, p.y);
        }
        return Bounds{b.x0 - grow - kEdge, b.y0 - grow - kEdge, b.x1 + grow + kEdge, b.y1 + grow + kEdge};
    };
    switch (s.kind) {
        case ShapeKind::disc:
        case ShapeKind::quartered_disc: return around({s.a}, s.radius);
        case ShapeKind::segment: return around({s.a, s.b}, s.radius);
        case ShapeKind::arc: return around({s.a}, s.radius + s.b.x);
        case ShapeKind::triangle: return around({s.a, s.b, s.c}, 0.f);
        case ShapeKind::box: return around({s.a}, std::hypot(s.b.x, s.b.y));
    }
    return around({s.a}, s.radius);
}

}  // namespace equibal::render::gl
