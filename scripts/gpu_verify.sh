#!/bin/bash
# GPU verification for the device machine (docs/cuda.md, docs/gl.md): the CUDA tests (the pixel-integrated ones
# first), the Table 1 frame on every CUDA algorithm under both image models, the CUDA-GL and GL test
# executables, and renders of the default scene on every GPU engine against reference/cpu. Most important first:
# a run cut short by the time limit still reports them. Prepare here (git-ignored folders), then run on the
# device with carry [".bundle", ".gl"]:
#   B=build/release; /work/shared/tools/device-bundle .bundle/new $B/app/fluorosim-cli \
#     $B/tests/render/cuda/fluorosim_cuda_tests $B/tests/render/gl/fluorosim_gl_tests \
#     $B/tests/render/cuda/fluorosim_cuda_gl_tests $B/bench/fluorosim_bench
#   (and the GL dispatch packages in .gl, as the device README shows)
#   The bundle (with OpenBLAS) is over the 64 MiB carry limit: pack it, tar cJf .bundle/new.tar.xz -C .bundle new,
#   and remove .bundle/new; this script unpacks it.
#   command: bash scripts/gpu_verify.sh [SECTION...] 2>&1   (sections: pixel table1 tests gl default thick; none: all)
[ -f .bundle/new.tar.xz ] && [ ! -d .bundle/new ] && tar xJf .bundle/new.tar.xz -C .bundle
for f in .gl/*.deb; do dpkg -x $f /; done; ldconfig
source .bundle/new/env.sh
nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader
X=.bundle/new/bin
# relL2 REF FILE...: each file's relative L2 difference from REF (tifffile, where the machine has it).
relL2() {
  python3 - "$@" <<'PYEND'
import sys
import numpy as np
try:
    import tifffile
except ImportError:
    raise SystemExit("no tifffile here")
r = tifffile.imread(sys.argv[1]).astype(np.float64)
for f in sys.argv[2:]:
    a = tifffile.imread(f).astype(np.float64)
    print(f"{f.split('/')[-1]:32s} relL2 vs {sys.argv[1].split('/')[-1]} {np.linalg.norm(a-r)/np.linalg.norm(r):.2e}")
PYEND
}
sec_pixel() {
echo "=== fluorosim_cuda_tests [pixel-integrated]"
timeout 150 $X/fluorosim_cuda_tests "[pixel-integrated]" 2>&1 | tail -25; echo "rc=${PIPESTATUS[0]}"
}
sec_table1() {
echo "=== Table 1 frame (512x512, 800k), CUDA, both models (median ms of 5)"
mkdir -p /tmp/t1 && $X/fluorosim_bench --export-scenes /tmp/t1 --counts 800000 --scenes 512-1 >/dev/null
T=/tmp/t1/table1-512-1-800000.json
for m in point-lookup pixel-integrated; do
  for a in fourier gather splat; do
    [ $m = pixel-integrated ] && [ $a != fourier ] && continue
    echo "$m $a/cuda: $($X/fluorosim-cli render $T --algorithm $a --backend cuda --no-noise --image-model $m --repeat 5 --timing -o /tmp/t1/cuda-$m-$a.tif 2>&1 | tail -2 | tr "\n" " ")"
  done
  echo "$m fourier/cpu 16 threads: $($X/fluorosim-cli render $T --algorithm fourier --no-noise --image-model $m --repeat 5 --timing -o /tmp/t1/cpu-$m.tif 2>&1 | tail -2 | tr "\n" " ")"
done
for m in point-lookup pixel-integrated; do relL2 /tmp/t1/cpu-$m.tif /tmp/t1/cuda-$m-fourier.tif; done
}
sec_tests() {
echo "=== fluorosim_cuda_tests (all)"
timeout 200 $X/fluorosim_cuda_tests 2>&1 | tail -6; echo "rc=${PIPESTATUS[0]}"
}
sec_gl() {
for t in fluorosim_cuda_gl_tests fluorosim_gl_tests; do
  echo "=== $t"; timeout 150 $X/$t 2>&1 | tail -6; echo "rc=${PIPESTATUS[0]}"
done
}
sec_default() {
echo "=== default scene, both models: every GPU engine against reference/cpu"
mkdir -p /tmp/g
for m in point-lookup pixel-integrated; do
  $X/fluorosim-cli render assets/default_scene.json --algorithm reference --backend cpu --no-noise --image-model $m -o /tmp/g/ref-$m.tif 2>&1 | tail -1
  for a in gather splat fourier auto; do for be in cuda gl; do
    [ $be = gl ] && [ $a = fourier ] && continue
    $X/fluorosim-cli render assets/default_scene.json --algorithm $a --backend $be --no-noise --image-model $m -o /tmp/g/$m-$a-$be.tif 2>&1 | tail -1 | cut -c1-160
  done; done
done
for m in point-lookup pixel-integrated; do relL2 /tmp/g/ref-$m.tif /tmp/g/$m-*.tif; done
}
# Depth variance (docs/psf.md): the 512 x 512 frame of an 8 um tall cell with 800k fluorophores in water under
# oil, depth-variant and depth-invariant (its PSF at depth 4 um), fourier on CUDA and on the CPU (its threads).
sec_thick() {
echo "=== thick cell (bench/scenes/thick-cell-800k.json): depth-variant vs depth-invariant, median ms of 3"
S=bench/scenes/thick-cell-800k.json
mkdir -p /tmp/t1
for dv in true false; do
  extra=""; [ $dv = false ] && extra="--depth-variant false --depth-um 4"
  for be in cuda cpu; do
    echo "depth_variant=$dv fourier/$be: $($X/fluorosim-cli render $S --algorithm fourier --backend $be --no-noise $extra --repeat 3 --timing -o /tmp/t1/thick-$dv-$be.tif 2>&1 | tail -2 | tr "\n" " ")"
  done
done
for dv in true false; do relL2 /tmp/t1/thick-$dv-cpu.tif /tmp/t1/thick-$dv-cuda.tif; done
}
[ $# -eq 0 ] && set -- pixel table1 tests gl default thick
for s in "$@"; do sec_$s; done
