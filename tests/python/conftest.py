import pathlib
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
FMU = ROOT / "target" / "fmu" / "QslsUdeController.fmu"
QSLS = ROOT / "target" / "release" / "qsls"


@pytest.fixture(scope="session")
def fmu_path():
    if not FMU.exists():
        pytest.fail(f"{FMU} is missing: run `make fmu` (make test does)")
    return str(FMU)
