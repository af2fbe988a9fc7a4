// The pixel-integrated lookup of the GL gather program (docs/accuracy.md, "The pixel-integrated model"):
// the pixel-integrated PSF tabulated on one quadrant at pitch h (render/psf/pixel_table.h), texel (i, j, k)
// = H(i·h, j·h) at the k-th uploaded axial node; 6-point Lagrange in u and v (H is even: negative indices
// mirror), and the emitter's six axial weights over nodes k0 .. k0 + 5 (computed on the host in double).
layout(binding = 0) uniform sampler3D psfTexture;
uniform ivec3 psfSize;

float quadrantAt(int i, int j, int k) {
  i = abs(i);
  j = abs(j);
  if (i >= psfSize.x || j >= psfSize.y) return 0.0;
  return texelFetch(psfTexture, ivec3(i, j, k), 0).r;
}

void lagrange6(float t, out float w[6]) {
  float a = t + 2.0, b = t + 1.0, c = t, d = t - 1.0, e = t - 2.0, f = t - 3.0;
  w[0] = -(b * c * d * e * f) / 120.0;
  w[1] = (a * c * d * e * f) / 24.0;
  w[2] = -(a * b * d * e * f) / 12.0;
  w[3] = (a * b * c * e * f) / 12.0;
  w[4] = -(a * b * c * d * f) / 24.0;
  w[5] = (a * b * c * d * e) / 120.0;
}

// H at table coordinates (u, v) = (pixel centre - emitter) / h.
float pixelLookup(float u, float v, int k0, float a[6]) {
  if (abs(u) > float(psfSize.x - 3) || abs(v) > float(psfSize.y - 3)) return 0.0;
  float fu = floor(u), fv = floor(v);
  int iu = int(fu) - 2, iv = int(fv) - 2;
  float wu[6], wv[6];
  lagrange6(u - fu, wu);
  lagrange6(v - fv, wv);
  float sum = 0.0;
  for (int z = 0; z < 6; ++z) {
    if (a[z] == 0.0) continue;
    float s = 0.0;
    for (int b = 0; b < 6; ++b) {
      float t = 0.0;
      for (int c = 0; c < 6; ++c) t += wu[c] * quadrantAt(iu + c, iv + b, k0 + z);
      s += wv[b] * t;
    }
    sum += a[z] * s;
  }
  return sum;
}
