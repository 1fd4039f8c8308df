#include "shaders.hpp"

namespace equibal::render::gl {

// One quad per shape (instanced, 4 vertices as a strip), its corners from gl_VertexID. The projection puts
// image row 0 (the top) at window row 0: glReadPixels returns window rows bottom-up, so the image comes
// back top row first, as PNG, Cairo and the video encoders want it, without a flip.
const char* const kShapeVertexShader = R"glsl(
#version 330 core
layout(location = 0) in vec4 in_bounds;    // x0, y0, x1, y1 [px]
layout(location = 1) in vec4 in_ab;        // a.x, a.y, b.x, b.y
layout(location = 2) in vec4 in_c_sizes;   // c.x, c.y, radius, outline width
layout(location = 3) in vec4 in_kind_angles;  // kind, angle, sweep, unused
layout(location = 4) in vec4 in_fill;      // premultiplied
layout(location = 5) in vec4 in_outline;   // premultiplied
uniform vec2 image_size;                   // [px]
out vec2 pixel;
flat out vec4 ab;
flat out vec4 c_sizes;
flat out vec4 kind_angles;
flat out vec4 fill;
flat out vec4 outline;
void main() {
    vec2 corner = vec2((gl_VertexID & 1) == 0 ? in_bounds.x : in_bounds.z,
                       (gl_VertexID & 2) == 0 ? in_bounds.y : in_bounds.w);
    pixel = corner;
    ab = in_ab;
    c_sizes = in_c_sizes;
    kind_angles = in_kind_angles;
    fill = in_fill;
    outline = in_outline;
    gl_Position = vec4(2.0 * corner / image_size - 1.0, 0.0, 1.0);
}
)glsl";

// Signed distances in pixels (negative inside). The coverage of a pixel by a shape is clamp(0.5 - d, 0, 1):
// for an edge that is straight at the pixel's scale, the fraction of the pixel (a unit box filter) on the
// inside, within a few percent for any edge direction. hard_edges = 1 gives plain inside/outside instead,
// for the 4x MSAA comparison (there each sample is shaded at its own position).
const char* const kShapeFragmentShader = R"glsl(
#version 330 core
in vec2 pixel;
flat in vec4 ab;
flat in vec4 c_sizes;
flat in vec4 kind_angles;
flat in vec4 fill;
flat in vec4 outline;
uniform int hard_edges;
out vec4 colour;

const float kTwoPi = 6.28318530717958647692;

float cross2(vec2 u, vec2 v) { return u.x * v.y - u.y * v.x; }

float segment_distance(vec2 p, vec2 a, vec2 b) {
    vec2 ab = b - a;
    float length2 = dot(ab, ab);
    float h = length2 > 0.0 ? clamp(dot(p - a, ab) / length2, 0.0, 1.0) : 0.0;
    return length(p - a - h * ab);
}

// A segment stroked with half width w, dashed from a: `on` pixels drawn, `off` left out, round ends (off = 0:
// solid). The nearest dash is the one the point projects into or a neighbour.
float dashed_segment_distance(vec2 p, vec2 a, vec2 b, float w, float on, float off) {
    if (off <= 0.0) return segment_distance(p, a, b) - w;
    vec2 ab = b - a;
    float len = length(ab);
    if (len <= 0.0) return length(p - a) - w;
    vec2 u = ab / len;
    float along = dot(p - a, u), across = dot(p - a, vec2(-u.y, u.x));
    float period = on + off;
    float k = floor(along / period);
    float best = 1.0e9;
    for (int i = -1; i <= 1; ++i) {
        float start = max((k + float(i)) * period, 0.0), end = min((k + float(i)) * period + on, len);
        if (end < start) continue;
        best = min(best, length(vec2(along - clamp(along, start, end), across)));
    }
    return best - w;
}

float triangle_distance(vec2 p, vec2 a, vec2 b, vec2 c) {
    float d = min(segment_distance(p, a, b), min(segment_distance(p, b, c), segment_distance(p, c, a)));
    float e0 = cross2(b - a, p - a), e1 = cross2(c - b, p - b), e2 = cross2(a - c, p - c);
    bool inside = (e0 >= 0.0 && e1 >= 0.0 && e2 >= 0.0) || (e0 <= 0.0 && e1 <= 0.0 && e2 <= 0.0);
    return inside ? -d : d;
}

// A rectangle of half sides h turned by `angle`, its corners rounded by r.
float box_distance(vec2 p, vec2 centre, vec2 h, float angle, float r) {
    vec2 q = p - centre;
    float cs = cos(angle), sn = sin(angle);
    vec2 local = vec2(cs * q.x + sn * q.y, -sn * q.x + cs * q.y);
    vec2 e = abs(local) - (h - vec2(r));
    return length(max(e, 0.0)) + min(max(e.x, e.y), 0.0) - r;
}

// A circular arc of radius R from `start` sweeping `sweep`, stroked with half width w and round caps.
// Within the arc's angular span the nearest point is on the circle; outside it, one of the two ends.
float arc_distance(vec2 p, vec2 centre, float R, float w, float start, float sweep) {
    vec2 q = p - centre;
    float direction = sweep < 0.0 ? -1.0 : 1.0;
    float theta = mod(direction * (atan(q.y, q.x) - start), kTwoPi);
    if (theta <= abs(sweep)) return abs(length(q) - R) - w;
    vec2 end0 = R * vec2(cos(start), sin(start));
    vec2 end1 = R * vec2(cos(start + sweep), sin(start + sweep));
    return min(length(q - end0), length(q - end1)) - w;
}

float coverage(float d) { return hard_edges == 1 ? (d < 0.0 ? 1.0 : 0.0) : clamp(0.5 - d, 0.0, 1.0); }

void main() {
    int kind = int(kind_angles.x + 0.5);
    vec2 a = ab.xy, b = ab.zw, c = c_sizes.xy;
    float radius = c_sizes.z, outline_width = c_sizes.w;
    float d;
    vec4 inner = fill;
    if (kind == 0 || kind == 5) {
        d = length(pixel - a) - radius;
        if (kind == 5) {
            // The centre-of-mass symbol: quarters up-right and down-left on the page (x y < 0 with y down)
            // in the fill colour, the other two in the outline colour, the ring in the fill colour.
            vec2 q = pixel - a;
            float s = min(abs(q.x), abs(q.y)) * (q.x * q.y <= 0.0 ? 1.0 : -1.0);
            inner = mix(outline, fill, coverage(-s));
        }
    } else if (kind == 1) {
        d = dashed_segment_distance(pixel, a, b, radius, c.x, c.y);
    } else if (kind == 2) {
        d = arc_distance(pixel, a, radius, b.x, kind_angles.y, kind_angles.z);
    } else if (kind == 3) {
        d = triangle_distance(pixel, a, b, c);
    } else {
        d = box_distance(pixel, a, b, kind_angles.y, radius);
    }
    vec4 ring = kind == 5 ? fill : outline;
    vec4 shade = outline_width > 0.0 ? mix(ring, inner, coverage(d + outline_width)) : inner;
    colour = shade * coverage(d);
}
)glsl";

}  // namespace equibal::render::gl
