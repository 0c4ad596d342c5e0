// Pass nodes: the method registry, the scene upload, the Z-buffer, every fragment capture
// (FragmentCapture: its storage buffers are public handles a custom pass may read), the
// readback passes (an RGBA8 image, any buffer), the exact reference.
#pragma once

#include "common/buffer_readback.h"
#include "common/exact_sizing.h"
#include "common/fragment_capture.h"
#include "common/readback.h"
#include "common/scene_gpu.h"
#include "method.h"
#include "reference/reference.h"
#include "zbuffer/zbuffer_pass.h"
