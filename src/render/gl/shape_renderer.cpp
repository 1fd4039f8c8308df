#include "shape_renderer.hpp"

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "shaders.hpp"

namespace equibal::render::gl {
namespace {

// The per-shape data the vertex shader reads, six vec4 (shaders.cpp).
struct Instance {
    float bounds[4];
    float ab[4];
    float c_sizes[4];
    float kind_angles[4];
    float fill[4];
    float outline[4];
};
static_assert(sizeof(Instance) == 24 * sizeof(float));

void premultiplied(const Rgba& c, float* out) {
    out[0] = c.r * c.a;
    out[1] = c.g * c.a;
    out[2] = c.b * c.a;
    out[3] = c.a;
}

Instance instance(const Shape& s) {
    const Bounds b = bounds(s);
    Instance i{};
    i.bounds[0] = b.x0, i.bounds[1] = b.y0, i.bounds[2] = b.x1, i.bounds[3] = b.y1;
    i.ab[0] = s.a.x, i.ab[1] = s.a.y, i.ab[2] = s.b.x, i.ab[3] = s.b.y;
    i.c_sizes[0] = s.c.x, i.c_sizes[1] = s.c.y, i.c_sizes[2] = s.radius, i.c_sizes[3] = s.outline_width;
    i.kind_angles[0] = static_cast<float>(s.kind), i.kind_angles[1] = s.angle, i.kind_angles[2] = s.sweep;
    premultiplied(s.fill, i.fill);
    premultiplied(s.outline, i.outline);
    return i;
}

}  // namespace

// GL object names are integers, not pointers, so each lives in a small owner whose destructor deletes it
// (the unique_ptr habit for C handles, for GLuint).
struct ShapeRenderer::Objects {
    const Functions& gl;
    GLuint program = 0, vertex_array = 0, instances = 0;
    GLuint framebuffer = 0, colour = 0;                   // single-sampled: drawn to (analytic) or resolved to
    GLuint multisampled_framebuffer = 0, multisampled_colour = 0;  // msaa4 only
    GLint image_size = -1, hard_edges = -1;
    std::vector<Instance> staging;

    explicit Objects(const Functions& functions) : gl(functions) {}
    ~Objects() {
        if (multisampled_framebuffer != 0) gl.DeleteFramebuffers(1, &multisampled_framebuffer);
        if (multisampled_colour != 0) gl.DeleteRenderbuffers(1, &multisampled_colour);
        if (framebuffer != 0) gl.DeleteFramebuffers(1, &framebuffer);
        if (colour != 0) gl.DeleteRenderbuffers(1, &colour);
        if (instances != 0) gl.DeleteBuffers(1, &instances);
        if (vertex_array != 0) gl.DeleteVertexArrays(1, &vertex_array);
        if (program != 0) gl.DeleteProgram(program);
    }
};

namespace {

GLuint compile(const Functions& gl, GLenum stage, const char* source) {
    GLuint shader = gl.CreateShader(stage);
    gl.ShaderSource(shader, 1, &source, nullptr);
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
    const GLuint vertex = compile(gl_, GL_VERTEX_SHADER, kShapeVertexShader);
    GLuint fragment = 0;
    try {
        fragment = compile(gl_, GL_FRAGMENT_SHADER, kShapeFragmentShader);
    } catch (...) {
        gl_.DeleteShader(vertex);
        throw;
    }
    o.program = gl_.CreateProgram();
    gl_.AttachShader(o.program, vertex);
    gl_.AttachShader(o.program, fragment);
    gl_.LinkProgram(o.program);
    gl_.DeleteShader(vertex);  // flagged: freed with the program
    gl_.DeleteShader(fragment);
    GLint linked = GL_FALSE;
    gl_.GetProgramiv(o.program, GL_LINK_STATUS, &linked);
    if (linked != GL_TRUE) {
        char log[2048] = {};
        gl_.GetProgramInfoLog(o.program, sizeof log, nullptr, log);
        throw std::runtime_error(std::string("shaders do not link: ") + log);
    }
    o.image_size = gl_.GetUniformLocation(o.program, "image_size");
    o.hard_edges = gl_.GetUniformLocation(o.program, "hard_edges");

    gl_.GenVertexArrays(1, &o.vertex_array);
    gl_.BindVertexArray(o.vertex_array);
    gl_.GenBuffers(1, &o.instances);
    gl_.BindBuffer(GL_ARRAY_BUFFER, o.instances);
    for (GLuint attribute = 0; attribute < 6; ++attribute) {
        gl_.EnableVertexAttribArray(attribute);
        gl_.VertexAttribPointer(attribute, 4, GL_FLOAT, GL_FALSE, sizeof(Instance),
                                reinterpret_cast<const void*>(attribute * 4 * sizeof(float)));
        gl_.VertexAttribDivisor(attribute, 1);
    }

    attach_colour_buffer(gl_, o.framebuffer, o.colour, width, height, 1);
    if (antialiasing == Antialiasing::msaa4)
        attach_colour_buffer(gl_, o.multisampled_framebuffer, o.multisampled_colour, width, height, 4);
}

ShapeRenderer::~ShapeRenderer() = default;

void ShapeRenderer::render(const ShapeList& shapes, Rgba background, std::uint32_t* pixels) {
    Objects& o = *objects_;
    const bool msaa = antialiasing_ == Antialiasing::msaa4;
    gl_.BindFramebuffer(GL_FRAMEBUFFER, msaa ? o.multisampled_framebuffer : o.framebuffer);
    gl_.Viewport(0, 0, width_, height_);
    gl_.ClearColor(background.r, background.g, background.b, 1.0f);
    gl_.Clear(GL_COLOR_BUFFER_BIT);

    o.staging.clear();
    o.staging.reserve(shapes.size());
    for (const Shape& s : shapes) o.staging.push_back(instance(s));
    if (!o.staging.empty()) {
        gl_.UseProgram(o.program);
        gl_.Uniform2f(o.image_size, static_cast<float>(width_), static_cast<float>(height_));
        gl_.Uniform1i(o.hard_edges, msaa ? 1 : 0);
        gl_.BindVertexArray(o.vertex_array);
        gl_.BindBuffer(GL_ARRAY_BUFFER, o.instances);
        gl_.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(o.staging.size() * sizeof(Instance)),
                       o.staging.data(), GL_STREAM_DRAW);
        gl_.Enable(GL_BLEND);
        gl_.BlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);  // premultiplied "over"
        if (msaa) {
            gl_.Enable(GL_SAMPLE_SHADING);  // every sample shaded at its own position: hard edges, 4 levels
            gl_.MinSampleShading(1.0f);
        }
        gl_.DrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, static_cast<GLsizei>(o.staging.size()));
        if (msaa) gl_.Disable(GL_SAMPLE_SHADING);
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
