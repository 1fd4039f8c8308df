// The EGL backend: a surfaceless display (EGL_MESA_platform_surfaceless), so no X server and no window;
// plain eglGetDisplay(EGL_DEFAULT_DISPLAY) would try X11 and fail. libEGL (glvnd's or Mesa's) is opened at
// run time; without a driver (libgl1-mesa-dri holds llvmpipe) eglInitialize fails and we say so.
#include "context.hpp"

#if __has_include(<EGL/egl.h>) && __has_include(<EGL/eglext.h>)
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdlib>
#include <cstring>

#include <fmt/format.h>

#include "dynamic_library.hpp"

namespace equibal::render::gl {
namespace {

// The EGL 1.4 entry points we call, from the library itself (they are its exports).
struct EglApi {
    PFNEGLGETPROCADDRESSPROC GetProcAddress;
    PFNEGLQUERYSTRINGPROC QueryString;
    PFNEGLINITIALIZEPROC Initialize;
    PFNEGLTERMINATEPROC Terminate;
    PFNEGLBINDAPIPROC BindAPI;
    PFNEGLCHOOSECONFIGPROC ChooseConfig;
    PFNEGLCREATECONTEXTPROC CreateContext;
    PFNEGLDESTROYCONTEXTPROC DestroyContext;
    PFNEGLMAKECURRENTPROC MakeCurrent;
    PFNEGLGETERRORPROC GetError;

    explicit EglApi(const DynamicLibrary& lib)
        : GetProcAddress(lib.require<PFNEGLGETPROCADDRESSPROC>("eglGetProcAddress")),
          QueryString(lib.require<PFNEGLQUERYSTRINGPROC>("eglQueryString")),
          Initialize(lib.require<PFNEGLINITIALIZEPROC>("eglInitialize")),
          Terminate(lib.require<PFNEGLTERMINATEPROC>("eglTerminate")),
          BindAPI(lib.require<PFNEGLBINDAPIPROC>("eglBindAPI")),
          ChooseConfig(lib.require<PFNEGLCHOOSECONFIGPROC>("eglChooseConfig")),
          CreateContext(lib.require<PFNEGLCREATECONTEXTPROC>("eglCreateContext")),
          DestroyContext(lib.require<PFNEGLDESTROYCONTEXTPROC>("eglDestroyContext")),
          MakeCurrent(lib.require<PFNEGLMAKECURRENTPROC>("eglMakeCurrent")),
          GetError(lib.require<PFNEGLGETERRORPROC>("eglGetError")) {}
};

std::string error_name(EGLint code) {
    switch (code) {
        case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
        case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
        case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
        case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
        case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
        case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
        case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
        case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
        case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
        default: return fmt::format("EGL error 0x{:04X}", code);
    }
}

bool has_extension(const char* list, const char* name) {
    if (list == nullptr) return false;
    const std::size_t n = std::strlen(name);
    for (const char* p = std::strstr(list, name); p != nullptr; p = std::strstr(p + 1, name))
        if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
    return false;
}

class EglContext final : public Context {
public:
    explicit EglContext(const std::string& library_name) : library_(quiet_open(library_name)), egl_(library_) {
        const char* client_extensions = egl_.QueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
        if (!has_extension(client_extensions, "EGL_EXT_platform_base") ||
            !has_extension(client_extensions, "EGL_MESA_platform_surfaceless"))
            fail(library_name + " offers no surfaceless platform (EGL_MESA_platform_surfaceless)");
        auto get_platform_display =
            reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(egl_.GetProcAddress("eglGetPlatformDisplayEXT"));
        if (get_platform_display == nullptr) fail(library_name + " has no eglGetPlatformDisplayEXT");

        EGLDisplay display = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
        if (display == EGL_NO_DISPLAY) fail("no surfaceless display (" + error_name(egl_.GetError()) + ")");
        EGLint major = 0, minor = 0;
        if (egl_.Initialize(display, &major, &minor) != EGL_TRUE)
            fail("eglInitialize failed (" + error_name(egl_.GetError()) +
                 "): no driver; llvmpipe comes with libgl1-mesa-dri");
        display_ = Display(display, Terminator{egl_.Terminate});

        if (egl_.BindAPI(EGL_OPENGL_API) != EGL_TRUE) fail("the driver offers no desktop OpenGL");
        // The renderer draws into its own framebuffer object: any config that can make a context will do.
        const EGLint config_attributes[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                                            EGL_NONE};
        EGLConfig config = nullptr;
        EGLint configs = 0;
        if (egl_.ChooseConfig(display, config_attributes, &config, 1, &configs) != EGL_TRUE || configs < 1)
            fail("no OpenGL config (" + error_name(egl_.GetError()) + ")");
        const EGLint context_attributes[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                                             EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                             EGL_NONE};
        EGLContext context = egl_.CreateContext(display, config, EGL_NO_CONTEXT, context_attributes);
        if (context == EGL_NO_CONTEXT) fail("no OpenGL 3.3 core context (" + error_name(egl_.GetError()) + ")");
        context_ = Handle(context, Destroyer{egl_.DestroyContext, egl_.MakeCurrent, display});
        // EGL_KHR_surfaceless_context: current without any surface.
        if (egl_.MakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context) != EGL_TRUE)
            fail("cannot make the context current without a surface (" + error_name(egl_.GetError()) + ")");

        const PFNEGLGETPROCADDRESSPROC get_proc = egl_.GetProcAddress;
        finish_setup([get_proc](const char* name) { return reinterpret_cast<void*>(get_proc(name)); },
                     fmt::format("EGL {}.{} surfaceless", major, minor));
    }

    Backend backend() const override { return Backend::egl; }

private:
    [[noreturn]] static void fail(const std::string& reason) { throw ContextError("EGL: " + reason); }

    // Mesa's EGL prints its own warnings (a driver it cannot load) on stderr unless EGL_LOG_LEVEL says
    // otherwise (set_mesa_environment).
    static DynamicLibrary quiet_open(const std::string& name) {
        set_mesa_environment();
        try {
            return DynamicLibrary(name);
        } catch (const std::exception& e) {
            fail(e.what());
        }
    }

    struct Terminator {
        PFNEGLTERMINATEPROC terminate;
        void operator()(void* display) const { terminate(display); }
    };
    struct Destroyer {
        PFNEGLDESTROYCONTEXTPROC destroy;
        PFNEGLMAKECURRENTPROC make_current;
        EGLDisplay display;
        void operator()(void* context) const {
            make_current(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
            destroy(display, context);
        }
    };
    using Display = std::unique_ptr<void, Terminator>;
    using Handle = std::unique_ptr<void, Destroyer>;

    // Destroyed in reverse order: the context, then the display, then (never unloaded) the library.
    DynamicLibrary library_;
    EglApi egl_;
    Display display_{nullptr, Terminator{nullptr}};
    Handle context_{nullptr, Destroyer{nullptr, nullptr, nullptr}};
};

}  // namespace

std::unique_ptr<Context> open_egl_context(const std::string& library) {
    try {
        return std::make_unique<EglContext>(library);
    } catch (const ContextError&) {
        throw;
    } catch (const std::exception& e) {
        throw ContextError(std::string("EGL: ") + e.what());
    }
}

}  // namespace equibal::render::gl

#else

namespace equibal::render::gl {
std::unique_ptr<Context> open_egl_context(const std::string&) {
    throw ContextError("EGL: not built in (no EGL headers when equibal was built; install libegl-dev)");
}
}  // namespace equibal::render::gl

#endif
