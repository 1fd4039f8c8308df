#pragma once
// A shared library opened at run time (dlopen). The GL backends open libEGL and libOSMesa this way, so that
// the binary links neither and still starts on a system that has only one of them (Mesa 25.1 removed
// OSMesa upstream): a missing library is a clear error when, and only when, that backend is asked for.
#include <memory>
#include <stdexcept>
#include <string>

namespace equibal::render::gl {

class DynamicLibrary {
public:
    // Throws std::runtime_error with dlerror()'s one-line reason when the library cannot be opened.
    explicit DynamicLibrary(const std::string& name);

    // The address of `symbol`, or nullptr when the library does not export it.
    void* find(const char* symbol) const;

    // The address of `symbol` as a function pointer of type F; throws std::runtime_error naming the symbol
    // and the library when it is missing.
    template <class F>
    F require(const char* symbol) const {
        void* address = find(symbol);
        if (address == nullptr) throw std::runtime_error(name_ + " has no " + symbol);
        return reinterpret_cast<F>(address);
    }

    const std::string& name() const { return name_; }

private:
    struct Closer {
        void operator()(void* handle) const;
    };
    std::string name_;
    std::unique_ptr<void, Closer> handle_;
};

}  // namespace equibal::render::gl
