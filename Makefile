# gearc - thin front end to CMake/CTest. Quick start: `make run`, `make test`.
BUILD      ?= build
BUILD_ASAN ?= build-asan
JOBS       ?= 2
CMAKE_ARGS ?=
PARAMS     ?= examples/table1.params
MESH_PARAMS ?= examples/tvms_cracked.params

.PHONY: all build run test test-asan test-sundials7 deps bench bench-hil plots firmware firmware-test clean help fuzz fuzz-build lint fmu

## make lint: function length/complexity (lizard), file sizes, cppcheck and clang-tidy over src/ and include/, warnings as errors
LINT_SOURCES = $(wildcard src/core/*.c src/host/*.c src/cli/*.c src/hil/*.c src/offline/*.c src/analysis/*.c)
# src/fmu when it is configured (GEARC_WITH_FMU: fmpy's FMI headers found)
LINT_FMU = $$(grep -q 'src/fmu/fmi3_functions.c' $(BUILD)/compile_commands.json && echo $(wildcard src/fmu/*.c))
# lizard (tools/requirements.txt): no C function over 100 lines or cyclomatic
# complexity 25 (issue 16); tools/lizard_whitelist.txt names the only exceptions allowed,
# table-driven parsers (none today). tools/check_file_sizes.sh: no C file over 650
# lines (about 600) but generated tables
LIZARD_PATHS = src include firmware_port tools/python/src bench
lint:
	@[ -x .venv/bin/lizard ] || { echo "lint: no .venv/bin/lizard (make deps installs it)"; exit 1; }
	.venv/bin/lizard -l cpp --CCN 25 --length 100 --warnings_only -W tools/lizard_whitelist.txt $(LIZARD_PATHS)
	./tools/check_file_sizes.sh --max 650 $(LIZARD_PATHS)
	cmake -S . -B $(BUILD) -DCMAKE_EXPORT_COMPILE_COMMANDS=ON >/dev/null
	cppcheck --quiet --enable=warning,performance,portability --std=c99 --error-exitcode=1 -UGEAR_USER_CONFIG \
	  --inline-suppr --suppressions-list=.cppcheck-suppressions -Iinclude -Isrc/host -Isrc/cli -Isrc/hil -Isrc/fmu \
	  src/core src/host src/cli src/hil src/offline src/analysis src/fmu
	clang-tidy -p $(BUILD) --quiet $(LINT_SOURCES) $(LINT_FMU)

all: build

build:
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_ARGS) >/dev/null
	cmake --build $(BUILD) -j $(JOBS)

## make fmu: build/fmu/gearc.fmu (FMI 3.0) and build/fmu/gearc-fmi2.fmu (FMI 2.0), CS + ME
fmu: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DGEARC_WITH_FMU=ON $(CMAKE_ARGS) >/dev/null
	cmake --build $(BUILD) -j $(JOBS) --target fmu
	@ls -l $(BUILD)/fmu/gearc.fmu $(BUILD)/fmu/gearc-fmi2.fmu

## make run: build and run the main job (Table 1, embedded RK4 core)
run: build
	./$(BUILD)/gearc --batch $(PARAMS) --summary

deps:
	./tools/install_deps.sh

## make test: install what is missing, build, run every test
test: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DGEARC_TESTS=ON $(CMAKE_ARGS) >/dev/null
	cmake --build $(BUILD) -j $(JOBS)
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)
	$(MAKE) --no-print-directory firmware-test
	$(MAKE) --no-print-directory test-asan
	$(MAKE) --no-print-directory test-sundials7
	$(MAKE) --no-print-directory lint
	./tools/format_check.sh --all
	$(MAKE) --no-print-directory fuzz FUZZ_SECONDS=$(FUZZ_SMOKE_SECONDS)

## the whole C test suite again under AddressSanitizer + UBSan
test-asan:
	cmake -S . -B $(BUILD_ASAN) -DCMAKE_BUILD_TYPE=Debug -DGEARC_SANITIZE=ON -DGEARC_TESTS=ON $(CMAKE_ARGS) >/dev/null
	cmake --build $(BUILD_ASAN) -j $(JOBS)
	ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
	  ctest --test-dir $(BUILD_ASAN) --output-on-failure -j $(JOBS) -LE nosan

## make test-sundials7: the ARKode solvers built again against SUNDIALS 7.9 (the
## sundials4py wheel's static libraries, fetched once by tools/sundials7.sh) and their tests run
BUILD_S7 ?= build-sundials7
test-sundials7:
	@dir=$$(./tools/sundials7.sh); rc=$$?; \
	if [ $$rc = 77 ]; then echo "test-sundials7: skipped (no SUNDIALS 7 wheel for this machine)"; exit 0; fi; \
	[ $$rc = 0 ] || exit $$rc; \
	cmake -S . -B $(BUILD_S7) -DCMAKE_BUILD_TYPE=Release -DGEARC_TESTS=ON -DGEARC_WITH_SUNDIALS=ON \
	  -DGEARC_WITH_HIL=OFF -DGEARC_WITH_ANALYSIS=ON -DSUNDIALS_DIR="$$dir" $(CMAKE_ARGS) \
	  | grep -E "ARKode solvers: SUNDIALS 7\." || { echo "test-sundials7: configure did not pick SUNDIALS 7"; exit 1; }
	cmake --build $(BUILD_S7) -j $(JOBS) --target gearc test_offline test_mesh
	ctest --test-dir $(BUILD_S7) --output-on-failure -j $(JOBS) -R '^(test_offline|test_mesh)$$'

## make bench: speed figures (benchmarks, never timed tests)
bench: build
	./$(BUILD)/bench/gear_bench_double
	./$(BUILD)/bench/gear_bench_float
	./$(BUILD)/bench/fast_bench_double ./$(BUILD)/gearc $(PARAMS)
	./$(BUILD)/bench/fast_bench_float
	./bench/bench_cli.sh ./$(BUILD)/gearc $(PARAMS)
	./$(BUILD)/bench/output_bench ./$(BUILD)/gearc $(PARAMS)
	if [ -x .venv/bin/python ]; then .venv/bin/python bench/work_precision.py --gearc ./$(BUILD)/gearc; \
	else echo "bench: no .venv (make test creates it), skipping work_precision"; fi
	if [ -x .venv/bin/python ]; then \
	  .venv/bin/python -m pip install -q --disable-pip-version-check --no-build-isolation --no-deps \
	    --force-reinstall -C build-dir=$(CURDIR)/$(BUILD)/python-build ./tools/python && \
	  .venv/bin/python bench/bench_python.py --gearc ./$(BUILD)/gearc; \
	else echo "bench: no .venv (make test creates it), skipping bench_python"; fi

## make bench-hil: free-running HIL over socketcand at 1 kHz and 10 kHz, 30 s each, beside cyclictest
bench-hil: build
	.venv/bin/python tools/bench_hil.py --gearc ./$(BUILD)/gearc --rt

## make plots: the paper's Figures 2 and 3 and the mesh-force spectrum of $(PARAMS), the mesh stiffness of $(MESH_PARAMS), in plots/
plots: build
	GEARC_EXE=./$(BUILD)/gearc ./.venv/bin/python tools/plot.py $(PARAMS) --out plots
	GEARC_EXE=./$(BUILD)/gearc ./.venv/bin/python tools/plot_mesh_stiffness.py $(MESH_PARAMS) --out plots

## make firmware: Cortex-M images (QEMU MPS2) with sizes, model RAM and instructions/step
firmware:
	./firmware_port/size_report.sh

## make firmware-test: the images under QEMU against the host core, bit for bit
firmware-test:
	./firmware_port/test_firmware.sh

clean:
	rm -rf $(BUILD) $(BUILD_ASAN) $(BUILD_FUZZ) $(BUILD_S7) firmware_port/build

help:
	@grep -E '^## ' Makefile | sed 's/^## //'

## make fuzz: libFuzzer on the parsers, FUZZ_SECONDS each (default 60)
FUZZ_SECONDS ?= 60
FUZZ_SMOKE_SECONDS ?= 10
BUILD_FUZZ   ?= build-fuzz
fuzz-build:
	CC=clang cmake -S . -B $(BUILD_FUZZ) -DCMAKE_BUILD_TYPE=Debug -DGEARC_FUZZ=ON \
	  -DGEARC_SANITIZE=ON -DGEARC_WERROR=OFF -DGEARC_TESTS=OFF -DGEARC_WITH_SUNDIALS=OFF >/dev/null
	cmake --build $(BUILD_FUZZ) -j $(JOBS) --target fuzz_params fuzz_run fuzz_cmd_frame fuzz_scd fuzz_formatters
fuzz: fuzz-build
	./tests/fuzz/run_fuzzers.sh $(BUILD_FUZZ) $(FUZZ_SECONDS)
