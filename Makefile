# planar-arm — `make lab` to teach, `make test` to check. Both create .venv when it is
# missing or older than requirements.txt / pyproject.toml, so a fresh clone needs only
# Python 3 and make.
PYTHON ?= python3
VENV   ?= .venv
BIN     = $(VENV)/bin
STAMP   = $(VENV)/.installed

.PHONY: lab test test-unit notebooks bench clean

$(STAMP): requirements.txt pyproject.toml
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -r requirements.txt
	@touch $(STAMP)

lab: $(STAMP)
	$(BIN)/jupyter lab notebooks/

# Unit tests, doctests of the package, and nbval over every notebook.
test: $(STAMP)
	$(BIN)/python -m pytest tests planar_arm --doctest-modules \
	    --nbval-lax --nbval-current-env --nbval-cell-timeout=120 notebooks

test-unit: $(STAMP)
	$(BIN)/python -m pytest tests planar_arm --doctest-modules

# Re-execute the notebooks and store them stripped except the checked cells' text.
notebooks: $(STAMP)
	$(BIN)/python tools/refresh_notebooks.py

bench: $(STAMP)
	$(BIN)/python bench/ik_speed.py

clean:
	rm -rf $(VENV) build .pytest_cache .hypothesis
