// The S-buffer's counter hash H (thesis 5.1.1-5.1.2) and the tile layout it implies.
// Needs capture_storage.glsl (kCounters). Two hashes, chosen by kCounterHash:
//   0: eq. 5.1, H(p) = p mod S over the linear pixel index: neighbouring pixels go to
//      different counters, so a screen tile's fragments are spread over S memory regions;
//   1: by screen tile (the better hash the thesis leaves as future work, ch. 9):
//      H(p) = t(p) mod S with t the kCounterTile x kCounterTile tile of p. The memory
//      referencing of eq. 5.1 then runs per tile: a tile's pixels take consecutive local
//      offsets (row-major inside the tile) and the tile adds its total to its counter once,
//      so a tile's fragments lie together and the pixel needs one word (its local offset,
//      which the store pass advances to the end of its bin; the bin starts where the
//      previous pixel of the tile ends).
// Either way G1 = {0 .. floor(S/2)} grows upwards and G2 downwards from the end (eq. 5.2).
#ifndef STRATA_SBUFFER_HASH_GLSL
#define STRATA_SBUFFER_HASH_GLSL

layout(constant_id = kSpecCounterHash) const uint kCounterHash = 0u;  // 0: eq. 5.1 (p mod S), 1: by tile
layout(constant_id = kSpecCounterTile) const uint kCounterTile = 8u;  // tile side in pixels (hash 1)

uint tilesAcross(uint width) { return (width + kCounterTile - 1u) / kCounterTile; }
uint tileOf(uvec2 xy, uint width) { return (xy.y / kCounterTile) * tilesAcross(width) + xy.x / kCounterTile; }

// H(p) of eq. 5.1 or of the tile hash.
uint counterOf(uvec2 xy, uint width) {
  return kCounterHash == 0u ? (xy.y * width + xy.x) % kCounters : tileOf(xy, width) % kCounters;
}

// The pixel before xy in its tile (row-major inside the tile; a tile on the right edge is
// narrower), or 0xffffffff for the tile's first pixel.
uint tilePrevious(uvec2 xy, uint width) {
  uint x0 = xy.x - xy.x % kCounterTile, y0 = xy.y - xy.y % kCounterTile;
  if (xy.x > x0) return xy.y * width + xy.x - 1u;
  if (xy.y > y0) return (xy.y - 1u) * width + min(x0 + kCounterTile, width) - 1u;
  return 0xffffffffu;
}

// Node index of a pixel's i-th fragment from its address A(p) + i (eq. 5.2).
uint sbufferNode(uint h, uint address) {
  return h <= kCounters / 2u ? address : sharedCounters[2u * kCounters] - 1u - address;
}
#endif
