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
PD      ?= 0.15#         disordered beds: diameters uniform in D (1 -+ PD)

# ---- tools -------------------------------------------------------------------
VENV    := .venv
PY      := $(VENV)/bin/python
VENV_OK := $(VENV)/.installed
LIGGGHTS_OK := /usr/bin/liggghts /usr/bin/mpirun.openmpi
RUN     := $(PY) scripts/run.py
export PYTHONPATH := $(CURDIR)
export MPLBACKEND := Agg

DECKS_COMMON := $(wildcard decks/common/*.in decks/lammps/*.in decks/liggghts/*.in)

.PHONY: help figures test venv liggghts contact settle fig1 fig3 fig4 fig5 fig6 fig7 onset clogging speed-accuracy stability-map beverloo bench clean-runs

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
	@echo "  make fig7        paper fig 7: vibrated floor, omega >> and << the collision rate"
	@echo "  make onset       expansion and temperature against Gamma: fixed A vs fixed omega"
	@echo "  make clogging    jamming probability against the hole (CLOG_SEEDS runs each, MU 0 and"
	@echo "                   0.5) and avalanche sizes under repeated tapping"
	@echo "  make speed-accuracy  error against cost over stiffness and dt/tc, per scene"
	@echo "  make stability-map   stable / inaccurate / unstable over (kn, dt/tc); the guards"
	@echo "  make beverloo    beyond the paper: the 2D Beverloo law from 2e4-disk silos (BEV_HOLES,"
	@echo "                   BEV_SEEDS; BEV_MU=0.5 writes figures/beverloo_mu0p5)"
	@echo "  make bench       benchmark: settling on LAMMPS gran/hooke, LAMMPS granular and"
	@echo "                   LIGGGHTS (1 and 2 ranks), and a chute like LAMMPS's bench/in.chute"
	@echo "  make venv        the Python venv with the pinned LAMMPS wheel"
	@echo "  make liggghts    LIGGGHTS 3.8 and OpenMPI from Debian (apt)"
	@echo "  make clean-runs  delete $(RUNS)/"
	@echo
	@echo "Variables: ENGINE=lammps|liggghts (now $(ENGINE)), NP=<MPI ranks> (now $(NP)),"
	@echo "           SIDE=<lattice side> (now $(SIDE)), E=<restitution> (now $(E)),"
	@echo "           SEED=<prime> (now $(SEED)), HOLES=<widths in D> (now $(HOLES)),"
	@echo "           G=<gravity> (now $(G)), MU=<friction> (now $(MU)), PD=<dispersity> (now $(PD)),"
	@echo "           RUNS=<dir> (now $(RUNS)),"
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

# runs/settle/ENGINE_sSIDE_eE_gG_tTMAX_seedSEED_npNP[_muMU[_pdW]]; with _muMU
# the bed settles with friction MU (disks and walls), with _pdW its disks are
# polydisperse, diameters uniform in D (1 -+ W), drawn with SEED (LAMMPS only)
$(RUNS)/settle/%/done.json: decks/settle.in $(DECKS_COMMON) | $(VENV_OK) $(LIGGGHTS_OK)
	$(RUN) $< $(@D) --engine $(call field,1,$*) \
	  --np $(patsubst np%,%,$(call field,7,$*)) \
	  -v side $(patsubst s%,%,$(call field,2,$*)) -v e $(patsubst e%,%,$(call field,3,$*)) \
	  -v g $(patsubst g%,%,$(call field,4,$*)) -v t_max $(patsubst t%,%,$(call field,5,$*)) \
	  -v seed $(patsubst seed%,%,$(call field,6,$*)) \
	  $(if $(call field,8,$*),-v mu $(patsubst mu%,%,$(call field,8,$*)) \
	    -v mu_wall $(patsubst mu%,%,$(call field,8,$*))) \
	  $(if $(call field,9,$*),-v dispersity $(patsubst pd%,%,$(call field,9,$*)) \
	    -v dispersity_seed $(patsubst seed%,%,$(call field,6,$*)))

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
# same from a bed settled with that friction (less ordered); runs/archp/...
# the same from a frictionless polydisperse bed (disordered, LAMMPS only)
friction_bed_of = $(call bed_of,$1)_$(call field,7,$1)
polydisperse_bed_of = $(call bed_of,$1)_mu0_pd$(PD)
$(RUNS)/arch/%/done.json: BED = $(call bed_of,$*)
$(RUNS)/archf/%/done.json: BED = $(call friction_bed_of,$*)
$(RUNS)/archp/%/done.json: BED = $(call polydisperse_bed_of,$*)
$(RUNS)/arch/%/done.json: decks/hopper.in $(DECKS_COMMON) $$(call bed_of,$$*)/done.json \
                          | $(VENV_OK) $(LIGGGHTS_OK)
	$(ARCH_RUN)
$(RUNS)/archf/%/done.json: decks/hopper.in $(DECKS_COMMON) $$(call friction_bed_of,$$*)/done.json \
                           | $(VENV_OK) $(LIGGGHTS_OK)
	$(ARCH_RUN)
$(RUNS)/archp/%/done.json: decks/hopper.in $(DECKS_COMMON) $$(call polydisperse_bed_of,$$*)/done.json \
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

# runs/vibrate/ENGINE_sSIDE_eE_gG_seedSEED_aA_wOMEGA_FLOOR_hH_tT_kTK_npNP: the
# bed settled with the same e and g, given Maxwellian velocities at kT = K
# (0: at rest), vibrated with amplitude A (in D) and angular frequency
# OMEGA, FLOOR = moving | stationary, in a box H tall, for a time T
$(RUNS)/vibrate/%/done.json: decks/vibrate.in $(DECKS_COMMON) $$(call bed_of,$$*)/done.json \
                             | $(VENV_OK) $(LIGGGHTS_OK)
	$(RUN) $< $(@D) --engine $(call field,1,$*) \
	  --np $(patsubst np%,%,$(call field,12,$*)) --require $(call bed_of,$*) \
	  -v bed $(CURDIR)/$(call bed_of,$*)/bed.data \
	  -v kT_start $(patsubst kT%,%,$(call field,11,$*)) \
	  -v e $(patsubst e%,%,$(call field,3,$*)) -v g $(patsubst g%,%,$(call field,4,$*)) \
	  -v A_D $(patsubst a%,%,$(call field,6,$*)) -v omega $(patsubst w%,%,$(call field,7,$*)) \
	  -v floor $(call field,8,$*) -v H $(patsubst h%,%,$(call field,9,$*)) \
	  -v t_run $(patsubst t%,%,$(call field,10,$*))

# runs/clog/ENGINE_sSIDE_eE_gG_seedSEED_aA_muMU_pdW_nNSTOP_npNP: one member of
# a clogging ensemble: its own polydisperse bed (dispersity W, drawn with
# SEED, settled without friction), discharged with friction MU; ends jammed
# or after NSTOP exits.
# runs/stir/ENGINE_sSIDE_eE_gG_seedSEED_aA_muMU_pdW_kSTIRS_npNP: the same,
# tapped after each of its first STIRS jams (avalanches)
clog_bed_of = $(call bed_of,$1)_mu0_$(call field,8,$1)
$(RUNS)/clog/%/done.json $(RUNS)/stir/%/done.json: BED = $(call clog_bed_of,$*)
$(RUNS)/clog/%/done.json: decks/hopper.in $(DECKS_COMMON) $$(call clog_bed_of,$$*)/done.json \
                          | $(VENV_OK) $(LIGGGHTS_OK)
	$(CLOG_RUN) -v n_stop $(patsubst n%,%,$(call field,9,$*)) -v t_max 3
$(RUNS)/stir/%/done.json: decks/hopper.in $(DECKS_COMMON) $$(call clog_bed_of,$$*)/done.json \
                          | $(VENV_OK) $(LIGGGHTS_OK)
	$(CLOG_RUN) -v n_stirs $(patsubst k%,%,$(call field,9,$*)) -v t_max 6
define CLOG_RUN
	$(RUN) $< $(@D) --quiet --engine $(call field,1,$*) \
	  --np $(patsubst np%,%,$(call field,10,$*)) --require $(BED) \
	  -v bed $(CURDIR)/$(BED)/bed.data \
	  -v e $(patsubst e%,%,$(call field,3,$*)) -v g $(patsubst g%,%,$(call field,4,$*)) \
	  -v a $(patsubst a%,%,$(call field,6,$*)) \
	  -v mu $(patsubst mu%,%,$(call field,7,$*)) -v mu_wall $(patsubst mu%,%,$(call field,7,$*)) \
	  -v t_quiet 0.1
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
# the disordered bed needs LAMMPS (polydisperse disks: decks/common/disks.in)
FIG3_RUNS += $(if $(filter lammps,$(ENGINE)),$(RUNS)/archp/$(ENGINE)_s$(SIDE)_e$(E)_g$(G)_seed$(SEED)_a8_mu$(MU)_np$(NP))
fig3: $(FIGURES)/fig3.png
$(FIGURES)/fig3.png: scripts/fig3.py $(wildcard analysis/*.py) $(addsuffix /done.json,$(FIG3_RUNS)) \
                     $(call inputs_stamp,fig3,$(FIG3_RUNS))
	$(PY) scripts/fig3.py $(FIGURES)/fig3 $(FIG3_RUNS)

fig5: $(FIGURES)/fig5.png
$(FIGURES)/fig5.png: scripts/fig5.py $(wildcard analysis/*.py) $(FIG5_RUN)/done.json \
                     $(call inputs_stamp,fig5,$(FIG5_RUN))
	$(PY) scripts/fig5.py $(FIGURES)/fig5 $(FIG5_RUN)

# ---- vibrated floor (paper fig 7) and the onset of fluidization -------------
# the paper's two regimes, on its stationary floor and on a moving one, with
# its e = 0.97, in a box tall enough for the 11.5 D stroke, each from the
# paper's initial temperature (kT 1.4 and 3.1: its beds start hot)
FIG7_E  := 0.97
vibrate_run = $(RUNS)/vibrate/$(ENGINE)_s$(SIDE)_e$1_g$(G)_seed$(SEED)_a$2_w$3_$4_h$5_t$6_kT$7_np$(NP)
FIG7_RUNS := $(foreach f,stationary moving,$(call vibrate_run,$(FIG7_E),0.1,3000,$(f),2,0.5,1.4) \
                                          $(call vibrate_run,$(FIG7_E),11.5,22,$(f),2,2,3.1))
fig7: $(FIGURES)/fig7.png
$(FIGURES)/fig7.png: scripts/fig7.py $(wildcard analysis/*.py) $(addsuffix /done.json,$(FIG7_RUNS)) \
                     $(call inputs_stamp,fig7,$(FIG7_RUNS))
	$(PY) scripts/fig7.py $(FIGURES)/fig7 $(FIG7_RUNS)

# Gamma = A omega^2 / g along two paths: omega fixed at the paper's 50 with A
# rising, and A fixed at the paper's 0.1 D with omega rising (to omega above
# the collision rate); both floor models
ONSET_GAMMA       := 0.5 1 2 4 8
ONSET_GAMMA_HIGH  := 32 128
ONSET_OMEGA       := 50
ONSET_A_D         := 0.1
# every onset run starts from the settled bed stirred to kT = ONSET_KT: the
# stationary floor cannot set a bed at rest in motion (it kicks a disk only
# when its contact with the floor ends), and the moving floor's bed cools
# back to rest within a few hundredths of tau below Gamma = 1
ONSET_KT          := 0.1
D_OF_DECKS        := $(shell awk '$$1 == "variable" && $$2 == "D" {print $$4}' decks/common/disk_defaults.in)
onset_A_D   = $(shell awk 'BEGIN {printf "%.4g", $1 * $(G) / ($(ONSET_OMEGA)^2 * $(D_OF_DECKS))}')
onset_omega = $(shell awk 'BEGIN {printf "%.4g", sqrt($1 * $(G) / ($(ONSET_A_D) * $(D_OF_DECKS)))}')
ONSET_RUNS := $(foreach f,moving stationary,\
  $(foreach G_,$(ONSET_GAMMA),$(call vibrate_run,$(E),$(call onset_A_D,$(G_)),$(ONSET_OMEGA),$(f),1.5,1,$(ONSET_KT))) \
  $(foreach G_,$(ONSET_GAMMA) $(ONSET_GAMMA_HIGH),$(call vibrate_run,$(E),$(ONSET_A_D),$(call onset_omega,$(G_)),$(f),1.5,1,$(ONSET_KT))))
onset: $(FIGURES)/onset.png
$(FIGURES)/onset.png: scripts/onset.py $(wildcard analysis/*.py) $(addsuffix /done.json,$(ONSET_RUNS)) \
                      $(call inputs_stamp,onset,$(ONSET_RUNS))
	$(PY) scripts/onset.py $(FIGURES)/onset $(ONSET_OMEGA) $(ONSET_A_D) $(ONSET_RUNS)

# ---- clogging: jamming probability against the hole, avalanches -------------
# ensembles of disordered beds: each member settles its own polydisperse bed
# (PD, drawn with the member's seed; LAMMPS only, whatever ENGINE) of CLOG_SIDE^2 disks
# (about 12 layers, so that CLOG_SEEDS runs per hole and friction stay
# affordable); a run "jams" if it stops before CLOG_N disks are out
CLOG_SIDE   ?= 20
CLOG_SEEDS  ?= 20
CLOG_N      ?= 50
CLOG_HOLES  ?= 2 3 4 5 6 7
CLOG_MUS    ?= 0 0.5
STIR_HOLE   ?= 3
STIR_SEEDS  ?= 2
STIR_MAX    ?= 12
# primes above 10^5 (LIGGGHTS wants prime seeds), one per ensemble member
primes = $(shell awk 'BEGIN {n = 0; for (p = 100003; n < $1; p += 2) {q = 1; \
  for (d = 3; d * d <= p; d += 2) if (p % d == 0) {q = 0; break}; if (q) {printf "%d ", p; n++}}}')
CLOG_PRIMES := $(call primes,$(CLOG_SEEDS))
CLOG_ENGINE := lammps
clog_run = $(RUNS)/clog/$(CLOG_ENGINE)_s$(CLOG_SIDE)_e$(E)_g$(G)_seed$3_a$1_mu$2_pd$(PD)_n$(CLOG_N)_np$(NP)
stir_run = $(RUNS)/stir/$(CLOG_ENGINE)_s$(CLOG_SIDE)_e$(E)_g$(G)_seed$1_a$(STIR_HOLE)_mu$(MU)_pd$(PD)_k$(STIR_MAX)_np$(NP)
CLOG_RUNS := $(foreach m,$(CLOG_MUS),$(foreach a,$(CLOG_HOLES),$(foreach j,$(CLOG_PRIMES),$(call clog_run,$(a),$(m),$(j)))))
STIR_RUNS := $(foreach j,$(wordlist 1,$(STIR_SEEDS),$(CLOG_PRIMES)),$(call stir_run,$(j)))
clogging: $(FIGURES)/clogging.png
$(FIGURES)/clogging.png: scripts/clogging.py $(wildcard analysis/*.py) \
                         $(addsuffix /done.json,$(CLOG_RUNS) $(STIR_RUNS)) \
                         $(call inputs_stamp,clogging,$(CLOG_RUNS) -- $(STIR_RUNS))
	$(PY) scripts/clogging.py $(FIGURES)/clogging $(CLOG_N) $(CLOG_RUNS) -- $(STIR_RUNS)

# ---- speed against accuracy, and where the method breaks ---------------------
# sweeps of stiffness and dt/tc over the scenes (runs/sweep/..., reused when
# finished; their names do not spell the decks' contents, so delete
# $(RUNS)/sweep after changing a deck)
speed-accuracy: $(FIGURES)/speed_accuracy.png
$(FIGURES)/speed_accuracy.png: scripts/speed_accuracy.py scripts/sweep_runs.py $(wildcard analysis/*.py) \
    $(DECKS_COMMON) decks/collision.in decks/settle.in decks/hopper.in decks/vibrate.in | $(VENV_OK) $(LIGGGHTS_OK)
	$(PY) scripts/speed_accuracy.py $(FIGURES)/speed_accuracy $(RUNS)/sweep --jobs 2 --np 1

stability-map: $(FIGURES)/stability_map.png
$(FIGURES)/stability_map.png: scripts/stability_map.py scripts/sweep_runs.py $(wildcard analysis/*.py) \
    $(DECKS_COMMON) decks/settle.in decks/collision.in | $(VENV_OK) $(LIGGGHTS_OK)
	$(PY) scripts/stability_map.py $(FIGURES)/stability_map $(RUNS)/sweep --jobs 2 --np 1

# ---- the 2D Beverloo law (issue 9): constant-head silos, decks/silo.in ------
BEV_N     ?= 20000#      disks per silo
BEV_WIDTH ?= 80#         silo width [D] (>= 2.5 x the widest hole)
BEV_HOLES ?= 5:1.75 7:1.1 10:0.75 14:0.6 20:0.55 30:0.55#  hole [D]:t_run [T]
BEV_MU    ?= 0#          friction, disk-disk and disk-wall (0.5: frictional)
BEV_SPC   ?= 10#         steps per contact (deck default 20)
BEV_VF    ?= 1.5#        vmax_factor (the deck's default)
BEV_SEEDS ?= 15485863 32452843#  one run per hole and seed (primes > 10000)

# runs/beverloo/ENGINE_nN_wWIDTH_aA_tT_muMU_seedSEED_spcS_vfF_npNP: N disks
# in a silo WIDTH D wide, hole A D, run for T, friction MU (disks and walls),
# steps_per_contact S, vmax_factor F, on NP ranks
$(RUNS)/beverloo/%/done.json: decks/silo.in $(DECKS_COMMON) | $(VENV_OK) $(LIGGGHTS_OK)
	$(RUN) $< $(@D) --engine $(call field,1,$*) \
	  --np $(patsubst np%,%,$(call field,10,$*)) \
	  -v N $(patsubst n%,%,$(call field,2,$*)) -v width $(patsubst w%,%,$(call field,3,$*)) \
	  -v a $(patsubst a%,%,$(call field,4,$*)) -v t_run $(patsubst t%,%,$(call field,5,$*)) \
	  -v mu $(patsubst mu%,%,$(call field,6,$*)) -v mu_wall $(patsubst mu%,%,$(call field,6,$*)) \
	  -v seed $(patsubst seed%,%,$(call field,7,$*)) \
	  -v steps_per_contact $(patsubst spc%,%,$(call field,8,$*)) \
	  -v vmax_factor $(patsubst vf%,%,$(call field,9,$*))

bev_hole = $(word 1,$(subst :, ,$1))
bev_time = $(word 2,$(subst :, ,$1))
beverloo_run = $(RUNS)/beverloo/$(ENGINE)_n$(BEV_N)_w$(BEV_WIDTH)_a$(call bev_hole,$1)_t$(call bev_time,$1)_mu$(BEV_MU)_seed$2_spc$(BEV_SPC)_vf$(BEV_VF)_np$(NP)
BEV_RUNS := $(foreach s,$(BEV_SEEDS),$(foreach h,$(BEV_HOLES),$(call beverloo_run,$h,$s)))

# figures/beverloo (frictionless) or figures/beverloo_muMU (0.5 -> 0p5: a
# dot would read as the file's suffix)
BEV_STEM := beverloo$(if $(filter-out 0,$(BEV_MU)),_mu$(subst .,p,$(BEV_MU)))
beverloo: $(FIGURES)/$(BEV_STEM).png
$(FIGURES)/$(BEV_STEM).png: scripts/beverloo.py $(wildcard analysis/*.py) \
                         $(addsuffix /done.json,$(BEV_RUNS)) \
                         $(call inputs_stamp,$(BEV_STEM),$(BEV_RUNS))
	$(PY) scripts/beverloo.py $(FIGURES)/$(BEV_STEM) $(BEV_RUNS)

figures: contact settle fig1 fig3 fig4 fig5 fig6 fig7 onset clogging speed-accuracy stability-map

# ---- benchmarks (always rerun, one configuration at a time) ----------------
bench: | $(VENV_OK) $(LIGGGHTS_OK)
	$(PY) scripts/bench.py $(FIGURES)/bench $(RUNS)/bench \
	  side=$(SIDE) e=$(E) seed=$(SEED)

# ---- tests -------------------------------------------------------------------
test: $(VENV_OK) $(LIGGGHTS_OK)
	$(PY) -m pytest $(PYTEST_ARGS)

clean-runs:
	rm -rf $(RUNS)
