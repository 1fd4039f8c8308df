#pragma once
// An off-screen OpenGL 3.3+ core context behind one small interface, with two backends chosen at run time:
//
//   EGL surfaceless  eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA): needs no X server, no GPU
//                    (Mesa's llvmpipe, from libgl1-mesa-dri); tried first, because it outlives OSMesa,
//                    which Mesa 25.1 removed upstream.
//   OSMesa           OSMesaCreateContextAttribs with the core profile: the fallback where EGL has no driver.
//
// Both libraries are opened with dlopen and every GL entry point comes through the backend's
// get-proc-address, so the binary links neither libGL nor libOpenGL, and a system without one of the
// libraries only loses that backend. The renderer draws into its own framebuffer object; neither backend
// has a window surface.
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "functions.hpp"

namespace equibal::render::gl {

enum class Backend { automatic, egl, osmesa };

// "auto", "egl", "osmesa" (the --gl option's values) and back; parse throws std::invalid_argument.
std::string_view backend_option(Backend backend);
Backend parse_backend(std::string_view option);
// "EGL", "OSMesa": for messages.
std::string_view backend_name(Backend backend);

// A backend could not start: the library is missing, it has no driver, or the context is older than 3.3.
// The message is one line naming the backend and the reason.
class ContextError : public std::runtime_error {
public:
    explicit ContextError(const std::string& message) : std::runtime_error(message) {}
};

// Where to find each backend's library (dlopen names); tests point one at a library that does not exist.
struct Libraries {
    std::string egl = "libEGL.so.1";
    std::string osmesa = "libOSMesa.so.8";
};

// A current context on the thread that opened it. Use it on that thread only.
class Context {
public:
    virtual ~Context() = default;
    Context(const Context&) = delete;
    Context& operator=(const Context&) = delete;

    virtual Backend backend() const = 0;
    const Functions& gl() const { return gl_; }
    // E.g. "EGL 1.5 surfaceless, OpenGL 4.5 (Core Profile) Mesa 22.3.6, llvmpipe (LLVM 15.0.6, 256 bits)".
    const std::string& description() const { return description_; }

protected:
    Context() = default;
    // Loads the entry points, checks for 3.3 core and fills the description; throws ContextError.
    void finish_setup(const std::function<void*(const char*)>& get_proc_address, const std::string& api);

private:
    Functions gl_;
    std::string description_;
};

struct OpenedContext {
    std::unique_ptr<Context> context;
    // Why the backends tried before this one did not start, one line each ("EGL: ..."); empty when the
    // first one tried started.
    std::vector<std::string> failures;
};

// Mesa's settings for every context this program makes, in the environment where Mesa reads them:
// - MESA_SHADER_CACHE_DISABLE=true, whatever was set: Mesa (22.3 in Debian 12, EGL and OSMesa alike) would
//   otherwise store llvmpipe's compiled shaders in $XDG_CACHE_HOME/mesa_shader_cache (or ~/.cache/...), 19
//   files outside the output folder on a fresh cache (issue 21);
// - EGL_LOG_LEVEL=fatal unless set: our error already says in one line what failed (EGL_LOG_LEVEL=debug for
//   Mesa's own messages).
// setenv is not safe while another thread reads the environment: a program calls this on its only thread,
// before it starts others. Each backend's open calls it too (then it changes nothing).
void set_mesa_environment();

// Opens `backend`; `automatic` tries EGL, then OSMesa. Throws ContextError (one line) when none starts.
OpenedContext open_context(Backend backend, const Libraries& libraries = {});

// Each backend on its own, for open_context and for tests.
std::unique_ptr<Context> open_egl_context(const std::string& library);
std::unique_ptr<Context> open_osmesa_context(const std::string& library);

}  // namespace equibal::render::gl
