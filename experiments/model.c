/* model.c: the performance model's terms, one function per scheme family
 * in one table (model.h, docs/model.md).
 *
 * Every number comes from the machine file (prices of the counted
 * operations, NX software costs, the network's parameters) or from the
 * serial pass (exp_mstats). Times are seconds on the node the frame waits
 * for; a term is a count times a price, or a message's NX and wire time.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "compose/costs.h"
#include "experiments/model.h"

/* What every scheme's terms read. */
typedef struct mctx {
    const exp_mstats *st;
    const machine_config *mc;
    int R, C, P, W, H;
    double cap, max_pending;
    double cyc; /* seconds a cycle */
    /* prices in cycles */
    double walk, fetch, vert, clip, light, spec, setup, span, test, write, append, clear, scan,
        pack, merge, handle, poll;
    double send_ov, send_b, recv_ov, recv_b, probe, msgwait, gsync;
    double rec; /* bytes a pixel record in node memory */
    /* --rle: bytes a run header and a pixel of a run, cycles to encode and
     * decode a run and a pixel, runs a record of the messages at hand
     * (rho, set by the scheme: set_rho); what one record costs on the wire
     * (wrec) and encoded (encr) and decoded (decr) */
    bool rle;
    double rle_rb, rle_pb, rle_er, rle_ep, rle_dr, rle_dp, rho, wrec, encr, decr;
    double tpack, tbytes; /* hybrid: cycles a triangle packed, bytes a triangle */
    bool hyb;             /* hybrid: tables read without the sort-middle fragments */
    double *rast_in;      /* hybrid: per node, cycles of the sent triangles it rasterizes */
    double *tsent;        /* hybrid: P x C, triangles node n sends column c */
    rast_regions map;
    double *geo, *frag, *ntri; /* per node: geometry cycles, fragments, triangles */
    double *big;               /* per node: the fragments of its largest triangle */
    double fbar;               /* mean fragments a node                          */
    double wratio;             /* pixels written / tested on one node            */
    double *tab;               /* max_depth + 1 entries, scratch                 */
    double *inj, *ej;          /* per node: when its injection / ejection channel is free */
    int deal;
    double *fsmall;          /* per node: fragments of its triangles that are not big */
    double fbar_small;       /* their mean                                           */
    bool small;              /* tab is read at the depth without big fragments       */
    double *reg;             /* P entries, scratch                             */
    const comp_options *opt; /* the scheme's options (NULL: defaults) */
    exp_model *out;
} mctx;

typedef void (*model_fn)(mctx *x);

/* Add a term. */
static void term(mctx *x, const char *name, const char *state, double s) {
    exp_model *m = x->out;
    if (m->nterms < EXP_MODEL_MAX_TERMS) m->term[m->nterms++] = (exp_model_term){name, state, s};
}

/* The price of a count in cycles. */
static double price(const machine_mcycles *p, const char *count) {
    return (double)comp_count_price(p, count) / 1000.0;
}

/* Cycles as seconds. */
static double sec(const mctx *x, double cycles) { return cycles * x->cyc; }

/* Hops between two ranks on the R x C partition (XY routing). */
static int hops(const mctx *x, int a, int b) {
    return abs(a / x->C - b / x->C) + abs(a % x->C - b % x->C);
}

/* Bytes a second a mesh channel carries (net.h): its bandwidth, lowered
 * to a buffer a router delay when a channel's buffer does not cover the
 * hop (a flit enters a buffer only once the one a buffer ahead left). */
static double link_bw(const mctx *x) {
    const machine_config *mc = x->mc;
    double bw = (double)mc->net.channel_bandwidth;
    double buf = (double)mc->net.buffer_flits * (double)mc->net.flit_bytes;
    double rd = (double)mc->net.router_delay_ps * 1e-12;
    if (buf > 0 && rd > 0 && buf / bw < rd) bw = buf / rd;
    return bw;
}

/* Seconds a message of `bytes` payload takes on the wire across h hops
 * when `load` messages share its busiest channel (net.h: the header pays
 * router_delay a hop, the body streams at the path's bottleneck, worms of
 * packet_bytes each carry header_bytes). */
static double wire(const mctx *x, double bytes, int h, double load) {
    const machine_config *mc = x->mc;
    double worms = mc->net.packet_bytes ? ceil(bytes / (double)mc->net.packet_bytes) : 1;
    if (worms < 1) worms = 1;
    double bw = h > 0 ? link_bw(x) : (double)mc->net.channel_bandwidth;
    if ((double)mc->net.injection_bandwidth < bw) bw = (double)mc->net.injection_bandwidth;
    if ((double)mc->net.ejection_bandwidth < bw) bw = (double)mc->net.ejection_bandwidth;
    double w = bytes + worms * (double)mc->net.header_bytes;
    /* on an idle network: an interface delay at each end, a router delay
     * a hop, the worms streaming at the bottleneck (h = 0: a node's own
     * channel's streaming alone) */
    double lat = h > 0 ? 2.0 * (double)mc->net.interface_delay_ps : 0;
    return (lat + (double)h * (double)mc->net.router_delay_ps) * 1e-12 +
           (load < 1 ? 1 : load) * w / bw;
}

/* Cycles of sending n records (the loop's handling and NX's software). */
static double send_cyc(const mctx *x, double n) {
    return x->handle + x->send_ov + x->send_b * n * x->wrec + x->encr * n;
}

/* Cycles of receiving n records and merging them. */
static double recv_cyc(const mctx *x, double n) {
    return x->handle + x->recv_ov + x->recv_b * n * x->wrec + x->merge * n + x->decr * n;
}

/* Messages whose records come rho runs a record (--rle; without it the
 * records' own bytes): what a record costs on the wire and to encode and
 * decode. */
static void set_rho(mctx *x, double rho) {
    x->rho = rho;
    x->wrec = x->rle ? rho * x->rle_rb + x->rle_pb : x->rec;
    x->encr = x->rle ? rho * x->rle_er + x->rle_ep : 0;
    x->decr = x->rle ? rho * x->rle_dr + x->rle_dp : 0;
}

/* The depth tab is read at for pixel p: without its big triangle's
 * fragment when the table is of actives (tab_active). */
static inline uint32_t depth_at(const mctx *x, size_t p) {
    if (x->hyb) return x->st->depth[p] - x->st->smid[p]; /* big ones are sent too */
    return x->st->depth[p] - (x->small && x->st->big[p] ? 1 : 0);
}

/* Runs a record of the active pixels a group of g nodes out of P holds
 * (--rle), over the whole image: a pixel starts a run when it is held
 * and its left neighbour is not. Each fragment is dealt at random, but the s fragments a pixel
 * shares with its left neighbour are one triangle's, so both are empty
 * with chance (1 - g/P)^(d + dl - s), and a run starts with chance
 * (1 - g/P)^dl - (1 - g/P)^(d + dl - s). */
static double rle_rho(const mctx *x, double g) {
    if (!x->rle) return 0;
    const exp_mstats *st = x->st;
    uint32_t md = st->max_depth;
    double *pw = malloc((2 * (size_t)md + 1) * sizeof *pw), q = 1.0 - g / x->P, runs = 0, act = 0;
    if (!pw) return 1;
    pw[0] = 1;
    for (size_t d = 1; d <= 2 * (size_t)md; d++) pw[d] = pw[d - 1] * q;
    for (int y = 0; y < st->height; y++) {
        uint32_t dl = 0;
        for (int px = 0; px < st->width; px++) {
            size_t p = (size_t)y * st->width + px;
            /* every fragment, a big triangle's too: its spans are runs */
            uint32_t d = x->hyb ? st->depth[p] - st->smid[p] : st->depth[p];
            uint32_t s = px ? st->adj[p] : 0;
            if (s > d) s = d;
            if (s > dl) s = dl;
            act += 1 - pw[d];
            runs += pw[dl] - pw[d + dl - s];
            dl = d;
        }
    }
    free(pw);
    return act > 0 ? runs / act : 1;
}

/* tab[d] = 1 - (1 - g/P)^d: the chance that one of g nodes out of P holds
 * a fragment of a pixel of depth d (each fragment dealt to a node at
 * random), the expected active pixels of the group there. */
static void tab_active(mctx *x, double g) {
    double q = 1.0 - g / x->P;
    double v = 1.0;
    x->small = true;
    for (uint32_t d = 0; d <= x->st->max_depth; d++) {
        x->tab[d] = 1.0 - v;
        v *= q;
    }
}

/* tab[d] = d: fragments. */
static void tab_frags(mctx *x) {
    x->small = false;
    for (uint32_t d = 0; d <= x->st->max_depth; d++) x->tab[d] = d;
}

/* reg[owner] = sum of tab over the owner's pixels of the final map. */
static void region_sums(mctx *x) {
    const rast_regions *m = &x->map;
    for (int i = 0; i < x->P; i++) x->reg[i] = 0;
    for (int y = 0; y < m->height; y++) {
        size_t row = (size_t)y * m->width;
        for (int j = 0; j < m->ncols; j++) {
            double s = 0;
            for (int px = m->xcut[j]; px < m->xcut[j + 1]; px++) s += x->tab[depth_at(x, row + px)];
            x->reg[m->owner[(size_t)y * m->ncols + j]] += s;
        }
    }
}

/* Pixels of each owner of the final map into area[P]. */
static void region_areas(const mctx *x, double *area) {
    const rast_regions *m = &x->map;
    for (int i = 0; i < x->P; i++) area[i] = 0;
    for (int y = 0; y < m->height; y++)
        for (int j = 0; j < m->ncols; j++)
            area[m->owner[(size_t)y * m->ncols + j]] += m->xcut[j + 1] - m->xcut[j];
}

/* The expected harmonic number of K ~ Binomial(d, q): the pixels a node
 * writes at a pixel where its K fragments come in random depth order. */
static double harmonic_binomial(uint32_t d, double q) {
    if (d > 2048) {
        double mu = d * q;
        return mu > 1 ? log(mu) + 0.5772156649 + 0.5 / mu : mu;
    }
    double pmf = pow(1 - q, d), tail = 1.0 - pmf, h = 0; /* tail = P(K >= i) */
    for (uint32_t i = 1; i <= d && tail > 1e-12; i++) {
        h += tail / i;
        pmf *= (double)(d - i + 1) / i * q / (1 - q + 1e-300);
        tail -= pmf;
    }
    return h;
}

/* The per-node sums of the dealt triangles (exact: the deal is known). */
static void node_sums(mctx *x, int deal) {
    const exp_mstats *st = x->st;
    double big_at = EXP_MODEL_BIG_SHARE * st->width * st->height;
    x->deal = deal;
    for (size_t i = 0; i < st->ntris; i++) {
        int n = (int)((i / (size_t)deal) % (size_t)x->P);
        const exp_mtri *t = &st->tri[i];
        x->geo[n] += x->fetch + x->vert * t->verts + x->clip * t->clips + x->light * t->lights +
                     x->spec * t->specs + x->setup * t->setups + x->span * t->spans;
        x->frag[n] += t->frags;
        x->ntri[n] += 1;
        if (t->frags > x->big[n]) x->big[n] = t->frags;
        if (t->frags < big_at) x->fsmall[n] += t->frags;
    }
    x->fbar = (double)st->fragments / x->P;
    for (int n = 0; n < x->P; n++) x->fbar_small += x->fsmall[n] / x->P;
    /* by depth: the pixels of each depth, then E[H_K] once a depth */
    double tested = 0, written = 0, q = 1.0 / x->P;
    for (uint32_t d = 0; d <= st->max_depth; d++) x->tab[d] = 0;
    for (size_t p = 0; p < (size_t)st->width * st->height; p++) x->tab[st->depth[p]] += 1;
    for (uint32_t d = 1; d <= st->max_depth; d++)
        if (x->tab[d] > 0) {
            tested += x->tab[d] * d * q;
            written += x->tab[d] * harmonic_binomial(d, q);
        }
    x->wratio = tested > 0 ? written / tested : 1;
}

/* Node memory every scheme holds: reserve, program, its triangles. */
static double mem_base(const mctx *x) {
    double most = 0;
    for (int n = 0; n < x->P; n++)
        if (x->ntri[n] > most) most = x->ntri[n];
    return (double)x->mc->mem.reserve_bytes + (double)x->mc->mem.program_bytes +
           most * (double)x->mc->mem.triangle_bytes;
}

/* Render cycles of node n into a full frame: walk, clear, geometry, tests
 * and writes of its fragments. */
static double full_render(const mctx *x, int n) {
    double WH = (double)x->W * x->H;
    return x->walk * (double)x->st->ntris + x->clear * WH + x->geo[n] +
           x->frag[n] * (x->test + x->write * x->wratio);
}

/* Node n's expected active pixels where the mean node has `a`: a share
 * that grows with its fragments, at most the `area` it falls in and its
 * fragments (a node holding a triangle that covers the floor). */
static double node_act(const mctx *x, int n, double a, double area) {
    double v = x->fbar_small > 0 ? a * x->fsmall[n] / x->fbar_small : a;
    if (v > area) v = area;
    return v > x->fsmall[n] ? x->fsmall[n] : v;
}

/* The node a triangle is dealt to. */
static int node_of(const mctx *x, uint32_t tri) {
    return (int)((tri / (uint32_t)x->deal) % (uint32_t)x->P);
}

/* What big triangles add to the expected actives: for every pixel one
 * covers, 1 - tab[d] (the chance that the other fragments leave the
 * pixel empty; the group holding the big one has it for sure) into
 * acc[(its node / div) * P + the pixel's final owner]; acc holds
 * (P / div) * P entries, zeroed here. */
static void big_sums(const mctx *x, int div, double *acc) {
    const rast_regions *m = &x->map;
    memset(acc, 0, (size_t)(x->P / div) * x->P * sizeof *acc);
    for (int y = 0; y < m->height; y++)
        for (int j = 0; j < m->ncols; j++)
            for (int px = m->xcut[j]; px < m->xcut[j + 1]; px++) {
                size_t p = (size_t)y * m->width + px;
                if (!x->st->big[p]) continue;
                int key = node_of(x, x->st->big[p] - 1) / div;
                acc[(size_t)key * x->P + m->owner[(size_t)y * m->ncols + j]] +=
                    1 - x->tab[depth_at(x, p)];
            }
}

/* ---- what the schemes share: stages of exchanges, channel loads ----- */

/* Walk the XY route from s to d (along s's row, then d's column): with
 * add, add b bytes to each mesh channel's count in ch (4 a node: west,
 * east, north, south out of it); without, return the largest count on
 * the route. */
static double route(const mctx *x, int s, int d, double b, double *ch, bool add) {
    int C = x->C, r = s / C, c = s % C, rd = d / C, cd = d % C;
    double most = 0;
    for (; c != cd; c += c < cd ? 1 : -1) {
        double *v = &ch[((size_t)r * C + c) * 4 + (c < cd)];
        if (add) *v += b;
        else if (*v > most) most = *v;
    }
    for (; r != rd; r += r < rd ? 1 : -1) {
        double *v = &ch[((size_t)r * C + c) * 4 + 2 + (r < rd)];
        if (add) *v += b;
        else if (*v > most) most = *v;
    }
    return most;
}

static void stage_x(mctx *x, double *t, const int *dst, const double *out, const double *pre,
                    const double *xb, const double *xrecv, double *arr, double *in, double *ch);

/* One stage of pairwise sends (node n sends out[n] records to dst[n], a
 * permutation, with isend, then crecv's the message meant for it, merges
 * it and msgwait's its send): t[n] goes from the stage's start to its end
 * for every node (a max-plus recurrence: a receive completes no sooner
 * than its message arrives, which leaves its sender after the sender's
 * own send software). `pre[n]` cycles of work come before the send (a
 * scan and pack; NULL: none). A message's body streams no faster than
 * its path's bottleneck, and no sooner than every message of the stage
 * that shares its busiest channel has crossed it (net.h: worms hold their
 * channels while they stream). arr, in: P scratch entries; ch: 4 P. */
static void stage(mctx *x, double *t, const int *dst, const double *out, const double *pre,
                  double *arr, double *in, double *ch) {
    stage_x(x, t, dst, out, pre, NULL, NULL, arr, in, ch);
}

/* stage with a second message beside each pixel message (the hybrid's
 * triangles, whose sender's software is in pre): xb[n] more bytes on node
 * n's wire and xrecv[n] more cycles for node n once it has received (each
 * NULL: none). */
static void stage_x(mctx *x, double *t, const int *dst, const double *out, const double *pre,
                    const double *xb, const double *xrecv, double *arr, double *in, double *ch) {
    double hb = (double)x->mc->net.header_bytes, bw = link_bw(x);
    memset(ch, 0, (size_t)x->P * 4 * sizeof *ch);
    for (int n = 0; n < x->P; n++)
        route(x, n, dst[n], out[n] * x->wrec + hb + (xb ? xb[n] + hb : 0), ch, true);
    for (int n = 0; n < x->P; n++) {
        double b = out[n] * x->wrec + (xb ? xb[n] : 0);
        double sd = t[n] + sec(x, (pre ? pre[n] : 0) + send_cyc(x, out[n]));
        double w = wire(x, b, hops(x, n, dst[n]), 1);
        double shared = route(x, n, dst[n], 0, ch, false) / bw;
        /* the sender's injection and the receiver's ejection channel take
         * one worm at a time, also across stages: a message streams after
         * the last one that used either */
        double stream = wire(x, b, 0, 1);
        double start = sd > x->inj[n] ? sd : x->inj[n], a = start + (w > shared ? w : shared);
        if (x->ej[dst[n]] + stream > a) a = x->ej[dst[n]] + stream;
        x->ej[dst[n]] = x->inj[n] = a;
        arr[dst[n]] = a;
        in[dst[n]] = out[n];
        t[n] = sd; /* for now: its send done */
    }
    for (int n = 0; n < x->P; n++) {
        double got = (arr[n] > t[n] ? arr[n] : t[n]) + sec(x, recv_cyc(x, in[n])) +
                     (xrecv ? sec(x, xrecv[n]) : 0);
        double sent = x->inj[n]; /* its own message's tail has left */
        t[n] = (got > sent ? got : sent) + sec(x, x->msgwait);
    }
}

/* The most bytes any channel of a line of k nodes carries in one
 * direction, amt[s * k + d] bytes from position s to d (XY routing keeps
 * a row's or a column's traffic on its line). */
static double line_load(int k, const double *amt) {
    double best = 0;
    for (int i = 0; i + 1 < k; i++) {
        double east = 0, west = 0;
        for (int s = 0; s < k; s++)
            for (int d = 0; d < k; d++) {
                if (s <= i && d > i) east += amt[s * k + d];
                if (s > i && d <= i) west += amt[s * k + d];
            }
        if (east > best) best = east;
        if (west > best) best = west;
    }
    return best;
}

/* Seconds the busiest channel needs for `bytes`. */
static double channel_s(const mctx *x, double bytes) { return bytes / link_bw(x); }

/* The critical node's terms from per-node times at the end of each step:
 * mark[s][n] for steps s = 0 .. ns-1, the node that ends last. */
static void terms_of(mctx *x, double **mark, int ns, const char *const *names,
                     const char *const *states) {
    int crit = 0;
    for (int n = 1; n < x->P; n++)
        if (mark[ns - 1][n] > mark[ns - 1][crit]) crit = n;
    double prev = 0;
    for (int s = 0; s < ns; s++) {
        term(x, names[s], states[s], mark[s][crit] - prev);
        prev = mark[s][crit];
    }
}

/* ---- DPF, DPFL: full frame, scan, two phases of (k - 1) exchanges ---- */

/* DPF and DPFL (the map tells them apart); with x->hyb the hybrid, whose
 * sort-middle triangles (x->tsent, x->rast_in) leave its first phase's
 * pixels and go as messages of their own beside them. */
static void model_dpf(mctx *x) {
    int R = x->R, C = x->C, P = x->P;
    bool hyb = x->hyb;
    double WH = (double)x->W * x->H;
    size_t Pz = (size_t)P;
    double *a1 = calloc(Pz, sizeof *a1), *ag = calloc(Pz, sizeof *ag);
    double *area = calloc(Pz, sizeof *area), *t = calloc(Pz, sizeof *t);
    double *m0 = calloc(Pz, sizeof *m0), *m1 = calloc(Pz, sizeof *m1), *m2 = calloc(Pz, 8);
    double *out = calloc(Pz, sizeof *out), *pre = calloc(Pz, sizeof *pre);
    double *arr = calloc(Pz, sizeof *arr), *in = calloc(Pz, sizeof *in);
    int *dst = calloc(Pz, sizeof *dst);
    double *ch = calloc(4 * Pz, sizeof *ch);
    /* big triangles: what their node adds in each region (b1), and their
     * row in phase 2 (bR) */
    double *b1 = calloc(Pz * Pz, sizeof *b1), *bR = calloc((size_t)R * Pz, sizeof *bR);
    double *s1 = calloc(Pz * (size_t)C, sizeof *s1);
    double col1[1024] = {0}, colg[1024] = {0}, colarea[1024] = {0};
    if (!a1 || !ag || !area || !t || !m0 || !m1 || !m2 || !out || !pre || !arr || !in || !dst ||
        !ch || !b1 || !bR || !s1)
        goto out;
    tab_active(x, 1);
    region_sums(x);
    if (!hyb) big_sums(x, 1, b1); /* the hybrid sends big triangles */
    memcpy(a1, x->reg, Pz * sizeof *a1);
    /* a strip after phase 1 holds its row's fragments, sent ones too */
    x->hyb = false;
    tab_active(x, C);
    region_sums(x);
    big_sums(x, C, bR);
    memcpy(ag, x->reg, Pz * sizeof *ag);
    x->hyb = hyb;
    for (int n = 0; n < P; n++)
        for (int k = 0; k < P; k++) s1[(size_t)n * C + k % C] += b1[(size_t)n * P + k];
    region_areas(x, area);
    double A1 = 0;
    for (int k = 0; k < P; k++) {
        col1[k % C] += a1[k], colg[k % C] += ag[k], colarea[k % C] += area[k];
        A1 += a1[k];
    }
    /* render: each node's frame, its scan and its packing (a node's
     * actives scale with its fragments) */
    double packed_max = 0;
    for (int n = 0; n < P; n++) {
        double packed = 0;
        for (int j = 0; j < C; j++)
            if (j != n % C) packed += node_act(x, n, col1[j], colarea[j]) + s1[(size_t)n * C + j];
        if (packed > packed_max) packed_max = packed;
        t[n] = sec(x, full_render(x, n) + x->scan * WH + x->pack * packed);
        if (hyb) { /* its triangles for other strips packed, its own drawn */
            double sent = 0;
            for (int j = 0; j < C; j++)
                if (j != n % C) sent += x->tsent[(size_t)n * C + j];
            t[n] += sec(x, x->tpack * sent + x->rast_in[(size_t)n * C + n % C]);
        }
    }
    memcpy(m0, t, Pz * sizeof *t);
    /* phase 1, stage j: column c sends to (c + j) mod C of its row */
    double sent = 0; /* bytes, all stages */
    tab_active(x, 1);
    set_rho(x, rle_rho(x, 1));
    double *xb = hyb ? calloc(Pz, sizeof *xb) : NULL, *xr = hyb ? calloc(Pz, sizeof *xr) : NULL;
    double tri_mem = 0; /* the hybrid: the most triangle bytes a node holds */
    if (hyb && (!xb || !xr)) {
        free(xb), free(xr);
        goto out;
    }
    for (int j = 1; j < C; j++) {
        for (int n = 0; n < P; n++) {
            int to = (n % C + j) % C;
            dst[n] = n - n % C + to;
            out[n] = node_act(x, n, col1[to], colarea[to]) + s1[(size_t)n * C + to];
            if (!hyb) continue;
            /* the triangle message before the pixels; its receiver takes
             * it after them and rasterizes what it carries */
            xb[n] = x->tsent[(size_t)n * C + to] * x->tbytes;
            pre[n] = x->handle + x->send_ov + x->send_b * xb[n];
            /* the message sent and the one taken, held in the stage */
            int from = n - n % C + (n % C - j + C) % C;
            double held = xb[n] + x->tsent[(size_t)from * C + n % C] * x->tbytes;
            if (held > tri_mem) tri_mem = held;
            xr[dst[n]] = x->handle + x->recv_ov + x->recv_b * xb[n] + x->msgwait +
                         x->rast_in[(size_t)n * C + to];
            sent += xb[n];
        }
        stage_x(x, t, dst, out, hyb ? pre : NULL, xb, xr, arr, in, ch);
        for (int n = 0; n < P; n++) sent += out[n] * x->wrec;
    }
    free(xb), free(xr);
    memcpy(m1, t, Pz * sizeof *t);
    /* the merged strip scanned and packed by final row, then phase 2;
     * its buffers and what it takes in (messages may come before their
     * receives) are the other time a node's memory peaks */
    double *pk2 = calloc(Pz, sizeof *pk2), *in2 = calloc(Pz, sizeof *in2);
    if (!pk2 || !in2) {
        free(pk2), free(in2);
        goto out;
    }
    for (int n = 0; n < P; n++) {
        double pk = 0;
        for (int i = 0; i < R; i++) {
            int k = i * C + n % C;
            if (k != n) pk += ag[k] + bR[(size_t)(n / C) * P + k];
        }
        pk2[n] = pk;
        t[n] += sec(x, x->scan * colarea[n % C] + x->pack * pk);
        m2[n] = t[n];
    }
    x->hyb = false;
    tab_active(x, C);
    set_rho(x, rle_rho(x, C));
    for (int j = 1; j < R; j++) {
        for (int n = 0; n < P; n++) {
            int to = (n / C + j) % R;
            dst[n] = to * C + n % C;
            out[n] = ag[dst[n]] + bR[(size_t)(n / C) * P + dst[n]];
            in2[dst[n]] += out[n];
        }
        stage(x, t, dst, out, NULL, arr, in, ch);
        for (int n = 0; n < P; n++) sent += out[n] * x->wrec;
    }
    double held2 = 0;
    for (int n = 0; n < P; n++)
        if (pk2[n] + in2[n] > held2) held2 = pk2[n] + in2[n];
    free(pk2), free(in2);
    double *mark[4] = {m0, m1, m2, t};
    const char *names[4] = {"render, scan, pack", "phase 1: exchanges along the row",
                            "scan strip, pack", "phase 2: exchanges along the column"};
    const char *states[4] = {"render", "compose", "render", "compose"};
    terms_of(x, mark, 4, names, states);
    x->out->messages = (double)P * ((C - 1) * (hyb ? 2 : 1) + (R - 1));
    x->out->bytes = sent;
    double held1 = x->rec * (packed_max + (C - 1) * A1 / C) + tri_mem;
    x->out->mem_bytes = mem_base(x) + WH * (double)x->mc->mem.frame_pixel_bytes +
                        (held1 > x->rec * held2 ? held1 : x->rec * held2);
out:
    free(a1), free(ag), free(area), free(t), free(m0), free(m1), free(m2);
    free(out), free(pre), free(arr), free(in), free(dst), free(ch), free(b1), free(bR), free(s1);
}

/* The hybrid (hybrid.c): a triangle whose screen box holds at least
 * --hybrid-box pixels and that has fragments is sent to the strips of its
 * row that its fragments reach, each of which sets it up and draws a share
 * of its spans and fragments; its node keeps only the geometry. Which
 * strips, and their shares: the final map's cells on its middle fragment's
 * row that its x range overlaps, by overlap. The rest is DPF's. */
static void model_hybrid(mctx *x) {
    const exp_mstats *st = x->st;
    const rast_regions *map = &x->map;
    int C = x->C, P = x->P;
    double big_at = EXP_MODEL_BIG_SHARE * st->width * st->height;
    x->tsent = calloc((size_t)P * C, sizeof *x->tsent);
    x->rast_in = calloc((size_t)P * C, sizeof *x->rast_in);
    double *share = calloc((size_t)C, sizeof *share);
    if (!x->tsent || !x->rast_in || !share) goto out;
    for (size_t i = 0; i < st->ntris; i++) {
        const exp_mtri *t = &st->tri[i];
        if (t->box < st->hybrid_box || !t->frags) continue;
        int n = node_of(x, (uint32_t)i);
        memset(share, 0, (size_t)C * sizeof *share);
        const int32_t *own = map->owner + (size_t)t->y * map->ncols;
        for (int j = 0; j < map->ncols && map->xcut[j] < t->x1; j++) {
            int a = map->xcut[j] > t->x0 ? map->xcut[j] : t->x0;
            int b = map->xcut[j + 1] < t->x1 ? map->xcut[j + 1] : t->x1;
            if (b > a) share[own[j] % C] += (double)(b - a) / (t->x1 - t->x0);
        }
        double draw = x->span * t->spans + t->frags * (x->test + x->write * x->wratio);
        x->geo[n] -= x->setup * t->setups + x->span * t->spans;
        x->frag[n] -= t->frags;
        if (t->frags < big_at) x->fsmall[n] -= t->frags;
        for (int c = 0; c < C; c++)
            if (share[c] > 0) {
                x->tsent[(size_t)n * C + c] += 1;
                x->rast_in[(size_t)n * C + c] += x->setup * t->setups + draw * share[c];
            }
    }
    x->fbar_small = 0;
    for (int n = 0; n < P; n++) x->fbar_small += x->fsmall[n] / P;
    x->hyb = true;
    model_dpf(x);
    x->hyb = false;
out:
    free(x->tsent), free(x->rast_in), free(share);
    x->tsent = x->rast_in = NULL;
}

/* ---- direct send: full frame, P - 1 sends, P - 1 receives ----------- */

/* The most bytes a mesh channel carries when node s sends node d
 * scale[s] * a[d] records (XY routing: along s's row, then d's column). */
static double mesh_load(const mctx *x, const double *scale, const double *a) {
    int R = x->R, C = x->C;
    size_t nch = (size_t)R * C * 4;
    double *ch = calloc(nch, sizeof *ch), best = 0;
    if (!ch) return 0;
    for (int s = 0; s < x->P; s++)
        for (int d = 0; d < x->P; d++) {
            if (s == d) continue;
            double b = scale[s] * a[d] * x->wrec;
            int r = s / C, c = s % C, rd = d / C, cd = d % C;
            for (; c != cd; c += c < cd ? 1 : -1) ch[((size_t)r * C + c) * 4 + (c < cd)] += b;
            for (; r != rd; r += r < rd ? 1 : -1) ch[((size_t)r * C + c) * 4 + 2 + (r < rd)] += b;
        }
    for (size_t i = 0; i < nch; i++)
        if (ch[i] > best) best = ch[i];
    free(ch);
    return best;
}

static void model_direct(mctx *x) {
    int P = x->P;
    double WH = (double)x->W * x->H;
    size_t Pz = (size_t)P;
    double *t = calloc(Pz, sizeof *t), *sd = calloc(Pz, sizeof *sd);
    double *scale = calloc(Pz, sizeof *scale), *fin = calloc(Pz, sizeof *fin);
    double *area = calloc(Pz, sizeof *area), packed_max = 0, packed_all = 0;
    double *b1 = calloc(Pz * Pz, sizeof *b1);      /* big triangles, as in DPF */
    double *out_all = calloc(Pz, sizeof *out_all); /* records each node sends */
    if (!t || !sd || !scale || !fin || !area || !b1 || !out_all) goto out;
    region_areas(x, area);
    tab_active(x, 1);
    region_sums(x);
    big_sums(x, 1, b1);
    set_rho(x, rle_rho(x, 1));
    double A1 = 0, start = 0;
    for (int k = 0; k < P; k++) A1 += x->reg[k];
    for (int n = 0; n < P; n++) {
        double packed = 0;
        for (int d = 0; d < P; d++)
            if (d != n) packed += node_act(x, n, x->reg[d], area[d]) + b1[(size_t)n * P + d];
        if (packed > packed_max) packed_max = packed;
        packed_all += packed;
        out_all[n] = packed;
        /* the node's actives against the mean node's, capped */
        scale[n] = A1 > x->reg[n] ? packed / (A1 - x->reg[n]) : 1;
        t[n] = sec(x, full_render(x, n) + x->scan * WH + x->pack * packed);
        sd[n] = t[n] + sec(x, (P - 1) * send_cyc(x, 0) + x->send_b * x->wrec * packed);
        start += t[n] / P;
    }
    /* every message crosses the mesh: the busiest channel bounds when the
     * last one can arrive */
    double net = start + channel_s(x, mesh_load(x, scale, x->reg));
    /* and step by step: at step j every node sends to rank + j, a
     * permutation whose busiest channel the step's worms cross in turn
     * (a node's next worm waits for its injection channel) */
    double steps = start, *ch = calloc((size_t)P * 4, sizeof *ch);
    if (ch) {
        double hb = (double)x->mc->net.header_bytes;
        for (int j = 1; j < P; j++) {
            memset(ch, 0, (size_t)P * 4 * sizeof *ch);
            double most = 0;
            for (int n = 0; n < P; n++) {
                int d = (n + j) % P;
                route(x, n, d, scale[n] * x->reg[d] * x->wrec + hb, ch, true);
            }
            for (int i = 0; i < P * 4; i++)
                if (ch[i] > most) most = ch[i];
            steps += channel_s(x, most);
        }
        free(ch);
    }
    if (steps > net) net = steps;
    for (int n = 0; n < P; n++) {
        /* the last message for n: from the sender that reaches n last in
         * its order rank + 1, rank + 2, ... */
        double last = 0;
        for (int s = 0; s < P; s++) {
            if (s == n) continue;
            int j = (n - s + P) % P;
            /* the sender's sends go at the pace of its software or of its
             * injection channel, whichever is slower */
            double pace = sd[s] - t[s], inj = wire(x, x->wrec * out_all[s], 0, 1);
            if (inj > pace) pace = inj;
            double a = t[s] + pace * j / (P - 1) +
                       wire(x, scale[s] * x->reg[n] * x->wrec, hops(x, s, n), 1);
            if (a > last) last = a;
        }
        if (net > last) last = net;
        double each = sec(x, recv_cyc(x, x->reg[n]) + x->msgwait);
        double all = sd[n] + (P - 1) * each, tail = last + each;
        fin[n] = all > tail ? all : tail;
        /* and its own sends have all left (its msgwaits) */
        double gone = t[n] + wire(x, x->wrec * out_all[n], 0, 1);
        if (gone > fin[n]) fin[n] = gone;
    }
    double *mark[3] = {t, sd, fin};
    const char *names[3] = {"render, scan, pack", "P - 1 sends", "P - 1 receives, merges"};
    const char *states[3] = {"render", "compose", "compose"};
    terms_of(x, mark, 3, names, states);
    x->out->messages = (double)P * (P - 1);
    x->out->bytes = x->wrec * packed_all;
    /* its send buffers, and every message for it, which may all arrive
     * (unexpected) before its receives */
    double in_max = 0;
    for (int n = 0; n < P; n++)
        if ((P - 1) * x->reg[n] > in_max) in_max = (P - 1) * x->reg[n];
    x->out->mem_bytes =
        mem_base(x) + WH * (double)x->mc->mem.frame_pixel_bytes + x->rec * (packed_max + in_max);
out:
    free(t), free(sd), free(scale), free(fin), free(area), free(b1), free(out_all);
}

/* ---- binary swap's pieces: rectangles of the image -------------------- */

typedef struct brect {
    int x0, y0, x1, y1;
} brect;

/* Sum of tab over a rectangle. */
static double rect_sum(const mctx *x, brect r) {
    double s = 0;
    for (int y = r.y0; y < r.y1; y++)
        for (int px = r.x0; px < r.x1; px++) s += x->tab[depth_at(x, (size_t)y * x->W + px)];
    return s;
}

/* Area of r inside the active pixels' bounding box. */
static double rect_in_box(const mctx *x, brect r) {
    int x0 = r.x0 > x->st->bx0 ? r.x0 : x->st->bx0, x1 = r.x1 < x->st->bx1 ? r.x1 : x->st->bx1;
    int y0 = r.y0 > x->st->by0 ? r.y0 : x->st->by0, y1 = r.y1 < x->st->by1 ? r.y1 : x->st->by1;
    return x1 > x0 && y1 > y0 ? (double)(x1 - x0) * (y1 - y0) : 0;
}

/* ---- rounds of group exchanges: radix-k, 2-3 swap ------------------- */

/* One round of exchanges within groups (sparse.c's comp_swap_round):
 * node n, when act[n], does pre[n] cycles (scan, pack), isends ns[n]
 * messages in order, the i-th of out[n * K + i] records to
 * dst[n * K + i], takes the nr[n] messages meant for it in the order
 * they arrive, merging each, and msgwaits its sends. Channels as in
 * stage: a message streams no faster than its path's bottleneck, no
 * sooner than the round's traffic over its busiest channel and behind
 * the last message that used its sender's injection or its receiver's
 * ejection channel. ch: 4 P scratch entries. */
static void round_multi(mctx *x, double *t, int K, const bool *act, const int *ns, const int *dst,
                        const double *out, const double *pre, double *ch) {
    int P = x->P;
    double hb = (double)x->mc->net.header_bytes, bw = link_bw(x);
    double *arr = calloc((size_t)P * K, sizeof *arr), *rec = calloc((size_t)P * K, sizeof *rec);
    int *na = calloc((size_t)P, sizeof *na);
    double *first = calloc((size_t)P, sizeof *first);
    if (!arr || !rec || !na || !first) goto out;
    memset(ch, 0, (size_t)P * 4 * sizeof *ch);
    for (int n = 0; n < P; n++)
        for (int i = 0; act[n] && i < ns[n]; i++)
            route(x, n, dst[n * K + i], out[n * K + i] * x->wrec + hb, ch, true);
    for (int n = 0; n < P; n++)
        if (act[n]) t[n] += sec(x, pre[n]);
    /* the i-th sends of every node, then the next ones: as time goes */
    for (int i = 0; i < K; i++)
        for (int n = 0; n < P; n++) {
            if (!act[n] || i >= ns[n]) continue;
            int d = dst[n * K + i];
            double o = out[n * K + i];
            t[n] += sec(x, send_cyc(x, o));
            double w = wire(x, o * x->wrec, hops(x, n, d), 1);
            double shared = route(x, n, d, 0, ch, false) / bw, stream = wire(x, o * x->wrec, 0, 1);
            double start = t[n] > x->inj[n] ? t[n] : x->inj[n], a = start + w;
            /* the round's traffic over the busiest channel counts once,
             * from the node's first send */
            if (i == 0) first[n] = start;
            if (first[n] + shared > a) a = first[n] + shared;
            if (x->ej[d] + stream > a) a = x->ej[d] + stream;
            x->ej[d] = x->inj[n] = a;
            if (na[d] < K) arr[d * K + na[d]] = a, rec[d * K + na[d]] = o, na[d]++;
        }
    for (int n = 0; n < P; n++) {
        if (!act[n]) continue;
        /* in order of arrival */
        double *a = arr + (size_t)n * K, *r = rec + (size_t)n * K;
        for (int i = 1; i < na[n]; i++)
            for (int j = i; j > 0 && a[j] < a[j - 1]; j--) {
                double ta = a[j], tr = r[j];
                a[j] = a[j - 1], r[j] = r[j - 1], a[j - 1] = ta, r[j - 1] = tr;
            }
        double got = t[n];
        for (int i = 0; i < na[n]; i++) got = (a[i] > got ? a[i] : got) + sec(x, recv_cyc(x, r[i]));
        t[n] = (got > x->inj[n] ? got : x->inj[n]) + ns[n] * sec(x, x->msgwait);
    }
out:
    free(arr), free(rec), free(na), free(first);
}

/* Piece j of k of r, cut across its longer side (x on a tie). */
static brect rect_piece(brect r, int k, int j) {
    brect p = r;
    if (r.x1 - r.x0 >= r.y1 - r.y0) {
        int64_t w = r.x1 - r.x0;
        p.x0 = r.x0 + (int)(j * w / k), p.x1 = r.x0 + (int)((j + 1) * w / k);
    } else {
        int64_t h = r.y1 - r.y0;
        p.y0 = r.y0 + (int)(j * h / k), p.y1 = r.y0 + (int)((j + 1) * h / k);
    }
    return p;
}

/* Radix-k over the factor vector k[0 .. nk): in round i the rectangle of
 * the s_i = k_0 ... k_{i-1} nodes that merged so far is cut into k_i
 * pieces, and each of the group's k_i members sends every other the
 * expected actives of s_i nodes in that member's piece (node n's own in
 * round 0), big triangles' pixels held for sure by the member that holds
 * their node's share. Binary swap's rounds when every k_i is 2. */
static void model_radixk_k(mctx *x, const int *k, int nk) {
    int P = x->P, K = 1;
    for (int i = 0; i < nk; i++) K = k[i] > K ? k[i] : K;
    double WH = (double)x->W * x->H;
    size_t Pz = (size_t)P, PK = Pz * (size_t)K;
    double *t = calloc(Pz, sizeof *t), *m0 = calloc(Pz, sizeof *m0), *pre = calloc(Pz, 8);
    double *out = calloc(PK, sizeof *out), *bigout = calloc(PK, sizeof *bigout);
    double *psum = calloc(PK, sizeof *psum), *pbox = calloc(PK, sizeof *pbox);
    double *ch = calloc(4 * Pz, sizeof *ch);
    int *dst = calloc(PK, sizeof *dst), *ns = calloc(Pz, sizeof *ns);
    bool *act = calloc(Pz, sizeof *act);
    brect *cur = calloc(Pz, sizeof *cur), *nxt = calloc(Pz, sizeof *nxt);
    size_t nbig = 0, npix = (size_t)x->W * x->H;
    for (size_t p = 0; p < npix; p++) nbig += x->st->big[p] != 0;
    size_t *bpix = calloc(nbig ? nbig : 1, sizeof *bpix);
    int *brec = calloc(nbig ? nbig : 1, sizeof *brec), *bnode = calloc(nbig ? nbig : 1, 4);
    if (!t || !m0 || !pre || !out || !bigout || !psum || !pbox || !ch || !dst || !ns || !act ||
        !cur || !nxt || !bpix || !brec || !bnode)
        goto out;
    nbig = 0;
    for (size_t p = 0; p < npix; p++)
        if (x->st->big[p]) bnode[nbig] = node_of(x, x->st->big[p] - 1), bpix[nbig++] = p;
    for (int n = 0; n < P; n++) t[n] = m0[n] = sec(x, full_render(x, n)), act[n] = true;
    cur[0] = (brect){0, 0, x->W, x->H};
    double bytes = 0, big = 0, msgs = 0;
    for (int i = 0, s = 1; i < nk; s *= k[i], i++) {
        int ki = k[i];
        tab_active(x, s);
        set_rho(x, rle_rho(x, s));
        for (int r = 0; r < s; r++)
            for (int j = 0; j < ki; j++) {
                brect pc = rect_piece(cur[r], ki, j);
                psum[r * K + j] = rect_sum(x, pc), pbox[r * K + j] = rect_in_box(x, pc);
                nxt[r + j * s] = pc;
            }
        memset(bigout, 0, PK * sizeof *bigout);
        for (size_t q = 0; q < nbig; q++) {
            int r = brec[q], px = (int)(bpix[q] % (size_t)x->W), py = (int)(bpix[q] / (size_t)x->W);
            int j = 0;
            while (j + 1 < ki) {
                brect pc = nxt[r + j * s];
                if (px >= pc.x0 && px < pc.x1 && py >= pc.y0 && py < pc.y1) break;
                j++;
            }
            int h = bnode[q] / s * s + r, hd = h / s % ki;
            if (hd != j) bigout[(size_t)h * K + j] += 1 - x->tab[depth_at(x, bpix[q])];
            brec[q] = r + j * s;
        }
        for (int n = 0; n < P; n++) {
            int r = n % s, self = n / s % ki;
            double sent = 0;
            pre[n] = 0, ns[n] = ki - 1;
            for (int m = 1; m < ki; m++) {
                int j = (self + m) % ki;
                double o = psum[r * K + j];
                if (i == 0) o = node_act(x, n, o, WH / ki);
                o += bigout[(size_t)n * K + j];
                dst[n * K + m - 1] = n + (j - self) * s;
                out[n * K + m - 1] = o;
                pre[n] += x->scan * (o > 0 ? pbox[r * K + j] : 0) + x->pack * o;
                sent += o;
                bytes += o * x->wrec;
            }
            if (i == 0 && sent > big) big = sent;
        }
        round_multi(x, t, K, act, ns, dst, out, pre, ch);
        msgs += (double)P * (ki - 1);
        memcpy(cur, nxt, (size_t)s * ki * sizeof *cur);
    }
    double *mark[2] = {m0, t};
    const char *names[2] = {"render", "rounds (scan, pack, k - 1 sends, merges)"};
    const char *states[2] = {"render", "compose"};
    terms_of(x, mark, 2, names, states);
    x->out->messages = msgs;
    x->out->bytes = bytes;
    /* the first round's buffers to give and those received */
    x->out->mem_bytes = mem_base(x) + WH * (double)x->mc->mem.frame_pixel_bytes + 2 * x->rec * big;
out:
    free(t), free(m0), free(pre), free(out), free(bigout), free(psum), free(pbox), free(ch);
    free(dst), free(ns), free(act), free(cur), free(nxt), free(bpix), free(brec), free(bnode);
}

/* Radix-k's factors: --k, or the mesh shape's (comp_factors_default). */
static void model_radixk(mctx *x) {
    int k[COMP_MAX_FACTORS], nk = x->opt && x->opt->nk ? x->opt->nk : 0;
    if (nk) memcpy(k, x->opt->k, (size_t)nk * sizeof *k);
    else nk = comp_factors_default(x->R, x->C, k);
    model_radixk_k(x, k, nk);
}

/* Binary swap: radix-k with k = 2 at every one of the log2 P rounds. */
static void model_bswap(mctx *x) {
    int k[COMP_MAX_FACTORS], nk = 0;
    for (int p = 1; p < x->P && nk < COMP_MAX_FACTORS; p *= 2) k[nk++] = 2;
    model_radixk_k(x, k, nk);
}

/* One group of 2-3 swap: ranks [a, a + n), its depth, each member's
 * interval before it composes and its position among the new ones, and
 * the size of the subgroup each member merged before (1 at a leaf). */
typedef struct sgroup {
    int a, n, depth;
    int64_t *lo, *hi;
    int *pos, *sub, *ord; /* ord: the member at each new position */
} sgroup;

/* The groups of 2-3 swap (docs/compose.md, "swap23"), every one. */
typedef struct splan {
    sgroup *g;
    int ng, cap, maxdepth;
    int64_t N;
    bool oom;
} splan;

/* Subgroups of a group of n > 3: 3 when n is an odd multiple of 3. */
static int s23_parts(int n) { return n % 2 && n % 3 == 0 ? 3 : 2; }

/* Compose group [a, a + n) at depth: its subgroups first, then pos[i] =
 * member i's new position, in the order of the members' current
 * intervals (start, then subgroup). */
static void s23_solve(splan *pl, int a, int n, int depth, int *pos) {
    int m = n <= 3 ? n : s23_parts(n);
    int64_t *lo = malloc((size_t)n * sizeof *lo), *hi = malloc((size_t)n * sizeof *hi);
    int *sub = malloc((size_t)n * sizeof *sub), *pp = malloc((size_t)n * sizeof *pp);
    int *sg = malloc((size_t)n * sizeof *sg);
    if (!lo || !hi || !sub || !pp || !sg || pl->ng == pl->cap) {
        pl->oom = true;
        free(lo), free(hi), free(sub), free(pp), free(sg);
        return;
    }
    for (int j = 0; j < m; j++) {
        int b = (int)((int64_t)j * n / m), s = (int)((int64_t)(j + 1) * n / m) - b;
        if (s == 1) pos[b] = 0;
        else s23_solve(pl, a + b, s, depth + 1, pos + b);
        for (int i = b; i < b + s; i++) {
            lo[i] = (int64_t)pos[i] * pl->N / s, hi[i] = (int64_t)(pos[i] + 1) * pl->N / s;
            sub[i] = s, sg[i] = j;
        }
    }
    /* the new order: by current start, then subgroup (a stable pick) */
    for (int i = 0; i < n; i++) {
        int r = 0;
        for (int j = 0; j < n; j++)
            r += lo[j] < lo[i] || (lo[j] == lo[i] && (sg[j] < sg[i] || (sg[j] == sg[i] && j < i)));
        pp[i] = r;
    }
    for (int i = 0; i < n; i++) pos[i] = pp[i], sg[pp[i]] = i;
    pl->g[pl->ng++] = (sgroup){a, n, depth, lo, hi, pp, sub, sg};
    if (depth > pl->maxdepth) pl->maxdepth = depth;
}

/* Sum of tab over positions [lo, hi) of the image (pre: prefix sums). */
static double span_sum(const double *pre, int64_t lo, int64_t hi) {
    return hi > lo ? pre[hi] - pre[lo] : 0;
}

/* The bounding rectangle of positions [lo, hi) inside the active box. */
static double span_box(const mctx *x, int64_t lo, int64_t hi) {
    if (hi <= lo) return 0;
    int y0 = (int)(lo / x->W), y1 = (int)((hi - 1) / x->W) + 1;
    brect r = {0, y0, x->W, y1};
    if (y1 == y0 + 1) r.x0 = (int)(lo % x->W), r.x1 = (int)((hi - 1) % x->W) + 1;
    return rect_in_box(x, r);
}

#define S23_SIZES 16

/* The index in pref of the prefix sums of the expected actives of g
 * nodes (tab_active) over the image's positions, made on first use; -1
 * out of memory or past S23_SIZES sizes. */
static int s23_table(mctx *x, double **pref, int *size, int *nsize, int g) {
    for (int i = 0; i < *nsize; i++)
        if (size[i] == g) return i;
    size_t npix = (size_t)x->W * x->H;
    if (*nsize == S23_SIZES || !(pref[*nsize] = malloc((npix + 1) * sizeof **pref))) return -1;
    double *pr = pref[*nsize];
    tab_active(x, g);
    pr[0] = 0;
    for (size_t p = 0; p < npix; p++) pr[p + 1] = pr[p] + x->tab[depth_at(x, p)];
    size[*nsize] = g;
    return (*nsize)++;
}

/* 2-3 swap: the groups composed depth by depth, deepest first (a group
 * once its subgroups have). A member sends each member whose new interval
 * meets its current one the expected actives of its subgroup's nodes in
 * the overlap (node n's own at a leaf), big triangles' pixels held for
 * sure by the member whose interval holds them. */
static void model_swap23(mctx *x) {
    int P = x->P, K = 1;
    double WH = (double)x->W * x->H;
    size_t Pz = (size_t)P, npix = (size_t)x->W * x->H;
    splan pl = {.cap = P, .N = (int64_t)npix};
    pl.g = calloc(Pz, sizeof *pl.g);
    int *pos = calloc(Pz, sizeof *pos), *gof = calloc(Pz, sizeof *gof);
    if (!pl.g || !pos || !gof) goto out0;
    if (P > 1) s23_solve(&pl, 0, P, 0, pos);
    if (pl.oom) goto out0;
    for (int i = 0; i < pl.ng; i++) K = pl.g[i].n > K ? pl.g[i].n : K;
    size_t PK = Pz * (size_t)K;
    double *t = calloc(Pz, sizeof *t), *m0 = calloc(Pz, sizeof *m0), *pre = calloc(Pz, 8);
    double *out = calloc(PK, sizeof *out), *ch = calloc(4 * Pz, sizeof *ch);
    double *bigadd = calloc(PK, sizeof *bigadd);
    double *pref[S23_SIZES] = {0};
    int size[S23_SIZES], nsize = 0;
    int *dst = calloc(PK, sizeof *dst), *ns = calloc(Pz, sizeof *ns);
    bool *act = calloc(Pz, sizeof *act);
    size_t nbig = 0;
    for (size_t p = 0; p < npix; p++) nbig += x->st->big[p] != 0;
    size_t *bpix = calloc(nbig ? nbig : 1, sizeof *bpix);
    int *hold = calloc(nbig ? nbig : 1, sizeof *hold);
    if (!t || !m0 || !pre || !out || !ch || !bigadd || !dst || !ns || !act || !bpix || !hold)
        goto out;
    nbig = 0;
    for (size_t p = 0; p < npix; p++)
        if (x->st->big[p]) hold[nbig] = node_of(x, x->st->big[p] - 1), bpix[nbig++] = p;
    for (int n = 0; n < P; n++) t[n] = m0[n] = sec(x, full_render(x, n));
    double bytes = 0, big = 0, msgs = 0;
    for (int d = pl.maxdepth; d >= 0; d--) {
        memset(act, 0, Pz * sizeof *act);
        memset(ns, 0, Pz * sizeof *ns);
        memset(bigadd, 0, PK * sizeof *bigadd);
        /* the level's groups, and the tables of its subgroups' sizes */
        int most = 1;
        for (int gi = 0; gi < pl.ng; gi++) {
            const sgroup *g = &pl.g[gi];
            if (g->depth != d) continue;
            for (int i = 0; i < g->n; i++) {
                act[g->a + i] = true, gof[g->a + i] = gi;
                if (g->sub[i] > most) most = g->sub[i];
                if (s23_table(x, pref, size, &nsize, g->sub[i]) < 0) goto out;
            }
        }
        tab_active(x, most);
        set_rho(x, rle_rho(x, most));
        /* big pixels change hands: to the member whose new interval holds
         * the pixel, from the one that held it */
        for (size_t q = 0; q < nbig; q++) {
            int n = hold[q];
            if (!act[n]) continue;
            const sgroup *g = &pl.g[gof[n]];
            int64_t p = (int64_t)bpix[q];
            int tp = (int)(p * g->n / pl.N);
            while (tp > 0 && (int64_t)tp * pl.N / g->n > p) tp--;
            while (tp + 1 < g->n && (int64_t)(tp + 1) * pl.N / g->n <= p) tp++;
            int j = g->ord[tp], i = n - g->a;
            const double *pr = pref[s23_table(x, pref, size, &nsize, g->sub[i])];
            if (j != i) bigadd[(size_t)n * K + j] += 1 - (pr[p + 1] - pr[p]);
            hold[q] = g->a + j;
        }
        for (int gi = 0; gi < pl.ng; gi++) {
            const sgroup *g = &pl.g[gi];
            if (g->depth != d) continue;
            for (int i = 0; i < g->n; i++) {
                int n = g->a + i;
                const double *pr = pref[s23_table(x, pref, size, &nsize, g->sub[i])];
                int64_t clo = g->lo[i], chi = g->hi[i];
                double sent = 0;
                pre[n] = 0;
                for (int m = 1; m < g->n; m++) {
                    int j = (i + m) % g->n;
                    int64_t nlo = (int64_t)g->pos[j] * pl.N / g->n;
                    int64_t nhi = (int64_t)(g->pos[j] + 1) * pl.N / g->n;
                    int64_t olo = clo > nlo ? clo : nlo, ohi = chi < nhi ? chi : nhi;
                    if (!(clo < chi && nlo < nhi && olo < ohi)) continue;
                    double o = span_sum(pr, olo, ohi);
                    if (g->sub[i] == 1) o = node_act(x, n, o, (double)(ohi - olo));
                    o += bigadd[(size_t)n * K + j];
                    dst[n * K + ns[n]] = g->a + j;
                    out[n * K + ns[n]] = o;
                    ns[n]++;
                    pre[n] += x->scan * (o > 0 ? span_box(x, olo, ohi) : 0) + x->pack * o;
                    sent += o;
                    bytes += o * x->wrec;
                }
                msgs += ns[n];
                if (g->sub[i] == 1 && sent > big) big = sent;
            }
        }
        round_multi(x, t, K, act, ns, dst, out, pre, ch);
    }
    double *mark[2] = {m0, t};
    const char *names[2] = {"render", "groups of 2 and 3 (scan, pack, sends, merges)"};
    const char *states[2] = {"render", "compose"};
    terms_of(x, mark, 2, names, states);
    x->out->messages = msgs;
    x->out->bytes = bytes;
    x->out->mem_bytes = mem_base(x) + WH * (double)x->mc->mem.frame_pixel_bytes + 2 * x->rec * big;
out:
    free(t), free(m0), free(pre), free(out), free(ch), free(bigadd), free(dst), free(ns), free(act);
    free(bpix), free(hold);
    for (int i = 0; i < nsize; i++) free(pref[i]);
out0:
    for (int i = 0; pl.g && i < pl.ng; i++)
        free(pl.g[i].lo), free(pl.g[i].hi), free(pl.g[i].pos), free(pl.g[i].sub), free(pl.g[i].ord);
    free(pl.g), free(pos), free(gof);
}

/* ---- DPFS, DPFSL: routed render, buffers, polls, two drains, gsync -- */

/* Records left for the last message after the full buffers of n. */
static double rest(const mctx *x, double n) { return n - x->cap * floor(n / x->cap); }

/* What a DPFS node n moves: records to each row partner (A, by column)
 * and column partner (B, by row), and what it takes in. */
typedef struct dflow {
    double outA[1024], outB[1024]; /* by destination column / row   */
    double inA, inB, repack, merged, own;
} dflow;

static void dpfs_flow(const mctx *x, int n, const double *D, const double *Dcol, dflow *f) {
    int R = x->R, C = x->C, r = n / C, c = n % C;
    double F = (double)x->st->fragments, fn = x->frag[n], fb = x->fbar;
    double shk = F > 0 ? D[n] / F : 0, shc = F > 0 ? Dcol[c] / F : 0;
    f->own = fn * shk;
    for (int j = 0; j < C; j++) f->outA[j] = j == c || F <= 0 ? 0 : fn * Dcol[j] / F;
    /* B: my own fragments of my column's other rows and what my row
     * partners' A messages carry for them (re-packed) */
    for (int i = 0; i < R; i++)
        f->outB[i] = i == r || F <= 0 ? 0 : (fn + (C - 1) * fb) * D[i * C + c] / F;
    f->repack = (C - 1) * fb * (shc - shk);
    f->merged = (x->P - 1) * fb * shk;
    f->inA = (C - 1) * fb * shc;
    f->inB = (R - 1) * C * fb * shk;
}

/* The busiest channel's bytes over every row (A traffic) or column (B
 * traffic) of the partition: full buffers (last = false) or the last
 * messages with their headers (last = true). */
static double dpfs_load(const mctx *x, const double *D, const double *Dcol, bool rows, bool last,
                        double *amt, double *per_line) {
    int R = x->R, C = x->C, k = rows ? C : R, lines = rows ? R : C;
    double best = 0;
    dflow f;
    for (int l = 0; l < lines; l++) {
        for (int s = 0; s < k; s++) {
            int n = rows ? l * C + s : s * C + l;
            dpfs_flow(x, n, D, Dcol, &f);
            for (int d = 0; d < k; d++) {
                double v = rows ? f.outA[d] : f.outB[d];
                amt[s * k + d] = d == s ? 0
                                 : last ? x->wrec * rest(x, v) + (double)x->mc->net.header_bytes
                                        : x->wrec * (v - rest(x, v));
            }
        }
        double ld = line_load(k, amt);
        if (per_line) per_line[l] = ld;
        if (ld > best) best = ld;
    }
    return best;
}

static void model_dpfs(mctx *x) {
    int R = x->R, C = x->C, P = x->P;
    size_t Pz = (size_t)P;
    double *D = calloc(Pz, sizeof *D), *area = calloc(Pz, sizeof *area);
    double *rn = calloc(Pz, sizeof *rn), *T = calloc(Pz, sizeof *T), *tA = calloc(Pz, 8);
    double *dA = calloc(Pz, sizeof *dA), *tB = calloc(Pz, 8), *dB = calloc(Pz, 8);
    double *fin = calloc(Pz, sizeof *fin), *amt = calloc(1024 * 32, sizeof *amt);
    double Dcol[1024] = {0}, msgs = 0, bytes = 0;
    if (!D || !area || !rn || !T || !tA || !dA || !tB || !dB || !fin || !amt) goto out;
    tab_frags(x);
    region_sums(x);
    memcpy(D, x->reg, Pz * sizeof *D);
    /* routed fragments go in span order: a run a span */
    double spans = 0;
    for (size_t i = 0; i < x->st->ntris; i++) spans += x->st->tri[i].spans;
    set_rho(x, x->st->fragments ? spans / (double)x->st->fragments : 1);
    region_areas(x, area);
    for (int k = 0; k < P; k++) Dcol[k % C] += D[k];
    double F = (double)x->st->fragments, fb = x->fbar;
    double rowA[1024], colB[1024];
    dpfs_load(x, D, Dcol, true, false, amt, rowA);
    dpfs_load(x, D, Dcol, false, false, amt, colB);
    double lastA = channel_s(x, dpfs_load(x, D, Dcol, true, true, amt, NULL));
    double lastB = channel_s(x, dpfs_load(x, D, Dcol, false, true, amt, NULL));
    double mean_T = 0, inlA[1024], inlB[1024];
    dflow f;
    for (int n = 0; n < P; n++) {
        int c = n % C;
        dpfs_flow(x, n, D, Dcol, &f);
        double fn = x->frag[n];
        rn[n] = x->walk * (double)x->st->ntris + x->clear * area[n] + x->geo[n] +
                f.own * (x->test + x->write * x->wratio) + x->append * (fn - f.own) +
                (P > 1 ? x->ntri[n] * (x->poll + x->probe) : 0);
        /* while rendering: full buffers out and in, and everything they
         * carry merged or re-packed; the last messages come after */
        double fullout = 0, fullrec = 0, restout = 0;
        for (int j = 0; j < C; j++) fullout += floor(f.outA[j] / x->cap);
        for (int i = 0; i < R; i++) fullout += floor(f.outB[i] / x->cap);
        for (int j = 0; j < C; j++) restout += rest(x, f.outA[j]);
        for (int i = 0; i < R; i++) restout += rest(x, f.outB[i]);
        double perA = F > 0 ? fb * Dcol[c] / F : 0, perB = F > 0 ? C * fb * D[n] / F : 0;
        inlA[n] = rest(x, perA), inlB[n] = rest(x, perB);
        double fullin = (C - 1) * floor(perA / x->cap) + (R - 1) * floor(perB / x->cap);
        fullrec = x->cap * (fullout + fullin);
        double inrest = (C - 1) * inlA[n] + (R - 1) * inlB[n];
        double work = fullout * (x->handle + x->send_ov + x->msgwait) +
                      fullin * (x->handle + x->recv_ov) +
                      x->wrec * x->cap * (x->send_b * fullout + x->recv_b * fullin) +
                      x->cap * (x->encr * fullout + x->decr * fullin) + x->pack * f.repack +
                      x->merge * f.merged;
        /* the merges of what the last messages carry are in the tail */
        double tailmerge = x->merge * inrest;
        work -= tailmerge > work ? 0 : tailmerge;
        (void)fullrec;
        T[n] = sec(x, rn[n] + work);
        rn[n] = sec(x, rn[n]);
        /* a triangle larger than a buffer is drawn whole before any
         * send; then its loads all go, max_pending at a time, so the node
         * sends and does nothing else until the busiest channel of its
         * row (A) or column (B) has carried the full buffers: that part
         * lasts as long as the longer of the two */
        if (x->big[n] > x->cap) {
            double loads_big = floor(x->big[n] / x->cap);
            double burst_send = sec(x, loads_big * (send_cyc(x, x->cap) + x->msgwait));
            double link = channel_s(x, rowA[n / C] > colB[c] ? rowA[n / C] : colB[c]);
            double own = wire(x, x->wrec * x->cap * fullout, 0, 1); /* its injection */
            if (own > link) link = own;
            if (link > burst_send) T[n] += link - burst_send;
        }
        /* every node: its injection and ejection channels carry all it
         * sends and receives */
        double inj = wire(x, x->wrec * (x->cap * fullout + restout), 0, 1);
        double ej = wire(x, x->wrec * (x->cap * fullin + inrest), 0, 1);
        if (inj > T[n]) T[n] = inj;
        if (ej > T[n]) T[n] = ej;
        mean_T += T[n] / P;
        double sends = 0;
        for (int j = 0; j < C; j++)
            if (j != c) sends += send_cyc(x, rest(x, f.outA[j])) + x->msgwait;
        tA[n] = T[n] + sec(x, sends);
        msgs += fullout + (C - 1) + (R - 1);
        bytes += x->wrec * (fullout * x->cap + restout);
    }
    /* drain A: every row partner's last A message, the row's flush
     * traffic through its busiest channel; then flush B, drain B */
    for (int n = 0; n < P; n++) {
        int r = n / C;
        double last = mean_T + lastA, each = sec(x, recv_cyc(x, inlA[n]));
        for (int j = 0; j < C; j++) {
            int p = r * C + j;
            if (p == n) continue;
            double a = tA[p] + wire(x, inlA[n] * x->wrec, hops(x, p, n), 1);
            if (a > last) last = a;
        }
        double all = tA[n] + (C - 1) * each;
        dA[n] = (all > last + each ? all : last + each);
        dpfs_flow(x, n, D, Dcol, &f);
        double sends = 0;
        for (int i = 0; i < R; i++)
            if (i != r) sends += send_cyc(x, rest(x, f.outB[i])) + x->msgwait;
        tB[n] = dA[n] + sec(x, sends);
    }
    double mean_tA = 0, gs = 0, worst = 0;
    for (int n = 0; n < P; n++) mean_tA += dA[n] / P;
    for (int n = 0; n < P; n++) {
        int c = n % C;
        double last = mean_tA + lastB, each = sec(x, recv_cyc(x, inlB[n]));
        for (int i = 0; i < R; i++) {
            int p = i * C + c;
            if (p == n) continue;
            double a = tB[p] + wire(x, inlB[n] * x->wrec, hops(x, p, n), 1);
            if (a > last) last = a;
        }
        double all = tB[n] + (R - 1) * each;
        dB[n] = all > last + each ? all : last + each;
        if (dB[n] > worst) worst = dB[n];
    }
    /* gsync: fan-in to rank 0 and fan-out over a binary tree of ranks */
    if (P > 1) {
        int depth = 0;
        while ((2 << depth) <= P) depth++;
        gs = 2 * depth * (sec(x, 2 * x->gsync) + wire(x, 0, 2, 1));
    }
    for (int n = 0; n < P; n++) fin[n] = worst + gs;
    double *mark[6] = {rn, T, dA, dB, fin, fin};
    const char *names[5] = {"render: walk, clear region, draw, append, polls",
                            "full buffers sent, arrivals merged and re-packed", "flush A, drain A",
                            "flush B, drain B", "gsync"};
    const char *states[5] = {"render", "compose", "compose", "compose", "compose"};
    /* the critical node: the last to finish draining B */
    int crit = 0;
    for (int n = 1; n < P; n++)
        if (dB[n] > dB[crit]) crit = n;
    double prev = 0;
    for (int s = 0; s < 5; s++) {
        term(x, names[s], states[s], mark[s][crit] - prev);
        prev = mark[s][crit];
    }
    x->out->messages = msgs;
    x->out->bytes = bytes;
    x->out->mem_bytes = mem_base(x) + area[crit] * (double)x->mc->mem.frame_pixel_bytes +
                        x->rec * x->cap * ((C - 1) + (R - 1) + x->max_pending + 1);
out:
    free(D), free(area), free(rn), free(T), free(tA), free(dA), free(tB), free(dB);
    free(fin), free(amt);
}

/* The schemes the model knows: each registered name and its terms. */
static const struct {
    const char *name;
    model_fn fn;
} models[] = {
    {"dpf", model_dpf},       {"dpfl", model_dpf},      {"dpfs", model_dpfs},
    {"dpfsl", model_dpfs},    {"direct", model_direct}, {"bswap", model_bswap},
    {"radixk", model_radixk}, {"swap23", model_swap23}, {"hybrid", model_hybrid},
};

/* The model's function for a scheme, or NULL. */
static model_fn find_model(const char *name) {
    for (size_t i = 0; i < sizeof models / sizeof models[0]; i++)
        if (name && !strcmp(models[i].name, name)) return models[i].fn;
    return NULL;
}

/* See model.h. */
bool exp_model_known(const char *name) { return find_model(name) != NULL; }

/* Fill the prices of x from its machine. 0 or -1 with err. */
static int prices(mctx *x, char *err, size_t errlen) {
    machine_mcycles p[64];
    if (comp_cost_rows > 64) {
        snprintf(err, errlen, "the model prices at most 64 counted operations");
        return -1;
    }
    if (comp_costs_resolve(x->mc, p, err, errlen)) return -1;
    x->walk = price(p, "tris_walked"), x->fetch = price(p, "tris_in");
    x->vert = price(p, "verts_transformed"), x->clip = price(p, "tris_clipped");
    x->light = price(p, "light_apps"), x->spec = price(p, "light_spec_apps");
    x->setup = price(p, "tris_setup"), x->span = price(p, "spans");
    x->test = price(p, "pix_tested"), x->write = price(p, "pix_written");
    x->append = price(p, "pix_appended"), x->clear = price(p, "pix_cleared");
    x->scan = price(p, "pix_scanned"), x->pack = price(p, "pix_packed");
    x->merge = price(p, "pix_merged"), x->handle = price(p, "msgs_handled");
    x->poll = price(p, "polls");
    x->rle_er = price(p, "rle_runs_encoded"), x->rle_ep = price(p, "rle_pix_encoded");
    x->rle_dr = price(p, "rle_runs_decoded"), x->rle_dp = price(p, "rle_pix_decoded");
    x->tpack = price(p, "tris_sent");
    const machine_config *mc = x->mc;
    x->send_ov = mc->nx.send_overhead / 1000.0, x->send_b = mc->nx.send_byte / 1000.0;
    x->recv_ov = mc->nx.recv_overhead / 1000.0, x->recv_b = mc->nx.recv_byte / 1000.0;
    x->probe = mc->nx.probe / 1000.0, x->msgwait = mc->nx.msgwait / 1000.0;
    x->gsync = mc->nx.gsync_stage / 1000.0;
    x->rec = (double)mc->pix.record_bytes;
    x->rle_rb = (double)mc->pix.rle_run_bytes, x->rle_pb = (double)mc->pix.rle_pixel_bytes;
    x->tbytes = (double)mc->pix.screen_triangle_bytes;
    x->cyc = 1.0 / (double)mc->cpu.clock_hz;
    return 0;
}

/* See model.h. */
int exp_model_eval(const exp_mstats *st, const machine_config *mc, const char *scheme, int rows,
                   int cols, int deal, const comp_options *opt, exp_model *out, char *err,
                   size_t errlen) {
    memset(out, 0, sizeof *out);
    if (!comp_scheme_accepts(scheme, rows, cols, err, errlen)) return EXP_MODEL_ERROR;
    model_fn fn = find_model(scheme);
    if (!fn) {
        snprintf(err, errlen, "the model has no terms for scheme '%s'", scheme);
        return EXP_MODEL_UNKNOWN;
    }
    int box = opt && opt->hybrid_box > 0 ? opt->hybrid_box : COMP_DEFAULT_HYBRID_BOX;
    if (!strcmp(scheme, "hybrid") && box != st->hybrid_box) {
        snprintf(err, errlen,
                 "--hybrid-box %d: the model's serial pass splits the triangles at a screen box "
                 "of %d pixels",
                 box, st->hybrid_box);
        return EXP_MODEL_ERROR;
    }
    if (!strcmp(scheme, "radixk") && opt && opt->nk) {
        int64_t prod = 1;
        for (int i = 0; i < opt->nk && prod <= rows * cols; i++) prod *= opt->k[i];
        if (prod != rows * cols) {
            snprintf(err, errlen, "radixk: --k: the factors' product must be the %d nodes",
                     rows * cols);
            return EXP_MODEL_ERROR;
        }
    }
    if (rows * cols > 1024) {
        snprintf(err, errlen, "the model handles at most 1024 nodes, not %d", rows * cols);
        return EXP_MODEL_ERROR;
    }
    mctx x = {.st = st, .mc = mc, .R = rows, .C = cols, .P = rows * cols, .out = out, .opt = opt};
    x.W = st->width, x.H = st->height;
    x.cap = opt && opt->buffer_pixels > 0 ? opt->buffer_pixels : COMP_DEFAULT_BUFFER_PIXELS;
    x.max_pending = opt && opt->max_pending > 0 ? opt->max_pending : COMP_DEFAULT_MAX_PENDING;
    if (prices(&x, err, errlen)) return EXP_MODEL_ERROR;
    x.rle = opt && opt->rle;
    set_rho(&x, 0);
    if (comp_scheme_final_map(scheme, rows, cols, x.W, x.H, &x.map, err, errlen))
        return EXP_MODEL_ERROR;
    size_t P = (size_t)x.P;
    x.geo = calloc(P, sizeof *x.geo), x.frag = calloc(P, sizeof *x.frag);
    x.ntri = calloc(P, sizeof *x.ntri), x.reg = calloc(P, sizeof *x.reg);
    x.big = calloc(P, sizeof *x.big);
    x.inj = calloc(P, sizeof *x.inj), x.ej = calloc(P, sizeof *x.ej);
    x.fsmall = calloc(P, sizeof *x.fsmall);
    x.tab = calloc((size_t)st->max_depth + 1, sizeof *x.tab);
    int rc = EXP_MODEL_ERROR;
    if (!x.geo || !x.frag || !x.ntri || !x.reg || !x.tab || !x.big || !x.inj || !x.ej ||
        !x.fsmall) {
        snprintf(err, errlen, "out of memory for the model");
        goto done;
    }
    snprintf(out->scheme, sizeof out->scheme, "%s", scheme);
    out->procs = x.P, out->rows = rows, out->cols = cols;
    node_sums(&x, deal > 0 ? deal : SCENE_DEAL_DEFAULT);
    fn(&x);
    for (int i = 0; i < out->nterms; i++) {
        out->frame_s += out->term[i].seconds;
        if (!strcmp(out->term[i].state, "render")) out->render_s += out->term[i].seconds;
    }
    out->compose_s = out->frame_s - out->render_s;
    out->fits = out->mem_bytes <= (double)mc->mem.node_bytes;
    rc = 0;
done:
    rast_regions_free(&x.map);
    free(x.geo), free(x.frag), free(x.ntri), free(x.reg), free(x.tab), free(x.big);
    free(x.inj), free(x.ej), free(x.fsmall);
    return rc;
}
