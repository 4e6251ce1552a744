//! An owned, compiled MuJoCo model (`mjModel*`).

use super::ids::{ActuatorId, BodyId, CameraId, ElementId, EqualityId, GeomId, JointId, SiteId};
use super::{ErrBuf, check, init, raw_slice, raw_slice_mut, sys};
use crate::error::{Error, Result};
use std::ffi::{CStr, CString};
use std::path::Path;
use std::ptr::NonNull;

/// A compiled MuJoCo model. Dropping it frees the `mjModel`.
///
/// Sizes never change after loading: the setters change values only
/// (options, collision masks, equality data), so a [`Simulation`]'s
/// `mjData`, allocated for these sizes, stays valid.
///
/// [`Simulation`]: super::Simulation
pub struct Model {
    raw: NonNull<sys::mjModel>,
}

// SAFETY: an `mjModel` is a plain heap block with no thread affinity; this
// type hands out shared references only through `&self` (reads) and all
// writes need `&mut self`, so sending it or sharing it between threads is sound.
unsafe impl Send for Model {}
// SAFETY: see above; no `&self` method mutates the model.
unsafe impl Sync for Model {}

/// Kind of a joint (`mjtJoint`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum JointKind {
    Free,
    Ball,
    Slide,
    Hinge,
}

impl JointKind {
    /// The kind for a raw `mjtJoint` code, `None` for a code MuJoCo 2.2.2 does not define.
    pub fn from_raw(code: i32) -> Option<JointKind> {
        match u32::try_from(code).ok()? {
            sys::mjtJoint__mjJNT_FREE => Some(JointKind::Free),
            sys::mjtJoint__mjJNT_BALL => Some(JointKind::Ball),
            sys::mjtJoint__mjJNT_SLIDE => Some(JointKind::Slide),
            sys::mjtJoint__mjJNT_HINGE => Some(JointKind::Hinge),
            _ => None,
        }
    }
}

/// Kind of an equality constraint (`mjtEq`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum EqualityKind {
    Connect,
    Weld,
    Joint,
    Tendon,
    Distance,
}

impl EqualityKind {
    /// The kind for a raw `mjtEq` code, `None` for a code MuJoCo 2.2.2 does not define.
    pub fn from_raw(code: i32) -> Option<EqualityKind> {
        match u32::try_from(code).ok()? {
            sys::mjtEq__mjEQ_CONNECT => Some(EqualityKind::Connect),
            sys::mjtEq__mjEQ_WELD => Some(EqualityKind::Weld),
            sys::mjtEq__mjEQ_JOINT => Some(EqualityKind::Joint),
            sys::mjtEq__mjEQ_TENDON => Some(EqualityKind::Tendon),
            sys::mjtEq__mjEQ_DISTANCE => Some(EqualityKind::Distance),
            _ => None,
        }
    }

    /// MJCF's name for the kind (`<weld>`, `<connect>`, ...).
    pub fn name(self) -> &'static str {
        match self {
            EqualityKind::Connect => "connect",
            EqualityKind::Weld => "weld",
            EqualityKind::Joint => "joint",
            EqualityKind::Tendon => "tendon",
            EqualityKind::Distance => "distance",
        }
    }
}

/// Numerical integrator (`mjtIntegrator`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum Integrator {
    Euler,
    RK4,
    Implicit,
}

impl Integrator {
    fn from_raw(code: i32) -> Option<Integrator> {
        match u32::try_from(code).ok()? {
            sys::mjtIntegrator__mjINT_EULER => Some(Integrator::Euler),
            sys::mjtIntegrator__mjINT_RK4 => Some(Integrator::RK4),
            sys::mjtIntegrator__mjINT_IMPLICIT => Some(Integrator::Implicit),
            _ => None,
        }
    }
    fn to_raw(self) -> i32 {
        (match self {
            Integrator::Euler => sys::mjtIntegrator__mjINT_EULER,
            Integrator::RK4 => sys::mjtIntegrator__mjINT_RK4,
            Integrator::Implicit => sys::mjtIntegrator__mjINT_IMPLICIT,
        }) as i32
    }
    /// MJCF's name (`<option integrator="...">`).
    pub fn name(self) -> &'static str {
        match self {
            Integrator::Euler => "Euler",
            Integrator::RK4 => "RK4",
            Integrator::Implicit => "implicit",
        }
    }
}

/// Friction cone (`mjtCone`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum Cone {
    Pyramidal,
    Elliptic,
}

impl Cone {
    fn from_raw(code: i32) -> Option<Cone> {
        match u32::try_from(code).ok()? {
            sys::mjtCone__mjCONE_PYRAMIDAL => Some(Cone::Pyramidal),
            sys::mjtCone__mjCONE_ELLIPTIC => Some(Cone::Elliptic),
            _ => None,
        }
    }
    fn to_raw(self) -> i32 {
        (match self {
            Cone::Pyramidal => sys::mjtCone__mjCONE_PYRAMIDAL,
            Cone::Elliptic => sys::mjtCone__mjCONE_ELLIPTIC,
        }) as i32
    }
}

/// The simulation options that may change between steps (`mjOption`).
///
/// Each field here only enters the arithmetic of a step: none sizes an
/// `mjData` array (constraint rows are bounded by `njmax` whichever the cone;
/// the solver's statistics hold `mjNSOLVER` iterations, so `iterations` is
/// capped there). Left out, at the model's values: `apirate` (unused by the
/// library), the noslip and MPR solver settings, the contact overrides
/// (`o_margin`, `o_solref`, `o_solimp`) and the enable/disable flags, the
/// Jacobian, solver and collision modes: nothing here changes them, and each
/// one exposed needs its own review.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Options {
    /// Integration step, s (> 0).
    pub timestep: f64,
    /// Gravitational acceleration, m/s².
    pub gravity: [f64; 3],
    /// Wind velocity, m/s (for the fluid model).
    pub wind: [f64; 3],
    /// Density of the medium, kg/m³ (≥ 0; 0 switches drag off).
    pub density: f64,
    /// Viscosity of the medium, Pa s (≥ 0).
    pub viscosity: f64,
    pub integrator: Integrator,
    pub cone: Cone,
    /// Ratio of frictional to normal constraint impedance (> 0).
    pub impratio: f64,
    /// Main solver tolerance (≥ 0).
    pub tolerance: f64,
    /// Main solver iterations (1..=1000, `mjNSOLVER`).
    pub iterations: u32,
}

impl Options {
    fn validate(&self) -> Result<()> {
        let bad = |name, value: f64, expected| {
            Err(Error::InvalidOption {
                name,
                value,
                expected,
            })
        };
        if !(self.timestep.is_finite() && self.timestep > 0.0) {
            return bad("timestep", self.timestep, "a finite number > 0");
        }
        for (name, v) in [("gravity", self.gravity), ("wind", self.wind)] {
            if let Some(x) = v.iter().find(|x| !x.is_finite()) {
                return bad(name, *x, "finite numbers");
            }
        }
        for (name, v) in [
            ("density", self.density),
            ("viscosity", self.viscosity),
            ("tolerance", self.tolerance),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return bad(name, v, "a finite number >= 0");
            }
        }
        if !(self.impratio.is_finite() && self.impratio > 0.0) {
            return bad("impratio", self.impratio, "a finite number > 0");
        }
        if !(1..=sys::mjNSOLVER).contains(&self.iterations) {
            return bad("iterations", self.iterations as f64, "1..=1000 (mjNSOLVER)");
        }
        Ok(())
    }
}

/// Read-only views of `mjModel` arrays, one accessor per field, each with the
/// length that `mjmodel.h` documents for it (rows × width).
struct Arrays<'a>(&'a sys::mjModel);
/// Mutable views of the few model arrays an episode changes.
struct ArraysMut<'a>(&'a mut sys::mjModel);

macro_rules! arrays {
    ($( $field:ident : $ty:ty [ $rows:ident x $width:expr ] ),* $(,)?) => {
        impl<'a> Arrays<'a> {
            $(
                fn $field(&self) -> &'a [$ty] {
                    let m = self.0;
                    // SAFETY: mjmodel.h documents this field's length as the
                    // rows × width given in the table; MuJoCo allocates it
                    // with the model, which outlives the borrow `'a`, and it is
                    // only written through `&mut Model`.
                    unsafe { raw_slice(m.$field, m.$rows, $width) }
                }
            )*
        }
    };
}

macro_rules! arrays_mut {
    ($( $field:ident : $ty:ty [ $rows:ident x $width:expr ] ),* $(,)?) => {
        impl ArraysMut<'_> {
            $(
                fn $field(&mut self) -> &mut [$ty] {
                    let m = &mut *self.0;
                    // SAFETY: as in `Arrays`; the `&mut mjModel` held by this
                    // view makes the access exclusive.
                    unsafe { raw_slice_mut(m.$field, m.$rows, $width) }
                }
            )*
        }
    };
}

arrays! {
    qpos0: f64 [nq x 1],
    geom_pos: f64 [ngeom x 3],
    site_pos: f64 [nsite x 3],
    cam_pos: f64 [ncam x 3],
    cam_quat: f64 [ncam x 4],
    body_parentid: i32 [nbody x 1],
    body_pos: f64 [nbody x 3],
    body_rootid: i32 [nbody x 1],
    body_weldid: i32 [nbody x 1],
    body_geomnum: i32 [nbody x 1],
    body_dofnum: i32 [nbody x 1],
    body_mass: f64 [nbody x 1],
    body_subtreemass: f64 [nbody x 1],
    body_inertia: f64 [nbody x 3],
    jnt_type: i32 [njnt x 1],
    jnt_pos: f64 [njnt x 3],
    jnt_qposadr: i32 [njnt x 1],
    jnt_dofadr: i32 [njnt x 1],
    jnt_bodyid: i32 [njnt x 1],
    jnt_limited: u8 [njnt x 1],
    jnt_range: f64 [njnt x 2],
    dof_armature: f64 [nv x 1],
    dof_damping: f64 [nv x 1],
    geom_type: i32 [ngeom x 1],
    geom_contype: i32 [ngeom x 1],
    geom_conaffinity: i32 [ngeom x 1],
    geom_bodyid: i32 [ngeom x 1],
    geom_margin: f64 [ngeom x 1],
    geom_size: f64 [ngeom x 3],
    geom_rbound: f64 [ngeom x 1],
    geom_fluid: f64 [ngeom x sys::mjNFLUID as usize],
    geom_solref: f64 [ngeom x sys::mjNREF as usize],
    cam_fovy: f64 [ncam x 1],
    eq_type: i32 [neq x 1],
    eq_obj1id: i32 [neq x 1],
    eq_obj2id: i32 [neq x 1],
    eq_active: u8 [neq x 1],
    eq_data: f64 [neq x sys::mjNEQDATA as usize],
    actuator_trntype: i32 [nu x 1],
    actuator_trnid: i32 [nu x 2],
    actuator_ctrllimited: u8 [nu x 1],
    actuator_forcelimited: u8 [nu x 1],
    actuator_gainprm: f64 [nu x sys::mjNGAIN as usize],
    actuator_biasprm: f64 [nu x sys::mjNBIAS as usize],
    actuator_ctrlrange: f64 [nu x 2],
    actuator_forcerange: f64 [nu x 2],
    numeric_adr: i32 [nnumeric x 1],
    numeric_size: i32 [nnumeric x 1],
    numeric_data: f64 [nnumericdata x 1],
}

arrays_mut! {
    body_mass: f64 [nbody x 1],
    body_inertia: f64 [nbody x 3],
    geom_size: f64 [ngeom x 3],
    geom_rbound: f64 [ngeom x 1],
    geom_pos: f64 [ngeom x 3],
    geom_fluid: f64 [ngeom x sys::mjNFLUID as usize],
    geom_solref: f64 [ngeom x sys::mjNREF as usize],
    site_pos: f64 [nsite x 3],
    cam_pos: f64 [ncam x 3],
    cam_quat: f64 [ncam x 4],
    actuator_gainprm: f64 [nu x sys::mjNGAIN as usize],
    actuator_biasprm: f64 [nu x sys::mjNBIAS as usize],
    geom_contype: i32 [ngeom x 1],
    geom_conaffinity: i32 [ngeom x 1],
    eq_obj2id: i32 [neq x 1],
    eq_active: u8 [neq x 1],
    eq_data: f64 [neq x sys::mjNEQDATA as usize],
}

/// Row `i` of a table with `width` numbers per element.
fn row<T>(table: &[T], i: usize, width: usize) -> &[T] {
    &table[width * i..width * (i + 1)]
}

/// Row `i` of a table of `N`-wide rows, as an array.
fn fixed_row<const N: usize>(table: &[f64], i: usize) -> [f64; N] {
    std::array::from_fn(|k| table[N * i + k])
}

fn pair(table: &[f64], i: usize) -> (f64, f64) {
    (table[2 * i], table[2 * i + 1])
}

/// Where a model's fixed tail ([`Model::fixed_tail`]) begins.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FixedTail {
    /// Its first body; the bodies from here to the last are the tail's.
    pub first_body: usize,
    /// Its first geom; the geoms from here to the last are the tail's.
    pub first_geom: usize,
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
        let raw = unsafe { sys::bp_load_xml(c_path.as_ptr(), std::ptr::null(), err.ptr(), err.len()) };
        Model::loaded(raw, err, load_err)
    }

    /// Loads and compiles file `name` of `vfs`; its includes are looked up
    /// in `vfs` too. The error carries MuJoCo's message and the name.
    pub fn from_vfs(vfs: &super::Vfs, name: &str) -> Result<Model> {
        init()?;
        let load_err = |message: String| Error::Load {
            path: name.into(),
            message,
        };
        if !vfs.names().iter().any(|n| n == name) {
            return Err(load_err("no such file in the virtual file system".into()));
        }
        let c_name = CString::new(name).map_err(|_| load_err("name contains a NUL byte".into()))?;
        let mut err = ErrBuf::new();
        // SAFETY: `c_name` is a valid C string, `vfs` a live VFS borrowed for
        // the call and `err` a writable buffer of the length passed; the shim
        // returns NULL on any failure.
        let raw = unsafe { sys::bp_load_xml(c_name.as_ptr(), vfs.as_ptr(), err.ptr(), err.len()) };
        Model::loaded(raw, err, load_err)
    }

    fn loaded(raw: *mut sys::mjModel, err: ErrBuf, load_err: impl Fn(String) -> Error) -> Result<Model> {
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

    /// Overwrites every value of this model with `other`'s (`mj_copyModel`
    /// into this one), for models of the same layout: what a rollout's
    /// attach and release changed (the weld, the ball's collision masks)
    /// comes back without allocating a new model.
    pub fn copy_values_from(&mut self, other: &Model) -> Result<()> {
        // mj_copyModel frees its destination when the buffers' sizes differ:
        // refuse those before MuJoCo is called.
        if !self.same_layout(other) {
            return Err(Error::LayoutMismatch {
                what: "copying model values",
            });
        }
        // SAFETY: both models are valid and of the same sizes (checked
        // above), so MuJoCo copies into `self.raw`'s buffer in place; it is
        // ours exclusively (`&mut self`).
        let code = unsafe { sys::bp_copy_model_into(self.raw.as_ptr(), other.raw.as_ptr()) };
        check("mj_copyModel", code)
    }

    pub(crate) fn as_ptr(&self) -> *const sys::mjModel {
        self.raw.as_ptr()
    }

    pub(super) fn raw(&self) -> &sys::mjModel {
        // SAFETY: `raw` points to a live model owned by `self`.
        unsafe { self.raw.as_ref() }
    }

    /// For MuJoCo calls that write values into the model (`mj_setConst`).
    pub(super) fn raw_mut_ptr(&mut self) -> *mut sys::mjModel {
        self.raw.as_ptr()
    }

    fn arrays(&self) -> Arrays<'_> {
        Arrays(self.raw())
    }

    fn arrays_mut(&mut self) -> ArraysMut<'_> {
        // SAFETY: `raw` points to a live model owned by `self`, and `&mut self`
        // guarantees exclusive access. The view writes values, never sizes.
        ArraysMut(unsafe { self.raw.as_mut() })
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
        let index = i32::try_from(id.index()).ok()?;
        // SAFETY: valid model; mj_id2name returns NULL for an unnamed or
        // out-of-range element, otherwise a pointer into the model's names.
        let ptr = unsafe { sys::mj_id2name(self.as_ptr(), T::OBJ as i32, index) };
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

    /// Number of elements of an id's kind.
    pub fn count<T: ElementId>(&self) -> usize {
        let m = self.raw();
        let n = match T::OBJ {
            sys::mjtObj__mjOBJ_BODY => m.nbody,
            sys::mjtObj__mjOBJ_JOINT => m.njnt,
            sys::mjtObj__mjOBJ_GEOM => m.ngeom,
            sys::mjtObj__mjOBJ_SITE => m.nsite,
            sys::mjtObj__mjOBJ_CAMERA => m.ncam,
            sys::mjtObj__mjOBJ_ACTUATOR => m.nu,
            sys::mjtObj__mjOBJ_EQUALITY => m.neq,
            _ => 0,
        };
        n.max(0) as usize
    }

    /// `Ok(id)` if the id indexes an element of this model.
    pub fn check_id<T: ElementId>(&self, id: T) -> Result<T> {
        let count = self.count::<T>();
        if id.index() < count {
            Ok(id)
        } else {
            Err(Error::IndexOutOfRange {
                kind: T::KIND,
                index: id.index(),
                count,
            })
        }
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

    /// The simulation options that may change at run time.
    pub fn options(&self) -> Options {
        let o = &self.raw().opt;
        Options {
            timestep: o.timestep,
            gravity: o.gravity,
            wind: o.wind,
            density: o.density,
            viscosity: o.viscosity,
            // MuJoCo's compiler writes only valid codes; the fallbacks are
            // its defaults.
            integrator: self.integrator(),
            cone: Cone::from_raw(o.cone).unwrap_or(Cone::Pyramidal),
            impratio: o.impratio,
            tolerance: o.tolerance,
            iterations: o.iterations.max(0) as u32,
        }
    }

    /// Sets the run-time options after checking each value. No size changes,
    /// so this is sound while a simulation uses the model.
    pub fn set_options(&mut self, options: &Options) -> Result<()> {
        options.validate()?;
        // SAFETY: live model owned by `self`; `&mut self` makes the write
        // exclusive, and only plain numbers change.
        let o = unsafe { &mut self.raw.as_mut().opt };
        o.timestep = options.timestep;
        o.gravity = options.gravity;
        o.wind = options.wind;
        o.density = options.density;
        o.viscosity = options.viscosity;
        o.integrator = options.integrator.to_raw();
        o.cone = options.cone.to_raw();
        o.impratio = options.impratio;
        o.tolerance = options.tolerance;
        o.iterations = options.iterations as i32;
        Ok(())
    }

    /// Sets only the integrator (a step may choose it: see
    /// `plant::stepping`); cheaper than [`Self::set_options`].
    pub fn set_integrator(&mut self, integrator: Integrator) {
        // SAFETY: live model owned by `self`; `&mut self` makes the write
        // exclusive, and one plain number changes.
        unsafe { self.raw.as_mut().opt.integrator = integrator.to_raw() };
    }

    /// The integrator the next step uses.
    pub fn integrator(&self) -> Integrator {
        Integrator::from_raw(self.raw().opt.integrator).unwrap_or(Integrator::Euler)
    }

    /// Integration timestep in seconds.
    pub fn timestep(&self) -> f64 {
        self.raw().opt.timestep
    }
    /// Offscreen framebuffer size from `<visual><global offwidth offheight>`.
    pub fn offscreen_size(&self) -> (u32, u32) {
        let g = &self.raw().vis.global;
        (g.offwidth.max(0) as u32, g.offheight.max(0) as u32)
    }

    /// Vertical field of view of MuJoCo's free camera in degrees
    /// (`<visual><global fovy>`).
    pub fn free_camera_fovy(&self) -> f64 {
        self.raw().vis.global.fovy as f64
    }

    /// Near and far clipping distances in metres (`vis.map` × `stat.extent`).
    pub fn depth_range(&self) -> (f64, f64) {
        let m = self.raw();
        let extent = m.stat.extent;
        (m.vis.map.znear as f64 * extent, m.vis.map.zfar as f64 * extent)
    }

    /// Joint kind (`None` only for a code MuJoCo does not define).
    pub fn joint_kind(&self, j: JointId) -> Option<JointKind> {
        JointKind::from_raw(self.arrays().jnt_type()[j.index()])
    }
    /// Joint range, if the joint is limited.
    pub fn joint_range(&self, j: JointId) -> Option<(f64, f64)> {
        let a = self.arrays();
        (a.jnt_limited()[j.index()] != 0).then(|| pair(a.jnt_range(), j.index()))
    }
    /// Index of the joint's first coordinate in `qpos`.
    pub fn joint_qpos_adr(&self, j: JointId) -> usize {
        self.arrays().jnt_qposadr()[j.index()] as usize
    }
    /// Index of the joint's first degree of freedom in `qvel`.
    pub fn joint_dof_adr(&self, j: JointId) -> usize {
        self.arrays().jnt_dofadr()[j.index()] as usize
    }
    /// The body a joint moves.
    pub fn joint_body(&self, j: JointId) -> BodyId {
        BodyId::from_index(self.arrays().jnt_bodyid()[j.index()] as usize)
    }
    /// Joint damping and armature of the joint's first dof.
    pub fn joint_damping_armature(&self, j: JointId) -> (f64, f64) {
        let (a, dof) = (self.arrays(), self.joint_dof_adr(j));
        (a.dof_damping()[dof], a.dof_armature()[dof])
    }

    /// Parent of a body (the world is its own parent).
    pub fn body_parent(&self, b: BodyId) -> BodyId {
        BodyId::from_index(self.arrays().body_parentid()[b.index()] as usize)
    }
    /// Mass of a body in kg.
    pub fn body_mass(&self, b: BodyId) -> f64 {
        self.arrays().body_mass()[b.index()]
    }
    /// Principal moments of inertia of a body.
    pub fn body_inertia(&self, b: BodyId) -> [f64; 3] {
        fixed_row(self.arrays().body_inertia(), b.index())
    }
    /// The bodies of the kinematic trees that have no degree of freedom:
    /// fixed to the world, they never move.
    pub fn fixed_trees(&self) -> Vec<BodyId> {
        let a = self.arrays();
        let (roots, dofs) = (a.body_rootid(), a.body_dofnum());
        let moving = |root: i32| roots.iter().zip(dofs).any(|(&r, &n)| r == root && n > 0);
        (1..self.nbody())
            .filter(|&b| !moving(roots[b]))
            .map(BodyId::from_index)
            .collect()
    }
    /// Total mass of the subtree rooted at a body.
    pub fn subtree_mass(&self, b: BodyId) -> f64 {
        self.arrays().body_subtreemass()[b.index()]
    }

    /// The joint (or other transmission target) an actuator drives.
    pub fn actuator_joint(&self, a: ActuatorId) -> Option<JointId> {
        let arr = self.arrays();
        let trn = arr.actuator_trntype()[a.index()] as u32;
        let id = arr.actuator_trnid()[2 * a.index()];
        (trn == sys::mjtTrn__mjTRN_JOINT && id >= 0).then(|| JointId::from_index(id as usize))
    }
    /// Control range, if limited.
    pub fn actuator_ctrl_range(&self, a: ActuatorId) -> Option<(f64, f64)> {
        let arr = self.arrays();
        (arr.actuator_ctrllimited()[a.index()] != 0).then(|| pair(arr.actuator_ctrlrange(), a.index()))
    }
    /// Force (torque) range, if limited.
    pub fn actuator_force_range(&self, a: ActuatorId) -> Option<(f64, f64)> {
        let arr = self.arrays();
        (arr.actuator_forcelimited()[a.index()] != 0).then(|| pair(arr.actuator_forcerange(), a.index()))
    }
    /// Gain parameters (`gainprm[0]` is kp or kv for servos).
    pub fn actuator_gain(&self, a: ActuatorId) -> f64 {
        row(self.arrays().actuator_gainprm(), a.index(), sys::mjNGAIN as usize)[0]
    }

    /// Whether an actuator is a velocity servo (`<velocity>`: force =
    /// kv (ctrl − qvel)), whose ctrlrange is then a speed limit.
    pub fn actuator_is_velocity_servo(&self, a: ActuatorId) -> bool {
        let bias = row(self.arrays().actuator_biasprm(), a.index(), sys::mjNBIAS as usize);
        let kv = self.actuator_gain(a);
        kv > 0.0 && bias[0] == 0.0 && bias[1] == 0.0 && bias[2] == -kv
    }

    /// Vertical field of view of a camera in degrees.
    pub fn camera_fovy(&self, c: CameraId) -> f64 {
        self.arrays().cam_fovy()[c.index()]
    }

    /// Geom size parameters.
    pub fn geom_size(&self, g: GeomId) -> [f64; 3] {
        fixed_row(self.arrays().geom_size(), g.index())
    }
    pub fn geom_body(&self, g: GeomId) -> BodyId {
        BodyId::from_index(self.arrays().geom_bodyid()[g.index()] as usize)
    }
    /// Collision masks `(contype, conaffinity)`.
    pub fn geom_collision(&self, g: GeomId) -> (i32, i32) {
        let a = self.arrays();
        (a.geom_contype()[g.index()], a.geom_conaffinity()[g.index()])
    }
    /// Every geom's collision masks: `contype` and `conaffinity`.
    pub(crate) fn geom_masks(&self) -> (&[i32], &[i32]) {
        let a = self.arrays();
        (a.geom_contype(), a.geom_conaffinity())
    }
    /// Sets the collision masks of a geom. Does not change any array size.
    pub fn set_geom_collision(&mut self, g: GeomId, contype: i32, conaffinity: i32) {
        let mut a = self.arrays_mut();
        a.geom_contype()[g.index()] = contype;
        a.geom_conaffinity()[g.index()] = conaffinity;
    }
    /// The fluid-model parameters of a geom (`geom_fluid`, mjNFLUID numbers):
    /// `[0]` is 1 when the ellipsoid model is on, `[1..6]` its coefficients.
    pub fn geom_fluid(&self, g: GeomId) -> &[f64] {
        row(self.arrays().geom_fluid(), g.index(), sys::mjNFLUID as usize)
    }

    /// A geom's contact `solref` (2 numbers): `(timeconst, dampratio)` when
    /// the first is positive, the direct form `(-stiffness, -damping)` when
    /// both are negative.
    pub fn geom_solref(&self, g: GeomId) -> [f64; 2] {
        let r = row(self.arrays().geom_solref(), g.index(), sys::mjNREF as usize);
        [r[0], r[1]]
    }

    /// A geom's position in its body's frame.
    pub fn geom_offset(&self, g: GeomId) -> [f64; 3] {
        fixed_row(self.arrays().geom_pos(), g.index())
    }
    /// A site's position in its body's frame.
    pub fn site_offset(&self, s: SiteId) -> [f64; 3] {
        fixed_row(self.arrays().site_pos(), s.index())
    }
    /// A camera's position and orientation (w, x, y, z) in its body's frame.
    pub fn camera_mount(&self, c: CameraId) -> ([f64; 3], [f64; 4]) {
        let a = self.arrays();
        (
            fixed_row(a.cam_pos(), c.index()),
            fixed_row(a.cam_quat(), c.index()),
        )
    }

    /// Equality constraint kind (`None` only for a code MuJoCo does not define).
    pub fn equality_kind(&self, e: EqualityId) -> Option<EqualityKind> {
        EqualityKind::from_raw(self.arrays().eq_type()[e.index()])
    }
    /// The two bodies (or other objects, by kind) an equality joins.
    pub fn equality_objects(&self, e: EqualityId) -> (usize, usize) {
        let a = self.arrays();
        (
            a.eq_obj1id()[e.index()].max(0) as usize,
            a.eq_obj2id()[e.index()].max(0) as usize,
        )
    }
    /// Whether an equality constraint is active (kept in `mjModel` in 2.2.2).
    pub fn equality_active(&self, e: EqualityId) -> bool {
        self.arrays().eq_active()[e.index()] != 0
    }
    /// The constraint's `eq_data` (mjNEQDATA numbers).
    pub fn equality_data(&self, e: EqualityId) -> &[f64] {
        row(self.arrays().eq_data(), e.index(), sys::mjNEQDATA as usize)
    }
    pub(crate) fn set_equality(&mut self, e: EqualityId, active: bool, data: Option<&[f64]>) {
        let mut a = self.arrays_mut();
        a.eq_active()[e.index()] = u8::from(active);
        if let Some(data) = data {
            let w = sys::mjNEQDATA as usize;
            let dst = &mut a.eq_data()[w * e.index()..w * (e.index() + 1)];
            let n = data.len().min(w);
            dst[..n].copy_from_slice(&data[..n]);
        }
    }
    /// Points a weld's second object at `body`, which must be a body of this
    /// model: MuJoCo indexes its arrays with it unchecked.
    pub(crate) fn set_equality_body2(&mut self, e: EqualityId, body: BodyId) -> Result<()> {
        let body = self.check_id(body)?;
        self.arrays_mut().eq_obj2id()[e.index()] = body.index() as i32;
        Ok(())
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
        let a = self.arrays();
        let id = id as usize;
        let adr = a.numeric_adr()[id] as usize;
        let size = a.numeric_size()[id] as usize;
        Ok(&a.numeric_data()[adr..adr + size])
    }

    /// The fixed tail: the bodies at the end of the tree that are welded
    /// to the world (no joint between them and it) and own geoms, which a
    /// step may leave out while nothing can touch them
    /// ([`super::Simulation::step_without_fixed_tail`]). `None` if the last
    /// body moves or the tail has no geom.
    pub fn fixed_tail(&self) -> Option<FixedTail> {
        let a = self.arrays();
        let (weld, geoms) = (a.body_weldid(), a.body_geomnum());
        let first_body = (1..self.nbody()).rev().take_while(|&b| weld[b] == 0).last()?;
        let tail_geoms: usize = geoms[first_body..].iter().map(|&n| n as usize).sum();
        (tail_geoms > 0).then(|| FixedTail {
            first_body,
            // Geoms are numbered body by body, so the tail's are the last.
            first_geom: self.ngeom() - tail_geoms,
        })
    }

    /// Whether a body is welded to the world (it and its ancestors have no
    /// joint): MuJoCo never collides two such bodies' geoms.
    pub fn body_is_fixed(&self, b: BodyId) -> bool {
        self.arrays().body_weldid()[b.index()] == 0
    }

    /// A geom's bounding-sphere radius (m; 0 for a plane).
    pub fn geom_bounding_radius(&self, g: GeomId) -> f64 {
        self.arrays().geom_rbound()[g.index()]
    }

    /// Whether a geom is a plane (an infinite half-space to the collision
    /// test, whose bounding radius is 0).
    pub fn geom_is_plane(&self, g: GeomId) -> bool {
        self.arrays().geom_type()[g.index()] == sys::mjtGeom__mjGEOM_PLANE as i32
    }

    /// Whether a geom is a box (its size: the half-lengths).
    pub fn geom_is_box(&self, g: GeomId) -> bool {
        self.arrays().geom_type()[g.index()] == sys::mjtGeom__mjGEOM_BOX as i32
    }

    /// The distance (m) within which a geom's contacts are made.
    pub fn geom_margin(&self, g: GeomId) -> f64 {
        self.arrays().geom_margin()[g.index()]
    }

    /// A body's frame origin in its parent's frame.
    pub fn body_offset(&self, b: BodyId) -> [f64; 3] {
        fixed_row(self.arrays().body_pos(), b.index())
    }

    /// A joint's anchor in its body's frame.
    pub fn joint_offset(&self, j: JointId) -> [f64; 3] {
        fixed_row(self.arrays().jnt_pos(), j.index())
    }

    /// Whether two models have the same sizes (every size field of
    /// `mjModel`), so that state can be copied between their simulations.
    pub fn same_layout(&self, other: &Model) -> bool {
        let sizes = |m: &sys::mjModel| {
            [
                m.nq,
                m.nv,
                m.nu,
                m.na,
                m.nbody,
                m.njnt,
                m.ngeom,
                m.nsite,
                m.ncam,
                m.nlight,
                m.nmesh,
                m.nmeshvert,
                m.nmeshtexvert,
                m.nmeshface,
                m.nmeshgraph,
                m.nskin,
                m.nskinvert,
                m.nskintexvert,
                m.nskinface,
                m.nskinbone,
                m.nskinbonevert,
                m.nhfield,
                m.nhfielddata,
                m.ntex,
                m.ntexdata,
                m.nmat,
                m.npair,
                m.nexclude,
                m.neq,
                m.ntendon,
                m.nwrap,
                m.nsensor,
                m.nnumeric,
                m.nnumericdata,
                m.ntext,
                m.ntextdata,
                m.ntuple,
                m.ntupledata,
                m.nkey,
                m.nmocap,
                m.nuser_body,
                m.nuser_jnt,
                m.nuser_geom,
                m.nuser_site,
                m.nuser_cam,
                m.nuser_tendon,
                m.nuser_actuator,
                m.nuser_sensor,
                m.nnames,
                m.nM,
                m.nD,
                m.nemax,
                m.njmax,
                m.nconmax,
                m.nstack,
                m.nuserdata,
                m.nsensordata,
                m.nbuffer,
            ]
        };
        sizes(self.raw()) == sizes(other.raw())
    }

    /// The reference configuration `qpos0`.
    pub fn qpos0(&self) -> &[f64] {
        self.arrays().qpos0()
    }
}

/// Value setters for the world's per-episode parameters. None changes a
/// size; after mass or inertia changes, [`Simulation::set_constants`]
/// recomputes what MuJoCo derives from them.
///
/// [`Simulation::set_constants`]: super::Simulation::set_constants
impl Model {
    /// Mass (kg) and principal inertia (kg m²) of a body.
    pub fn set_body_inertial(&mut self, b: BodyId, mass: f64, inertia: [f64; 3]) -> Result<()> {
        let b = self.check_id(b)?;
        finite("body mass", &[mass])?;
        finite("body inertia", &inertia)?;
        let mut a = self.arrays_mut();
        a.body_mass()[b.index()] = mass;
        a.body_inertia()[3 * b.index()..3 * b.index() + 3].copy_from_slice(&inertia);
        Ok(())
    }
    /// Radius of a sphere geom, with its bounding radius (collision culling).
    pub fn set_sphere_radius(&mut self, g: GeomId, radius: f64) -> Result<()> {
        let g = self.check_id(g)?;
        finite("sphere radius", &[radius])?;
        let mut a = self.arrays_mut();
        a.geom_size()[3 * g.index()] = radius;
        a.geom_rbound()[g.index()] = radius;
        Ok(())
    }
    /// A geom's position in its body's frame (m).
    pub fn set_geom_offset(&mut self, g: GeomId, pos: [f64; 3]) -> Result<()> {
        let g = self.check_id(g)?;
        finite("geom position", &pos)?;
        self.arrays_mut().geom_pos()[3 * g.index()..3 * g.index() + 3].copy_from_slice(&pos);
        Ok(())
    }
    /// A site's position in its body's frame (m).
    pub fn set_site_offset(&mut self, s: SiteId, pos: [f64; 3]) -> Result<()> {
        let s = self.check_id(s)?;
        finite("site position", &pos)?;
        self.arrays_mut().site_pos()[3 * s.index()..3 * s.index() + 3].copy_from_slice(&pos);
        Ok(())
    }
    /// A camera's mount: position and unit quaternion (w, x, y, z) in its body's frame.
    pub fn set_camera_mount(&mut self, c: CameraId, pos: [f64; 3], quat: [f64; 4]) -> Result<()> {
        let c = self.check_id(c)?;
        finite("camera mount", &pos)?;
        finite("camera mount", &quat)?;
        let mut a = self.arrays_mut();
        a.cam_pos()[3 * c.index()..3 * c.index() + 3].copy_from_slice(&pos);
        a.cam_quat()[4 * c.index()..4 * c.index() + 4].copy_from_slice(&quat);
        Ok(())
    }
    /// The blunt drag coefficient of a geom's ellipsoid fluid model (`fluidcoef[0]`).
    pub fn set_blunt_drag(&mut self, g: GeomId, coefficient: f64) -> Result<()> {
        let g = self.check_id(g)?;
        finite("blunt drag", &[coefficient])?;
        // geom_fluid: [0] the model switch, then the five coefficients.
        self.arrays_mut().geom_fluid()[sys::mjNFLUID as usize * g.index() + 1] = coefficient;
        Ok(())
    }
    /// A geom's contact `solref` (see [`Model::geom_solref`]); read by the
    /// collision step, so it takes effect at the next step.
    pub fn set_geom_solref(&mut self, g: GeomId, solref: [f64; 2]) -> Result<()> {
        let g = self.check_id(g)?;
        finite("geom solref", &solref)?;
        let n = sys::mjNREF as usize;
        self.arrays_mut().geom_solref()[n * g.index()..n * g.index() + 2].copy_from_slice(&solref);
        Ok(())
    }
    /// The gain kv of a velocity servo (force = kv (ctrl − qvel)), with its bias.
    pub fn set_velocity_gain(&mut self, act: ActuatorId, kv: f64) -> Result<()> {
        let act = self.check_id(act)?;
        finite("velocity gain", &[kv])?;
        let (ng, nb) = (sys::mjNGAIN as usize, sys::mjNBIAS as usize);
        let mut a = self.arrays_mut();
        a.actuator_gainprm()[ng * act.index()] = kv;
        a.actuator_biasprm()[nb * act.index() + 2] = -kv;
        Ok(())
    }
}

fn finite(name: &'static str, values: &[f64]) -> Result<()> {
    match values.iter().find(|v| !v.is_finite()) {
        Some(v) => Err(Error::InvalidOption {
            name,
            value: *v,
            expected: "finite numbers",
        }),
        None => Ok(()),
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
