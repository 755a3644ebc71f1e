# Two set-up commands: `make demo` runs the main job, `make test` runs the suite.
# Each creates .venv and installs what it needs.
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: demo test lint bench clean browser

# The browser tests drive Debian's headless Chromium; `make test` installs it when it is missing.
CHROMIUM := /usr/bin/chromium
CHROMEDRIVER := /usr/bin/chromedriver
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

$(STAMP): pyproject.toml
	$(PY) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -e '.[test,dask]'
	touch $(STAMP)

demo: $(STAMP)
	mkdir -p out
	$(BIN)/smoothflight plan examples/square-30.yaml --plot out/square-30-plan.png
	$(BIN)/smoothflight fly examples/square-30.yaml --config sr --seed 1 --plot out/square-30-fly.png --log out/square-30-fly.csv
	$(BIN)/smoothflight campaign --suite quick --out out/campaign-quick

browser:
	@if [ ! -x $(CHROMIUM) ] || [ ! -x $(CHROMEDRIVER) ]; then \
		$(SUDO) apt-get update && \
		$(SUDO) env DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends chromium chromium-driver; \
	fi

test: $(STAMP) browser
	$(BIN)/ruff check .
	$(BIN)/mypy
	$(BIN)/python -m pytest -n 2 -q

bench: $(STAMP)
	$(BIN)/smoothflight bench

clean:
	rm -rf $(VENV) out .pytest_cache .hypothesis .mypy_cache
	find src tests -name __pycache__ -prune -exec rm -rf {} +
