#version 330 core
// Depth (GL_R16: mm / 65535) to colour: near = red, far = blue, through
// yellow, green and cyan; no reading = dark grey; outside [near, far] dimmed.
in vec2 uv;
out vec4 color;
uniform sampler2D depth_mm;
uniform float near_mm;
uniform float far_mm;

vec3 hueRamp(float t) {
  float h = clamp(t, 0.0, 1.0) * 4.0;  // 0 red .. 4 blue
  vec3 c = clamp(vec3(2.0 - abs(h - 0.0) , 2.0 - abs(h - 2.0), 2.0 - abs(h - 4.0)), 0.0, 1.0);
  return c;
}

void main() {
  // uv.y = 0 is the bottom of the target; image row 0 is the top.
  float mm = texture(depth_mm, vec2(uv.x, 1.0 - uv.y)).r * 65535.0;
  if (mm < 0.5) {
    color = vec4(0.12, 0.12, 0.12, 1.0);
    return;
  }
  float t = (mm - near_mm) / max(far_mm - near_mm, 1.0);
  vec3 c = hueRamp(t);
  if (t < 0.0 || t > 1.0) c *= 0.35;
  color = vec4(c, 1.0);
}
