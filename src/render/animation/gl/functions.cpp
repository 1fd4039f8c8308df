#include "functions.hpp"

#include <stdexcept>
#include <string>

namespace equibal::render::gl {

Functions load_functions(const std::function<void*(const char*)>& get_proc_address) {
    Functions gl;
#define EQUIBAL_GL_LOAD(type, name)                                                             \
    gl.name = reinterpret_cast<type>(get_proc_address("gl" #name));                            \
    if (gl.name == nullptr) throw std::runtime_error("the driver gives no entry point gl" #name);
    EQUIBAL_GL_FUNCTIONS(EQUIBAL_GL_LOAD)
#undef EQUIBAL_GL_LOAD
    return gl;
}

}  // namespace equibal::render::gl
