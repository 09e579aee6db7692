"""An animation of the pictures: MP4 (H.264) through Debian's ffmpeg, else an animated PNG
written here (APNG: the pictures' own PNG data in fdAT chunks, no other tool needed)."""

import os
import shutil
import struct
import subprocess
import tempfile
import zlib


class AnimationError(Exception):
    pass


def _chunks(data, file):
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise AnimationError("%s is not a PNG file" % file)
    at, out = 8, []
    while at + 8 <= len(data):
        length, kind = struct.unpack(">I4s", data[at:at + 8])
        out.append((kind, data[at + 8:at + 8 + length]))
        at += 12 + length
    return out


def _chunk(kind, body):
    return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF)


def write_apng(pictures, file, frame_rate):
    """One frame per picture, all of the first picture's size, shown 1/frame_rate s each."""
    out = [b"\x89PNG\r\n\x1a\n"]
    header = None
    sequence = 0
    delay = max(1, int(round(1000.0 / frame_rate)))
    for index, picture in enumerate(pictures):
        with open(picture, "rb") as f:
            chunks = _chunks(f.read(), picture)
        ihdr = next(body for kind, body in chunks if kind == b"IHDR")
        if header is None:
            header = ihdr
            out.append(_chunk(b"IHDR", ihdr))
            out.append(_chunk(b"acTL", struct.pack(">II", len(pictures), 0)))
        elif ihdr != header:
            raise AnimationError("%s differs in size or colour type from %s" % (picture, pictures[0]))
        width, height = struct.unpack(">II", ihdr[:8])
        out.append(_chunk(b"fcTL", struct.pack(">IIIIIHHBB", sequence, width, height, 0, 0, delay, 1000, 0, 0)))
        sequence += 1
        for kind, body in chunks:
            if kind != b"IDAT":
                continue
            if index == 0:
                out.append(_chunk(b"IDAT", body))
            else:
                out.append(_chunk(b"fdAT", struct.pack(">I", sequence) + body))
                sequence += 1
    out.append(_chunk(b"IEND", b""))
    _write_atomic(file, b"".join(out))


def _write_atomic(file, data):
    temporary = "%s.tmp%d" % (file, os.getpid())
    with open(temporary, "wb") as f:
        f.write(data)
    os.replace(temporary, file)


def write_mp4(pictures, file, frame_rate, ffmpeg):
    with tempfile.TemporaryDirectory(prefix="renderParticles-") as frames:
        for i, picture in enumerate(pictures):
            os.symlink(os.path.abspath(picture), os.path.join(frames, "%06d.png" % i))
        temporary = "%s.tmp%d.mp4" % (file, os.getpid())
        run = subprocess.run([ffmpeg, "-nostdin", "-y", "-loglevel", "error", "-framerate", "%g" % frame_rate,
                              "-i", os.path.join(frames, "%06d.png"), "-c:v", "libx264", "-pix_fmt", "yuv420p",
                              "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-r", "%g" % frame_rate,
                              "-movflags", "+faststart", temporary],
                             stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True)
        if run.returncode != 0:
            if os.path.exists(temporary):
                os.unlink(temporary)
            raise AnimationError("ffmpeg failed:\n" + run.stdout.strip()[-2000:])
        os.replace(temporary, file)


def write(pictures, folder, frame_rate, form):
    """Writes folder/animation.mp4 (form mp4, or auto with ffmpeg) or folder/animation.png;
    returns the file."""
    ffmpeg = shutil.which("ffmpeg")
    if form == "mp4" and ffmpeg is None:
        raise AnimationError("-animationFormat mp4 needs ffmpeg (Debian's ffmpeg)")
    if form == "mp4" or (form == "auto" and ffmpeg is not None):
        file = os.path.join(folder, "animation.mp4")
        write_mp4(pictures, file, frame_rate, ffmpeg)
    else:
        file = os.path.join(folder, "animation.png")
        write_apng(pictures, file, frame_rate)
    return file
