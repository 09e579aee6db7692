#!/usr/bin/python3
"""After a tutorial's Allrun: renderParticles drew every written time of particles.vtu.series
into postProcessing/images/<time>.png, each holding water-coloured pixels, the first and the
last differ, and animation.mp4 (animation.png without ffmpeg) has one frame per time.
Usage: checkPictures.py CASE"""

import json
import os
import shutil
import subprocess
import sys

import numpy


def pixels(file):
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkIOImage import vtkPNGReader
    r = vtkPNGReader()
    r.SetFileName(file)
    r.Update()
    w, h, _ = r.GetOutput().GetDimensions()
    return vtk_to_numpy(r.GetOutput().GetPointData().GetScalars()).reshape(h, w, -1)[:, :, :3].astype(int)


def main(case):
    with open(os.path.join(case, "particles.vtu.series")) as f:
        names = [os.path.dirname(e["name"]) for e in json.load(f)["files"]]
    images = os.path.join(case, "postProcessing", "images")
    pictures = []
    for name in names:
        file = os.path.join(images, name + ".png")
        assert os.path.isfile(file), "no picture of time %s: %s" % (name, file)
        img = pixels(file)
        water = numpy.mean((img[:, :, 2] - img[:, :, 0] > 50) & (img[:, :, 2] > img[:, :, 1]))
        assert water > 0.01, "%s: %.4f of the pixels are water-coloured" % (file, water)
        pictures.append(img)
    assert pictures[0].shape == pictures[-1].shape
    changed = numpy.mean(numpy.any(pictures[0] != pictures[-1], axis=2))
    assert changed > 0.01, "the first and last pictures differ in %.4f of their pixels" % changed
    mp4 = os.path.join(images, "animation.mp4")
    if os.path.exists(mp4) and shutil.which("ffprobe"):
        out = subprocess.run(["ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0", "-show_entries",
                              "stream=nb_read_frames", "-of", "csv=p=0", mp4], stdout=subprocess.PIPE,
                             universal_newlines=True, check=True).stdout
        assert int(out.strip()) == len(names), "animation.mp4 has %s frames for %d times" % (out.strip(), len(names))
    else:
        assert os.path.exists(os.path.join(images, "animation.png")), "no animation in " + images
    print("%d pictures, %.0f%% of the pixels changed from the first to the last, one animation frame a time"
          % (len(names), 100 * changed))


if __name__ == "__main__":
    main(sys.argv[1])
