# The README's two commands: `make demo` and `make test`. Both create or update .venv first.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed
# Headless rendering (videos) needs an EGL or OSMesa OpenGL driver from Debian; the viewer's
# test runs MuJoCo's GLFW window on a virtual X display (xvfb); the replay page's tests load it
# in headless Chromium.
DEB_PACKAGES := libegl1 libgl1 libgles2 libosmesa6 libglfw3 xvfb chromium
DEMO_DIR ?= runs/demo-groove50
export MUJOCO_GL ?= egl

.PHONY: demo test lint format bench system-deps clean clean-cache

$(STAMP): pyproject.toml
	@test -d $(VENV) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e ".[dev,cluster,viz]"
	@touch $(STAMP)

system-deps:
	@missing=""; for p in $(DEB_PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  if [ "$$(id -u)" = "0" ]; then \
	    echo "installing Debian packages for headless rendering and the viewer test:$$missing"; \
	    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$missing >/dev/null; \
	  else \
	    echo "warning: missing Debian packages$$missing (videos and the replay tests need them); run as root: apt-get install$$missing"; \
	  fi; \
	fi

# The walk, then its replay page (written even when the walk fails: that is when it helps).
demo: system-deps $(STAMP)
	$(VENV)/bin/steepwalk run groove50 --video --out $(DEMO_DIR); status=$$?; \
	$(VENV)/bin/steepwalk replay $(DEMO_DIR) && \
	echo "open $(DEMO_DIR)/replay.html in a browser (it works offline, from disk), e.g." \
	  "xdg-open $(DEMO_DIR)/replay.html"; exit $$status

# numba's cache misses edits to compiled callees in other files: tests start from a clean one.
test: system-deps $(STAMP) clean-cache
	$(VENV)/bin/ruff check steepwalk tests examples
	$(VENV)/bin/ruff format --check steepwalk tests examples
	$(PY) -m pytest -q

lint: $(STAMP)
	$(VENV)/bin/ruff check steepwalk tests examples

format: $(STAMP)
	$(VENV)/bin/ruff format steepwalk tests examples
	$(VENV)/bin/ruff check --fix steepwalk tests examples

bench: $(STAMP)
	$(VENV)/bin/steepwalk bench

# numba's on-disk machine code (rebuilt on first use, about 12 s).
clean-cache:
	find steepwalk -path '*/__pycache__/*' \( -name '*.nbi' -o -name '*.nbc' \) -delete

clean: clean-cache
	rm -rf $(VENV) build *.egg-info
