"""The cost of one controller step through each standard's C ABI, for callgrind: N steps of
the controller FMU of standard 2 or 3 (argv[1]) at 1 ms, from its defaults. Run as
`valgrind --tool=callgrind --toggle-collect=fmi2DoStep .venv/bin/python scripts/fmi_step_cost.py 2 N`
(fmi3DoStep for 3); the instructions collected divided by N are one step (docs/fmu.md)."""
import sys
import tempfile

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave

standard, n = int(sys.argv[1]), int(sys.argv[2])
path = {2: "target/fmu/QslsUdeController.fmu", 3: "target/fmu/QslsUdeController-fmi3.fmu"}[standard]
md = read_model_description(path)
d = extract(path, tempfile.mkdtemp())
if standard == 2:
    f = FMU2Slave(guid=md.guid, unzipDirectory=d, modelIdentifier="QslsUdeController", instanceName="c")
    f.instantiate(); f.setupExperiment(startTime=0.0); f.enterInitializationMode(); f.exitInitializationMode()
else:
    f = FMU3Slave(guid=md.guid, unzipDirectory=d, modelIdentifier="QslsUdeController", instanceName="c")
    f.instantiate(); f.enterInitializationMode(startTime=0.0); f.exitInitializationMode()
for k in range(n):
    f.doStep(currentCommunicationPoint=k * 1e-3, communicationStepSize=1e-3)
print("steps", n)
