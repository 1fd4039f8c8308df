#include "shaders.hpp"

namespace equibal::render::gl {

// One quad per shape piece (instanced, 4 vertices as a strip), its corners given per instance: a tight
// oriented box around the piece, so that few fragments fall outside the shape. The clip box becomes four
// clip distances: the rasteriser cuts the quad to the shape's panel. The projection puts image row 0 (the
// top) at window row 0: glReadPixels returns window rows bottom-up, so the image comes back top row first,
// as PNG, Cairo and the video encoders want it, without a flip.
const char* const kShapeVertexShader = R"glsl(
layout(location = 0) in vec4 in_corners01;  // corner 0 and 1 [px]
layout(location = 1) in vec4 in_corners23;  // corner 2 and 3 [px]
layout(location = 2) in vec4 in_clip;       // x0, y0, x1, y1 [px]
layout(location = 3) in vec4 in_ab;         // a.x, a.y, b.x, b.y
layout(location = 4) in vec4 in_c_sizes;    // c.x, c.y, radius, outline width
layout(location = 5) in vec4 in_angles;     // angle, sweep, owned from, owned to
layout(location = 6) in vec4 in_fill;       // premultiplied
layout(location = 7) in vec4 in_outline;    // premultiplied
uniform vec2 image_size;                    // [px]
out vec2 pixel;
flat out vec4 ab;
flat out vec4 c_sizes;
flat out vec4 angles;
flat out vec4 fill;
flat out vec4 outline;
out float gl_ClipDistance[4];
void main() {
    vec2 corner = gl_VertexID == 0 ? in_corners01.xy
                : gl_VertexID == 1 ? in_corners01.zw
                : gl_VertexID == 2 ? in_corners23.xy : in_corners23.zw;
    pixel = corner;
    ab = in_ab;
    c_sizes = in_c_sizes;
    angles = in_angles;
    fill = in_fill;
    outline = in_outline;
    gl_ClipDistance[0] = corner.x - in_clip.x;
    gl_ClipDistance[1] = in_clip.z - corner.x;
    gl_ClipDistance[2] = corner.y - in_clip.y;
    gl_ClipDistance[3] = in_clip.w - corner.y;
    gl_Position = vec4(2.0 * corner / image_size - 1.0, 0.0, 1.0);
}
)glsl";

// Signed distances in pixels (negative inside). The coverage of a pixel by a shape is clamp(0.5 - d, 0, 1):
// for an edge that is straight at the pixel's scale, the fraction of the pixel (a unit box filter) on the
// inside, within a few percent for any edge direction. HARD_EDGES gives plain inside/outside instead, for
// the 4x MSAA comparison (there each sample is shaded at its own position).
//
// The source is compiled once per shape kind (KIND defined before it): a program runs only its own
// distance function. A shader that branched on the kind would run every branch on llvmpipe, which executes
// both sides of a branch under a mask.
const char* const kShapeFragmentShader = R"glsl(
in vec2 pixel;
flat in vec4 ab;
flat in vec4 c_sizes;
flat in vec4 angles;
flat in vec4 fill;
flat in vec4 outline;
out vec4 colour;

const float kTwoPi = 6.28318530717958647692;

float coverage(float d) {
#if HARD_EDGES
    return d < 0.0 ? 1.0 : 0.0;
#else
    return clamp(0.5 - d, 0.0, 1.0);
#endif
}

float cross2(vec2 u, vec2 v) { return u.x * v.y - u.y * v.x; }

float segment_distance(vec2 p, vec2 a, vec2 b) {
    vec2 ab = b - a;
    float length2 = dot(ab, ab);
    float h = length2 > 0.0 ? clamp(dot(p - a, ab) / length2, 0.0, 1.0) : 0.0;
    return length(p - a - h * ab);
}

void main() {
    vec2 a = ab.xy, b = ab.zw, c = c_sizes.xy;
    float radius = c_sizes.z, outline_width = c_sizes.w;
    vec4 inner = fill;
    vec4 ring = outline;
    float d;
#if KIND == 0 || KIND == 5
    d = length(pixel - a) - radius;
#if KIND == 5
    // The centre-of-mass symbol: quarters up-right and down-left on the page (x y < 0 with y down) in the
    // fill colour, the other two in the outline colour, the ring in the fill colour.
    vec2 q = pixel - a;
    float s = min(abs(q.x), abs(q.y)) * (q.x * q.y <= 0.0 ? 1.0 : -1.0);
    inner = mix(outline, fill, coverage(-s));
    ring = fill;
#endif
#elif KIND == 1
    // A segment stroked with half width `radius`, dashed from a when c.y > 0 (c.x on, c.y off), round ends.
    // The nearest dash is the one the point projects into or a neighbour.
    if (c.y <= 0.0) {
        d = segment_distance(pixel, a, b) - radius;
    } else {
        vec2 ab_ = b - a;
        float len = length(ab_);
        vec2 u = len > 0.0 ? ab_ / len : vec2(1.0, 0.0);
        float along = dot(pixel - a, u), across = dot(pixel - a, vec2(-u.y, u.x));
        float period = c.x + c.y;
        float k = floor(along / period);
        float best = 1.0e9;
        for (int i = -1; i <= 1; ++i) {
            float start = max((k + float(i)) * period, 0.0), end = min((k + float(i)) * period + c.x, len);
            if (end >= start) best = min(best, length(vec2(along - clamp(along, start, end), across)));
        }
        d = best - radius;
    }
#elif KIND == 2
    // A circular arc of radius R from `start` sweeping `sweep`, stroked with half width b.x and round caps.
    // Within the arc's span the nearest point is on the circle; outside it, one of the two ends. The arc
    // comes in pieces: this one draws only the pixels whose angle (from the start, in the sweep's
    // direction, the gap beyond the ends split between them) lies in [angles.z, angles.w).
    vec2 q = pixel - a;
    float start = angles.x, sweep = angles.y;
    float direction = sweep < 0.0 ? -1.0 : 1.0;
    float span = abs(sweep);
    float theta = mod(direction * (atan(q.y, q.x) - start), kTwoPi);
    if (theta > span + 0.5 * (kTwoPi - span)) theta -= kTwoPi;
    if (theta < angles.z || theta >= angles.w) discard;
    if (theta >= 0.0 && theta <= span) {
        d = abs(length(q) - radius) - b.x;
    } else {
        vec2 end0 = radius * vec2(cos(start), sin(start));
        vec2 end1 = radius * vec2(cos(start + sweep), sin(start + sweep));
        d = min(length(q - end0), length(q - end1)) - b.x;
    }
#elif KIND == 3
    float e = min(segment_distance(pixel, a, b), min(segment_distance(pixel, b, c), segment_distance(pixel, c, a)));
    float e0 = cross2(b - a, pixel - a), e1 = cross2(c - b, pixel - b), e2 = cross2(a - c, pixel - c);
    bool inside = (e0 >= 0.0 && e1 >= 0.0 && e2 >= 0.0) || (e0 <= 0.0 && e1 <= 0.0 && e2 <= 0.0);
    d = inside ? -e : e;
#else
    // A rectangle of half sides b turned by angles.x (its cosine and sine in angles.z, angles.w), its corners
    // rounded by `radius`.
    vec2 q = pixel - a;
    float cs = angles.z, sn = angles.w;
    vec2 local = vec2(cs * q.x + sn * q.y, -sn * q.x + cs * q.y);
    vec2 e = abs(local) - (b - vec2(radius));
    d = length(max(e, 0.0)) + min(max(e.x, e.y), 0.0) - radius;
#endif
    vec4 shade = outline_width > 0.0 ? mix(ring, inner, coverage(d + outline_width)) : inner;
    colour = shade * coverage(d);
}
)glsl";

}  // namespace equibal::render::gl
