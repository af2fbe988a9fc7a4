// splat/gl: each covered pixel adds brightness × PSF(pixel centre − emitter) through 32-bit
// float additive blending (GL_ONE, GL_ONE) into an r32f framebuffer.
flat in ivec2 vBasePixel;
flat in vec2 vC0;
flat in int vK0;
#ifdef PIXEL_INTEGRATED
flat in float vBrightness;
flat in vec3 vA012, vA345;
#else
flat in vec2 vWzBrightness;
#endif

uniform vec2 pixelStep;  // pixel size over PSF voxel size, per axis

layout(location = 0) out float contribution;

void main() {
  ivec2 d = ivec2(gl_FragCoord.xy) - vBasePixel;
#ifdef PIXEL_INTEGRATED
  vec2 uv = vec2(d) * pixelStep + vC0;  // table coordinates (shaders/pixel_lookup.glsl)
  float a[6] = float[6](vA012.x, vA012.y, vA012.z, vA345.x, vA345.y, vA345.z);
  float value = vBrightness * pixelLookup(uv.x, uv.y, vK0, a);
#else
  vec2 uv = psfIndex(d, pixelStep, vC0);
  float value = vWzBrightness.y * psfLookup(uv.x, uv.y, vK0, vWzBrightness.x);
#endif
  if (value == 0.0) discard;
  contribution = value;
}
