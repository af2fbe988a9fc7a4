#!/usr/bin/env python3
"""Writes the small valid seed files of fuzz/corpus/<target>/ (a tetrahedron in every mesh
format, a minimal scene and lesson, a 3x3x2 float32 PSF TIFF). Run from the repository root."""
import json, os, struct

V = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
F = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]


def put(target, name, data):
    d = os.path.join("fuzz", "corpus", target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


put("obj", "tetra.obj", "".join("v %g %g %g\n" % v for v in V) + "".join("f %d %d %d\n" % tuple(i + 1 for i in f) for f in F))
put("obj", "quad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1 4//1\n")

hdr = "ply\nformat %s 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n"
put("ply", "tetra_ascii.ply", hdr % "ascii" + "".join("%g %g %g\n" % v for v in V) + "".join("3 %d %d %d\n" % f for f in F))
for endian, fmt in (("<", "binary_little_endian"), (">", "binary_big_endian")):
    body = b"".join(struct.pack(endian + "3f", *v) for v in V) + b"".join(struct.pack(endian + "B3i", 3, *f) for f in F)
    put("ply", "tetra_%s.ply" % fmt, (hdr % fmt).encode() + body)

vtk = "# vtk DataFile Version 3.0\ntetra\n%s\nDATASET POLYDATA\nPOINTS 4 float\n"
put("vtk", "tetra_ascii.vtk", vtk % "ASCII" + "".join("%g %g %g\n" % v for v in V) + "POLYGONS 4 16\n" + "".join("3 %d %d %d\n" % f for f in F))
body = b"".join(struct.pack(">3f", *v) for v in V) + ("\nPOLYGONS 4 16\n").encode() + b"".join(struct.pack(">4i", 3, *f) for f in F)
put("vtk", "tetra_binary.vtk", (vtk % "BINARY").encode() + body + b"\n")

stl = "solid t\n"
for f in F:
    stl += " facet normal 0 0 0\n  outer loop\n" + "".join("   vertex %g %g %g\n" % V[i] for i in f) + "  endloop\n endfacet\n"
put("stl", "tetra_ascii.stl", stl + "endsolid t\n")
put("stl", "tetra_binary.stl", b"binary tetra".ljust(80, b" ") + struct.pack("<I", 4) +
    b"".join(struct.pack("<12fH", 0, 0, 0, *V[f[0]], *V[f[1]], *V[f[2]], 0) for f in F))

scene = ('{"seed": 1, "image": {"width": 16, "height": 16, "pixel_um": 0.1}, "focus": {"z_um": 0},'
         ' "psf": {"model": "gaussian", "na": 1.4, "wavelength_nm": 520, "ni": 1.515, "size": [9, 9, 3], "voxel_um": [0.1, 0.1, 0.2]},'
         ' "specimens": [{"name": "b", "geometry": {"type": "sphere", "radius_um": 0.5},'
         ' "labeling": {"mode": "surface", "density_per_um2": 10}}]}')
put("scene", "bead.json", scene)
put("scene", "empty.json", '{"image": {"width": 8, "height": 8, "pixel_um": 0.1}, "specimens": []}')
put("lesson", "minimal.json", '{"title": "t", "goal": "g", "scene": %s, "steps": [{"title": "s", "text": "hello",'
    ' "set": {"focus_z_um": 0.1}}]}' % scene)



def shrink_texts(v):
    """A shipped lesson with its prose cut to one letter, so it fits libFuzzer's -max_len=4096."""
    if isinstance(v, dict):
        return {k: ("x" if k in ("goal", "text", "question", "reveal", "why", "title") and isinstance(x, str)
                    else shrink_texts(x)) for k, x in v.items()}
    if isinstance(v, list):
        return [shrink_texts(x) for x in v]
    return v


# Tasks, answers, sweeps and image differences (issue 23) from the shipped lessons that have them.
for name in ("bead-top", "widefield-vs-confocal", "enough-fluorophores", "depth-mismatch", "fiber-branching"):
    with open(os.path.join("lessons", name + ".json")) as f:
        text = json.dumps(shrink_texts(json.load(f)), separators=(",", ":"))
    if len(text) <= 4096:
        put("lesson", "task-%s.json" % name, text)

def tiff(w, h, pages, desc):
    """Little-endian uncompressed float32 multi-page TIFF, one strip per page."""
    out = bytearray(b"II*\x00\x00\x00\x00\x00")
    offsets = []
    for p in range(pages):
        data = struct.pack("<%df" % (w * h), *[(p + 1) * (i + 1) / 10.0 for i in range(w * h)])
        dpos = len(out); out += data
        dsc = desc.encode() + b"\x00"; spos = len(out); out += dsc
        rpos = len(out); out += struct.pack("<IIII", 10, 1, 10, 1)  # 10 px/um -> 0.1 um
        if len(out) % 2: out += b"\x00"
        tags = [(256, 4, 1, w), (257, 4, 1, h), (258, 3, 1, 32), (259, 3, 1, 1), (262, 3, 1, 1),
                (270, 2, len(dsc), spos), (273, 4, 1, dpos), (277, 3, 1, 1), (278, 4, 1, h),
                (279, 4, 1, len(data)), (282, 5, 1, rpos), (283, 5, 1, rpos + 8), (284, 3, 1, 1),
                (296, 3, 1, 1), (339, 3, 1, 3)]
        offsets.append(len(out))
        out += struct.pack("<H", len(tags))
        for tag, typ, cnt, val in tags:
            out += struct.pack("<HHI", tag, typ, cnt) + (struct.pack("<HH", val, 0) if typ == 3 else struct.pack("<I", val))
        out += b"\x00\x00\x00\x00"
    struct.pack_into("<I", out, 4, offsets[0])
    for a, b in zip(offsets, offsets[1:]):
        n = struct.unpack_from("<H", out, a)[0]
        struct.pack_into("<I", out, a + 2 + 12 * n, b)
    return bytes(out)


put("tiff", "psf_3x3x2.tif", tiff(3, 3, 2, "ImageJ=1.11a\nimages=2\nslices=2\nspacing=0.2\nunit=micron\n"))

# fit --data stacks, read against a 16 x 16 image of 0.1 um pixels (fuzz_stack): ImageJ and OME-XML metadata.
put("stack", "stack_16x16x2_imagej.tif",
    tiff(16, 16, 2, "ImageJ=1.11a\nimages=2\nslices=2\nspacing=0.2\nunit=micron\nfluorosim_z0_um=-0.1\n"))
ome = ('<?xml version="1.0" encoding="UTF-8"?><OME xmlns="http://www.openmicroscopy.org/Schemas/OME/2016-06">'
       '<Image ID="Image:0"><Pixels ID="Pixels:0" DimensionOrder="XYZCT" Type="float" SizeX="16" SizeY="16" SizeZ="2"'
       ' SizeC="1" SizeT="1" PhysicalSizeX="100" PhysicalSizeXUnit="nm" PhysicalSizeY="100" PhysicalSizeYUnit="nm"'
       ' PhysicalSizeZ="0.2" PhysicalSizeZUnit="\u00b5m"><Channel ID="Channel:0:0"/></Pixels></Image></OME>')
put("stack", "stack_16x16x2_ome.tif", tiff(16, 16, 2, ome))

# --fluorophores tables (fuzz_csv).
put("csv", "with_header.csv", "x_um,y_um,z_um,brightness,specimen\n0,0,0,1,0\n0.1,-0.2,0.3,2,0\n1e-3,4,5,0.5,-1\n")
put("csv", "positions_only.csv", "0,0,0\n0.5,0.5,0.5\n")
put("csv", "thunderstorm.csv", '"id","frame","x [nm]","y [nm]","z [nm]","sigma [nm]","intensity [photon]"\n'
    '1,1,100.5,-200,0,120,350\n2,1,0,0,250,130,90.5\n3,2,5000,5000,-100,110,1000\n')

# Key paths a fit's --free or a plan's --parameter names, with the value set there (fuzz_keypath: "PATH\nVALUE").
put("keypath", "position_z.txt", "specimens[0].position_um[2]\n0.25")
put("keypath", "radius.txt", "specimens[0].geometry.radius_um\n0.3")
put("keypath", "background.txt", "camera.background_photons\n5")
put("keypath", "psf_size.txt", "psf.size[0]\n11")

# Reproducers (issue 24): each must give a one-line Error, never undefined behaviour.
put("csv", "repro-float-cast-specimen.csv", "x_um,y_um,z_um,brightness,specimen\n0,0,0,1,1e20\n")
put("csv", "repro-float-out-of-range.csv", "1e300,0,0\n")
put("keypath", "repro-width-huge.txt", "image.width\n1e300")
put("tiff", "repro-hyperstack-count-overflow.tif",
    tiff(3, 3, 2, "ImageJ=1.11a\nimages=2\nchannels=65536\nframes=65536\nhyperstack=true\nunit=micron\n"))
