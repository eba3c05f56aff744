//! What makes the model fast, apart from the model's rules: each kernel computes exactly
//! something the model defines, is named for it, and is tested against a plain twin (the
//! library function, the one-agent form, or a scan of every ray), the way memchr pairs each
//! fast routine with a naive one. `tests/differential/` holds the whole fast simulation
//! to the reference model (`sim::reference`).
//!
//! The kernels are the bottom of `sim`: they work on types they own (`Vec2`, lanes, masks,
//! rays and sightings, slices of positions) and import nothing of the model, which calls
//! them. Only their tests reach up, to hold a kernel to the model's one-agent twin.
//!
//! | kernel | computes | its twin |
//! |---|---|---|
//! | `vec2` | a point or direction in the plane | — (plain arithmetic) |
//! | `lanes` | four f64 side by side, and `Real`: one source for one number and four | scalar f64 operations |
//! | `branchless` | comparisons and choices with masks, not branches | `<`, `<=`, `==`, `if` |
//! | `math` | sin and cos, atan2, a coarse atan2 | the library's functions |
//! | `single_lanes` | eight f32 side by side, and `Single`: one source for one number and eight | scalar f32 operations |
//! | `tanh_single` | tanh in f32, for the networks | the library's tanh |
//! | `gaussian` | ln, and pairs of normal draws by Box–Muller | the library's ln, sin and cos (`Rng::normal_pair`) |
//! | `ray_choice` | which rays can meet an object first | testing every ray |
//! | `nearest_hit` | the nearest hit so far, and the tie rule | the plain rule |
//! | `cells` | a uniform grid of cells: the points near a place, the nearest point | every point |
//! | `candidates` | who may be near whom, kept between steps while no agent has moved half a skin (Verlet lists): made by every pair, or by cells from 256 agents | every pair |
//! | `neighbours` | who is near whom, within what any sensor can react to: by every pair, or by candidates from 64 agents | every pair (the pair path, and the reference) |
//! | `moves` | four agents' moves at once | `Pose::turned_and_moved` |
//! | `samples` | the descriptors' sums in lanes | plain sums |
//! | `dispatch` | the step compiled for AVX2 where the processor has it | the baseline build |

pub mod branchless;
pub mod candidates;
pub mod cells;
pub mod dispatch;
pub mod gaussian;
pub mod lanes;
pub mod math;
pub mod moves;
pub mod nearest_hit;
pub mod neighbours;
pub mod ray_choice;
pub mod samples;
pub mod single_lanes;
pub mod tanh_single;
pub mod vec2;
