#!/bin/bash
# GPU verification for the device machine (docs/cuda.md, docs/gl.md): the CUDA, CUDA-GL and GL test executables,
# renders of the default scene on every GPU engine against reference/cpu, and the Table 1 frame under both image
# models. Prepare here (git-ignored folders), then run on the device with carry [".bundle", ".gl"]:
#   B=build/release; /work/shared/tools/device-bundle .bundle/new $B/app/fluorosim-cli \
#     $B/tests/render/cuda/fluorosim_cuda_tests $B/tests/render/gl/fluorosim_gl_tests \
#     $B/tests/render/cuda/fluorosim_cuda_gl_tests $B/bench/fluorosim_bench
#   (and the GL dispatch packages in .gl, as the device README shows)
#   The bundle (with OpenBLAS) is over the 64 MiB carry limit: pack it, tar cJf .bundle/new.tar.xz -C .bundle new,
#   and remove .bundle/new; this script unpacks it.
#   command: bash scripts/gpu_verify.sh 2>&1
[ -f .bundle/new.tar.xz ] && [ ! -d .bundle/new ] && tar xJf .bundle/new.tar.xz -C .bundle
for f in .gl/*.deb; do dpkg -x $f /; done; ldconfig
source .bundle/new/env.sh
nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader
cd .bundle/new/bin
for t in fluorosim_cuda_tests fluorosim_cuda_gl_tests fluorosim_gl_tests; do
  echo "=== $t"; timeout 300 ./$t 2>&1 | tail -6; echo "rc=${PIPESTATUS[0]}"
done
cd ../../..
mkdir -p /tmp/g && cp assets/default_scene.json /tmp/g/
for a in gather splat fourier auto; do
  for be in cuda gl; do
    .bundle/new/bin/fluorosim-cli render assets/default_scene.json --algorithm $a --backend $be --no-noise --image-model point-lookup -o /tmp/g/$a-$be.tif 2>&1 | tail -1
  done
done
.bundle/new/bin/fluorosim-cli render assets/default_scene.json --algorithm reference --backend cpu --no-noise --image-model point-lookup -o /tmp/g/ref.tif 2>&1 | tail -1
python3 - <<'PY'
import numpy as np, glob
try:
    import tifffile
except ImportError:
    print("no tifffile here"); raise SystemExit
r=tifffile.imread('/tmp/g/ref.tif').astype(np.float64)
for f in sorted(glob.glob('/tmp/g/*-*.tif')):
    a=tifffile.imread(f).astype(np.float64)
    print(f"{f.split('/')[-1]:20s} relL2 vs reference/cpu {np.linalg.norm(a-r)/np.linalg.norm(r):.2e}")
PY
echo "=== default scene, default model (pixel-integrated): every CUDA and GL engine against reference/cpu"
mkdir -p /tmp/p
.bundle/new/bin/fluorosim-cli render assets/default_scene.json --algorithm reference --backend cpu --no-noise -o /tmp/p/ref.tif 2>&1 | tail -1
for a in gather splat fourier auto; do for be in cuda gl; do
  [ $be = gl ] && [ $a = fourier ] && continue
  .bundle/new/bin/fluorosim-cli render assets/default_scene.json --algorithm $a --backend $be --no-noise -o /tmp/p/$a-$be.tif 2>&1 | tail -1
done; done
python3 - <<'PY2'
import numpy as np, glob
try:
    import tifffile
except ImportError:
    raise SystemExit
r=tifffile.imread('/tmp/p/ref.tif').astype(np.float64)
for f in sorted(glob.glob('/tmp/p/*-*.tif')):
    a=tifffile.imread(f).astype(np.float64)
    print(f"PI {f.split('/')[-1]:20s} relL2 vs reference/cpu {np.linalg.norm(a-r)/np.linalg.norm(r):.2e}")
PY2
echo "=== Table 1 frame, pixel-integrated vs point-lookup, fourier/cpu 16 threads (this machine)"
.bundle/new/bin/fluorosim_bench --export-scenes /tmp/t1 --counts 800000 --scenes 512-1 >/dev/null
for m in point-lookup pixel-integrated; do .bundle/new/bin/fluorosim-cli render /tmp/t1/table1-512-1-800000.json --algorithm fourier --no-noise --image-model $m --repeat 5 --timing -o /tmp/t1/$m.tif 2>&1 | tail -1; done
for m in point-lookup pixel-integrated; do .bundle/new/bin/fluorosim-cli render /tmp/t1/table1-512-1-800000.json --algorithm gather --backend gl --no-noise --image-model $m --repeat 3 --timing -o /tmp/t1/gl-$m.tif 2>&1 | tail -1; done
echo "=== Table 1 frame (512x512, 800k emitters), point-lookup, each CUDA algorithm"
for a in gather splat fourier; do .bundle/new/bin/fluorosim-cli render /tmp/t1/table1-512-1-800000.json --algorithm $a --backend cuda --no-noise --image-model point-lookup --repeat 5 --timing -o /tmp/t1/cuda-$a.tif 2>&1 | tail -1; done
echo "=== Table 1 frame, pixel-integrated, each CUDA algorithm (gather/splat: direct, slow at 800k)"
for a in fourier auto; do .bundle/new/bin/fluorosim-cli render /tmp/t1/table1-512-1-800000.json --algorithm $a --backend cuda --no-noise --image-model pixel-integrated --repeat 5 --timing -o /tmp/t1/cuda-pi-$a.tif 2>&1 | tail -1; done
python3 - <<'PY'
import numpy as np
try:
    import tifffile
except ImportError:
    raise SystemExit
r=tifffile.imread('/tmp/t1/pixel-integrated.tif').astype(np.float64)
for f in ['cuda-pi-fourier','cuda-pi-auto','gl-pixel-integrated']:
    a=tifffile.imread(f'/tmp/t1/{f}.tif').astype(np.float64)
    print(f"table1 {f:22s} relL2 vs fourier/cpu PI {np.linalg.norm(a-r)/np.linalg.norm(r):.2e}")
PY
