# deltasim: a simulated Intel Touchstone Delta running a sort-last renderer.
#
# One configuration is built per build directory, so that gcc and clang, -O0
# and -O2, and both context-switch back ends can live side by side:
#   make                       ./deltasim (gcc -O2, fast context switch; built
#                              in build/gccO2-asm/)
#   make CC=clang OPT=-O0      build/clangO0-asm/deltasim
#   make CTX=ucontext          build/gccO2-ucontext/deltasim
#   make SAN=asan              build/gccO2-asm-asan/: AddressSanitizer + UBSan
# Floating point: -ffp-contract=off and no -march=native, so that every
# build computes the same bits (docs/determinism.md).

CC      ?= gcc
OPT     ?= -O2
CTX     ?= asm
SAN     ?=

ifeq ($(origin CC),default)
CC := gcc
endif

# Link-time optimization in gcc's optimized builds: the event loop, the
# network and NX call one another across files on every event, and a
# large mesh's frame runs about 4 % faster with it (docs/performance.md).
# Host speed only: every build gives the same results, which the golden
# check runs in each configuration. Not at -O0, not under the sanitizers,
# not with clang (its LTO wants a linker plugin of its own); LTO= turns
# it off, in a build directory of its own (its objects are not LTO's).
LTO_DEFAULT := $(if $(filter-out -O0,$(OPT)),$(if $(SAN),,$(if $(filter gcc%,$(notdir $(CC))),-flto=auto)))
LTO ?= $(LTO_DEFAULT)
AR_LIB := $(if $(LTO),gcc-ar,ar)

BUILD   ?= build/$(notdir $(CC))$(subst -,,$(OPT))-$(CTX)$(if $(SAN),-$(SAN))$(if $(LTO_DEFAULT),$(if $(LTO),,-nolto))
PKGS    := cglm OpenEXR libpng inih gsl zlib

CFLAGS_BASE = -std=c11 -D_GNU_SOURCE -Wall -Wextra -Werror -g \
              -ffp-contract=off -fno-fast-math $(OPT) -I.
ifeq ($(CTX),ucontext)
CFLAGS_BASE += -DSIM_CTX_UCONTEXT
endif
ifeq ($(SAN),asan)
CFLAGS_BASE += -fsanitize=address,undefined -fno-omit-frame-pointer \
               -fno-sanitize-recover=undefined
LDFLAGS_SAN  = -fsanitize=address,undefined
endif

# pkg-config is read lazily (recursive '=') so that 'make deps' can install
# the packages before anything asks for their flags.
PKG_CFLAGS = $(shell pkg-config --cflags $(PKGS))
PKG_LIBS   = $(shell pkg-config --libs cglm libpng inih gsl zlib) -lOpenEXRCore -lm -lpthread
CFLAGS     = $(CFLAGS_BASE) $(LTO) $(PKG_CFLAGS) $(EXTRA_CFLAGS)
LDLIBS     = $(LDFLAGS_SAN) $(LTO) $(PKG_LIBS)

LIB_DIRS  := io sim machine render compose scenes observers experiments
LIB_SRC   := $(foreach d,$(LIB_DIRS),$(wildcard $(d)/*.c))
ASM_SRC   := $(wildcard sim/*.S)
CLI_SRC   := $(wildcard cli/*.c)
UNIT_SRC  := $(wildcard tests/unit/*.c)
BENCH_SRC := $(wildcard tests/bench/bench_*.c)

LIB_OBJ   = $(LIB_SRC:%.c=$(BUILD)/%.o) $(ASM_SRC:%.S=$(BUILD)/%.o)
CLI_OBJ   = $(CLI_SRC:%.c=$(BUILD)/%.o)
UNIT_OBJ  = $(UNIT_SRC:%.c=$(BUILD)/%.o)
LIB_A     = $(BUILD)/libdeltasim.a

.PHONY: all deps test test-unit test-asan test-cli test-run helpers bench bench-render \
        bench-engine bench-sim fuzz golden-check golden-update golden-all \
        calibrate reproduce clean docs format install uninstall

all: deltasim

deltasim: $(BUILD)/deltasim
	@cp $< $@

# 'make install PREFIX=DIR' (default /usr/local; DESTDIR for packaging):
# the program in DIR/bin, the machine files (the default one, the Paragon,
# calibrate.ini and bands.ini) in DIR/share/deltasim/machine/, where the
# program looks for them beside itself.
PREFIX ?= /usr/local
INSTALL_MACHINES := $(wildcard machine/*.ini)
install: deltasim
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/share/deltasim/machine
	install -m 755 deltasim $(DESTDIR)$(PREFIX)/bin/deltasim
	install -m 644 $(INSTALL_MACHINES) $(DESTDIR)$(PREFIX)/share/deltasim/machine/

uninstall:
	rm -f $(DESTDIR)$(PREFIX)/bin/deltasim
	rm -f $(addprefix $(DESTDIR)$(PREFIX)/share/deltasim/machine/,$(notdir $(INSTALL_MACHINES)))
	-rmdir $(DESTDIR)$(PREFIX)/share/deltasim/machine $(DESTDIR)$(PREFIX)/share/deltasim

$(BUILD)/deltasim: $(CLI_OBJ) $(LIB_A)
	$(if $(Q),@echo "  LINK    $@")
	$(Q)$(CC) -o $@ $(CLI_OBJ) $(LIB_A) $(LDLIBS)

$(LIB_A): $(LIB_OBJ)
	@rm -f $@
	$(if $(Q),@echo "  AR      $@")
	$(Q)$(AR_LIB) rcs $@ $^

# Compile lines are short unless V=1.
Q := $(if $(V),,@)

$(BUILD)/%.o: %.c
	@mkdir -p $(dir $@)
	$(if $(Q),@echo "  CC      $(BUILD)/$*.o")
	$(Q)$(CC) $(CFLAGS) -MMD -MP -c $< -o $@

$(BUILD)/%.o: %.S
	@mkdir -p $(dir $@)
	$(if $(Q),@echo "  AS      $(BUILD)/$*.o")
	$(Q)$(CC) $(CFLAGS) -MMD -MP -c $< -o $@

$(BUILD)/unit_tests: $(UNIT_OBJ) $(LIB_A)
	$(if $(Q),@echo "  LINK    $@")
	$(Q)$(CC) -o $@ $(UNIT_OBJ) $(LIB_A) $(LDLIBS) -lcriterion

# The test suite's helper programs, built with the project's flags: the
# EXR hash of the golden outputs and the checker of the observers' files.
HELPERS := $(BUILD)/imghash $(BUILD)/viz_check
HELPER_ENV = IMGHASH=$(BUILD)/imghash VIZ_CHECK=$(BUILD)/viz_check

$(BUILD)/imghash: $(BUILD)/tests/golden/imghash.o $(LIB_A)
	$(if $(Q),@echo "  LINK    $@")
	$(Q)$(CC) -o $@ $< $(LIB_A) $(LDLIBS)

$(BUILD)/viz_check: $(BUILD)/tests/cli/viz_check.o $(LIB_A)
	$(if $(Q),@echo "  LINK    $@")
	$(Q)$(CC) -o $@ $< $(LIB_A) $(LDLIBS)

helpers: $(HELPERS)

$(BUILD)/bench_%: $(BUILD)/tests/bench/bench_%.o $(LIB_A)
	$(if $(Q),@echo "  LINK    $@")
	$(Q)$(CC) -o $@ $< $(LIB_A) $(LDLIBS)

-include $(shell find build -name '*.d' 2>/dev/null)

# ---------------------------------------------------------------- packages
DEB_PKGS := build-essential pkg-config clang libclang-rt-dev libcglm-dev \
            libopenexr-dev libpng-dev zlib1g-dev libinih-dev libgsl-dev libcriterion-dev gnuplot-nox \
            parallel chromium

deps:
	@missing=""; for p in $(DEB_PKGS); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q 'ok installed' || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  echo "deps: installing$$missing"; \
	  if [ "$$(id -u)" -eq 0 ]; then SUDO=; else SUDO=sudo; fi; \
	  $$SUDO apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq --no-install-recommends $$missing; \
	else echo "deps: all Debian packages present"; fi

# ---------------------------------------------------------------- tests
# 'make test' installs what is missing, then runs every suite (unit tests in
# the default build and under ASan+UBSan, command-line tests, the hostile
# inputs (their extreme sizes under the ASan+UBSan program), golden
# outputs) and closes with one line 'N passed, N failed'.
test:
	@$(MAKE) --no-print-directory deps
	@$(MAKE) --no-print-directory test-run

test-run: all $(BUILD)/unit_tests $(HELPERS)
	@$(MAKE) --no-print-directory SAN=asan CTX=ucontext OPT=-O1 asan-build
	@$(HELPER_ENV) DS_SAN=build/$(notdir $(CC))O1-ucontext-asan/deltasim \
	    bash tests/run-suite.sh $(BUILD)/unit_tests \
	    build/$(notdir $(CC))O1-ucontext-asan/unit_tests

asan-build: $(BUILD)/unit_tests $(BUILD)/deltasim

test-unit: $(BUILD)/unit_tests
	$(BUILD)/unit_tests

test-asan:
	@$(MAKE) --no-print-directory SAN=asan CTX=ucontext OPT=-O1 asan-build
	build/$(notdir $(CC))O1-ucontext-asan/unit_tests

test-cli: all $(HELPERS)
	$(HELPER_ENV) bash tests/run-suite.sh --cli-only

# ---------------------------------------------------------------- benchmarks
bench: bench-render bench-engine bench-sim

# bench-render also times render/ against Mesa's llvmpipe (one thread,
# through OSMesa: Debian's libosmesa6-dev) on the same triangles, side by
# side (tests/bench/osmesa_render.c); without OSMesa that part is skipped
# with a note. Nothing else builds or needs it.
OSMESA_NOTE := bench-render: OSMesa not found (pkg-config osmesa), so the side-by-side \
               timing against Mesa llvmpipe is skipped; on Debian: apt-get install libosmesa6-dev
bench-render: all $(BUILD)/bench_render
	$(BUILD)/bench_render
	@if pkg-config --exists osmesa; then \
	  $(MAKE) --no-print-directory $(BUILD)/osmesa_render && $(BUILD)/osmesa_render; \
	else echo "$(OSMESA_NOTE)"; fi

$(BUILD)/tests/bench/osmesa_render.o: CFLAGS += $(shell pkg-config --cflags osmesa 2>/dev/null)
$(BUILD)/osmesa_render: $(BUILD)/tests/bench/osmesa_render.o $(LIB_A)
	$(if $(Q),@echo "  LINK    $@")
	$(Q)$(CC) -o $@ $< $(LIB_A) $(LDLIBS) $(shell pkg-config --libs osmesa)

bench-engine: $(BUILD)/bench_engine
	$(BUILD)/bench_engine

bench-sim: all
	bash tests/bench/bench_sim.sh

# ---------------------------------------------------------------- fuzzing
# 'make fuzz' builds three libFuzzer targets with clang under ASan and UBSan
# (tests/fuzz/: the NFF reader, the machine file reader with its settings,
# the option parser with the helpers the commands use) in build/fuzz/ and
# runs each for FUZZ_SECONDS seconds (make fuzz FUZZ_SECONDS=600 for the
# long runs) on a fresh corpus copied from tests/fuzz/seeds/NAME/ into
# build/fuzz/corpus/NAME/. Reproducers go to build/fuzz/artifacts/; the
# target fails when any of the three found a crash, a leak, a UBSan report
# or a timeout (all three are run first). One harness alone:
# make fuzz FUZZ_TARGETS=machine.
FUZZ_SECONDS ?= 60
FUZZ_TARGETS ?= nff machine options
FUZZ_LIB_CFLAGS := -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
FUZZ_CFLAGS  := -std=c11 -D_GNU_SOURCE -O1 -g -Wall -Wextra -I. \
                -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
FUZZ_RUN     := -rss_limit_mb=2048 -timeout=60 -print_final_stats=1
# per harness: the largest input, extra libFuzzer flags (the option
# parser's messages and help are silenced; sanitizer reports still show)
# and objects besides the library (cli/ is not in libdeltasim.a)
FUZZ_LEN_nff       := 65536
FUZZ_LEN_machine   := 4096
FUZZ_LEN_options   := 2048
FUZZ_FLAGS_options := -close_fd_mask=3
FUZZ_OBJ_options   := build/fuzz/cli/options.o
fuzz:
	@mkdir -p build/fuzz/artifacts
	@echo '$(FUZZ_LIB_CFLAGS)' | cmp -s - build/fuzz/flags || { \
	  find build/fuzz -name '*.o' -delete; rm -f build/fuzz/libdeltasim.a; \
	  echo '$(FUZZ_LIB_CFLAGS)' > build/fuzz/flags; }
	@$(MAKE) --no-print-directory CC=clang OPT=-O1 EXTRA_CFLAGS='$(FUZZ_LIB_CFLAGS)' \
	    BUILD=build/fuzz build/fuzz/libdeltasim.a build/fuzz/cli/options.o
	$(foreach t,$(FUZZ_TARGETS),clang $(FUZZ_CFLAGS) $(PKG_CFLAGS) tests/fuzz/fuzz_$(t).c \
	    $(FUZZ_OBJ_$(t)) build/fuzz/libdeltasim.a $(PKG_LIBS) -o build/fuzz/fuzz_$(t) &&) true
	@status=0; $(foreach t,$(FUZZ_TARGETS),\
	  rm -rf build/fuzz/corpus/$(t) && mkdir -p build/fuzz/corpus/$(t) && \
	  cp tests/fuzz/seeds/$(t)/* build/fuzz/corpus/$(t)/ && \
	  echo "fuzz: $(t), $(FUZZ_SECONDS) s, -max_len=$(FUZZ_LEN_$(t)) $(FUZZ_FLAGS_$(t))" && \
	  build/fuzz/fuzz_$(t) -max_total_time=$(FUZZ_SECONDS) -max_len=$(FUZZ_LEN_$(t)) \
	      $(FUZZ_FLAGS_$(t)) $(FUZZ_RUN) -artifact_prefix=build/fuzz/artifacts/$(t)- \
	      build/fuzz/corpus/$(t) \
	  || { echo "fuzz: $(t) FAILED (the reproducer is in build/fuzz/artifacts/)"; status=1; };) \
	exit $$status

# ---------------------------------------------------------------- golden outputs
# tests/golden/README.md. golden-check reruns every case and shows what
# moved; golden-update rewrites the case files (only after a new line in
# tests/golden/CHANGES); golden-all builds gcc and clang at -O0 and -O2 and
# the ucontext back end and checks they agree bit for bit; golden-sensitivity
# checks that every _cycles key of machine/delta.ini moves some case.
.PHONY: golden-sensitivity
golden-check: all $(HELPERS)
	@$(HELPER_ENV) bash tests/golden/check.sh

golden-update: all $(HELPERS)
	@$(HELPER_ENV) bash tests/golden/check.sh --update

golden-all:
	@bash tests/golden/all.sh

golden-sensitivity: all $(HELPERS)
	@$(HELPER_ENV) bash tests/golden/check.sh --sensitivity

clean:
	rm -rf build deltasim

# The project's C style (.clang-format), applied to every C file in place.
format:
	@command -v clang-format >/dev/null || { echo "format: needs clang-format (apt-get install clang-format)"; exit 2; }
	clang-format -i $$(git ls-files '*.c' '*.h')

# ---------------------------------------------------------------- the paper
# make reproduce: Table 2 and the figures into out/ with the committed
# calibration (docs/reproduction.md). make calibrate: refit the free costs
# of machine/calibrate.ini to Table 2 and rewrite machine/delta.ini (and the
# same values into machine/paragon.ini, which runs the same program); the
# hypothetical bigger meshes take delta.ini's tail from [cpu] on as it is.
reproduce:
	@$(MAKE) --no-print-directory deps
	@$(MAKE) --no-print-directory all
	@mkdir -p out
	./deltasim table2 --csv out/table2.csv --md out/table2.md | tee out/table2.txt
	./deltasim figures --outdir out --table out/table2.csv
	@echo "reproduce: Table 2 and Figures 6, 8-12 are in out/"

calibrate:
	@$(MAKE) --no-print-directory deps
	@$(MAKE) --no-print-directory all
	./deltasim calibrate --also machine/paragon.ini
	for f in machine/delta-64x64.ini machine/delta-128x128.ini; do \
	  { sed '/^\[cpu\]/,$$d' $$f; sed -n '/^\[cpu\]/,$$p' machine/delta.ini; } >$$f.new && mv $$f.new $$f; \
	done

# make docs: rewrite every "begin:" block of the docs from a fresh run of
# its command (tests/cli/test_docs.sh checks that none is stale).
docs: all
	@bash tests/cli/test_docs.sh --update
