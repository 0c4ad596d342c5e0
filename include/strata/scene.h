// Scenes (JSON files, glTF / OBJ / PLY, built-ins), cameras, materials and frame requests,
// PNG images.
#pragma once

#include "image/image.h"
#include "scene/camera_spec.h"
#include "scene/scene.h"
