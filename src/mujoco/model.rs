//! An owned, compiled MuJoCo model (`mjModel*`).

use super::ids::{ActuatorId, BodyId, CameraId, ElementId, EqualityId, GeomId, JointId, SiteId};
use super::{ErrBuf, check, init, sys};
use crate::error::{Error, Result};
use std::ffi::{CStr, CString};
use std::path::Path;
use std::ptr::NonNull;

/// A compiled MuJoCo model. Dropping it frees the `mjModel`.
pub struct Model {
    raw: NonNull<sys::mjModel>,
}

// SAFETY: an `mjModel` is a plain heap block with no thread affinity; this
// type hands out shared references only through `&self` (reads) and all
// writes need `&mut self`, so sending it or sharing it between threads is sound.
unsafe impl Send for Model {}
// SAFETY: see above; no `&self` method mutates the model.
unsafe impl Sync for Model {}

/// Kind of a joint, from `mjtJoint`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum JointKind {
    Free,
    Ball,
    Slide,
    Hinge,
}

impl Model {
    /// Loads and compiles an MJCF (or URDF) file. The error carries MuJoCo's
    /// own message and the path.
    pub fn from_xml(path: impl AsRef<Path>) -> Result<Model> {
        init()?;
        let path = path.as_ref();
        let load_err = |message: String| Error::Load {
            path: path.to_path_buf(),
            message,
        };
        if !path.is_file() {
            return Err(load_err("no such file".into()));
        }
        let c_path = CString::new(path.as_os_str().as_encoded_bytes())
            .map_err(|_| load_err("path contains a NUL byte".into()))?;
        let mut err = ErrBuf::new();
        // SAFETY: `c_path` is a valid C string and `err` a writable buffer of
        // the length passed; the shim returns NULL on any failure.
        let raw = unsafe { sys::bp_load_xml(c_path.as_ptr(), err.ptr(), err.len()) };
        super::flush_warnings("mj_loadXML");
        match NonNull::new(raw) {
            Some(raw) => Ok(Model { raw }),
            None => {
                let message = err.message();
                Err(load_err(if message.is_empty() {
                    "MuJoCo returned no model".into()
                } else {
                    message
                }))
            }
        }
    }

    /// A deep copy through `mj_copyModel`.
    pub fn try_clone(&self) -> Result<Model> {
        let mut out = std::ptr::null_mut();
        // SAFETY: `self.raw` is a valid model; `out` receives a new model that
        // we own from here on (or stays NULL on failure).
        let code = unsafe { sys::bp_copy_model(self.raw.as_ptr(), &mut out) };
        check("mj_copyModel", code)?;
        NonNull::new(out)
            .map(|raw| Model { raw })
            .ok_or_else(|| Error::Mujoco {
                call: "mj_copyModel",
                message: "returned NULL".into(),
            })
    }

    pub(crate) fn as_ptr(&self) -> *const sys::mjModel {
        self.raw.as_ptr()
    }

    fn raw(&self) -> &sys::mjModel {
        // SAFETY: `raw` points to a live model owned by `self`.
        unsafe { self.raw.as_ref() }
    }

    fn raw_mut(&mut self) -> &mut sys::mjModel {
        // SAFETY: `raw` points to a live model owned by `self`, and `&mut self`
        // guarantees exclusive access.
        unsafe { self.raw.as_mut() }
    }

    /// `n * width` elements of a model array.
    fn array<T>(&self, ptr: *const T, n: i32, width: usize) -> &[T] {
        let len = n.max(0) as usize * width;
        if len == 0 || ptr.is_null() {
            return &[];
        }
        // SAFETY: MuJoCo allocates every model array with exactly `n * width`
        // elements for the life of the model; the borrow is tied to `self`.
        unsafe { std::slice::from_raw_parts(ptr, len) }
    }

    /// Mutable variant of [`Self::array`].
    fn array_mut<T>(&mut self, ptr: *mut T, n: i32, width: usize) -> &mut [T] {
        let len = n.max(0) as usize * width;
        if len == 0 || ptr.is_null() {
            return &mut [];
        }
        // SAFETY: as in `array`; `&mut self` makes the access exclusive.
        unsafe { std::slice::from_raw_parts_mut(ptr, len) }
    }

    /// Looks an element up by name.
    pub fn id<T: ElementId>(&self, name: &str) -> Result<T> {
        let unknown = || Error::UnknownName {
            kind: T::KIND,
            name: name.to_owned(),
        };
        let c_name = CString::new(name).map_err(|_| unknown())?;
        // SAFETY: valid model and C string; mj_name2id only reads.
        let id = unsafe { sys::mj_name2id(self.as_ptr(), T::OBJ as i32, c_name.as_ptr()) };
        if id < 0 {
            Err(unknown())
        } else {
            Ok(T::from_index(id as usize))
        }
    }

    /// The name of an element, if it has one.
    pub fn name<T: ElementId>(&self, id: T) -> Option<&str> {
        // SAFETY: valid model; mj_id2name returns NULL for an unnamed or
        // out-of-range element, otherwise a pointer into the model's names.
        let ptr = unsafe { sys::mj_id2name(self.as_ptr(), T::OBJ as i32, id.index() as i32) };
        if ptr.is_null() {
            return None;
        }
        // SAFETY: NUL-terminated string inside `names`, alive as long as `self`.
        unsafe { CStr::from_ptr(ptr) }.to_str().ok()
    }

    /// Shorthands for [`Self::id`].
    pub fn body(&self, name: &str) -> Result<BodyId> {
        self.id(name)
    }
    pub fn joint(&self, name: &str) -> Result<JointId> {
        self.id(name)
    }
    pub fn geom(&self, name: &str) -> Result<GeomId> {
        self.id(name)
    }
    pub fn site(&self, name: &str) -> Result<SiteId> {
        self.id(name)
    }
    pub fn camera(&self, name: &str) -> Result<CameraId> {
        self.id(name)
    }
    pub fn actuator(&self, name: &str) -> Result<ActuatorId> {
        self.id(name)
    }
    pub fn equality(&self, name: &str) -> Result<EqualityId> {
        self.id(name)
    }

    /// Number of position coordinates.
    pub fn nq(&self) -> usize {
        self.raw().nq as usize
    }
    /// Number of degrees of freedom.
    pub fn nv(&self) -> usize {
        self.raw().nv as usize
    }
    /// Number of actuators (= length of `ctrl`).
    pub fn nu(&self) -> usize {
        self.raw().nu as usize
    }
    /// Number of activation states.
    pub fn na(&self) -> usize {
        self.raw().na as usize
    }
    pub fn nbody(&self) -> usize {
        self.raw().nbody as usize
    }
    pub fn njnt(&self) -> usize {
        self.raw().njnt as usize
    }
    pub fn ngeom(&self) -> usize {
        self.raw().ngeom as usize
    }
    pub fn nsite(&self) -> usize {
        self.raw().nsite as usize
    }
    pub fn ncam(&self) -> usize {
        self.raw().ncam as usize
    }
    pub fn neq(&self) -> usize {
        self.raw().neq as usize
    }

    /// Element ids of every kind, in model order.
    pub fn bodies(&self) -> impl Iterator<Item = BodyId> + use<> {
        (0..self.nbody()).map(BodyId::from_index)
    }
    pub fn joints(&self) -> impl Iterator<Item = JointId> + use<> {
        (0..self.njnt()).map(JointId::from_index)
    }
    pub fn actuators(&self) -> impl Iterator<Item = ActuatorId> + use<> {
        (0..self.nu()).map(ActuatorId::from_index)
    }
    pub fn cameras(&self) -> impl Iterator<Item = CameraId> + use<> {
        (0..self.ncam()).map(CameraId::from_index)
    }
    pub fn equalities(&self) -> impl Iterator<Item = EqualityId> + use<> {
        (0..self.neq()).map(EqualityId::from_index)
    }
    pub fn geoms(&self) -> impl Iterator<Item = GeomId> + use<> {
        (0..self.ngeom()).map(GeomId::from_index)
    }

    /// The simulation options (`mjOption`): timestep, gravity, air, integrator.
    pub fn opt(&self) -> &sys::mjOption {
        &self.raw().opt
    }
    /// Mutable options. Changing them never changes array sizes, so this is
    /// safe while a simulation uses the model.
    pub fn opt_mut(&mut self) -> &mut sys::mjOption {
        &mut self.raw_mut().opt
    }
    /// Integration timestep in seconds.
    pub fn timestep(&self) -> f64 {
        self.opt().timestep
    }
    /// Offscreen framebuffer size from `<visual><global offwidth offheight>`.
    pub fn offscreen_size(&self) -> (u32, u32) {
        let g = &self.raw().vis.global;
        (g.offwidth.max(0) as u32, g.offheight.max(0) as u32)
    }

    /// Near and far clipping distances in metres (`vis.map` × `stat.extent`).
    pub fn depth_range(&self) -> (f64, f64) {
        let m = self.raw();
        let extent = m.stat.extent;
        (m.vis.map.znear as f64 * extent, m.vis.map.zfar as f64 * extent)
    }

    /// Joint kind.
    pub fn joint_kind(&self, j: JointId) -> JointKind {
        let m = self.raw();
        match self.array(m.jnt_type, m.njnt, 1)[j.index()] as u32 {
            sys::mjtJoint__mjJNT_FREE => JointKind::Free,
            sys::mjtJoint__mjJNT_BALL => JointKind::Ball,
            sys::mjtJoint__mjJNT_SLIDE => JointKind::Slide,
            _ => JointKind::Hinge,
        }
    }
    /// Joint range, if the joint is limited.
    pub fn joint_range(&self, j: JointId) -> Option<(f64, f64)> {
        let m = self.raw();
        let limited = self.array(m.jnt_limited, m.njnt, 1)[j.index()] != 0;
        let r = &self.array(m.jnt_range, m.njnt, 2)[2 * j.index()..2 * j.index() + 2];
        limited.then_some((r[0], r[1]))
    }
    /// Index of the joint's first coordinate in `qpos`.
    pub fn joint_qpos_adr(&self, j: JointId) -> usize {
        let m = self.raw();
        self.array(m.jnt_qposadr, m.njnt, 1)[j.index()] as usize
    }
    /// Index of the joint's first degree of freedom in `qvel`.
    pub fn joint_dof_adr(&self, j: JointId) -> usize {
        let m = self.raw();
        self.array(m.jnt_dofadr, m.njnt, 1)[j.index()] as usize
    }
    /// The body a joint moves.
    pub fn joint_body(&self, j: JointId) -> BodyId {
        let m = self.raw();
        BodyId::from_index(self.array(m.jnt_bodyid, m.njnt, 1)[j.index()] as usize)
    }
    /// Joint damping and armature of the joint's first dof.
    pub fn joint_damping_armature(&self, j: JointId) -> (f64, f64) {
        let m = self.raw();
        let dof = self.joint_dof_adr(j);
        (
            self.array(m.dof_damping, m.nv, 1)[dof],
            self.array(m.dof_armature, m.nv, 1)[dof],
        )
    }

    /// Parent of a body (the world is its own parent).
    pub fn body_parent(&self, b: BodyId) -> BodyId {
        let m = self.raw();
        BodyId::from_index(self.array(m.body_parentid, m.nbody, 1)[b.index()] as usize)
    }
    /// Mass of a body in kg.
    pub fn body_mass(&self, b: BodyId) -> f64 {
        let m = self.raw();
        self.array(m.body_mass, m.nbody, 1)[b.index()]
    }
    /// Principal moments of inertia of a body.
    pub fn body_inertia(&self, b: BodyId) -> [f64; 3] {
        let m = self.raw();
        let s = &self.array(m.body_inertia, m.nbody, 3)[3 * b.index()..3 * b.index() + 3];
        [s[0], s[1], s[2]]
    }
    /// Total mass of the subtree rooted at a body.
    pub fn subtree_mass(&self, b: BodyId) -> f64 {
        let m = self.raw();
        self.array(m.body_subtreemass, m.nbody, 1)[b.index()]
    }

    /// The joint (or other transmission target) an actuator drives.
    pub fn actuator_joint(&self, a: ActuatorId) -> Option<JointId> {
        let m = self.raw();
        let trn = self.array(m.actuator_trntype, m.nu, 1)[a.index()] as u32;
        let id = self.array(m.actuator_trnid, m.nu, 2)[2 * a.index()];
        (trn == sys::mjtTrn__mjTRN_JOINT && id >= 0).then(|| JointId::from_index(id as usize))
    }
    /// Control range, if limited.
    pub fn actuator_ctrl_range(&self, a: ActuatorId) -> Option<(f64, f64)> {
        let m = self.raw();
        let limited = self.array(m.actuator_ctrllimited, m.nu, 1)[a.index()] != 0;
        let r = &self.array(m.actuator_ctrlrange, m.nu, 2)[2 * a.index()..2 * a.index() + 2];
        limited.then_some((r[0], r[1]))
    }
    /// Force (torque) range, if limited.
    pub fn actuator_force_range(&self, a: ActuatorId) -> Option<(f64, f64)> {
        let m = self.raw();
        let limited = self.array(m.actuator_forcelimited, m.nu, 1)[a.index()] != 0;
        let r = &self.array(m.actuator_forcerange, m.nu, 2)[2 * a.index()..2 * a.index() + 2];
        limited.then_some((r[0], r[1]))
    }
    /// Gain parameters (`gainprm[0]` is kp or kv for servos).
    pub fn actuator_gain(&self, a: ActuatorId) -> f64 {
        let m = self.raw();
        self.array(m.actuator_gainprm, m.nu, sys::mjNGAIN as usize)[a.index() * sys::mjNGAIN as usize]
    }

    /// Whether an actuator is a velocity servo (`<velocity>`: force =
    /// kv (ctrl − qvel)), whose ctrlrange is then a speed limit.
    pub fn actuator_is_velocity_servo(&self, a: ActuatorId) -> bool {
        let m = self.raw();
        let nb = sys::mjNBIAS as usize;
        let bias = &self.array(m.actuator_biasprm, m.nu, nb)[a.index() * nb..a.index() * nb + 3];
        let kv = self.actuator_gain(a);
        kv > 0.0 && bias[0] == 0.0 && bias[1] == 0.0 && bias[2] == -kv
    }

    /// Vertical field of view of a camera in degrees.
    pub fn camera_fovy(&self, c: CameraId) -> f64 {
        let m = self.raw();
        self.array(m.cam_fovy, m.ncam, 1)[c.index()]
    }

    /// Geom type as MuJoCo's `mjtGeom` number, size and owning body.
    pub fn geom_size(&self, g: GeomId) -> [f64; 3] {
        let m = self.raw();
        let s = &self.array(m.geom_size, m.ngeom, 3)[3 * g.index()..3 * g.index() + 3];
        [s[0], s[1], s[2]]
    }
    pub fn geom_body(&self, g: GeomId) -> BodyId {
        let m = self.raw();
        BodyId::from_index(self.array(m.geom_bodyid, m.ngeom, 1)[g.index()] as usize)
    }
    /// Collision masks `(contype, conaffinity)`.
    pub fn geom_collision(&self, g: GeomId) -> (i32, i32) {
        let m = self.raw();
        (
            self.array(m.geom_contype, m.ngeom, 1)[g.index()],
            self.array(m.geom_conaffinity, m.ngeom, 1)[g.index()],
        )
    }
    /// Sets the collision masks of a geom. Does not change any array size.
    pub fn set_geom_collision(&mut self, g: GeomId, contype: i32, conaffinity: i32) {
        let (ngeom, ct, ca) = {
            let m = self.raw();
            (m.ngeom, m.geom_contype, m.geom_conaffinity)
        };
        self.array_mut(ct, ngeom, 1)[g.index()] = contype;
        self.array_mut(ca, ngeom, 1)[g.index()] = conaffinity;
    }
    /// The fluid-model parameters of a geom (`geom_fluid`, mjNFLUID numbers):
    /// `[0]` is 1 when the ellipsoid model is on, `[1..6]` its coefficients.
    pub fn geom_fluid(&self, g: GeomId) -> &[f64] {
        let m = self.raw();
        let w = sys::mjNFLUID as usize;
        &self.array(m.geom_fluid, m.ngeom, w)[w * g.index()..w * (g.index() + 1)]
    }

    /// Equality constraint kind (`mjtEq`), and the two objects it joins.
    pub fn equality_objects(&self, e: EqualityId) -> (u32, usize, usize) {
        let m = self.raw();
        (
            self.array(m.eq_type, m.neq, 1)[e.index()] as u32,
            self.array(m.eq_obj1id, m.neq, 1)[e.index()] as usize,
            self.array(m.eq_obj2id, m.neq, 1)[e.index()] as usize,
        )
    }
    /// Whether an equality constraint is active (kept in `mjModel` in 2.2.2).
    pub fn equality_active(&self, e: EqualityId) -> bool {
        let m = self.raw();
        self.array(m.eq_active, m.neq, 1)[e.index()] != 0
    }
    /// The constraint's `eq_data` (mjNEQDATA numbers).
    pub fn equality_data(&self, e: EqualityId) -> &[f64] {
        let m = self.raw();
        let w = sys::mjNEQDATA as usize;
        &self.array(m.eq_data, m.neq, w)[w * e.index()..w * (e.index() + 1)]
    }
    pub(crate) fn set_equality(&mut self, e: EqualityId, active: bool, data: Option<&[f64]>) {
        let (neq, act, dat) = {
            let m = self.raw();
            (m.neq, m.eq_active, m.eq_data)
        };
        self.array_mut(act, neq, 1)[e.index()] = u8::from(active);
        if let Some(data) = data {
            let w = sys::mjNEQDATA as usize;
            let row = &mut self.array_mut(dat, neq, w)[w * e.index()..w * (e.index() + 1)];
            let n = data.len().min(w);
            row[..n].copy_from_slice(&data[..n]);
        }
    }
    pub(crate) fn set_equality_body2(&mut self, e: EqualityId, body: BodyId) {
        let (neq, obj2) = {
            let m = self.raw();
            (m.neq, m.eq_obj2id)
        };
        self.array_mut(obj2, neq, 1)[e.index()] = body.index() as i32;
    }

    /// The numbers of a `<custom><numeric name=...>` element.
    pub fn numeric(&self, name: &str) -> Result<&[f64]> {
        let unknown = || Error::UnknownName {
            kind: "numeric",
            name: name.to_owned(),
        };
        let c_name = CString::new(name).map_err(|_| unknown())?;
        // SAFETY: valid model and C string; mj_name2id only reads.
        let id =
            unsafe { sys::mj_name2id(self.as_ptr(), sys::mjtObj__mjOBJ_NUMERIC as i32, c_name.as_ptr()) };
        if id < 0 {
            return Err(unknown());
        }
        let m = self.raw();
        let id = id as usize;
        let adr = self.array(m.numeric_adr, m.nnumeric, 1)[id] as usize;
        let size = self.array(m.numeric_size, m.nnumeric, 1)[id] as usize;
        Ok(&self.array(m.numeric_data, m.nnumericdata, 1)[adr..adr + size])
    }

    /// Whether two models have the same sizes, so that state can be copied.
    pub fn same_layout(&self, other: &Model) -> bool {
        let (a, b) = (self.raw(), other.raw());
        (
            a.nq,
            a.nv,
            a.nu,
            a.na,
            a.nbody,
            a.ngeom,
            a.neq,
            a.nmocap,
            a.nuserdata,
            a.nsensordata,
            a.nstack,
        ) == (
            b.nq,
            b.nv,
            b.nu,
            b.na,
            b.nbody,
            b.ngeom,
            b.neq,
            b.nmocap,
            b.nuserdata,
            b.nsensordata,
            b.nstack,
        )
    }

    /// The reference configuration `qpos0`.
    pub fn qpos0(&self) -> &[f64] {
        let m = self.raw();
        self.array(m.qpos0, m.nq, 1)
    }
}

impl Clone for Model {
    /// Panics only if MuJoCo cannot allocate the copy; see [`Model::try_clone`].
    fn clone(&self) -> Self {
        self.try_clone().expect("mj_copyModel failed (out of memory?)")
    }
}

impl Drop for Model {
    fn drop(&mut self) {
        // SAFETY: we own the model; nothing borrows it once drop runs.
        unsafe { sys::mj_deleteModel(self.raw.as_ptr()) }
    }
}

impl std::fmt::Debug for Model {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Model")
            .field("nq", &self.nq())
            .field("nv", &self.nv())
            .field("nu", &self.nu())
            .field("nbody", &self.nbody())
            .finish()
    }
}
