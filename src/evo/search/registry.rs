//! Every search the tool can run, in the study's order: the thesis' six, then the rest,
//! then any added at run time (`register`, for a search defined outside the crate). The
//! command line, experiment files, the workbench's menus, the report and Python take their
//! lists from here, so adding a search is its file and one line below.

use super::cma_me::CMA_ME;
use super::deep_grid::DEEP_GRID;
use super::interface::Search;
use super::map_elites::{MHET, MHOM};
use super::ssga::{AMHET, ASHET, SHET, SHOM};
use std::sync::RwLock;

/// The searches built in, in the order tables list them.
static BUILT_IN: &[&dyn Search] = &[
    &SHOM, &SHET, &MHOM, &MHET, &ASHET, &AMHET, &CMA_ME, &DEEP_GRID,
];

/// Searches registered at run time, after the built-in ones.
static ADDED: RwLock<Vec<&'static dyn Search>> = RwLock::new(Vec::new());

/// Every search, built in first, then those registered, each in its order.
pub fn all() -> Vec<&'static dyn Search> {
    let added = ADDED.read().unwrap_or_else(|e| e.into_inner());
    BUILT_IN
        .iter()
        .copied()
        .chain(added.iter().copied())
        .collect()
}

/// The search of this name or file identifier, in any case ("mhom", "Mhom", "MHOM").
pub fn find(name: &str) -> Option<&'static dyn Search> {
    all()
        .into_iter()
        .find(|s| s.name().eq_ignore_ascii_case(name) || s.identifier().eq_ignore_ascii_case(name))
}

/// Adds `search` after every search known so far, unless its names are malformed or taken.
pub fn register(search: &'static dyn Search) -> Result<(), String> {
    if let Some(problem) = name_problem(search) {
        return Err(problem);
    }
    let mut added = ADDED.write().unwrap_or_else(|e| e.into_inner());
    let taken = BUILT_IN.iter().chain(added.iter()).find(|s| {
        [s.name(), s.identifier(), s.label()].iter().any(|n| {
            [search.name(), search.identifier(), search.label()]
                .iter()
                .any(|m| n.eq_ignore_ascii_case(m))
        })
    });
    if let Some(other) = taken {
        return Err(format!(
            "a search named `{}` is registered already: `{}` ({})",
            search.name(),
            other.name(),
            other.about()
        ));
    }
    added.push(search);
    Ok(())
}

/// Why a search's names cannot name it, if they cannot: a name of lower case letters,
/// digits and `-` starting with a letter, an identifier of letters and digits starting
/// with a capital, and a label of 1 to 16 letters, digits, `-`, `_` or `.` (so that a
/// table's column fits it).
pub fn name_problem(search: &dyn Search) -> Option<String> {
    let (name, identifier, label) = (search.name(), search.identifier(), search.label());
    let starts = |s: &str, f: fn(&char) -> bool| s.chars().next().as_ref().is_some_and(f);
    if !starts(name, char::is_ascii_lowercase)
        || !name
            .chars()
            .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-')
    {
        return Some(format!(
            "`{name}` cannot name a search: use lower case letters, digits and -, from a letter"
        ));
    }
    if !starts(identifier, char::is_ascii_uppercase)
        || !identifier.chars().all(|c| c.is_ascii_alphanumeric())
    {
        return Some(format!(
            "`{identifier}` cannot be the identifier files write search `{name}` as: use letters and digits, from a capital"
        ));
    }
    let allowed = |c: char| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.');
    if label.is_empty() || label.len() > 16 || !label.chars().all(allowed) {
        return Some(format!(
            "`{label}` cannot label search `{name}`: use 1 to 16 letters, digits, -, _ and ."
        ));
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_built_in_searches_are_well_named_and_distinct() {
        for s in BUILT_IN {
            assert_eq!(name_problem(*s), None);
        }
        let mut names: Vec<&str> = BUILT_IN.iter().map(|s| s.name()).collect();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), BUILT_IN.len());
        assert_eq!(find("MHOM").unwrap().name(), "mhom");
        assert_eq!(find("Amhet").unwrap().label(), "AMHET");
        assert!(find("cma").is_none());
        assert_eq!(find("cma-me").unwrap().identifier(), "CmaMe");
    }

    #[test]
    fn a_taken_name_is_refused() {
        let e = register(&SHOM).unwrap_err();
        assert!(e.contains("registered already"), "{e}");
        assert_eq!(all().len(), BUILT_IN.len());
    }
}
