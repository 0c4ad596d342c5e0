// The render graph (backend-free): resources, passes, access kinds, culling, barriers.
#pragma once

#include "graph/access.h"
#include "graph/graph.h"
#include "graph/pass_context.h"
