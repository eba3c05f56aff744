//! The arena's colours, one set for every drawing of it: the workbench's window and the
//! animations drawn on the CPU, so that a dog looks the same in both.

use crate::sim::perturbation::DogEffect;

/// An sRGB colour, 8 bits a channel.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Rgb(pub [u8; 3]);

impl Rgb {
    /// `#rrggbb`.
    pub fn hex(self) -> String {
        let [r, g, b] = self.0;
        format!("#{r:02x}{g:02x}{b:02x}")
    }

    /// `self` over `under` at opacity `alpha` in [0, 1], channel by channel in sRGB (as the
    /// rasteriser blends).
    pub fn over(self, under: Rgb, alpha: f32) -> Rgb {
        let mix = |a: u8, b: u8| (a as f32 * alpha + b as f32 * (1.0 - alpha)).round() as u8;
        Rgb([
            mix(self.0[0], under.0[0]),
            mix(self.0[1], under.0[1]),
            mix(self.0[2], under.0[2]),
        ])
    }
}

pub const BACKGROUND: Rgb = Rgb([26, 28, 33]);
pub const WALL: Rgb = Rgb([153, 153, 166]);
pub const PEN: Rgb = Rgb([64, 204, 89]);
/// The pen's floor: the pen's colour faintly over the background.
pub const PEN_FLOOR: Rgb = Rgb([34, 50, 40]);
pub const SHEEP: Rgb = Rgb([242, 242, 235]);
/// A homogeneous swarm's dogs.
pub const DOG: Rgb = Rgb([250, 140, 38]);
/// The ring around a struck dog (docs/MODEL.md §14); the dog itself takes its fault's colour.
pub const FAULT: Rgb = Rgb([242, 51, 51]);
pub const STOPPED: Rgb = Rgb([115, 115, 115]);
pub const AT_RANDOM: Rgb = Rgb([217, 77, 230]);
pub const BLIND: Rgb = Rgb([77, 115, 242]);
pub const TEXT: Rgb = Rgb([230, 230, 230]);
/// Trails: each agent's colour at these opacities over what is under it.
pub const DOG_TRAIL_OPACITY: f32 = 0.5;
pub const SHEEP_TRAIL_OPACITY: f32 = 0.35;

/// How many controllers get colours of their own; controller k has colour k mod this.
pub const CONTROLLER_COLOURS: usize = 12;

/// A distinct colour per controller, for heterogeneous and allocated swarms: hues a golden
/// angle apart, at saturation 0.75 and lightness 0.6.
pub fn controller_colour(k: usize) -> Rgb {
    let hue = ((k % CONTROLLER_COLOURS) as f32 * 137.508) % 360.0;
    hsl(hue, 0.75, 0.6)
}

/// Whether a swarm whose dogs run these controllers (one entry per dog) is drawn in
/// controller colours: whether they differ.
pub fn controllers_differ(controller_of_dog: &[usize]) -> bool {
    controller_of_dog.iter().any(|&k| k != controller_of_dog[0])
}

/// A dog's colour: its fault's, if a fault strikes it now, else its controller's where the
/// swarm's dogs run different controllers, else the one dog colour.
pub fn dog_colour(controller: usize, distinct: bool, effects: &[DogEffect]) -> Rgb {
    fault_colour(effects).unwrap_or(if distinct {
        controller_colour(controller)
    } else {
        DOG
    })
}

/// The colour of the fault among `effects` (stopped, moving at random, blind); None when
/// none of them is a fault (sensor noise is not drawn).
pub fn fault_colour(effects: &[DogEffect]) -> Option<Rgb> {
    effects.iter().find_map(|e| match e {
        DogEffect::Stop => Some(STOPPED),
        DogEffect::MoveAtRandom => Some(AT_RANDOM),
        DogEffect::Blind => Some(BLIND),
        DogEffect::Noise { .. } => None,
    })
}

/// HSL (hue in degrees) to sRGB, as CSS defines it.
fn hsl(hue: f32, saturation: f32, lightness: f32) -> Rgb {
    let c = (1.0 - (2.0 * lightness - 1.0).abs()) * saturation;
    let h = hue / 60.0;
    let x = c * (1.0 - (h % 2.0 - 1.0).abs());
    let (r, g, b) = match h as u32 {
        0 => (c, x, 0.0),
        1 => (x, c, 0.0),
        2 => (0.0, c, x),
        3 => (0.0, x, c),
        4 => (x, 0.0, c),
        _ => (c, 0.0, x),
    };
    let m = lightness - c / 2.0;
    let to8 = |v: f32| ((v + m) * 255.0).round().clamp(0.0, 255.0) as u8;
    Rgb([to8(r), to8(g), to8(b)])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hsl_matches_css_on_hand_worked_hues() {
        // CSS: hsl(0, 100%, 50%) is red, hsl(120, 100%, 25%) is #008000, hsl(240, 50%, 50%)
        // is #4040bf.
        assert_eq!(hsl(0.0, 1.0, 0.5), Rgb([255, 0, 0]));
        assert_eq!(hsl(120.0, 1.0, 0.25), Rgb([0, 128, 0]));
        assert_eq!(hsl(240.0, 0.5, 0.5), Rgb([64, 64, 191]));
    }

    #[test]
    fn controllers_get_distinct_colours() {
        let colours: std::collections::HashSet<Rgb> =
            (0..CONTROLLER_COLOURS).map(controller_colour).collect();
        assert_eq!(colours.len(), CONTROLLER_COLOURS);
        assert_eq!(
            controller_colour(CONTROLLER_COLOURS + 3),
            controller_colour(3)
        );
    }

    #[test]
    fn blending_is_by_channel() {
        assert_eq!(
            Rgb([200, 100, 0]).over(Rgb([0, 0, 100]), 0.5),
            Rgb([100, 50, 50])
        );
        assert_eq!(SHEEP.over(BACKGROUND, 1.0), SHEEP);
    }
}
