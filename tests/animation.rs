//! Animated replays (`sheepdog::animation`, `replay --animation`, `evaluate --animation`):
//! the GIF decodes with the decoder crate, has a frame for every `every`-th step, and at
//! the positions its sidecar gives, its pixels carry the colours of the dogs, the sheep and
//! the pen; struck dogs are marked only from their perturbation's step on; panels side by
//! side start from the same sheep.

mod common;

use common::files::in_crate;
use common::setup::{champion, shipped_scene};
use common::spawn::{assert_ok, assert_refused, output, printed, sheepdog};
use serde_json::Value;
use sheepdog::animation::colours::{self, Rgb};
use sheepdog::animation::{Animation, Recording, Style};
use sheepdog::experiment::animation_file::{sidecar_path, write_animation};
use sheepdog::experiment::perturbation_file::find_perturbation;
use sheepdog::sim::Team;
use sheepdog::sim::perturbation::PerturbedScene;
use std::path::Path;

/// A decoded animation: its width, its height, and each frame's pixels with its delay.
type Decoded = (u32, u32, Vec<(Vec<[u8; 3]>, u16)>);

/// Every frame of a GIF as whole RGB images, composited as a browser shows them (each
/// frame's rectangle over the last, its transparent pixels leaving what was there), with
/// its delay.
fn decode(path: &Path) -> Decoded {
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let mut decoder = options
        .read_info(std::fs::File::open(path).unwrap())
        .unwrap();
    let (w, h) = (decoder.width() as usize, decoder.height() as usize);
    let mut canvas = vec![[0u8; 3]; w * h];
    let mut frames = Vec::new();
    while let Some(f) = decoder.read_next_frame().unwrap() {
        for y in 0..f.height as usize {
            for x in 0..f.width as usize {
                let k = 4 * (y * f.width as usize + x);
                if f.buffer[k + 3] == 0 {
                    continue;
                }
                let at = (f.top as usize + y) * w + f.left as usize + x;
                canvas[at] = [f.buffer[k], f.buffer[k + 1], f.buffer[k + 2]];
            }
        }
        frames.push((canvas.clone(), f.delay));
    }
    (w as u32, h as u32, frames)
}

fn hex(v: &Value) -> Rgb {
    let s = v.as_str().unwrap().trim_start_matches('#');
    let byte = |k: usize| u8::from_str_radix(&s[k..k + 2], 16).unwrap();
    Rgb([byte(0), byte(2), byte(4)])
}

fn pixel(frame: &[[u8; 3]], width: u32, px: f64, py: f64) -> Rgb {
    Rgb(frame[py.floor() as usize * width as usize + px.floor() as usize])
}

fn distance(a: &Value, b: &Value) -> f64 {
    let d = |k: &str| a[k].as_f64().unwrap() - b[k].as_f64().unwrap();
    d("px").hypot(d("py"))
}

/// Checks every agent of every frame that nothing else is drawn over: its centre pixel has
/// its colour; and the pen's floor where no agent or trail can be. Returns how many agents
/// were checked.
fn check_pixels(path: &Path, trails: bool) -> usize {
    let sidecar: Value =
        serde_json::from_slice(&std::fs::read(sidecar_path(path)).unwrap()).unwrap();
    let (w, h, frames) = decode(path);
    assert_eq!(
        (w, h),
        (
            sidecar["width"].as_u64().unwrap() as u32,
            sidecar["height"].as_u64().unwrap() as u32
        )
    );
    assert_eq!(frames.len() as u64, sidecar["frames"].as_u64().unwrap());
    let mut checked = 0;
    for panel in sidecar["panels"].as_array().unwrap() {
        let dog_r = panel["dog_radius_px"].as_f64().unwrap();
        let sheep_r = panel["sheep_radius_px"].as_f64().unwrap();
        // What a body's pixels may be covered by: another dog's body, heading and ring;
        // another sheep's body and heading.
        let (dog_reach, sheep_reach) = (dog_r + 12.0, sheep_r + 5.0);
        for (k, f) in panel["frames"].as_array().unwrap().iter().enumerate() {
            let frame = &frames[k].0;
            let dogs = f["dogs"].as_array().unwrap();
            let sheep = f["sheep"].as_array().unwrap();
            // An agent's centre pixel has `colour`, unless something else can cover it.
            let mut expect = |agent: &Value, alone: bool, colour: Rgb, what: String| {
                if alone {
                    let (px, py) = (agent["px"].as_f64().unwrap(), agent["py"].as_f64().unwrap());
                    let got = pixel(frame, w, px, py);
                    assert_eq!(got, colour, "{what} in frame {k} of {}", path.display());
                    checked += 1;
                }
            };
            for (i, d) in dogs.iter().enumerate() {
                let alone = dogs
                    .iter()
                    .enumerate()
                    .all(|(j, o)| j == i || distance(d, o) > dog_reach + dog_r);
                expect(d, alone, hex(&d["colour"]), format!("dog {i}"));
            }
            for (i, s) in sheep.iter().enumerate() {
                let alone = dogs.iter().all(|o| distance(s, o) > dog_reach + sheep_r)
                    && sheep
                        .iter()
                        .enumerate()
                        .all(|(j, o)| j == i || distance(s, o) > sheep_reach + sheep_r);
                expect(s, alone, colours::SHEEP, format!("sheep {}", s["id"]));
            }
            if !trails {
                let pen = &f["pen"];
                let clear = dogs
                    .iter()
                    .chain(sheep)
                    .all(|a| distance(pen, a) > dog_reach + dog_r);
                if clear {
                    let got = pixel(
                        frame,
                        w,
                        pen["px"].as_f64().unwrap(),
                        pen["py"].as_f64().unwrap(),
                    );
                    assert_eq!(got, colours::PEN_FLOOR, "the pen's centre in frame {k}");
                }
            }
        }
    }
    checked
}

fn champion_recording(perturbation: Option<&str>, seed: u64) -> Recording {
    let scene = shipped_scene("easy");
    let perturbation = perturbation.map(|name| find_perturbation(None, name, &scene).unwrap());
    let perturbed = PerturbedScene::of(&scene, perturbation.as_ref());
    let w = champion();
    let dogs = scene.dogs.count as usize;
    Recording::record(
        &perturbed,
        Team::Homogeneous(&w),
        seed,
        vec![0; dogs],
        "champion".into(),
    )
}

#[test]
fn an_animation_decodes_with_a_frame_every_k_steps_and_its_agents_in_their_colours() {
    let dir = tempfile::tempdir().unwrap();
    for (trail, every) in [(0, 8), (Style::DEFAULT_TRAIL, 4)] {
        let animation = Animation {
            panels: vec![champion_recording(None, 11)],
            style: Style { size: 300, trail },
            every,
        };
        let path = dir.path().join(format!("champion-{trail}.gif"));
        let written = write_animation(&path, &animation).unwrap();
        let (_, _, frames) = decode(&path);
        // 800 steps: the start and every `every`-th step to the last.
        assert_eq!(frames.len(), 800 / every as usize + 1);
        assert_eq!(written.frames, frames.len());
        assert_eq!(
            frames[1].1, every as u16,
            "every steps at 100 steps a second"
        );
        assert!(frames.last().unwrap().1 > 100, "the last frame is held");
        let checked = check_pixels(&path, trail > 0);
        assert!(
            checked > 1000,
            "only {checked} agents stood clear enough to check"
        );
    }
}

#[test]
fn trails_draw_each_dogs_past_path() {
    let dir = tempfile::tempdir().unwrap();
    let r = champion_recording(None, 11);
    let decoded = |trail: u32| {
        let path = dir.path().join(format!("trails-{trail}.gif"));
        let animation = Animation {
            panels: vec![r.clone()],
            style: Style { size: 400, trail },
            every: 4,
        };
        write_animation(&path, &animation).unwrap();
        decode(&path)
    };
    let ((w, _, with), (_, _, without)) = (decoded(200), decoded(0));
    let layout = sheepdog::animation::draw::Layout::new(400, r.arena, r.body_radius);
    // Frame 100 shows step 400. Where a dog that has since moved on was at step 380 (a
    // point of its trail) is drawn with trails and is the plain background without them.
    let (mut moved, mut drawn) = (0, 0);
    for i in 0..r.moments[380].dogs.len() {
        let p = r.moments[380].dogs[i].position;
        let clear = r.moments[400]
            .dogs
            .iter()
            .map(|d| d.position)
            .chain(r.moments[400].sheep.iter().map(|(_, s)| s.position))
            .all(|q| (p - q).length() > 20.0);
        if !clear {
            continue; // an agent is drawn over it
        }
        let (px, py) = layout.px(p.x, p.y);
        let (px, py) = (px as f64, py as f64);
        moved += 1;
        if pixel(&without[100].0, w, px, py) == colours::BACKGROUND
            && pixel(&with[100].0, w, px, py) != colours::BACKGROUND
        {
            drawn += 1;
        }
    }
    assert!(moved >= 5, "only {moved} dogs moved clear of every agent");
    assert!(
        drawn * 10 >= moved * 8,
        "{drawn} of {moved} dogs' trails pass where they were 20 steps ago"
    );
}

#[test]
fn struck_dogs_are_marked_only_from_the_perturbations_step_on() {
    let dir = tempfile::tempdir().unwrap();
    let r = champion_recording(Some("stop-2"), 11);
    // Step by step: no dog marked before the fault's step, two from it on.
    let struck_at = |s: usize| {
        r.moments[s]
            .effects
            .iter()
            .filter(|e| !e.is_empty())
            .count()
    };
    assert_eq!((struck_at(199), struck_at(200), struck_at(800)), (0, 2, 2));
    let path = dir.path().join("stop-2.gif");
    let animation = Animation {
        panels: vec![r],
        style: Style {
            size: 400,
            trail: 0,
        },
        every: 4,
    };
    write_animation(&path, &animation).unwrap();
    check_pixels(&path, false);
    let sidecar: Value =
        serde_json::from_slice(&std::fs::read(sidecar_path(&path)).unwrap()).unwrap();
    let (w, _, frames) = decode(&path);
    let stopped = colours::STOPPED.hex();
    let ring = sidecar["panels"][0]["fault_ring_px"].as_f64().unwrap();
    let mut rings = 0;
    for (k, f) in sidecar["panels"][0]["frames"]
        .as_array()
        .unwrap()
        .iter()
        .enumerate()
    {
        let step = f["step"].as_u64().unwrap();
        let struck: Vec<&Value> = f["dogs"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|d| d["struck"] == true)
            .collect();
        if step < 200 {
            assert!(
                struck.is_empty(),
                "a dog struck at step {step}, before the fault's step 200"
            );
            assert!(
                f["dogs"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .all(|d| d["colour"] != stopped.as_str())
            );
        } else {
            assert_eq!(
                struck.len(),
                2,
                "stop-2 strikes 2 dogs from step 200 (step {step})"
            );
            for d in struck {
                assert_eq!(d["colour"], stopped.as_str());
                // The red ring: its pixels at the ring's radius left of the dog's centre
                // are red, unless another agent is near.
                let (px, py) = (d["px"].as_f64().unwrap() - ring, d["py"].as_f64().unwrap());
                let Rgb([red, green, blue]) = pixel(&frames[k].0, w, px, py);
                let alone = f["dogs"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .chain(f["sheep"].as_array().unwrap())
                    .all(|o| o == d || distance(d, o) > 20.0);
                if alone {
                    assert!(
                        red > 150 && green < 110 && blue < 110,
                        "no red ring around a struck dog at step {step}: {:?}",
                        [red, green, blue]
                    );
                    rings += 1;
                }
            }
        }
    }
    assert!(
        rings > 50,
        "only {rings} struck dogs stood clear enough to see their rings"
    );
}

#[test]
fn panels_side_by_side_start_from_the_same_sheep() {
    let dir = tempfile::tempdir().unwrap();
    let nominal = champion_recording(None, 5);
    let faulty = champion_recording(Some("stop-5"), 5);
    let path = dir.path().join("pair.gif");
    let animation = Animation {
        panels: vec![faulty, nominal],
        style: Style {
            size: 300,
            trail: 0,
        },
        every: 10,
    };
    write_animation(&path, &animation).unwrap();
    let (w, h, _) = decode(&path);
    assert_eq!((w, h), (600, 300));
    check_pixels(&path, false);
    let sidecar: Value =
        serde_json::from_slice(&std::fs::read(sidecar_path(&path)).unwrap()).unwrap();
    let start = |k: usize| -> Vec<(f64, f64)> {
        sidecar["panels"][k]["frames"][0]["sheep"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| (s["x"].as_f64().unwrap(), s["y"].as_f64().unwrap()))
            .collect()
    };
    assert_eq!(start(0), start(1));
    assert_eq!(sidecar["panels"][1]["left_px"], 300.0);
}

#[test]
fn the_command_line_animates_an_evaluated_trial_and_refuses_a_name_that_is_not_gif() {
    let dir = tempfile::tempdir().unwrap();
    let gif = dir.path().join("sub").join("herder.gif");
    let out = output(
        sheepdog()
            .args(["evaluate", "--scene", "easy", "--genome"])
            .arg(in_crate("tests/data/herder.ron"))
            .args([
                "--trials",
                "3",
                "--animate-trial",
                "2",
                "--every",
                "16",
                "--size",
                "200",
                "--animation",
            ])
            .arg(&gif),
    );
    assert_ok(&out);
    let text = printed(&out);
    assert!(text.contains("(51 frames"), "{text}");
    assert!(text.contains("trial 2"), "{text}");
    let (w, h, frames) = decode(&gif);
    assert_eq!((w, h, frames.len()), (200, 200, 51));
    check_pixels(&gif, true);

    // The herder baseline animated into `path`, with `extra` options: refused, its message.
    let refused = |extra: &[&str], path: &Path| {
        assert_refused(&output(
            sheepdog()
                .args(["evaluate", "--scene", "easy", "--controller", "herder"])
                .args(extra)
                .arg("--animation")
                .arg(path),
        ))
    };
    let png = dir.path().join("herder.png");
    let message = refused(&[], &png);
    assert!(
        message.contains("herder.png") && message.contains(".gif"),
        "{message}"
    );
    assert!(!png.exists());
    let message = refused(&["--trials", "2", "--animate-trial", "2"], &gif);
    assert!(message.contains("--animate-trial 2"), "{message}");
    let message = refused(&[], &dir.path().join(".gif"));
    assert!(message.contains("must end in .gif"), "{message}");
}

#[test]
fn a_heterogeneous_swarms_dogs_are_drawn_in_their_controllers_colours() {
    let dir = tempfile::tempdir().unwrap();
    let scene = shipped_scene("easy");
    let dogs = scene.dogs.count as usize;
    let controllers: Vec<_> = (0..dogs as u64).map(common::setup::weights_from).collect();
    let r = Recording::record(
        &PerturbedScene::nominal(&scene),
        Team::Heterogeneous(&controllers),
        3,
        (0..dogs).collect(),
        "heterogeneous".into(),
    );
    let path = dir.path().join("heterogeneous.gif");
    let animation = Animation {
        panels: vec![r],
        style: Style {
            size: 400,
            trail: 0,
        },
        every: 20,
    };
    write_animation(&path, &animation).unwrap();
    assert!(check_pixels(&path, false) > 100);
    let sidecar: Value =
        serde_json::from_slice(&std::fs::read(sidecar_path(&path)).unwrap()).unwrap();
    let first = &sidecar["panels"][0]["frames"][0]["dogs"];
    for i in 0..dogs {
        assert_eq!(
            hex(&first[i]["colour"]),
            colours::controller_colour(i),
            "dog {i}"
        );
    }
}
