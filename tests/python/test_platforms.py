"""The FMUs load where FMI users are: the packed Linux libraries need nothing newer than
glibc 2.17 and only the system's base libraries (plus, for the plant, the MuJoCo library inside
the FMU); the packager merges binaries of several platforms into one .fmu and refuses unknown
targets."""
import re
import shutil
import subprocess
import zipfile

import pytest
from fmpy import extract, read_model_description, supported_platforms
from fmpy.fmi2 import FMU2Slave
from fmpy.validation import validate_fmu

from conftest import ROOT
from test_fmu import FMI2_CS

FMUS = {
    "QslsUdeController": ROOT / "target" / "fmu" / "QslsUdeController.fmu",
    "QslsPlant": ROOT / "target" / "fmu" / "QslsPlant.fmu",
}
BASE = {"libc.so.6", "libm.so.6", "libdl.so.2", "libpthread.so.0", "librt.so.1", "libgcc_s.so.1",
        "ld-linux-x86-64.so.2"}


def glibc_versions(so):
    out = subprocess.run(["objdump", "-T", str(so)], capture_output=True, text=True, check=True).stdout
    return sorted({tuple(int(x) for x in v.split(".")) for v in re.findall(r"GLIBC_(\d+(?:\.\d+)+)", out)})


def needed(so):
    out = subprocess.run(["readelf", "-d", str(so)], capture_output=True, text=True, check=True).stdout
    return set(re.findall(r"\(NEEDED\)\s+Shared library: \[([^\]]+)\]", out))


@pytest.mark.parametrize("name", list(FMUS))
def test_the_packed_linux_library_needs_glibc_2_17_at_most_and_only_base_libraries(name, tmp_path):
    with zipfile.ZipFile(FMUS[name]) as z:
        z.extractall(tmp_path)
    so = tmp_path / f"binaries/linux64/{name}.so"
    versions = glibc_versions(so)
    highest = ".".join(map(str, versions[-1]))
    libs = needed(so)
    print(f"\n{name}.so: highest GLIBC_{highest}; NEEDED {sorted(libs)}")
    assert versions[-1] <= (2, 17), f"{name}.so needs GLIBC_{highest}"
    allowed = BASE | ({"libmujoco.so.3.17.0"} if name == "QslsPlant" else set())
    assert libs <= allowed, sorted(libs - allowed)
    nm = subprocess.run(["nm", "-D", "--defined-only", str(so)], capture_output=True, text=True, check=True)
    assert {line.split()[-1] for line in nm.stdout.splitlines() if line.strip()} == set(FMI2_CS)
    if name == "QslsPlant":
        mujoco = tmp_path / "binaries/linux64/libmujoco.so.3.17.0"
        floor = ".".join(map(str, glibc_versions(mujoco)[-1]))
        print(f"libmujoco.so.3.17.0 (the MuJoCo wheel's, carried inside): highest GLIBC_{floor}")
        assert floor == "2.27", floor  # docs/fmu.md states it


def package(*args):
    return subprocess.run([str(ROOT / "target" / "release" / "package-fmu"), *map(str, args)],
                          capture_output=True, text=True)


def controller_library_and_stand_in(tmp_path, fmus, folder):
    """The controller FMU's Linux library, taken out of `fmus`' FMU (its platform folder
    `folder`), and a second platform's binary: a stand-in file (this machine builds Linux x86-64
    only)."""
    lib = tmp_path / "lib"
    with zipfile.ZipFile(fmus["QslsUdeController"]) as z:
        z.extractall(lib)
    other = tmp_path / "stand-in.dylib"
    other.write_bytes(b"not a real macOS library")
    return lib / "binaries" / folder / "QslsUdeController.so", other


def test_an_fmu_with_two_platform_folders_validates_and_fmpy_loads_this_hosts(tmp_path):
    so, other = controller_library_and_stand_in(tmp_path, FMUS, "linux64")
    two = tmp_path / "two.fmu"
    out = package(two, "--add-binary", "x86_64-unknown-linux-gnu.2.17", so,
                  "--add-binary", "x86_64-apple-darwin", other)
    assert out.returncode == 0, out.stderr
    assert sorted(supported_platforms(str(two))) == ["darwin64", "linux64"]
    assert validate_fmu(str(two)) == []
    # --into merges a binary built elsewhere into an existing .fmu, keeping everything else
    dll = tmp_path / "stand-in.dll"
    dll.write_bytes(b"not a real windows library")
    out = package("--into", two, "--add-binary", "x86_64-pc-windows-msvc", dll)
    assert out.returncode == 0, out.stderr
    assert sorted(supported_platforms(str(two))) == ["darwin64", "linux64", "win64"]
    with zipfile.ZipFile(two) as z:
        assert "binaries/win64/QslsUdeController.dll" in z.namelist()
    assert validate_fmu(str(two)) == []
    # fmpy picks this host's folder (linux64) and the FMU runs
    md = read_model_description(str(two))
    f = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(two)), modelIdentifier="QslsUdeController",
                  instanceName="two")
    f.instantiate(); f.setupExperiment(startTime=0.0); f.enterInitializationMode(); f.exitInitializationMode()
    vr = {v.name: v.valueReference for v in md.modelVariables}
    assert f.getReal([vr["command.thrust"]])[0] > 0
    f.terminate(); f.freeInstance()


def test_an_unknown_target_is_refused_with_a_clear_message(tmp_path):
    out = package(tmp_path / "x.fmu", "--add-binary", "riscv64gc-unknown-linux-gnu", tmp_path / "x.so")
    assert out.returncode == 2
    assert "unknown target 'riscv64gc-unknown-linux-gnu': no FMI platform folder for it" in out.stderr, out.stderr
    assert not (tmp_path / "x.fmu").exists()


FMUS3 = {
    "QslsUdeController": ROOT / "target" / "fmu" / "QslsUdeController-fmi3.fmu",
    "QslsPlant": ROOT / "target" / "fmu" / "QslsPlant-fmi3.fmu",
}


@pytest.mark.parametrize("name", list(FMUS3))
def test_the_fmi3_fmus_linux_library_has_the_same_glibc_2_17_floor(name, tmp_path):
    with zipfile.ZipFile(FMUS3[name]) as z:
        z.extractall(tmp_path)
    so = tmp_path / f"binaries/x86_64-linux/{name}.so"
    versions = glibc_versions(so)
    assert versions[-1] <= (2, 17), f"{name}.so needs GLIBC_{'.'.join(map(str, versions[-1]))}"
    allowed = BASE | ({"libmujoco.so.3.17.0"} if name == "QslsPlant" else set())
    assert needed(so) <= allowed, sorted(needed(so) - allowed)
    if name == "QslsPlant":
        assert (tmp_path / "binaries/x86_64-linux/libmujoco.so.3.17.0").exists()


def test_an_fmi3_fmu_takes_other_platforms_under_fmi3s_folder_names(tmp_path):
    so, other = controller_library_and_stand_in(tmp_path, FMUS3, "x86_64-linux")
    two = tmp_path / "two-fmi3.fmu"
    out = package(two, "--fmi3", "--add-binary", "x86_64-unknown-linux-gnu.2.17", so,
                  "--add-binary", "aarch64-apple-darwin", other)
    assert out.returncode == 0, out.stderr
    dll = tmp_path / "stand-in.dll"
    dll.write_bytes(b"not a real windows library")
    out = package("--into", two, "--add-binary", "x86_64-pc-windows-msvc", dll)
    assert out.returncode == 0, out.stderr
    with zipfile.ZipFile(two) as z:
        names = set(z.namelist())
    assert {"binaries/x86_64-linux/QslsUdeController.so", "binaries/aarch64-darwin/QslsUdeController.dylib",
            "binaries/x86_64-windows/QslsUdeController.dll"} <= names, sorted(names)
    assert validate_fmu(str(two)) == []
