#include "shape_renderer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "shaders.hpp"

namespace equibal::render::gl {
namespace {

constexpr int kKinds = 6;
constexpr float kPad = 1.0f;  // coverage reaches 0 half a pixel outside the edge: a pixel of room is enough

// The per-piece data the vertex shader reads, eight vec4 (shaders.cpp).
struct Instance {
    float corners01[4];
    float corners23[4];
    float clip[4];
    float ab[4];
    float c_sizes[4];
    float angles[4];
    float fill[4];
    float outline[4];
};
constexpr int kAttributes = 8;
static_assert(sizeof(Instance) == kAttributes * 4 * sizeof(float));

void premultiplied(const Rgba& c, float* out) {
    out[0] = c.r * c.a;
    out[1] = c.g * c.a;
    out[2] = c.b * c.a;
    out[3] = c.a;
}

Instance instance_of(const Shape& s) {
    Instance i{};
    i.clip[0] = s.clip.x0, i.clip[1] = s.clip.y0, i.clip[2] = s.clip.x1, i.clip[3] = s.clip.y1;
    i.ab[0] = s.a.x, i.ab[1] = s.a.y, i.ab[2] = s.b.x, i.ab[3] = s.b.y;
    i.c_sizes[0] = s.c.x, i.c_sizes[1] = s.c.y, i.c_sizes[2] = s.radius, i.c_sizes[3] = s.outline_width;
    i.angles[0] = s.angle, i.angles[1] = s.sweep, i.angles[2] = -1e9f, i.angles[3] = 1e9f;
    premultiplied(s.fill, i.fill);
    premultiplied(s.outline, i.outline);
    return i;
}

// The quad: the rectangle centre + r u + t v for r in [r0, r1], t in [t0, t1] (u, v orthonormal), as a
// strip: (r0, t0), (r1, t0), (r0, t1), (r1, t1).
void set_rectangle(Instance& i, Point centre, float ux, float uy, float r0, float r1, float t0, float t1) {
    const float vx = -uy, vy = ux;
    auto corner = [&](float r, float t, float* out) {
        out[0] = centre.x + r * ux + t * vx;
        out[1] = centre.y + r * uy + t * vy;
    };
    corner(r0, t0, i.corners01);
    corner(r1, t0, i.corners01 + 2);
    corner(r0, t1, i.corners23);
    corner(r1, t1, i.corners23 + 2);
}

// The pieces that draw `s`: one quad for most shapes, one per sector of at most 30 degrees for an arc.
void append_pieces(const Shape& s, std::vector<Instance>& out, std::vector<int>& kinds) {
    Instance i = instance_of(s);
    const int kind = static_cast<int>(s.kind);
    auto push = [&](const Instance& piece) {
        out.push_back(piece);
        kinds.push_back(kind);
    };
    switch (s.kind) {
        case ShapeKind::disc:
        case ShapeKind::quartered_disc: {
            const float r = s.radius + kPad;
            set_rectangle(i, s.a, 1, 0, -r, r, -r, r);
            push(i);
            return;
        }
        case ShapeKind::segment: {
            const float dx = s.b.x - s.a.x, dy = s.b.y - s.a.y, length = std::hypot(dx, dy);
            const float ux = length > 0 ? dx / length : 1.f, uy = length > 0 ? dy / length : 0.f;
            const float w = s.radius + kPad;
            set_rectangle(i, s.a, ux, uy, -w, length + w, -w, w);
            push(i);
            return;
        }
        case ShapeKind::box: {
            const float ux = std::cos(s.angle), uy = std::sin(s.angle);
            set_rectangle(i, s.a, ux, uy, -s.b.x - kPad, s.b.x + kPad, -s.b.y - kPad, s.b.y + kPad);
            i.angles[2] = ux, i.angles[3] = uy;
            push(i);
            return;
        }
        case ShapeKind::triangle: {
            // A rectangle along the longest edge, reaching the opposite vertex.
            const std::array<Point, 3> v = {s.a, s.b, s.c};
            int longest = 0;
            float best = -1;
            for (int k = 0; k < 3; ++k) {
                const Point p = v[static_cast<std::size_t>(k)], q = v[static_cast<std::size_t>((k + 1) % 3)];
                const float l = std::hypot(q.x - p.x, q.y - p.y);
                if (l > best) best = l, longest = k;
            }
            const Point p = v[static_cast<std::size_t>(longest)];
            const Point q = v[static_cast<std::size_t>((longest + 1) % 3)];
            const Point o = v[static_cast<std::size_t>((longest + 2) % 3)];
            const float ux = best > 0 ? (q.x - p.x) / best : 1.f, uy = best > 0 ? (q.y - p.y) / best : 0.f;
            const float r_o = (o.x - p.x) * ux + (o.y - p.y) * uy, t_o = -(o.x - p.x) * uy + (o.y - p.y) * ux;
            set_rectangle(i, p, ux, uy, std::min(0.f, r_o) - kPad, std::max(best, r_o) + kPad, std::min(0.f, t_o) - kPad,
                          std::max(0.f, t_o) + kPad);
            push(i);
            return;
        }
        case ShapeKind::arc: {
            const float span = std::abs(s.sweep);
            if (span <= 0) return;
            const float w = s.b.x, R = s.radius;
            const int n = std::max(1, static_cast<int>(std::ceil(span / (std::numbers::pi_v<float> / 6))));
            const float step = s.sweep / static_cast<float>(n), half = 0.5f * std::abs(step);
            for (int k = 0; k < n; ++k) {
                const float middle = s.angle + (static_cast<float>(k) + 0.5f) * step;
                const float ux = std::cos(middle), uy = std::sin(middle);
                // The sector's annulus piece, and at the arc's ends room for the round cap.
                const bool end = k == 0 || k == n - 1;
                const float r0 = std::min((R - w) * std::cos(half), R * std::cos(half) - w) - kPad;
                const float t = (R + w) * std::sin(half) + (end ? w : 0.f) + kPad;
                set_rectangle(i, s.a, ux, uy, r0, R + w + kPad, -t, t);
                i.angles[2] = k == 0 ? -1e9f : static_cast<float>(k) * std::abs(step);
                i.angles[3] = k == n - 1 ? 1e9f : static_cast<float>(k + 1) * std::abs(step);
                push(i);
            }
            return;
        }
    }
}

}  // namespace

// GL object names are integers, not pointers, so each lives in this owner whose destructor deletes it
// (the unique_ptr habit for C handles, for GLuint).
struct ShapeRenderer::Objects {
    const Functions& gl;
    std::array<GLuint, kKinds> programs{};
    GLuint vertex_array = 0, instances = 0;
    GLuint framebuffer = 0, colour = 0;                            // drawn to (analytic) or resolved to
    GLuint multisampled_framebuffer = 0, multisampled_colour = 0;  // msaa4 only
    GLuint background_framebuffer = 0, background_texture = 0;     // set_background_image
    std::vector<Instance> staging;
    std::vector<int> kinds;

    explicit Objects(const Functions& functions) : gl(functions) {}
    ~Objects() {
        if (background_framebuffer != 0) gl.DeleteFramebuffers(1, &background_framebuffer);
        if (background_texture != 0) gl.DeleteTextures(1, &background_texture);
        if (multisampled_framebuffer != 0) gl.DeleteFramebuffers(1, &multisampled_framebuffer);
        if (multisampled_colour != 0) gl.DeleteRenderbuffers(1, &multisampled_colour);
        if (framebuffer != 0) gl.DeleteFramebuffers(1, &framebuffer);
        if (colour != 0) gl.DeleteRenderbuffers(1, &colour);
        if (instances != 0) gl.DeleteBuffers(1, &instances);
        if (vertex_array != 0) gl.DeleteVertexArrays(1, &vertex_array);
        for (GLuint p : programs)
            if (p != 0) gl.DeleteProgram(p);
    }
};

namespace {

GLuint compile(const Functions& gl, GLenum stage, const std::string& header, const char* source) {
    GLuint shader = gl.CreateShader(stage);
    const char* parts[2] = {header.c_str(), source};
    gl.ShaderSource(shader, 2, parts, nullptr);
    gl.CompileShader(shader);
    GLint ok = GL_FALSE;
    gl.GetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (ok != GL_TRUE) {
        char log[2048] = {};
        gl.GetShaderInfoLog(shader, sizeof log, nullptr, log);
        gl.DeleteShader(shader);
        throw std::runtime_error(std::string("shader does not compile: ") + log);
    }
    return shader;
}

GLuint link(const Functions& gl, int kind, bool hard_edges) {
    const std::string version = "#version 330 core\n";
    const std::string defines = version + "#define KIND " + std::to_string(kind) + "\n#define HARD_EDGES " +
                                (hard_edges ? "1" : "0") + "\n";
    const GLuint vertex = compile(gl, GL_VERTEX_SHADER, version, kShapeVertexShader);
    GLuint fragment = 0;
    try {
        fragment = compile(gl, GL_FRAGMENT_SHADER, defines, kShapeFragmentShader);
    } catch (...) {
        gl.DeleteShader(vertex);
        throw;
    }
    const GLuint program = gl.CreateProgram();
    gl.AttachShader(program, vertex);
    gl.AttachShader(program, fragment);
    gl.LinkProgram(program);
    gl.DeleteShader(vertex);  // flagged: freed with the program
    gl.DeleteShader(fragment);
    GLint linked = GL_FALSE;
    gl.GetProgramiv(program, GL_LINK_STATUS, &linked);
    if (linked != GL_TRUE) {
        char log[2048] = {};
        gl.GetProgramInfoLog(program, sizeof log, nullptr, log);
        gl.DeleteProgram(program);
        throw std::runtime_error(std::string("shaders do not link: ") + log);
    }
    return program;
}

void attach_colour_buffer(const Functions& gl, GLuint& framebuffer, GLuint& renderbuffer, int width, int height,
                          int samples) {
    gl.GenRenderbuffers(1, &renderbuffer);
    gl.BindRenderbuffer(GL_RENDERBUFFER, renderbuffer);
    if (samples > 1)
        gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, width, height);
    else
        gl.RenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
    gl.GenFramebuffers(1, &framebuffer);
    gl.BindFramebuffer(GL_FRAMEBUFFER, framebuffer);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, renderbuffer);
    if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        throw std::runtime_error("the driver cannot make a " + std::to_string(width) + "x" + std::to_string(height) +
                                 (samples > 1 ? " multisampled" : "") + " framebuffer");
}

}  // namespace

ShapeRenderer::ShapeRenderer(const Context& context, int width, int height, Antialiasing antialiasing)
    : gl_(context.gl()), width_(width), height_(height), antialiasing_(antialiasing),
      objects_(std::make_unique<Objects>(context.gl())) {
    if (width < 1 || height < 1) throw std::invalid_argument("the image needs at least one pixel");
    Objects& o = *objects_;
    const bool msaa = antialiasing == Antialiasing::msaa4;
    for (int kind = 0; kind < kKinds; ++kind) {
        o.programs[static_cast<std::size_t>(kind)] = link(gl_, kind, msaa);
        const GLuint program = o.programs[static_cast<std::size_t>(kind)];
        gl_.UseProgram(program);
        gl_.Uniform2f(gl_.GetUniformLocation(program, "image_size"), static_cast<float>(width), static_cast<float>(height));
    }
    gl_.GenVertexArrays(1, &o.vertex_array);
    gl_.BindVertexArray(o.vertex_array);
    gl_.GenBuffers(1, &o.instances);
    gl_.BindBuffer(GL_ARRAY_BUFFER, o.instances);
    for (GLuint attribute = 0; attribute < kAttributes; ++attribute) {
        gl_.EnableVertexAttribArray(attribute);
        gl_.VertexAttribDivisor(attribute, 1);
    }
    attach_colour_buffer(gl_, o.framebuffer, o.colour, width, height, 1);
    if (msaa) attach_colour_buffer(gl_, o.multisampled_framebuffer, o.multisampled_colour, width, height, 4);
}

ShapeRenderer::~ShapeRenderer() = default;

void ShapeRenderer::set_background_image(const std::uint32_t* pixels) {
    Objects& o = *objects_;
    if (o.background_texture == 0) {
        gl_.GenTextures(1, &o.background_texture);
        gl_.GenFramebuffers(1, &o.background_framebuffer);
    }
    gl_.BindTexture(GL_TEXTURE_2D, o.background_texture);
    gl_.PixelStorei(GL_UNPACK_ALIGNMENT, 4);
    // Image row 0 goes to texture row 0, which is window row 0 of the framebuffers: the copy keeps the
    // renderer's row order.
    gl_.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width_, height_, 0, GL_BGRA, GL_UNSIGNED_INT_8_8_8_8_REV, pixels);
    gl_.BindFramebuffer(GL_FRAMEBUFFER, o.background_framebuffer);
    gl_.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, o.background_texture, 0);
    if (gl_.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        throw std::runtime_error("the driver cannot use the background image as a framebuffer");
}

void ShapeRenderer::render(const ShapeList& shapes, Rgba background, std::uint32_t* pixels) {
    Objects& o = *objects_;
    const bool msaa = antialiasing_ == Antialiasing::msaa4;
    const GLuint target = msaa ? o.multisampled_framebuffer : o.framebuffer;
    if (o.background_framebuffer != 0) {
        // Into a multisampled target, each pixel's value goes to all its samples.
        gl_.BindFramebuffer(GL_READ_FRAMEBUFFER, o.background_framebuffer);
        gl_.BindFramebuffer(GL_DRAW_FRAMEBUFFER, target);
        gl_.BlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    }
    gl_.BindFramebuffer(GL_FRAMEBUFFER, target);
    gl_.Viewport(0, 0, width_, height_);
    if (o.background_framebuffer == 0) {
        gl_.ClearColor(background.r, background.g, background.b, 1.0f);
        gl_.Clear(GL_COLOR_BUFFER_BIT);
    }

    o.staging.clear();
    o.kinds.clear();
    for (const Shape& s : shapes) append_pieces(s, o.staging, o.kinds);
    if (!o.staging.empty()) {
        gl_.BindVertexArray(o.vertex_array);
        gl_.BindBuffer(GL_ARRAY_BUFFER, o.instances);
        gl_.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(o.staging.size() * sizeof(Instance)),
                       o.staging.data(), GL_STREAM_DRAW);
        gl_.Enable(GL_BLEND);
        gl_.BlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);  // premultiplied "over"
        for (int plane = 0; plane < 4; ++plane) gl_.Enable(static_cast<GLenum>(GL_CLIP_DISTANCE0 + plane));
        if (msaa) {
            gl_.Enable(GL_SAMPLE_SHADING);  // every sample shaded at its own position: hard edges, 4 levels
            gl_.MinSampleShading(1.0f);
        }
        // Runs of pieces of one kind, in order: each run one instanced draw with that kind's program, so that
        // later shapes still cover earlier ones.
        for (std::size_t first = 0; first < o.staging.size();) {
            std::size_t last = first + 1;
            while (last < o.staging.size() && o.kinds[last] == o.kinds[first]) ++last;
            gl_.UseProgram(o.programs[static_cast<std::size_t>(o.kinds[first])]);
            for (GLuint attribute = 0; attribute < kAttributes; ++attribute)
                gl_.VertexAttribPointer(attribute, 4, GL_FLOAT, GL_FALSE, sizeof(Instance),
                                        reinterpret_cast<const void*>(first * sizeof(Instance) + attribute * 4 * sizeof(float)));
            gl_.DrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, static_cast<GLsizei>(last - first));
            first = last;
        }
        if (msaa) gl_.Disable(GL_SAMPLE_SHADING);
        for (int plane = 0; plane < 4; ++plane) gl_.Disable(static_cast<GLenum>(GL_CLIP_DISTANCE0 + plane));
        gl_.Disable(GL_BLEND);
    }
    if (msaa) {
        gl_.BindFramebuffer(GL_READ_FRAMEBUFFER, o.multisampled_framebuffer);
        gl_.BindFramebuffer(GL_DRAW_FRAMEBUFFER, o.framebuffer);
        gl_.BlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    }
    gl_.BindFramebuffer(GL_FRAMEBUFFER, o.framebuffer);
    gl_.PixelStorei(GL_PACK_ALIGNMENT, 4);
    // BGRA as 8_8_8_8_REV is one native-endian 0xAARRGGBB word per pixel: Cairo's ARGB32, no conversion.
    gl_.ReadPixels(0, 0, width_, height_, GL_BGRA, GL_UNSIGNED_INT_8_8_8_8_REV, pixels);
    const GLenum error = gl_.GetError();
    if (error != GL_NO_ERROR) throw std::runtime_error("OpenGL error " + std::to_string(error) + " while drawing");
}

}  // namespace equibal::render::gl
