#version 330 core
// Reference geometry: floor grid, camera frustum, axes.
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 line_color_in;
uniform mat4 mvp;
out vec3 line_color;
void main() {
  gl_Position = mvp * vec4(position, 1.0);
  line_color = line_color_in;
}
