#pragma once
// The OpenGL entry points the renderer calls, loaded through the backend's get-proc-address
// (eglGetProcAddress or OSMesaGetProcAddress) rather than linked: the binary links neither libGL nor
// libOpenGL, and each backend's pointers reach its own driver. <GL/glcorearb.h> gives the types only
// (GL_GLEXT_PROTOTYPES stays undefined).
#include <functional>

#include <GL/glcorearb.h>

namespace equibal::render::gl {

// One line per entry point: its pointer type and its name without the "gl" prefix.
#define EQUIBAL_GL_FUNCTIONS(X)                                            \
    X(PFNGLGETSTRINGPROC, GetString)                                       \
    X(PFNGLGETINTEGERVPROC, GetIntegerv)                                   \
    X(PFNGLGETERRORPROC, GetError)                                         \
    X(PFNGLVIEWPORTPROC, Viewport)                                         \
    X(PFNGLCLEARCOLORPROC, ClearColor)                                     \
    X(PFNGLCLEARPROC, Clear)                                               \
    X(PFNGLENABLEPROC, Enable)                                             \
    X(PFNGLDISABLEPROC, Disable)                                           \
    X(PFNGLBLENDFUNCPROC, BlendFunc)                                       \
    X(PFNGLMINSAMPLESHADINGPROC, MinSampleShading)                         \
    X(PFNGLPIXELSTOREIPROC, PixelStorei)                                   \
    X(PFNGLREADPIXELSPROC, ReadPixels)                                     \
    X(PFNGLFINISHPROC, Finish)                                             \
    X(PFNGLCREATESHADERPROC, CreateShader)                                 \
    X(PFNGLSHADERSOURCEPROC, ShaderSource)                                 \
    X(PFNGLCOMPILESHADERPROC, CompileShader)                               \
    X(PFNGLGETSHADERIVPROC, GetShaderiv)                                   \
    X(PFNGLGETSHADERINFOLOGPROC, GetShaderInfoLog)                         \
    X(PFNGLDELETESHADERPROC, DeleteShader)                                 \
    X(PFNGLCREATEPROGRAMPROC, CreateProgram)                               \
    X(PFNGLATTACHSHADERPROC, AttachShader)                                 \
    X(PFNGLLINKPROGRAMPROC, LinkProgram)                                   \
    X(PFNGLGETPROGRAMIVPROC, GetProgramiv)                                 \
    X(PFNGLGETPROGRAMINFOLOGPROC, GetProgramInfoLog)                       \
    X(PFNGLDELETEPROGRAMPROC, DeleteProgram)                               \
    X(PFNGLUSEPROGRAMPROC, UseProgram)                                     \
    X(PFNGLGETUNIFORMLOCATIONPROC, GetUniformLocation)                     \
    X(PFNGLUNIFORM2FPROC, Uniform2f)                                       \
    X(PFNGLUNIFORM1IPROC, Uniform1i)                                       \
    X(PFNGLGENVERTEXARRAYSPROC, GenVertexArrays)                           \
    X(PFNGLBINDVERTEXARRAYPROC, BindVertexArray)                           \
    X(PFNGLDELETEVERTEXARRAYSPROC, DeleteVertexArrays)                     \
    X(PFNGLGENBUFFERSPROC, GenBuffers)                                     \
    X(PFNGLBINDBUFFERPROC, BindBuffer)                                     \
    X(PFNGLBUFFERDATAPROC, BufferData)                                     \
    X(PFNGLDELETEBUFFERSPROC, DeleteBuffers)                               \
    X(PFNGLVERTEXATTRIBPOINTERPROC, VertexAttribPointer)                   \
    X(PFNGLENABLEVERTEXATTRIBARRAYPROC, EnableVertexAttribArray)           \
    X(PFNGLVERTEXATTRIBDIVISORPROC, VertexAttribDivisor)                   \
    X(PFNGLDRAWARRAYSINSTANCEDPROC, DrawArraysInstanced)                   \
    X(PFNGLGENFRAMEBUFFERSPROC, GenFramebuffers)                           \
    X(PFNGLBINDFRAMEBUFFERPROC, BindFramebuffer)                           \
    X(PFNGLFRAMEBUFFERRENDERBUFFERPROC, FramebufferRenderbuffer)           \
    X(PFNGLCHECKFRAMEBUFFERSTATUSPROC, CheckFramebufferStatus)             \
    X(PFNGLDELETEFRAMEBUFFERSPROC, DeleteFramebuffers)                     \
    X(PFNGLGENRENDERBUFFERSPROC, GenRenderbuffers)                         \
    X(PFNGLBINDRENDERBUFFERPROC, BindRenderbuffer)                         \
    X(PFNGLRENDERBUFFERSTORAGEPROC, RenderbufferStorage)                   \
    X(PFNGLRENDERBUFFERSTORAGEMULTISAMPLEPROC, RenderbufferStorageMultisample) \
    X(PFNGLDELETERENDERBUFFERSPROC, DeleteRenderbuffers)                   \
    X(PFNGLBLITFRAMEBUFFERPROC, BlitFramebuffer)                           \
    X(PFNGLGENTEXTURESPROC, GenTextures)                                   \
    X(PFNGLBINDTEXTUREPROC, BindTexture)                                   \
    X(PFNGLTEXIMAGE2DPROC, TexImage2D)                                     \
    X(PFNGLDELETETEXTURESPROC, DeleteTextures)                             \
    X(PFNGLFRAMEBUFFERTEXTURE2DPROC, FramebufferTexture2D)

struct Functions {
#define EQUIBAL_GL_MEMBER(type, name) type name = nullptr;
    EQUIBAL_GL_FUNCTIONS(EQUIBAL_GL_MEMBER)
#undef EQUIBAL_GL_MEMBER
};

// Loads every entry point; throws std::runtime_error naming the first one the backend does not give.
Functions load_functions(const std::function<void*(const char*)>& get_proc_address);

}  // namespace equibal::render::gl
