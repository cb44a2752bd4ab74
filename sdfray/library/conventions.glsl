// sdfray GLSL shading library -- conventions (read this first)
//
// Portability: every file is written in the common subset of GLSL 4.30 core and GLSL ES 3.00.
//   No implicit int->float conversions, no double, no function overloading on return type,
//   no texture arrays, loops may use uniform bounds (allowed in ES 3.00). Anything that is not
//   portable is marked "NOT PORTABLE" where it stands (only main_compute.glsl is).
// Coordinates: right-handed world, +y up. A camera on +z looking at the origin sees +x on the
//   right of the image and +y at the top.
// Names:
//   sdXxx(p, ...)   primitive distance; p comes first; the object is centred on the origin.
//   opXxx(...)      combination of distances (vec2 = distance, material id) or domain operator.
//   sdXxx(vec2 p, ...), op2Xxx  2D shapes and their combinations and transforms (shapes2d.glsl).
//   sceneSDF(p)     generated from the scene tree: vec2(distance, material id).
//   sceneMaterial(p) generated: the (blended) material at p.
//   u_xxx           uniforms set by the runtime; prm_xxx user Params.
// Distances: every sdXxx returns a lower bound of the true Euclidean distance (it never
//   overestimates) and is exact where its comment says so. The NumPy twin of each function
//   (the .py file of the same name beside it) follows it line by line; float32 everywhere.
precision highp float;
precision highp int;
