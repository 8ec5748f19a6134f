# Hong & McLennan (1992) granular disks on LAMMPS and LIGGGHTS.
# `make figures` builds every figure, `make test` runs the tests; both
# install what they need on first use. `make help` lists the rest.

SHELL        := /bin/bash
.DEFAULT_GOAL := help
.DELETE_ON_ERROR:
.SECONDARY:

# ---- user settings -----------------------------------------------------------
ENGINE  ?= lammps#       lammps | liggghts: the engine of the scene runs
NP      ?= 1#            MPI ranks per run
RUNS    ?= runs#         where run directories go (one per run)
FIGURES ?= figures#      where figure PNG + JSON go
PYTEST_ARGS ?=#          extra pytest arguments, e.g. -k contact

# ---- tools -------------------------------------------------------------------
VENV    := .venv
PY      := $(VENV)/bin/python
VENV_OK := $(VENV)/.installed
LIGGGHTS_OK := /usr/bin/liggghts /usr/bin/mpirun.openmpi
RUN     := $(PY) scripts/run.py
export PYTHONPATH := $(CURDIR)
export MPLBACKEND := Agg

DECKS_COMMON := $(wildcard decks/common/*.in decks/lammps/*.in decks/liggghts/*.in)

.PHONY: help figures test venv liggghts contact clean-runs

help:
	@echo "Hong & McLennan (1992) granular disks on LAMMPS and LIGGGHTS"
	@echo
	@echo "  make figures     every figure (installs what it needs)"
	@echo "  make test        the test suite, on both engines"
	@echo "  make contact     figures/contact: restitution, contact time and overlap vs dt/tc"
	@echo "  make venv        the Python venv with the pinned LAMMPS wheel"
	@echo "  make liggghts    LIGGGHTS 3.8 and OpenMPI from Debian (apt)"
	@echo "  make clean-runs  delete $(RUNS)/"
	@echo
	@echo "Variables: ENGINE=lammps|liggghts (now $(ENGINE)), NP=<MPI ranks> (now $(NP)),"
	@echo "           RUNS=<dir> (now $(RUNS)), FIGURES=<dir> (now $(FIGURES)), PYTEST_ARGS=..."

# ---- installation ------------------------------------------------------------
venv: $(VENV_OK)
$(VENV_OK): requirements.txt scripts/lammps_mpi_preload.pth
	python3 -m venv $(VENV)
	$(VENV)/bin/pip install --quiet --upgrade pip
	$(VENV)/bin/pip install --quiet -r requirements.txt
	# `import lammps` needs the wheel's libmpi.so.12 loaded first
	cp scripts/lammps_mpi_preload.pth \
	  "$$($(PY) -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')/"
	$(PY) -c 'import lammps; lammps.lammps(cmdargs=["-log","none","-screen","none"]).close()'
	touch $@

liggghts: $(LIGGGHTS_OK)
$(LIGGGHTS_OK) &:
	scripts/install_liggghts.sh

# ---- runs: one directory each, finished when done.json exists ----------------
# field N of a run name, fields separated by _
field = $(word $1,$(subst _, ,$2))

# runs/collision/ENGINE_KIND_vSPEED_spcSTEPS: K = 16 contact phases
$(RUNS)/collision/%/done.json: decks/collision.in $(DECKS_COMMON) | $(VENV_OK) $(LIGGGHTS_OK)
	$(RUN) $< $(@D) --quiet --engine $(call field,1,$*) \
	  -v kind $(call field,2,$*) -v v $(patsubst v%,%,$(call field,3,$*)) \
	  -v steps_per_contact $(patsubst spc%,%,$(call field,4,$*)) \
	  -v allow_unstable_dt 1 -v vmax 15 -v copies 16

# ---- figures -----------------------------------------------------------------
# the contact model's default steps per contact, read from its deck
DEFAULT_SPC    := $(shell awk '$$1 == "variable" && $$2 == "steps_per_contact" {print $$4}' decks/common/contact_model.in)
CONTACT_SPC    := 40 20 10 5 3 2 1.5
CONTACT_SPEEDS := 1 5 15
CONTACT_RUNS := $(foreach e,lammps liggghts,$(foreach k,pair wall,\
  $(foreach s,$(CONTACT_SPC),$(RUNS)/collision/$(e)_$(k)_v5_spc$(s)) \
  $(foreach v,$(CONTACT_SPEEDS),$(RUNS)/collision/$(e)_$(k)_v$(v)_spc$(DEFAULT_SPC))))

contact: $(FIGURES)/contact.png
$(FIGURES)/contact.png: scripts/fig_contact.py $(wildcard analysis/*.py) \
                        $(addsuffix /done.json,$(sort $(CONTACT_RUNS)))
	$(PY) scripts/fig_contact.py $(FIGURES)/contact $(DEFAULT_SPC) $(sort $(CONTACT_RUNS))

figures: contact

# ---- tests -------------------------------------------------------------------
test: $(VENV_OK) $(LIGGGHTS_OK)
	$(PY) -m pytest $(PYTEST_ARGS)

clean-runs:
	rm -rf $(RUNS)
