//! Animated GIF: the drawn frames reduced to one fixed palette of the arena's colours and
//! their blends (so a dog's pixels carry exactly the dog colour in every frame), each frame
//! after the first stored as the rectangle that changed with unchanged pixels transparent,
//! and frames drawn and compressed in parallel, a chunk at a time to bound memory.

use super::colours::{self, Rgb};
use gif::{DisposalMethod, Encoder, Frame, Repeat};
use rayon::prelude::*;
use std::collections::HashMap;
use std::io::Write;
use tiny_skia::Pixmap;

/// The palette: the arena's colours, and each over the two floors (the background and the
/// pen's) at the opacities that anti-aliased edges and trails blend them at.
#[derive(Clone, Debug)]
pub struct Palette {
    pub colours: Vec<Rgb>,
}

/// The opacities blends are kept at, over the background (trails among them) and over the
/// pen's floor.
const LEVELS: [f32; 5] = [1.0, 0.75, 0.5, 0.35, 0.2];
const PEN_LEVELS: [f32; 3] = [1.0, 0.6, 0.3];

impl Palette {
    pub fn arena() -> Palette {
        let mut bases = vec![
            colours::WALL,
            colours::PEN,
            colours::SHEEP,
            colours::DOG,
            colours::FAULT,
            colours::STOPPED,
            colours::AT_RANDOM,
            colours::BLIND,
            colours::TEXT,
        ];
        bases.extend((0..colours::CONTROLLER_COLOURS).map(colours::controller_colour));
        let mut list = vec![colours::BACKGROUND, colours::PEN_FLOOR];
        for base in bases {
            let blends = (LEVELS.iter().map(|&a| base.over(colours::BACKGROUND, a)))
                .chain(PEN_LEVELS.iter().map(|&a| base.over(colours::PEN_FLOOR, a)));
            for c in blends {
                if !list.contains(&c) {
                    list.push(c);
                }
            }
        }
        assert!(list.len() < 256, "one index is left for transparency");
        Palette { colours: list }
    }

    /// The index no colour has: unchanged pixels of a frame after the first.
    pub fn transparent(&self) -> u8 {
        self.colours.len() as u8
    }

    /// The palette as the GIF's global colour table (with the transparent slot).
    fn table(&self) -> Vec<u8> {
        let mut t: Vec<u8> = self.colours.iter().flat_map(|c| c.0).collect();
        t.extend_from_slice(&colours::BACKGROUND.0);
        t
    }

    /// The nearest colour's index, by a weighted distance close to how different colours
    /// look.
    pub fn nearest(&self, c: [u8; 3]) -> u8 {
        let d = |p: &Rgb| {
            let [dr, dg, db] = [0, 1, 2].map(|k| c[k] as i32 - p.0[k] as i32);
            2 * dr * dr + 4 * dg * dg + 3 * db * db
        };
        let (k, _) = self
            .colours
            .iter()
            .enumerate()
            .min_by_key(|(_, p)| d(p))
            .expect("the palette has colours");
        k as u8
    }

    /// An opaque pixmap's pixels as palette indices; `cache` keeps the colours seen.
    fn index(&self, pixmap: &Pixmap, cache: &mut HashMap<[u8; 3], u8>) -> Vec<u8> {
        let mut last = ([0u8; 3], None);
        pixmap
            .data()
            .chunks_exact(4)
            .map(|p| {
                let c = [p[0], p[1], p[2]];
                match last {
                    (seen, Some(k)) if seen == c => k,
                    _ => {
                        let k = *cache.entry(c).or_insert_with(|| self.nearest(c));
                        last = (c, Some(k));
                        k
                    }
                }
            })
            .collect()
    }
}

/// Frame `now` as the rectangle in which it differs from `before`, with the pixels that
/// did not change transparent (the whole frame when there is no frame before).
fn changed_part(
    before: Option<&[u8]>,
    now: &[u8],
    width: usize,
    transparent: u8,
) -> Frame<'static> {
    let height = now.len() / width;
    let Some(before) = before else {
        return Frame {
            width: width as u16,
            height: height as u16,
            buffer: now.to_vec().into(),
            ..Frame::default()
        };
    };
    let (mut x0, mut y0, mut x1, mut y1) = (width, height, 0, 0);
    for y in 0..height {
        let row = y * width..(y + 1) * width;
        let (a, b) = (&before[row.clone()], &now[row]);
        if a == b {
            continue;
        }
        let first = (0..width).find(|&x| a[x] != b[x]).unwrap_or(0);
        let last = (0..width).rev().find(|&x| a[x] != b[x]).unwrap_or(0);
        (x0, x1, y0, y1) = (x0.min(first), x1.max(last), y0.min(y), y1.max(y));
    }
    let (left, top, w, h) = if x0 > x1 {
        (0, 0, 1, 1) // nothing changed: one transparent pixel
    } else {
        (x0, y0, x1 - x0 + 1, y1 - y0 + 1)
    };
    let mut buffer = Vec::with_capacity(w * h);
    for y in top..top + h {
        for x in left..left + w {
            let k = y * width + x;
            buffer.push(if before[k] == now[k] {
                transparent
            } else {
                now[k]
            });
        }
    }
    Frame {
        left: left as u16,
        top: top as u16,
        width: w as u16,
        height: h as u16,
        buffer: buffer.into(),
        transparent: Some(transparent),
        dispose: DisposalMethod::Keep,
        ..Frame::default()
    }
}

/// Frames drawn and compressed together: enough to keep both cores busy, few enough that
/// their pixels stay small.
const CHUNK: usize = 24;

/// Writes `frames` frames of `width` × `height` px as a looping GIF to `out`: frame k is
/// `draw(k)` (opaque), shown for `delay(k)` hundredths of a second.
pub fn write_gif<W: Write>(
    out: W,
    width: u32,
    height: u32,
    frames: usize,
    delay: impl Fn(usize) -> u16 + Sync,
    draw: impl Fn(usize) -> Pixmap + Sync,
) -> Result<W, gif::EncodingError> {
    let palette = Palette::arena();
    let transparent = palette.transparent();
    let mut encoder = Encoder::new(out, width as u16, height as u16, &palette.table())?;
    encoder.set_repeat(Repeat::Infinite)?;
    let mut previous: Option<Vec<u8>> = None;
    for start in (0..frames).step_by(CHUNK) {
        let ks: Vec<usize> = (start..(start + CHUNK).min(frames)).collect();
        let indexed: Vec<Vec<u8>> = ks
            .par_iter()
            .map_init(HashMap::new, |cache, &k| palette.index(&draw(k), cache))
            .collect();
        let encoded: Vec<Frame> = (0..ks.len())
            .into_par_iter()
            .map(|j| {
                let before = if j == 0 {
                    previous.as_deref()
                } else {
                    Some(&indexed[j - 1][..])
                };
                let mut f = changed_part(before, &indexed[j], width as usize, transparent);
                f.delay = delay(ks[j]);
                f.make_lzw_pre_encoded();
                f
            })
            .collect();
        for f in &encoded {
            encoder.write_lzw_pre_encoded_frame(f)?;
        }
        previous = indexed.into_iter().last();
    }
    encoder.into_inner()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_arenas_colours_map_to_themselves() {
        let p = Palette::arena();
        for c in [
            colours::BACKGROUND,
            colours::DOG,
            colours::SHEEP,
            colours::PEN,
            colours::STOPPED,
        ] {
            assert_eq!(p.colours[p.nearest(c.0) as usize], c);
        }
        assert_eq!(p.transparent() as usize, p.colours.len());
    }

    #[test]
    fn a_frame_after_the_first_is_the_rectangle_that_changed() {
        // 4 × 3 px; only (1, 1) and (2, 2) change: the rectangle x 1..=2, y 1..=2, with
        // the unchanged pixels in it transparent.
        let before = vec![0u8; 12];
        let mut now = before.clone();
        now[5] = 7;
        now[10] = 9;
        let f = changed_part(Some(&before), &now, 4, 99);
        assert_eq!((f.left, f.top, f.width, f.height), (1, 1, 2, 2));
        assert_eq!(&f.buffer[..], &[7, 99, 99, 9]);
        let same = changed_part(Some(&before), &before, 4, 99);
        assert_eq!(
            (same.width, same.height, &same.buffer[..]),
            (1, 1, &[99u8][..])
        );
        let first = changed_part(None, &now, 4, 99);
        assert_eq!((first.width, first.height, first.transparent), (4, 3, None));
    }
}
