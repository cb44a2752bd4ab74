# Fresh machine: `make demo` renders the default scene to out.png; `make test` runs every test.
# Both create .venv and install what is missing (Debian packages through apt-get).

PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed
DEBS := libegl1 libegl-mesa0 libgl1-mesa-dri glslang-tools chromium fonts-dejavu-core

.PHONY: demo test lint system-deps clean

$(STAMP): pyproject.toml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q -e ".[dev]"
	touch $(STAMP)

# Debian packages: Mesa's EGL + llvmpipe (headless GL on a CPU), glslang (GLSL ES checks),
# chromium (browser tests). Installed only when one is missing.
system-deps:
	@missing=""; for p in $(DEBS); do dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	if [ -n "$$missing" ]; then \
	  echo "installing Debian packages:$$missing"; \
	  SUDO=$$( [ "$$(id -u)" = 0 ] || echo sudo ); \
	  $$SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq $$missing >/dev/null; \
	fi

demo: system-deps $(STAMP)
	$(VENV)/bin/sdfray render -o out.png --size 1280x720

# --dist loadgroup: the tests of one xdist_group (a module that starts a JupyterLab) share a worker
test: system-deps $(STAMP)
	$(PY) -m pytest -n 2 --dist loadgroup --durations=15

lint: $(STAMP)
	$(VENV)/bin/ruff check sdfray tests benchmarks docs examples

clean:
	rm -rf $(VENV) out.png .pytest_cache tests/_failures
