#version 460
// One Jacobi iteration of uniform Laplacian smoothing (lambda 1/2) inside the region the
// active strokes influence (geodesic distance below the radius of a stroke that smooths),
// into the scratch buffer; outside it, or past this frame's iterations, the position is
// copied unchanged (deform_copy.comp writes it back).
#extension GL_GOOGLE_include_directive : require
#include "deform_common.glsl"

void main() {
  uint v = gl_GlobalInvocationID.x;
  if (v >= pc.count) return;
  vec3 p = position(v);
  bool region = false;
  for (uint s = 0u; s < sp[1]; ++s)
    region = region || (strokeActive(s) && strokeSmooth(s) > 0u && strokeDistance(s, v) < strokeRadius(s));
  uint lo = adj[v], hi = adj[v + 1u];
  precise vec3 q = p;
  if (pc.iteration < sp[0] && region && hi > lo) {
    precise vec3 sum = vec3(0.0);
    for (uint i = lo; i < hi; ++i) sum = sum + position(adj[pc.count + 1u + i]);
    precise vec3 mean = sum / float(hi - lo);
    precise vec3 step = 0.5 * (mean - p);
    q = p + step;
  }
  tmp[3u * v] = q.x;
  tmp[3u * v + 1u] = q.y;
  tmp[3u * v + 2u] = q.z;
}
