//! The equipment files in `mjcf/` are what `plant::equipment` generates
//! from the rules (`layout`): tables, racks and cameras stay in step with
//! the nominal layout the brain is told. `BEERPONG_WRITE_MJCF=1` rewrites
//! them after a change to the generator.

use beerpong::layout::{Layout, Rack, Table};
use beerpong::plant::{BallKind, Scene, equipment};
use std::path::Path;

#[test]
fn the_equipment_files_are_what_the_generator_writes() {
    let write = std::env::var_os("BEERPONG_WRITE_MJCF").is_some();
    for (name, text) in equipment::all_files() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("mjcf").join(&name);
        if write {
            std::fs::write(&path, &text).unwrap();
        }
        let on_disk = std::fs::read_to_string(&path).unwrap_or_default();
        assert!(
            on_disk == text,
            "{name} differs from its generator (BEERPONG_WRITE_MJCF=1 rewrites it)"
        );
    }
}

#[test]
fn every_layout_loads_with_its_cups_where_the_rules_put_them() {
    for ball in [BallKind::Seed, BallKind::Pingpong] {
        for table in [Table::Seed, Table::Regulation] {
            for rack in [Rack::Six, Rack::Ten] {
                let layout = Layout::new(table, rack);
                let scene = Scene::load_layout(ball, layout).unwrap();
                assert_eq!(scene.ids.cups.len(), layout.cup_count());
                for (cup, [x, y]) in scene.ids.cups.iter().zip(layout.spots()) {
                    let rim = scene.sim.site_pose(cup.rim).translation.vector;
                    assert!((rim.x - x).abs() < 1e-9 && (rim.y - y).abs() < 1e-9);
                    assert!((rim.z - table.cup().height).abs() < 1e-9);
                }
            }
        }
    }
}
