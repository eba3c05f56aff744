//! The scenes both codes are compared on, and world states in both representations:
//! hand-picked ones at the edges of the model, and random ones.

use crate::common::setup::shipped_scene;
use sheepdog::sim::geometry::Vec2;
use sheepdog::sim::reference::{self, Agent};
use sheepdog::sim::rng::Rng;
use sheepdog::sim::world::{Agents, World};
use sheepdog::sim::{Scene, Simulator};
use std::f64::consts::PI;

/// The shipped scenes, and two that exercise what they do not: longer and wider radars,
/// spacings that do not divide the field of view or the turn, avoidance radii beyond the
/// sensing range, a larger flocking radius, another arena and pen.
pub fn scenes() -> Vec<Scene> {
    let mut wide = shipped_scene("easy");
    wide.name = "wide".into();
    wide.arena.width = 800.0;
    wide.arena.height = 500.0;
    wide.pen.x = 520.0;
    wide.pen.y = 230.0;
    wide.pen.radius = 80.0;
    wide.placement.min_pen_distance = 80.0;
    wide.body_radius = 3.0;
    wide.dogs.count = 9;
    wide.dogs.radar.range = 180.0;
    wide.dogs.radar.fov_deg = 270.0;
    wide.dogs.radar.ray_spacing_deg = 10.0;
    wide.sheep.count = 14;
    wide.sheep.radar.range = 80.0;
    wide.sheep.radar.ray_spacing_deg = 20.0;
    wide.sheep.dog_avoidance.radius = 70.0;
    wide.sheep.sheep_avoidance.radius = 8.0;
    wide.sheep.flocking.radius = 90.0;

    let mut odd = shipped_scene("difficult");
    odd.name = "odd".into();
    odd.dogs.radar.fov_deg = 120.0;
    odd.dogs.radar.ray_spacing_deg = 7.0;
    odd.sheep.radar.ray_spacing_deg = 25.0;
    odd.sheep.dog_avoidance.radius = 60.0;
    odd.sheep.wall_avoidance.radius = 55.0;
    odd.dogs.max_turn_deg = 170.0;
    for s in [&wide, &odd] {
        assert!(s.problems().is_empty(), "{}: {:?}", s.name, s.problems());
    }
    vec![
        shipped_scene("easy"),
        shipped_scene("medium"),
        shipped_scene("difficult"),
        wide,
        odd,
    ]
}

/// A world state in both representations.
pub struct State {
    pub fast: World,
    pub slow: reference::World,
    pub label: String,
}

pub fn state(sim: &Simulator, dogs: &[Agent], sheep: &[Agent], label: String) -> State {
    let team = |list: &[Agent]| {
        let mut a = Agents::default();
        for s in list {
            a.push(s.position, s.heading);
        }
        a
    };
    let mut fast = World {
        dogs: team(dogs),
        sheep: team(sheep),
        sheep_ids: (0..sheep.len() as u32).collect(),
        ..Default::default()
    };
    sim.update_neighbours(&mut fast);
    let slow = reference::World {
        dogs: dogs.to_vec(),
        sheep: sheep.to_vec(),
        sheep_ids: (0..sheep.len() as u32).collect(),
        captured: 0,
    };
    State { fast, slow, label }
}

pub fn agent(x: f64, y: f64, heading_deg: f64) -> Agent {
    Agent {
        position: Vec2::new(x, y),
        heading: reference::wrap(heading_deg.to_radians()),
    }
}

/// Hand-picked states of a scene: agents at the walls and in the corners, in and at the
/// pen, touching and overlapping, tied between symmetric rays, alone with nothing in range.
pub fn special_states(sim: &Simulator) -> Vec<State> {
    let s = &sim.scene;
    let (w, h, r) = (s.arena.width, s.arena.height, s.body_radius);
    let (cx, cy, pr) = (s.pen.x, s.pen.y, s.pen.radius);
    let far = |k: usize| agent(40.0 + 7.0 * k as f64, h - 40.0, 0.0);
    let fill = |mut list: Vec<Agent>, n: usize| {
        while list.len() < n {
            list.push(far(list.len()));
        }
        list.truncate(n);
        list
    };
    let dogs_n = s.dogs.count as usize;
    let mut states = Vec::new();
    let mut add = |dogs: Vec<Agent>, sheep: Vec<Agent>, label: &str| {
        states.push(state(sim, &fill(dogs, dogs_n), &sheep, label.to_string()));
    };
    // Against each wall and in a corner, facing it, along it, away from it.
    for heading in [0.0, 45.0, 90.0, 180.0, -90.0, -135.0] {
        add(
            vec![
                agent(r, h / 2.0, heading),
                agent(w - r, h / 3.0, heading),
                agent(w / 3.0, r, heading),
                agent(w / 2.0, h - r, heading),
                agent(r, r, heading),
            ],
            vec![
                agent(r, h / 4.0, heading),
                agent(w - r, h - r, heading),
                agent(w / 4.0, 10.0, heading),
                agent(w - 14.0, h / 2.0, heading),
            ],
            "at the walls",
        );
    }
    // In the pen (dogs), at its centre, and sheep just outside its edge facing it.
    add(
        vec![
            agent(cx, cy, 30.0),
            agent(cx + 0.5 * pr, cy, 180.0),
            agent(cx, cy - pr - 10.0, 90.0),
        ],
        vec![
            agent(cx - pr - 1e-9, cy, 0.0),
            agent(cx, cy + pr + 30.0, -90.0),
            agent(cx + pr + 50.0, cy, 180.0),
        ],
        "in and at the pen",
    );
    // Touching and overlapping: discs closer than two radii, and exactly one radius apart.
    add(
        vec![
            agent(100.0, 100.0, 0.0),
            agent(100.0 + r, 100.0, 90.0),
            agent(100.0, 100.0 + 1.5 * r, 45.0),
        ],
        vec![
            agent(100.0 + 2.0 * r, 100.0, 0.0),
            agent(100.0 + 2.0 * r, 100.0 + 0.1, 10.0),
            agent(100.0 + 2.0 * r + 1e-9, 100.0 + 2.0 * r, 200.0),
        ],
        "touching",
    );
    // Ties: heading along an axis, objects at mirrored places either side, so that rays of
    // opposite angles meet them at the same distance.
    for d in [20.0, 40.0] {
        add(
            vec![agent(300.0, 250.0, 0.0)],
            vec![
                agent(300.0 + d * 0.5, 250.0 - d, 0.0),
                agent(300.0 + d * 0.5, 250.0 + d, 0.0),
                agent(300.0, 250.0 - d, 0.0),
                agent(300.0, 250.0 + d, 0.0),
            ],
            "ties between rays",
        );
    }
    add(
        vec![agent(300.0, 30.0, 0.0), agent(300.0, 70.0, 90.0)],
        vec![agent(100.0, 30.0, 180.0)],
        "a tie between walls and dogs",
    );
    // Alone: nothing in range of anything.
    add(
        vec![agent(w / 2.0, 150.0, 10.0)],
        vec![agent(150.0, h / 2.0, 0.0)],
        "nothing in range",
    );
    add(vec![agent(w / 2.0, 150.0, 10.0)], vec![], "no sheep left");
    states
}

/// A random state: agents scattered, clustered, at the walls, near the pen, touching.
pub fn random_state(sim: &Simulator, rng: &mut Rng, k: usize) -> State {
    let s = &sim.scene;
    let (w, h, r) = (s.arena.width, s.arena.height, s.body_radius);
    let centre = Vec2::new(s.pen.x, s.pen.y);
    let cluster = Vec2::new(rng.uniform(r, w - r), rng.uniform(r, h - r));
    let mut placed: Vec<Vec2> = Vec::new();
    let mut one = |rng: &mut Rng, is_sheep: bool| loop {
        let heading = if rng.chance(0.2) {
            // Axis-aligned and ray-aligned headings, where exact ties can arise.
            reference::wrap((15.0 * rng.below(24) as f64).to_radians())
        } else {
            rng.uniform(-PI, PI)
        };
        let p = match rng.below(6) {
            0 => Vec2::new(rng.uniform(r, w - r), rng.uniform(r, h - r)),
            1 | 2 => cluster + Vec2::new(rng.uniform(-40.0, 40.0), rng.uniform(-40.0, 40.0)),
            3 => match rng.below(4) {
                0 => Vec2::new(r, rng.uniform(r, h - r)),
                1 => Vec2::new(w - r, rng.uniform(r, h - r)),
                2 => Vec2::new(rng.uniform(r, w - r), rng.uniform(r, 20.0)),
                _ => Vec2::new(rng.uniform(r, w - r), h - r),
            },
            4 => {
                let a = rng.uniform(-PI, PI);
                centre + Vec2::new(a.cos(), a.sin()) * (s.pen.radius + rng.uniform(0.0, 70.0))
            }
            _ => match placed.last() {
                Some(&q) => {
                    let a = rng.uniform(-PI, PI);
                    q + Vec2::new(a.cos(), a.sin()) * rng.uniform(0.0, 3.0 * r)
                }
                None => cluster,
            },
        };
        let p = Vec2::new(p.x.clamp(r, w - r), p.y.clamp(r, h - r));
        // Sheep in the pen would have been captured; and keep off the pen's very centre,
        // where its bearing is undefined (the special states test that point).
        let to_centre = (p - centre).length();
        if (is_sheep && to_centre <= s.pen.radius) || to_centre < 0.1 {
            continue;
        }
        placed.push(p);
        return Agent {
            position: p,
            heading,
        };
    };
    let dogs: Vec<Agent> = (0..s.dogs.count).map(|_| one(rng, false)).collect();
    let sheep_n = rng.below(s.sheep.count as u64 + 1);
    let sheep: Vec<Agent> = (0..sheep_n).map(|_| one(rng, true)).collect();
    state(sim, &dogs, &sheep, format!("random state {k}"))
}
