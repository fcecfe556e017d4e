# fourarc — the two commands a maker needs are `make print` and `make test`;
# both do all the set-up (a .venv with the package, OpenSCAD from apt-get as root).

PYTHON  ?= python3
VENV    := .venv
PY      := $(VENV)/bin/python
FOURARC := $(VENV)/bin/fourarc
STAMP   := $(VENV)/.installed-stamp
DESIGN  ?=
FORMAT  ?= stl

.PHONY: all print test test-slow bench images examples readme clean setup openscad

all: print

$(STAMP): pyproject.toml
	@test -x $(PY) || $(PYTHON) -m venv $(VENV) || { \
	  echo "fourarc: python3 -m venv failed; on Debian: apt-get install python3-venv" >&2; exit 1; }
	$(PY) -m pip install -q --disable-pip-version-check -e '.[test,cad]'
	@touch $@

setup: $(STAMP)

openscad:
	@sh tools/ensure-openscad

print: $(STAMP) openscad
	$(FOURARC) print $(if $(DESIGN),--config $(DESIGN)) --format $(FORMAT)

examples: $(STAMP) openscad
	@for f in examples/*.toml; do $(FOURARC) print --config $$f --format $(FORMAT) || exit 1; done

test: $(STAMP) openscad
	$(PY) -m pytest

test-slow: $(STAMP) openscad
	FOURARC_SLOW=1 $(PY) -m pytest

# STEP files of the cross-checked build123d solids, in build/step/<design>/
.PHONY: step
step: $(STAMP) openscad
	$(FOURARC) crosscheck $(if $(DESIGN),--config $(DESIGN))

bench: $(STAMP) openscad
	$(PY) bench/bench.py

images: $(STAMP)
	@sh tools/ensure-openscad --display
	$(FOURARC) images $(if $(DESIGN),--config $(DESIGN))

readme: $(STAMP)
	$(PY) tools/update_readme.py README.md

clean:
	rm -rf build
