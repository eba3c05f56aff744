//! `sheepdog slurm` and `sheepdog status`: the scripts as written (no cluster needed), a
//! run stopped by SIGTERM, and a real single-node Slurm cluster running a small study to
//! the same bits as a local batch, with a task cancelled mid-run and resubmitted.

#[path = "../common/mod.rs"]
mod common;

mod cluster;
mod real_cluster;
mod scripts;
mod sigterm;
mod study;
