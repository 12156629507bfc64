"""Replay a run's logged states in MuJoCo's offscreen renderer and encode a video.

    python -m qsls.animate RUN_DIR [--out flight.mp4] [--fps 30] [--speed 1] [--size 1280x720]
                                   [--camera follow|fixed] [--start S] [--end S]

(`qsls animate` runs this.) ``RUN_DIR`` is what ``qsls run`` writes: ``scenario.json`` (the
scenario flown, every default written out) and ``timeseries.csv``. The picture is the MJCF the
MuJoCo plant flies (generated from the run's own parameters, tether offset included) with the
logged quadrotor pose and load position placed into its bodies, so it works for every plant's
log. Between logged samples (every control step, or every ``--log-every``-th) positions are
interpolated linearly and attitudes by normalised linear interpolation of the quaternions. The
reference path is drawn as a dotted line, the load's last seconds as a fading trail; the time
and the load error are written on each frame. Output by extension: ``.mp4`` (H.264), ``.webm``
(VP9), ``.gif``; encoded by the ffmpeg of the ``imageio-ffmpeg`` wheel.

Headless rendering needs an OpenGL context: ``MUJOCO_GL=egl`` (set it before Python starts;
``qsls animate`` does) with Mesa's
EGL (Debian: ``libegl1 libegl-mesa0 libgl1-mesa-dri``). Without one the command says what is
missing and exits with 2, as it does for any bad input.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time
from pathlib import Path
from typing import Dict, Optional, Tuple

# before mujoco is imported (`import qsls` imports it: `qsls animate` sets it for the child)
os.environ.setdefault("MUJOCO_GL", "egl")

import numpy as np  # noqa: E402

EXIT_BAD_INPUT = 2
GL_HELP = ("MuJoCo's offscreen renderer needs an OpenGL context: with MUJOCO_GL=egl, Mesa's EGL "
           "(Debian packages libegl1 libegl-mesa0 libgl1-mesa-dri)")
TRAIL_S = 2.0  # the load's trail [s]
TRAIL_SEGMENTS = 24
PATH_POINTS = 120  # dots of the reference path
SKY = ('<texture type="skybox" builtin="gradient" rgb1="0.55 0.7 0.85" rgb2="0.1 0.12 0.16" '
       'width="256" height="256"/>')


class AnimateError(ValueError):
    """Bad input or a missing capability, said in words; `main` exits 2 with it."""


def read_run(run_dir: Path) -> Tuple[dict, Dict[str, np.ndarray]]:
    scenario_file, series_file = run_dir / "scenario.json", run_dir / "timeseries.csv"
    if not series_file.exists():
        raise AnimateError(f"{series_file} is missing: RUN_DIR must be a folder `qsls run` wrote")
    if not scenario_file.exists():
        raise AnimateError(f"{scenario_file} is missing: the run is older than `qsls animate`; "
                           "fly it again with `qsls run`")
    scenario = json.loads(scenario_file.read_text())
    with open(series_file) as f:  # the header alone; loadtxt reads the rows
        header = f.readline().rstrip("\n").split(",")
    table = np.loadtxt(series_file, delimiter=",", skiprows=1, ndmin=2)
    series = {name: table[:, i] for i, name in enumerate(header)}
    needed = ["t_s", "q_quad_w_1"] + [f"{b}_{a}_m" for b in ("p_quad", "p_load", "p_d") for a in "xyz"]
    missing = [n for n in needed if n not in series]
    if missing:
        raise AnimateError(f"{series_file} lacks the columns {', '.join(missing)}: fly it again "
                           "with this `qsls run`")
    if len(series["t_s"]) < 2:
        raise AnimateError(f"{series_file} has fewer than two samples: nothing to replay")
    return scenario, series


def flip(p: np.ndarray) -> np.ndarray:
    """Paper frame (z down) to MuJoCo's (z up): a rotation by pi about x (mujoco_plant/src/frame.rs)."""
    return p * np.array([1.0, -1.0, -1.0])


def flip_quat(q: np.ndarray) -> np.ndarray:
    """The attitude quaternion [w, x, y, z] between the frames: C q C with C = pi about x."""
    return q * np.array([1.0, 1.0, -1.0, -1.0])


class Replay:
    """The logged states at any time, interpolated."""

    def __init__(self, series: Dict[str, np.ndarray]):
        self.t = series["t_s"]
        vec = lambda b: np.stack([series[f"{b}_{a}_m"] for a in "xyz"], axis=1)  # noqa: E731
        self.p_quad, self.p_load, self.p_d = vec("p_quad"), vec("p_load"), vec("p_d")
        self.q = np.stack([series[f"q_quad_{a}_1"] for a in "wxyz"], axis=1)
        self.error = series.get("load_error_m", np.linalg.norm(self.p_load - self.p_d, axis=1))

    def at(self, t: float):
        i = int(np.clip(np.searchsorted(self.t, t, side="right") - 1, 0, len(self.t) - 2))
        a = float(np.clip((t - self.t[i]) / (self.t[i + 1] - self.t[i]), 0.0, 1.0))
        mix = lambda x: (1 - a) * x[i] + a * x[i + 1]  # noqa: E731
        q0, q1 = self.q[i], self.q[i + 1]
        q = (1 - a) * q0 + a * (q1 if q0 @ q1 >= 0 else -q1)
        return mix(self.p_quad), mix(self.p_load), q / np.linalg.norm(q), float(mix(self.error))


def encoder(out: Path, size: Tuple[int, int], fps: float):
    import imageio_ffmpeg

    ext = out.suffix.lower()
    if ext == ".mp4":
        kw = dict(codec="libx264", pix_fmt_out="yuv420p", output_params=["-crf", "23"])
    elif ext == ".webm":
        kw = dict(codec="libvpx-vp9", pix_fmt_out="yuv420p", output_params=["-b:v", "0", "-crf", "35"])
    elif ext == ".gif":
        kw = dict(codec="gif", pix_fmt_out="pal8", output_params=[
            "-filter_complex", "split[a][b];[a]palettegen=stats_mode=diff[p];[b][p]paletteuse=dither=bayer"])
    else:
        raise AnimateError(f"--out {out}: the video's extension must be .mp4, .webm or .gif")
    w = imageio_ffmpeg.write_frames(str(out), size, fps=fps, macro_block_size=1, quality=None,
                                    ffmpeg_log_level="error", **kw)
    w.send(None)  # start ffmpeg
    return w


def add_marker(scene, kind, pos, size, rgba, frm=None):
    import mujoco

    if scene.ngeom >= scene.maxgeom:
        return
    g = scene.geoms[scene.ngeom]
    if frm is None:
        mujoco.mjv_initGeom(g, kind, np.array(size, float), np.asarray(pos, float),
                            np.eye(3).flatten(), np.asarray(rgba, np.float32))
    else:
        mujoco.mjv_initGeom(g, kind, np.zeros(3), np.zeros(3), np.eye(3).flatten(),
                            np.asarray(rgba, np.float32))
        mujoco.mjv_connector(g, kind, size[0], np.asarray(frm, float), np.asarray(pos, float))
    scene.ngeom += 1


def render(run_dir, out=None, fps: float = 30.0, speed: float = 1.0, size=(1280, 720),
           camera: str = "follow", start: Optional[float] = None, end: Optional[float] = None) -> dict:
    """Write the video of the run in ``run_dir`` (from ``start`` to ``end`` [s], default the
    whole log); returns what was written (frames, rendering speed)."""
    run_dir = Path(run_dir)
    out = Path(out) if out else run_dir / "flight.mp4"
    width, height = size
    if not (16 <= width <= 3840 and 16 <= height <= 2160):
        raise AnimateError(f"--size {width}x{height}: each side must be 16 to 3840 x 2160 pixels")
    if not (np.isfinite(fps) and 1 <= fps <= 120):
        raise AnimateError(f"--fps {fps}: must be 1 to 120")
    if not (np.isfinite(speed) and 0.01 <= speed <= 100):
        raise AnimateError(f"--speed {speed}: must be 0.01 to 100")
    if camera not in ("follow", "fixed"):
        raise AnimateError(f"--camera {camera}: must be follow or fixed")
    scenario, series = read_run(run_dir)
    replay = Replay(series)

    try:
        import mujoco
    except Exception as e:  # noqa: BLE001 - an import error names what is missing
        raise AnimateError(f"cannot load MuJoCo for rendering ({e}); {GL_HELP}") from e
    from PIL import Image, ImageDraw

    from . import _qsls

    try:
        model_xml, scene_xml = _qsls.mjcf(scenario)
    except _qsls.Error as e:
        raise AnimateError(f"{run_dir / 'scenario.json'}: {e}") from e
    with tempfile.TemporaryDirectory(prefix="qsls-animate-") as tmp:
        (Path(tmp) / "qsls.xml").write_text(model_xml)
        # the plant's scene, with a sky and a frame buffer as large as the video
        scene_text = scene_xml.replace('offwidth="1280" offheight="720"',
                                       f'offwidth="{max(width, 1280)}" offheight="{max(height, 720)}"')
        scene_text = scene_text.replace("<asset>", "<asset>\n    " + SKY, 1)
        (Path(tmp) / "scene.xml").write_text(scene_text)
        model = mujoco.MjModel.from_xml_path(str(Path(tmp) / "scene.xml"))
    data = mujoco.MjData(model)
    quad_q = model.jnt_qposadr[model.joint("quad_free").id]
    load_q = model.jnt_qposadr[model.joint("load_free").id]
    try:
        renderer = mujoco.Renderer(model, height, width)
    except Exception as e:  # noqa: BLE001 - MuJoCo raises several kinds when GL is missing
        raise AnimateError(f"no OpenGL context ({type(e).__name__}: {e}); {GL_HELP}") from e

    cam = mujoco.MjvCamera()
    cam.type = mujoco.mjtCamera.mjCAMERA_FREE
    path_mj = flip(replay.p_d)
    centre = 0.5 * (path_mj.min(axis=0) + path_mj.max(axis=0))
    span = float(np.max(path_mj.max(axis=0) - path_mj.min(axis=0)))
    ell = float(scenario["plant"]["model"]["ell"])
    cam.azimuth, cam.elevation = 135.0, -15.0
    cam.distance = max(2.0, 1.6 * span + 1.5 * ell) if camera == "fixed" else 0.8 + 1.2 * ell
    dots = path_mj[np.linspace(0, len(path_mj) - 1, min(PATH_POINTS, len(path_mj))).astype(int)]

    t0 = float(replay.t[0]) if start is None else float(start)
    t1 = float(replay.t[-1]) if end is None else float(end)
    if not (replay.t[0] <= t0 < t1 <= replay.t[-1] + 1e-9):
        raise AnimateError(f"--start {t0} / --end {t1}: must be increasing and inside the log "
                           f"[{replay.t[0]:g}, {replay.t[-1]:g}] s")
    frames = int(np.floor((t1 - t0) / speed * fps + 1e-9)) + 1
    writer = encoder(out, (width, height), fps)
    started = time.perf_counter()
    try:
        for k in range(frames):
            t = t0 + k * speed / fps
            p_quad, p_load, q, error = replay.at(t)
            data.qpos[quad_q:quad_q + 3] = flip(p_quad)
            data.qpos[quad_q + 3:quad_q + 7] = flip_quat(q)
            data.qpos[load_q:load_q + 3] = flip(p_load)
            data.qpos[load_q + 3:load_q + 7] = [1.0, 0.0, 0.0, 0.0]
            mujoco.mj_forward(model, data)
            cam.lookat[:] = centre if camera == "fixed" else flip(0.5 * (p_load + p_quad))
            renderer.update_scene(data, camera=cam)
            scene = renderer.scene
            scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = 0  # software GL: keep it cheap
            scene.flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = 0
            for p in dots:
                add_marker(scene, mujoco.mjtGeom.mjGEOM_SPHERE, p, [0.008, 0, 0], [0.1, 0.7, 0.2, 0.9])
            trail_t = np.linspace(max(replay.t[0], t - TRAIL_S), t, TRAIL_SEGMENTS + 1)
            trail = [flip(replay.at(s)[1]) for s in trail_t]
            for j in range(1, len(trail)):
                fade = j / len(trail)
                add_marker(scene, mujoco.mjtGeom.mjGEOM_CAPSULE, trail[j], [0.006 * (0.3 + fade)],
                           [0.9, 0.3, 0.2, 0.15 + 0.7 * fade], frm=trail[j - 1])
            pixels = renderer.render()
            image = Image.fromarray(pixels)
            draw = ImageDraw.Draw(image)
            text = f"t = {t:6.2f} s    load error {100 * error:6.2f} cm    {scenario.get('name', '')}"
            draw.rectangle([0, 0, width, max(18, height // 24)], fill=(255, 255, 255))
            draw.text((8, 2), text, fill=(0, 0, 0))
            writer.send(np.ascontiguousarray(np.asarray(image)))
    finally:
        writer.close()
        renderer.close()
    seconds = time.perf_counter() - started
    return {"out": str(out), "frames": frames, "fps": fps, "size": [width, height],
            "render_seconds": seconds, "frames_per_second": frames / seconds}


def parse_size(text: str) -> Tuple[int, int]:
    try:
        w, h = text.lower().split("x")
        return int(w), int(h)
    except ValueError:
        raise AnimateError(f"--size {text}: must be WIDTHxHEIGHT, e.g. 1280x720") from None


def main(argv: Optional[list] = None) -> int:
    ap = argparse.ArgumentParser(prog="qsls animate", description=__doc__.splitlines()[0])
    ap.add_argument("run_dir")
    ap.add_argument("--out", default=None, help="video file, .mp4/.webm/.gif [RUN_DIR/flight.mp4]")
    ap.add_argument("--fps", type=float, default=30.0)
    ap.add_argument("--speed", type=float, default=1.0, help="simulated seconds per video second")
    ap.add_argument("--size", default="1280x720")
    ap.add_argument("--camera", default="follow", choices=["follow", "fixed"])
    ap.add_argument("--start", type=float, default=None, help="first simulated second [start of the log]")
    ap.add_argument("--end", type=float, default=None, help="last simulated second [end of the log]")
    args = ap.parse_args(argv)
    try:
        result = render(args.run_dir, args.out, args.fps, args.speed, parse_size(args.size),
                        args.camera, args.start, args.end)
    except AnimateError as e:
        print(f"error: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    print(f"wrote {result['out']}: {result['frames']} frames at {result['fps']:g} fps, "
          f"{result['size'][0]}x{result['size'][1]}, rendered at {result['frames_per_second']:.1f} frames/s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
