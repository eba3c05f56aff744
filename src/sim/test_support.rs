//! Small worlds built by hand for the model's unit tests.

use super::geometry::{Vec2, wrap_angle};
use super::kernels::neighbours::Neighbour;
use super::radar::Viewpoint;
use super::scene::Scene;
use super::simulator::Simulator;
use super::world::{Agents, World};

/// Whether a comparison of the AVX2 build with the baseline one can be made: false, said
/// straight to standard error (which `cargo test` shows uncaptured), on an x86-64
/// processor without AVX2, where both builds are the baseline (the golden pins still hold
/// either build to the same bits). Hardware is not an optional part one can install, so
/// `SHEEPDOG_NO_SKIP` does not make this one fail.
pub fn has_avx2_build() -> bool {
    #[cfg(target_arch = "x86_64")]
    if !std::arch::is_x86_feature_detected!("avx2") {
        use std::io::Write;
        let _ = writeln!(
            std::io::stderr(),
            "SKIPPED the AVX2 comparison: needs a processor with AVX2 (this one has none, so there is no AVX2 build to compare)"
        );
        return false;
    }
    true
}

pub fn easy_scene() -> Scene {
    ron::from_str(include_str!("../../scenes/easy.ron")).expect("scenes/easy.ron parses")
}

/// A world with the given (position, heading in radians) dogs and sheep.
pub fn world_with(sim: &Simulator, dogs: &[(Vec2, f64)], sheep: &[(Vec2, f64)]) -> World {
    let team = |list: &[(Vec2, f64)]| {
        let mut a = Agents::default();
        for &(p, h) in list {
            a.push(p, h);
        }
        a
    };
    let mut world = World {
        dogs: team(dogs),
        sheep: team(sheep),
        sheep_ids: (0..sheep.len() as u32).collect(),
        captured: 0,
        step: 0,
        neighbours: Default::default(),
    };
    sim.update_neighbours(&mut world);
    world
}

/// The viewpoint of an agent at (x, y) heading `heading_deg` degrees.
pub fn view(x: f64, y: f64, heading_deg: f64) -> Viewpoint {
    let heading = wrap_angle(heading_deg.to_radians());
    Viewpoint {
        origin: Vec2::new(x, y),
        heading,
        direction: Vec2::from_angle(heading),
    }
}

/// The neighbour list of an agent at `origin` among discs at `centres`, `skip` being the
/// agent itself.
pub fn neighbours_of(origin: Vec2, centres: &[Vec2], skip: Option<usize>) -> Vec<Neighbour> {
    (centres.iter().enumerate())
        .filter(|&(i, _)| Some(i) != skip)
        .map(|(i, &c)| Neighbour {
            index: i as u32,
            offset: c - origin,
            distance_squared: (c - origin).length_squared(),
        })
        .collect()
}
