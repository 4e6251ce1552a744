//! The world's side of the grip: the hand holds a ball once its fingers have
//! closed around it (the `grasp` weld switches on), and lets go a latency
//! after they are commanded open (the weld switches off). The robot only
//! commands finger angles; nothing it can call names a ball to hold or drop.
//! The weld's changes are logged (`RUST_LOG=beerpong::plant=debug`; `trace`
//! adds each step the closed fingers hold nothing) by every scene that runs
//! this, the brain's twin's too.

use crate::error::Result;
use crate::plant::Scene;

/// The gripper's mechanics, as the world runs them.
#[derive(Debug, Clone, PartialEq)]
pub struct Gripper {
    /// From the fingers' open command to the ball leaving the hand (s): the
    /// time the Jaco's fingers take to open clear of a ball.
    pub release_latency: f64,
    /// This episode's deviation from the nominal release latency (s; drawn
    /// by the world's uncertainty, 0 in the nominal world): the robot knows
    /// `release_latency` only, the weld lets go after the sum.
    pub release_jitter: f64,
    /// How far the ball's centre may be from the grip point for the closed
    /// fingers to hold it (m).
    pub grasp_tolerance: f64,
    /// Fingers this close to touching a ball (rad) enclose it.
    pub enclose_margin: f64,
    /// Control ticks since the fingers were commanded open while holding.
    opening_for: Option<usize>,
}

impl Default for Gripper {
    fn default() -> Self {
        Gripper {
            release_latency: 0.15,
            release_jitter: 0.0,
            grasp_tolerance: 0.006,
            enclose_margin: 0.03,
            opening_for: None,
        }
    }
}

impl Gripper {
    /// The latency the world applies: nominal plus jitter, in whole control
    /// ticks of `timestep` (rounded; never negative).
    pub fn release_ticks(&self, timestep: f64) -> usize {
        crate::world::sensor_noise::latency_ticks(self.release_latency + self.release_jitter, timestep)
    }

    /// Forgets a release in progress (world reset; the drawn jitter stays).
    pub fn reset(&mut self) {
        self.opening_for = None;
    }

    /// Applies the gripper's physics after a world step, given the finger
    /// set-points the robot commands and the finger angles the hand has.
    pub fn after_step(scene: &mut Scene, command: &[f64; 3], fingers: &[f64; 3]) -> Result<()> {
        let radius = scene.sim.model().geom_size(scene.ids.balls[0].geom)[0];
        let contact = contact_angle_memo(radius);
        let g = &scene.gripper;
        let enclosing = fingers.iter().all(|&f| f >= contact - g.enclose_margin);
        let opening = command.iter().all(|&c| c < contact - g.enclose_margin);
        let (tolerance, latency_ticks) = (g.grasp_tolerance, g.release_ticks(scene.sim.model().timestep()));
        match scene.held_ball() {
            None => {
                scene.gripper.opening_for = None;
                if enclosing && !opening {
                    let held = scene.grasp_ball_at_grip(tolerance)?;
                    if let Some(i) = held {
                        log::debug!("the closed hand holds ball {i} (weld on)");
                    }
                }
            }
            Some(i) if opening => {
                let ticks = scene.gripper.opening_for.map_or(1, |n| n + 1);
                scene.gripper.opening_for = Some(ticks);
                if ticks >= latency_ticks {
                    log::debug!("the opening hand lets ball {i} go (weld off)");
                    scene.release_ball(i)?;
                    scene.gripper.opening_for = None;
                }
            }
            Some(_) => scene.gripper.opening_for = None,
        }
        Ok(())
    }
}

/// Finger set-points (rad): open wider than either ball, and closed.
pub const FINGERS_OPEN: [f64; 3] = [-0.4; 3];
pub const FINGERS_CLOSED: [f64; 3] = [0.7; 3];

/// Finger angle (rad) at which a finger just touches a ball of `radius`
/// centred on the grip point, from the hand's geometry (`mjcf/hand.xml`):
/// each finger hinges 0.033 m off the hand axis, 0.03 m beyond the flange,
/// its proximal capsule (radius 7.5 mm) runs 0.032 m along the axis at zero
/// angle, and the grip point is 0.059 m beyond the flange.
pub fn finger_contact_angle(radius: f64) -> f64 {
    finger_angle_with_gap(radius, 0.0)
}

/// [`finger_contact_angle`], remembered for the last radius asked on this
/// thread: every world step asks, and the bisection (60 steps of sines and
/// cosines) was 2 % of an episode.
fn contact_angle_memo(radius: f64) -> f64 {
    thread_local! {
        static LAST: std::cell::Cell<Option<(f64, f64)>> = const { std::cell::Cell::new(None) };
    }
    LAST.with(|last| match last.get() {
        Some((r, angle)) if r.to_bits() == radius.to_bits() => angle,
        _ => {
            let angle = finger_contact_angle(radius);
            last.set(Some((radius, angle)));
            angle
        }
    })
}

/// Finger angle (rad) at which each finger is `clearance` (m) from a ball
/// of `radius` centred on the grip point (0: touching it); the geometry is
/// [`finger_contact_angle`]'s.
pub fn finger_angle_with_gap(radius: f64, clearance: f64) -> f64 {
    const BASE_RADIAL: f64 = 0.033;
    const BASE_AXIAL: f64 = 0.03;
    const LENGTH: f64 = 0.032;
    const CAPSULE: f64 = 0.0075;
    const GRIP_AXIAL: f64 = 0.059;
    let gap = |phi: f64| {
        // Closest point of the finger's axis segment to the grip point, in
        // the finger's plane (radial, axial); closing moves it inwards.
        let (dr, da) = (-f64::sin(phi), f64::cos(phi));
        let s = ((-BASE_RADIAL) * dr + (GRIP_AXIAL - BASE_AXIAL) * da).clamp(0.0, LENGTH);
        let (cr, ca) = (BASE_RADIAL + s * dr, BASE_AXIAL + s * da);
        (cr * cr + (ca - GRIP_AXIAL).powi(2)).sqrt() - CAPSULE - radius
    };
    let (mut lo, mut hi) = (FINGERS_OPEN[0], FINGERS_CLOSED[0]);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if gap(mid) > clearance { lo = mid } else { hi = mid }
    }
    lo
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plant::BallKind;

    #[test]
    fn fingers_ready_to_close_keep_their_gap_and_do_not_enclose_the_ball() {
        let margin = Gripper::default().enclose_margin;
        for kind in [BallKind::Seed, BallKind::Pingpong] {
            let r = kind.radius();
            let ready = finger_angle_with_gap(r, 0.005);
            let contact = finger_contact_angle(r);
            assert!(
                FINGERS_OPEN[0] + 0.1 < ready && ready < contact - margin,
                "{kind:?}: {ready} rad"
            );
            // Wider apart, less closed; the open fingers leave more.
            assert!(finger_angle_with_gap(r, 0.007) < ready);
            assert!(finger_angle_with_gap(r, 0.0) == contact);
        }
    }
}
