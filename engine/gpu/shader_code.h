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

/// The SPIR-V of shaders/<name> (e.g. "zbuffer.frag"), or of a shader registered below;
/// throws strata::Error if unknown.
ShaderCode shaderCode(const std::string& name);

/// Registers an application's SPIR-V under `name` (with its stage suffix, e.g.
/// "my_pass.comp"), so gpu::Pipeline and gpu::ShaderModule find it as they find strata's own
/// shaders. The words are not copied: they must outlive every use (strata_add_shaders()
/// generates static arrays and registers them before main). Throws strata::Error when the
/// name is taken by a strata shader or by another registration with other words.
void registerShader(const std::string& name, const uint32_t* words, std::size_t count);

}  // namespace strata::gpu
