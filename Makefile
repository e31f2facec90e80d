# planar-arm — `make lab` to teach, `make test` to check, `make site` to publish. They create
# .venv when it is missing or older than the requirements / pyproject.toml, so a fresh clone
# needs only Python 3 and make. `make lab` installs the course (requirements.txt); the
# test tools (requirements-test.txt) only come with the targets that use them, and the lite
# build tools (requirements-lite.txt) in their own .venv-lite.
PYTHON   ?= python3
VENV     ?= .venv
OLDEST   ?= .venv-oldest
LITE_VENV ?= .venv-lite
CHROMIUM ?= /usr/bin/chromium
NB       ?= 04
# The Pyodide 0.27.7 wheels for `make lite`; empty: ../shared/pyodide-0.27.7 when that
# folder exists, else fetched from Pyodide's release (hashes checked either way).
PYODIDE_DIR ?=
EXPLORER ?= 1
BIN     = $(VENV)/bin
STAMP   = $(VENV)/.installed
TESTED  = $(VENV)/.installed-test
LITE    = $(LITE_VENV)/.installed

.PHONY: lab test test-unit test-oldest notebooks bench clean test-browser html lite site \
        present chromium lock

$(STAMP): requirements.txt constraints.txt pyproject.toml
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -r requirements.txt
	@touch $(STAMP)

$(TESTED): $(STAMP) requirements-test.txt
	$(BIN)/python -m pip install --quiet -r requirements-test.txt
	@touch $(TESTED)

$(LITE): requirements-lite.txt constraints.txt
	@test -x $(LITE_VENV)/bin/python || $(PYTHON) -m venv $(LITE_VENV)
	$(LITE_VENV)/bin/python -m pip install --quiet -r requirements-lite.txt
	@touch $(LITE)

# (as root — containers, this course's lab machines — Jupyter needs --allow-root)
ROOT_FLAG = $(if $(filter 0,$(shell id -u)),--allow-root,)

lab: $(STAMP)
	$(BIN)/jupyter lab $(ROOT_FLAG) notebooks/

# Unit tests, doctests of the package, and nbval over every notebook.
test: $(TESTED)
	$(BIN)/python -m pytest tests planar_arm --doctest-modules \
	    --nbval-lax --nbval-current-env --nbval-cell-timeout=120 notebooks

test-unit: $(TESTED)
	$(BIN)/python -m pytest tests planar_arm --doctest-modules

# The unit tests and doctests against the oldest versions the course supports (numpy 2.0.2,
# matplotlib 3.8.4, sympy 1.13.3: what the lite site ships), in their own venv.
$(OLDEST)/.installed: requirements-oldest.txt pyproject.toml
	@test -x $(OLDEST)/bin/python || $(PYTHON) -m venv $(OLDEST)
	$(OLDEST)/bin/python -m pip install --quiet -r requirements-oldest.txt
	@touch $@

test-oldest: $(OLDEST)/.installed
	$(OLDEST)/bin/python -m pytest tests planar_arm --doctest-modules -q

# Write constraints.txt anew: the versions of everything the requirements pull in, as pip
# resolves them today for Python 3.11.0 and newer, each checked for wheels on Linux, Windows
# and macOS (tools/lock.py, a few minutes); then `make test`.
lock:
	$(PYTHON) tools/lock.py

# Re-execute the notebooks and store them stripped except the checked cells' text.
notebooks: $(STAMP)
	$(BIN)/python tools/refresh_notebooks.py

# Debian's chromium for the browser test, installed only when missing (needs root, as on CI).
chromium:
	@test -x $(CHROMIUM) || { apt-get update -q && DEBIAN_FRONTEND=noninteractive apt-get install -y -q chromium; }

# Every notebook in JupyterLab and in the lite site (run all, drag a slider, arrow keys,
# press Play, no JS errors; lite: no request leaves the machine), one Voilà page and the
# static site, in headless chromium; screenshots and timings in artifacts/browser/.
# The lite site's tests (tests/browser/test_lite.py, which first runs `make lite`) are a pytest
# of their own beside the others, niced so that JupyterLab's Play rates stay the Lab's own; their
# screenshots go to artifacts/browser/lite/ and their output follows the others'.
BROWSER_PYTEST = $(BIN)/python -m pytest --browser -q -rfEs
test-browser: $(TESTED) chromium
	@lite_log=$$(mktemp); \
	PLANAR_ARM_BROWSER=1 PLANAR_ARM_ARTIFACTS="$(CURDIR)/artifacts/browser/lite" \
	    PLANAR_ARM_LITE_BUILD="$(MAKE) --no-print-directory lite" \
	    nice -n 10 $(BROWSER_PYTEST) -p no:cacheprovider tests/browser/test_lite.py \
	    >"$$lite_log" 2>&1 & lite=$$!; \
	trap 'kill $$lite 2>/dev/null' INT TERM; \
	PLANAR_ARM_BROWSER=1 $(BROWSER_PYTEST) tests/browser --ignore=tests/browser/test_lite.py; others=$$?; \
	wait $$lite; lite_status=$$?; \
	echo "--- the lite site's tests (ran beside the others): exit status $$lite_status"; \
	cat "$$lite_log"; rm -f "$$lite_log"; \
	[ $$others -eq 0 ] && [ $$lite_status -eq 0 ]

# The course as a static site in build/html/: every notebook executed, the iterate
# animations embedded so they play offline.
html: $(STAMP)
	$(BIN)/python tools/build_site.py --clean --out build/html

# The course as a JupyterLite site in build/lite/: the notebooks run in the browser (Pyodide),
# self-contained (runtime and every wheel inside), nothing to install, no server, no network.
lite: $(LITE)
	PYODIDE_DIR="$(PYODIDE_DIR)" $(LITE_VENV)/bin/python tools/build_lite.py --out build/lite

# One folder to publish (GitHub Pages, a web server, a USB stick): build/site/ holds the static
# pages, and the lite site in build/site/lite/, which each page links to.
site: html lite
	rm -rf build/site
	cp -r build/html build/site
	cp -r build/lite build/site/lite
	touch build/site/.nojekyll  # GitHub Pages: serve the files as they are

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
	rm -rf $(VENV) $(OLDEST) $(LITE_VENV) build .pytest_cache .hypothesis
