// The frame builder (a scene and a size in, one graph and one image out, computing only what
// the scene asks for) and the automatic method choice.
#pragma once

#include "frame/auto_method.h"
#include "frame/frame.h"
