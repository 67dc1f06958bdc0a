# Thin wrapper over CMake: `make demo` renders the seed's Annex A, `make test` runs every test.
BUILD ?= build/release
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=

.PHONY: deps test-deps configure build demo test asan tsan fuzz format-check bench clean

deps:
	./scripts/install-deps.sh

# What the tests and benchmarks need besides the build: GoogleTest, Google Benchmark, the
# real clients the tests drive.
test-deps:
	./scripts/install-deps.sh --test

configure: test-deps
	cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=ON -DLANCER_BENCHMARKS=ON $(CMAKE_FLAGS)

build: configure
	cmake --build $(BUILD) -j $(JOBS)

# Only what rendering needs: the lancer binary, without the tests and benchmarks.
demo: deps
	cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=OFF -DLANCER_BENCHMARKS=OFF $(CMAKE_FLAGS)
	cmake --build $(BUILD) -j $(JOBS) --target lancer
	./$(BUILD)/lancer check examples/annex-a.scn
	./$(BUILD)/lancer render examples/annex-a.scn -o annex-a.png
	@echo "wrote annex-a.png"

test: build
	ctest --test-dir $(BUILD) -j $(JOBS) --output-on-failure

# The whole suite under AddressSanitizer + UndefinedBehaviorSanitizer (CMake preset "asan",
# built with clang, which LANCER_WITH_FUZZ installs).
asan:
	LANCER_WITH_FUZZ=1 ./scripts/install-deps.sh --test
	cmake --preset asan
	cmake --build build/asan -j $(JOBS)
	ctest --test-dir build/asan -j $(JOBS) --output-on-failure

# The renderer's tests, and the loader's reading ahead and its loops on two threads, under
# ThreadSanitizer (CMake preset "tsan", built with clang).
tsan:
	LANCER_WITH_FUZZ=1 ./scripts/install-deps.sh --test
	cmake --preset tsan
	cmake --build build/tsan -j $(JOBS) --target render_test accel_test lang_test
	ctest --test-dir build/tsan -j $(JOBS) --output-on-failure -R '^(Renderer|Tracer|Camera|Bvh|Accelerator|Sampling|Shading|PngWriter|FlatPut|ParallelShadows|ParallelLoop)\.'

# Each libFuzzer target for FUZZ_SECONDS (CMake preset "fuzz", clang).
FUZZ_SECONDS ?= 60
fuzz:
	./scripts/fuzz.sh $(FUZZ_SECONDS)

# Fails when a source file is not as clang-format (.clang-format) would write it.
format-check:
	clang-format --dry-run -Werror src/*/*.cpp src/*/*.h tests/*.cpp bench/*.cpp bench/*/*.cpp fuzz/*.cpp fuzz/*.h

bench: build
	./scripts/bench.sh
	./scripts/bench-distributed.sh

clean:
	rm -rf build
