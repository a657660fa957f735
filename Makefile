# Tandem: the two commands a new user needs are `make demo` and `make test`.
# Each installs missing Debian packages, configures (Release, C++20), builds and runs.
BUILD_DIR ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=

.PHONY: all deps configure build demo test test-sanitize test-sanitize-ci bench format clean

all: build

deps:
	@bash scripts/install-deps.sh $(BUILD_DIR)

$(BUILD_DIR)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)

configure: $(BUILD_DIR)/CMakeCache.txt

build: deps configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

demo: build
	./$(BUILD_DIR)/tandem demo

test: build
	ctest --test-dir $(BUILD_DIR) --output-on-failure -j $(JOBS)

# The same tests built with AddressSanitizer + UndefinedBehaviorSanitizer, assertions on (Eigen's,
# libstdc++'s _GLIBCXX_ASSERTIONS), -O1 -g1 to keep the build short; no benchmarks. Any report
# fails its test. SANITIZE_CTEST_FLAGS narrows the run (e.g. -LE full).
SANITIZE_DIR ?= build-sanitize
SANITIZE ?= address,undefined
SANITIZE_CTEST_FLAGS ?=
# What to build there (default: everything but the benchmarks).
SANITIZE_TARGETS ?= all
# The CI subset (.ci/run): the algorithm, simulation and runtime modules' tests, not app/ (the
# CLI and whole-scenario runs, the slowest to build and to run under ASan; the golden and full
# tests need the CLI too). `make test-sanitize` alone runs everything.
# One target that depends on those test binaries (src/tandem/CMakeLists.txt), so they build in parallel.
SANITIZE_CI_TARGETS = tandem_sanitize_ci_tests
# halt_on_error: the first report ends the binary; detect_leaks: leaks are reports too.
SANITIZE_ENV = ASAN_OPTIONS=halt_on_error=1:detect_leaks=1:abort_on_error=0:strict_string_checks=1 \
               UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1

$(SANITIZE_DIR)/CMakeCache.txt: | deps
	cmake -S . -B $(SANITIZE_DIR) -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1" \
	  -DTANDEM_SANITIZE=$(SANITIZE) -DTANDEM_BENCH=OFF $(CMAKE_FLAGS)

# The node tests find their npm packages under <build dir>/npm: the sanitized build uses those
# `make deps` put into $(BUILD_DIR) (without them node.mcap, .live-protocol and .page failed with
# "Cannot find module").
test-sanitize: deps $(SANITIZE_DIR)/CMakeCache.txt
	ln -sfn $(abspath $(BUILD_DIR))/npm $(SANITIZE_DIR)/npm
	$(SANITIZE_ENV) cmake --build $(SANITIZE_DIR) -j $(JOBS) --target $(SANITIZE_TARGETS)
	$(SANITIZE_ENV) ctest --test-dir $(SANITIZE_DIR) --output-on-failure -j $(JOBS) $(SANITIZE_CTEST_FLAGS)

# Also left out of the CI stage (they run in `make test`, and in the whole `make test-sanitize`):
# the tests whose time is CBC's (not instrumented) under wall-time budgets: 50 s of the stage's
# 224 s of test time for little instrumented code, which the other Replan/LineSimulation tests run.
SANITIZE_CI_SKIP = _NOT_BUILT|Replan.WithinTwoPercentOfTheOptimumOnFiftyRandomInstances|Replan.OneMillisecondBudgetReturnsTheIncumbentWithItsGap|Replan.NeverWorseThanItsIncumbentWhateverTheBudget|LineSimulation.SameCyclesAsBeforeTheCoordinatorExtraction

test-sanitize-ci:
	$(MAKE) test-sanitize SANITIZE_TARGETS="$(SANITIZE_CI_TARGETS)" SANITIZE_CTEST_FLAGS="-LE 'app|full|golden|node' -E '$(SANITIZE_CI_SKIP)'"

bench: build
	./$(BUILD_DIR)/bench/tandem_bench $(BENCH_FLAGS)

format:
	find src bench -name '*.hpp' -o -name '*.cpp' | xargs clang-format -i

clean:
	rm -rf $(BUILD_DIR) $(SANITIZE_DIR)
