#include "context.hpp"

#include <cstdlib>
#include <string>

namespace equibal::render::gl {

std::string_view backend_option(Backend backend) {
    switch (backend) {
        case Backend::automatic: return "auto";
        case Backend::egl: return "egl";
        case Backend::osmesa: return "osmesa";
    }
    return "auto";
}

std::string_view backend_name(Backend backend) {
    switch (backend) {
        case Backend::automatic: return "auto";
        case Backend::egl: return "EGL";
        case Backend::osmesa: return "OSMesa";
    }
    return "auto";
}

Backend parse_backend(std::string_view option) {
    for (Backend b : {Backend::automatic, Backend::egl, Backend::osmesa})
        if (option == backend_option(b)) return b;
    throw std::invalid_argument("unknown OpenGL backend '" + std::string(option) + "' (auto, egl or osmesa)");
}

void Context::finish_setup(const std::function<void*(const char*)>& get_proc_address, const std::string& api) {
    try {
        gl_ = load_functions(get_proc_address);
    } catch (const std::exception& e) {
        throw ContextError(std::string(backend_name(backend())) + ": " + e.what());
    }
    GLint major = 0, minor = 0;
    gl_.GetIntegerv(GL_MAJOR_VERSION, &major);
    gl_.GetIntegerv(GL_MINOR_VERSION, &minor);
    auto text = [&](GLenum name) {
        const GLubyte* s = gl_.GetString(name);
        return s != nullptr ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
    };
    // The shaders are GLSL 3.30 core and the MSAA comparison uses sample shading (4.0); 3.3 is the floor.
    if (major < 3 || (major == 3 && minor < 3))
        throw ContextError(std::string(backend_name(backend())) + ": the driver gives OpenGL " + text(GL_VERSION) +
                           ", 3.3 core is needed");
    description_ = api + ", OpenGL " + text(GL_VERSION) + ", " + text(GL_RENDERER);
}

void set_mesa_environment() {
    const char* cache = std::getenv("MESA_SHADER_CACHE_DISABLE");
    if (cache == nullptr || std::string_view(cache) != "true") ::setenv("MESA_SHADER_CACHE_DISABLE", "true", 1);
    if (std::getenv("EGL_LOG_LEVEL") == nullptr) ::setenv("EGL_LOG_LEVEL", "fatal", 0);
}

OpenedContext open_context(Backend backend, const Libraries& libraries) {
    OpenedContext opened;
    if (backend == Backend::egl) {
        opened.context = open_egl_context(libraries.egl);
        return opened;
    }
    if (backend == Backend::osmesa) {
        opened.context = open_osmesa_context(libraries.osmesa);
        return opened;
    }
    try {
        opened.context = open_egl_context(libraries.egl);
        return opened;
    } catch (const ContextError& e) {
        opened.failures.push_back(e.what());
    }
    try {
        opened.context = open_osmesa_context(libraries.osmesa);
        return opened;
    } catch (const ContextError& e) {
        opened.failures.push_back(e.what());
    }
    throw ContextError("no OpenGL backend could start: " + opened.failures[0] + "; " + opened.failures[1]);
}

}  // namespace equibal::render::gl
