// Guarded entry points into MuJoCo. Each wrapper installs a thread-local
// error handler, calls MuJoCo, and returns non-zero if MuJoCo raised
// `mju_error` (message: bp_take_error), instead of letting it exit the process.
// The longjmp only ever crosses MuJoCo's own C frames and this file's: no
// Rust frame lies between the setjmp and the MuJoCo call.
#ifndef BEERPONG_SHIM_H
#define BEERPONG_SHIM_H

#include <mujoco/mujoco.h>

// Installs process-wide fallbacks for errors and warnings raised outside a
// guarded call (never waits on stdin). Idempotent.
void bp_install_fallback_handlers(void);

// Number of warnings collected on this thread since the last take.
int bp_warning_count(void);

// Copies the message of the last failed guarded call on this thread.
void bp_take_error(char* buf, int len);

// Copies the warnings MuJoCo printed during the last guarded call on this
// thread into `buf` (newline separated) and clears them; returns their count.
int bp_take_warnings(char* buf, int len);

// `vfs` may be NULL (load from disk); with a VFS, `path` and every include
// are looked up in it first.
mjModel* bp_load_xml(const char* path, const mjVFS* vfs, char* err, int errlen);
// A VFS on the heap (it holds 2 MB of names: too big for a thread's stack),
// initialised empty, or NULL if out of memory; freed with its files.
mjVFS* bp_vfs_new(void);
void bp_vfs_free(mjVFS* vfs);
// Adds a copy of `size` bytes as file `name`: 0 ok, 1 full, 2 repeated name.
int bp_vfs_add(mjVFS* vfs, const char* name, const void* data, int size);
int bp_make_data(const mjModel* m, mjData** out);
int bp_copy_model(const mjModel* src, mjModel** out);
int bp_copy_model_into(mjModel* dest, const mjModel* src);
int bp_copy_data(mjData* dest, const mjModel* m, const mjData* src);
int bp_step(const mjModel* m, mjData* d);
// `mj_step` on the model cut to its first `nbody` bodies and `ngeom` geoms
// (the bodies left out must be fixed ones at the end of the tree), without
// the collision test unless `collisions`, and with the geoms' collision
// masks `contype` and `conaffinity` if given (else the model's).
int bp_step_leaving_out(const mjModel* m, mjData* d, int nbody, int ngeom, int collisions,
                        const int* contype, const int* conaffinity);
int bp_forward(const mjModel* m, mjData* d);
int bp_reset_data(const mjModel* m, mjData* d);
int bp_set_const(mjModel* m, mjData* d);
int bp_jac_site(const mjModel* m, const mjData* d, mjtNum* jacp, mjtNum* jacr, int site);

// Rendering (needs a current OpenGL context on the calling thread).
int bp_make_scene(const mjModel* m, mjvScene* scn, int maxgeom);
int bp_make_context(const mjModel* m, mjrContext* con, int fontscale);
// Updates the scene from (m, d) for a camera, renders into the offscreen
// buffer the window of `width` x `height` pixels at column `x`, row `y`
// (from the top) of a `full_width` x `full_height` image, and reads it
// back (bottom row first); `depth` may be NULL. The window is the full
// image's frustum cut down to it (as a camera's region of interest), so
// its pixels are those the full image has there. With `prune` set, the
// model's geoms wholly outside the window's view are left out and the
// planes drawn last (the same pixels, less work).
int bp_render_offscreen(const mjModel* m, mjData* d, const mjvOption* opt, mjvCamera* cam,
                        mjvScene* scn, mjrContext* con, int full_width, int full_height,
                        int x, int y, int width, int height, int prune, unsigned char* rgb,
                        float* depth);

#endif
