# Thin wrapper over CMake: `make demo` renders the seed's Annex A, `make test` runs every test.
BUILD ?= build/release
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=

.PHONY: deps configure build demo test asan tsan bench clean

deps:
	./scripts/install-deps.sh

configure: deps
	cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)

build: configure
	cmake --build $(BUILD) -j $(JOBS)

demo: build
	./$(BUILD)/lancer check examples/annex-a.scn
	./$(BUILD)/lancer render examples/annex-a.scn -o annex-a.png
	@echo "wrote annex-a.png"

test: build
	ctest --test-dir $(BUILD) -j $(JOBS) --output-on-failure

# The whole suite under AddressSanitizer + UndefinedBehaviorSanitizer.
asan:
	$(MAKE) test BUILD=build/asan CMAKE_FLAGS="-DCMAKE_BUILD_TYPE=RelWithDebInfo -DLANCER_SANITIZE=address,undefined -DLANCER_BENCHMARKS=OFF"

# The renderer's tests under ThreadSanitizer.
tsan:
	$(MAKE) configure BUILD=build/tsan CMAKE_FLAGS="-DCMAKE_BUILD_TYPE=RelWithDebInfo -DLANCER_SANITIZE=thread -DLANCER_BENCHMARKS=OFF"
	cmake --build build/tsan -j $(JOBS) --target render_test accel_test
	ctest --test-dir build/tsan -j $(JOBS) --output-on-failure -R '^(Renderer|Tracer|Camera|Bvh|Accelerator|Sampling|Shading)\.'

bench: build
	./scripts/bench.sh

clean:
	rm -rf build
