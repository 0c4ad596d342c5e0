// A scene: meshes, objects (a mesh with a transform, a colour and an alpha), a camera and a
// background. Read from a JSON scene file (format in assets/scenes/README.md) or built in.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "scene/mesh.h"
#include "scene/trim.h"

namespace strata {

struct Camera {
  glm::vec3 eye{0.0f, 0.0f, 5.0f};
  glm::vec3 target{0.0f};
  glm::vec3 up{0.0f, 1.0f, 0.0f};
  float fovyDegrees = 45.0f;
  float nearPlane = 0.1f;
  float farPlane = 100.0f;

  glm::mat4 view() const;
  /// Vulkan clip space: depth in [0, 1], y down.
  glm::mat4 projection(float aspect) const;
};

/// How the frame builder draws an object (issue 13): opaque through the Z-buffer,
/// transparent through a fragment capture tested against the opaque depth.
enum class Material { Opaque, Transparent };
const char* materialName(Material m);

/// The frame's accuracy requirement: every fragment (exact), the K nearest of every pixel
/// (k-nearest), or an image within a maximum error (approximate; 8-bit levels per channel).
struct AccuracyRequirement {
  enum class Kind { Exact, KNearest, Approximate };
  Kind kind = Kind::Exact;
  uint32_t k = 0;            // KNearest: K in 1..1024
  float maxImageError = 0;   // Approximate: in (0, 255]
  std::string text() const;  // "exact", "k-nearest:8", "approximate:2"
};
/// Parses "exact", "k-nearest:K" (K in 1..1024) or "approximate:E" (E in (0, 255], max
/// channel error in 8-bit levels); throws InputError(source, where + ": ...") otherwise.
AccuracyRequirement parseAccuracy(const std::string& text, const std::string& source, const std::string& where);

/// Frame-level requests of a scene ("frame": {"accuracy": ..., "memory_budget_mib": N}).
struct FrameRequest {
  AccuracyRequirement accuracy;  // default exact: what every exact method delivered before
  uint64_t memoryBudget = 0;     // bytes the capture may hold; 0: no budget (the device's limits)
};

struct SceneObject {
  std::string name;
  uint32_t mesh = 0;  // index into Scene::meshes
  glm::mat4 transform{1.0f};
  glm::vec4 color{0.8f, 0.8f, 0.8f, 1.0f};  // rgb, alpha (1 = opaque)
  bool flip = false;                        // "flip": orientation reversed (its mesh is a reversed copy)
  std::optional<TrimRule> rule;             // "rule": its static rule as a CSG / collide operand
  // What the frame computes for the object (issue 13; assets/scenes/README.md "Materials
  // and requests"). Defaults reproduce the scenes written before these fields existed.
  std::optional<Material> material;   // "material": opaque | transparent; unset: transparent iff alpha < 1
  bool trim = false;                  // "trim": a self-trimmed surface under its rule (the trim effect)
  bool clipped = false;               // "clip": true: the scene's clip plane (and its cap) cuts this object
  bool checkCoplanarity = false;      // "check_coplanarity": the coplanarity detector over this object
  std::vector<uint32_t> collideWith;  // "collide_with": objects whose interiors are tested against its own
};

/// Opaque or transparent: what the object's material is once the default is applied.
Material materialOf(const SceneObject& o);

struct Scene {
  std::string name;
  std::string source;  // the file it came from, or "<built-in:NAME>"
  std::vector<Mesh> meshes;
  std::vector<SceneObject> objects;
  Camera camera;
  glm::vec4 background{0.08f, 0.08f, 0.1f, 1.0f};
  // Self-trimming, CSG, clipping (thesis ch. 8; assets/scenes/README.md "Trimming").
  TrimRule rule = TrimRule::Parity;  // "rule": the scene's static rule (objects may override)
  std::optional<ClipPlane> clip;     // "clip": {"point", "normal", "cap"}
  std::optional<CsgExpr> csg;        // "csg": ["-", "a", ["|", "b", "c"]]
  FrameRequest frame;                // "frame": accuracy requirement and memory budget

  size_t triangleCount() const;  // over all objects
  /// World-space bounds of all objects.
  void bounds(glm::vec3& lo, glm::vec3& hi) const;
};

/// Loads a JSON scene file; mesh paths are relative to the file. Throws InputError naming
/// the file (and the JSON path inside it) for every problem.
Scene loadScene(const std::string& path);
/// Parses scene JSON; `source` names it in messages, `baseDir` resolves relative paths.
Scene parseScene(const std::string& json, const std::string& source, const std::string& baseDir);

/// The per-pixel program of a trim (whole scene, `rule` or the scene's), CSG (the scene's
/// expression; each operand's own rule, else `rule`, else the scene's) or collide evaluation
/// (every object an operand). Throws InputError(scene.source, ...) when the scene cannot
/// have it: Csg without an expression, more operands than kTrimMaxOperands, Collide with
/// more than kCollideMaxObjects objects.
TrimProgram trimProgramOf(const Scene& scene, TrimMode mode, std::optional<TrimRule> rule = std::nullopt);
/// The mesh with every triangle's winding reversed and its normals negated ("flip").
Mesh flippedMesh(const Mesh& m);
/// Reverses object `object`'s orientation in place (a reversed copy of its mesh).
void flipObject(Scene& scene, uint32_t object);

/// Names of the built-in scenes, and one of them by name ("default" first). "synthetic" takes
/// parameters: "synthetic?n=64&pd=0.5&seed=1&order=random|sorted|reverse&tess=1&cp=0&dup=2",
/// "coplanar" takes "coplanar?copies=3&mode=exact|reordered&mesh=sphere|cube|torus|quad".
/// `aspect` is the viewport's width / height.
std::vector<std::string> builtinSceneNames();
/// "peelstack?front=2&layers=10&slices=256": spheres (slices x (slices/2+1) x 2 triangles each)
/// in front of a stack of view-filling quads,
/// the geometry-culling scene of thesis 6.4 (Fig. 6.6).
Scene makePeelStackScene(uint32_t front, uint32_t layers, uint32_t slices, float aspect = 4.0f / 3.0f);
Scene builtinScene(const std::string& name, float aspect = 4.0f / 3.0f);

/// The synthetic scene of thesis 7.2: n quads at random depths, drawn in random order, that
/// all project onto one centred rectangle covering the share `pd` of the viewport, so the
/// covered pixels receive exactly n fragments each, in random arrival order.
/// `arrival`: random (the thesis' case), front to back (depth-sorted) or back to front.
enum class Arrival { Random, FrontToBack, BackToFront };
/// `tessellation` L splits every quad into L x L cells (2 L^2 triangles): the same fragments
/// from more, smaller primitives (thesis Fig. 7.8).
/// `coplanarShare` cp in [0, 1]: the left share cp of every quad is drawn `coplanarCopies`
/// times from identical vertices, so that share of the covered pixels holds n layers of
/// coplanarCopies bit-identical fragments each (Cp = cp, thesis 6.5); 0 leaves the scene as it was.
Scene makeSyntheticScene(uint32_t n, float pd, float aspect, uint64_t seed, Arrival arrival = Arrival::Random,
                         uint32_t tessellation = 1, float coplanarShare = 0.0f, uint32_t coplanarCopies = 2);

/// `copies` overlapping copies of one mesh (sphere, cube, torus, quad). exact: objects that
/// share one mesh and one transform (bit-identical depths); reordered: copy i has its
/// triangles' corners rotated by i mod 3 and is split i / 3 times at edge midpoints, the
/// same surface specified differently (depths a few ULP apart on lavapipe). Throws
/// InputError for an unknown mesh.
Scene makeCoplanarScene(uint32_t copies, bool exact, const std::string& mesh = "sphere");
/// Three partially overlapping cubes with shared face planes, exactly coplanar where they
/// overlap (thesis Fig. 6.8).
Scene makeThreeCubesScene();

/// Trimming scenes (thesis ch. 8): `selfcross`, a sphere pushed through itself (alternating
/// border); `csgpair`, Fig. 8.15's two deformed spheres, the self-crossing one minus a wobbly
/// ball; `cubeminus`, a cube minus a ball, cut by a capping plane; `thinplate`, a 0.004 thick
/// box (two coplanar-close faces) before a ball; `nurbs?level=L`, a self-crossing B-spline
/// torus at (8 x 2^L) x (6 x 2^L) samples.
Scene makeSelfCrossingScene();
Scene makeCsgPairScene();
Scene makeCubeMinusSphereScene();
Scene makeThinPlateScene();
Scene makeNurbsScene(uint32_t level);

/// A camera that frames the scene's bounds from the direction (eye - target) of `dir`.
Camera frameBounds(const glm::vec3& lo, const glm::vec3& hi, const glm::vec3& dir, float fovyDegrees);

}  // namespace strata
