// splat/gl: the paper's billboards. One instanced quad per emitter covers every pixel its PSF
// can reach; per-instance attributes come from the same emitter buffer as gather.
layout(location = 0) in ivec2 basePixel;
layout(location = 1) in vec2 c0;
layout(location = 2) in int k0;
#ifdef PIXEL_INTEGRATED
layout(location = 3) in float brightness;
layout(location = 4) in vec3 a012;  // axial weights
layout(location = 5) in vec3 a345;
flat out float vBrightness;
flat out vec3 vA012, vA345;
#else
layout(location = 3) in vec2 wzBrightness;
flat out vec2 vWzBrightness;
#endif

uniform ivec2 imageSize;    // pixels
uniform ivec2 reachPixels;  // |pixel - basePixel| beyond which the PSF is zero

flat out ivec2 vBasePixel;
flat out vec2 vC0;
flat out int vK0;

void main() {
  // Corners at whole window coordinates: pixel centres (+0.5) are never on an edge.
  ivec2 corner = ivec2(gl_VertexID & 1, gl_VertexID >> 1);
  vec2 window = vec2(basePixel - reachPixels + corner * (2 * reachPixels + 1));
  gl_Position = vec4(window / vec2(imageSize) * 2.0 - 1.0, 0.0, 1.0);
  vBasePixel = basePixel;
  vC0 = c0;
  vK0 = k0;
#ifdef PIXEL_INTEGRATED
  vBrightness = brightness;
  vA012 = a012;
  vA345 = a345;
#else
  vWzBrightness = wzBrightness;
#endif
}
