#version 460
// Geometry culling (thesis 6.4): a sample of an object's bounding box survives where the box
// reaches behind the pixel's last peeled depth (or nothing is peeled there yet): the object
// may still have fragments to peel. No sample survives -> every fragment of the object lies
// at or in front of the peeled depth -> it is culled for the remaining iterations. Front
// faces survive only where the back faces behind them do, so all faces are drawn and the
// query's zero / non-zero answer is the back faces'. A pixel with nothing left to peel
// (DONE) cannot hold an unpeeled fragment of the object either.
#extension GL_GOOGLE_include_directive : require
#include "scene_draw.glsl"
#include "peel_state.glsl"
void main() {
  uint p = uint(gl_FragCoord.y) * uint(frame.viewport.x) + uint(gl_FragCoord.x);
  if (STATE(p, W_DONE) != 0u) discard;
  if (STATE(p, W_STARTED) != 0u && floatBitsToUint(gl_FragCoord.z) <= STATE(p, W_LAST)) discard;
}
