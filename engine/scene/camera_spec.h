// A camera as one line of text, "eye=x,y,z;target=x,y,z;up=x,y,z;fovy=D;near=N;far=F", the
// fields of a scene file's "camera" object (assets/scenes/README.md). Numbers are written
// with 9 significant digits, so a float camera survives the round trip bit for bit:
// strata-view writes the camera it ends on (--camera-out) and vkbench --camera renders the
// same view offscreen.
#pragma once

#include <string>

#include "scene/scene.h"

namespace strata {

std::string cameraToSpec(const Camera& c);
/// Fields left out keep their value in `base`. Throws InputError(source, ...) on a malformed
/// spec or a camera a scene file would refuse (near/far, fovy, eye = target).
Camera parseCameraSpec(const std::string& spec, const std::string& source, const Camera& base = {});

}  // namespace strata
