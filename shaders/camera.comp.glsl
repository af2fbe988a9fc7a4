// The camera transform of render/camera_kernel.h in GLSL (docs/gl.md, "Camera on the GPU"), after
// shaders/camera_math.glsl: one invocation per pixel of a float storage buffer, in place. A
// line-by-line port in double with the C++'s operation order, so the image equals the CPU's bit for
// bit wherever fsLog/fsExp/fsCos return the same double as the host's libm.
layout(local_size_x = 64) in;

layout(std430, binding = 0) buffer Pixels { float pixels[]; };  // row-major, the whole image

// CameraKernelParams (render/camera_kernel.h), one uniform per field.
uniform double photonsPerFluorophore, backgroundPhotons, qe, readNoiseE, emGain, gainEPerAdu, offsetAdu;
uniform double gaussianSigma, gaussianMean;
uniform int physicalNoise, bits, units;
uniform uint key0, key1, frame;
// This dispatch covers pixels [firstPixel, firstPixel + pixelCount).
uniform uint firstPixel, pixelCount;

const int kCameraPhotons = 0, kCameraElectrons = 1, kCameraAdu = 2;
const uint kCameraPurposeGaussian = 0x43414D31u, kCameraPurposeShot = 0x53484F54u;
const uint kCameraPurposeEm = 0x454D4741u, kCameraPurposeRead = 0x52454144u;
const int kCameraMaxRejections = 64;
const double kTwoPi = 6.283185307179586LF;

// CameraPixelStream: block b of a pixel's stream is philox(pixel, frame, purpose, b).
struct Stream {
  uint pixel, purpose, block;
  int word;
  uvec4 words;
};

Stream makeStream(uint pixel, uint purpose) { return Stream(pixel, purpose, 0u, 4, uvec4(0u)); }

uint nextU32(inout Stream s) {
  if (s.word == 4) {
    s.words = philox4x32(s.pixel, frame, s.purpose, s.block, key0, key1);
    s.block += 1u;
    s.word = 0;
  }
  uint v = s.words[s.word];
  s.word += 1;
  return v;
}

// Uniform in (0, 1) with 53 random bits.
double streamUniform(inout Stream s) {
  uint a = nextU32(s) >> 5;
  uint b = nextU32(s) >> 6;
  precise double r = (double(a) * 67108864.0LF + double(b) + 0.5LF) * 1.1102230246251565e-16LF;  // 2^-53
  return r;
}

// Standard normal (Box-Muller, cosine branch).
double streamNormal(inout Stream s) {
  precise double u1 = streamUniform(s);
  precise double u2 = streamUniform(s);
  precise double radius = -2.0LF * fsLog(u1);
  precise double angle = kTwoPi * u2;
  precise double r = sqrt(radius) * fsCos(angle);
  return r;
}

// Uniform in (0, 1) from 32 bits.
double uniformOpen(uint b) {
  precise double r = (double(b) + 0.5LF) * 2.3283064365386963e-10LF;  // 2^-32
  return r;
}

// log(k!): exact product below 10, Stirling's series above.
double cameraLogFactorial(double k) {
  precise double result;
  if (k < 10.0LF) {
    precise double f = 1.0LF;
    int n = int(k);
    for (int i = 2; i <= n; ++i) f *= double(i);
    result = fsLog(f);
    return result;
  }
  precise double r = 1.0LF / k;
  precise double r2 = r * r;
  precise double logK = fsLog(k);
  precise double arg = kTwoPi * k;
  precise double logArg = fsLog(arg);
  // 1/12 and 1/360 as the C++ compiler folds them.
  result = k * logK - k + 0.5LF * logArg + r * (0.08333333333333333LF - r2 * (0.002777777777777778LF - r2 / 1260.0LF));
  return result;
}

// Poisson variate: inversion below a mean of 12, PTRS above.
double cameraPoisson(double mean, inout Stream s) {
  if (!(mean > 0.0LF)) return 0.0LF;
  if (mean < 12.0LF) {
    precise double u = streamUniform(s);
    precise double negMean = -mean;
    precise double p = fsExp(negMean);
    precise double cdf = p;
    int k = 0;
    while (u > cdf && k < 120) {
      ++k;
      p *= mean / double(k);
      cdf += p;
    }
    return double(k);
  }
  precise double slam = sqrt(mean);
  precise double loglam = fsLog(mean);
  precise double b = 0.931LF + 2.53LF * slam;
  precise double a = -0.059LF + 0.02483LF * b;
  precise double invalpha = 1.1239LF + 1.1328LF / (b - 3.4LF);
  precise double vr = 0.9277LF - 3.6224LF / (b - 2.0LF);
  precise double logInvalpha = fsLog(invalpha);
  for (int it = 0; it < kCameraMaxRejections; ++it) {
    precise double u = streamUniform(s) - 0.5LF;
    precise double v = streamUniform(s);
    precise double us = 0.5LF - abs(u);
    precise double k = floor((2.0LF * a / us + b) * u + mean + 0.43LF);
    if (us >= 0.07LF && v <= vr) return k;
    if (k < 0.0LF || (us < 0.013LF && v > us)) continue;
    precise double hat = a / (us * us) + b;
    precise double lhs = fsLog(v) + logInvalpha - fsLog(hat);
    precise double rhs = -mean + k * loglam - cameraLogFactorial(k);
    if (lhs <= rhs) return k;
  }
  precise double fallback = floor(mean + 0.5LF);
  return fallback;
}

// Gamma variate, shape >= 1, scale 1 (Marsaglia and Tsang).
double cameraGamma(double shape, inout Stream s) {
  precise double d = shape - 0.3333333333333333LF;  // 1.0 / 3.0 as the C++ compiler folds it
  precise double nine = 9.0LF * d;
  precise double c = 1.0LF / sqrt(nine);
  for (int it = 0; it < kCameraMaxRejections; ++it) {
    precise double x = streamNormal(s);
    precise double v = 1.0LF + c * x;
    if (v <= 0.0LF) continue;
    v = v * v * v;
    precise double u = streamUniform(s);
    precise double x2 = x * x;
    precise double dv = d * v;
    if (u < 1.0LF - 0.0331LF * x2 * x2) return dv;
    precise double logU = fsLog(u);
    precise double logV = fsLog(v);
    precise double bound = 0.5LF * x2 + d * (1.0LF - v + logV);
    if (logU < bound) return dv;
  }
  return d;
}

// cameraPixel of render/camera_kernel.h.
double cameraPixel(double expected, uint pixel) {
  precise double photons = photonsPerFluorophore * expected + backgroundPhotons;
  precise double result = photons;
  if (units != kCameraPhotons) {
    precise double electrons = qe * photons;
    if (physicalNoise != 0) {
      Stream shot = makeStream(pixel, kCameraPurposeShot);
      electrons = cameraPoisson(electrons, shot);
      if (emGain > 1.0LF && electrons > 0.0LF) {
        Stream em = makeStream(pixel, kCameraPurposeEm);
        precise double g = cameraGamma(electrons, em);
        electrons = emGain * g;
      }
      if (readNoiseE > 0.0LF) {
        Stream read = makeStream(pixel, kCameraPurposeRead);
        precise double z = streamNormal(read);
        electrons += readNoiseE * z;
      }
    } else {
      electrons *= emGain;
    }
    if (units == kCameraElectrons)
      result = electrons;
    else
      result = electrons / gainEPerAdu + offsetAdu;
  }
  if (gaussianSigma > 0.0LF) {
    uvec4 r = philox4x32(pixel, frame, kCameraPurposeGaussian, 0u, key0, key1);
    precise double u0 = uniformOpen(r.x);
    precise double u1 = uniformOpen(r.y);
    precise double radius = -2.0LF * fsLog(u0);
    precise double angle = kTwoPi * u1;
    precise double noise = gaussianSigma * sqrt(radius) * fsCos(angle);
    result += noise;
  }
  result += gaussianMean;
  if (units == kCameraAdu && bits > 0) {
    precise double maxAdu = fromWords(uint(1023 + bits) << 20, 0u) - 1.0LF;  // ldexp(1, bits) - 1
    result = floor(result + 0.5LF);
    result = result < 0.0LF ? 0.0LF : (result > maxAdu ? maxAdu : result);
  }
  return result;
}

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= pixelCount) return;
  uint p = firstPixel + i;
  pixels[p] = float(cameraPixel(double(pixels[p]), p));
}
