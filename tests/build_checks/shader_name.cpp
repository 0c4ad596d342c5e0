// Compiled by the build.shader_name_* tests: with STRATA_BAD_NAME, gpu::shader() names a
// shader that shaders/CMakeLists.txt does not compile, which must not compile.
#include "gpu/shader_names.h"

#if defined(STRATA_BAD_NAME)
const char* const kName = strata::gpu::shader("zbuffer_typo.frag");
#else
const char* const kName = strata::gpu::shader("zbuffer.frag");
#endif

int main() { return kName[0] == 'z' ? 0 : 1; }
