// Meshes published as CommonJS modules of nested arrays, as the npm package `bunny` (the
// Stanford bunny) is: `exports.positions=[[x,y,z],...];exports.cells=[[a,b,c],...]`.
// Each assignment's right-hand side is JSON; anything else is an error naming the file.
#pragma once

#include <string>

#include "scene/mesh.h"

namespace strata {

Mesh loadJsMesh(const std::string& path);
Mesh parseJsMesh(const std::string& text, const std::string& source);

}  // namespace strata
