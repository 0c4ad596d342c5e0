#version 460
// S-buffer memory referencing, eq. 5.1: every non-empty pixel adds its count to the shared
// counter H(p) = p mod S and keeps the old value as p.address (one invocation per pixel).
// Tile hash (sbuffer_hash.glsl, one invocation per tile): the tile's pixels, row-major,
// take consecutive local offsets (pixelWords[p], replacing the count) and the tile adds its
// total to the counter H = t mod S once, keeping the old value as the tile's address.
#extension GL_GOOGLE_include_directive : require
layout(local_size_x = 256) in;
#include "capture_storage.glsl"
#include "sbuffer_hash.glsl"
layout(push_constant) uniform Params {
  uint n;  // pixels (eq. 5.1) or tiles
  uint width;
  uint height;
} params;
layout(constant_id = kSpecBoundByK) const uint kBoundByK = 0u;

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= params.n) return;
  if (kCounterHash == 0u) {
    // kplus_sb sizes each pixel's region by the bounded count min(f(p), k) (7.1.3).
    uint c = kBoundByK != 0u ? min(pixelWords[i], kK) : pixelWords[i];
    linkWords[i] = c > 0u ? atomicAdd(sharedCounters[i % kCounters], c) : 0u;
    return;
  }
  uint across = tilesAcross(params.width);
  uint x0 = (i % across) * kCounterTile, y0 = (i / across) * kCounterTile;
  uint x1 = min(x0 + kCounterTile, params.width), y1 = min(y0 + kCounterTile, params.height);
  uint local = 0u;
  for (uint y = y0; y < y1; ++y)
    for (uint x = x0; x < x1; ++x) {
      uint p = y * params.width + x;
      uint c = pixelWords[p];
      pixelWords[p] = local;
      local += c;
    }
  linkWords[i] = local > 0u ? atomicAdd(sharedCounters[i % kCounters], local) : 0u;
}
