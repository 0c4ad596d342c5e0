// Wavefront OBJ reader: v and f records (v, v/vt, v//vn, v/vt/vn, negative indices),
// polygons fan-triangulated; other records are ignored. Strict: a malformed number, an
// index out of range or a non-finite coordinate throws InputError naming file and line.
#pragma once

#include <string>

#include "scene/mesh.h"

namespace strata {

Mesh loadObj(const std::string& path);

/// Parses OBJ text; `source` names it in error messages.
Mesh parseObj(const std::string& text, const std::string& source);

}  // namespace strata
