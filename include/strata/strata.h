// strata's public header set (issue 13): `#include <strata/strata.h>` for everything, or one
// of the headers beside it. They forward to the engine's headers, installed under strata/
// (find_package(strata) puts both <strata/...> and the engine's own paths on the include
// path). docs/EMBEDDING.md walks through them.
#pragma once

#include "strata/frame.h"
#include "strata/gpu.h"
#include "strata/graph.h"
#include "strata/passes.h"
#include "strata/scene.h"
