//! A scene made ready to simulate (docs/MODEL.md §1): what every step needs precomputed
//! (radars, radians, bounds, the reach of every sensor), a world placed in it, and the
//! pen's rules (capture, the distance to its edge). The step itself is `step`.

use super::geometry::Vec2;
use super::kernels::lanes::{F4, Real};
use super::kernels::neighbours::Reach;
use super::radar::Radar;
use super::scene::Scene;
use super::world::{Bounds, World};

/// The scene with what every step needs precomputed: radars, radians, bounds.
#[derive(Clone, Debug)]
pub struct Simulator {
    pub scene: Scene,
    pub dog_radar: Radar,
    pub sheep_radar: Radar,
    pub pen_centre: Vec2,
    pub bounds: Bounds,
    pub dog_max_turn: f64,
    pub sheep_max_turn: f64,
    pub reach: Reach,
}

impl Simulator {
    /// `scene` must be valid (`Scene::problems` empty): scene files are checked on loading.
    pub fn new(scene: &Scene) -> Self {
        let r = scene.body_radius;
        Simulator {
            scene: scene.clone(),
            dog_radar: Radar::new(&scene.dogs.radar),
            sheep_radar: Radar::new(&scene.sheep.radar),
            pen_centre: Vec2::new(scene.pen.x, scene.pen.y),
            bounds: Bounds {
                min: Vec2::new(r, r),
                max: Vec2::new(scene.arena.width - r, scene.arena.height - r),
            },
            dog_max_turn: scene.dogs.max_turn_deg.to_radians(),
            sheep_max_turn: scene.sheep.max_turn_deg.to_radians(),
            reach: reach_of(scene),
        }
    }

    pub fn new_world(&self, seed: u64) -> World {
        let mut world = World::new(&self.scene, seed);
        self.update_neighbours(&mut world);
        world
    }

    /// Measures who is near whom; needed after anything moves agents or removes sheep.
    #[inline(always)]
    pub fn update_neighbours(&self, world: &mut World) {
        world
            .neighbours
            .update(&world.dogs.position, &world.sheep.position, &self.reach);
    }

    /// Whether a sheep whose centre is at `p` is in the pen.
    pub fn is_captured(&self, p: Vec2) -> bool {
        (p - self.pen_centre).length_squared() <= self.scene.pen.radius.powi(2)
    }

    /// Removes the sheep whose centre is within the pen.
    pub fn capture(&self, world: &mut World) {
        world.remove_sheep(|p| self.is_captured(p));
    }

    /// Distance from `p` to the pen's edge; 0 inside the pen.
    pub fn pen_edge_distance(&self, p: Vec2) -> f64 {
        ((p - self.pen_centre).length() - self.scene.pen.radius).max(0.0)
    }

    /// `pen_edge_distance` of four points, from their offsets (x, y) to or from the pen's
    /// centre: the same squares either way.
    #[inline(always)]
    pub(crate) fn pen_edge_distances(&self, x: F4, y: F4) -> F4 {
        let edge = (x * x + y * y).sqrt() - F4::splat(self.scene.pen.radius);
        // As `max(0)`: no offset is NaN, and no edge distance −0.
        F4::select(edge.lt(F4::splat(0.0)), F4::splat(0.0), edge)
    }
}

/// How many steps at full speed the candidate neighbours last before they are made again
/// (`Reach::skin`): longer makes them fewer, shorter makes each list longer.
const CANDIDATES_LAST: f64 = 8.0;

/// What each sensor of the scene can react to, as centre distances: a radar sees a disc
/// whose edge is within its range (range + body radius); a sheep reacts to a dog only
/// within the smaller of its radar's range and its dog-avoidance radius, to another sheep
/// within the smaller of its range and its sheep-avoidance radius, and flocks by centre
/// distance within the flocking radius. The pen and the walls need no neighbours.
fn reach_of(scene: &Scene) -> Reach {
    let r = scene.body_radius;
    let sheep = &scene.sheep;
    let sheep_range = sheep.radar.range;
    Reach {
        dog: scene.dogs.radar.range + r,
        sheep_to_dog: sheep_range.min(sheep.dog_avoidance.radius) + r,
        sheep_to_sheep: (sheep_range.min(sheep.sheep_avoidance.radius) + r)
            .max(sheep.flocking.radius),
        skin: 2.0 * CANDIDATES_LAST * scene.dogs.max_speed.max(sheep.speed),
    }
}
