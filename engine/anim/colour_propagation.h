// Smooth visualisation of cluster transitions (thesis 3.2.1): colour the first
// partitioning from a 12-hue wheel by BFS without neighbour conflicts, then let every
// following partitioning inherit colours by overlap area.
#pragma once

#include <array>
#include <vector>

#include "anim/mesh_graph.h"

namespace strata::anim {

struct Rgb {
  float r = 0, g = 0, b = 0;
  bool operator==(const Rgb&) const = default;
};

/// Fig. 3.5's wheel in the thesis' order: yellow(0) green(1) cyan(2) blue(3) magenta(4)
/// red(5) azure(6) violet(7) rose(8) orange(9) chartreuse(10) spring green(11).
const std::array<Rgb, 12>& hueWheel();

/// Palette entry i: the wheel for i < 12; beyond it (colour overflow, chromatic number of
/// the cluster graph > 12) the wheel again at lower value and saturation ("a larger ring").
Rgb paletteColour(int i);

struct SegmentColours {
  std::vector<Rgb> colour;        // per label
  std::vector<int> paletteIndex;  // per label; -1 for a mixed colour
};

/// Partitions here have dense labels (0..n-1, as every partition of this module has);
/// colours are indexed by label.
///
/// Rest-pose colouring: BFS over the label adjacency graph from the largest-area label;
/// each label takes the next palette colour (cyclically) not used by a coloured neighbour
/// (ring 1, or ring 2 with ring = 2).
SegmentColours colourFirst(const MeshGraph& g, const Partition& p, int ring = 1);

/// Pose-to-pose propagation: each future label inherits the colour of the first of its
/// past labels (by decreasing overlap area) that no other future label covers more and
/// whose colour is not taken and does not conflict with a coloured neighbour; else a new
/// palette colour if it covers one past label, else the mix of its two largest past
/// labels' colours unless they are complementary, the mix is unsaturated (greyish: HSV
/// saturation < 0.6) or it conflicts (then a new palette colour).
SegmentColours propagateColours(const MeshGraph& g, const Partition& past, const SegmentColours& pastColours,
                                const Partition& future);

/// colourFirst on seq[0], then propagateColours along the sequence.
std::vector<SegmentColours> colourSequence(const MeshGraph& g, const std::vector<Partition>& seq);

/// True when no two adjacent labels have the same colour.
bool coloursConflictFree(const MeshGraph& g, const Partition& p, const SegmentColours& c);

}  // namespace strata::anim
