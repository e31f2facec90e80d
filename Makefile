# planar-arm — `make lab` to teach, `make test` to check. Both create .venv when it is
# missing or older than requirements.txt / pyproject.toml, so a fresh clone needs only
# Python 3 and make.
PYTHON   ?= python3
VENV     ?= .venv
CHROMIUM ?= /usr/bin/chromium
NB       ?= 04
EXPLORER ?= 1
BIN     = $(VENV)/bin
STAMP   = $(VENV)/.installed

.PHONY: lab test test-unit notebooks bench clean test-browser html present chromium

$(STAMP): requirements.txt pyproject.toml
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -r requirements.txt
	@touch $(STAMP)

# (as root — containers, this course's lab machines — Jupyter needs --allow-root)
ROOT_FLAG = $(if $(filter 0,$(shell id -u)),--allow-root,)

lab: $(STAMP)
	$(BIN)/jupyter lab $(ROOT_FLAG) notebooks/

# Unit tests, doctests of the package, and nbval over every notebook.
test: $(STAMP)
	$(BIN)/python -m pytest tests planar_arm --doctest-modules \
	    --nbval-lax --nbval-current-env --nbval-cell-timeout=120 notebooks

test-unit: $(STAMP)
	$(BIN)/python -m pytest tests planar_arm --doctest-modules

# Re-execute the notebooks and store them stripped except the checked cells' text.
notebooks: $(STAMP)
	$(BIN)/python tools/refresh_notebooks.py

# Debian's chromium for the browser test, installed only when missing (needs root, as on CI).
chromium:
	@test -x $(CHROMIUM) || { apt-get update -q && DEBIAN_FRONTEND=noninteractive apt-get install -y -q chromium; }

# Every notebook in JupyterLab (run all, drag a slider, press Play, no JS errors), one Voilà
# page and the static site, in headless chromium; screenshots in artifacts/browser/.
test-browser: $(STAMP) chromium
	PLANAR_ARM_BROWSER=1 $(BIN)/python -m pytest tests/browser --browser -q -rfEs

# The course as a static site in build/html/: every notebook executed, the iterate
# animations embedded so they play offline.
html: $(STAMP)
	$(BIN)/python tools/build_site.py --clean --out build/html

# A presenter's page for a lecture, served by Voilà: `make present NB=05` opens on the
# notebook's explorer in projector mode, its notes one click below; EXPLORER=2 (or a name,
# EXPLORER=basin_explorer) picks another explorer of the notebook; PORT=8870 another port
# than Voilà's 8866 (tools/present.py).
present: $(STAMP)
	$(BIN)/python tools/present.py "$(NB)" "$(EXPLORER)" $(if $(PORT),--port=$(PORT),) \
	    $(if $(ROOT_FLAG),--allow-root,)

bench: $(STAMP)
	$(BIN)/python bench/ik_speed.py
	$(BIN)/python bench/basin_map.py
	$(BIN)/python bench/widget_latency.py

clean:
	rm -rf $(VENV) build .pytest_cache .hypothesis
