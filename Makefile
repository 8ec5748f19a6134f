# Hong & McLennan (1992) granular disks on LAMMPS and LIGGGHTS.
# `make figures` builds the paper's figures, `make test` runs the tests;
# both install what they need on first use. `make help` lists the rest.
#
# Make is the front door; Snakemake (workflow/Snakefile) runs every engine
# run and figure underneath. Settings given on the command line
# (`make fig6 D=0.02 HOLES="8 15" ENGINE=liggghts`) or in a study file
# (STUDY=path.yaml) are read by workflow/build.py from the MAKEFLAGS make
# hands its recipes, and make's own variables below from the environment
# (they are exported): no setting is ever pasted into a shell command, so
# a value with spaces, quotes or semicolons is a value, checked like any
# other, before anything runs.

SHELL        := /bin/bash
.DEFAULT_GOAL := help
.DELETE_ON_ERROR:

# ---- make's own settings (everything else is a setting of the runs) ----------
RUNS     ?= runs#        where run directories go (one per run)
FIGURES  ?= figures#     where figure PNG + JSON go
EXECUTOR ?= local#       local | slurm (workflow/profiles/slurm)
CORES    ?= all#         cores Snakemake may use at once (all, or N >= 1)
STUDY    ?=#             a study config file (YAML): settings for the target
DRY_RUN  ?=#             1: list the jobs a target would run, run none (0: run)
OVERSUBSCRIBE ?=#        1: allow NP above this machine's cores
PYTEST_ARGS ?=#          extra pytest arguments, e.g. -k contact
TEST_WORKERS ?= auto#    pytest processes at once (pytest-xdist; auto: one a core)
TIER_ORDER ?= figures studies beverloo#  the tiers `make bench-tiers` times
export RUNS FIGURES EXECUTOR CORES STUDY DRY_RUN OVERSUBSCRIBE TIER_ORDER RUN

VENV    := .venv
PY      := $(VENV)/bin/python
VENV_OK := $(VENV)/.installed
LIGGGHTS_OK := /usr/bin/liggghts /usr/bin/mpirun.openmpi
export MPLBACKEND := Agg

BUILD = $(PY) -m workflow.build --from-make

FIGURE_TARGETS := contact settle fig1 fig3 fig4 fig5 fig6 fig7 onset clogging repose \
                  speed-accuracy stability-map beverloo silo-depth paper-table hard-vs-soft
TIERS := figures studies fidelity all

.PHONY: help venv liggghts $(FIGURE_TARGETS) $(TIERS) run bench bench-tiers test \
        test-fast test-cluster docs lab clean-runs

help:
	@echo "Hong & McLennan (1992) granular disks on LAMMPS and LIGGGHTS"
	@echo
	@echo "  make figures     the paper's figures: contact settle fig1 fig3-fig7 (every core)"
	@echo "  make studies     beyond the paper: onset clogging repose speed-accuracy stability-map"
	@echo "  make beverloo    the 2D Beverloo law from 2e4-disk silos (tens of core-minutes)"
	@echo "  make fidelity    what the paper leaves open: paper-table (D = 0.02-0.03), silo-depth"
	@echo "  make all         every tier"
	@echo "  make FIGURE      one figure: $(FIGURE_TARGETS)"
	@echo "  make run RUN=SCENE/NAME   one run, e.g. RUN=hopper/a~7"
	@echo "  make bench       benchmark: the scenes, LAMMPS's chute and lj, 1 and 2 ranks, REPEATS runs each"
	@echo "  make bench-tiers benchmark: the wall time of each tier of TIER_ORDER, on a RUNS"
	@echo "                  that holds the tiers before it (the first: an empty RUNS)"
	@echo "  make test        the whole test suite, on both engines"
	@echo "  make test-fast   the tests that start no engine (seconds)"
	@echo "  make test-cluster  a small study through a local SLURM cluster, against local"
	@echo "  make docs        docs/ from figures/*.json, notebooks rendered to HTML"
	@echo "  make lab         JupyterLab on the notebooks"
	@echo "  make venv | liggghts | clean-runs"
	@echo
	@echo "Settings, for any figure or tier: any deck input by its name (D=0.02,"
	@echo "overlap_tol=0.02, t_max=2, bed.seed=32452843) or ENGINE NP E E_T G KT SIDE SEED"
	@echo "MU MU_WALL PD A OMEGA FLOOR H T_RUN T_MAX OVERLAP_TOL SPC, and a figure's own"
	@echo "(HOLES, SEEDS, ...); STUDY=file.yaml gives them from a file (the command"
	@echo "line wins). Other than the defaults, a figure T goes to"
	@echo "FIGURES/T/<settings>.png beside FIGURES/T.png."
	@echo "Make's own: RUNS FIGURES EXECUTOR CORES STUDY DRY_RUN=1 OVERSUBSCRIBE=1"
	@echo "PYTEST_ARGS TEST_WORKERS TIER_ORDER"

# ---- installation ------------------------------------------------------------
venv: $(VENV_OK)
$(VENV_OK): requirements.txt pyproject.toml workflow/lammps_mpi_preload.pth
	python3 -m venv $(VENV)
	$(VENV)/bin/pip install --quiet --upgrade pip
	$(VENV)/bin/pip install --quiet -r requirements.txt
	$(VENV)/bin/pip install --quiet --no-deps -e .
	# `import lammps` needs the wheel's libmpi.so.12 loaded first
	cp workflow/lammps_mpi_preload.pth \
	  "$$($(PY) -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')/"
	$(PY) -c 'import lammps; lammps.lammps(cmdargs=["-log","none","-screen","none"]).close()'
	touch $@

liggghts: $(LIGGGHTS_OK)
$(LIGGGHTS_OK) &:
	workflow/install_liggghts.sh

# ---- the workflow: figures, tiers, runs ----------------------------------------
$(FIGURE_TARGETS) $(TIERS): | $(VENV_OK) $(LIGGGHTS_OK)
	$(BUILD) $(subst -,_,$@)

run: | $(VENV_OK) $(LIGGGHTS_OK)
	$(BUILD) --run

# ---- benchmarks (always rerun, one run at a time whatever CORES says) -------
bench: | $(VENV_OK) $(LIGGGHTS_OK)
	$(BUILD) bench --runs-below bench --cores 1 \
	  -- --forcerun settle hopper vibrate silo chute bench_lj gas figure_bench

# the tiers' wall times from an empty RUNS, in the order a fresh clone builds them
bench-tiers: | $(VENV_OK) $(LIGGGHTS_OK)
	$(PY) -m workflow.bench_tiers

# ---- tests -------------------------------------------------------------------
# a test file's tests share one worker (--dist loadfile): they share its beds
test: $(VENV_OK) $(LIGGGHTS_OK)
	$(PY) -m pytest -n $(TEST_WORKERS) --dist loadfile $(PYTEST_ARGS)

test-fast: $(VENV_OK)
	$(PY) -m pytest -m "not engine" $(PYTEST_ARGS)

test-cluster: $(VENV_OK) $(LIGGGHTS_OK)
	workflow/test_cluster.sh

# ---- docs and notebooks --------------------------------------------------------
docs: $(VENV_OK)
	$(PY) -m workflow.docs

# JupyterLab on the notebooks: jupytext's contents manager serves each .py
# as a notebook (notebooks/jupytext.toml: saving writes the .py); as root
# (the README's setup) Jupyter must be told so
lab: $(VENV_OK)
	cd notebooks && ../$(VENV)/bin/jupyter lab --ip 127.0.0.1 \
	  --ServerApp.contents_manager_class=jupytext.TextFileContentsManager \
	  $$( [ "$$(id -u)" = 0 ] && echo --allow-root )

# removes RUNS only if the workflow made it (its marker file) and it lies
# inside this checkout, never the checkout itself nor figures/, decks/, ...
clean-runs: $(VENV_OK)
	$(PY) -m workflow.clean
