//! Flight of a ball through air, integrated independently of MuJoCo with the
//! drag law and coefficients the model uses (MuJoCo's ellipsoid fluid model
//! reduced to a sphere of radius r):
//!
//! - quadratic drag f = −ρ C_blunt π r² |v| v (the slender term is 0),
//! - viscous (Stokes) drag f = −6 π μ r v,
//! - the added-mass coupling f = (m_A v) × ω with m_A = ρ V / 2,
//! - angular drag g = −ρ C_ang (8π/15) r⁵ |ω| ω and g = −8 π μ r³ ω,
//!
//! with gravity, integrated by classical RK4. Used by the throw planner and
//! by the physics checks against recorded trajectories.

use nalgebra::Vector3;

/// Air and ball parameters (nominal constants, known to the robot).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlightModel {
    pub gravity: Vector3<f64>,
    /// Air density (kg/m³) and dynamic viscosity (Pa s).
    pub density: f64,
    pub viscosity: f64,
    /// Ball radius (m), mass (kg) and moment of inertia (kg m²).
    pub radius: f64,
    pub mass: f64,
    pub inertia: f64,
    /// Blunt and angular drag coefficients (`fluidcoef` 0 and 2).
    pub blunt_drag: f64,
    pub angular_drag: f64,
}

/// Position, velocity and angular velocity of a ball.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BallState {
    pub pos: Vector3<f64>,
    pub vel: Vector3<f64>,
    pub omega: Vector3<f64>,
}

impl FlightModel {
    fn derivative(&self, s: &BallState) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
        let r = self.radius;
        let pi = std::f64::consts::PI;
        let volume = 4.0 / 3.0 * pi * r.powi(3);
        let added_mass = 0.5 * self.density * volume;
        let v = s.vel;
        let w = s.omega;
        let force = -self.density * self.blunt_drag * pi * r * r * v.norm() * v
            - 6.0 * pi * self.viscosity * r * v
            + (added_mass * v).cross(&w);
        let torque = -self.density * self.angular_drag * (8.0 * pi / 15.0) * r.powi(5) * w.norm() * w
            - 8.0 * pi * self.viscosity * r.powi(3) * w;
        (v, self.gravity + force / self.mass, torque / self.inertia)
    }

    /// The ball's acceleration in state `s` (m/s²): gravity and the air's.
    pub fn acceleration(&self, s: &BallState) -> Vector3<f64> {
        self.derivative(s).1
    }

    /// Advances the state by `dt` (one RK4 step).
    pub fn step(&self, s: &BallState, dt: f64) -> BallState {
        let add = |s: &BallState, k: &(Vector3<f64>, Vector3<f64>, Vector3<f64>), h: f64| BallState {
            pos: s.pos + k.0 * h,
            vel: s.vel + k.1 * h,
            omega: s.omega + k.2 * h,
        };
        let k1 = self.derivative(s);
        let k2 = self.derivative(&add(s, &k1, dt / 2.0));
        let k3 = self.derivative(&add(s, &k2, dt / 2.0));
        let k4 = self.derivative(&add(s, &k3, dt));
        let comb = |a: Vector3<f64>, b: Vector3<f64>, c: Vector3<f64>, d: Vector3<f64>| {
            (a + 2.0 * b + 2.0 * c + d) * (dt / 6.0)
        };
        BallState {
            pos: s.pos + comb(k1.0, k2.0, k3.0, k4.0),
            vel: s.vel + comb(k1.1, k2.1, k3.1, k4.1),
            omega: s.omega + comb(k1.2, k2.2, k3.2, k4.2),
        }
    }

    /// Flies from `s` until the centre descends through height `z` (or
    /// `max_time` passes); returns the crossing state and time.
    pub fn cross_descending(
        &self,
        s: &BallState,
        z: f64,
        dt: f64,
        max_time: f64,
    ) -> Option<(BallState, f64)> {
        let mut cur = *s;
        let mut t = 0.0;
        while t < max_time {
            let next = self.step(&cur, dt);
            if next.vel.z < 0.0 && cur.pos.z >= z && next.pos.z < z {
                // Linear interpolation within the step.
                let f = (cur.pos.z - z) / (cur.pos.z - next.pos.z);
                return Some((
                    BallState {
                        pos: cur.pos + (next.pos - cur.pos) * f,
                        vel: cur.vel + (next.vel - cur.vel) * f,
                        omega: cur.omega,
                    },
                    t + f * dt,
                ));
            }
            cur = next;
            t += dt;
        }
        None
    }
}
