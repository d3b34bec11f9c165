/* frame.c: the frame driver. Prepares what the nodes share, runs the
 * scheme's node program on a simulated machine, gathers the image and the
 * results (compose.h).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "compose/costs.h"
#include "compose/scheme.h"

const char COMP_STATE_RENDER[] = "render";
const char COMP_STATE_COMPOSE[] = "compose";

/* Stop the whole run: a node program met something it cannot go on from. */
void comp_fail(comp_node *cn, const char *what) {
    sim_abort(nx_proc(cn->nx), "node %d (%s): %s", cn->rank, cn->sh->scheme->name, what);
    abort(); /* not reached: sim_abort does not return */
}

/* Lend the shared scratch frame; see scheme.h. */
rast_frame *comp_scratch_take(comp_node *cn) {
    comp_shared *sh = cn->sh;
    if (sh->scratch_busy) comp_fail(cn, "the scratch frame is lent twice");
    if (!sh->scratch.key && rast_frame_init(&sh->scratch, sh->width, sh->height))
        comp_fail(cn, "out of host memory for the scratch frame");
    sh->scratch_busy = true;
    return &sh->scratch;
}

/* Hand the scratch frame back (it must be clear again). */
void comp_scratch_return(comp_node *cn) { cn->sh->scratch_busy = false; }

/* The k-th triangle, counting the walk up to it; see scheme.h. */
uint32_t comp_walk_to(comp_node *cn, size_t k) {
    uint32_t tri = comp_tri(cn, k);
    cn->cnt.tris_walked += (size_t)tri + 1 - cn->walked;
    cn->walked = (size_t)tri + 1;
    return tri;
}

/* The rest of the walk; see scheme.h. */
void comp_walk_end(comp_node *cn) {
    size_t n = cn->sh->s->ntris;
    if (cn->walked < n) cn->cnt.tris_walked += n - cn->walked;
    cn->walked = n;
}

/* Frame memory; see scheme.h. */
uint64_t comp_frame_bytes(const comp_node *cn, uint64_t npix) {
    return npix * cn->sh->mc->mem.frame_pixel_bytes;
}

/* Render, then scan by map; see scheme.h. No yield in between: the host
 * frame is the shared scratch. */
void comp_render_full(comp_node *cn, const rast_regions *map, rast_pixbuf *bufs) {
    comp_shared *sh = cn->sh;
    nx_set_state(cn->nx, COMP_STATE_RENDER);
    rast_frame *f = comp_scratch_take(cn);
    cn->cnt.r.pix_cleared += (uint64_t)sh->width * sh->height;
    comp_charge(cn);
    rast_target t = {.frame = f};
    uint32_t idx[256]; /* the node's triangles, a batch at a time */
    for (size_t k = 0; k < cn->ntris;) {
        size_t m = 0;
        for (; m < sizeof idx / sizeof idx[0] && k < cn->ntris; m++, k++)
            idx[m] = comp_walk_to(cn, k);
        if (rast_draw(sh->ctx, idx, m, &t, &cn->cnt.r)) comp_fail(cn, "rasterization failed");
    }
    comp_walk_end(cn);
    comp_charge(cn);
    if (comp_scan(f, map, -1, bufs, true)) comp_fail(cn, "out of host memory scanning");
    comp_scratch_return(cn);
}

/* Owner -> its column / row, for the phase maps. */
static int owner_col(int owner, const void *arg) { return owner % *(const int *)arg; }
/* Owner -> its row; arg points at the number of columns. */
static int owner_row(int owner, const void *arg) { return owner / *(const int *)arg; }

/* What every node runs: declare the triangles, run the scheme, charge the
 * rest. */
static void node_main(nx_node *me, void *arg) {
    comp_shared *sh = arg;
    comp_node *cn = &sh->nodes[nx_mynode(me)];
    cn->nx = me;
    nx_set_state(me, COMP_STATE_RENDER);
    nx_mem_charge(me, (uint64_t)cn->ntris * sh->mc->mem.triangle_bytes, "triangles");
    sh->scheme->node(cn);
    comp_charge(cn);
    if (cn->npend) comp_fail(cn, "a send still in flight at the end of the frame");
}

/* Copy every node's final pixels into one full frame by the final map. */
static int gather(const comp_shared *sh, rast_frame *img) {
    if (rast_frame_init(img, sh->width, sh->height)) return -1;
    const rast_regions *m = &sh->final;
    for (int y = 0; y < sh->height; y++) {
        for (int j = 0; j < m->ncols; j++) {
            const rast_frame *f = &sh->nodes[m->owner[(size_t)y * m->ncols + j]].region;
            size_t src, dst;
            int xa = m->xcut[j], xb = m->xcut[j + 1];
            if (!rast_frame_holds(f, xa, y, &src) || !rast_frame_holds(f, xb - 1, y, &src)) {
                rast_frame_free(img);
                return -2; /* a node does not hold its own region */
            }
            rast_frame_holds(f, xa, y, &src);
            rast_frame_holds(img, xa, y, &dst);
            memcpy(img->key + dst, f->key + src, (size_t)(xb - xa) * sizeof *img->key);
            memcpy(img->color + dst, f->color + src, (size_t)(xb - xa) * sizeof *img->color);
        }
    }
    return 0;
}

/* Fill res from the finished machine. */
static int collect(const comp_shared *sh, machine *m, comp_result *res) {
    int P = sh->procs;
    memset(res, 0, sizeof *res);
    res->procs = P;
    res->rows = sh->rows;
    res->cols = sh->cols;
    res->ntris = sh->s->ntris;
    res->nodes = calloc((size_t)P, sizeof *res->nodes);
    if (!res->nodes) return -1;
    res->frame_ps = machine_end_time(m);
    res->events = sim_events_executed(machine_engine(m));
    res->fits = machine_fits(m);
    machine_fit_report(m, res->does_not_fit, sizeof res->does_not_fit);
    sim_time best = -1;
    double rsum = 0, csum = 0;
    for (int i = 0; i < P; i++) {
        nx_node *n = machine_node(m, i);
        const nx_stats *st = nx_node_stats(n);
        comp_node_result *nr = &res->nodes[i];
        nr->render_ps = nx_state_ps_by_label(n, COMP_STATE_RENDER);
        nr->compose_ps = nx_state_ps_by_label(n, COMP_STATE_COMPOSE);
        /* idle where it happens: outside every state, before the node's
         * first (none in a scheme that marks its start) and after its
         * finish, waiting for the frame's end; never the remainder, so
         * that the sum with render and compose is a check */
        nr->idle_ps = st->unlabelled_ps + (res->frame_ps - st->finish);
        nr->finish_ps = st->finish;
        nr->msgs_sent = st->msgs_sent;
        nr->bytes_sent = st->bytes_sent;
        nr->msgs_recv = st->msgs_recv;
        nr->bytes_recv = st->bytes_recv;
        nr->mem_peak = st->mem_peak;
        nr->ntris = sh->nodes[i].ntris;
        nr->counts = sh->nodes[i].cnt;
        res->messages += st->msgs_sent;
        res->bytes += st->bytes_sent;
        comp_counts_add(&res->total, &nr->counts);
        if (nr->render_ps > res->render_max_ps) res->render_max_ps = nr->render_ps;
        if (nr->compose_ps > res->compose_max_ps) res->compose_max_ps = nr->compose_ps;
        rsum += (double)nr->render_ps;
        csum += (double)nr->compose_ps;
        if (st->finish > best) {
            best = st->finish;
            res->slowest = i;
        }
    }
    res->render_mean_ps = rsum / P;
    res->compose_mean_ps = csum / P;
    const comp_node_result *s = &res->nodes[res->slowest];
    res->render_ps = s->render_ps;
    res->compose_ps = s->compose_ps;
    res->idle_ps = s->idle_ps;
    return 0;
}

/* Free what the shared state holds. */
static void shared_free(comp_shared *sh) {
    if (sh->nodes)
        for (int i = 0; i < sh->procs; i++) {
            free(sh->nodes[i].pend);
            rast_frame_free(&sh->nodes[i].region);
        }
    free(sh->nodes);
    rast_frame_free(&sh->scratch);
    rast_regions_free(&sh->final);
    rast_regions_free(&sh->phase1);
    rast_regions_free(&sh->phase2);
    free(sh->pixel_bounds);
    free(sh->screen_boxes);
    if (sh->ctx) rast_ctx_free((rast_ctx *)sh->ctx);
}

/* See compose.h. */
int comp_run(const comp_config *cfg, comp_result *res, rast_frame *image, char *err,
             size_t errlen) {
    const comp_scheme *sc = comp_scheme_find(cfg->scheme);
    if (!sc) {
        char list[256];
        comp_scheme_list(list, sizeof list);
        snprintf(err, errlen, "unknown scheme '%s' (known: %s)",
                 cfg->scheme ? cfg->scheme : "(none)", list);
        return COMP_BAD_INPUT;
    }
    if (cfg->rows < 1 || cfg->cols < 1 ||
        (uint64_t)cfg->rows * (uint64_t)cfg->cols > MACHINE_MAX_NODES) {
        snprintf(err, errlen, "a mesh of %d x %d nodes (at most %d nodes)", cfg->rows, cfg->cols,
                 MACHINE_MAX_NODES);
        return COMP_BAD_INPUT;
    }
    if (sc->check && sc->check(cfg->rows, cfg->cols, err, errlen)) return COMP_BAD_INPUT;

    comp_shared sh;
    memset(&sh, 0, sizeof sh);
    sh.s = cfg->s;
    sh.mc = cfg->mc;
    sh.scheme = sc;
    sh.rows = cfg->rows;
    sh.cols = cfg->cols;
    sh.procs = cfg->rows * cfg->cols;
    sh.opt = cfg->opt;
    if (sh.opt.buffer_pixels <= 0) sh.opt.buffer_pixels = COMP_DEFAULT_BUFFER_PIXELS;
    if (sh.opt.max_pending <= 0) sh.opt.max_pending = COMP_DEFAULT_MAX_PENDING;
    if (sh.opt.hybrid_box <= 0) sh.opt.hybrid_box = COMP_DEFAULT_HYBRID_BOX;
    if (comp_costs_resolve(cfg->mc, sh.price, err, errlen)) return COMP_BAD_INPUT;
    sh.poll_price = comp_count_price(sh.price, "polls");
    rast_ctx *ctx = rast_prepare(cfg->s, cfg->width, cfg->height, err, errlen);
    if (!ctx) return COMP_BAD_INPUT;
    sh.ctx = ctx;
    sh.width = rast_ctx_width(ctx);
    sh.height = rast_ctx_height(ctx);
    int rc = COMP_OK;
    if (sh.width > UINT16_MAX + 1 || sh.height > UINT16_MAX + 1) {
        snprintf(err, errlen, "image %d x %d: pixel records hold coordinates below 65536", sh.width,
                 sh.height);
        rc = COMP_BAD_INPUT;
        goto out;
    }
    /* alone, a node never promises; without run-ahead, none does */
    if (sc->pixel_bounds && sh.procs > 1 && !sh.opt.no_run_ahead) {
        sh.pixel_bounds = malloc((cfg->s->ntris ? cfg->s->ntris : 1) * sizeof *sh.pixel_bounds);
        if (!sh.pixel_bounds) {
            snprintf(err, errlen, "out of memory for the pixel bounds");
            rc = COMP_FAILED;
            goto out;
        }
        rast_pixel_bounds(ctx, sh.pixel_bounds);
    }
    /* a scheme's own use of the boxes changes what it simulates: computed
     * whatever the run-ahead */
    if (sc->screen_boxes) {
        sh.screen_boxes = malloc((cfg->s->ntris ? cfg->s->ntris : 1) * sizeof *sh.screen_boxes);
        if (!sh.screen_boxes) {
            snprintf(err, errlen, "out of memory for the screen boxes");
            rc = COMP_FAILED;
            goto out;
        }
        rast_pixel_bounds(ctx, sh.screen_boxes);
    }
    if (sc->regions(&sh, &sh.final, err, errlen)) {
        rc = COMP_BAD_INPUT;
        goto out;
    }
    if (comp_map_derive(&sh.final, &sh.phase1, owner_col, &sh.cols) ||
        comp_map_derive(&sh.final, &sh.phase2, owner_row, &sh.cols)) {
        snprintf(err, errlen, "out of memory for the phase maps");
        rc = COMP_FAILED;
        goto out;
    }
    sh.nodes = aligned_alloc(_Alignof(comp_node), (size_t)sh.procs * sizeof *sh.nodes);
    if (sh.nodes) memset(sh.nodes, 0, (size_t)sh.procs * sizeof *sh.nodes);
    if (!sh.nodes) {
        snprintf(err, errlen, "out of memory for %d nodes", sh.procs);
        rc = COMP_FAILED;
        goto out;
    }
    sh.deal = cfg->deal > 0 ? cfg->deal : SCENE_DEAL_DEFAULT;
    for (int i = 0; i < sh.procs; i++) {
        comp_node *cn = &sh.nodes[i];
        cn->sh = &sh;
        cn->rank = i;
        cn->row = i / sh.cols;
        cn->col = i % sh.cols;
        cn->ntris = scene_deal(cfg->s->ntris, sh.procs, sh.deal, i, NULL);
    }

    if (sh.rows > cfg->mc->mesh.rows || sh.cols > cfg->mc->mesh.cols) {
        snprintf(err, errlen, "a %dx%d partition does not fit the %dx%d mesh of %s", sh.rows,
                 sh.cols, cfg->mc->mesh.rows, cfg->mc->mesh.cols, cfg->mc->name);
        rc = COMP_BAD_INPUT;
        goto out;
    }
    sim_engine *eng = sim_create(NULL);
    machine *m = eng ? machine_create(eng, cfg->mc, sh.rows, sh.cols) : NULL;
    if (!m) {
        snprintf(err, errlen, "out of memory for a %dx%d machine", sh.rows, sh.cols);
        if (eng) sim_destroy(eng);
        rc = COMP_FAILED;
        goto out;
    }
    if (sh.opt.no_run_ahead) machine_set_run_ahead(m, false);
    const comp_observer *ob = cfg->observe;
    if (ob && ob->hooks) sim_set_hooks(eng, ob->hooks);
    if (ob && ob->messages) machine_set_observer(m, ob->messages, ob->ud);
    sim_status st = machine_run(m, node_main, &sh);
    /* what the programs of a stopped run could not free (their stacks
     * are still there until the engine goes) */
    for (int i = 0; i < sh.procs; i++) comp_own_free(&sh.nodes[i]);
    if (st != SIM_DONE) {
        snprintf(err, errlen, "%s", sim_report(eng)); /* it begins with what stopped it */
        rc = COMP_FAILED;
    } else if (collect(&sh, m, res)) {
        snprintf(err, errlen, "out of memory for the results");
        rc = COMP_FAILED;
    } else if (cfg->want_image) {
        int g2 = gather(&sh, image);
        if (g2) {
            snprintf(err, errlen,
                     g2 == -1 ? "out of memory for the image"
                              : "a node does not hold its final region");
            comp_result_free(res);
            rc = COMP_FAILED;
        }
    }
    if (rc == COMP_OK && ob && ob->network) ob->network(ob->ud, machine_net(m));
    machine_destroy(m);
    sim_destroy(eng);
out:
    shared_free(&sh);
    return rc;
}

/* Release the per-node results. */
void comp_result_free(comp_result *res) {
    free(res->nodes);
    res->nodes = NULL;
}
