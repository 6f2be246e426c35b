# coarsedrag: `make run` runs the clusters-small scene end to end (MP-PIC: clusters form);
# `make test` runs every check. `make run SCENE=demo` runs the DPMFoam demo instead.
# Both install what is missing first (Debian packages, a pinned virtualenv) and are quiet
# when everything is already there.

SHELL := /bin/bash
VENV ?= .venv
PY := $(VENV)/bin/python
SNAKEMAKE := $(VENV)/bin/snakemake
STAMP := $(VENV)/.installed
# libgl1, libegl1, libxrender1: what VTK needs to render the pictures off-screen
APT_PACKAGES := openfoam liggghts openmpi-bin libgl1 libegl1 libxrender1
CORES ?= 2
SCENE ?= clusters-small
export WM_PROJECT_DIR ?= /usr/share/openfoam
export PYTHONDONTWRITEBYTECODE := 1

.PHONY: install apt run test lint dryrun pytest smoke clean

install: apt $(STAMP)

apt:
	@missing=""; \
	for p in $(APT_PACKAGES); do dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	python3 -c 'import ensurepip, venv' >/dev/null 2>&1 || missing="$$missing python3-venv"; \
	if [ -n "$$missing" ]; then \
	  echo "installing Debian packages:$$missing"; \
	  sudo=""; [ "$$(id -u)" = 0 ] || sudo=sudo; \
	  $$sudo apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive $$sudo apt-get install -y -qq --no-install-recommends $$missing >/dev/null; \
	fi

$(STAMP): requirements.lock pyproject.toml
	@echo "creating the virtualenv $(VENV) (pinned: requirements.lock)"
	@python3 -m venv $(VENV)
	@$(VENV)/bin/pip install -q --disable-pip-version-check -r requirements.lock
	@$(VENV)/bin/pip install -q --disable-pip-version-check --no-deps --no-build-isolation -e .
	@touch $@

run: install
	$(SNAKEMAKE) --cores $(CORES) --printshellcmds --show-failed-logs \
	  --configfile config/scenes/$(SCENE).yaml

lint: install
	$(VENV)/bin/ruff check src tests scripts bench
	$(VENV)/bin/ruff format --check -q src tests scripts bench
	$(VENV)/bin/snakefmt --check Snakefile rules/
	$(SNAKEMAKE) --lint --configfile config/scenes/smoke.yaml

dryrun: install
	@for scene in config/scenes/*.yaml; do \
	  echo "dry run: $$scene"; \
	  $(SNAKEMAKE) -n --quiet rules --configfile $$scene >/dev/null || exit 1; \
	done

pytest: install
	$(VENV)/bin/pytest -q

test: lint dryrun pytest

clean:
	rm -rf results .snakemake
