use beerpong::episode::*;
use beerpong::kinematics;
use beerpong::mujoco::Renderer;
use beerpong::pick::*;
use beerpong::placement::*;
use beerpong::scene::*;
use beerpong::throw::*;
use nalgebra::Point3;
fn main() {
    env_logger::init();
    let mut scene = Scene::load(BallKind::Seed).unwrap();
    let mut renderer = Renderer::new(scene.sim.model()).unwrap();
    set_up(&mut scene, 13, &PlacementConfig::default()).unwrap();
    let cfg = PickConfig::default();
    let mut r = Runner::new(&mut scene, None).unwrap();
    let (plan, others) = reach_and_close_with_detections(&mut r, &mut renderer, &cfg).unwrap();
    let q = r.sense().q;
    let held = grasp_and_lift(&mut r, &plan, &cfg).unwrap().unwrap();
    r.wait(0.2).unwrap();
    let ee = kinematics::forward(&q);
    let belief = Belief {
        ball_in_ee: ee.inverse_transform_point(&Point3::from(plan.target)).coords,
        other_ball: others.first().copied(),
    };
    let tc = ThrowConfig::default();
    let tp = plan_throw(&r, 3, &belief, &tc).unwrap();
    execute_swing(&mut r, &tp.swing, tc.finger_lead).unwrap();
    let _ = held;
}
