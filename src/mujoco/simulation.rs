//! A model together with its simulation state (`mjData*`).

use super::aabb::Aabb;
use super::ids::{BodyId, CameraId, ElementId, EqualityId, GeomId, JointId, SiteId};
use super::model::{EqualityKind, FixedTail, Integrator, Model, Options};
use super::{check, raw_slice, raw_slice_mut, sys};
use crate::error::{Error, Result};
use nalgebra::{Isometry3, Matrix3, Matrix3xX, Quaternion, Rotation3, Translation3, UnitQuaternion, Vector3};
use std::ptr::NonNull;

thread_local! {
    /// Wall time this thread spent inside `mj_step`, for profiling episodes.
    static STEP_NANOS: std::cell::Cell<u64> = const { std::cell::Cell::new(0) };
}

/// Seconds this thread has spent inside `mj_step` so far (all simulations).
pub fn step_seconds_on_this_thread() -> f64 {
    STEP_NANOS.with(|n| n.get()) as f64 * 1e-9
}

/// MuJoCo's warning kinds (`mjtWarning`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Warning {
    Inertia,
    ContactFull,
    ConstraintFull,
    VisualGeomFull,
    BadQpos,
    BadQvel,
    BadQacc,
    BadCtrl,
}

impl Warning {
    const ALL: [Warning; sys::mjtWarning__mjNWARNING as usize] = [
        Warning::Inertia,
        Warning::ContactFull,
        Warning::ConstraintFull,
        Warning::VisualGeomFull,
        Warning::BadQpos,
        Warning::BadQvel,
        Warning::BadQacc,
        Warning::BadCtrl,
    ];

    /// Warnings that mean the state diverged; a step that raises one fails.
    pub fn is_instability(self) -> bool {
        matches!(
            self,
            Warning::BadQpos | Warning::BadQvel | Warning::BadQacc | Warning::BadCtrl
        )
    }

    /// Warnings that mean MuJoCo dropped contacts or constraint rows for
    /// want of room (`njmax`, `nconmax`): the step's physics is then not the
    /// model's, so a step that raises one fails too.
    pub fn is_overflow(self) -> bool {
        matches!(self, Warning::ContactFull | Warning::ConstraintFull)
    }

    fn describe(self) -> &'static str {
        match self {
            Warning::Inertia => "(near) singular inertia matrix",
            Warning::ContactFull => "too many contacts",
            Warning::ConstraintFull => "too many constraints",
            Warning::VisualGeomFull => "too many visual geoms",
            Warning::BadQpos => "bad number in qpos",
            Warning::BadQvel => "bad number in qvel",
            Warning::BadQacc => "bad number in qacc",
            Warning::BadCtrl => "bad number in ctrl",
        }
    }
}

/// Read-only views of `mjData` arrays, each with the length `mjdata.h`
/// documents for it, in sizes of the model the data was made for.
struct Arrays<'a> {
    m: &'a sys::mjModel,
    d: &'a sys::mjData,
}
/// Mutable views of the state arrays a caller may write.
struct ArraysMut<'a> {
    m: &'a sys::mjModel,
    d: &'a mut sys::mjData,
}

macro_rules! arrays {
    ($( $field:ident : $ty:ty [ $rows:ident x $width:expr ] ),* $(,)?) => {
        impl<'a> Arrays<'a> {
            $(
                fn $field(&self) -> &'a [$ty] {
                    // SAFETY: mjdata.h documents this field's length as the
                    // rows × width in the table, in sizes of the model
                    // `mj_makeData` was given, which is `m`; the data lives
                    // as long as the `Simulation` borrowed for `'a` and is
                    // only written through `&mut Simulation`.
                    unsafe { raw_slice(self.d.$field, self.m.$rows, $width) }
                }
            )*
        }
    };
}

macro_rules! arrays_mut {
    ($( $field:ident : $ty:ty [ $rows:ident x $width:expr ] ),* $(,)?) => {
        impl<'a> ArraysMut<'a> {
            $(
                fn $field(self) -> &'a mut [$ty] {
                    // SAFETY: as in `Arrays`; the view holds the only
                    // reference to the data for `'a`.
                    unsafe { raw_slice_mut(self.d.$field, self.m.$rows, $width) }
                }
            )*
        }
    };
}

arrays! {
    qpos: f64 [nq x 1],
    qvel: f64 [nv x 1],
    qacc: f64 [nv x 1],
    ctrl: f64 [nu x 1],
    act: f64 [na x 1],
    actuator_force: f64 [nu x 1],
    contact: sys::mjContact [nconmax x 1],
    xpos: f64 [nbody x 3],
    xquat: f64 [nbody x 4],
    cvel: f64 [nbody x 6],
    subtree_com: f64 [nbody x 3],
    site_xpos: f64 [nsite x 3],
    site_xmat: f64 [nsite x 9],
    geom_xpos: f64 [ngeom x 3],
    geom_xmat: f64 [ngeom x 9],
    cam_xpos: f64 [ncam x 3],
    cam_xmat: f64 [ncam x 9],
    xanchor: f64 [njnt x 3],
    xaxis: f64 [njnt x 3],
}

arrays_mut! {
    qpos: f64 [nq x 1],
    qvel: f64 [nv x 1],
    ctrl: f64 [nu x 1],
}

fn vec3(table: &[f64], i: usize) -> Vector3<f64> {
    Vector3::from_row_slice(&table[3 * i..3 * i + 3])
}

fn mat3(table: &[f64], i: usize) -> Matrix3<f64> {
    Matrix3::from_row_slice(&table[9 * i..9 * i + 9])
}

fn pose(pos: Vector3<f64>, mat: Matrix3<f64>) -> Isometry3<f64> {
    let rot = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(mat));
    Isometry3::from_parts(Translation3::from(pos), rot)
}

/// What a step may leave out ([`Simulation::step_leaving_out`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct LeftOut<'a> {
    /// The model's fixed tail ([`Model::fixed_tail`]).
    pub fixed_tail: bool,
    /// MuJoCo's collision test.
    pub collisions: bool,
    /// These geoms from the collision test (their masks cleared for the
    /// step).
    pub geoms: &'a [GeomId],
}

impl LeftOut<'_> {
    /// The whole step.
    pub const NOTHING: LeftOut<'static> = LeftOut {
        fixed_tail: false,
        collisions: false,
        geoms: &[],
    };
}

/// An owned model and its state. Model fields that an episode changes
/// (equality activation and data, collision masks, options) are mutated only
/// through `&mut self`, so they never change under a running step.
///
/// The model can be read, and its run-time values changed through
/// setters that keep every size:
///
/// ```no_run
/// # use beerpong::mujoco::Simulation;
/// let mut sim = Simulation::from_xml("mjcf/scene.xml").unwrap();
/// let nq = sim.model().nq();
/// let mut options = sim.options();
/// options.density = 0.0;
/// sim.set_options(&options).unwrap();
/// assert_eq!(sim.qpos().len(), nq);
/// ```
///
/// but it can never be replaced or resized, since the `mjData` was
/// allocated for its sizes. This does not compile:
///
/// ```compile_fail,E0599
/// # use beerpong::mujoco::{Model, Simulation};
/// let mut sim = Simulation::from_xml("mjcf/scene.xml").unwrap();
/// let bigger = Model::from_xml("mjcf/scene_pingpong.xml").unwrap();
/// *sim.model_mut() = bigger;
/// ```
///
/// nor does swapping it through the shared reference:
///
/// ```compile_fail,E0308
/// # use beerpong::mujoco::{Model, Simulation};
/// let mut sim = Simulation::from_xml("mjcf/scene.xml").unwrap();
/// let mut bigger = Model::from_xml("mjcf/scene_pingpong.xml").unwrap();
/// std::mem::swap(sim.model(), &mut bigger);
/// ```
pub struct Simulation {
    model: Model,
    data: NonNull<sys::mjData>,
    /// Warning counters already reported, to log each kind once.
    seen_warnings: [i32; Warning::ALL.len()],
    /// Set when a MuJoCo error abandoned a call half-way.
    poisoned: bool,
    /// The model's fixed tail, if it has one ([`Model::fixed_tail`]).
    tail: Option<FixedTail>,
    /// The bounds of the tail's geoms as the data holds them, `None` until
    /// a whole step or `mj_forward` has placed them since the model or the
    /// data last changed other than by stepping.
    tail_bounds: Option<Aabb>,
    /// Whether the frames (`xpos`, `geom_xpos`, ...) are those of the state
    /// or of the state the last step started from: false from a write to
    /// `qpos` until the next step or `mj_forward`.
    frames_current: bool,
    /// How many times the model's values may have changed (a caller that
    /// derives something from them knows when to derive it again).
    model_changes: u64,
    /// The collision masks of a step that leaves geoms out of the test
    /// (`contype`, `conaffinity`; empty until one does).
    step_masks: (Vec<i32>, Vec<i32>),
}

// SAFETY: the `mjData` is owned exclusively by this value and has no thread
// affinity; all writes need `&mut self`.
unsafe impl Send for Simulation {}
// SAFETY: `&self` methods only read the model and the data.
unsafe impl Sync for Simulation {}

impl Simulation {
    /// Allocates the state for `model` and resets it to the reference pose.
    pub fn new(model: Model) -> Result<Simulation> {
        let mut out = std::ptr::null_mut();
        // SAFETY: valid model; `out` receives a new mjData that we own.
        let code = unsafe { sys::bp_make_data(model.as_ptr(), &mut out) };
        check("mj_makeData", code)?;
        let data = NonNull::new(out).ok_or_else(|| Error::Mujoco {
            call: "mj_makeData",
            message: "returned NULL".into(),
        })?;
        let tail = model.fixed_tail();
        let mut sim = Simulation {
            model,
            data,
            seen_warnings: [0; Warning::ALL.len()],
            poisoned: false,
            tail,
            tail_bounds: None,
            frames_current: false,
            model_changes: 0,
            step_masks: Default::default(),
        };
        sim.forward()?;
        Ok(sim)
    }

    /// Loads a model file and creates its simulation.
    pub fn from_xml(path: impl AsRef<std::path::Path>) -> Result<Simulation> {
        Simulation::new(Model::from_xml(path)?)
    }

    /// A deep copy of model and state, e.g. for a planning rollout.
    pub fn try_clone(&self) -> Result<Simulation> {
        self.ensure_valid()?;
        let mut copy = Simulation::new(self.model.try_clone()?)?;
        copy.copy_state_from(self)?;
        Ok(copy)
    }

    /// Copies the full state (`mj_copyData`) from a simulation of a model with
    /// the same layout.
    pub fn copy_state_from(&mut self, other: &Simulation) -> Result<()> {
        if !self.model.same_layout(&other.model) {
            return Err(Error::LayoutMismatch {
                what: "copying simulation state",
            });
        }
        other.ensure_valid()?;
        // SAFETY: both data blocks are valid and were allocated for models of
        // identical sizes (checked above); `self.data` is exclusively ours.
        let code = unsafe { sys::bp_copy_data(self.data.as_ptr(), self.model.as_ptr(), other.data.as_ptr()) };
        self.poisoned = code != 0;
        self.tail_bounds = None;
        self.frames_current = other.frames_current;
        check("mj_copyData", code)?;
        self.seen_warnings = other.seen_warnings;
        Ok(())
    }

    /// Makes this simulation a copy of `other` (same layout) in place: its
    /// model's values and its full state, without allocating. Stepping
    /// both on from here gives the same steps bit for bit.
    pub fn copy_from(&mut self, other: &Simulation) -> Result<()> {
        self.model_changes += 1;
        self.model.copy_values_from(&other.model)?;
        self.copy_state_from(other)
    }

    /// The model (read-only: see the type's documentation).
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The run-time options of the model.
    pub fn options(&self) -> Options {
        self.model.options()
    }

    /// Changes the run-time options (timestep, gravity, air, integrator, ...)
    /// after checking them; see [`Options`] for which fields and why.
    pub fn set_options(&mut self, options: &Options) -> Result<()> {
        self.model.set_options(options)
    }

    /// Chooses the integrator of the next steps.
    pub fn set_integrator(&mut self, integrator: Integrator) {
        self.model.set_integrator(integrator)
    }

    /// The model, for value changes that keep every size (the world's
    /// per-episode parameters: masses, radii, offsets, gains); a change of
    /// mass or inertia needs [`Self::set_constants`] afterwards.
    pub fn model_values(&mut self) -> ModelValues<'_> {
        // A value may move or resize a geom of the tail.
        self.tail_bounds = None;
        self.model_changes += 1;
        ModelValues(&mut self.model)
    }

    /// Recomputes the constants MuJoCo derives from masses and inertias at
    /// the reference pose (`mj_setConst`, which poses the data at `qpos0`);
    /// the state (positions, velocities, time) is put back, then the
    /// kinematics recomputed.
    pub fn set_constants(&mut self) -> Result<()> {
        self.ensure_valid()?;
        let (qpos, qvel, time) = (self.qpos().to_vec(), self.qvel().to_vec(), self.time());
        // SAFETY: model and data belong together; `&mut self` makes the
        // access exclusive; mj_setConst writes values only.
        let code = unsafe { sys::bp_set_const(self.model.raw_mut_ptr(), self.data.as_ptr()) };
        self.poisoned = code != 0;
        check("mj_setConst", code)?;
        self.qpos_mut().copy_from_slice(&qpos);
        self.qvel_mut().copy_from_slice(&qvel);
        self.set_time(time);
        self.forward()
    }

    /// Sets the collision masks of a geom of this model.
    pub fn set_geom_collision(&mut self, g: GeomId, contype: i32, conaffinity: i32) -> Result<()> {
        let g = self.model.check_id(g)?;
        self.model.set_geom_collision(g, contype, conaffinity);
        Ok(())
    }

    pub(crate) fn data_ptr(&self) -> *const sys::mjData {
        self.data.as_ptr()
    }

    fn data(&self) -> &sys::mjData {
        // SAFETY: `data` is a live mjData owned by `self`.
        unsafe { self.data.as_ref() }
    }

    fn arrays(&self) -> Arrays<'_> {
        Arrays {
            m: self.model.raw(),
            d: self.data(),
        }
    }

    fn arrays_mut(&mut self) -> ArraysMut<'_> {
        ArraysMut {
            m: self.model.raw(),
            // SAFETY: `data` is a live mjData owned by `self`; `&mut self`
            // makes this the only reference to it.
            d: unsafe { self.data.as_mut() },
        }
    }

    fn ensure_valid(&self) -> Result<()> {
        if self.poisoned {
            Err(Error::Poisoned)
        } else {
            Ok(())
        }
    }

    /// Advances the simulation by one timestep (`mj_step`). Fails on a MuJoCo
    /// error or when MuJoCo reports the state diverged (NaN or huge values in
    /// qpos/qvel/qacc/ctrl); MuJoCo then has already reset the state.
    pub fn step(&mut self) -> Result<()> {
        self.step_leaving_out(LeftOut::NOTHING)
    }

    /// [`Self::step`] leaving out the fixed tail ([`Model::fixed_tail`]):
    /// for the caller to use only while nothing can touch the tail's geoms
    /// within the step ([`Self::fixed_tail_bounds`]). The tail owns no
    /// degree of freedom, so all else is the whole step's bit for bit; the
    /// tail's frames stay where the last whole step or `mj_forward` put
    /// them, which is where they are. A whole step is taken instead if
    /// those are not known ([`Self::fixed_tail_bounds`] is `None`).
    pub fn step_without_fixed_tail(&mut self) -> Result<()> {
        self.step_leaving_out(LeftOut {
            fixed_tail: true,
            ..LeftOut::NOTHING
        })
    }

    /// [`Self::step`] leaving out what `out` names: the fixed tail (as
    /// [`Self::step_without_fixed_tail`]) and the collision test, for the
    /// caller to leave out only where no two geoms can touch within the
    /// step, so that the test would find no contact (the step is then the
    /// whole one's bit for bit: MuJoCo makes its constraints from the
    /// contacts found, and there are none either way). The model's own
    /// contact flag is not changed. Likewise `out.geoms`, for the caller to
    /// name only geoms that nothing can touch within the step: MuJoCo then
    /// neither bounds them nor pairs them, and finds the same contacts.
    pub fn step_leaving_out(&mut self, out: LeftOut) -> Result<()> {
        let tail = self.tail.filter(|_| out.fixed_tail && self.tail_bounds.is_some());
        let masked = !out.collisions && !out.geoms.is_empty();
        if masked {
            let (contype, conaffinity) = self.model.geom_masks();
            let (t, a) = &mut self.step_masks;
            t.clear();
            t.extend_from_slice(contype);
            a.clear();
            a.extend_from_slice(conaffinity);
            for g in out.geoms {
                let g = self.model.check_id(*g)?.index();
                (t[g], a[g]) = (0, 0);
            }
        }
        self.step_cut(tail, !out.collisions, masked)
    }

    /// One step, timed, leaving out `tail` if given and the collision test
    /// unless `test_collisions`, with the masks of `step_masks` if
    /// `masked`; then the tail's bounds placed if they are not known, and
    /// MuJoCo's warnings checked.
    fn step_cut(&mut self, tail: Option<FixedTail>, test_collisions: bool, masked: bool) -> Result<()> {
        self.ensure_valid()?;
        let (m, d) = (self.model.as_ptr(), self.data.as_ptr());
        let (nbody, ngeom) = match tail {
            Some(t) => (t.first_body, t.first_geom),
            None => (self.model.nbody(), self.model.ngeom()),
        };
        let start = std::time::Instant::now();
        let (contype, conaffinity) = match masked {
            true => (self.step_masks.0.as_ptr(), self.step_masks.1.as_ptr()),
            false => (std::ptr::null(), std::ptr::null()),
        };
        // SAFETY: model and data are valid and belong together; exclusive
        // access; a tail's counts are the model's own, cut at its fixed tail;
        // the masks, where given, hold one number a geom of the model and
        // live through the call.
        let code = unsafe {
            if tail.is_none() && test_collisions && !masked {
                sys::bp_step(m, d)
            } else {
                let (nb, ng, c) = (nbody as i32, ngeom as i32, i32::from(test_collisions));
                sys::bp_step_leaving_out(m, d, nb, ng, c, contype, conaffinity)
            }
        };
        STEP_NANOS.with(|n| n.set(n.get() + start.elapsed().as_nanos() as u64));
        self.poisoned = code != 0;
        check("mj_step", code)?;
        self.frames_current = true;
        self.place_tail_bounds();
        self.check_warnings()
    }

    /// Whether the frames are those of the state, or of the state the last
    /// step started from (false after a write to `qpos` until the next step
    /// or [`Self::forward`]).
    pub fn frames_current(&self) -> bool {
        self.frames_current
    }

    /// How many times the model's values may have changed
    /// ([`Self::model_values`], [`Self::copy_from`]).
    pub fn model_changes(&self) -> u64 {
        self.model_changes
    }

    /// Where the fixed tail's geoms are: the box around their bounding
    /// spheres, as the last whole step or `mj_forward` placed them. `None`
    /// without a tail, or after a change to the model's values or the data
    /// that no whole step has followed yet.
    pub fn fixed_tail_bounds(&self) -> Option<Aabb> {
        self.tail_bounds
    }

    fn place_tail_bounds(&mut self) {
        let Some(tail) = self.tail.filter(|_| self.tail_bounds.is_none()) else {
            return;
        };
        let a = self.arrays();
        let spheres = (tail.first_geom..self.model.ngeom()).map(|g| {
            let radius = self.model.geom_bounding_radius(GeomId::from_index(g));
            (vec3(a.geom_xpos(), g), radius)
        });
        self.tail_bounds = Aabb::around_spheres(spheres);
    }

    /// Steps `n` times, stopping at the first error.
    pub fn step_n(&mut self, n: usize) -> Result<()> {
        (0..n).try_for_each(|_| self.step())
    }

    /// Recomputes all derived quantities for the current state (`mj_forward`).
    pub fn forward(&mut self) -> Result<()> {
        self.ensure_valid()?;
        // SAFETY: as in `step`.
        let code = unsafe { sys::bp_forward(self.model.as_ptr(), self.data.as_ptr()) };
        self.poisoned = code != 0;
        check("mj_forward", code)?;
        self.frames_current = true;
        self.place_tail_bounds();
        self.check_warnings()
    }

    /// Resets the state to the model's reference configuration and
    /// recomputes kinematics: every array of `mjData` zeroed first
    /// (`mj_resetDataDebug`), so that nothing a run left (the solver's
    /// last iterates) seeds the next. Also clears an
    /// earlier MuJoCo error.
    pub fn reset(&mut self) -> Result<()> {
        // SAFETY: as in `step`; the reset also resets MuJoCo's stack pointer.
        let code = unsafe { sys::bp_reset_data(self.model.as_ptr(), self.data.as_ptr()) };
        check("mj_resetData", code)?;
        self.poisoned = false;
        self.tail_bounds = None;
        self.seen_warnings = [0; Warning::ALL.len()];
        self.forward()
    }

    fn check_warnings(&mut self) -> Result<()> {
        for (i, kind) in Warning::ALL.iter().copied().enumerate() {
            let stat = self.data().warning[i];
            if stat.number > self.seen_warnings[i] {
                let first = self.seen_warnings[i] == 0;
                self.seen_warnings[i] = stat.number;
                if kind.is_instability() {
                    return Err(Error::Instability {
                        time: self.time(),
                        warning: kind.describe(),
                        info: stat.lastinfo,
                    });
                }
                if kind.is_overflow() {
                    return Err(Error::SizeExceeded {
                        time: self.time(),
                        warning: kind.describe(),
                        limit: stat.lastinfo,
                    });
                }
                if first {
                    log::warn!(
                        "MuJoCo warning at t = {:.4} s: {} (index {})",
                        self.time(),
                        kind.describe(),
                        stat.lastinfo
                    );
                }
            }
        }
        Ok(())
    }

    /// How often MuJoCo raised a warning of this kind since the last reset.
    pub fn warning_count(&self, kind: Warning) -> i32 {
        let i = Warning::ALL.iter().position(|k| *k == kind).unwrap_or(0);
        self.data().warning[i].number
    }

    /// Simulation time in seconds.
    pub fn time(&self) -> f64 {
        self.data().time
    }
    /// Sets the simulation clock (e.g. to align a planning copy with the world).
    pub fn set_time(&mut self, t: f64) {
        // SAFETY: `data` is owned by `self`; `&mut self` makes the write exclusive.
        unsafe { self.data.as_mut().time = t }
    }
    pub fn qpos(&self) -> &[f64] {
        self.arrays().qpos()
    }
    pub fn qpos_mut(&mut self) -> &mut [f64] {
        self.frames_current = false;
        self.arrays_mut().qpos()
    }
    pub fn qvel(&self) -> &[f64] {
        self.arrays().qvel()
    }
    pub fn qvel_mut(&mut self) -> &mut [f64] {
        self.arrays_mut().qvel()
    }
    pub fn qacc(&self) -> &[f64] {
        self.arrays().qacc()
    }
    pub fn ctrl(&self) -> &[f64] {
        self.arrays().ctrl()
    }
    pub fn ctrl_mut(&mut self) -> &mut [f64] {
        self.arrays_mut().ctrl()
    }
    pub fn act(&self) -> &[f64] {
        self.arrays().act()
    }
    /// Force each actuator applies (after clamping to `forcerange`).
    pub fn actuator_force(&self) -> &[f64] {
        self.arrays().actuator_force()
    }
    /// Number of active contacts.
    pub fn ncon(&self) -> usize {
        self.data().ncon.max(0) as usize
    }
    /// The two geoms of each active contact.
    pub fn contact_geoms(&self) -> Vec<(GeomId, GeomId)> {
        use super::ids::ElementId;
        let contacts = self.arrays().contact();
        contacts[..self.ncon().min(contacts.len())]
            .iter()
            .map(|c| {
                (
                    GeomId::from_index(c.geom1 as usize),
                    GeomId::from_index(c.geom2 as usize),
                )
            })
            .collect()
    }

    /// World position of a body frame (`xpos`).
    pub fn body_position(&self, b: BodyId) -> Vector3<f64> {
        vec3(self.arrays().xpos(), b.index())
    }
    /// World orientation of a body frame (`xquat`).
    pub fn body_quat(&self, b: BodyId) -> UnitQuaternion<f64> {
        let s = &self.arrays().xquat()[4 * b.index()..4 * b.index() + 4];
        UnitQuaternion::from_quaternion(Quaternion::new(s[0], s[1], s[2], s[3]))
    }
    /// World pose of a body frame.
    pub fn body_pose(&self, b: BodyId) -> Isometry3<f64> {
        Isometry3::from_parts(Translation3::from(self.body_position(b)), self.body_quat(b))
    }
    /// World linear velocity of a body frame's origin (from `cvel`).
    pub fn body_velocity(&self, b: BodyId) -> Vector3<f64> {
        // cvel is (angular, linear) at the subtree centre of mass of the root;
        // shift the linear part to the body origin.
        let a = self.arrays();
        let c = &a.cvel()[6 * b.index()..6 * b.index() + 6];
        let w = Vector3::new(c[0], c[1], c[2]);
        let v = Vector3::new(c[3], c[4], c[5]);
        let mut root = b;
        while self.model.body_parent(root).index() != 0 {
            root = self.model.body_parent(root);
        }
        let com = vec3(a.subtree_com(), root.index());
        v + w.cross(&(self.body_position(b) - com))
    }
    /// World pose of a site.
    pub fn site_pose(&self, s: SiteId) -> Isometry3<f64> {
        let a = self.arrays();
        pose(vec3(a.site_xpos(), s.index()), mat3(a.site_xmat(), s.index()))
    }
    /// World position of a geom's centre (`geom_xpos`: where the last step
    /// or `mj_forward` placed it, at the state that step started from).
    pub fn geom_position(&self, g: GeomId) -> Vector3<f64> {
        vec3(self.arrays().geom_xpos(), g.index())
    }
    /// A geom's world orientation (`geom_xmat`; a plane's normal is its z
    /// axis).
    pub fn geom_rotation(&self, g: GeomId) -> Matrix3<f64> {
        mat3(self.arrays().geom_xmat(), g.index())
    }
    /// World pose of a geom.
    pub fn geom_pose(&self, g: GeomId) -> Isometry3<f64> {
        let a = self.arrays();
        pose(vec3(a.geom_xpos(), g.index()), mat3(a.geom_xmat(), g.index()))
    }
    /// World position and rotation matrix of a camera (`cam_xpos`, `cam_xmat`);
    /// the camera looks along its −Z axis with +Y up in the image.
    pub fn camera_frame(&self, c: CameraId) -> (Vector3<f64>, Matrix3<f64>) {
        let a = self.arrays();
        (vec3(a.cam_xpos(), c.index()), mat3(a.cam_xmat(), c.index()))
    }
    /// World pose of a camera.
    pub fn camera_pose(&self, c: CameraId) -> Isometry3<f64> {
        let (p, m) = self.camera_frame(c);
        pose(p, m)
    }
    /// World position of a joint's anchor (`xanchor`).
    pub fn joint_anchor(&self, j: JointId) -> Vector3<f64> {
        vec3(self.arrays().xanchor(), j.index())
    }
    /// World direction of a joint's axis (`xaxis`).
    pub fn joint_axis(&self, j: JointId) -> Vector3<f64> {
        vec3(self.arrays().xaxis(), j.index())
    }

    /// Translational and rotational Jacobians (3 × nv each) of a site.
    pub fn site_jacobian(&mut self, s: SiteId) -> Result<(Matrix3xX<f64>, Matrix3xX<f64>)> {
        self.ensure_valid()?;
        let s = self.model.check_id(s)?;
        let nv = self.model.nv();
        let mut jacp = vec![0.0; 3 * nv];
        let mut jacr = vec![0.0; 3 * nv];
        // SAFETY: buffers hold 3*nv numbers each as mj_jacSite requires; the
        // site index is in range (checked above).
        let code = unsafe {
            sys::bp_jac_site(
                self.model.as_ptr(),
                self.data.as_ptr(),
                jacp.as_mut_ptr(),
                jacr.as_mut_ptr(),
                s.index() as i32,
            )
        };
        check("mj_jacSite", code)?;
        // MuJoCo writes row-major 3 × nv.
        Ok((Matrix3xX::from_row_slice(&jacp), Matrix3xX::from_row_slice(&jacr)))
    }

    /// Switches a weld constraint on with `body` as its second body, holding
    /// it at its current pose relative to the first body: the relative pose is
    /// written into `eq_data` (anchor 0, relpos, relquat, torquescale 1).
    pub fn weld_attach(&mut self, eq: EqualityId, body: BodyId) -> Result<()> {
        let eq = self.model.check_id(eq)?;
        let body = self.model.check_id(body)?;
        let kind = self.model.equality_kind(eq);
        if kind != Some(EqualityKind::Weld) {
            return Err(Error::WrongEqualityKind {
                name: self.model.name(eq).unwrap_or("?").to_owned(),
                expected: EqualityKind::Weld.name(),
                found: kind.map_or("constraint of unknown kind", EqualityKind::name),
            });
        }
        // Kinematics after mj_step describe the state before integration:
        // bring them up to date so the stored pose is the current one.
        self.forward()?;
        let (body1, _) = self.model.equality_objects(eq);
        let b1 = <BodyId as super::ids::ElementId>::from_index(body1);
        let rel = self.body_pose(b1).inverse() * self.body_pose(body);
        let t = rel.translation.vector;
        let q = rel.rotation.into_inner();
        let data = [0.0, 0.0, 0.0, t.x, t.y, t.z, q.w, q.i, q.j, q.k, 1.0];
        self.model.set_equality_body2(eq, body)?;
        self.model.set_equality(eq, true, Some(&data));
        self.forward()
    }

    /// Switches an equality constraint off.
    pub fn weld_release(&mut self, eq: EqualityId) -> Result<()> {
        let eq = self.model.check_id(eq)?;
        self.model.set_equality(eq, false, None);
        Ok(())
    }

    /// Switches a weld off and points it back at `body` with `data` (its
    /// `eq_data` as compiled, [`Model::equality_data`]): a reset model
    /// keeps nothing of the last weld it made.
    pub fn weld_restore(&mut self, eq: EqualityId, body: BodyId, data: &[f64]) -> Result<()> {
        let eq = self.model.check_id(eq)?;
        self.model.set_equality_body2(eq, body)?;
        self.model.set_equality(eq, false, Some(data));
        Ok(())
    }
}

/// Mutable access to a simulation's model limited to the value setters that
/// keep every size: it cannot replace the model.
pub struct ModelValues<'a>(&'a mut Model);

impl ModelValues<'_> {
    pub fn set_body_inertial(&mut self, b: BodyId, mass: f64, inertia: [f64; 3]) -> Result<()> {
        self.0.set_body_inertial(b, mass, inertia)
    }
    pub fn set_sphere_radius(&mut self, g: GeomId, radius: f64) -> Result<()> {
        self.0.set_sphere_radius(g, radius)
    }
    pub fn set_geom_offset(&mut self, g: GeomId, pos: [f64; 3]) -> Result<()> {
        self.0.set_geom_offset(g, pos)
    }
    pub fn set_site_offset(&mut self, s: SiteId, pos: [f64; 3]) -> Result<()> {
        self.0.set_site_offset(s, pos)
    }
    pub fn set_camera_mount(&mut self, c: CameraId, pos: [f64; 3], quat: [f64; 4]) -> Result<()> {
        self.0.set_camera_mount(c, pos, quat)
    }
    pub fn set_blunt_drag(&mut self, g: GeomId, coefficient: f64) -> Result<()> {
        self.0.set_blunt_drag(g, coefficient)
    }
    pub fn set_velocity_gain(&mut self, a: super::ids::ActuatorId, kv: f64) -> Result<()> {
        self.0.set_velocity_gain(a, kv)
    }
    pub fn set_geom_solref(&mut self, g: GeomId, solref: [f64; 2]) -> Result<()> {
        self.0.set_geom_solref(g, solref)
    }
}

impl Drop for Simulation {
    fn drop(&mut self) {
        let d = self.data();
        // What sizes `<size njmax nconmax>` and the stack need (mjcf/common.xml).
        log::debug!(
            "mjData high-water marks: {} constraint rows, {} contacts, {} stack numbers",
            d.maxuse_efc,
            d.maxuse_con,
            d.maxuse_stack
        );
        // SAFETY: we own the data; the model outlives this call (dropped after).
        unsafe { sys::mj_deleteData(self.data.as_ptr()) }
    }
}

impl std::fmt::Debug for Simulation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Simulation")
            .field("model", &self.model)
            .field("time", &self.time())
            .finish()
    }
}
