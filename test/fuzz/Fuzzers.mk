# Builds the libFuzzer targets with clang++ (ASan + UBSan), independently of the main g++
# build: make -f Fuzzers.mk SRC=<project root> OUT=<folder> CXX=clang++ \
#   VTK_INCLUDES="<dirs>" VTK_LIBS="<library files>"
# Objects keep clang's dependency files, so a second run rebuilds only what changed.
SRC ?= ../..
OUT ?= build
CXX ?= clang++
FUZZ_CXXFLAGS ?= -O1 -g
SANITIZE := -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer

CXXFLAGS := -std=c++17 -Wall -Wextra $(FUZZ_CXXFLAGS) $(SANITIZE) \
  -I$(SRC)/src -I$(SRC)/test/fuzz $(addprefix -isystem ,$(filter-out /usr/include /usr/include/,$(VTK_INCLUDES))) \
  -DPCISPH_SOURCE_DIR='"$(SRC)"' -DPCISPH_VERSION='"fuzz"' -MMD -MP

CORE := $(wildcard $(SRC)/src/core/dictionary/*.cpp) $(wildcard $(SRC)/src/core/error/*.cpp) \
  $(SRC)/src/core/AtomicFile.cpp
IO := $(wildcard $(SRC)/src/io/*.cpp)
obj = $(patsubst $(SRC)/%.cpp,$(OUT)/obj/%.o,$(1))
CORE_OBJ := $(call obj,$(CORE))
IO_OBJ := $(call obj,$(IO))
# The particle writer deflates with zlib on threads of its own.
IO_LIBS := $(VTK_LIBS) -lz -pthread

TARGETS := $(OUT)/fuzzDictionary $(OUT)/fuzzDictionaryInclude $(OUT)/fuzzParticleFile \
  $(OUT)/fuzzParticleSeries $(OUT)/writeVtuSeeds
all: $(TARGETS)

# The library sources and the targets: coverage for libFuzzer in everything it should explore.
$(OUT)/obj/%.o: $(SRC)/%.cpp
	@mkdir -p $(dir $@)
	$(CXX) $(CXXFLAGS) -fsanitize=fuzzer-no-link -c $< -o $@

$(OUT)/fuzzDictionary: $(OUT)/obj/test/fuzz/FuzzDictionary.o $(CORE_OBJ)
	$(CXX) $(SANITIZE) -fsanitize=fuzzer $^ -o $@

$(OUT)/fuzzDictionaryInclude: $(OUT)/obj/test/fuzz/FuzzDictionaryInclude.o $(CORE_OBJ)
	$(CXX) $(SANITIZE) -fsanitize=fuzzer $^ -o $@

$(OUT)/fuzzParticleFile: $(OUT)/obj/test/fuzz/FuzzParticleFile.o $(IO_OBJ) $(CORE_OBJ)
	$(CXX) $(SANITIZE) -fsanitize=fuzzer $^ $(IO_LIBS) -o $@

$(OUT)/fuzzParticleSeries: $(OUT)/obj/test/fuzz/FuzzParticleSeries.o $(IO_OBJ) $(CORE_OBJ)
	$(CXX) $(SANITIZE) -fsanitize=fuzzer $^ $(IO_LIBS) -o $@

# A plain program (no libFuzzer main) on the same instrumented objects.
$(OUT)/writeVtuSeeds: $(OUT)/obj/test/fuzz/writeVtuSeeds.o $(IO_OBJ) $(CORE_OBJ)
	$(CXX) $(SANITIZE) -fsanitize=fuzzer-no-link $^ $(IO_LIBS) -o $@

.PHONY: all
-include $(shell find $(OUT)/obj -name '*.d' 2>/dev/null)
