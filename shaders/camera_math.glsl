#extension GL_ARB_gpu_shader_fp64 : enable
// Double-precision building blocks of shaders/camera.comp.glsl (docs/gl.md, "Camera on the GPU"):
// Philox4x32-10 exactly as sampling/rng.h, and log, exp and cos in double, which GLSL lacks.
// log, exp and cos are fdlibm's algorithms (e_log.c, e_exp.c, k_cos.c, k_sin.c, the medium case of
// e_rem_pio2.c) with fdlibm's constants: error < 1 ulp, so they return glibc's double or its
// neighbour. Every double variable is `precise`, so no compiler fuses a multiply and an add into an
// fma or reorders a sum: each operation rounds as the C++ of render/camera_kernel.h does. Every
// double literal carries the LF suffix (without it GLSL reads a float).

// One Philox4x32-10 block: counter (c0..c3) under key (k0, k1).
uvec4 philox4x32(uint c0, uint c1, uint c2, uint c3, uint k0, uint k1) {
  for (int r = 0; r < 10; ++r) {
    uint hi0, lo0, hi1, lo1;
    umulExtended(0xD2511F53u, c0, hi0, lo0);
    umulExtended(0xCD9E8D57u, c2, hi1, lo1);
    uint n0 = hi1 ^ c1 ^ k0, n2 = hi0 ^ c3 ^ k1;
    c0 = n0;
    c1 = lo1;
    c2 = n2;
    c3 = lo0;
    k0 += 0x9E3779B9u;
    k1 += 0xBB67AE85u;
  }
  return uvec4(c0, c1, c2, c3);
}

uint highWord(double x) { return unpackDouble2x32(x).y; }
uint lowWord(double x) { return unpackDouble2x32(x).x; }
double fromWords(uint hi, uint lo) { return packDouble2x32(uvec2(lo, hi)); }

const double kLn2Hi = 6.93147180369123816490e-01LF;  // 0x3fe62e42 fee00000
const double kLn2Lo = 1.90821492927058770002e-10LF;  // 0x3dea39ef 35793c76

// Natural logarithm (fdlibm e_log.c); -inf at 0, NaN below.
double fsLog(double xIn) {
  const double Lg1 = 6.666666666666735130e-01LF, Lg2 = 3.999999999940941908e-01LF,
               Lg3 = 2.857142874366239149e-01LF, Lg4 = 2.222219843214978396e-01LF,
               Lg5 = 1.818357216161805012e-01LF, Lg6 = 1.531383769920937332e-01LF,
               Lg7 = 1.479819860511658591e-01LF;
  precise double x = xIn;
  int hx = int(highWord(x));
  int k = 0;
  if (hx < 0x00100000) {  // x < 2^-1022
    if (((hx & 0x7fffffff) | int(lowWord(x))) == 0) return fromWords(0xfff00000u, 0u);  // -inf
    if (hx < 0) return fromWords(0x7ff80000u, 0u);                                     // NaN
    k -= 54;
    x *= 18014398509481984.0LF;  // 2^54: subnormal scaled up
    hx = int(highWord(x));
  }
  if (hx >= 0x7ff00000) {
    precise double same = x + x;
    return same;
  }
  k += (hx >> 20) - 1023;
  hx &= 0x000fffff;
  int i = (hx + 0x95f64) & 0x100000;
  x = fromWords(uint(hx | (i ^ 0x3ff00000)), lowWord(x));  // x or x/2 in [sqrt(2)/2, sqrt(2))
  k += (i >> 20);
  precise double f = x - 1.0LF;
  precise double dk = double(k);
  precise double result;
  if ((0x000fffff & (2 + hx)) < 3) {  // |f| < 2^-20
    if (f == 0.0LF) {
      if (k == 0) return 0.0LF;
      result = dk * kLn2Hi + dk * kLn2Lo;
      return result;
    }
    precise double R = f * f * (0.5LF - 0.33333333333333333LF * f);
    if (k == 0)
      result = f - R;
    else
      result = dk * kLn2Hi - ((R - dk * kLn2Lo) - f);
    return result;
  }
  precise double s = f / (2.0LF + f);
  precise double z = s * s;
  i = hx - 0x6147a;
  precise double w = z * z;
  int j = 0x6b851 - hx;
  precise double t1 = w * (Lg2 + w * (Lg4 + w * Lg6));
  precise double t2 = z * (Lg1 + w * (Lg3 + w * (Lg5 + w * Lg7)));
  i |= j;
  precise double R = t2 + t1;
  if (i > 0) {
    precise double hfsq = 0.5LF * f * f;
    if (k == 0)
      result = f - (hfsq - s * (hfsq + R));
    else
      result = dk * kLn2Hi - ((hfsq - (s * (hfsq + R) + dk * kLn2Lo)) - f);
  } else {
    if (k == 0)
      result = f - s * (f - R);
    else
      result = dk * kLn2Hi - ((s * (f - R) - dk * kLn2Lo) - f);
  }
  return result;
}

// Exponential (fdlibm e_exp.c); 0 below -745.13, +inf above 709.78.
double fsExp(double xIn) {
  const double P1 = 1.66666666666666019037e-01LF, P2 = -2.77777777770155933842e-03LF,
               P3 = 6.61375632143793436117e-05LF, P4 = -1.65339022054652515390e-06LF,
               P5 = 4.13813679705723846039e-08LF;
  const double invln2 = 1.44269504088896338700e+00LF;
  precise double x = xIn;
  uint hx = highWord(x);
  int xsb = int(hx >> 31);
  hx &= 0x7fffffffu;
  if (hx >= 0x40862E42u) {  // |x| >= 709.78...
    if (hx >= 0x7ff00000u) {
      if (((hx & 0xfffffu) | lowWord(x)) != 0u) {
        precise double nan = x + x;
        return nan;
      }
      return xsb == 0 ? x : 0.0LF;
    }
    if (x > 7.09782712893383973096e+02LF) return fromWords(0x7ff00000u, 0u);
    if (x < -7.45133219101941108420e+02LF) return 0.0LF;
  }
  precise double hi = 0.0LF, lo = 0.0LF;
  int k = 0;
  if (hx > 0x3fd62e42u) {    // |x| > 0.5 ln2
    if (hx < 0x3FF0A2B2u) {  // and |x| < 1.5 ln2
      hi = xsb == 0 ? x - kLn2Hi : x + kLn2Hi;
      lo = xsb == 0 ? kLn2Lo : -kLn2Lo;
      k = 1 - xsb - xsb;
    } else {
      precise double kf = invln2 * x + (xsb == 0 ? 0.5LF : -0.5LF);
      k = int(kf);  // truncation, as C's (int)
      precise double t = double(k);
      hi = x - t * kLn2Hi;  // exact
      lo = t * kLn2Lo;
    }
    x = hi - lo;
  } else if (hx < 0x3e300000u) {  // |x| < 2^-28
    precise double tiny = 1.0LF + x;
    return tiny;
  }
  precise double t = x * x;
  precise double c = x - t * (P1 + t * (P2 + t * (P3 + t * (P4 + t * P5))));
  precise double y;
  if (k == 0) {
    y = 1.0LF - ((x * c) / (c - 2.0LF) - x);
    return y;
  }
  y = 1.0LF - ((lo - (x * c) / (2.0LF - c)) - hi);
  if (k >= -1021) return fromWords(highWord(y) + (uint(k) << 20), lowWord(y));
  precise double scaled = fromWords(highWord(y) + (uint(k + 1000) << 20), lowWord(y)) *
                          9.33263618503218878990e-302LF;  // 2^-1000
  return scaled;
}

// cos(x + y) for |x| <= pi/4, y the tail of x (fdlibm k_cos.c).
double kernelCos(double x, double y) {
  const double C1 = 4.16666666666666019037e-02LF, C2 = -1.38888888888741095749e-03LF,
               C3 = 2.48015872894767294178e-05LF, C4 = -2.75573143513906633035e-07LF,
               C5 = 2.08757232129817482790e-09LF, C6 = -1.13596475577881948265e-11LF;
  uint ix = highWord(x) & 0x7fffffffu;
  if (ix < 0x3e400000u && int(x) == 0) return 1.0LF;  // |x| < 2^-27
  precise double z = x * x;
  precise double r = z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
  precise double result;
  if (ix < 0x3FD33333u) {  // |x| < 0.3
    result = 1.0LF - (0.5LF * z - (z * r - x * y));
  } else {
    precise double qx = ix > 0x3fe90000u ? 0.28125LF : fromWords(ix - 0x00200000u, 0u);  // |x|/4, low word 0
    precise double hz = 0.5LF * z - qx;
    precise double a = 1.0LF - qx;
    result = a - (hz - (z * r - x * y));
  }
  return result;
}

// sin(x + y) for |x| <= pi/4, y the tail of x (fdlibm k_sin.c with iy = 1).
double kernelSin(double x, double y) {
  const double S1 = -1.66666666666666324348e-01LF, S2 = 8.33333333332248946124e-03LF,
               S3 = -1.98412698298579493134e-04LF, S4 = 2.75573137070700676789e-06LF,
               S5 = -2.50507602534068634195e-08LF, S6 = 1.58969099521155010221e-10LF;
  uint ix = highWord(x) & 0x7fffffffu;
  if (ix < 0x3e400000u && int(x) == 0) return x;  // |x| < 2^-27
  precise double z = x * x;
  precise double v = z * x;
  precise double r = S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)));
  precise double result = x - ((z * (0.5LF * y - v * r) - y) - v * S1);
  return result;
}

// Cosine (fdlibm s_cos.c) for |x| < 2^19·pi/2 (the camera's arguments are 2·pi·u, u in (0, 1));
// NaN beyond, where fdlibm would need its Payne-Hanek reduction.
double fsCos(double xIn) {
  const double invpio2 = 6.36619772367581382433e-01LF;
  const double pio2_1 = 1.57079632673412561417e+00LF, pio2_1t = 6.07710050650619224932e-11LF;
  const double pio2_2 = 6.07710050630396597660e-11LF, pio2_2t = 2.02226624879595063154e-21LF;
  const double pio2_3 = 2.02226624871116645580e-21LF, pio2_3t = 8.47842766036889956997e-32LF;
  precise double x = xIn;
  uint hx = highWord(x);
  uint ix = hx & 0x7fffffffu;
  if (ix <= 0x3fe921fbu) return kernelCos(x, 0.0LF);  // |x| ~<= pi/4
  if (ix > 0x413921fbu) return fromWords(0x7ff80000u, 0u);
  // e_rem_pio2.c, medium size: x = n·pi/2 + (y0 + y1) with pi/2 in three 33-bit pieces.
  precise double t = abs(x);
  precise double nf = t * invpio2 + 0.5LF;
  int n = int(nf);
  precise double fn = double(n);
  precise double r = t - fn * pio2_1;
  precise double w = fn * pio2_1t;  // 1st round good to 85 bits
  precise double y0 = r - w;
  int j = int(ix >> 20);
  int i = j - int((highWord(y0) >> 20) & 0x7ffu);
  if (i > 16) {  // 2nd iteration, good to 118 bits
    precise double t2 = r;
    w = fn * pio2_2;
    r = t2 - w;
    w = fn * pio2_2t - ((t2 - r) - w);
    y0 = r - w;
    i = j - int((highWord(y0) >> 20) & 0x7ffu);
    if (i > 49) {  // 3rd iteration, 151 bits
      precise double t3 = r;
      w = fn * pio2_3;
      r = t3 - w;
      w = fn * pio2_3t - ((t3 - r) - w);
      y0 = r - w;
    }
  }
  precise double y1 = (r - y0) - w;
  if (int(hx) < 0) {  // cos is even, but follow fdlibm: reduce -x as x
    y0 = -y0;
    y1 = -y1;
    n = -n;
  }
  precise double result;
  switch (n & 3) {
    case 0: result = kernelCos(y0, y1); break;
    case 1: result = -kernelSin(y0, y1); break;
    case 2: result = -kernelCos(y0, y1); break;
    default: result = kernelSin(y0, y1); break;
  }
  return result;
}
