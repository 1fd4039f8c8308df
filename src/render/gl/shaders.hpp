#pragma once
// The GLSL 3.30 core sources of the shape renderer (shape_renderer.cpp).
namespace equibal::render::gl {

extern const char* const kShapeVertexShader;
extern const char* const kShapeFragmentShader;

}  // namespace equibal::render::gl
