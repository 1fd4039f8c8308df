#include "dynamic_library.hpp"

#include <dlfcn.h>

namespace equibal::render::gl {

// RTLD_NODELETE: Mesa's drivers (and the LLVM inside llvmpipe) keep thread-local state and exit handlers
// that must outlive the last context; dlclose() then only drops our reference, and a second context later
// in the process finds the library already loaded.
DynamicLibrary::DynamicLibrary(const std::string& name)
    : name_(name), handle_(dlopen(name.c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE)) {
    if (!handle_) {
        const char* reason = dlerror();
        throw std::runtime_error(reason != nullptr ? reason : "cannot open " + name);
    }
}

void* DynamicLibrary::find(const char* symbol) const { return dlsym(handle_.get(), symbol); }

void DynamicLibrary::Closer::operator()(void* handle) const { dlclose(handle); }

}  // namespace equibal::render::gl
