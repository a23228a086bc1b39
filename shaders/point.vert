#version 330 core
// A back-projected depth pixel (camera coordinates, metres), coloured by its
// depth like the depth view, or by the colour it came with (by user).
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 color_in;
uniform mat4 mvp;
uniform float near_m;
uniform float far_m;
uniform float point_size;
uniform int use_color;
out vec3 point_color;

vec3 hueRamp(float t) {
  float h = clamp(t, 0.0, 1.0) * 4.0;
  return clamp(vec3(2.0 - abs(h), 2.0 - abs(h - 2.0), 2.0 - abs(h - 4.0)), 0.0, 1.0);
}

void main() {
  gl_Position = mvp * vec4(position, 1.0);
  gl_PointSize = point_size;
  point_color = use_color != 0 ? color_in : hueRamp((position.z - near_m) / max(far_m - near_m, 0.001));
}
