//! A scene: every number of the herding model (docs/MODEL.md §1–7), as read from
//! `scenes/*.ron`. Angles are in degrees here, as in the files.

use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    pub name: String,
    pub arena: ArenaSpec,
    pub pen: PenSpec,
    /// Radius of every agent's disc, px.
    pub body_radius: f64,
    pub steps_per_trial: u32,
    pub trials: u32,
    pub placement: PlacementSpec,
    pub dogs: DogSpec,
    pub sheep: SheepSpec,
    pub descriptors: DescriptorSpec,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArenaSpec {
    pub width: f64,
    pub height: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PenSpec {
    pub x: f64,
    pub y: f64,
    /// Sheep whose centre comes within this distance of the pen centre are captured.
    pub radius: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlacementSpec {
    /// Start positions are drawn from [margin, size − margin] on each axis.
    pub margin: f64,
    /// …and redrawn until the centre is farther than this from the pen centre.
    pub min_pen_distance: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RadarSpec {
    pub range: f64,
    /// Field of view, centred on the heading; 360 sees all round.
    pub fov_deg: f64,
    pub ray_spacing_deg: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DogSpec {
    pub count: u32,
    pub max_speed: f64,
    pub max_turn_deg: f64,
    pub radar: RadarSpec,
    /// The pen-distance input is 1 − e / this, e the distance to the pen edge.
    pub pen_distance_scale: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AvoidanceSpec {
    pub radius: f64,
    pub strength: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FlockingSpec {
    pub radius: f64,
    pub coherence: f64,
    pub alignment: f64,
    /// Largest flocking rotation, as a fraction of the sheep's max turn.
    pub max_turn: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SheepSpec {
    pub count: u32,
    pub speed: f64,
    pub max_turn_deg: f64,
    pub radar: RadarSpec,
    pub dog_avoidance: AvoidanceSpec,
    pub pen_avoidance: AvoidanceSpec,
    pub wall_avoidance: AvoidanceSpec,
    pub sheep_avoidance: AvoidanceSpec,
    pub flocking: FlockingSpec,
}

/// The "practical maxima" that normalise the behaviour descriptors (thesis table 4.3).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DescriptorSpec {
    pub dog_dog_max: f64,
    pub dog_sheep_max: f64,
    pub dog_pen_max: f64,
}

/// A value of a scene that cannot be simulated, with the dotted path of its field.
#[derive(Clone, Debug, PartialEq)]
pub struct FieldProblem {
    pub field: String,
    pub message: String,
}

impl Scene {
    /// This scene `k` times as large at the same density: the arena's sides, the pen's
    /// centre and radius, the start positions' distance from the pen and the distances
    /// that normalise the dogs' pen input and the descriptors `k` times as long, and `k²`
    /// times as many dogs and sheep. Every radar, radius and speed stays, so each agent's
    /// neighbourhood holds as many agents as before (`sheepdog bench --scaling`).
    pub fn scaled(&self, k: u32) -> Scene {
        let f = k as f64;
        let mut s = self.clone();
        s.name = format!("{} ×{k}", self.name);
        s.arena.width *= f;
        s.arena.height *= f;
        s.pen.x *= f;
        s.pen.y *= f;
        s.pen.radius *= f;
        s.placement.min_pen_distance *= f;
        s.dogs.pen_distance_scale *= f;
        s.descriptors.dog_dog_max *= f;
        s.descriptors.dog_sheep_max *= f;
        s.descriptors.dog_pen_max *= f;
        s.dogs.count *= k * k;
        s.sheep.count *= k * k;
        s
    }

    /// Every impossible value in the scene; empty when the scene can be simulated.
    pub fn problems(&self) -> Vec<FieldProblem> {
        let mut p = Problems::default();
        p.positive("arena.width", self.arena.width);
        p.positive("arena.height", self.arena.height);
        p.positive("pen.radius", self.pen.radius);
        let pen_fits = self.pen.x - self.pen.radius >= 0.0
            && self.pen.y - self.pen.radius >= 0.0
            && self.pen.x + self.pen.radius <= self.arena.width
            && self.pen.y + self.pen.radius <= self.arena.height;
        if !pen_fits {
            p.add(
                "pen",
                format!(
                    "the pen (centre ({}, {}), radius {}) does not fit in the {} × {} arena",
                    self.pen.x, self.pen.y, self.pen.radius, self.arena.width, self.arena.height
                ),
            );
        }
        p.positive("body_radius", self.body_radius);
        if 2.0 * self.body_radius >= self.arena.width.min(self.arena.height) {
            p.add(
                "body_radius",
                "an agent's body does not fit in the arena".into(),
            );
        }
        p.at_least_one("steps_per_trial", self.steps_per_trial);
        p.at_least_one("trials", self.trials);
        p.non_negative("placement.margin", self.placement.margin);
        p.non_negative(
            "placement.min_pen_distance",
            self.placement.min_pen_distance,
        );
        self.check_placement(&mut p);
        p.at_least_one("dogs.count", self.dogs.count);
        p.positive("dogs.max_speed", self.dogs.max_speed);
        p.angle("dogs.max_turn_deg", self.dogs.max_turn_deg);
        p.radar("dogs.radar", &self.dogs.radar);
        p.positive("dogs.pen_distance_scale", self.dogs.pen_distance_scale);
        p.at_least_one("sheep.count", self.sheep.count);
        p.positive("sheep.speed", self.sheep.speed);
        p.angle("sheep.max_turn_deg", self.sheep.max_turn_deg);
        p.radar("sheep.radar", &self.sheep.radar);
        for (name, a) in [
            ("sheep.dog_avoidance", &self.sheep.dog_avoidance),
            ("sheep.pen_avoidance", &self.sheep.pen_avoidance),
            ("sheep.wall_avoidance", &self.sheep.wall_avoidance),
            ("sheep.sheep_avoidance", &self.sheep.sheep_avoidance),
        ] {
            p.positive(&format!("{name}.radius"), a.radius);
            p.non_negative(&format!("{name}.strength"), a.strength);
        }
        let f = &self.sheep.flocking;
        p.non_negative("sheep.flocking.radius", f.radius);
        p.non_negative("sheep.flocking.coherence", f.coherence);
        p.non_negative("sheep.flocking.alignment", f.alignment);
        p.non_negative("sheep.flocking.max_turn", f.max_turn);
        if f.max_turn > 1.0 {
            p.add(
                "sheep.flocking.max_turn",
                format!(
                    "{} is a fraction of the max turn and must be at most 1",
                    f.max_turn
                ),
            );
        }
        p.positive("descriptors.dog_dog_max", self.descriptors.dog_dog_max);
        p.positive("descriptors.dog_sheep_max", self.descriptors.dog_sheep_max);
        p.positive("descriptors.dog_pen_max", self.descriptors.dog_pen_max);
        p.list
    }

    /// Rejection sampling of start positions must be able to succeed: the corner of the
    /// placement box farthest from the pen centre must lie outside the exclusion disc.
    fn check_placement(&self, p: &mut Problems) {
        let m = self.placement.margin;
        let (w, h) = (self.arena.width, self.arena.height);
        if 2.0 * m >= w || 2.0 * m >= h {
            p.add(
                "placement.margin",
                format!("a margin of {m} leaves no room to place agents in a {w} × {h} arena"),
            );
            return;
        }
        let far_x = (self.pen.x - m).abs().max((w - m - self.pen.x).abs());
        let far_y = (self.pen.y - m).abs().max((h - m - self.pen.y).abs());
        if far_x.hypot(far_y) <= self.placement.min_pen_distance {
            p.add(
                "placement.min_pen_distance",
                format!(
                    "no start position in the placement box is farther than {} from the pen centre",
                    self.placement.min_pen_distance
                ),
            );
        }
    }
}

/// The impossible values found so far, each with its field: the checks a scene's and a
/// baseline's numbers share.
#[derive(Default)]
pub(crate) struct Problems {
    pub(crate) list: Vec<FieldProblem>,
}

impl Problems {
    pub(crate) fn add(&mut self, field: &str, message: String) {
        self.list.push(FieldProblem {
            field: field.to_string(),
            message,
        });
    }

    pub(crate) fn finite(&mut self, field: &str, v: f64) -> bool {
        if !v.is_finite() {
            self.add(field, format!("{v} is not a finite number"));
        }
        v.is_finite()
    }

    pub(crate) fn positive(&mut self, field: &str, v: f64) {
        if self.finite(field, v) && v <= 0.0 {
            self.add(field, format!("{v} must be greater than 0"));
        }
    }

    pub(crate) fn non_negative(&mut self, field: &str, v: f64) {
        if self.finite(field, v) && v < 0.0 {
            self.add(field, format!("{v} must not be negative"));
        }
    }

    pub(crate) fn within(&mut self, field: &str, v: f64, lo: f64, hi: f64) {
        if self.finite(field, v) && !(lo..=hi).contains(&v) {
            self.add(field, format!("{v} must be in [{lo}, {hi}]"));
        }
    }

    fn at_least_one(&mut self, field: &str, v: u32) {
        if v == 0 {
            self.add(field, "must be at least 1".into());
        }
    }

    fn angle(&mut self, field: &str, v: f64) {
        if self.finite(field, v) && !(v > 0.0 && v <= 180.0) {
            self.add(field, format!("{v}° must be in (0°, 180°]"));
        }
    }

    fn radar(&mut self, field: &str, r: &RadarSpec) {
        self.positive(&format!("{field}.range"), r.range);
        let fov = format!("{field}.fov_deg");
        if self.finite(&fov, r.fov_deg) && !(r.fov_deg >= 0.0 && r.fov_deg <= 360.0) {
            self.add(&fov, format!("{}° must be in [0°, 360°]", r.fov_deg));
        }
        let spacing = format!("{field}.ray_spacing_deg");
        if self.finite(&spacing, r.ray_spacing_deg)
            && !(r.ray_spacing_deg > 0.0 && r.ray_spacing_deg <= 360.0)
        {
            self.add(
                &spacing,
                format!("{}° must be in (0°, 360°]", r.ray_spacing_deg),
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::sim::test_support::easy_scene;

    #[test]
    fn a_scaled_scene_keeps_its_density_and_every_reach() {
        let easy = easy_scene();
        let mut same = easy.scaled(1);
        same.name = easy.name.clone();
        assert_eq!(same, easy);
        let big = easy.scaled(4);
        let area = |s: &super::Scene| s.arena.width * s.arena.height;
        let agents = |s: &super::Scene| (s.dogs.count + s.sheep.count) as f64;
        assert_eq!(agents(&big) / area(&big), agents(&easy) / area(&easy));
        assert_eq!((big.dogs.count, big.sheep.count), (320, 160));
        assert_eq!(
            (big.pen.x, big.pen.y, big.pen.radius),
            (1200.0, 1200.0, 400.0)
        );
        assert_eq!(big.placement.min_pen_distance, 400.0);
        assert_eq!(
            big.descriptors.dog_pen_max,
            4.0 * easy.descriptors.dog_pen_max
        );
        assert_eq!(big.dogs.radar, easy.dogs.radar);
        assert_eq!(big.sheep.flocking, easy.sheep.flocking);
        assert_eq!(big.placement.margin, easy.placement.margin);
        assert!(big.problems().is_empty());
    }
}
