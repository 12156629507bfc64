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
PLANT_FMU := target/fmu/QslsPlant.fmu
FMU3 := target/fmu/QslsUdeController-fmi3.fmu
PLANT_FMU3 := target/fmu/QslsPlant-fmi3.fmu
SSP := target/fmu/qsls-closed-loop.ssp

.PHONY: all build setup gl-check browser-check test test-without-mujoco demo bench clean fmu readme-gif

all: build

# (The Python module itself is built by maturin, above: not again here.)
build: setup
	$(CARGO) build --release --workspace --exclude qsls-python --exclude qsls-fmu3 --exclude qsls-plant-fmu3

# The project's Python tooling (fmpy, numpy, pytest, mujoco, gymnasium, maturin), pinned in requirements.txt.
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

# cargo-zigbuild (pinned in requirements.txt, a prebuilt binary from PyPI), which links the FMU
# libraries with Zig (the ziglang wheel) against glibc 2.17, both in the virtualenv.
ZIGBUILD := $(VENV)/bin/cargo-zigbuild
$(ZIGBUILD): $(VENV)/.installed

# The qsls Python package (python/: PyO3 + maturin) into .venv, rebuilt when a source changes.
# The virtualenv already has maturin and mujoco (requirements.txt), so no build isolation; a
# fresh virtualenv elsewhere needs only `pip install ./python` (docs/python.md). It links the
# MuJoCo library `make setup` placed, under the name the workspace's builds use, so that the
# crates both build share one compilation in target/.
PY_QSLS := $(VENV)/.qsls-python-installed
PY_QSLS_SOURCES := $(shell find src controller/src mujoco_plant/src python/src python/pysrc python/build_backend \
  -name '*.rs' -o -name '*.py' -o -name '*.pyi' 2>/dev/null) python/Cargo.toml python/pyproject.toml Cargo.lock
$(PY_QSLS): $(VENV)/.installed $(MUJOCO_LIB) $(PY_QSLS_SOURCES)
	MUJOCO_DYNAMIC_LINK_DIR="$(CURDIR)/$(MUJOCO_DIR)" \
	  $(PY) -m pip install --quiet --disable-pip-version-check --no-build-isolation --no-deps --force-reinstall ./python
	touch $@

# Headless rendering for `qsls animate`: Mesa's EGL, from Debian. Installed where apt-get can
# (as root), else named; nothing but `qsls animate` needs it.
GL_PACKAGES := libegl1 libegl-mesa0 libgl1-mesa-dri
gl-check:
	@if ldconfig -p | grep -q 'libEGL_mesa.so.0'; then :; \
	elif [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null; then \
	  echo "installing $(GL_PACKAGES) (headless rendering for qsls animate)"; \
	  (apt-get install -y -qq $(GL_PACKAGES) || (apt-get update -qq && apt-get install -y -qq $(GL_PACKAGES))) >/dev/null \
	    || echo "WARNING: could not install $(GL_PACKAGES): qsls animate will say it has no OpenGL context" >&2; \
	else \
	  echo "WARNING: qsls animate needs Mesa's EGL: apt-get install $(GL_PACKAGES)" >&2; \
	fi

# Debian's Chromium, for the test that opens report.html in a real browser (Playwright, from
# requirements.txt, drives it). Installed where apt-get can, else named; the test is then
# skipped with that message.
browser-check:
	@if command -v chromium >/dev/null || [ -n "$$QSLS_CHROMIUM" ]; then :; \
	elif [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null; then \
	  echo "installing chromium (the report.html test's browser)"; \
	  (apt-get install -y -qq --no-install-recommends chromium || (apt-get update -qq && apt-get install -y -qq --no-install-recommends chromium)) >/dev/null \
	    || echo "WARNING: could not install chromium: the report.html test will be skipped" >&2; \
	else \
	  echo "WARNING: the report.html test needs Chromium: apt-get install chromium" >&2; \
	fi

setup: $(VENV)/.installed $(MUJOCO_LIB) $(ZIGBUILD) $(PY_QSLS) gl-check browser-check

test: fmu
	QSLS_FMU_LIBRARY="$(CURDIR)/$$(cat $(FMU_LIBDIR))/libqsls_fmu.so" QSLS_PLANT_FMU_LIBRARY="$(CURDIR)/$$(cat $(FMU_LIBDIR))/libqsls_plant_fmu.so" \
	  $(CARGO) test --workspace --release
	$(CARGO) bench --workspace --no-run
	$(MAKE) test-without-mujoco
	$(PY) -m pytest -q tests/python

# The rigid plant (the independent cross-check) and the MuJoCo-free part of mujoco_plant build
# and pass with no MuJoCo library anywhere: the `mujoco` feature off, the link folder pointed at
# nothing, no library path; in a target folder of their own, so that the MuJoCo-less `qsls`
# does not replace the real one in target/release.
NO_MUJOCO := env -u LD_LIBRARY_PATH MUJOCO_DYNAMIC_LINK_DIR=/nonexistent CARGO_TARGET_DIR=target/without-mujoco
test-without-mujoco:
	$(NO_MUJOCO) $(CARGO) test --release -p mujoco_plant --no-default-features
	$(NO_MUJOCO) $(CARGO) test --release -p qsls --no-default-features --test rigid_plant --test analytic_plant

# The main job: the FMU, then the paper's simulation and experiment scenarios, checked against
# the paper, cross-checked on two plants, compared with the baselines, plotted, a video of each;
# then each experiment with the lab's imperfections (20 Monte-Carlo runs each here; the figures
# of docs/realism.md are from 100); prints the tables, writes out/validation/report.md and
# out/validation/report.html.
demo: fmu
	$(QSLS) validate --compare --videos --realism-study --realism-runs 20 --out $(OUT)/validation

# The FMU libraries are linked against glibc 2.17 (cargo zigbuild); if that fails the native
# ones are packed instead, with a loud warning. FMU_LIBDIR records which.
ZIG_TARGET := x86_64-unknown-linux-gnu.2.17
FMU_LIBDIR := target/fmu-libdir

# The controller and the plant as FMI 2.0 Co-Simulation FMUs (the plant FMU carries MuJoCo), the
# closed loop as an SSP, and both FMUs again as FMI 3.0 Co-Simulation FMUs (*-fmi3.fmu); also
# refreshes the committed modelDescription.xml (the FMI 2.0 controller's).
fmu: build
	@mkdir -p target/fmu
	@if PATH="$(CURDIR)/$(VENV)/bin:$$PATH" $(CARGO) zigbuild --release --lib \
	      -p qsls-fmu -p qsls-plant-fmu --target $(ZIG_TARGET); then \
	  echo "target/x86_64-unknown-linux-gnu/release" > $(FMU_LIBDIR); echo "$(ZIG_TARGET)" > $(FMU_LIBDIR).target; \
	else \
	  echo "################################################################################" >&2; \
	  echo "## WARNING: cargo zigbuild failed. The FMUs are packed with the NATIVE libraries," >&2; \
	  echo "## which need glibc $$(ldd --version | head -1 | awk '{print $$NF}') or newer, NOT the 2.17 floor." >&2; \
	  echo "################################################################################" >&2; \
	  echo "target/release" > $(FMU_LIBDIR); echo "x86_64-unknown-linux-gnu" > $(FMU_LIBDIR).target; \
	fi
	target/release/package-fmu $(FMU) --description-copy modelDescription.xml \
	  --add-binary "$$(cat $(FMU_LIBDIR).target)" "$$(cat $(FMU_LIBDIR))/libqsls_fmu.so"
	target/release/package-plant-fmu $(PLANT_FMU) --mujoco $(MUJOCO_DIR)/libmujoco.so.3.17.0 \
	  --add-binary "$$(cat $(FMU_LIBDIR).target)" "$$(cat $(FMU_LIBDIR))/libqsls_plant_fmu.so"
	target/release/package-ssp $(FMU) $(PLANT_FMU) $(SSP)
	@# the FMI 3.0 FMUs: the same models through the FMI 3.0 C ABI, built in a cargo run of their
	@# own so that their libraries link the models without the FMI 2.0 functions
	@if [ "$$(cat $(FMU_LIBDIR).target)" = "$(ZIG_TARGET)" ]; then \
	  PATH="$(CURDIR)/$(VENV)/bin:$$PATH" $(CARGO) zigbuild --release --lib -p qsls-fmu3 -p qsls-plant-fmu3 --target $(ZIG_TARGET); \
	else \
	  $(CARGO) build --release --lib -p qsls-fmu3 -p qsls-plant-fmu3; \
	fi
	target/release/package-fmu $(FMU3) --fmi3 \
	  --add-binary "$$(cat $(FMU_LIBDIR).target)" "$$(cat $(FMU_LIBDIR))/libqsls_fmu3.so"
	target/release/package-plant-fmu $(PLANT_FMU3) --fmi3 --mujoco $(MUJOCO_DIR)/libmujoco.so.3.17.0 \
	  --add-binary "$$(cat $(FMU_LIBDIR).target)" "$$(cat $(FMU_LIBDIR))/libqsls_plant_fmu3.so"

# The README's first picture: 12 s of exp-lissajous-1.0 on MuJoCo in its steady state (from
# 30 s), rendered by qsls animate.
README_GIF := docs/img/exp-lissajous-1.0.gif
readme-gif: build
	$(QSLS) run exp-lissajous-1.0 --set duration_s=42 --set 'window_s=[20,42]' --out $(OUT)/readme-flight
	$(QSLS) animate $(OUT)/readme-flight --out $(README_GIF) --size 480x270 --fps 12 --start 30 --end 42

bench:
	$(CARGO) bench --bench core

clean:
	$(CARGO) clean
	rm -rf $(OUT) $(VENV)
