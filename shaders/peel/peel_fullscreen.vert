#version 460
// One triangle over the whole viewport (vertices 0..2, no vertex input), for the per-pixel
// draws of the peeling loop (peel_f2b_depth.frag).
void main() {
  vec2 p = vec2(float((gl_VertexIndex << 1) & 2), float(gl_VertexIndex & 2));
  gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}
