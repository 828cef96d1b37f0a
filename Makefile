# UrbanWB set-up and jobs. `make demo` and `make test` do all set-up on a fresh Debian 12 machine.
SHELL := /bin/bash
VENV := .venv
PY := $(VENV)/bin/python
SYSPY := /usr/bin/python3
FREECAD_LIB ?= /usr/lib/freecad-python3/lib
APT_PKGS := freecad-python3 freecad xvfb xauth python3-venv python3-pip python3-numpy python3-lxml python3-matplotlib
SAMPLE := samples/lavra-sp.osm
OUT := out

# The tests' own FreeCAD user home (tools/freecad_home.sh): its Mod/ links this clone, so the
# tests never touch the user's Mod folder or settings.
# One per Debian release: CI's two lanes run side by side in one clone (0.20 and 1.0 would
# share one user.cfg).
TEST_HOME := $(CURDIR)/.tools/freecad-home-$(shell . /etc/os-release 2>/dev/null && echo $$VERSION_CODENAME)

# pytest inside an interpreter where FreeCAD is safe: this Python, or freecadcmd where FreeCAD
# crashes in a plain python3 (FreeCAD 1.0 on Debian 13; UrbanWB/interpreter.py)
FREECAD_ENV := FREECAD_USER_HOME=$(TEST_HOME) FREECAD_USER_DATA=$(TEST_HOME)/data \
	FREECAD_USER_TEMP=$(TEST_HOME)/temp
PYTEST := $(FREECAD_ENV) $(PY) -m UrbanWB.interpreter -m pytest --durations=30

.PHONY: demo test test-fast test-core lint fidelity bench system venv mod test-home clean \
	cjval webifc \
	test-debian13 demo-debian13 compare-debian13 debian13-root

demo: venv mod
	$(PY) -m UrbanWB generate $(SAMPLE) -o $(OUT) --lod 2 --format fcstd,step,ifc,cityjson,glb,png
	$(PY) -m UrbanWB variants $(SAMPLE) --id way/118694706 -n 6 -o $(OUT)/variants > /dev/null

# MARK: a pytest marker expression (MARK="not slow": all but the whole-dataset builds)
MARK ?=
test: venv test-home cjval webifc lint
	$(PYTEST) -q $(if $(MARK),-m "$(MARK)") tests

# The suite and demo in a Debian 13 root with Debian's FreeCAD 1.0 (tools/debian13.sh:
# debootstrap, cached in /var/cache/urbanwb/debian13; the clone's .venv there is the root's).
# CI splits the slow tests between its two lanes (the `lane13` ones here, the others on the
# host: .ci/run), as the two whole suites side by side took over 90 minutes on 2 cores; every
# other test runs in both. `make test-debian13 D13_MARK=` runs every test there.
D13_MARK ?= not slow or lane13
test-debian13: cjval webifc
	tools/debian13.sh run make test MARK="$(D13_MARK)"

demo-debian13:
	tools/debian13.sh run make demo OUT=out-debian13

# The demo on both FreeCADs gives the same report: counts, statuses, volumes within 1e-6.
compare-debian13: demo demo-debian13
	$(PY) tools/compare_reports.py $(OUT)/report.json out-debian13/report.json

debian13-root:
	tools/debian13.sh root

# The edit-run loop: ruff and every test not marked slow or gui (about 2 minutes).
test-fast: venv test-home cjval webifc lint  # the validators too: some fast tests run them
	$(PYTEST) -q -m "not slow and not gui" tests

# ruff, and the package's shape: layers, and functions of at most 8 parameters and 80 lines
lint: venv
	$(VENV)/bin/ruff check .
	$(VENV)/bin/ruff format --check .
	$(PY) -m pytest -q tests/core/test_code_shape.py tests/core/test_layering.py

# Level 2 against the official NRW LoD2 tile (volume IoU per roof type).
fidelity: venv
	$(PY) tools/fidelity.py

# Speed and memory at levels 1-3, beside the FreeCAD BIM/Arch baseline: bench/results.md + .png.
# BENCH_ARGS=--with-100k adds 100,000 buildings (tiled).
bench: venv mod
	$(PY) bench/run.py $(BENCH_ARGS)
	$(PY) bench/tree_cost.py
	$(PY) bench/real_city.py

test-core: venv test-home
	$(PYTEST) -q tests/core

# Debian packages: installed only when one is missing (needs root, or sudo).
system:
	@if ! dpkg -s $(APT_PKGS) >/dev/null 2>&1; then \
	  SUDO=""; [ "$$(id -u)" = 0 ] || SUDO=sudo; \
	  echo "Installing Debian packages: $(APT_PKGS)"; \
	  $$SUDO apt-get update -q && \
	  DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -q --no-install-recommends $(APT_PKGS); \
	fi

venv: system $(VENV)/.stamp

# The venv is built on Debian's Python (the one FreeCAD is linked against) and sees Debian's
# site-packages, with numpy pinned to Debian's numpy, so FreeCAD and the venv share one numpy.
$(VENV)/.stamp: requirements.txt requirements-dev.txt Makefile
	test -x $(PY) || $(SYSPY) -m venv --system-site-packages $(VENV)
	$(SYSPY) -c 'import numpy; print("numpy==" + numpy.__version__)' > $(VENV)/constraints.txt
	$(PY) -m pip install -q --disable-pip-version-check -c $(VENV)/constraints.txt \
	    -r requirements.txt -r requirements-dev.txt
	$(PY) -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])' > $(VENV)/.purelib
	echo "$(FREECAD_LIB)" > "$$(cat $(VENV)/.purelib)/freecad.pth"
	$(PY) -c 'import FreeCAD, Part, shapely, pyproj, pyogrio, osmium, ifcopenshell, OCP, trimesh'
	touch $@

# The official CityJSON validator, built from crates.io into .tools/ (the tests use it).
CJVAL := .tools/bin/cjval
cjval: $(CJVAL)
$(CJVAL):
	@command -v cargo >/dev/null || [ -x "$$HOME/.cargo/bin/cargo" ] || { \
	  SUDO=""; [ "$$(id -u)" = 0 ] || SUDO=sudo; $$SUDO apt-get install -y -q cargo; }
	PATH="$$HOME/.cargo/bin:$$PATH" cargo install -q cjval@0.10.0 --features build-binary --locked --root .tools

# web-ifc (npm), the second IFC reader of the tests, into .tools/node_modules; Node from
# Debian where the machine has none.
WEBIFC := .tools/node_modules/web-ifc/package.json
webifc: $(WEBIFC)
$(WEBIFC):
	@command -v node >/dev/null && command -v npm >/dev/null || { \
	  SUDO=""; [ "$$(id -u)" = 0 ] || SUDO=sudo; \
	  DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -q --no-install-recommends nodejs npm; }
	mkdir -p .tools
	npm install -q --no-audit --no-fund --prefix .tools web-ifc@0.0.78

test-home: system
	tools/freecad_home.sh $(TEST_HOME)

# Link the repository into FreeCAD's user Mod folder so `freecad` shows the Urban workbench.
mod: system
	@moddir="$$(freecadcmd -c 'import FreeCAD; print("MODDIR=" + FreeCAD.getUserAppDataDir() + "Mod")' 2>/dev/null | sed -n 's/^MODDIR=//p')"; \
	[ -n "$$moddir" ] || moddir="$$HOME/.local/share/FreeCAD/Mod"; \
	mkdir -p "$$moddir"; \
	if [ -L "$$moddir/UrbanWB" ] || [ ! -e "$$moddir/UrbanWB" ]; then ln -sfn "$(CURDIR)" "$$moddir/UrbanWB"; \
	else echo "note: $$moddir/UrbanWB exists and is not a link; left alone"; fi

clean:
	rm -rf $(OUT) .pytest_cache
