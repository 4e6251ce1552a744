//! Which integrator a step uses. RK4 at 1 ms follows a ball's flight to
//! 1e-9 m of an independent integration (`tests/physics.rs`), and the
//! arm's fastest servo (wrist 3: kv 10 N m s/rad on 0.03 kg m² of armature,
//! a 3 ms time constant) to a small fraction of its lag; semi-implicit
//! Euler, MuJoCo's default, drops a flying ball by ½·g·dt·t (3.4 mm over a
//! 0.7 s flight) and integrates that servo's velocity feedback explicitly
//! (10 % off its lag per step), but costs a quarter of RK4 (one force
//! evaluation a step, not four; `mujoco-testspeed`: 3.5–4× the steps a
//! second). Measured: an arm swinging under Euler released 0.4 % slower
//! than under RK4 in one drawn world, enough to move a rim bounce.
//!
//! So a scene steps with its model's integrator while a ball is in play,
//! that is held by the hand (from the grasp through the lift, the wind-up
//! and the swing) or loose (let go, flying, bouncing, settling), and with
//! Euler only while every ball lies still and the hand is empty (the
//! latency test, the calibration, the look and the reach), where no
//! motion of the arm reaches a ball.
//!
//! Whether a ball is loose follows events, not a speed threshold alone: a
//! ball let go, placed or given a velocity is loose until it has lain
//! still for [`STILL_STEPS`] steps; then it rests until it is let go or
//! placed again, or something knocks it faster than [`KNOCKED_SPEED`]. The
//! fingers closing on a resting ball push it at millimetres a second, and a
//! threshold there would switch integrators on a whim of the contact (a
//! world-only change of the air would then change the grasp's tick).

use crate::mujoco::{Aabb, Integrator};
use nalgebra::Vector3;

/// Whether a step may leave the rack out.
///
/// The cups are fixed bodies at the end of the world's tree (its fixed
/// tail), and only a ball can touch them (every other moving geom's
/// collision mask rules them out, [`only_balls_reach`]). While every ball is
/// clear of them ([`clear_of`]), a step leaves them out
/// ([`crate::mujoco::Simulation::step_without_fixed_tail`]): MuJoCo then
/// neither places their geoms again nor bounds and sorts them for the
/// collision test, a third of a step's work (132 of the six-cup scene's 159
/// geoms). The step is the whole one's bit for bit (`tests/physics.rs`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum RackStepping {
    /// Left out while every ball is clear of it.
    #[default]
    LeftOutWhileClear,
    /// In every step (the reference the other is measured against).
    Always,
}

/// How far (m) beyond a ball's bounding sphere and twice its travel in a
/// step the box around the rack's geoms must lie for the step to leave the
/// rack out: a contact needs the geoms within their margin (0 here), and a
/// ball at 10 m/s crosses the guard in 5 steps, each of which looks again.
pub const RACK_GUARD: f64 = 0.05;

/// Whether a ball at `centre` (bounding radius `radius`, moving at `speed`)
/// cannot reach anything in `rack` within a step of `dt`.
pub fn clear_of(rack: &Aabb, centre: &Vector3<f64>, radius: f64, speed: f64, dt: f64) -> bool {
    rack.distance_to(centre) > radius + RACK_GUARD + 2.0 * speed * dt
}

/// Whether the masks let only the balls' geoms touch `tail`'s: no other geom
/// of a moving body may (fixed bodies never collide with each other).
/// `moving` lists each moving geom's masks (contype, conaffinity) and
/// whether it is a ball's; a ball's masks change as it is held, never what
/// it may touch.
pub fn only_balls_reach(tail: &[(i32, i32)], moving: &[((i32, i32), bool)]) -> bool {
    moving
        .iter()
        .filter(|(_, ball)| !ball)
        .all(|&(g, _)| tail.iter().all(|&t| !super::contacts::masks_touch(g, t)))
}

/// How a [`super::Scene`] chooses its integrator each step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Stepping {
    /// The model's integrator while a ball is in play (held or loose),
    /// Euler otherwise.
    #[default]
    BallInPlay,
    /// The model's integrator on every step (the reference the switching
    /// is measured against).
    Model,
}

/// A ball slower than this (m/s, at its centre and at its surface from
/// the spin) is still: a resting ping-pong ball's contact jitter reaches
/// 4 mm/s (measured, under either integrator; the seed ball's is 1e-15),
/// and gravity alone changes a ball's speed by 1 cm/s a step.
pub const STILL_SPEED: f64 = 1e-2;

/// Steps a loose ball must be still before it rests (50 ms: a bounce's
/// apex is still for a step or two, never for this long).
pub const STILL_STEPS: u32 = 50;

/// A resting ball moving faster than this (m/s) has been knocked loose
/// (by the arm, or by a failed grasp's swing); closing fingers move it at
/// millimetres a second.
pub const KNOCKED_SPEED: f64 = 0.5;

/// One ball's state as the integrator choice sees it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Looseness {
    loose: bool,
    still_steps: u32,
}

impl Default for Looseness {
    /// Loose: a ball no one has watched come to rest.
    fn default() -> Looseness {
        Looseness::LOOSE
    }
}

impl Looseness {
    /// Let go, placed or thrown: loose until it has been still a while.
    pub const LOOSE: Looseness = Looseness {
        loose: true,
        still_steps: 0,
    };

    /// Whether the ball is loose; a held ball never is.
    pub fn is_loose(&self, held: bool) -> bool {
        self.loose && !held
    }

    /// After a step in which the ball moved at `speed` (m/s, centre plus
    /// surface from the spin).
    pub fn update(&mut self, held: bool, speed: f64) {
        if held {
            *self = Looseness::LOOSE;
        } else if !self.loose {
            self.loose = speed > KNOCKED_SPEED;
        } else if speed < STILL_SPEED {
            self.still_steps += 1;
            self.loose = self.still_steps < STILL_STEPS;
        } else {
            self.still_steps = 0;
        }
    }
}

/// A ball's speed for [`Looseness::update`]: its centre's plus its
/// surface's from the spin.
pub fn ball_speed(velocity: Vector3<f64>, spin: Vector3<f64>, radius: f64) -> f64 {
    velocity.norm() + spin.norm() * radius
}

/// The integrator for a step: `accurate` (the model's) while a ball is in
/// play, Euler otherwise.
pub fn integrator(stepping: Stepping, accurate: Integrator, in_play: bool) -> Integrator {
    match stepping {
        Stepping::Model => accurate,
        Stepping::BallInPlay if in_play => accurate,
        Stepping::BallInPlay => Integrator::Euler,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn after(mut l: Looseness, held: bool, speeds: &[f64]) -> Looseness {
        speeds.iter().for_each(|&s| l.update(held, s));
        l
    }

    #[test]
    fn a_ball_rests_after_lying_still_and_not_before() {
        let still = vec![0.0; STILL_STEPS as usize];
        assert!(!after(Looseness::LOOSE, false, &still).is_loose(false));
        let almost = &still[1..];
        assert!(after(Looseness::LOOSE, false, almost).is_loose(false));
        // A bounce's apex (still for a step) does not reset the flight.
        let mut bounce = vec![3.0; 10];
        bounce.extend([0.0, 0.0, 2.0]);
        assert!(after(Looseness::LOOSE, false, &bounce).is_loose(false));
    }

    #[test]
    fn a_resting_ball_pushed_slowly_rests_and_knocked_hard_is_loose() {
        let resting = after(Looseness::LOOSE, false, &vec![0.0; STILL_STEPS as usize]);
        assert!(!after(resting, false, &[0.01, 0.05, 0.2]).is_loose(false));
        assert!(after(resting, false, &[0.01, 0.8]).is_loose(false));
    }

    #[test]
    fn a_held_ball_is_not_loose_and_is_loose_once_let_go() {
        let resting = after(Looseness::LOOSE, false, &vec![0.0; STILL_STEPS as usize]);
        let held = after(resting, true, &[0.0; 3]);
        assert!(!held.is_loose(true));
        assert!(held.is_loose(false));
    }

    #[test]
    fn a_ball_is_clear_of_the_rack_only_beyond_the_guard_and_its_travel() {
        let rack = Aabb {
            mins: Vector3::new(1.0, -0.3, 0.0),
            maxs: Vector3::new(1.6, 0.3, 0.2),
        };
        let at = |x: f64| Vector3::new(x, 0.0, 0.1);
        let (r, dt) = (0.02, 0.001);
        assert!(clear_of(&rack, &at(0.9), r, 0.0, dt));
        assert!(!clear_of(&rack, &at(1.0 - r - RACK_GUARD + 1e-6), r, 0.0, dt));
        // 10 m/s: 2 cm more.
        assert!(!clear_of(&rack, &at(0.915), r, 10.0, dt));
        assert!(!clear_of(&rack, &at(1.3), r, 0.0, dt));
    }

    #[test]
    fn only_balls_reach_a_rack_that_no_other_moving_geom_s_masks_admit() {
        let cups = [(1, 0), (1, 0)];
        let (robot, free_ball, held_ball) = ((2, 0), (1, 3), (1, 1));
        assert!(only_balls_reach(
            &cups,
            &[(robot, false), (free_ball, true), (held_ball, true)]
        ));
        // A moving obstacle that collides with the table's kind.
        assert!(!only_balls_reach(&cups, &[(robot, false), ((1, 1), false)]));
        assert!(!only_balls_reach(&[(2, 2)], &[(robot, false)]));
    }

    #[test]
    fn the_model_s_integrator_runs_while_a_ball_is_in_play() {
        let rk4 = Integrator::RK4;
        assert_eq!(integrator(Stepping::BallInPlay, rk4, true), rk4);
        assert_eq!(integrator(Stepping::BallInPlay, rk4, false), Integrator::Euler);
        assert_eq!(integrator(Stepping::Model, rk4, false), rk4);
    }
}
