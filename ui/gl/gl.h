#pragma once
// OpenGL 3.3 core declarations. Debian's libGL exports every core entry
// point, so the prototypes are enough and no loader library is needed.
#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/glcorearb.h>

#include <cstdint>

#include <imgui.h>

namespace opensf::ui {

inline ImTextureID toImTexture(GLuint texture) {
  return reinterpret_cast<ImTextureID>(static_cast<std::uintptr_t>(texture));
}

}  // namespace opensf::ui
