#!/usr/bin/python3
"""Opens a particles.vtu of ours with meshio (Debian's, /usr/bin/python3) and checks points,
vertex cells, every array with its dtype and values, and the field data."""
import os
import subprocess
import sys
import tempfile

import meshio
import numpy as np


def main():
    writer = sys.argv[1]
    # 7 particles in one zlib block; 500,000 (arrays of 0.5 to 6 MB, in blocks of 4 MB)
    # deflated in chunks on 4 threads, each block still one zlib stream.
    for n, threads in ((7, 1), (500000, 4)):
        check(writer, n, threads)
    print("meshio read points, vertex cells, U p rho type id and TimeValue dp h dimension"
          " (7 particles, and 500,000 compressed on 4 threads)")


def check(writer, n, threads):
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "0.25", "particles.vtu")
        subprocess.run([writer, path, str(n), str(threads)], check=True)
        mesh = meshio.read(path)
        i = np.arange(n)

        assert mesh.points.dtype == np.float32, mesh.points.dtype
        expected = np.stack([i / 8.0, 2 * i / 8.0, -i / 8.0], axis=1).astype(np.float32)
        assert mesh.points.shape == (n, 3), mesh.points.shape
        assert np.array_equal(mesh.points, expected), mesh.points

        assert len(mesh.cells) == 1 and mesh.cells[0].type == "vertex", mesh.cells
        assert np.array_equal(mesh.cells[0].data.ravel(), i), mesh.cells[0].data

        pd = mesh.point_data
        assert set(pd) == {"U", "p", "rho", "type", "id"}, set(pd)
        assert pd["U"].dtype == np.float32 and pd["U"].shape == (n, 3)
        assert np.array_equal(pd["U"], np.stack([0.5 * i, -0.25 + 0 * i, 1 + 0 * i], axis=1).astype(np.float32))
        assert pd["p"].dtype == np.float32 and np.array_equal(pd["p"], (100.0 * i).astype(np.float32))
        assert pd["rho"].dtype == np.float32 and np.array_equal(pd["rho"], (1000.0 + i).astype(np.float32))
        assert pd["type"].dtype == np.int32 and np.array_equal(pd["type"], i % 2)
        assert pd["id"].dtype == np.int64 and np.array_equal(pd["id"], 10**10 + i)

        fd = mesh.field_data
        for key, value in (("TimeValue", 0.25), ("dp", 0.01), ("h", 0.0115), ("dimension", 3)):
            assert key in fd, (key, sorted(fd))
            assert np.asarray(fd[key]).ravel()[0] == value, (key, fd[key])


if __name__ == "__main__":
    main()
