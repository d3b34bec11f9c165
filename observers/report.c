/* report.c: one self-contained HTML page of a run (observers.h,
 * obs_report_write).
 *
 * The page needs no network: its style and script are inline, the
 * mosaic is a data: URI, and a Content-Security-Policy forbids fetching
 * anything. It embeds what the observers collected, as JSON: the run's
 * numbers (what `run --json` prints), every node's state slices and NX
 * waits in picoseconds, and the channels' loads. Its short script
 * (page_script below) draws the panels: the numbers as a table, the
 * breakdown of every node, a timeline that zooms (wheel) and pans (drag),
 * the mesh's link loads; the mosaic is an image. When it has drawn, it
 * sets data-status="drawn" on the body (or "error: " and every error or
 * blocked fetch it saw), and each panel's place, so that a test in a
 * headless browser can check it.
 */
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "io/infile.h"
#include "io/outfile.h"
#include "observers/trace_int.h"

/* The mosaic's PNG at most: a 4096-pixel-wide picture is far below. */
#define REPORT_MOSAIC_MAX_BYTES ((size_t)256 << 20)

/* The page's style. */
static const char page_style[] =
    "body{font:14px sans-serif;margin:16px;color:#222;background:#fff}"
    "h1{font-size:18px}h2{font-size:15px;margin:18px 0 6px}"
    "canvas{display:block;border:1px solid #ccc}"
    "table{border-collapse:collapse}td{padding:1px 10px 1px 0;font-family:monospace}"
    "p.hint{color:#666;margin:2px 0}img{max-width:100%;image-rendering:pixelated}";

/* The page's script: reads the two JSON blocks, draws the panels. */
static const char page_script[] =
    "'use strict';\n"
    "const problems = [];\n"
    "window.addEventListener('error', (e) => problems.push(e.message));\n"
    "document.addEventListener('securitypolicyviolation', (e) => problems.push('blocked ' + "
    "e.blockedURI));\n"
    "const consoleError = console.error;\n"
    "console.error = (...a) => { problems.push(a.join(' ')); consoleError(...a); };\n"
    "const run = JSON.parse(document.getElementById('run').textContent);\n"
    "const data = JSON.parse(document.getElementById('data').textContent);\n"
    "const P = data.rows * data.cols, frame = data.frame_ps;\n"
    "const stateColour = ['#1a9850', '#fdae61', '#d9d9d9'], waitColour = '#d73027';\n"
    "const row = Math.max(1, Math.min(12, Math.floor(600 / P)));\n"
    "function canvas(id, h) {\n"
    "  const c = document.getElementById(id);\n"
    "  c.width = 1100; c.height = h;\n"
    "  return c.getContext('2d');\n"
    "}\n"
    "function numbers() {\n"
    "  const t = document.getElementById('numbers');\n"
    "  for (const [k, v] of Object.entries(run)) {\n"
    "    if (k === 'wall_s' || k === 'host_peak_rss_mb') continue; /* host numbers: not here */\n"
    "    const tr = t.insertRow();\n"
    "    tr.insertCell().textContent = k;\n"
    "    tr.insertCell().textContent = String(v);\n"
    "  }\n"
    "}\n"
    "function breakdown() {\n"
    "  const g = canvas('breakdown', P * row + 20), w = 1000;\n"
    "  const sums = Array.from({length: P}, () => [0, 0, 0]);\n"
    "  for (const [n, t0, d, k] of data.states) sums[n][k] += d;\n"
    "  sums.forEach((s, n) => {\n"
    "    let x = 0;\n"
    "    s.forEach((d, k) => {\n"
    "      g.fillStyle = stateColour[k];\n"
    "      g.fillRect(x * w / frame, n * row, d * w / frame, row);\n"
    "      x += d;\n"
    "    });\n"
    "  });\n"
    "  g.fillStyle = '#222';\n"
    "  g.fillText('render, compose, idle of each node (row), over the frame of ' +\n"
    "             (frame / 1e9).toFixed(3) + ' ms', 4, P * row + 14);\n"
    "}\n"
    "let view = [0, frame];\n"
    "function timeline() {\n"
    "  const g = canvas('timeline', P * row + 24), w = 1100, span = view[1] - view[0];\n"
    "  g.clearRect(0, 0, w, P * row + 24);\n"
    "  const x = (t) => (t - view[0]) * w / span;\n"
    "  const slice = (list, colour) => {\n"
    "    for (const [n, t0, d, k] of list) {\n"
    "      if (t0 + d < view[0] || t0 > view[1]) continue;\n"
    "      g.fillStyle = colour || stateColour[k];\n"
    "      g.fillRect(x(t0), n * row, Math.max(1, d * w / span), row);\n"
    "    }\n"
    "  };\n"
    "  slice(data.states);\n"
    "  slice(data.waits, waitColour);\n"
    "  g.fillStyle = '#222';\n"
    "  g.fillText((view[0] / 1e9).toFixed(4) + ' ms', 2, P * row + 16);\n"
    "  g.fillText((view[1] / 1e9).toFixed(4) + ' ms', w - 90, P * row + 16);\n"
    "}\n"
    "function zoomable() {\n"
    "  const c = document.getElementById('timeline');\n"
    "  const at = (e) => view[0] + (view[1] - view[0]) * e.offsetX / c.width;\n"
    "  c.addEventListener('wheel', (e) => {\n"
    "    e.preventDefault();\n"
    "    const t = at(e), f = e.deltaY < 0 ? 0.8 : 1.25;\n"
    "    view = [t - (t - view[0]) * f, t + (view[1] - t) * f];\n"
    "    if (view[1] - view[0] > frame) view = [0, frame];\n"
    "    timeline();\n"
    "  });\n"
    "  let from = null;\n"
    "  c.addEventListener('mousedown', (e) => { from = e.offsetX; });\n"
    "  c.addEventListener('mouseup', () => { from = null; });\n"
    "  c.addEventListener('mousemove', (e) => {\n"
    "    if (from === null) return;\n"
    "    const dt = (from - e.offsetX) * (view[1] - view[0]) / c.width;\n"
    "    view = [view[0] + dt, view[1] + dt];\n"
    "    from = e.offsetX;\n"
    "    timeline();\n"
    "  });\n"
    "  c.addEventListener('dblclick', () => { view = [0, frame]; timeline(); });\n"
    "}\n"
    "/* the link map's scale: #313695 (no bytes) to #a50026 (the most) */\n"
    "function heatColour(h) {\n"
    "  const mix = (a, b) => Math.round(a + (b - a) * h);\n"
    "  return `rgb(${mix(49, 165)},${mix(54, 0)},${mix(149, 38)})`;\n"
    "}\n"
    "function links() {\n"
    "  const cell = Math.max(8, Math.min(60, Math.floor(1000 / data.cols)));\n"
    "  const g = canvas('links', data.rows * cell + 24);\n"
    "  const most = Math.max(1, ...data.links.map((l) => l[2]));\n"
    "  const at = (n) => [(n % data.cols + 0.5) * cell, (Math.floor(n / data.cols) + 0.5) * "
    "cell];\n"
    "  for (let n = 0; n < P; n++) {\n"
    "    const [x, y] = at(n);\n"
    "    g.fillStyle = '#808080';\n"
    "    g.fillRect(x - cell / 8, y - cell / 8, cell / 4, cell / 4);\n"
    "  }\n"
    "  for (const [a, b, bytes] of data.links) {\n"
    "    const [x0, y0] = at(a), [x1, y1] = at(b), dx = x1 - x0, dy = y1 - y0;\n"
    "    g.strokeStyle = heatColour(bytes / most);\n"
    "    g.lineWidth = Math.max(1, cell / 12);\n"
    "    g.beginPath();\n"
    "    g.moveTo(x0 + dx * 0.25 + dy * 0.1, y0 + dy * 0.25 - dx * 0.1);\n"
    "    g.lineTo(x0 + dx * 0.75 + dy * 0.1, y0 + dy * 0.75 - dx * 0.1);\n"
    "    g.stroke();\n"
    "  }\n"
    "  g.fillStyle = '#222';\n"
    "  g.fillText('wire bytes a channel, blue to red: 0 to ' + most, 4, data.rows * cell + 16);\n"
    "}\n"
    "numbers(); breakdown(); timeline(); zoomable(); links();\n"
    "const place = (id) => {\n"
    "  const r = document.getElementById(id).getBoundingClientRect();\n"
    "  return [r.left + scrollX, r.top + scrollY, r.width, r.height].map(Math.round).join(',');\n"
    "};\n"
    "for (const id of ['numbers', 'breakdown', 'timeline', 'links', 'mosaic'])\n"
    "  document.body.dataset[id] = place(id);\n"
    "setTimeout(() => {\n"
    "  document.body.dataset.status = problems.length ? 'error: ' + problems.join('; ') : "
    "'drawn';\n"
    "}, 0);\n";

/* Text for HTML: &, <, >, " and ' as entities. */
static void put_html(FILE *f, const char *s) {
    for (; *s; s++) switch (*s) {
        case '&': fputs("&amp;", f); break;
        case '<': fputs("&lt;", f); break;
        case '>': fputs("&gt;", f); break;
        case '"': fputs("&quot;", f); break;
        case '\'': fputs("&#39;", f); break;
        default: fputc(*s, f);
        }
}

/* JSON text for a <script> block: a '<' (only ever inside its strings)
 * written \u003c, so that no name can end the block. */
static void put_json_block(FILE *f, const char *json) {
    for (; *json; json++)
        if (*json == '<') fputs("\\u003c", f);
        else if (*json != '\n') fputc(*json, f); /* one line: the block is easy to find */
}

/* The base64 of n bytes (RFC 4648). */
static void put_base64(FILE *f, const unsigned char *b, size_t n) {
    static const char digits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    for (size_t i = 0; i < n; i += 3) {
        unsigned v = (unsigned)b[i] << 16 | (i + 1 < n ? (unsigned)b[i + 1] << 8 : 0) |
                     (i + 2 < n ? b[i + 2] : 0);
        fputc(digits[v >> 18 & 63], f);
        fputc(digits[v >> 12 & 63], f);
        fputc(i + 1 < n ? digits[v >> 6 & 63] : '=', f);
        fputc(i + 2 < n ? digits[v & 63] : '=', f);
    }
}

/* The mosaic's PNG bytes, drawn into a temporary file and read back
 * (*png malloc'ed). 0, or -1 with err. */
static int mosaic_png(const comp_config *cfg, const rast_frame *img, int width, unsigned char **png,
                      size_t *len, char *err, size_t errlen) {
    const char *dir = getenv("TMPDIR");
    char tmp[4096];
    snprintf(tmp, sizeof tmp, "%s/deltasim-report-XXXXXX.png", dir && *dir ? dir : "/tmp");
    int fd = mkstemps(tmp, 4);
    if (fd < 0) return snprintf(err, errlen, "%s: cannot make a temporary", tmp), -1;
    close(fd);
    rast_ctx *ctx = rast_prepare(cfg->s, img->width, img->height, err, errlen);
    int rc = !ctx || obs_mosaic_write(cfg->s, ctx, cfg->rows, cfg->cols, cfg->deal, img, width, tmp,
                                      err, errlen);
    rast_ctx_free(ctx);
    if (!rc)
        rc = io_read_file(tmp, "a mosaic", REPORT_MOSAIC_MAX_BYTES, false, (char **)png, len, err,
                          errlen);
    unlink(tmp);
    return rc ? -1 : 0;
}

/* The data block: frame, mesh, state slices [node, t0, dur, kind 0-2],
 * waits [node, t0, dur], channels. */
static void put_data(FILE *f, obs_trace *t, const obs_links *l, const comp_result *res) {
    uint32_t render = obs_trace_intern(t, "render"), compose = obs_trace_intern(t, "compose");
    fprintf(f, "{\"frame_ps\":%" PRId64 ",\"rows\":%d,\"cols\":%d,\"states\":[", res->frame_ps,
            t->rows, t->cols);
    const trec_list *st = &t->cat[C_STATE], *calls = &t->cat[C_CALL];
    for (size_t i = 0; i < st->n; i++) {
        const trec *r = &st->v[i];
        int k = r->str == render ? 0 : r->str == compose ? 1 : 2;
        fprintf(f, "%s[%d,%" PRId64 ",%" PRId64 ",%d]", i ? "," : "", r->node, r->t, r->dur, k);
    }
    fputs("],\"waits\":[", f);
    for (size_t i = 0; i < calls->n; i++)
        fprintf(f, "%s[%d,%" PRId64 ",%" PRId64 "]", i ? "," : "", calls->v[i].node, calls->v[i].t,
                calls->v[i].dur);
    fputs("],\"links\":", f);
    obs_links_json(l, f);
    fputs("}", f);
}

/* See observers.h. */
int obs_report_write(obs_trace *t, const obs_links *l, const comp_config *cfg,
                     const comp_result *res, const rast_frame *img, const char *label,
                     int mosaic_width, const char *path, char *err, size_t errlen) {
    obs_trace_finish(t, res);
    if (t->oom) return snprintf(err, errlen, "%s: out of memory collecting the run", path), -1;
    unsigned char *png = NULL;
    size_t png_len = 0;
    if (mosaic_png(cfg, img, mosaic_width, &png, &png_len, err, errlen)) return -1;
    char *numbers = NULL;
    size_t numbers_len = 0;
    FILE *mem = open_memstream(&numbers, &numbers_len);
    if (!mem) {
        free(png);
        return snprintf(err, errlen, "%s: out of memory", path), -1;
    }
    obs_result_json(mem, cfg->s, cfg->mc, cfg->scheme, res, img, 0, 0);
    fclose(mem);
    io_out out;
    if (io_out_open(&out, path, err, errlen)) {
        free(png);
        free(numbers);
        return -1;
    }
    FILE *f = out.f;
    fputs("<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
          "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; "
          "img-src data:; style-src 'unsafe-inline'; script-src 'unsafe-inline'\">\n<title>",
          f);
    put_html(f, label);
    fprintf(f, "</title>\n<style>%s</style></head>\n<body data-status=\"loading\">\n<h1>",
            page_style);
    put_html(f, label);
    fputs("</h1>\n<h2>Numbers of the run</h2><table id=\"numbers\"></table>\n"
          "<h2>Every node's frame</h2><canvas id=\"breakdown\"></canvas>\n"
          "<h2>Timeline</h2><p class=\"hint\">render green, compose orange, waiting in NX red, "
          "idle grey; wheel: zoom, drag: pan, double click: the whole frame</p>"
          "<canvas id=\"timeline\"></canvas>\n"
          "<h2>Link loads</h2><canvas id=\"links\"></canvas>\n"
          "<h2>Mosaic: every node's own sub-image, and the composited frame</h2>"
          "<img id=\"mosaic\" alt=\"mosaic\" src=\"data:image/png;base64,",
          f);
    put_base64(f, png, png_len);
    fputs("\">\n<script type=\"application/json\" id=\"run\">", f);
    put_json_block(f, numbers);
    fputs("</script>\n<script type=\"application/json\" id=\"data\">", f);
    put_data(f, t, l, res);
    fprintf(f, "</script>\n<script>\n%s</script>\n</body></html>\n", page_script);
    free(png);
    free(numbers);
    return io_out_commit(&out, err, errlen);
}
