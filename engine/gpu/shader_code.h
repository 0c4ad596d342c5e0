// The SPIR-V of the engine's shaders, embedded at build time (shaders/CMakeLists.txt).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace strata::gpu {

struct ShaderCode {
  const uint32_t* words;
  std::size_t count;
};

/// The SPIR-V of shaders/<name> (e.g. "zbuffer.frag"); throws strata::Error if unknown.
ShaderCode shaderCode(const std::string& name);

}  // namespace strata::gpu
