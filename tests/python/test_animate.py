"""`qsls animate` (and `qsls run --animate`): videos whose frame count, size and duration match
the options, read back with the encoder's own reader, whose frames change as the vehicle moves;
for an analytic and a MuJoCo run; exit 2 with a clear message without a GL context or with bad
input."""
import json
import os
import subprocess

import numpy as np
import pytest

from conftest import QSLS


def fly(tmp_path, scenario, *args):
    out = tmp_path / scenario
    subprocess.run([str(QSLS), "run", scenario, "--out", str(out), "--set", "duration_s=2",
                    "--set", "window_s=[0,2]", *args], check=True, capture_output=True)
    return out


def animate(run_dir, *args, env=None):
    return subprocess.run([str(QSLS), "animate", str(run_dir), *args], capture_output=True,
                          text=True, env=env, timeout=600)


def frames_of(video):
    import imageio_ffmpeg

    reader = imageio_ffmpeg.read_frames(str(video))
    meta = next(reader)
    w, h = meta["size"]
    return meta, [np.frombuffer(f, np.uint8).reshape(h, w, 3) for f in reader]


@pytest.mark.parametrize("scenario,plant,ext", [
    ("exp-lissajous-1.0", "analytic", ".mp4"),
    ("exp-lissajous-1.0", "mujoco", ".webm"),
    ("exp-lissajous-0.5", "rigid", ".gif"),
])
def test_the_video_has_the_frames_size_and_duration_asked_for(tmp_path, scenario, plant, ext):
    run = fly(tmp_path, scenario, "--plant", plant)
    video = tmp_path / f"flight{ext}"
    r = animate(run, "--out", str(video), "--size", "320x180", "--fps", "10", "--speed", "0.5")
    assert r.returncode == 0, r.stderr
    meta, frames = frames_of(video)
    # 2 s at half speed, 10 frames per second of video: 4 s of video, 41 frames
    assert len(frames) == 41
    assert tuple(meta["size"]) == (320, 180)
    assert meta["fps"] == pytest.approx(10.0)
    if ext != ".gif":  # the gif muxer stores no duration ffmpeg reads back the same way
        assert meta["duration"] == pytest.approx(4.1, abs=0.15)
    # the vehicle moves, so the picture changes (the overlay's clock alone is a few pixels)
    change = np.abs(frames[-1].astype(int) - frames[0].astype(int)).mean()
    assert change > 1.0, change
    assert all(f.std() > 5 for f in frames[::10])  # not blank


def test_a_thinned_log_is_interpolated_to_the_same_frames(tmp_path):
    full = fly(tmp_path, "exp-lissajous-1.0")
    thin_dir = tmp_path / "thin"
    subprocess.run([str(QSLS), "run", "exp-lissajous-1.0", "--out", str(thin_dir), "--set",
                    "duration_s=2", "--set", "window_s=[0,2]", "--log-every", "10"],
                   check=True, capture_output=True)
    for d in (full, thin_dir):
        assert animate(d, "--size", "160x90", "--fps", "5").returncode == 0
    _, a = frames_of(full / "flight.mp4")
    _, b = frames_of(thin_dir / "flight.mp4")
    assert len(a) == len(b) == 11
    # 10 ms between logged samples at 1 m/s: within a centimetre, the same picture
    assert np.abs(a[-1].astype(int) - b[-1].astype(int)).mean() < 3.0


def test_run_animate_writes_flight_mp4_beside_the_run(tmp_path):
    run = tmp_path / "r"
    r = subprocess.run([str(QSLS), "run", "hover", "--out", str(run), "--set", "duration_s=0.5",
                        "--set", "window_s=[0,0.5]", "--animate"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert json.loads((run / "scenario.json").read_text())["name"] == "hover"
    meta, frames = frames_of(run / "flight.mp4")
    assert tuple(meta["size"]) == (1280, 720) and len(frames) == 16


def test_without_a_gl_context_it_says_what_is_missing_and_exits_2(tmp_path):
    run = fly(tmp_path, "hover")
    env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
    env["MUJOCO_GL"] = "glfw"  # an on-screen context, with no display to open it on
    r = animate(run, "--size", "160x90", env=env)
    assert r.returncode == 2, r
    assert "OpenGL context" in r.stderr and "libegl1 libegl-mesa0 libgl1-mesa-dri" in r.stderr
    assert not (run / "flight.mp4").exists() or (run / "flight.mp4").stat().st_size == 0


@pytest.mark.parametrize("args,message", [
    (["--out", "x.avi"], ".mp4, .webm or .gif"),
    (["--size", "big"], "WIDTHxHEIGHT"),
    (["--size", "8x8"], "16 to 3840"),
    (["--fps", "0"], "--fps"),
    (["--speed", "nan"], "--speed"),
])
def test_bad_options_exit_2_with_a_message(tmp_path, args, message):
    run = fly(tmp_path, "hover")
    if args[0] == "--out":
        args = ["--out", str(tmp_path / args[1])]
    r = animate(run, *args)
    assert r.returncode == 2 and message in r.stderr, r


def test_a_folder_that_is_not_a_run_exits_2(tmp_path):
    r = animate(tmp_path)
    assert r.returncode == 2 and "timeseries.csv is missing" in r.stderr
    (tmp_path / "timeseries.csv").write_text("t_s\n0\n")
    r = animate(tmp_path)
    assert r.returncode == 2 and "scenario.json is missing" in r.stderr


def test_start_and_end_choose_the_seconds_shown(tmp_path):
    run = fly(tmp_path, "hover")
    r = animate(run, "--size", "160x90", "--fps", "10", "--start", "0.5", "--end", "1.5")
    assert r.returncode == 0, r.stderr
    assert len(frames_of(run / "flight.mp4")[1]) == 11
    r = animate(run, "--size", "160x90", "--start", "1.5", "--end", "0.5")
    assert r.returncode == 2 and "inside the log" in r.stderr
