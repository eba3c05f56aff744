//! The workbench as a user sees it: run under Xvfb (software Vulkan), a screenshot after a
//! few hundred frames, checked against where the simulation says things are. Needs
//! `xvfb-run` and a Vulkan driver (Debian: xvfb xauth mesa-vulkan-drivers libvulkan1, which
//! `.ci/run` installs); without them each test says it skipped.

#![cfg(feature = "gui")]

mod common;

use common::setup::{shipped_path, skipped};
use common::spawn::{assert_ok, printed, sheepdog_under, try_output};
use std::path::Path;

struct Image {
    width: usize,
    height: usize,
    rgb: Vec<u8>,
}

impl Image {
    fn read(path: &Path) -> Image {
        let decoder =
            png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!(
            info.color_type,
            png::ColorType::Rgb,
            "the screenshot is saved as RGB"
        );
        buf.truncate(info.buffer_size());
        Image {
            width: info.width as usize,
            height: info.height as usize,
            rgb: buf,
        }
    }

    fn at(&self, x: i64, y: i64) -> Option<[u8; 3]> {
        if x < 0 || y < 0 || x as usize >= self.width || y as usize >= self.height {
            return None;
        }
        let k = 3 * (y as usize * self.width + x as usize);
        Some([self.rgb[k], self.rgb[k + 1], self.rgb[k + 2]])
    }

    /// Whether some pixel within `r` of (x, y) satisfies `f`.
    fn near(&self, x: f64, y: f64, r: i64, f: impl Fn([u8; 3]) -> bool) -> bool {
        let (cx, cy) = (x.round() as i64, y.round() as i64);
        (-r..=r).any(|dy| (-r..=r).any(|dx| self.at(cx + dx, cy + dy).is_some_and(&f)))
    }

    fn count(
        &self,
        x0: usize,
        x1: usize,
        y0: usize,
        y1: usize,
        f: impl Fn([u8; 3]) -> bool,
    ) -> usize {
        (y0..y1)
            .flat_map(|y| (x0..x1).map(move |x| (x, y)))
            .filter(|&(x, y)| self.at(x as i64, y as i64).is_some_and(&f))
            .count()
    }
}

/// What this machine lacks to run the workbench in a virtual display, if anything.
fn missing_display() -> Option<String> {
    let on_path = |program: &str| {
        std::env::var_os("PATH")
            .is_some_and(|path| std::env::split_paths(&path).any(|d| d.join(program).is_file()))
    };
    let missing: Vec<&str> = [
        ("xvfb-run", on_path("xvfb-run")),
        ("xauth", on_path("xauth")),
        ("a Vulkan driver", vulkan_driver()),
    ]
    .into_iter()
    .filter(|(_, present)| !present)
    .map(|(what, _)| what)
    .collect();
    (!missing.is_empty()).then(|| format!("no {} here", missing.join(", no ")))
}

/// Whether a Vulkan loader and an installable client driver are here, where Debian's
/// packages put them.
fn vulkan_driver() -> bool {
    let loader = [
        "/usr/lib/x86_64-linux-gnu",
        "/usr/lib/aarch64-linux-gnu",
        "/usr/lib",
    ]
    .iter()
    .any(|d| Path::new(d).join("libvulkan.so.1").exists());
    let driver = ["/usr/share/vulkan/icd.d", "/etc/vulkan/icd.d"]
        .iter()
        .any(|d| std::fs::read_dir(d).is_ok_and(|mut e| e.next().is_some()));
    loader && driver
}

/// The workbench evolving a small run on the easy scene, with `extra` arguments, under
/// Xvfb: its screenshot after 200 frames, and what the screenshot's JSON says it shows;
/// `None`, having said why, where there is no virtual display to run it in.
/// The angles (degrees, every 22.5°) at which the pen's circle, `pen` = [x, y, radius] in
/// the model, is not drawn in green within 2 px of where `screen` puts it. An agent or a
/// trail drawn over the circle may hide a probe or two, depending on the step captured;
/// a misplaced pen misses nearly all of them.
fn pen_missed_at(
    img: &Image,
    pen: &serde_json::Value,
    screen: impl Fn(&serde_json::Value) -> (f64, f64),
) -> Vec<f64> {
    let green = |c: [u8; 3]| c[1] as i32 > c[0] as i32 + 40 && c[1] as i32 > c[2] as i32 + 40;
    let r = pen[2].as_f64().unwrap();
    (0..16)
        .map(|k| k as f64 * std::f64::consts::TAU / 16.0)
        .filter(|a| {
            let p = serde_json::json!([
                pen[0].as_f64().unwrap() + r * a.cos(),
                pen[1].as_f64().unwrap() + r * a.sin()
            ]);
            let (x, y) = screen(&p);
            !img.near(x, y, 2, green)
        })
        .map(f64::to_degrees)
        .collect()
}

fn screenshot(test: &str, extra: &[&str]) -> Option<(Image, serde_json::Value)> {
    if let Some(why) = missing_display() {
        skipped(
            test,
            "Xvfb and a Vulkan driver (apt-get install xvfb xauth mesa-vulkan-drivers libvulkan1)",
            &why,
        );
        return None;
    }
    let tmp = tempfile::tempdir().unwrap();
    let shot = tmp.path().join("workbench.png");
    let scene = shipped_path("easy");
    let out = try_output(
        sheepdog_under("xvfb-run", &["-a", "-s", "-screen 0 1280x800x24"])
            .args(["--scene", scene.to_str().unwrap(), "--population", "10", "--generations", "3"])
            .args(extra)
            .args(["--screenshot", shot.to_str().unwrap(), "--exit-after-frames", "200"])
            .current_dir(tmp.path()),
    )
    .expect("xvfb-run runs (install the packages .ci/run installs: xvfb mesa-vulkan-drivers libvulkan1)");
    let log = printed(&out);
    assert_ok(&out);
    assert!(!log.contains("panicked"), "the workbench panicked:\n{log}");
    let img = Image::read(&shot);
    let layout: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(tmp.path().join("workbench.png.json")).unwrap(),
    )
    .unwrap();
    Some((img, layout))
}

#[test]
fn the_workbench_draws_the_arena_where_the_simulation_says_and_its_panels() {
    let Some((img, layout)) = screenshot(
        "the_workbench_draws_the_arena_where_the_simulation_says_and_its_panels",
        &[],
    ) else {
        return;
    };
    assert_eq!((img.width, img.height), (1280, 800));

    // Not blank: a real picture has many colours.
    let mut colours: Vec<[u8; 3]> = img.rgb.chunks(3).map(|c| [c[0], c[1], c[2]]).collect();
    colours.sort();
    colours.dedup();
    assert!(
        colours.len() > 200,
        "only {} distinct colours",
        colours.len()
    );

    // The model's frame to the screen: the arena camera fits 640 world units in the smaller
    // side of its viewport, centred on the arena's centre.
    let v = &layout["arena_viewport"];
    let (vx, vy, vw, vh) = (
        v["x"].as_f64().unwrap(),
        v["y"].as_f64().unwrap(),
        v["width"].as_f64().unwrap(),
        v["height"].as_f64().unwrap(),
    );
    assert!(
        vx >= 250.0 && vx + vw <= 1280.0 - 350.0,
        "the arena sits between the panels: {v}"
    );
    let scale = vw.min(vh) / layout["view_size"].as_f64().unwrap();
    let screen = |p: &serde_json::Value| {
        (
            vx + vw / 2.0 + (p[0].as_f64().unwrap() - 300.0) * scale,
            vy + vh / 2.0 + (p[1].as_f64().unwrap() - 300.0) * scale,
        )
    };

    let missed = pen_missed_at(&img, &layout["pen"], screen);
    assert!(
        missed.len() <= 3,
        "the pen's edge is not drawn at {missed:.1?} degrees"
    );
    let orange = |c: [u8; 3]| c[0] > 170 && (70..=200).contains(&c[1]) && c[2] < 110;
    let dogs = layout["dogs"].as_array().unwrap();
    assert_eq!(dogs.len(), 20);
    let seen = dogs.iter().filter(|p| {
        let (x, y) = screen(p);
        img.near(x, y, 4, orange)
    });
    assert!(
        seen.count() >= 18,
        "dogs are drawn where the simulation has them"
    );
    let white = |c: [u8; 3]| c.iter().all(|&v| v > 190);
    let sheep = layout["sheep"].as_array().unwrap();
    let drawn = sheep.iter().filter(|p| {
        let (x, y) = screen(p);
        img.near(x, y, 3, white)
    });
    assert!(
        drawn.count() * 10 >= sheep.len() * 8,
        "sheep are drawn where the simulation has them"
    );
    // Nothing is drawn where the simulation has no agent: the arena's corners are empty.
    let (cx, cy) = screen(&serde_json::json!([12.0, 12.0]));
    assert!(
        !img.near(cx, cy, 3, orange)
            || dogs
                .iter()
                .any(|p| p[0].as_f64().unwrap() < 30.0 && p[1].as_f64().unwrap() < 30.0)
    );

    // The panels: text (bright pixels) on the left and on the right of the arena.
    let bright = |c: [u8; 3]| c.iter().map(|&v| v as u32).sum::<u32>() > 450;
    assert!(
        img.count(0, vx as usize - 5, 40, 760, bright) > 400,
        "the controls panel has text"
    );
    assert!(
        img.count((vx + vw) as usize + 5, 1280, 40, 760, bright) > 400,
        "the results panel has text"
    );
}

/// Compare mode: two arenas side by side, the camera fitting both, each drawn where its
/// trial has its agents; the compared one (the Strömbom baseline) at the shown one's step.
#[test]
fn compare_mode_draws_both_arenas_where_their_trials_say() {
    let Some((img, layout)) = screenshot(
        "compare_mode_draws_both_arenas_where_their_trials_say",
        &["--compare", "strombom"],
    ) else {
        return;
    };
    let compared = &layout["compared"];
    assert!(compared.is_object(), "a second arena: {layout}");
    let v = &layout["arena_viewport"];
    let (vx, vy, vw, vh) = (
        v["x"].as_f64().unwrap(),
        v["y"].as_f64().unwrap(),
        v["width"].as_f64().unwrap(),
        v["height"].as_f64().unwrap(),
    );
    let width = layout["view_width"].as_f64().unwrap();
    assert_eq!(width, 2.0 * layout["view_size"].as_f64().unwrap());
    let scale = (vw / width).min(vh / layout["view_size"].as_f64().unwrap());
    // A model point of the arena centred at world x `centre` on the screen.
    let screen = |centre: f64, p: &serde_json::Value| {
        (
            vx + vw / 2.0 + (centre + p[0].as_f64().unwrap() - 300.0) * scale,
            vy + vh / 2.0 + (p[1].as_f64().unwrap() - 300.0) * scale,
        )
    };
    let centres = [
        layout["centre"][0].as_f64().unwrap(),
        compared["centre"][0].as_f64().unwrap(),
    ];
    assert!(
        centres[0] < 0.0 && centres[1] > 0.0,
        "side by side: {centres:?}"
    );
    for centre in centres {
        let missed = pen_missed_at(&img, &layout["pen"], |p| screen(centre, p));
        assert!(
            missed.len() <= 3,
            "the pen of the arena at {centre} is not drawn at {missed:.1?} degrees"
        );
    }
    let orange = |c: [u8; 3]| c[0] > 170 && (70..=200).contains(&c[1]) && c[2] < 110;
    for (centre, dogs) in [
        (centres[0], &layout["dogs"]),
        (centres[1], &compared["dogs"]),
    ] {
        let dogs = dogs.as_array().unwrap();
        assert_eq!(dogs.len(), 20);
        let seen = dogs
            .iter()
            .filter(|p| {
                let (x, y) = screen(centre, p);
                img.near(x, y, 3, orange)
            })
            .count();
        assert!(
            seen >= 18,
            "{seen} of the dogs of the arena at {centre} are drawn where their trial has them"
        );
    }
}
