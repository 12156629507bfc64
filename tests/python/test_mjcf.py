"""The generated MJCF in MuJoCo's official Python bindings (the same 3.17.0 wheel)."""
import pathlib
import subprocess

import mujoco
import numpy as np

from conftest import QSLS

M_Q, M_L, G = 0.21, 0.05, 9.81


def test_generated_model_loads_and_hovers_2_s_with_no_warnings(tmp_path):
    subprocess.run([str(QSLS), "mjcf", "--out", str(tmp_path)], check=True, capture_output=True)
    assert (tmp_path / "scene.xml").exists() and (tmp_path / "qsls.xml").exists()
    model = mujoco.MjModel.from_xml_path(str(tmp_path / "scene.xml"))
    data = mujoco.MjData(model)
    assert mujoco.__version__ == "3.17.0"
    assert model.nu == 4 and model.ntendon == 1 and model.nsensor == 1
    quad = model.body("quad").id
    load = model.body("load").id
    assert np.isclose(model.body_mass[quad], M_Q) and np.isclose(model.body_mass[load], M_L)
    # Hover control: every rotor at a quarter of the weight, activations started there too.
    hover = (M_Q + M_L) * G / 4
    data.act[:] = hover
    mujoco.mj_forward(model, data)
    start_q, start_l = data.xpos[quad].copy(), data.xpos[load].copy()
    for _ in range(int(2.0 / model.opt.timestep)):
        data.ctrl[:] = hover
        mujoco.mj_step(model, data)
    assert sum(w.number for w in data.warning) == 0
    assert np.linalg.norm(data.xpos[quad] - start_q) < 1e-3 and np.linalg.norm(data.xpos[load] - start_l) < 1e-3
    tension = data.sensor("cable_tension").data[0]
    assert abs(tension / (M_L * G) - 1.0) < 5e-3, tension
    # the cable hangs straight down in MuJoCo's z-up world, ℓ long
    assert np.isclose(data.xpos[quad][2] - data.xpos[load][2], 0.6, atol=1e-3)
