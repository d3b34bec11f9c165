/* cmd_scene.c: `deltasim scene SCENE`: a scene's statistics, and its NFF. */
#include <stdio.h>

#include "cli/cli.h"
#include "experiments/experiments.h"
#include "scenes/nff.h"

/* Run `deltasim scene`; exit status per cli.h. */
int cmd_scene(int argc, char **argv) {
    scene_options so = {.ground = -1};
    bool json = false;
    const char *nff_out = NULL;
    const cli_opt own[] = {
        {"--json", NULL, "one JSON object instead of text", CLI_FLAG, &json, 0, 0},
        {"--nff-out", "F", "write the scene as NFF (every triangle a pp 3 record)", CLI_TEXT,
         &nff_out, 0, 0},
        CLI_END};
    const cli_opt scene_opts[] = {CLI_SCENE_OPTS(&so), CLI_END};
    const cli_group groups[] = {{"scene", own}, {"scene shape", scene_opts}, {NULL, NULL}};
    const cli_spec spec = {
        "scene", "SCENE", &so.source,
        "a scene's statistics (SCENE: teapot, tree, tetra, mount, balls, gears or an .nff file)",
        groups};
    int p = cli_parse(&spec, argc, argv);
    if (p) return p > 0 ? CLI_OK : CLI_USAGE;
    if (!so.source) return cli_usage_error(&spec, "expected a SCENE");
    scene s;
    if (cli_scene_load(&so, &s)) return CLI_USAGE;
    char err[4400];
    int rc = CLI_OK;
    if (nff_out && scene_nff_write_file(&s, nff_out, err, sizeof err)) {
        cli_error("%s", err);
        rc = CLI_INTERNAL;
    } else if (json) {
        exp_scene_print_json(stdout, &s, scene_deal_granularity(&so));
    } else {
        exp_scene_print_text(stdout, &s, scene_deal_granularity(&so));
    }
    scene_free(&s);
    return rc;
}
