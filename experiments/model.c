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
    double rec; /* bytes a pixel record */
    rast_regions map;
    double *geo, *frag, *ntri; /* per node: geometry cycles, fragments, triangles */
    double *big;               /* per node: the fragments of its largest triangle */
    double fbar;               /* mean fragments a node                          */
    double wratio;             /* pixels written / tested on one node            */
    double *tab;               /* max_depth + 1 entries, scratch                 */
    double *inj, *ej;          /* per node: when its injection / ejection channel is free */
    int deal;
    double *fsmall;    /* per node: fragments of its triangles that are not big */
    double fbar_small; /* their mean                                           */
    bool small;        /* tab is read at the depth without big fragments       */
    double *reg;       /* P entries, scratch                             */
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

/* Seconds a message of `bytes` payload takes on the wire across h hops
 * when `load` messages share its busiest channel (net.h: the header pays
 * router_delay a hop, the body streams at the path's bottleneck, worms of
 * packet_bytes each carry header_bytes). */
static double wire(const mctx *x, double bytes, int h, double load) {
    const machine_config *mc = x->mc;
    double worms = mc->net.packet_bytes ? ceil(bytes / (double)mc->net.packet_bytes) : 1;
    if (worms < 1) worms = 1;
    double bw = (double)mc->net.channel_bandwidth;
    if ((double)mc->net.injection_bandwidth < bw) bw = (double)mc->net.injection_bandwidth;
    if ((double)mc->net.ejection_bandwidth < bw) bw = (double)mc->net.ejection_bandwidth;
    double w = bytes + worms * (double)mc->net.header_bytes;
    return (double)h * (double)mc->net.router_delay_ps * 1e-12 + (load < 1 ? 1 : load) * w / bw;
}

/* Cycles of sending n records (the loop's handling and NX's software). */
static double send_cyc(const mctx *x, double n) {
    return x->handle + x->send_ov + x->send_b * n * x->rec;
}

/* Cycles of receiving n records and merging them. */
static double recv_cyc(const mctx *x, double n) {
    return x->handle + x->recv_ov + x->recv_b * n * x->rec + x->merge * n;
}

/* The depth tab is read at for pixel p: without its big triangle's
 * fragment when the table is of actives (tab_active). */
static inline uint32_t depth_at(const mctx *x, size_t p) {
    return x->st->depth[p] - (x->small && x->st->big[p] ? 1 : 0);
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
    double hb = (double)x->mc->net.header_bytes, bw = (double)x->mc->net.channel_bandwidth;
    memset(ch, 0, (size_t)x->P * 4 * sizeof *ch);
    for (int n = 0; n < x->P; n++) route(x, n, dst[n], out[n] * x->rec + hb, ch, true);
    for (int n = 0; n < x->P; n++) {
        double sd = t[n] + sec(x, (pre ? pre[n] : 0) + send_cyc(x, out[n]));
        double w = wire(x, out[n] * x->rec, hops(x, n, dst[n]), 1);
        double shared = route(x, n, dst[n], 0, ch, false) / bw;
        /* the sender's injection and the receiver's ejection channel take
         * one worm at a time, also across stages: a message streams after
         * the last one that used either */
        double stream = wire(x, out[n] * x->rec, 0, 1);
        double start = sd > x->inj[n] ? sd : x->inj[n], a = start + (w > shared ? w : shared);
        if (x->ej[dst[n]] + stream > a) a = x->ej[dst[n]] + stream;
        x->ej[dst[n]] = x->inj[n] = a;
        arr[dst[n]] = a;
        in[dst[n]] = out[n];
        t[n] = sd; /* for now: its send done */
    }
    for (int n = 0; n < x->P; n++) {
        double got = (arr[n] > t[n] ? arr[n] : t[n]) + sec(x, recv_cyc(x, in[n]));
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
static double channel_s(const mctx *x, double bytes) {
    return bytes / (double)x->mc->net.channel_bandwidth;
}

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

/* DPF and DPFL (the map tells them apart). */
static void model_dpf(mctx *x) {
    int R = x->R, C = x->C, P = x->P;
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
    big_sums(x, 1, b1);
    memcpy(a1, x->reg, Pz * sizeof *a1);
    tab_active(x, C);
    region_sums(x);
    big_sums(x, C, bR);
    memcpy(ag, x->reg, Pz * sizeof *ag);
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
    }
    memcpy(m0, t, Pz * sizeof *t);
    /* phase 1, stage j: column c sends to (c + j) mod C of its row */
    double sent = 0; /* records, all stages */
    for (int j = 1; j < C; j++) {
        for (int n = 0; n < P; n++) {
            int to = (n % C + j) % C;
            dst[n] = n - n % C + to;
            out[n] = node_act(x, n, col1[to], colarea[to]) + s1[(size_t)n * C + to];
        }
        stage(x, t, dst, out, NULL, arr, in, ch);
        for (int n = 0; n < P; n++) sent += out[n];
    }
    memcpy(m1, t, Pz * sizeof *t);
    /* the merged strip scanned and packed by final row, then phase 2 */
    for (int n = 0; n < P; n++) {
        double pk = 0;
        for (int i = 0; i < R; i++) {
            int k = i * C + n % C;
            if (k != n) pk += ag[k] + bR[(size_t)(n / C) * P + k];
        }
        t[n] += sec(x, x->scan * colarea[n % C] + x->pack * pk);
        m2[n] = t[n];
    }
    for (int j = 1; j < R; j++) {
        for (int n = 0; n < P; n++) {
            int to = (n / C + j) % R;
            dst[n] = to * C + n % C;
            out[n] = ag[dst[n]] + bR[(size_t)(n / C) * P + dst[n]];
        }
        stage(x, t, dst, out, NULL, arr, in, ch);
        for (int n = 0; n < P; n++) sent += out[n];
    }
    double *mark[4] = {m0, m1, m2, t};
    const char *names[4] = {"render, scan, pack", "phase 1: exchanges along the row",
                            "scan strip, pack", "phase 2: exchanges along the column"};
    const char *states[4] = {"render", "compose", "render", "compose"};
    terms_of(x, mark, 4, names, states);
    x->out->messages = (double)P * ((C - 1) + (R - 1));
    x->out->bytes = x->rec * sent;
    x->out->mem_bytes = mem_base(x) + WH * (double)x->mc->mem.frame_pixel_bytes +
                        x->rec * (packed_max + (C - 1) * A1 / C);
out:
    free(a1), free(ag), free(area), free(t), free(m0), free(m1), free(m2);
    free(out), free(pre), free(arr), free(in), free(dst), free(ch), free(b1), free(bR), free(s1);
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
            double b = scale[s] * a[d] * x->rec;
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
        sd[n] = t[n] + sec(x, (P - 1) * send_cyc(x, 0) + x->send_b * x->rec * packed);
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
                route(x, n, d, scale[n] * x->reg[d] * x->rec + hb, ch, true);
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
            double pace = sd[s] - t[s], inj = wire(x, x->rec * out_all[s], 0, 1);
            if (inj > pace) pace = inj;
            double a = t[s] + pace * j / (P - 1) +
                       wire(x, scale[s] * x->reg[n] * x->rec, hops(x, s, n), 1);
            if (a > last) last = a;
        }
        if (net > last) last = net;
        double each = sec(x, recv_cyc(x, x->reg[n]) + x->msgwait);
        double all = sd[n] + (P - 1) * each, tail = last + each;
        fin[n] = all > tail ? all : tail;
        /* and its own sends have all left (its msgwaits) */
        double gone = t[n] + wire(x, x->rec * out_all[n], 0, 1);
        if (gone > fin[n]) fin[n] = gone;
    }
    double *mark[3] = {t, sd, fin};
    const char *names[3] = {"render, scan, pack", "P - 1 sends", "P - 1 receives, merges"};
    const char *states[3] = {"render", "compose", "compose"};
    terms_of(x, mark, 3, names, states);
    x->out->messages = (double)P * (P - 1);
    x->out->bytes = x->rec * packed_all;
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

/* ---- binary swap: full frame, log2 P rounds of halving -------------- */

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

static void model_bswap(mctx *x) {
    int P = x->P, L = 0;
    while ((1 << L) < P) L++;
    double WH = (double)x->W * x->H;
    size_t Pz = (size_t)P;
    double *t = calloc(Pz, sizeof *t), *m0 = calloc(Pz, sizeof *m0);
    double *out = calloc(Pz, sizeof *out), *pre = calloc(Pz, sizeof *pre);
    double *arr = calloc(Pz, sizeof *arr), *in = calloc(Pz, sizeof *in);
    double *glo = calloc(Pz, sizeof *glo), *ghi = calloc(Pz, sizeof *ghi);
    double *slo = calloc(Pz, sizeof *slo), *shi = calloc(Pz, sizeof *shi);
    int *dst = calloc(Pz, sizeof *dst);
    brect *cur = calloc(Pz, sizeof *cur);
    double *ch = calloc(4 * Pz, sizeof *ch), *bigout = calloc(Pz, sizeof *bigout);
    /* the pixels of big triangles, and the rectangle of the round each is in */
    size_t nbig = 0, npix = (size_t)x->W * x->H;
    for (size_t p = 0; p < npix; p++) nbig += x->st->big[p] != 0;
    size_t *bpix = calloc(nbig ? nbig : 1, sizeof *bpix);
    int *brec = calloc(nbig ? nbig : 1, sizeof *brec),
        *bnode = calloc(nbig ? nbig : 1, sizeof *bnode);
    brect *blo = calloc(Pz, sizeof *blo), *bhi = calloc(Pz, sizeof *bhi);
    if (!t || !m0 || !out || !pre || !arr || !in || !glo || !ghi || !slo || !shi || !dst || !cur ||
        !ch || !bigout || !bpix || !brec || !blo || !bhi || !bnode)
        goto out;
    nbig = 0;
    for (size_t p = 0; p < npix; p++)
        if (x->st->big[p]) bnode[nbig] = node_of(x, x->st->big[p] - 1), bpix[nbig++] = p;
    for (int n = 0; n < P; n++) t[n] = m0[n] = sec(x, full_render(x, n));
    cur[0] = (brect){0, 0, x->W, x->H};
    double bytes = 0, big = 0;
    for (int k = 0; k < L; k++) {
        /* the 2^k rectangles of round k (by the low k bits of the rank),
         * each held by nodes that merged 2^k nodes' pixels */
        tab_active(x, 1 << k);
        int nr = 1 << k;
        for (int i = nr - 1; i >= 0; i--) {
            brect r = cur[i], lo = r, hi = r;
            if (r.x1 - r.x0 >= r.y1 - r.y0) lo.x1 = hi.x0 = r.x0 + (r.x1 - r.x0) / 2;
            else lo.y1 = hi.y0 = r.y0 + (r.y1 - r.y0) / 2;
            glo[i] = rect_sum(x, lo), ghi[i] = rect_sum(x, hi);
            slo[i] = glo[i] > 0 ? rect_in_box(x, lo) : 0;
            shi[i] = ghi[i] > 0 ? rect_in_box(x, hi) : 0;
            cur[i] = blo[i] = lo;
            cur[i + nr] = bhi[i] = hi;
        }
        /* a big triangle's pixel is held for sure by the one node of its
         * node's group (the ranks that share its bits k and up) whose low
         * bits name the pixel's rectangle; it gives it away when the pixel
         * is in the half it does not keep */
        memset(bigout, 0, Pz * sizeof *bigout);
        for (size_t q = 0; q < nbig; q++) {
            size_t p = bpix[q];
            int i = brec[q], px = (int)(p % (size_t)x->W), py = (int)(p / (size_t)x->W);
            bool in_hi = px >= bhi[i].x0 && px < bhi[i].x1 && py >= bhi[i].y0 && py < bhi[i].y1;
            int b = bnode[q], h = ((b >> k) << k) | i;
            if (((h >> k) & 1) != in_hi) bigout[h] += 1 - x->tab[depth_at(x, p)];
            brec[q] = i + (in_hi ? nr : 0);
        }
        for (int n = 0; n < P; n++) {
            int i = n & (nr - 1);
            bool upper = (n >> k) & 1; /* keeps hi, gives lo */
            dst[n] = n ^ (1 << k);
            out[n] = upper ? glo[i] : ghi[i];
            /* round 0: the node's own pixels, which grow with its fragments */
            if (k == 0) out[n] = node_act(x, n, out[n], WH / 2);
            out[n] += bigout[n];
            if (k == 0 && out[n] > big) big = out[n];
            double box = upper ? rect_in_box(x, blo[i]) : rect_in_box(x, bhi[i]);
            pre[n] = x->scan * (out[n] > 0 ? box : 0) + x->pack * out[n];
        }
        stage(x, t, dst, out, pre, arr, in, ch);
        for (int n = 0; n < P; n++) bytes += out[n] * x->rec;
    }
    double *mark[2] = {m0, t};
    const char *names[2] = {"render", "swap rounds (scan, pack, exchange, merge)"};
    const char *states[2] = {"render", "compose"};
    terms_of(x, mark, 2, names, states);
    x->out->messages = (double)P * L;
    x->out->bytes = bytes;
    /* the first round's buffer to give and the one received */
    x->out->mem_bytes = mem_base(x) + WH * (double)x->mc->mem.frame_pixel_bytes + 2 * x->rec * big;
out:
    free(t), free(m0), free(out), free(pre), free(arr), free(in);
    free(glo), free(ghi), free(slo), free(shi), free(dst), free(cur), free(ch);
    free(bigout), free(bpix), free(brec), free(blo), free(bhi), free(bnode);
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
                                 : last ? x->rec * rest(x, v) + (double)x->mc->net.header_bytes
                                        : x->rec * (v - rest(x, v));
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
                      x->rec * x->cap * (x->send_b * fullout + x->recv_b * fullin) +
                      x->pack * f.repack + x->merge * f.merged;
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
            double own = wire(x, x->rec * x->cap * fullout, 0, 1); /* its injection */
            if (own > link) link = own;
            if (link > burst_send) T[n] += link - burst_send;
        }
        /* every node: its injection and ejection channels carry all it
         * sends and receives */
        double inj = wire(x, x->rec * (x->cap * fullout + restout), 0, 1);
        double ej = wire(x, x->rec * (x->cap * fullin + inrest), 0, 1);
        if (inj > T[n]) T[n] = inj;
        if (ej > T[n]) T[n] = ej;
        mean_T += T[n] / P;
        double sends = 0;
        for (int j = 0; j < C; j++)
            if (j != c) sends += send_cyc(x, rest(x, f.outA[j])) + x->msgwait;
        tA[n] = T[n] + sec(x, sends);
        msgs += fullout + (C - 1) + (R - 1);
        bytes += x->rec * (fullout * x->cap + restout);
    }
    /* drain A: every row partner's last A message, the row's flush
     * traffic through its busiest channel; then flush B, drain B */
    for (int n = 0; n < P; n++) {
        int r = n / C;
        double last = mean_T + lastA, each = sec(x, recv_cyc(x, inlA[n]));
        for (int j = 0; j < C; j++) {
            int p = r * C + j;
            if (p == n) continue;
            double a = tA[p] + wire(x, inlA[n] * x->rec, hops(x, p, n), 1);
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
            double a = tB[p] + wire(x, inlB[n] * x->rec, hops(x, p, n), 1);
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
    {"dpf", model_dpf},    {"dpfl", model_dpf},      {"dpfs", model_dpfs},
    {"dpfsl", model_dpfs}, {"direct", model_direct}, {"bswap", model_bswap},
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
    const machine_config *mc = x->mc;
    x->send_ov = mc->nx.send_overhead / 1000.0, x->send_b = mc->nx.send_byte / 1000.0;
    x->recv_ov = mc->nx.recv_overhead / 1000.0, x->recv_b = mc->nx.recv_byte / 1000.0;
    x->probe = mc->nx.probe / 1000.0, x->msgwait = mc->nx.msgwait / 1000.0;
    x->gsync = mc->nx.gsync_stage / 1000.0;
    x->rec = (double)mc->pix.record_bytes;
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
    if (rows * cols > 1024) {
        snprintf(err, errlen, "the model handles at most 1024 nodes, not %d", rows * cols);
        return EXP_MODEL_ERROR;
    }
    mctx x = {.st = st, .mc = mc, .R = rows, .C = cols, .P = rows * cols, .out = out};
    x.W = st->width, x.H = st->height;
    x.cap = opt && opt->buffer_pixels > 0 ? opt->buffer_pixels : COMP_DEFAULT_BUFFER_PIXELS;
    x.max_pending = opt && opt->max_pending > 0 ? opt->max_pending : COMP_DEFAULT_MAX_PENDING;
    if (prices(&x, err, errlen)) return EXP_MODEL_ERROR;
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
