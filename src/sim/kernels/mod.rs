//! What makes the model fast, apart from the model's rules: each kernel computes exactly
//! something the model defines, is named for it, and is tested against a plain twin (the
//! library function, the one-agent form, or a scan of every ray), the way memchr pairs each
//! fast routine with a naive one. `tests/differential.rs` holds the whole fast simulation
//! to the reference model (`sim::reference`).
//!
//! | kernel | computes | its twin |
//! |---|---|---|
//! | `lanes` | four f64 side by side, and `Real`: one source for one number and four | scalar f64 operations |
//! | `branchless` | comparisons and choices with masks, not branches | `<`, `<=`, `==`, `if` |
//! | `math` | sin and cos, atan2, tanh, a coarse atan2 | the library's functions |
//! | `ray_choice` | which rays can meet an object first | testing every ray |
//! | `nearest_hit` | the nearest hit so far, and the tie rule | the plain rule |
//! | `neighbours` | who is near whom, within what any sensor can react to | every pair (the reference) |
//! | `four_dogs` | four dogs' pen sensors, inputs and networks at once | one dog at a time |
//! | `moves` | four agents' moves at once | `Pose::turned_and_moved` |
//! | `samples` | the descriptors' sums in lanes | plain sums |
//! | `dispatch` | the step compiled for AVX2 where the processor has it | the baseline build |

pub mod branchless;
pub mod dispatch;
pub mod four_dogs;
pub mod lanes;
pub mod math;
pub mod moves;
pub mod nearest_hit;
pub mod neighbours;
pub mod ray_choice;
pub mod samples;
mod tanh_table;
