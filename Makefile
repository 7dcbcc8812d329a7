# Convenience front end to the CMake build (all real rules live in CMakeLists.txt).
#   make run          install missing packages, build, run the default job (see README)
#   make test         install missing packages, build, unit tests + fast verification (CTest);
#                     each fast study's tables are compared with reports/verify/fast/
#   make verify       verification studies, tables in $(BUILD)/verify-tables compared with
#                     reports/verify/ (tolerances: reports/verify/tolerances.ini)
#   make verify-full  the fine (slow) studies as well
#   make verify-machines  make test's and make verify's studies with one and two threads, the
#                     reference BLAS and another processor's OpenBLAS kernels, each against the
#                     references and against each other (verify/machines.sh; 30 to 65 minutes
#                     per configuration for make verify's studies alone, MACHINES_LABELS=verify)
#   make test-bless, verify-bless, verify-full-bless
#                     run the same studies and copy their tables over the references (deliberate)
#   make bench        benchmarks; rewrites reports/bench/
#   make bench-step   the Fig. 2 step, today's method against a candidate (bench/step.sh; -full: to t = 2)
#   make bench-stability  the stability map of the Fig. 2 step, dt against h_int (bench/stability.sh)
#   make bench-stokes-solvers  the Stokes system by UMFPACK against block-preconditioned FGMRES (bench/stokes_solvers.sh)
#   make sanitize     Debug build with AddressSanitizer + UBSan, unit tests and fast checks
#   make pilots       the guidance pilots of Figs. 3 to 6 (reproduce/pilots.sh; resumable, hours)
#   make nightly      the fast tests and a short case of every figure against data/reference/
#                     (reproduce/nightly.sh; one line per check); nightly-bless rewrites them
BUILD    ?= build
ASAN     ?= build-asan
JOBS     ?= 2
OUT      ?= out
CMAKE    ?= cmake

.PHONY: all deps deps-slurm build run test verify verify-full verify-machines reproduce-table2 noise-modes test-bless verify-bless verify-full-bless bench bench-step bench-step-full bench-stability bench-stokes-solvers sanitize nightly nightly-bless pilots clean

reproduce-fig%: deps build
	$(CMAKE) --build $(BUILD) --target $@

# Table II from the figures' summaries; the 1-mode content of the initial noise (Fig. 8 notes)
reproduce-table2 noise-modes: build
	$(CMAKE) --build $(BUILD) --target $@

all: build

deps:
	@bash scripts/install-deps.sh

# slurm-wlm and munge, for the Slurm test of the ensemble runner (make verify-full only)
deps-slurm:
	@bash scripts/install-deps.sh --slurm

$(BUILD)/CMakeCache.txt:
	$(CMAKE) -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release

build: $(BUILD)/CMakeCache.txt
	$(CMAKE) --build $(BUILD) -j$(JOBS)

# the main job: Fig. 2's cell from the polarised start to t = 2 (data/scenes/polarised.ini, about
# 4 minutes), its picture out/polarised/run.png; single-threaded BLAS, as every pfcell run here
run: deps build
	OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 ./$(BUILD)/pfcell run data/scenes/polarised.ini --out $(OUT)/polarised
	gnuplot -e "dir='$(OUT)/polarised'" reproduce/run.gp
	@echo "picture: $(OUT)/polarised/run.png"

test: deps build
	cd $(BUILD) && ctest -L fast --output-on-failure -j$(JOBS)

verify: build
	cd $(BUILD) && ctest -L verify --output-on-failure

verify-full: deps-slurm build
	cd $(BUILD) && ctest -L 'verify|full' --output-on-failure

verify-machines: deps build
	bash verify/machines.sh $(BUILD) . $(BUILD)/machines

# the compare tests (<study>_ref) copy instead of compare; a study failing its own checks is not blessed
test-bless: build
	cd $(BUILD) && REFCMP_BLESS=1 ctest -L fast --output-on-failure -j$(JOBS)

verify-bless: build
	cd $(BUILD) && REFCMP_BLESS=1 ctest -L verify --output-on-failure

verify-full-bless: build
	cd $(BUILD) && REFCMP_BLESS=1 ctest -L 'verify|full' --output-on-failure

bench: build
	$(CMAKE) --build $(BUILD) --target bench

bench-step bench-step-full bench-stability bench-stokes-solvers pilots: build
	$(CMAKE) --build $(BUILD) --target $@

sanitize: deps
	$(CMAKE) -S . -B $(ASAN) -DCMAKE_BUILD_TYPE=Debug -DPFCELL_SANITIZE=ON
	$(CMAKE) --build $(ASAN) -j$(JOBS)
	cd $(ASAN) && ctest -L unit --output-on-failure

nightly: deps build
	bash reproduce/nightly.sh $(BUILD)

nightly-bless: build
	NIGHTLY_BLESS=1 bash reproduce/nightly.sh $(BUILD)

clean:
	rm -rf $(BUILD) $(ASAN)
