//! A swarm's controllers (docs/MODEL.md §5, §16): the networks of its dogs (one for every
//! dog, or one per dog) or a hand-designed rule every dog runs, as given (`Team`), owned
//! (`Swarm`) and made ready to step (`Controllers`).

use super::baseline::Baseline;
use super::kernels::single_lanes::SINGLE_LANES;
use super::network::{GENES, Network, NetworkLanes, Weights};

/// The controllers of a swarm: one network for every dog, one per dog, or a
/// hand-designed rule that every dog runs (docs/MODEL.md §16).
#[derive(Clone, Copy, Debug)]
pub enum Team<'a> {
    Homogeneous(&'a Weights),
    Heterogeneous(&'a [Weights]),
    Baseline(&'a Baseline),
}

impl Team<'_> {
    /// The network weights dog `dog` runs; None for a baseline.
    pub fn weights(&self, dog: usize) -> Option<&Weights> {
        match self {
            Team::Homogeneous(w) => Some(w),
            Team::Heterogeneous(ws) => Some(&ws[dog]),
            Team::Baseline(_) => None,
        }
    }
}

/// A swarm's controllers, owned: networks (one for every dog, or one per dog) or a
/// baseline every dog runs.
#[derive(Clone, Debug, PartialEq)]
pub enum Swarm {
    Networks(Vec<Weights>),
    Baseline(Baseline),
}

impl Swarm {
    /// The team to run: one network is every dog's; several are one per dog.
    pub fn team(&self) -> Team<'_> {
        match self {
            Swarm::Networks(ws) if ws.len() == 1 => Team::Homogeneous(&ws[0]),
            Swarm::Networks(ws) => Team::Heterogeneous(ws),
            Swarm::Baseline(b) => Team::Baseline(b),
        }
    }
}

/// A team made ready to step, once per trial: its networks, or its rule.
#[derive(Clone, Debug)]
pub enum Controllers {
    Networks(NetworkTeam),
    Baseline(Baseline),
}

impl Controllers {
    pub fn new(team: Team) -> Self {
        match team {
            Team::Baseline(b) => Controllers::Baseline(b.clone()),
            networks => Controllers::Networks(NetworkTeam::new(networks)),
        }
    }

    /// Dog `dog`'s network; None for a baseline.
    pub fn network(&self, dog: usize) -> Option<&Network> {
        match self {
            Controllers::Networks(n) => Some(n.network(dog)),
            Controllers::Baseline(_) => None,
        }
    }
}

/// A team's networks: one per dog, and the same eight dogs at a time for stepping
/// (`NetworkLanes`). A homogeneous team has one of each, which every dog uses.
#[derive(Clone, Debug)]
pub struct NetworkTeam {
    networks: Vec<Network>,
    /// Group g runs dogs 8g..8g+7; lanes past the last dog hold an idle network.
    lanes: Vec<NetworkLanes>,
}

impl NetworkTeam {
    /// `team` must be of networks, not a baseline.
    fn new(team: Team) -> Self {
        let networks: Vec<Network> = match team {
            Team::Homogeneous(w) => vec![Network::new(w)],
            Team::Heterogeneous(ws) => ws.iter().map(Network::new).collect(),
            Team::Baseline(_) => unreachable!("a baseline has no networks"),
        };
        let lanes = match team {
            Team::Heterogeneous(_) => {
                let idle = Network::new(&[0.0; GENES]);
                networks
                    .chunks(SINGLE_LANES)
                    .map(|group| {
                        NetworkLanes::new(std::array::from_fn(|l| group.get(l).unwrap_or(&idle)))
                    })
                    .collect()
            }
            _ => vec![NetworkLanes::new([&networks[0]; SINGLE_LANES])],
        };
        NetworkTeam { networks, lanes }
    }

    /// The networks of dogs 8g..8g+7.
    pub fn lanes(&self, group: usize) -> &NetworkLanes {
        if self.lanes.len() == 1 {
            &self.lanes[0]
        } else {
            &self.lanes[group]
        }
    }

    pub fn network(&self, dog: usize) -> &Network {
        if self.networks.len() == 1 {
            &self.networks[0]
        } else {
            &self.networks[dog]
        }
    }
}
