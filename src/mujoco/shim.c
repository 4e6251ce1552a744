// See shim.h. Built by build.rs with `cc`.
#include "shim.h"

#include <math.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

// Exported by Debian's libmujoco 2.2.2 (used by MuJoCo's Python bindings) but
// not declared in its public headers.
extern void _mjPRIVATE__set_tls_error_fn(void (*h)(const char*));
extern void (*_mjPRIVATE__get_tls_error_fn(void))(const char*);
extern void _mjPRIVATE__set_tls_warning_fn(void (*h)(const char*));
extern void (*_mjPRIVATE__get_tls_warning_fn(void))(const char*);

#define MSG_LEN 1024
#define WARN_LEN 4096

static _Thread_local jmp_buf* tls_jump;
static _Thread_local char tls_error[MSG_LEN];
static _Thread_local char tls_warnings[WARN_LEN];
static _Thread_local int tls_warning_count;

static void on_error(const char* msg) {
  snprintf(tls_error, MSG_LEN, "%s", msg ? msg : "unknown MuJoCo error");
  if (tls_jump) {
    longjmp(*tls_jump, 1);
  }
  // Not reachable: the handler is only installed inside a guarded call.
  fprintf(stderr, "beerpong: MuJoCo error: %s\n", tls_error);
  _exit(70);
}

static void on_warning(const char* msg) {
  size_t used = strlen(tls_warnings);
  if (used + 2 < WARN_LEN) {
    snprintf(tls_warnings + used, WARN_LEN - used, "%s%s", used ? "\n" : "", msg ? msg : "");
  }
  tls_warning_count++;
}

static void fallback_error(const char* msg) {
  fprintf(stderr, "beerpong: fatal MuJoCo error outside a guarded call: %s\n", msg ? msg : "");
  _exit(70);
}

static void fallback_warning(const char* msg) {
  fprintf(stderr, "beerpong: MuJoCo warning: %s\n", msg ? msg : "");
}

void bp_install_fallback_handlers(void) {
  mju_user_error = fallback_error;
  mju_user_warning = fallback_warning;
}

int bp_warning_count(void) { return tls_warning_count; }

void bp_take_error(char* buf, int len) {
  if (buf && len > 0) {
    snprintf(buf, (size_t)len, "%s", tls_error);
  }
}

int bp_take_warnings(char* buf, int len) {
  int n = tls_warning_count;
  if (buf && len > 0) {
    snprintf(buf, (size_t)len, "%s", tls_warnings);
  }
  tls_warnings[0] = '\0';
  tls_warning_count = 0;
  return n;
}

// Runs BODY with the thread-local handlers installed; restores the previous
// ones (guards nest) and sets `failed` if MuJoCo raised an error, whose text
// then stays in tls_error for bp_take_error.
#define GUARDED(BODY)                                                  \
  jmp_buf env;                                                         \
  jmp_buf* volatile prev_jump = tls_jump;                              \
  void (*volatile prev_err)(const char*) = _mjPRIVATE__get_tls_error_fn(); \
  void (*volatile prev_warn)(const char*) = _mjPRIVATE__get_tls_warning_fn(); \
  volatile int failed = 0;                                             \
  _mjPRIVATE__set_tls_error_fn(on_error);                              \
  _mjPRIVATE__set_tls_warning_fn(on_warning);                          \
  tls_jump = &env;                                                     \
  if (setjmp(env) == 0) {                                              \
    BODY;                                                              \
  } else {                                                             \
    failed = 1;                                                        \
  }                                                                    \
  tls_jump = prev_jump;                                                \
  _mjPRIVATE__set_tls_error_fn(prev_err);                              \
  _mjPRIVATE__set_tls_warning_fn(prev_warn);                           \
  if (!failed) {                                                       \
    tls_error[0] = '\0';                                               \
  }

mjModel* bp_load_xml(const char* path, const mjVFS* vfs, char* err, int errlen) {
  mjModel* volatile model = NULL;
  GUARDED(model = mj_loadXML(path, vfs, err, errlen));
  if (failed) {
    if (err && errlen > 0) {
      snprintf(err, (size_t)errlen, "%s", tls_error);
    }
    return NULL;
  }
  return model;
}

int bp_make_data(const mjModel* m, mjData** out) {
  mjData* volatile d = NULL;
  GUARDED(d = mj_makeData(m));
  if (!failed && !d) {
    snprintf(tls_error, MSG_LEN, "mj_makeData returned NULL");
    return 1;
  }
  *out = d;
  return failed;
}

int bp_copy_model(const mjModel* src, mjModel** out) {
  mjModel* volatile m = NULL;
  GUARDED(m = mj_copyModel(NULL, src));
  if (!failed && !m) {
    snprintf(tls_error, MSG_LEN, "mj_copyModel returned NULL");
    return 1;
  }
  *out = m;
  return failed;
}

int bp_copy_model_into(mjModel* dest, const mjModel* src) {
  mjModel* volatile m = NULL;
  GUARDED(m = mj_copyModel(dest, src));
  if (!failed && m != dest) {
    snprintf(tls_error, MSG_LEN, "mj_copyModel did not copy into the given model");
    return 1;
  }
  return failed;
}

int bp_copy_data(mjData* dest, const mjModel* m, const mjData* src) {
  GUARDED(mj_copyData(dest, m, src));
  return failed;
}

int bp_step(const mjModel* m, mjData* d) {
  GUARDED(mj_step(m, d));
  return failed;
}

int bp_step_leaving_out(const mjModel* m, mjData* d, int nbody, int ngeom, int collisions,
                        const int* contype, const int* conaffinity) {
  // A shallow copy of the model (its arrays are shared, not copied) that
  // ends at body `nbody` and geom `ngeom`: MuJoCo's loops over bodies and
  // geoms stop there, and the arrays sized for the whole model stay valid.
  // The caller leaves out only bodies welded to the world at the end of the
  // tree, which own no degree of freedom: what the step computes for them
  // (their frames, bounds and collisions) it would compute the same.
  // Without `collisions` the copy's contact flag is off (the caller's
  // model keeps its own): the caller asks so only where no two geoms can
  // touch within the step, so that the test would find no contact. Given
  // `contype` and `conaffinity` (ngeom each), the copy's masks are those:
  // the caller clears a geom's only where nothing can touch it within the
  // step, so that the test finds the same contacts without it.
  mjModel view = *m;
  if (nbody < 1 || nbody > m->nbody || ngeom < 0 || ngeom > m->ngeom) {
    snprintf(tls_error, MSG_LEN, "bp_step_leaving_out: %d bodies of %d, %d geoms of %d", nbody,
             m->nbody, ngeom, m->ngeom);
    return 1;
  }
  view.nbody = nbody;
  view.ngeom = ngeom;
  if (!collisions) {
    view.opt.disableflags |= mjDSBL_CONTACT;
  }
  if (contype && conaffinity) {
    // MuJoCo reads the masks only.
    view.geom_contype = (int*)contype;
    view.geom_conaffinity = (int*)conaffinity;
  }
  GUARDED(mj_step(&view, d));
  return failed;
}

int bp_forward(const mjModel* m, mjData* d) {
  GUARDED(mj_forward(m, d));
  return failed;
}

int bp_set_const(mjModel* m, mjData* d) {
  GUARDED(mj_setConst(m, d));
  return failed;
}

int bp_reset_data(const mjModel* m, mjData* d) {
  // Every array zeroed first: mj_resetData sets only the state, and what a
  // previous run left elsewhere (the solver's last iterates) would seed
  // the next one's first solve.
  GUARDED(mj_resetDataDebug(m, d, 0));
  return failed;
}

int bp_jac_site(const mjModel* m, const mjData* d, mjtNum* jacp, mjtNum* jacr, int site) {
  GUARDED(mj_jacSite(m, d, jacp, jacr, site));
  return failed;
}

int bp_make_scene(const mjModel* m, mjvScene* scn, int maxgeom) {
  GUARDED(mjv_makeScene(m, scn, maxgeom));
  return failed;
}

int bp_make_context(const mjModel* m, mjrContext* con, int fontscale) {
  GUARDED(mjr_makeContext(m, con, fontscale));
  return failed;
}

// Narrows each eye's frustum to the window (x, y, width, height) of a
// full_width x full_height image: mjr_render then sets the left and right
// planes from the window's aspect around the new centre.
static void narrow_frustum(mjvScene* scn, int full_width, int full_height, int x, int y,
                           int width, int height) {
  for (int i = 0; i < 2; i++) {
    mjvGLCamera* c = scn->camera + i;
    float pixel = (c->frustum_top - c->frustum_bottom) / (float)full_height;
    float left = c->frustum_center - 0.5f * pixel * (float)full_width;
    float top = c->frustum_top;
    c->frustum_center = left + pixel * ((float)x + 0.5f * (float)width);
    c->frustum_top = top - pixel * (float)y;
    c->frustum_bottom = top - pixel * (float)(y + height);
  }
}

// At most this many opaque planes are moved to the end of the draw order.
#define PLANES_LAST 8

// The view volume of camera c in a width x height viewport, widened by
// `pixels` on every side: mjr_render's projection, glFrustum(centre -+ half
// width, bottom, top, near, far) with the half width from the viewport's
// aspect, in the camera's frame. Made once a frame, tested once a geom.
typedef struct {
  float pos[3], right[3], up[3], forward[3];
  float near, far, left, rightmost, bottom, top;
  // The lengths of the side planes' normals (each plane passes the eye).
  float right_norm, left_norm, top_norm, bottom_norm;
} ViewVolume;

static ViewVolume view_volume(const mjvGLCamera* c, int width, int height, float pixels) {
  ViewVolume v;
  const float* f = c->forward;
  const float* u = c->up;
  for (int i = 0; i < 3; i++) {
    v.pos[i] = c->pos[i];
    v.up[i] = u[i];
    v.forward[i] = f[i];
  }
  v.right[0] = f[1] * u[2] - f[2] * u[1];
  v.right[1] = f[2] * u[0] - f[0] * u[2];
  v.right[2] = f[0] * u[1] - f[1] * u[0];
  float n = c->frustum_near;
  float pixel = (c->frustum_top - c->frustum_bottom) / (float)height;
  float half = 0.5f * (float)width * pixel + pixels * pixel;
  v.near = n;
  v.far = c->frustum_far;
  v.left = c->frustum_center - half;
  v.rightmost = c->frustum_center + half;
  v.bottom = c->frustum_bottom - pixels * pixel;
  v.top = c->frustum_top + pixels * pixel;
  v.right_norm = sqrtf(n * n + v.rightmost * v.rightmost);
  v.left_norm = sqrtf(n * n + v.left * v.left);
  v.top_norm = sqrtf(n * n + v.top * v.top);
  v.bottom_norm = sqrtf(n * n + v.bottom * v.bottom);
  return v;
}

// Whether a sphere (centre p, radius r) lies wholly outside the volume v.
static int outside_view(const ViewVolume* v, const float p[3], float r) {
  float d[3] = {p[0] - v->pos[0], p[1] - v->pos[1], p[2] - v->pos[2]};
  float x = d[0] * v->right[0] + d[1] * v->right[1] + d[2] * v->right[2];
  float y = d[0] * v->up[0] + d[1] * v->up[1] + d[2] * v->up[2];
  float z = d[0] * v->forward[0] + d[1] * v->forward[1] + d[2] * v->forward[2];
  float n = v->near;
  // Each side plane's outward distance.
  if ((n * x - v->rightmost * z) / v->right_norm > r) return 1;
  if ((v->left * z - n * x) / v->left_norm > r) return 1;
  if ((n * y - v->top * z) / v->top_norm > r) return 1;
  if ((v->bottom * z - n * y) / v->bottom_norm > r) return 1;
  return z < n - r || z > v->far + r;
}

// Prepares the scene for a frame that only fills pixels: leaves out the
// model's solid geoms that lie wholly outside the view, and draws the
// opaque, matte planes (the floor) after the other opaque geoms. llvmpipe
// spends a small window's time on its draw calls (the scene's 400-odd
// geoms), not its pixels; and a plane drawn first is shaded wherever it lies under the
// table top, a plane drawn after it fails the depth test there and is not.
// The image is the same bit for bit (tested): a geom outside the view
// makes no pixel, and the opaque geoms' order decides nothing where no two
// surfaces meet at the same depth (transparent ones are drawn later,
// sorted, either way). Conservative: each geom's bounding sphere (its
// model rbound), widened by half the eyes' distance (mjr_render draws a
// mono frame from their average) and tested against the view volume
// widened by two pixels; planes, decor and geoms without a bound stay.
static void prune_for_view(mjvScene* scn, int width, int height) {
  const mjvGLCamera* e = scn->camera;
  mjvGLCamera c = mjv_averageCamera(e, e + 1);
  ViewVolume view = view_volume(&c, width, height, 2.0f);
  float dx = e[0].pos[0] - e[1].pos[0], dy = e[0].pos[1] - e[1].pos[1],
        dz = e[0].pos[2] - e[1].pos[2];
  float eyes = 0.5f * sqrtf(dx * dx + dy * dy + dz * dz);
  mjvGeom planes[PLANES_LAST];
  int kept = 0, nplanes = 0;
  for (int i = 0; i < scn->ngeom; i++) {
    const mjvGeom* g = scn->geoms + i;
    int bounded = g->objtype == mjOBJ_GEOM && g->type >= mjGEOM_SPHERE &&
                  g->type <= mjGEOM_MESH && g->modelrbound > 0;
    if (bounded && outside_view(&view, g->pos, 1.001f * g->modelrbound + eyes + 1e-4f)) {
      continue;
    }
    // Opaque and matte only: a reflective plane is drawn in its own passes.
    if (g->type == mjGEOM_PLANE && g->rgba[3] >= 1.0f && g->reflectance == 0.0f &&
        nplanes < PLANES_LAST) {
      planes[nplanes++] = *g;
      continue;
    }
    if (kept != i) {
      scn->geoms[kept] = *g;
    }
    kept++;
  }
  for (int i = 0; i < nplanes; i++) {
    scn->geoms[kept++] = planes[i];
  }
  scn->ngeom = kept;
}

int bp_render_offscreen(const mjModel* m, mjData* d, const mjvOption* opt, mjvCamera* cam,
                        mjvScene* scn, mjrContext* con, int full_width, int full_height,
                        int x, int y, int width, int height, int prune, unsigned char* rgb,
                        float* depth) {
  mjrRect viewport = {0, 0, width, height};
  GUARDED(
    mjv_updateScene(m, d, opt, NULL, cam, mjCAT_ALL, scn);
    if (x != 0 || y != 0 || width != full_width || height != full_height) {
      narrow_frustum(scn, full_width, full_height, x, y, width, height);
    }
    if (prune) {
      prune_for_view(scn, width, height);
    }
    mjr_setBuffer(mjFB_OFFSCREEN, con);
    mjr_render(viewport, scn, con);
    mjr_readPixels(rgb, depth, viewport, con)
  );
  return failed;
}

mjVFS* bp_vfs_new(void) {
  mjVFS* vfs = (mjVFS*)malloc(sizeof(mjVFS));
  if (vfs) {
    mj_defaultVFS(vfs);
  }
  return vfs;
}

void bp_vfs_free(mjVFS* vfs) {
  if (vfs) {
    mj_deleteVFS(vfs);
    free(vfs);
  }
}

int bp_vfs_add(mjVFS* vfs, const char* name, const void* data, int size) {
  int code = mj_makeEmptyFileVFS(vfs, name, size);
  if (code != 0) {
    return code;
  }
  int i = mj_findFileVFS(vfs, name);
  if (size > 0) {
    memcpy(vfs->filedata[i], data, (size_t)size);
  }
  return 0;
}
