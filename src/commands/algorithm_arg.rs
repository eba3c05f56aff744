//! `--algorithm`: any registered search, by name, each listed in `--help` with its line.

use crate::evo::Algorithm;
use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};

/// Parses a registered search's name; `--help` lists every one of them.
pub fn parser() -> impl TypedValueParser<Value = Algorithm> {
    let values = Algorithm::all()
        .into_iter()
        .map(|a| PossibleValue::new(a.name()).help(a.search().about()));
    PossibleValuesParser::new(values).map(|name| {
        name.parse::<Algorithm>()
            .expect("clap passes only the names it lists")
    })
}
