// The Vulkan layer: the context, buffers and images, pipelines (strata's embedded shaders and
// yours: gpu::registerShader, strata_add_shaders()), the graph executor, queries.
#pragma once

#include "gpu/context.h"
#include "gpu/graph_executor.h"
#include "gpu/pipeline.h"
#include "gpu/queries.h"
#include "gpu/resources.h"
#include "gpu/shader_code.h"
