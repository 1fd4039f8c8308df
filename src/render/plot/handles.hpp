#pragma once
// Owners for the C handles of Cairo, Pango and GLib: each lives in a std::unique_ptr whose deleter is its
// destroy function, so that an exception on any path frees it (docs/design.md).
#include <memory>

#include <cairo.h>
#include <glib-object.h>
#include <pango/pango.h>

namespace equibal::render {

template <class T, void (*Destroy)(T*)>
struct HandleDeleter {
    void operator()(T* handle) const {
        if (handle != nullptr) Destroy(handle);
    }
};

// GObjects (PangoLayout, PangoContext, PangoFont, ...) are freed by dropping their reference.
struct GObjectDeleter {
    void operator()(gpointer object) const {
        if (object != nullptr) g_object_unref(object);
    }
};

using CairoPtr = std::unique_ptr<cairo_t, HandleDeleter<cairo_t, cairo_destroy>>;
using SurfacePtr = std::unique_ptr<cairo_surface_t, HandleDeleter<cairo_surface_t, cairo_surface_destroy>>;
using FontOptionsPtr = std::unique_ptr<cairo_font_options_t, HandleDeleter<cairo_font_options_t, cairo_font_options_destroy>>;
using FontDescriptionPtr =
    std::unique_ptr<PangoFontDescription, HandleDeleter<PangoFontDescription, pango_font_description_free>>;
template <class T>
using GObjectPtr = std::unique_ptr<T, GObjectDeleter>;

}  // namespace equibal::render
