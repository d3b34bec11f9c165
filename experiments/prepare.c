/* prepare.c: fault in, all at once, the heap a frame is about to use
 * (experiments.h, exp_prepare_heap).
 *
 * A simulated frame allocates many small records (each node's region frame
 * and maps, every message, every network flow): some 36 KB per node, all
 * fresh memory, and each fresh page costs a page fault on first touch; a
 * frame of either command (`run`'s gathered image, `render`'s) is another
 * 12 bytes a pixel, and the renderer's context one a triangle. On
 * a virtual machine a fault is a trap to the hypervisor, several
 * microseconds, and a 512-node frame takes thousands of them. Asking the
 * kernel to populate the same pages in one call (MADV_POPULATE_WRITE,
 * Linux 5.14) skips the traps, and asking for transparent huge pages
 * (MADV_HUGEPAGE, where the kernel grants them on request) cuts the
 * address translations the nodes' turns miss on: the heap is grown by one
 * block that is populated and freed back to malloc's top, where the
 * records are then carved from. Only host time changes; nothing simulated
 * depends on it.
 *
 * glibc only (it relies on a freed block at the top of the main heap
 * staying there): elsewhere, or on an older kernel, it does nothing.
 */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "experiments/experiments.h"
#include "render/rast.h"

#if defined(__GLIBC__) && defined(__linux__)
#include <malloc.h>
#include <sys/mman.h>
#endif

/* Heap bytes a simulated node uses, measured on the 512-node DPFSL frames
 * of the paper's scenes (docs/performance.md). */
#define HEAP_PER_NODE ((size_t)36 * 1024)
/* A cap: the block stays with the process until it exits. High enough
 * for a 16,384-node frame's records (36 KiB a node: 576 MiB), faulted in
 * at once instead of a page at a time as messages first touch them (a
 * 4,096-node frame: about 20 % of its host time, docs/performance.md). */
#define HEAP_PREFAULT_MAX ((size_t)1024 * 1024 * 1024)
/* The x86-64 and arm64 (4 KB granule) transparent huge page. */
#define HUGE_PAGE_BYTES ((uintptr_t)2 * 1024 * 1024)
/* glibc's own limits for its sliding mmap threshold (64-bit): at least
 * this much for a block to come from its own mapping at first, and at
 * most this much once the threshold has followed freed blocks up. */
#define MMAP_THRESHOLD_DEFAULT ((size_t)128 * 1024)
#define MMAP_THRESHOLD_MAX     ((size_t)32 * 1024 * 1024)

/* The host memory estimate's parts: a process's own (code, libraries,
 * buffers), a node's (its records, stack pages, buffers' headers) and a
 * message's a node may hold at once (its record, request, id and
 * pending entry; its pixels are in the frames), how many frames a run
 * holds at its peak (the gathered image, the shared scratch frame, the
 * nodes' regions, binary swap's sorted pixel lists, the pixel messages in
 * flight, the EXR's and PNG's conversions), in half frames as 8 + 3
 * log2 P, and a serial render's (its frame and the outputs'
 * conversions). DPF holds the most, and more as P grows (every node's
 * active pixels in flight at once): measured peaks at 2048 x 2048 with
 * both outputs are 3.7 frames on 8 nodes, 8.5 on 64 and 12 on 512, against
 * 8.5, 13 and 17.5 here; a render at 4096 x 4096 holds 3; a 16,384-node
 * Tree DPFSL frame about 50 KiB a node with its 254 messages a node
 * (docs/performance.md, "Host memory"). */
#define HOST_BASE_BYTES        ((uint64_t)32 << 20)
#define HOST_NODE_BYTES        ((uint64_t)48 << 10)
#define HOST_MESSAGE_BYTES     ((uint64_t)256)
#define HOST_RUN_HALF_FRAMES   8
#define HOST_RUN_HALF_PER_FOLD 3
#define HOST_RENDER_FRAMES     4

/* The scene's own bytes: its triangles, materials and lights. */
static uint64_t scene_bytes(const scene *s) {
    return (uint64_t)s->ntris * sizeof(scene_tri) + (uint64_t)s->nmats * sizeof(scene_material) +
           (uint64_t)s->nlights * sizeof(scene_light);
}

/* A frame's bytes at width x height, 0 meaning the view's. */
static uint64_t frame_bytes(const scene *s, int width, int height) {
    if (!width || !height) {
        width = s->view.width;
        height = s->view.height;
    }
    return rast_frame_heap_bytes(width, height);
}

/* The most messages a node of a rows x cols frame of `scheme` holds at
 * once (sent and not yet received, or waiting for their msgwait): P - 1
 * for direct send; the sum of k - 1 over the rounds for radix-k given its
 * factors; R + C for the others (the DPF family's R + C - 2 buffers, and
 * hybrid's, whose triangle messages go to the few owners of big
 * triangles; binary swap's log2 P rounds; radix-k's factors from the
 * mesh's sides). A shape of 0 x 0 (the machine's default, not yet chosen)
 * counts as the widest a default shape can be, 3 sqrt(P / 2). */
static uint64_t held_messages(const char *scheme, const comp_options *opt, int procs, int rows,
                              int cols) {
    if (procs <= 1) return 0;
    if (!strcmp(scheme, "direct")) return (uint64_t)procs - 1;
    if (!strcmp(scheme, "radixk") && opt && opt->nk) {
        uint64_t sum = 0;
        for (int i = 0; i < opt->nk; i++) sum += opt->k[i] > 1 ? (uint64_t)opt->k[i] - 1 : 0;
        return sum;
    }
    if (rows > 0 && cols > 0) return (uint64_t)rows + (uint64_t)cols;
    uint64_t side = 1;
    while (side * side * 2 < (uint64_t)procs) side++; /* ceil(sqrt(P / 2)) */
    return 3 * side;
}

/* See experiments.h. */
uint64_t exp_run_host_bytes(int procs, int rows, int cols, const char *scheme,
                            const comp_options *opt, const scene *s, int width, int height) {
    uint64_t folds = 0; /* ceil(log2 procs) */
    while (((uint64_t)1 << folds) < (uint64_t)procs) folds++;
    uint64_t half_frames = HOST_RUN_HALF_FRAMES + HOST_RUN_HALF_PER_FOLD * folds;
    uint64_t node =
        HOST_NODE_BYTES + held_messages(scheme, opt, procs, rows, cols) * HOST_MESSAGE_BYTES;
    return HOST_BASE_BYTES + scene_bytes(s) + rast_ctx_heap_bytes(s) +
           half_frames * frame_bytes(s, width, height) / 2 + (uint64_t)procs * node;
}

/* See experiments.h. */
uint64_t exp_render_host_bytes(const scene *s, int width, int height) {
    return HOST_BASE_BYTES + scene_bytes(s) + rast_ctx_heap_bytes(s) +
           HOST_RENDER_FRAMES * frame_bytes(s, width, height);
}

/* See experiments.h: the simulation's records (none for one node), the
 * frame the run gathers and the renderer's context, as render/ sizes
 * them. */
size_t exp_run_heap_bytes(int procs, const scene *s, int width, int height) {
    if (!width) width = s->view.width;
    if (!height) height = s->view.height;
    size_t sim = procs > 1 ? (size_t)procs * HEAP_PER_NODE : 0;
    return sim + rast_frame_heap_bytes(width, height) + rast_ctx_heap_bytes(s);
}

/* See experiments.h. */
void exp_prepare_heap(size_t bytes) {
#if defined(__GLIBC__) && defined(__linux__) && defined(MADV_POPULATE_WRITE)
    if (bytes > HEAP_PREFAULT_MAX) bytes = HEAP_PREFAULT_MAX;
    if (bytes < 4 * MMAP_THRESHOLD_DEFAULT) return;
    /* the block must come from the heap (not its own mapping), and once
     * freed must stay there (not be trimmed back to the system). Setting
     * either threshold stops glibc from sliding them, so the mmap one is
     * set where glibc's sliding would end: blocks up to 32 MB (frames,
     * strips) come from the heap and are reused, from one frame of a
     * sweep's worker to the next, as they would be otherwise. */
    size_t mmap_threshold = bytes + MMAP_THRESHOLD_DEFAULT;
    if (mmap_threshold < MMAP_THRESHOLD_MAX) mmap_threshold = MMAP_THRESHOLD_MAX;
    mallopt(M_MMAP_THRESHOLD, (int)mmap_threshold);
    mallopt(M_TRIM_THRESHOLD, (int)(2 * HEAP_PREFAULT_MAX));
    char *block = malloc(bytes);
    if (!block) return;
    long ps = sysconf(_SC_PAGESIZE);
    uintptr_t page = ps > 0 ? (uintptr_t)ps : 4096;
    uintptr_t lo = ((uintptr_t)block + page - 1) & ~(page - 1);
    uintptr_t hi = ((uintptr_t)block + bytes) & ~(page - 1);
#ifdef MADV_HUGEPAGE
    /* huge pages where the kernel grants them on request: one translation
     * for 512 small pages, and where translations are shadowed by a
     * hypervisor, one fill instead of 512 */
    uintptr_t huge = HUGE_PAGE_BYTES, hlo = (lo + huge - 1) & ~(huge - 1);
    uintptr_t hhi = hi & ~(huge - 1);
    if (hhi > hlo) (void)madvise((void *)hlo, hhi - hlo, MADV_HUGEPAGE);
#endif
    if (hi > lo) (void)madvise((void *)lo, hi - lo, MADV_POPULATE_WRITE);
    free(block);
#else
    (void)bytes;
#endif
}
