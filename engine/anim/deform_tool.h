// The deformation tool of thesis 8.2: a magnet-like linear space warp that pulls selected
// vertices by a displacement, the vertices around them following with a falloff by geodesic
// distance on the mesh graph and an angle-weighted attenuation, then iterative Laplacian
// smoothing of the influenced region and area/angle-weighted normals. Driven by a JSON
// script of strokes (reproducible, testable); the result is a MeshAnimation, so the
// segmentation and skinning modules read it like any other. The GPU passes are
// passes/deform (one compute pass per step); this file holds the script, the per-stroke
// geodesic distances (computed here, once per stroke) and the CPU evaluation the GPU passes
// are tested against.
//
// Script (docs: passes/README.md "Dynamic trim"):
//   {"frames": 12,                                   optional: frames (default: last stroke end + 1)
//    "reference": [0, 6],                            optional: frames that start a sequence of
//                                                    concurrent disjoint deformations (S_r)
//    "strokes": [{"vertex": 12 | "point": [x,y,z],   the vertex pulled (a point: its nearest vertex)
//                 "displacement": [dx,dy,dz],        moved by this much over the stroke's frames
//                 "radius": r,                       geodesic radius of influence (> 0)
//                 "frames": [first, last],           1 <= first <= last < frames
//                 "smooth": k}]}                     optional Laplacian iterations per frame (default 1)
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "anim/mesh_animation.h"
#include "scene/mesh.h"

namespace strata::anim {

struct Stroke {
  int vertex = -1;  // after resolving "point"
  Eigen::Vector3d displacement = Eigen::Vector3d::Zero();
  double radius = 0.0;
  int firstFrame = 1, lastFrame = 1;
  int smooth = 1;
};

struct StrokeScript {
  std::string source;
  int frames = 0;
  std::vector<int> referenceFrames;  // sorted, starts with 0
  std::vector<Stroke> strokes;
};

/// Parses a script for a mesh of `mesh`'s vertices; throws InputError(source, ...) naming the
/// stroke and the problem (vertex out of range, non-finite displacement or point, radius <= 0,
/// frames out of order, unknown key type).
StrokeScript parseStrokeScript(const std::string& json, const std::string& source, const Mesh& mesh);
StrokeScript loadStrokeScript(const std::string& path, const Mesh& mesh);

/// Geodesic distance from `source` on the mesh graph: Dijkstra over edge lengths of `mesh`
/// (its positions as given, i.e. frame 0), infinity where unreachable.
std::vector<double> geodesicDistances(const Mesh& mesh, int source);

/// The smooth falloff of the warp: (1 - (g/r)^2)^2 for g < r, else exactly 0.
double warpFalloff(double g, double r);

/// The per-stroke data the warp needs, computed once per stroke from frame 0: geodesic
/// distances and the attenuation weight a(v) = falloff(g(v) / r) * (1 + n_v . n_s) / 2
/// (the angle weighting: vertices whose normal turns away from the pulled vertex's n_s
/// follow less; 0 for opposite normals).
struct StrokeField {
  std::vector<float> distance;  // per vertex
  std::vector<float> weight;    // per vertex, 0 beyond the radius
};
std::vector<StrokeField> strokeFields(const Mesh& mesh, const StrokeScript& script);

/// The CPU evaluation of every frame (frame 0 = `mesh`): per frame t, every stroke active
/// at t adds weight * displacement / (its frame count); then max(smooth) Jacobi iterations
/// of uniform Laplacian smoothing (lambda 0.5) over the vertices some active stroke
/// influences; the other vertices keep their positions bit for bit. In float, in the GPU
/// passes' order of operations.
std::vector<std::vector<float>> evaluateStrokes(const Mesh& mesh, const StrokeScript& script,
                                                const std::vector<StrokeField>& fields);

/// Area/angle-weighted vertex normals (each face's normal weighted by its area times the
/// corner angle at the vertex), as the normals pass computes them.
std::vector<float> weightedNormals(const std::vector<float>& positions, const std::vector<uint32_t>& indices);

/// The frames as a MeshAnimation (rest = frame 0).
MeshAnimation strokeAnimation(const Mesh& mesh, const std::vector<std::vector<float>>& frames, const std::string& name);

/// Refuses a reference frame `frame` whose connectivity differs from the animation's.
void requireSameConnectivity(const Mesh& reference, const Mesh& frame, const std::string& source);

/// Writes the animation as an OBJ sequence loadObjSequence reads: DIR.obj (rest) and
/// DIR/1.obj ... (one per pose).
void writeObjSequence(const MeshAnimation& anim, const std::string& dir);

}  // namespace strata::anim
