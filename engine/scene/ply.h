// PLY reader (ascii, binary_little_endian, binary_big_endian): vertex x, y, z (any scalar
// type) and face vertex_indices lists; polygons are fan-triangulated. Strict about the
// header and about truncated bodies; errors name the file and what is wrong.
#pragma once

#include <string>

#include "scene/mesh.h"

namespace strata {

Mesh loadPly(const std::string& path);
Mesh parsePly(const std::string& bytes, const std::string& source);

}  // namespace strata
