// gather/gl: one invocation per pixel loops over the emitters binned to its 16 x 16 tile and
// continues a Kahan-compensated sum kept per pixel in a storage buffer, so splitting each tile's
// list into many short passes changes nothing (MicroscopeSimulator2 used Kahan too).
layout(local_size_x = 16, local_size_y = 16) in;

#ifdef PIXEL_INTEGRATED
// (shaders/pixel_lookup.glsl) c0: table coordinate of pixel basePixel's centre from the emitter.
struct Emitter {
  ivec2 basePixel;
  vec2 c0;
  int k0;  // first of the six axial nodes (of the uploaded ones)
  float brightness;
  float a[6];  // axial weights
};
#else
struct Emitter {
  ivec2 basePixel;  // the pixel whose corner cell holds the emitter
  vec2 c0;          // PSF index of pixel basePixel's centre, per lateral axis
  int k0;           // PSF slice below, for this focal plane
  float wz;         // weight of slice k0 + 1
  float brightness;
  float pad;
};
#endif
layout(std430, binding = 1) readonly buffer Emitters { Emitter emitters[]; };
layout(std430, binding = 2) buffer Accumulator { vec2 accumulator[]; };  // (sum, compensation)
layout(std430, binding = 3) readonly buffer TileStart { int tileStart[]; };  // tiles + 1 offsets
layout(std430, binding = 4) readonly buffer TileList { int tileList[]; };    // emitter indices

uniform ivec2 tileMin;     // first tile of this pass's rectangle of tiles
uniform int tilesX;        // tiles per image row
uniform ivec2 imageSize;   // pixels
uniform int listOffset;    // this pass takes entries [listOffset, listOffset + listCount) of each list
uniform int listCount;
uniform vec2 pixelStep;    // pixel size over PSF voxel size, per axis
uniform ivec2 reachPixels; // |pixel - basePixel| beyond which the PSF is zero

void main() {
  ivec2 tile = tileMin + ivec2(gl_WorkGroupID.xy);
  int t = tile.y * tilesX + tile.x;
  int first = tileStart[t] + listOffset;
  int last = min(tileStart[t + 1], first + listCount);
  ivec2 p = tile * 16 + ivec2(gl_LocalInvocationID.xy);
  if (first >= last || any(greaterThanEqual(p, imageSize))) return;
  int index = p.y * imageSize.x + p.x;
  vec2 acc = accumulator[index];
  precise float sum = acc.x;
  precise float comp = acc.y;
  for (int k = first; k < last; ++k) {
    int n = tileList[k];
    ivec2 d = p - emitters[n].basePixel;
    if (any(greaterThan(abs(d), reachPixels))) continue;
#ifdef PIXEL_INTEGRATED
    vec2 uv = vec2(d) * pixelStep + emitters[n].c0;
    float value = emitters[n].brightness * pixelLookup(uv.x, uv.y, emitters[n].k0, emitters[n].a);
#else
    vec2 uv = psfIndex(d, pixelStep, emitters[n].c0);
    float value = emitters[n].brightness * psfLookup(uv.x, uv.y, emitters[n].k0, emitters[n].wz);
#endif
    precise float y = value - comp;
    precise float t = sum + y;
    comp = (t - sum) - y;
    sum = t;
  }
  accumulator[index] = vec2(sum, comp);
}
