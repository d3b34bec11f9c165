/* scene.h: the scene every other layer draws, as SPD describes it.
 *
 * A scene is a flat list of triangles (per-vertex positions and normals, one
 * material each), the materials, the NFF view, the lights, the background
 * and the resolution. Generators (teapot, tree) and the NFF reader all fill
 * this one type; the renderer and the composition schemes only read it.
 * The index of a triangle in `tris` is its global identity: the renderer
 * breaks Z ties by it, so it must not depend on how triangles are dealt.
 */
#ifndef SCENE_H
#define SCENE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

/* Bytes one triangle takes in the paper's data set (Table 1: 159,600
 * teapot triangles = 7.3 MB): the `bytes` statistic of a scene. What a
 * simulated node holds per triangle is the machine file's
 * [memory] triangle_bytes. */
#define SCENE_TRIANGLE_BYTES 48

typedef struct scene_material {
    float color[3];      /* f r g b                                  */
    float kd, ks;        /* diffuse and specular coefficients        */
    float shine;         /* Phong exponent                           */
    float transmittance; /* T: NFF says T > 0 means two-sided        */
    float ior;           /* index of refraction (kept for NFF output) */
    bool two_sided;      /* draw and light both sides                */
} scene_material;

typedef struct scene_tri {
    float p[3][3];     /* vertex positions, in SPD's vertex order  */
    float n[3][3];     /* vertex normals (unit length)             */
    uint32_t material; /* index into scene.mats                    */
} scene_tri;

typedef struct scene_light {
    float pos[3];
    float color[3]; /* 1 1 1 when the NFF gives none            */
} scene_light;

typedef struct scene_view {
    float from[3], at[3], up[3];
    float angle_deg;   /* full vertical field of view              */
    float hither;      /* near plane distance                      */
    int width, height; /* resolution in pixels                     */
} scene_view;

/* Most lights a scene holds (the renderer lights each vertex by each). */
#define SCENE_MAX_LIGHTS 64

typedef struct scene {
    char name[64]; /* "teapot", "tree" or the file's base name */
    scene_tri *tris;
    size_t ntris;
    size_t nobject_tris; /* triangles of the object itself, without
                            the checkerboard / ground extras       */
    scene_material *mats;
    size_t nmats;
    scene_light *lights;
    size_t nlights;
    float background[3];
    scene_view view;
} scene;

/* What selects and shapes a scene: the same options on every command. */
typedef struct scene_options {
    const char *source; /* "teapot", "tree", "tetra" or an .nff file     */
    int size;           /* --size N; 0 = the paper's size (50, 10)      */
    bool board;         /* --board: the teapot's checkerboard           */
    int ground;         /* --ground on|off: 1, 0; -1 = the default      */
    bool two_sided;     /* --two-sided: every material two-sided        */
    int deal;           /* --deal G; 0 = the reproduction's default     */
} scene_options;

/* Build or load the scene `o` selects (generator or NFF file) and apply
 * the options (sizes, extras, sidedness). Returns 0, or -1 with a message
 * in err: "FILE:LINE: what was expected" for a bad file, a plain sentence
 * for a bad option. On failure nothing stays allocated. */
int scene_load(const scene_options *o, scene *s, char *err, size_t errlen);
void scene_free(scene *s);

/* The paper's even static distribution: runs of g triangles dealt
 * round-robin to P nodes (triangle t goes to node (t / g) mod P). Writes
 * the global indices of node's triangles, in increasing order, to out
 * (which may be NULL to only count) and returns how many there are. */
size_t scene_deal(size_t ntris, int procs, int g, int node, uint32_t *out);

/* The k-th of node's triangles in scene_deal's order (k below its
 * count), computed rather than looked up: run k / g of the node, position
 * k mod g in it. */
static inline size_t scene_deal_nth(int procs, int g, int node, size_t k) {
    size_t run = k / (size_t)g;
    return (run * (size_t)procs + (size_t)node) * (size_t)g + k % (size_t)g;
}

/* Sizes, defaults and limits (docs/scenes.md). The generator bounds keep
 * the triangle list under a few hundred MB; they are checked before
 * anything is allocated. */
#define SCENE_TEAPOT_DEFAULT_SIZE 50  /* 159,600 triangles: Table 1      */
#define SCENE_TEAPOT_MAX_SIZE     256 /* 4,192,256 triangles             */
#define SCENE_TREE_DEFAULT_SIZE   10  /* 425,776 triangles: Table 1      */
#define SCENE_TREE_MAX_SIZE       14  /* 6,815,536 triangles             */
#define SCENE_TETRA_DEFAULT_SIZE                                                                   \
    9                                      /* 262,144 triangles: the published                     \
                                              512-node Delta figure's scene  */
#define SCENE_TETRA_MAX_SIZE    10         /* 1,048,576 triangles             */
#define SCENE_NFF_MAX_TRIANGLES (1u << 24) /* an NFF file, after tessellation */
#define SCENE_MAX_RESOLUTION    16384      /* pixels per side                 */
#define SCENE_DEAL_DEFAULT      1          /* dealing granularity g           */

/* Triangles of the generated objects alone (no checkerboard, no ground):
 * 64 n^2 - 8 n for the teapot, 208 (2^(s+1) - 1) for the tree. Sizes out
 * of range give 0. */
size_t scene_teapot_triangles(int size);
size_t scene_tree_triangles(int size);
/* The generators' names as a list for messages and help ("teapot, tree,
 * tetra, ..."), in the order of their table in scene.c. */
const char *scene_generator_names(void);

/* 4^s for SPD's tetra. */
size_t scene_tetra_triangles(int size);

/* Axis-aligned bounds of every triangle vertex; all zero for no triangles. */
void scene_bounds(const scene *s, float lo[3], float hi[3]);

/* The dealing granularity the options ask for (SCENE_DEAL_DEFAULT when
 * --deal was not given). */
int scene_deal_granularity(const scene_options *o);

/* The image size of a frame asked for as width x height: one side given
 * (the other 0) gets the other from the view's aspect, rounded; 0 x 0
 * stays (the view's own size). */
void scene_frame_size(const scene *s, int width, int height, int *w, int *h);

#endif
