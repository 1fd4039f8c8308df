// The OSMesa backend: Mesa's off-screen library, opened at run time. OSMesaCreateContextAttribs with the
// core profile gives 3.3+ core (4.5 with llvmpipe). It renders into a client buffer that it requires at
// make-current time; we hand it a tiny one, since the renderer draws into its own framebuffer object.
#include "context.hpp"

#if __has_include(<GL/osmesa.h>)
#include <GL/osmesa.h>

#include <array>
#include <cerrno>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>

#include <sys/wait.h>
#include <unistd.h>

#include "dynamic_library.hpp"

namespace equibal::render::gl {
namespace {

using CreateContextAttribs = OSMesaContext (*)(const int*, OSMesaContext);
using DestroyContext = void (*)(OSMesaContext);
using MakeCurrent = GLboolean (*)(OSMesaContext, void*, GLenum, GLsizei, GLsizei);
using GetProcAddress = OSMESAproc (*)(const char*);

class OsmesaContext final : public Context {
public:
    explicit OsmesaContext(const std::string& library_name) : library_(open(library_name)) {
        CreateContextAttribs create = nullptr;
        MakeCurrent make_current = nullptr;
        GetProcAddress get_proc = nullptr;
        DestroyContext destroy = nullptr;
        try {
            create = library_.require<CreateContextAttribs>("OSMesaCreateContextAttribs");
            make_current = library_.require<MakeCurrent>("OSMesaMakeCurrent");
            get_proc = library_.require<GetProcAddress>("OSMesaGetProcAddress");
            destroy = library_.require<DestroyContext>("OSMesaDestroyContext");
        } catch (const std::exception& e) {
            fail(e.what());
        }
        const int attributes[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 0, OSMESA_STENCIL_BITS, 0,
                                  OSMESA_ACCUM_BITS, 0, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                                  OSMESA_CONTEXT_MAJOR_VERSION, 3, OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
        context_ = Handle(create(attributes, nullptr), Destroyer{destroy});
        if (!context_) fail("OSMesaCreateContextAttribs gave no OpenGL 3.3 core context");
        if (make_current(context_.get(), buffer_.data(), GL_UNSIGNED_BYTE, kBufferSide, kBufferSide) != GL_TRUE)
            fail("OSMesaMakeCurrent failed");
        finish_setup([get_proc](const char* name) { return reinterpret_cast<void*>(get_proc(name)); }, "OSMesa");
    }

    Backend backend() const override { return Backend::osmesa; }

private:
    [[noreturn]] static void fail(const std::string& reason) { throw ContextError("OSMesa: " + reason); }

    static DynamicLibrary open(const std::string& name) {
        try {
            return DynamicLibrary(name);
        } catch (const std::exception& e) {
            fail(e.what());
        }
    }

    struct Destroyer {
        DestroyContext destroy;
        void operator()(osmesa_context* context) const { destroy(context); }
    };
    using Handle = std::unique_ptr<osmesa_context, Destroyer>;

    static constexpr int kBufferSide = 4;
    DynamicLibrary library_;
    std::array<std::uint32_t, kBufferSide * kBufferSide> buffer_{};  // the default framebuffer, unused
    Handle context_{nullptr, Destroyer{nullptr}};
};

// libOSMesa dies of SIGSEGV inside OSMesaCreateContextAttribs when Gallium has no driver to load (e.g.
// GALLIUM_DRIVER=nonexistent, issue 14): a crash no error code reports. So the context is first made in a
// child process, where a crash cannot take the program down; only if the child made one (exit 0) does
// this process make its own. The child only creates a context and leaves with _exit (no destructors, no
// atexit handlers of the parent's state); a child that hangs is killed after kProbeSeconds.
void probe_in_child(const std::string& library_name) {
    constexpr int kProbeSeconds = 60;
    std::fflush(nullptr);  // nothing buffered is written twice
    const pid_t child = ::fork();
    if (child < 0) return;  // no process to spare: try in-process, as before
    if (child == 0) {
        int code = 1;
        try {
            const OsmesaContext context(library_name);
            code = 0;
        } catch (...) {
        }
        ::_exit(code);
    }
    int status = 0;
    for (int waited = 0;; ++waited) {
        const pid_t done = ::waitpid(child, &status, WNOHANG);
        if (done == child) break;
        if (done < 0 && errno != EINTR) return;
        if (waited >= kProbeSeconds * 100) {
            ::kill(child, SIGKILL);
            ::waitpid(child, &status, 0);
            throw ContextError("OSMesa: making a context did not finish within " + std::to_string(kProbeSeconds) +
                               " s (in a test process)");
        }
        ::usleep(10'000);
    }
    if (WIFSIGNALED(status))
        throw ContextError(std::string("OSMesa: the library crashed (") + ::strsignal(WTERMSIG(status)) +
                           ") making a context, in a test process; Mesa's software driver is llvmpipe, from "
                           "libgl1-mesa-dri (is GALLIUM_DRIVER set to a driver that does not exist?)");
    // A child that failed gracefully: the same failure in-process gives its message.
}

}  // namespace

std::unique_ptr<Context> open_osmesa_context(const std::string& library) {
    try {
        set_mesa_environment();  // before the child too: its context would fill the shader cache as well
        probe_in_child(library);
        return std::make_unique<OsmesaContext>(library);
    } catch (const ContextError&) {
        throw;
    } catch (const std::exception& e) {
        throw ContextError(std::string("OSMesa: ") + e.what());
    }
}

}  // namespace equibal::render::gl

#else

namespace equibal::render::gl {
std::unique_ptr<Context> open_osmesa_context(const std::string&) {
    throw ContextError("OSMesa: not built in (no GL/osmesa.h when equibal was built; install libosmesa6-dev)");
}
}  // namespace equibal::render::gl

#endif
