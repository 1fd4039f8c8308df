#pragma once
// The GLSL 3.30 core sources of the shape renderer (shape_renderer.cpp). The fragment shader is compiled
// once per shape kind: the renderer puts "#version 330 core", "#define KIND <n>" and "#define HARD_EDGES
// <0|1>" before it.
namespace equibal::render::gl {

extern const char* const kShapeVertexShader;
extern const char* const kShapeFragmentShader;

}  // namespace equibal::render::gl
