// Subgroup-cooperative resolve (issue 17): a MEASUREMENT VARIANT, off by default. CMake
// -DSTRATA_RESOLVE_SUBGROUP=ON compiles every resolve of a contiguous capture (CAPTURE_SPAN:
// ab_fixed, ab_prefix, sbuffer, the k-buffers, kplus_sb) with the effects oit, over and digest
// through this main() instead of resolve.glsl's. Measured slower than the per-pixel resolve
// on lavapipe (docs/PERFORMANCE.md "Subgroup-cooperative resolve"), so it stays an option.
//
// The idea: on lavapipe an invocation is one lane of an 8-wide SIMD batch of neighbouring
// pixels (subgroupSize 8); the per-pixel resolve keeps each pixel's sort keys in a local array
// in scratch memory (every dynamically indexed access a per-lane gather or scatter), and every
// loop runs as long as the batch's longest list. Here the 8 lanes of a subgroup work on ONE
// pixel's list at a time, looping over the subgroup's non-empty pixels (a loop whose trip
// counts are uniform over the subgroup): lane l holds fragment l's 32-bit key (as sort.glsl:
// depth bits with the low kLaneBits replaced by the fetch index), the keys are sorted across
// the lanes by a bitonic network of subgroupShuffleXor compare-exchanges (Batcher 1968;
// log2(m)(log2(m)+1)/2 steps for a list padded to m = 2, 4, 8 lanes; the 16-key network in
// four passes for lists of 9..16), in registers, without any scratch array. Lane i then holds
// the i-th nearest fragment: OIT / OVER composite it with subgroup scans, the digest walks
// the lanes in order (subgroupBroadcast with a uniform index).
//
// What it costs there: each subgroup operation (shuffle, broadcast, vote, scan) is a scalar
// loop over the 8 lanes in llvmpipe, so one pixel's pass costs more than the per-pixel
// resolve spends on a whole batch of 8.
//
// Exactness: a list longer than 16, or one whose network compared two equal truncated depths
// (a tie the key cannot order; a sorting network compares every two keys that end up
// neighbours, so every tie is seen), is walked afterwards in its own lane in the full order
// (depth bits, primitive id): selectionWalk, or resolve.glsl's per-pixel path where lists may
// be longer than kSelectionMax. The tie flag is taken per pixel with subgroupAny. Lavapipe
// trap (Mesa 22.3): the 8 pixels' flags gathered as bits and OR-ed by one subgroupOr after
// the loop (SG_PROBE 17) lost ties on the engine scene (not exact there), while the same bits
// OR-ed from 8 constant-index subgroupBroadcasts (SG_PROBE 18) were exact.
#ifndef STRATA_RESOLVE_SUBGROUP_GLSL
#define STRATA_RESOLVE_SUBGROUP_GLSL

// Cost probes (docs/PERFORMANCE.md; CMake STRATA_RESOLVE_SUBGROUP_PROBE, wrong images): 1 no
// compositing, 2 no sort, 3 no pixel loop, 4 no walk of the lists left alone, 17 the tie
// flags through one subgroupOr (not exact), 18 the same through 8 broadcasts.
#ifndef SG_PROBE
#define SG_PROBE 0
#endif
const uint kSubgroupList = 8u;  // the longest list sorted across a subgroup (one key per lane)
// The keys sorted across the lanes: depth bits with the low 4 bits replaced by the fetch index
// (< 16): fewer truncated-depth ties than sort.glsl's kIndexBits of kMaxFragments.
const uint kLaneBits = 4u;
const uint kLaneMask = (1u << kLaneBits) - 1u;

// Bitonic network over one key per lane (Batcher 1968): the phases k = kFirst, 2 kFirst, .., m
// (powers of two <= 8, the same in every lane), each of the steps j = k/2, .., 1. Step (k, j)
// compares lane l with lane l ^ j; lane l keeps the smaller key when it is the lower lane of
// the pair in an ascending block (l & k == 0) or the upper lane in a descending one, all
// reversed with `descending`. kFirst = 2: lanes [0, m) end sorted; kFirst = 8: the merge of a
// bitonic sequence of 8. `tie` is set when the lane compared two fragments whose truncated
// depths are equal: a sorting network compares every two keys that end up neighbours, so a
// tie of the sorted list is always seen by one of its lanes.
uint subgroupBitonic(uint key, uint kFirst, uint m, bool descending, inout bool tie) {
  uint l = gl_SubgroupInvocationID;
  for (uint k = kFirst; k <= m; k <<= 1u) {
    for (uint j = k >> 1u; j > 0u; j >>= 1u) {
      uint other = subgroupShuffleXor(key, j);
      tie = tie || (key != 0xffffffffu && ((key ^ other) & ~kLaneMask) == 0u);
      bool keepMin = (((l & j) == 0u) == ((l & k) == 0u)) != descending;
      key = keepMin ? min(key, other) : max(key, other);
    }
  }
  return key;
}

// resolve.glsl's per-pixel path, for the lists not sorted across the lanes where they may be
// too long for the selection walk below (kListBound > kSelectionMax).
vec4 resolvePixelAlone(uint n, uint stored) {
  sortNodes(n, !kEffectReadsSorted);
  return effectOfSortedList(n, stored);
}

// The lists the subgroup does not sort (longer than 16, or with a tie of truncated depths),
// walked in their own lane in the full order (depth bits, primitive id) by selection: the
// next fragment is the least one after the previous, so the walk needs no local array (no
// scratch memory) and its code, masked in every batch without such a list, stays small.
// n * walk iterations, so only where that fits the loop budget (LAVAPIPE.md: 65,535
// iterations per invocation): lists of at most kSelectionMax; beyond, resolvePixelAlone.
const uint kSelectionMax = 128u;
// kListBound (capture_fetch.glsl): the longest list fetchSpan gives.
#if defined(EFFECT_DIGEST)
uvec2 selectionWalk(uint base, uint n, uint walk) {
  uvec2 h = kDigestSeed;
#else
vec4 selectionWalk(uint base, uint n, uint walk) {
  vec3 c = vec3(0.0);
  float t = 1.0;
#endif
  uvec2 previous = uvec2(0u);  // before every fragment: primitive ids are never 0
  for (uint o = 0u; o < walk; ++o) {
    uvec2 best = uvec2(0xffffffffu);
    uint bestNode = base;
    for (uint i = 0u; i < n; ++i) {
      uvec2 order = loadNode(base + i).xz;
      if (orderLess(previous, order) && orderLess(order, best)) {
        best = order;
        bestNode = base + i;
      }
    }
    previous = best;
#if defined(EFFECT_DIGEST)
    h = digestStep(h, uvec4(best.x, 0u, best.y, 0u));
#else
    compositeStep(c, t, loadNodeWord(bestNode, 1u));
#endif
  }
#if defined(EFFECT_DIGEST)
  return h;
#else
  return vec4(c, t);
#endif
}

void main() {
  uvec2 xy = gl_GlobalInvocationID.xy;
  // No early return: every lane of the subgroup takes part in the shuffles.
  bool inside = xy.x < rp.width && xy.y < rp.height;
  pixel = inside ? xy.y * rp.width + xy.x : 0u;
  uint base = 0u, stored = 0u;
  uint n = inside ? fetchSpan(pixel, base, stored) : 0u;
  if (inside && stored > n) atomicAdd(stats.resolveOverflow, stored - n);
  // The effect's list: the kKeepNearest nearest (kb_ab_*), the rest counted as dropped.
  uvec2 kept = keepNearest(n, stored);
  uint walkN = kept.x, walkStored = kept.y;
  bool alone = n > 2u * kSubgroupList;  // resolved per pixel below (also set on a key tie)

  uint l = gl_SubgroupInvocationID;
#if defined(EFFECT_DIGEST)
  uvec2 hash = kDigestSeed;
#else
  vec3 colour = vec3(0.0);
  float transmit = 1.0;
#endif
  // The subgroup's pixels with a list to sort across the lanes, one at a time (a uniform
  // loop). A list of up to 8 takes one pass: load, sort, walk. A list of 9..16 takes four
  // (the 16-key bitonic sort): its first 8 keys sorted ascending (kept in `held`), the rest
  // sorted descending, the two halves split lane by lane into the 8 nearest (min) and the 8
  // farthest (max), each a bitonic sequence, then each merged and walked in turn.
  uint tieBits = 0u;  // SG_PROBE 17, 18 only
  uint todo = subgroupBallot(inside && n > 0u && !alone).x;
  uint phase = 0u;  // of a list of 9..16: 0 first half, 1 second half, 2 nearest 8, 3 farthest
  uint held = 0xffffffffu, key = 0xffffffffu;
  vec3 c = vec3(0.0);
  float t = 1.0;
  uvec2 h = kDigestSeed;
  if (SG_PROBE == 3) todo = 0u;
  while (todo != 0u) {
    uint p = findLSB(todo);
    uint pn = subgroupBroadcast(n, p);  // a uniform index: one lane's value, no per-lane shuffle
    uint pBase = subgroupBroadcast(base, p);
    uint pWalk = SG_PROBE == 1 ? 0u : min(pn, kKeepNearest);
    bool longList = pn > kSubgroupList;
    // This pass's keys: loaded (a short list, or a half of a long one), or the split halves.
    uint first = phase == 1u ? kSubgroupList : 0u;
    uint count = longList ? (phase == 0u ? kSubgroupList : phase == 1u ? pn - kSubgroupList : 0u) : pn;
    uint loaded = l < count ? (loadNodeDepth(pBase + first + l) & ~kLaneMask) | (first + l) : 0xffffffffu;
    key = phase <= 1u ? loaded : phase == 2u ? key : held;
    uint m = SG_PROBE == 2 ? 1u : longList ? kSubgroupList : pn <= 2u ? pn : pn <= 4u ? 4u : kSubgroupList;
    bool tie = false;
    key = subgroupBitonic(key, phase >= 2u ? kSubgroupList : 2u, m, phase == 1u, tie);
    if (SG_PROBE == 17 || SG_PROBE == 18) {
      if (tie) tieBits |= 1u << p;  // the same flag through one subgroupOr after the loop
    } else if (subgroupAny(tie) && l == p) {
      alone = true;
    }
    if (phase == 0u) {
      held = key;
    } else if (phase == 1u) {
      // The half-cleaner of the bitonic sequence (held, key): a compare-exchange of the
      // network too, so it checks for a tie like the others.
      if (subgroupAny(key != 0xffffffffu && ((held ^ key) & ~kLaneMask) == 0u) && l == p) alone = true;
      uint nearest = min(held, key);
      held = max(held, key);
      key = nearest;
    }
    // The effect over this pass's fragments, fragment i in lane i (effects.glsl's in-order rule).
    uint walk = !longList ? pWalk : phase == 2u ? min(pWalk, kSubgroupList) : phase == 3u && pWalk > kSubgroupList ? pWalk - kSubgroupList : 0u;
    if (!longList || phase == 0u) {
      c = vec3(0.0);
      t = 1.0;
      h = kDigestSeed;
    }
    uint node = pBase + (key & kLaneMask);
#if defined(EFFECT_DIGEST)
    // The digest of the sorted list (fragment.glsl digestStep: depth bits and primitive id).
    uvec2 dz = l < walk ? loadNode(node).xz : uvec2(0u);
    for (uint i = 0u; i < walk; ++i) h = digestStep(h, uvec4(subgroupBroadcast(dz.x, i), 0u, subgroupBroadcast(dz.y, i), 0u));
#else
    // The under-compositing of this pass's fragments as subgroup scans (lane i holds fragment
    // i; the lanes past the walk hold a = 0, which leaves both sums unchanged):
    // T_i = prod_{j<i} (1 - a_j) (exclusive product), C' = sum_i T_i a_i c_i, T' = prod (1 - a_i);
    // appended to the passes before: C += T C', T *= T' (effects.glsl, thesis 5.1.3).
    vec4 f = l < walk ? unpackUnorm4x8(loadNodeWord(node, 1u)) : vec4(0.0);
    float keep = 1.0 - f.a;
    float before = subgroupExclusiveMul(keep);
    vec3 passColour = subgroupAdd(before * f.a * f.rgb);
    c += t * passColour;
    t *= subgroupMul(keep);
#endif
    if (!longList || phase == 3u) {
      if (l == p) {
#if defined(EFFECT_DIGEST)
        hash = h;
#else
        colour = c;
        transmit = t;
#endif
      }
      todo &= todo - 1u;
      phase = 0u;
    } else {
      ++phase;
    }
  }

  if (SG_PROBE == 17) alone = alone || ((subgroupOr(tieBits) >> l) & 1u) != 0u;
  if (SG_PROBE == 18) {
    uint all = 0u;
    for (uint i = 0u; i < 8u; ++i) all |= subgroupBroadcast(tieBits, i);
    alone = alone || ((all >> l) & 1u) != 0u;
  }
  if (!inside) return;
  if (kListBound > kSelectionMax && alone) {
    gSpanBase = base;
    vec4 r = resolvePixelAlone(n, stored);
#if !defined(EFFECT_DIGEST)
    imageStore(outImage, ivec2(xy), r);
#endif
    return;
  }
  if (SG_PROBE != 4 && alone) {
#if defined(EFFECT_DIGEST)
    hash = selectionWalk(base, n, walkN);
#else
    vec4 r = selectionWalk(base, n, walkN);
    colour = r.rgb;
    transmit = r.a;
#endif
  }
#if defined(EFFECT_DIGEST)
  digests[pixel] = uvec4(hash, walkN, walkStored);
#elif defined(EFFECT_OIT)
  imageStore(outImage, ivec2(xy), vec4(colour + transmit * rp.background.rgb, 1.0));
#else  // EFFECT_OVER: premultiplied, a = 1 - T_n
  imageStore(outImage, ivec2(xy), vec4(colour, 1.0 - transmit));
#endif
}
#endif
