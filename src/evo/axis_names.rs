//! How an archive's axes and bins are named on heatmaps and figures: the behaviour
//! descriptors D, S and P, or under QED (docs/MODEL.md §19) the environment dimensions
//! first, each bin a level.

use super::archive::{Archive, Elite, PLANES};
use crate::sim::environment::{EnvironmentGrid, Training};

const SHORT: [&str; 3] = ["D", "S", "P"];
const LONG: [&str; 3] = ["D (dog–dog)", "S (dog–sheep)", "P (dog–pen)"];

/// The names of an archive's axes, with the grid a QED archive is indexed by.
#[derive(Clone, Copy)]
pub struct AxisNames<'a> {
    archive: &'a Archive,
    grid: Option<&'a EnvironmentGrid>,
}

impl<'a> AxisNames<'a> {
    /// The names for `archive`, evolved as `training` says. A QED archive whose grid is not
    /// at hand (an archive opened on its own) names its environment axes by number.
    pub fn new(archive: &'a Archive, training: &'a Training) -> Self {
        let grid = training
            .qed_grid()
            .filter(|g| !archive.levels.is_empty() && g.dimensions.len() == archive.levels.len());
        AxisNames { archive, grid }
    }

    /// "D", or an environment dimension's name ("sensor-noise").
    pub fn short(&self, axis: usize) -> String {
        match self.archive.descriptor_of_axis(axis) {
            Some(k) => SHORT[k].into(),
            None => match self.grid {
                Some(g) => g.dimensions[axis].name.clone(),
                None => format!("environment {}", axis + 1),
            },
        }
    }

    /// "D (dog–dog)", or an environment dimension's name with its levels in order
    /// ("sensor-noise: none, noise-0.1, noise-0.3").
    pub fn long(&self, axis: usize) -> String {
        match (self.archive.descriptor_of_axis(axis), self.grid) {
            (Some(k), _) => LONG[k].into(),
            (None, Some(g)) => {
                let d = &g.dimensions[axis];
                let levels: Vec<&str> = d.levels.iter().map(|l| l.name.as_str()).collect();
                format!("{}: {}", d.name, levels.join(", "))
            }
            (None, None) => self.short(axis),
        }
    }

    /// "bin 3" on a behaviour axis, the level's name ("noise-0.1") on an environment axis.
    pub fn bin(&self, axis: usize, bin: usize) -> String {
        match (self.archive.descriptor_of_axis(axis), self.grid) {
            (None, Some(g)) => g.dimensions[axis]
                .levels
                .get(bin)
                .map_or_else(|| format!("level {bin}"), |l| l.name.clone()),
            (None, None) => format!("level {bin}"),
            (Some(_), _) => format!("bin {bin}"),
        }
    }

    /// The three planes of `PLANES`, named by their axes ("D × S", "dog-speed × sensor-noise").
    pub fn planes(&self) -> [(String, [usize; 2]); 3] {
        PLANES.map(|(_, [x, y])| (format!("{} × {}", self.short(x), self.short(y)), [x, y]))
    }

    /// Under QED, the environment an elite was evaluated in, by name ("stop-2+noise-0.1").
    pub fn environment_of(&self, elite: &Elite) -> Option<String> {
        let g = self.grid?;
        (elite.environment.len() == g.dimensions.len())
            .then(|| g.perturbation(&elite.environment).name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::perturbation::Perturbation;

    fn grid() -> EnvironmentGrid {
        let level = |name: &str| Perturbation {
            name: name.into(),
            ..Perturbation::none()
        };
        let dimension =
            |name: &str, levels: Vec<Perturbation>| crate::sim::environment::Dimension {
                name: name.into(),
                about: String::new(),
                levels,
            };
        EnvironmentGrid {
            dimensions: vec![
                dimension("stopped", vec![level("none"), level("stop-2")]),
                dimension("noise", vec![level("none"), level("n1"), level("n3")]),
            ],
        }
    }

    #[test]
    fn behaviour_axes_are_d_s_p_and_environment_axes_their_dimensions() {
        let plain = Archive::new(9);
        let names = AxisNames::new(&plain, &Training::Fixed);
        assert_eq!(names.planes().map(|p| p.0), ["D × S", "P × S", "P × D"]);
        assert_eq!(names.bin(0, 3), "bin 3");
        let qed = Archive::indexed(9, vec![2, 3]);
        let training = Training::Qed(grid());
        let names = AxisNames::new(&qed, &training);
        assert_eq!(
            names.planes().map(|p| p.0),
            ["stopped × noise", "D × noise", "D × stopped"]
        );
        assert_eq!(names.bin(1, 2), "n3");
        assert_eq!(names.bin(2, 2), "bin 2");
        assert_eq!(names.long(1), "noise: none, n1, n3");
        let unknown = AxisNames::new(&qed, &Training::Fixed);
        assert_eq!(unknown.short(0), "environment 1");
        assert_eq!(unknown.bin(0, 1), "level 1");
    }
}
