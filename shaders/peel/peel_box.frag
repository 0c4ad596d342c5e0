#version 460
// Geometry culling (thesis 6.4): the bounding box of an object is drawn against the depth
// buffer of the iteration just peeled, test GREATER_OR_EQUAL, no writes, inside an
// occlusion query. A sample passes where the box reaches at or behind the peeled depth: the
// object may still have a fragment to peel there. Pixels with nothing left keep the cleared
// depth 1.0, which no box sample passes. No sample at all -> every fragment of the object
// lies strictly in front of the peeled depth -> the object is culled for the remaining
// iterations. Front faces pass only where the back faces behind them do, so all faces are
// drawn and the query's zero / non-zero answer is the back faces'. The shader does nothing:
// the depth test decides, early.
void main() {}
