# qsls: two commands do all the set-up on a fresh machine.
#   make demo   builds everything and runs the paper's scenarios, printing their summaries
#   make test   builds everything and runs the whole test suite
CARGO ?= cargo
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
QSLS := target/release/qsls
OUT ?= out

FMU := target/fmu/QslsUdeController.fmu

.PHONY: all build setup test demo bench clean fmu

all: build

build: setup
	$(CARGO) build --release --workspace

# The project's Python tooling (fmpy, numpy, pytest, mujoco), pinned in requirements.txt.
$(VENV)/.installed: requirements.txt
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check -r requirements.txt
	touch $@

# MuJoCo 3.17.0's library from the mujoco wheel, where .cargo/config.toml points mujoco-rs.
MUJOCO_DIR := .mujoco/lib-installed-by-make-setup
MUJOCO_LIB := $(MUJOCO_DIR)/libmujoco.so
$(MUJOCO_LIB): $(VENV)/.installed
	mkdir -p $(MUJOCO_DIR)
	cp "$$($(PY) -c 'import mujoco, os; print(os.path.dirname(mujoco.__file__))')/libmujoco.so.3.17.0" $(MUJOCO_DIR)/
	ln -sf libmujoco.so.3.17.0 $(MUJOCO_LIB)

setup: $(VENV)/.installed $(MUJOCO_LIB)

test: fmu
	$(CARGO) test --workspace --release
	$(PY) -m pytest -q tests/python

# The paper's simulation scenarios (Sec. VI), with and without the UDEs.
demo: build
	@mkdir -p $(OUT)
	@for s in sim-lissajous sim-lissajous-nodist sim-line sim-line-nodist hover; do \
	  $(QSLS) run $$s --out $(OUT)/$$s || exit 1; done
	@$(QSLS) run sim-lissajous --set trajectory.v_d=1.0 --out $(OUT)/sim-lissajous-v1.0
	@$(QSLS) run sim-lissajous --set controller.gains.k_l=0 --set controller.gains.k_c=0 --out $(OUT)/sim-lissajous-no-ude
	@$(QSLS) run sim-line --set controller.gains.k_l=0 --set controller.gains.k_c=0 --out $(OUT)/sim-line-no-ude
	@$(QSLS) run sim-lissajous --plant mujoco --out $(OUT)/sim-lissajous-mujoco
	@$(QSLS) run sim-lissajous --plant rigid --out $(OUT)/sim-lissajous-rigid

# The controller as an FMI 2.0 Co-Simulation FMU; also refreshes the committed modelDescription.xml.
fmu: build
	target/release/package-fmu target/release/libqsls_fmu.so $(FMU) modelDescription.xml

bench:
	$(CARGO) bench --bench core

clean:
	$(CARGO) clean
	rm -rf $(OUT) $(VENV)
