#!/usr/bin/python3
"""Writes the PSF TIFF fixtures of tests/render/psf/test_psf_files.cpp (run once with Debian's python3,
which has numpy and tifffile; the files are committed so the tests need no python):

    /usr/bin/python3 tests/data/psf/make_psf_fixtures.py

Every stack holds base(i, j, k) = 1 / (1 + (i - 4)^2 + (j - 4)^2 + 2 (k - 2)^2) (float64, then float32) on
9 x 9 x 5 voxels (x, y, z), plus 10 * channel + 100 * frame in the hyperstacks, so a test can tell which
pages it got. The voxel is 65 x 65 x 100 nm in every file, written in the unit the file's name says.
"""
import os

import numpy
import tifffile

HERE = os.path.dirname(os.path.abspath(__file__))
NX, NY, NZ = 9, 9, 5


def base(nx=NX, ny=NY, nz=NZ):
    k, j, i = numpy.meshgrid(numpy.arange(nz), numpy.arange(ny), numpy.arange(nx), indexing="ij")
    v = 1.0 / (1.0 + (i - 4.0) ** 2 + (j - 4.0) ** 2 + 2.0 * (k - 2.0) ** 2)
    return v.astype(numpy.float32)  # [z, y, x]


def path(name):
    return os.path.join(HERE, name)


def imagej(name, data, per_unit, unit, spacing, axes):
    tifffile.imwrite(path(name), data, imagej=True, resolution=(1.0 / per_unit, 1.0 / per_unit),
                     metadata={"spacing": spacing, "unit": unit, "axes": axes})


def main():
    b = base()
    imagej("imagej_nm.tif", b, 65, "nm", 100, "ZYX")
    imagej("imagej_micron.tif", b, 0.065, "micron", 0.1, "ZYX")  # the image's pitch exactly (rational)
    # The micro sign: tifffile writes ImageJ descriptions as ASCII only, so these are written by hand, in UTF-8
    # and in Latin-1 (a single byte 0xB5, as Java's ImageJ writes it).
    for name, enc in (("imagej_um_utf8.tif", "utf-8"), ("imagej_um_latin1.tif", "latin-1")):
        desc = "ImageJ=1.11a\nimages=5\nslices=5\nunit=\u00b5m\nspacing=0.1\nloop=false\n"
        tifffile.imwrite(path(name), b, description=desc.encode(enc), resolution=(1 / 0.065, 1 / 0.065), resolutionunit=1,
                         metadata=None)
    imagej("imagej_um_escape.tif", b, 0.065, "\\u00B5m", 0.1, "ZYX")  # as ImageJ escapes it: \u00B5m
    imagej("imagej_mm.tif", b, 0.000065, "mm", 0.0001, "ZYX")
    # Hyperstacks: ImageJ's page order is czt (channel fastest, then slice, then frame).
    chans = numpy.stack([b + 10 * c for c in range(2)], axis=1)  # [z, c, y, x]
    imagej("imagej_2channels.tif", chans, 65, "nm", 100, "ZCYX")
    frames = numpy.stack([b + 100 * t for t in range(3)], axis=0)  # [t, z, y, x]
    imagej("imagej_3frames.tif", frames, 65, "nm", 100, "TZYX")
    both = numpy.stack([numpy.stack([b + 10 * c + 100 * t for c in range(2)], axis=1) for t in range(3)], axis=0)
    imagej("imagej_2channels_3frames.tif", both, 65, "nm", 100, "TZCYX")
    ome = {"axes": "ZYX", "PhysicalSizeX": 65, "PhysicalSizeXUnit": "nm", "PhysicalSizeY": 65,
           "PhysicalSizeYUnit": "nm", "PhysicalSizeZ": 100, "PhysicalSizeZUnit": "nm"}
    tifffile.imwrite(path("ome_nm.ome.tif"), b, ome=True, metadata=ome)
    # No unit attributes: the OME default, µm.
    tifffile.imwrite(path("ome_default_unit.ome.tif"), b, ome=True,
                     metadata={"axes": "ZYX", "PhysicalSizeX": 0.065, "PhysicalSizeY": 0.065, "PhysicalSizeZ": 0.1})
    ome2 = dict(ome, axes="CZYX")
    tifffile.imwrite(path("ome_2channels.ome.tif"), numpy.stack([b + 10 * c for c in range(2)], axis=0), ome=True,
                     metadata=ome2)
    # Tiles of 16 x 16 on 32 x 32 pages (the same formula centred at (4, 4, 2) on the larger grid).
    tiled = base(32, 32, NZ)
    tifffile.imwrite(path("ome_tiled.ome.tif"), tiled, ome=True, tile=(16, 16),
                     metadata=dict(ome, axes="ZYX"))


if __name__ == "__main__":
    main()
