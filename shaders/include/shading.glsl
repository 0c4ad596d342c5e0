// Two-sided headlight shading: Lambert from a light at the eye plus an ambient term, so
// every surface reads whatever its winding.
#ifndef STRATA_SHADING_GLSL
#define STRATA_SHADING_GLSL

vec3 headlight(vec3 baseColor, vec3 normal, vec3 worldPos, vec3 eye, float ambient) {
  vec3 n = normalize(normal);
  vec3 toEye = normalize(eye - worldPos);
  float lambert = abs(dot(n, toEye));
  return baseColor * (ambient + (1.0 - ambient) * lambert);
}

#endif
