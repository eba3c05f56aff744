//! The simulation version a run's files record, against this build's: a run written by
//! another version is not damaged, but its trials come out differently here, so what is
//! replayed or measured of it differs from its record.

use crate::sim::SIMULATION_VERSION;

/// A warning, naming both versions, when `what` (a file or a run) was written by another
/// simulation version than this build's.
pub fn version_warning(what: &str, recorded: u32) -> Option<String> {
    (recorded != SIMULATION_VERSION).then(|| {
        format!(
            "{what} was written by simulation version {recorded}, and this build simulates version {SIMULATION_VERSION}, whose trials come out differently: what it recorded is not what this build replays or measures"
        )
    })
}

/// Reads a file's `simulation_version: N` as `Some(N)`; with `#[serde(default)]`, a file
/// written before files recorded it reads as None.
pub(super) fn recorded<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<u32>, D::Error> {
    <u32 as serde::Deserialize>::deserialize(d).map(Some)
}
