//! Steps per second of `Simulation::step` on a model, with the same control
//! noise as Debian's `mujoco-testspeed` (Halton sequence, 1 % of each
//! actuator's range). Run by `benches/step_speed.sh`, which times
//! `mujoco-testspeed` in the same script for the ratio.
//!
//! With `lean`, every step leaves the model's fixed tail out
//! (`Simulation::step_without_fixed_tail`: the rack, in the world's
//! scenes), as an episode's steps do while every ball is clear of it; in
//! this run the balls lie where the model puts them, far from the rack.
//!
//! Usage: cargo bench --bench step_speed -- MODEL NSTEP [lean]

use beerpong::mujoco::{Simulation, halton};
use std::time::Instant;

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).filter(|a| a != "--bench").collect();
    let model = args.first().map(String::as_str).unwrap_or("mjcf/scene.xml");
    let nstep: usize = args.get(1).map(|s| s.parse()).transpose()?.unwrap_or(10_000);
    let lean = args.get(2).is_some_and(|a| a == "lean");
    let ctrlnoise = 0.01;
    let mut sim = Simulation::from_xml(model)?;
    let ranges: Vec<(f64, f64)> = sim
        .model()
        .actuators()
        .map(|a| sim.model().actuator_ctrl_range(a).unwrap_or((-1.0, 1.0)))
        .collect();
    let start = Instant::now();
    for i in 0..nstep {
        for (j, &(lo, hi)) in ranges.iter().enumerate() {
            let center = (hi + lo) / 2.0;
            let radius = (hi - lo) / 2.0 * ctrlnoise;
            sim.ctrl_mut()[j] = center + radius * (2.0 * halton(i as i32, j as i32 + 2) - 1.0);
        }
        if lean {
            sim.step_without_fixed_tail()?;
        } else {
            sim.step()?;
        }
    }
    let secs = start.elapsed().as_secs_f64();
    println!(" Steps per second     : {:.0}", nstep as f64 / secs);
    Ok(())
}
