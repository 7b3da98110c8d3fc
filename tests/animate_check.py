#!/usr/bin/python3
"""scripts/animate.py renders real runs into a movie that players can read.

Usage: animate_check.py MAMBOSIM SOURCE_DIR WORK_DIR

Flies the paper lemniscate (shortened to 3 s) with PID and TG-ELQR, renders 1.0 … 2.5 s of both
as an MP4 at 10 frames/s and 0.5 … 1.5 s as a GIF at 5 frames/s, and checks each with ffprobe
(codec, frame count by decoding every frame, width × height, duration), then decodes frames with
ffmpeg and checks they are not blank: most pixels are the white/grey of the figure, but each run's
colour is there (its trail, its vehicle's arms and its error line), and the vehicles move between
the first and the last frame. Bad input exits 2 and writes nothing. Exit 77 (skipped) without
ffmpeg, except under CI=true.
"""
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np

# matplotlib's default colours of the first two runs (tab:blue, tab:orange).
RUN_COLOURS = [(31, 119, 180), (255, 127, 14)]


def run(*args, ok=(0,)):
    r = subprocess.run([str(a) for a in args], capture_output=True, text=True)
    if r.returncode not in ok:
        sys.exit(f"{' '.join(map(str, args))}: exit {r.returncode}\n{r.stdout}\n{r.stderr}")
    return r


def probe(path):
    r = run("ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0", "-show_entries",
            "stream=codec_name,width,height,nb_read_frames,duration,r_frame_rate:format=duration", "-of", "json", path)
    j = json.loads(r.stdout)
    s = j["streams"][0]
    return {"codec": s["codec_name"], "width": int(s["width"]), "height": int(s["height"]),
            "frames": int(s["nb_read_frames"]), "duration": float(j["format"]["duration"])}


def frame(path, index, width, height):
    """Frame `index` (0-based) decoded to RGB, as an array height × width × 3."""
    r = subprocess.run(["ffmpeg", "-v", "error", "-i", str(path), "-vf", f"select=eq(n\\,{index})", "-frames:v", "1",
                        "-f", "rawvideo", "-pix_fmt", "rgb24", "pipe:"], capture_output=True)
    if r.returncode != 0 or len(r.stdout) != width * height * 3:
        sys.exit(f"{path}: frame {index} not decoded ({len(r.stdout)} bytes)\n{r.stderr.decode()}")
    return np.frombuffer(r.stdout, dtype=np.uint8).reshape(height, width, 3).astype(int)


def check_movie(errors, path, codec, frames, fps, width, height):
    p = probe(path)
    want = {"codec": codec, "width": width, "height": height, "frames": frames}
    for k, v in want.items():
        if p[k] != v:
            errors.append(f"{path}: {k} {p[k]}, expected {v}")
    if abs(p["duration"] - frames / fps) > 1.0 / fps + 1e-6:
        errors.append(f"{path}: {p['duration']} s long, expected {frames / fps} s")
    first, last = frame(path, 0, width, height), frame(path, frames - 1, width, height)
    for k, img in (("first", first), ("last", last)):
        light = np.mean(img.min(axis=2) > 200)
        if not 0.5 < light < 0.995:
            errors.append(f"{path}: {k} frame {100 * light:.1f} % light pixels (blank, or no figure)")
        for c, colour in enumerate(RUN_COLOURS):
            near = int(np.sum(np.abs(img - np.array(colour)).max(axis=2) < 60))
            if near < 40:
                errors.append(f"{path}: {k} frame has {near} pixels of run {c + 1}'s colour {colour}")
    moved = int(np.sum(np.abs(first - last).max(axis=2) > 60))
    if moved < 200:
        errors.append(f"{path}: the first and last frames differ in {moved} pixels only (nothing moves)")
    return p


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    mambosim, src, work = Path(sys.argv[1]), Path(sys.argv[2]), Path(sys.argv[3])
    if shutil.which("ffmpeg") is None or shutil.which("ffprobe") is None:
        if os.environ.get("CI") == "true":
            sys.exit("ffmpeg/ffprobe not found (scripts/setup-deps installs Debian's ffmpeg)")
        print("skipped: no ffmpeg")
        return 77
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    animate = src / "scripts" / "animate.py"
    runs = []
    for c in ("pid", "tgelqr"):
        d = work / c
        run(mambosim, "run", src / "scenarios" / "paper_lemniscate.yaml", "--controller", c, "--set", "duration=3",
            "--out", d)
        runs.append(d)
    errors = []

    mp4 = work / "flight.mp4"
    r = run("/usr/bin/python3", animate, *runs, "--out", mp4, "--start", "1", "--end", "2.5", "--fps", "10",
            "--size", "6.4x3.6", "--dpi", "100")
    print(r.stdout.strip())
    p = check_movie(errors, mp4, "h264", 16, 10, 640, 360)  # t = 1.0, 1.1, …, 2.5
    print(f"{mp4.name}: {p}")

    gif = work / "flight.gif"
    r = run("/usr/bin/python3", animate, *runs, "--out", gif, "--start", "0.5", "--end", "1.5", "--fps", "5",
            "--size", "4.8x2.7", "--dpi", "100", "--label", "PID", "--label", "TG-ELQR")
    print(r.stdout.strip())
    p = check_movie(errors, gif, "gif", 6, 5, 480, 270)  # t = 0.5, 0.7, …, 1.5
    print(f"{gif.name}: {p}")

    # Bad input: exit 2, a message, nothing written.
    for args, says in (([runs[0], "--out", work / "x.avi"], ".mp4 or .gif"),
                       ([work / "nowhere", "--out", work / "x.mp4"], "not a run directory"),
                       ([runs[0], "--out", work / "x.mp4", "--start", "5"], "--start"),
                       ([runs[0], "--out", work / "x.mp4", "--fps", "0"], "--fps"),
                       ([runs[0], runs[1], "--out", work / "x.mp4", "--label", "one"], "--label"),
                       ([runs[0], "--out", work / "x.mp4", "--size", "6.41x3.6"], "even")):
        r = run("/usr/bin/python3", animate, *args, ok=(2,))
        if says not in r.stderr:
            errors.append(f"animate.py {' '.join(map(str, args))}: stderr {r.stderr!r} does not say {says!r}")
    left = sorted(p.name for p in work.iterdir() if p.name.startswith("x.") or ".part" in p.name)
    if left:
        errors.append(f"bad input left files behind: {left}")

    if errors:
        print("\n".join(errors), file=sys.stderr)
        return 1
    print("animate: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
