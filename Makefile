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
SIDE    ?= 30#           settling: lattice side, N = SIDE^2 disks
E       ?= 0.95#         restitution of the scenes
SEED    ?= 15485863#     random seed (LIGGGHTS wants a prime > 10000)
HOLES   ?= 7 10 12#      hopper: hole widths in D (fig6)
G       ?= 40#           gravity of the scenes (the paper's stated value)
MU      ?= 0.5#          fig4: Coulomb friction, disk-disk and disk-wall

# ---- tools -------------------------------------------------------------------
VENV    := .venv
PY      := $(VENV)/bin/python
VENV_OK := $(VENV)/.installed
LIGGGHTS_OK := /usr/bin/liggghts /usr/bin/mpirun.openmpi
RUN     := $(PY) scripts/run.py
export PYTHONPATH := $(CURDIR)
export MPLBACKEND := Agg

DECKS_COMMON := $(wildcard decks/common/*.in decks/lammps/*.in decks/liggghts/*.in)

.PHONY: help figures test venv liggghts contact settle fig1 fig3 fig4 fig5 fig6 bench-settle clean-runs

help:
	@echo "Hong & McLennan (1992) granular disks on LAMMPS and LIGGGHTS"
	@echo
	@echo "  make figures     every figure (installs what it needs)"
	@echo "  make test        the test suite, on both engines"
	@echo "  make contact     figures/contact: restitution, contact time and overlap vs dt/tc"
	@echo "  make settle      figures/settle: the lattice settles into a triangular packing"
	@echo "  make fig1        paper fig 1: a Lennard-Jones liquid drains like Torricelli, grains do not"
	@echo "  make fig3        paper figs 1b, 3: free surface, tip and repose angles (8 D hole, MU)"
	@echo "  make fig4        paper fig 4: an arch blocks a 3 D hole (friction MU)"
	@echo "  make fig5        paper fig 5: flow patterns through a 10 D hole (+ fig5.gif)"
	@echo "  make fig6        paper fig 6: exit velocity against time, HOLES (in D)"
	@echo "  make bench-settle  benchmark: settling on both engines, 1 and 2 ranks"
	@echo "  make venv        the Python venv with the pinned LAMMPS wheel"
	@echo "  make liggghts    LIGGGHTS 3.8 and OpenMPI from Debian (apt)"
	@echo "  make clean-runs  delete $(RUNS)/"
	@echo
	@echo "Variables: ENGINE=lammps|liggghts (now $(ENGINE)), NP=<MPI ranks> (now $(NP)),"
	@echo "           SIDE=<lattice side> (now $(SIDE)), E=<restitution> (now $(E)),"
	@echo "           SEED=<prime> (now $(SEED)), HOLES=<widths in D> (now $(HOLES)),"
	@echo "           G=<gravity> (now $(G)), MU=<friction> (now $(MU)), RUNS=<dir> (now $(RUNS)),"
	@echo "           FIGURES=<dir> (now $(FIGURES)), PYTEST_ARGS=..."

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

# runs/settle/ENGINE_sSIDE_eE_gG_tTMAX_seedSEED_npNP[_muMU]; with _muMU the
# bed settles with friction MU (disks and walls)
$(RUNS)/settle/%/done.json: decks/settle.in $(DECKS_COMMON) | $(VENV_OK) $(LIGGGHTS_OK)
	$(RUN) $< $(@D) --engine $(call field,1,$*) \
	  --np $(patsubst np%,%,$(call field,7,$*)) \
	  -v side $(patsubst s%,%,$(call field,2,$*)) -v e $(patsubst e%,%,$(call field,3,$*)) \
	  -v g $(patsubst g%,%,$(call field,4,$*)) -v t_max $(patsubst t%,%,$(call field,5,$*)) \
	  -v seed $(patsubst seed%,%,$(call field,6,$*)) \
	  $(if $(call field,8,$*),-v mu $(patsubst mu%,%,$(call field,8,$*)) \
	    -v mu_wall $(patsubst mu%,%,$(call field,8,$*)))

# runs/hopper/ENGINE_sSIDE_eE_gG_seedSEED_aA_npNP starts from the settled bed
# runs/settle/ENGINE_sSIDE_eE_gG_t6_seedSEED_np1
bed_of = $(RUNS)/settle/$(subst $(SPACE),_,$(wordlist 1,4,$(subst _, ,$1)))_t6_$(call field,5,$1)_np1
SPACE := $(subst ,, )
.SECONDEXPANSION:
$(RUNS)/hopper/%/done.json: decks/hopper.in $(DECKS_COMMON) $$(call bed_of,$$*)/done.json \
                            | $(VENV_OK) $(LIGGGHTS_OK)
	$(RUN) $< $(@D) --engine $(call field,1,$*) \
	  --np $(patsubst np%,%,$(call field,7,$*)) --require $(call bed_of,$*) \
	  -v bed $(CURDIR)/$(call bed_of,$*)/bed.data \
	  -v e $(patsubst e%,%,$(call field,3,$*)) -v g $(patsubst g%,%,$(call field,4,$*)) \
	  -v a $(patsubst a%,%,$(call field,6,$*))

# runs/arch/ENGINE_sSIDE_eE_gG_seedSEED_aA_muMU_npNP: the same with friction
# (disk-disk and disk-wall), ended when the flow stops; runs/archf/... the
# same from a bed settled with that friction (less ordered)
friction_bed_of = $(call bed_of,$1)_$(call field,7,$1)
$(RUNS)/arch/%/done.json: BED = $(call bed_of,$*)
$(RUNS)/archf/%/done.json: BED = $(call friction_bed_of,$*)
$(RUNS)/arch/%/done.json: decks/hopper.in $(DECKS_COMMON) $$(call bed_of,$$*)/done.json \
                          | $(VENV_OK) $(LIGGGHTS_OK)
	$(ARCH_RUN)
$(RUNS)/archf/%/done.json: decks/hopper.in $(DECKS_COMMON) $$(call friction_bed_of,$$*)/done.json \
                           | $(VENV_OK) $(LIGGGHTS_OK)
	$(ARCH_RUN)
define ARCH_RUN
	$(RUN) $< $(@D) --engine $(call field,1,$*) \
	  --np $(patsubst np%,%,$(call field,8,$*)) --require $(BED) \
	  -v bed $(CURDIR)/$(BED)/bed.data \
	  -v e $(patsubst e%,%,$(call field,3,$*)) -v g $(patsubst g%,%,$(call field,4,$*)) \
	  -v a $(patsubst a%,%,$(call field,6,$*)) \
	  -v mu $(patsubst mu%,%,$(call field,7,$*)) -v mu_wall $(patsubst mu%,%,$(call field,7,$*)) \
	  -v t_max 5 -v t_quiet 0.1
endef

# A file that names a figure's inputs, rewritten only when they change, so
# that a figure is rebuilt when ENGINE (or another setting) changes.
inputs_stamp = $(shell mkdir -p $(RUNS)/.inputs; f=$(RUNS)/.inputs/$1; \
  [ "$$(cat $$f 2>/dev/null)" = "$2" ] || echo "$2" > $$f; echo $$f)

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

# the settled bed every later scene starts from, and its elastic contrast
# (e = 1), run for t = 1: longer than the inelastic bed needs to settle
SETTLED  := $(RUNS)/settle/$(ENGINE)_s$(SIDE)_e$(E)_g$(G)_t6_seed$(SEED)_np$(NP)
ELASTIC  := $(RUNS)/settle/$(ENGINE)_s$(SIDE)_e1_g$(G)_t1_seed$(SEED)_np$(NP)

settle: $(FIGURES)/settle.png
$(FIGURES)/settle.png: scripts/fig_settle.py $(wildcard analysis/*.py) \
                       $(SETTLED)/done.json $(ELASTIC)/done.json \
                       $(call inputs_stamp,settle,$(SETTLED) $(ELASTIC))
	$(PY) scripts/fig_settle.py $(FIGURES)/settle $(SETTLED) $(ELASTIC)

hopper_run = $(RUNS)/hopper/$(ENGINE)_s$(SIDE)_e$(E)_g$(G)_seed$(SEED)_a$1_np$(NP)
FIG6_RUNS := $(foreach a,$(HOLES),$(call hopper_run,$(a)))
FIG5_RUN  := $(call hopper_run,10)

fig6: $(FIGURES)/fig6.png
$(FIGURES)/fig6.png: scripts/fig6.py $(wildcard analysis/*.py) $(addsuffix /done.json,$(FIG6_RUNS)) \
                     $(call inputs_stamp,fig6,$(FIG6_RUNS))
	$(PY) scripts/fig6.py $(FIGURES)/fig6 $(FIG6_RUNS)

# the fluid contrast: a Lennard-Jones liquid, LAMMPS only
FLUID_RUN := $(RUNS)/fluid/lammps_a10_seed$(SEED)
$(RUNS)/fluid/%/done.json: decks/fluid_hopper.in decks/common/hole_geometry.in \
                           decks/common/discharge.in | $(VENV_OK)
	$(RUN) $< $(@D) --engine lammps --np $(NP) \
	  -v a $(patsubst a%,%,$(call field,2,$*)) -v seed $(patsubst seed%,%,$(call field,3,$*))

fig1: $(FIGURES)/fig1.png
$(FIGURES)/fig1.png: scripts/fig1.py $(wildcard analysis/*.py) $(FIG5_RUN)/done.json \
                     $(FLUID_RUN)/done.json $(call inputs_stamp,fig1,$(FIG5_RUN) $(FLUID_RUN))
	$(PY) scripts/fig1.py $(FIGURES)/fig1 $(FIG5_RUN) $(FLUID_RUN)

FIG4_RUN := $(RUNS)/arch/$(ENGINE)_s$(SIDE)_e$(E)_g$(G)_seed$(SEED)_a3_mu$(MU)_np$(NP)
fig4: $(FIGURES)/fig4.png
$(FIGURES)/fig4.png: scripts/fig4.py $(wildcard analysis/*.py) $(FIG4_RUN)/done.json \
                     $(call inputs_stamp,fig4,$(FIG4_RUN))
	$(PY) scripts/fig4.py $(FIGURES)/fig4 $(FIG4_RUN)

FIG3_RUNS := $(RUNS)/arch/$(ENGINE)_s$(SIDE)_e$(E)_g$(G)_seed$(SEED)_a8_mu$(MU)_np$(NP) \
             $(RUNS)/archf/$(ENGINE)_s$(SIDE)_e$(E)_g$(G)_seed$(SEED)_a8_mu$(MU)_np$(NP)
fig3: $(FIGURES)/fig3.png
$(FIGURES)/fig3.png: scripts/fig3.py $(wildcard analysis/*.py) $(addsuffix /done.json,$(FIG3_RUNS)) \
                     $(call inputs_stamp,fig3,$(FIG3_RUNS))
	$(PY) scripts/fig3.py $(FIGURES)/fig3 $(FIG3_RUNS)

fig5: $(FIGURES)/fig5.png
$(FIGURES)/fig5.png: scripts/fig5.py $(wildcard analysis/*.py) $(FIG5_RUN)/done.json \
                     $(call inputs_stamp,fig5,$(FIG5_RUN))
	$(PY) scripts/fig5.py $(FIGURES)/fig5 $(FIG5_RUN)

figures: contact settle fig1 fig3 fig4 fig5 fig6

# ---- benchmarks (always rerun, one configuration at a time) ----------------
bench-settle: | $(VENV_OK) $(LIGGGHTS_OK)
	$(PY) scripts/bench_settle.py $(FIGURES)/bench_settle $(RUNS)/bench/settle \
	  side=$(SIDE) e=$(E) seed=$(SEED)

# ---- tests -------------------------------------------------------------------
test: $(VENV_OK) $(LIGGGHTS_OK)
	$(PY) -m pytest $(PYTEST_ARGS)

clean-runs:
	rm -rf $(RUNS)
