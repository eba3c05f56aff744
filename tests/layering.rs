//! The house keeps its plan: no file of `src` imports a file that imports it, by any
//! chain (no import circle); inside a folder, no two of its files or subfolders import each
//! other, even through others (a folder's parts rest one on another); and no source file is
//! over 500 lines unless its opening comment says why it is long.
//!
//! An import is a `use` of the crate's own code (`crate::…`, `super::…`, `self::…`, a child
//! module, or `sheepdog::…` from the binary) or such a path written inline, outside the
//! file's `#[cfg(test)]` items: a test module may reach the twin it checks. A path names
//! the deepest module file it reaches; through a folder's `mod.rs` (or `lib.rs`), whose
//! `pub use` lines only re-export, it names the file the item is defined in.
//!
//! Layers point one way too: `sim/kernels` below the model of `sim`, then `animation`
//! (drawing a trial), `evo`, `experiment`, `analysis`, `app` and the command line
//! (`commands`).
//!
//! `cargo test --test layering` runs it; on failure it prints every circle with the names
//! that tie each file to the next. The file is long because it holds its own small reader
//! of `use` trees and paths, so that the check needs nothing but the standard library.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// A file's lines more than this need a reason in its opening comment.
const MAX_LINES: usize = 500;
/// The words that give that reason.
const LONG_BECAUSE: &str = "long because";

/// Which crate a file belongs to: the library (`src/lib.rs`, the command line's `commands`
/// folder included) or the binary (`src/main.rs`, which only calls it).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Crate {
    Lib,
    Bin,
}

#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
struct Module {
    krate: Crate,
    path: Vec<String>,
}

struct Tree {
    src: PathBuf,
}

impl Tree {
    /// The file of a module, if it exists.
    fn file(&self, m: &Module) -> Option<PathBuf> {
        if m.path.is_empty() {
            return Some(self.src.join(match m.krate {
                Crate::Lib => "lib.rs",
                Crate::Bin => "main.rs",
            }));
        }
        let rel: PathBuf = m.path.iter().collect();
        let flat = self.src.join(&rel).with_extension("rs");
        let folder = self.src.join(&rel).join("mod.rs");
        [flat, folder].into_iter().find(|p| p.is_file())
    }

    /// The module a file is.
    fn module_of(&self, file: &Path) -> Module {
        let rel = file.strip_prefix(&self.src).unwrap();
        let mut path: Vec<String> = rel
            .iter()
            .map(|c| c.to_string_lossy().into_owned())
            .collect();
        let last = path.pop().unwrap();
        match last.as_str() {
            "mod.rs" => {}
            "lib.rs" | "main.rs" if path.is_empty() => {}
            other => path.push(other.trim_end_matches(".rs").to_string()),
        }
        let krate = if last == "main.rs" && path.is_empty() {
            Crate::Bin
        } else {
            Crate::Lib
        };
        Module { krate, path }
    }

    /// Whether a file is a folder's face (`mod.rs`, `lib.rs`, `main.rs`), whose re-exports are
    /// followed to the file that defines the item.
    fn is_face(file: &Path) -> bool {
        matches!(
            file.file_name().and_then(|n| n.to_str()),
            Some("mod.rs" | "lib.rs" | "main.rs")
        )
    }

    /// The file that a path from module `from` names, following a face's re-exports.
    fn resolve(&self, from: &Module, segments: &[String], depth: usize) -> Option<PathBuf> {
        let (mut at, rest) = match segments.first().map(String::as_str) {
            Some("crate") => (
                Module {
                    krate: from.krate,
                    path: Vec::new(),
                },
                &segments[1..],
            ),
            Some("sheepdog") if from.krate == Crate::Bin => (
                Module {
                    krate: Crate::Lib,
                    path: Vec::new(),
                },
                &segments[1..],
            ),
            Some("self") => (from.clone(), &segments[1..]),
            Some("super") => {
                let mut m = from.clone();
                let mut k = 0;
                while segments.get(k).map(String::as_str) == Some("super") {
                    m.path.pop();
                    k += 1;
                }
                (m, &segments[k..])
            }
            Some(first) => {
                // A child module of this one, or nothing of ours (std, serde, …).
                let mut child = from.clone();
                child.path.push(first.to_string());
                self.file(&child)?;
                (from.clone(), segments)
            }
            None => return None,
        };
        let mut k = 0;
        while k < rest.len() {
            let mut next = at.clone();
            next.path.push(rest[k].clone());
            if self.file(&next).is_none() {
                break;
            }
            at = next;
            k += 1;
        }
        let file = self.file(&at)?;
        if k < rest.len()
            && Tree::is_face(&file)
            && depth < 8
            && let Some(source) = self.reexport(&file, &at, &rest[k], depth)
        {
            return Some(source);
        }
        Some(file)
    }

    /// Where a face re-exports `name` from, if it does.
    fn reexport(&self, face: &Path, module: &Module, name: &str, depth: usize) -> Option<PathBuf> {
        let text = std::fs::read_to_string(face).ok()?;
        for decl in use_declarations(&code_lines(&text)) {
            if !decl.public {
                continue;
            }
            for path in decl.paths {
                if path.last().map(String::as_str) == Some(name) {
                    return self.resolve(module, &path, depth + 1);
                }
            }
        }
        None
    }
}

/// The file's lines without comments, the contents of string literals and its
/// `#[cfg(test)]` items.
fn code_lines(text: &str) -> Vec<String> {
    let stripped = strip(text);
    let lines: Vec<&str> = stripped.lines().collect();
    let mut kept = Vec::new();
    let mut i = 0;
    while i < lines.len() {
        if lines[i].trim() == "#[cfg(test)]" {
            // Skip the item: to its `;` or the close of its braces.
            i += 1;
            let mut depth = 0i32;
            let mut opened = false;
            while i < lines.len() {
                let line = lines[i];
                depth += line.matches('{').count() as i32 - line.matches('}').count() as i32;
                opened |= line.contains('{');
                i += 1;
                if (opened && depth <= 0) || (!opened && line.trim_end().ends_with(';')) {
                    break;
                }
            }
            continue;
        }
        kept.push(lines[i].to_string());
        i += 1;
    }
    kept
}

/// The text without comments and with every string and character literal emptied (its
/// quotes kept), line breaks kept where they were.
fn strip(text: &str) -> String {
    let chars: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len());
    let mut k = 0;
    let at = |k: usize| chars.get(k).copied().unwrap_or('\0');
    while k < chars.len() {
        let c = chars[k];
        if c == '/' && at(k + 1) == '/' {
            while k < chars.len() && chars[k] != '\n' {
                k += 1;
            }
        } else if c == '/' && at(k + 1) == '*' {
            k += 2;
            while k < chars.len() && !(chars[k] == '*' && at(k + 1) == '/') {
                if chars[k] == '\n' {
                    out.push('\n');
                }
                k += 1;
            }
            k += 2;
        } else if c == 'r'
            && !is_name(at(k.wrapping_sub(1)))
            && (at(k + 1) == '"' || (at(k + 1) == '#' && matches!(at(k + 2), '"' | '#')))
        {
            // A raw string: r"…" or r#"…"#.
            let mut hashes = 0;
            k += 1;
            while at(k) == '#' {
                hashes += 1;
                k += 1;
            }
            k += 1;
            out.push_str("\"\"");
            while k < chars.len() {
                if chars[k] == '"' && (1..=hashes).all(|h| at(k + h) == '#') {
                    k += 1 + hashes;
                    break;
                }
                if chars[k] == '\n' {
                    out.push('\n');
                }
                k += 1;
            }
        } else if c == '"' {
            k += 1;
            out.push_str("\"\"");
            while k < chars.len() && chars[k] != '"' {
                if chars[k] == '\\' {
                    k += 1;
                }
                if at(k) == '\n' {
                    out.push('\n');
                }
                k += 1;
            }
            k += 1;
        } else if c == '\'' && (at(k + 2) == '\'' || (at(k + 1) == '\\' && at(k + 3) == '\'')) {
            // A character literal ('{', '\n'); not a lifetime.
            out.push_str("' '");
            k += if at(k + 1) == '\\' { 4 } else { 3 };
        } else {
            out.push(c);
            k += 1;
        }
    }
    out
}

fn is_name(c: char) -> bool {
    c.is_alphanumeric() || c == '_'
}

struct UseDecl {
    public: bool,
    paths: Vec<Vec<String>>,
}

/// Every `use` declaration of the lines, each expanded into its paths.
fn use_declarations(lines: &[String]) -> Vec<UseDecl> {
    let text = lines.join("\n");
    let mut out = Vec::new();
    let mut rest = text.as_str();
    while let Some(at) = find_word(rest, "use") {
        let before = rest[..at].trim_end();
        let public = before.ends_with("pub") || before.ends_with(')');
        let after = &rest[at + 3..];
        let Some(end) = after.find(';') else { break };
        let tree = after[..end]
            .split_whitespace()
            .collect::<Vec<_>>()
            .join(" ");
        let tree = ["::", "{", "}", ","].iter().fold(tree, |t, sep| {
            t.replace(&format!(" {sep}"), sep)
                .replace(&format!("{sep} "), sep)
        });
        let mut paths = Vec::new();
        expand(&tree, &mut Vec::new(), &mut paths);
        out.push(UseDecl { public, paths });
        rest = &after[end + 1..];
    }
    out
}

/// The position of `word` standing alone (not part of a longer name), followed by a space.
fn find_word(text: &str, word: &str) -> Option<usize> {
    let bytes = text.as_bytes();
    let mut from = 0;
    while let Some(k) = text[from..].find(word) {
        let at = from + k;
        let before_ok =
            at == 0 || !(bytes[at - 1].is_ascii_alphanumeric() || bytes[at - 1] == b'_');
        let after_ok = bytes.get(at + word.len()) == Some(&b' ');
        if before_ok && after_ok {
            return Some(at);
        }
        from = at + word.len();
    }
    None
}

/// Expands a use tree (`a::{b::C, d::{E, F}}`) into its paths.
fn expand(tree: &str, prefix: &mut Vec<String>, out: &mut Vec<Vec<String>>) {
    let tree = tree.trim_start_matches("::");
    if let Some(open) = tree.find('{') {
        let head: Vec<String> = tree[..open]
            .split("::")
            .filter(|s| !s.is_empty())
            .map(String::from)
            .collect();
        let inner = &tree[open + 1..tree.rfind('}').unwrap_or(tree.len())];
        let n = prefix.len();
        prefix.extend(head);
        for part in split_top(inner) {
            expand(part, prefix, out);
        }
        prefix.truncate(n);
    } else {
        let name = tree.split(" as ").next().unwrap_or(tree);
        let mut path = prefix.clone();
        path.extend(
            name.split("::")
                .filter(|s| !s.is_empty() && *s != "self" && *s != "*")
                .map(String::from),
        );
        if !path.is_empty() {
            out.push(path);
        }
    }
}

/// Splits on the commas not inside braces.
fn split_top(s: &str) -> Vec<&str> {
    let (mut depth, mut start, mut parts) = (0, 0, Vec::new());
    for (k, c) in s.char_indices() {
        match c {
            '{' => depth += 1,
            '}' => depth -= 1,
            ',' if depth == 0 => {
                parts.push(&s[start..k]);
                start = k + 1;
            }
            _ => {}
        }
    }
    parts.push(&s[start..]);
    parts.into_iter().filter(|p| !p.is_empty()).collect()
}

/// Paths written inline (`crate::sim::rng::Rng::new`), outside `use` declarations.
fn inline_paths(lines: &[String]) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    let mut in_use = false;
    for line in lines {
        let t = line.trim_start();
        let starts_use =
            t.starts_with("use ") || t.starts_with("pub use ") || t.starts_with("pub(crate) use ");
        if starts_use || in_use {
            in_use = !line.contains(';');
            continue;
        }
        let mut word = String::new();
        let mut path: Vec<String> = Vec::new();
        let chars: Vec<char> = line.chars().collect();
        let mut k = 0;
        while k <= chars.len() {
            let c = chars.get(k).copied().unwrap_or(' ');
            if c.is_alphanumeric() || c == '_' {
                word.push(c);
                k += 1;
                continue;
            }
            let joined = c == ':' && chars.get(k + 1) == Some(&':');
            if !word.is_empty() {
                path.push(std::mem::take(&mut word));
            }
            if joined {
                k += 2;
                continue;
            }
            if path.len() > 1 {
                out.push(std::mem::take(&mut path));
            }
            path.clear();
            k += 1;
        }
    }
    out
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            out.push(p);
        }
    }
}

/// Every file's imports: file → (imported file → the paths that name it).
fn import_graph(tree: &Tree) -> BTreeMap<PathBuf, BTreeMap<PathBuf, BTreeSet<String>>> {
    let mut files = Vec::new();
    rust_files(&tree.src, &mut files);
    let mut graph = BTreeMap::new();
    for file in files {
        let text = std::fs::read_to_string(&file).unwrap();
        let lines = code_lines(&text);
        let module = tree.module_of(&file);
        let mut paths: Vec<Vec<String>> = use_declarations(&lines)
            .into_iter()
            .flat_map(|d| d.paths)
            .collect();
        paths.extend(inline_paths(&lines));
        let mut edges: BTreeMap<PathBuf, BTreeSet<String>> = BTreeMap::new();
        for path in paths {
            if let Some(target) = tree.resolve(&module, &path, 0)
                && target != file
            {
                edges.entry(target).or_default().insert(path.join("::"));
            }
        }
        graph.insert(file, edges);
    }
    graph
}

/// The strongly connected components of more than one file (Tarjan's algorithm).
fn circles(graph: &BTreeMap<PathBuf, BTreeMap<PathBuf, BTreeSet<String>>>) -> Vec<Vec<PathBuf>> {
    struct State<'a> {
        graph: &'a BTreeMap<PathBuf, BTreeMap<PathBuf, BTreeSet<String>>>,
        index: BTreeMap<&'a PathBuf, usize>,
        low: BTreeMap<&'a PathBuf, usize>,
        stack: Vec<&'a PathBuf>,
        on_stack: BTreeSet<&'a PathBuf>,
        found: Vec<Vec<PathBuf>>,
    }
    fn visit<'a>(s: &mut State<'a>, v: &'a PathBuf) {
        let n = s.index.len();
        s.index.insert(v, n);
        s.low.insert(v, n);
        s.stack.push(v);
        s.on_stack.insert(v);
        let graph = s.graph;
        for w in graph[v].keys() {
            let Some((w, _)) = graph.get_key_value(w) else {
                continue;
            };
            if !s.index.contains_key(w) {
                visit(s, w);
                let low = s.low[v].min(s.low[w]);
                s.low.insert(v, low);
            } else if s.on_stack.contains(w) {
                let low = s.low[v].min(s.index[w]);
                s.low.insert(v, low);
            }
        }
        if s.low[v] == s.index[v] {
            let mut component = Vec::new();
            while let Some(w) = s.stack.pop() {
                s.on_stack.remove(w);
                component.push(w.clone());
                if w == v {
                    break;
                }
            }
            if component.len() > 1 {
                component.sort();
                s.found.push(component);
            }
        }
    }
    let mut s = State {
        graph,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        on_stack: BTreeSet::new(),
        found: Vec::new(),
    };
    for v in graph.keys() {
        if !s.index.contains_key(v) {
            visit(&mut s, v);
        }
    }
    s.found
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn no_file_of_src_imports_a_file_that_imports_it() {
    let tree = Tree {
        src: root().join("src"),
    };
    let graph = import_graph(&tree);
    let found = circles(&graph);
    let name = |p: &PathBuf| p.strip_prefix(root()).unwrap().display().to_string();
    let mut report = String::new();
    for (k, circle) in found.iter().enumerate() {
        report += &format!("circle {}: {} files\n", k + 1, circle.len());
        for a in circle {
            for (b, paths) in &graph[a] {
                if circle.contains(b) {
                    let names: Vec<&str> = paths.iter().map(String::as_str).collect();
                    report += &format!("  {} -> {}: {}\n", name(a), name(b), names.join(", "));
                }
            }
        }
    }
    assert!(found.is_empty(), "import circles in src:\n{report}");
}

/// `graph` seen from inside `folder`: a node per file or subfolder of it, and an edge from
/// one to another where a file under the first imports a file under the second (with the
/// importing file beside each path, for the report).
fn children_graph(
    graph: &BTreeMap<PathBuf, BTreeMap<PathBuf, BTreeSet<String>>>,
    folder: &Path,
) -> BTreeMap<PathBuf, BTreeMap<PathBuf, BTreeSet<String>>> {
    let child = |file: &Path| -> Option<PathBuf> {
        let first = file.strip_prefix(folder).ok()?.components().next()?;
        Some(folder.join(first))
    };
    let name = |p: &Path| p.strip_prefix(root()).unwrap().display().to_string();
    let mut children: BTreeMap<PathBuf, BTreeMap<PathBuf, BTreeSet<String>>> = BTreeMap::new();
    for (a, edges) in graph {
        let Some(from) = child(a) else { continue };
        let out = children.entry(from.clone()).or_default();
        for (b, paths) in edges {
            if let Some(to) = child(b).filter(|to| *to != from) {
                let by = paths.iter().map(|p| format!("{} uses {p}", name(a)));
                out.entry(to).or_default().extend(by);
            }
        }
    }
    children
}

#[test]
fn inside_a_folder_no_two_of_its_files_or_subfolders_import_each_other() {
    let tree = Tree {
        src: root().join("src"),
    };
    let graph = import_graph(&tree);
    let mut folders: BTreeSet<PathBuf> = BTreeSet::new();
    for file in graph.keys() {
        let mut dir = file.parent();
        while let Some(d) = dir.filter(|d| d.starts_with(&tree.src)) {
            folders.insert(d.to_path_buf());
            dir = d.parent();
        }
    }
    let name = |p: &PathBuf| p.strip_prefix(root()).unwrap().display().to_string();
    let mut report = String::new();
    for folder in &folders {
        let children = children_graph(&graph, folder);
        for circle in circles(&children) {
            let names: Vec<String> = circle.iter().map(name).collect();
            report += &format!("in {}: {}\n", name(folder), names.join(" <-> "));
            for a in &circle {
                for (b, by) in &children[a] {
                    if circle.contains(b) {
                        report += &format!(
                            "  {} -> {}: {}\n",
                            name(a),
                            name(b),
                            by.iter().next().unwrap()
                        );
                    }
                }
            }
        }
    }
    assert!(
        report.is_empty(),
        "folders whose parts import each other:\n{report}"
    );
}

/// The folders of `src` from the bottom up: a file imports only from its own folder's rank
/// or below.
const LAYERS: [(&str, u32); 8] = [
    ("src/sim/kernels/", 0),
    ("src/sim/", 1),
    ("src/animation/", 2),
    ("src/evo/", 3),
    ("src/experiment/", 4),
    ("src/analysis/", 5),
    ("src/app/", 6),
    ("src/commands/", 7),
];

fn layer(file: &Path) -> Option<(&'static str, u32)> {
    let rel = file
        .strip_prefix(root())
        .ok()?
        .to_string_lossy()
        .into_owned();
    LAYERS.iter().copied().find(|(dir, _)| rel.starts_with(dir))
}

#[test]
fn imports_point_down_the_layers_and_the_kernels_import_nothing_of_the_model() {
    let tree = Tree {
        src: root().join("src"),
    };
    let graph = import_graph(&tree);
    let name = |p: &Path| p.strip_prefix(root()).unwrap().display().to_string();
    let mut upward = Vec::new();
    for (a, imports) in &graph {
        let Some((from, rank)) = layer(a) else {
            continue;
        };
        for (b, paths) in imports {
            if let Some((to, other)) = layer(b)
                && other > rank
            {
                let names: Vec<&str> = paths.iter().map(String::as_str).collect();
                upward.push(format!(
                    "{} ({from}) -> {} ({to}): {}",
                    name(a),
                    name(b),
                    names.join(", ")
                ));
            }
        }
    }
    assert!(
        upward.is_empty(),
        "imports that point up:\n  {}",
        upward.join("\n  ")
    );
}

#[test]
fn the_check_finds_a_circle_and_follows_a_folders_re_exports() {
    // A small tree of its own: a → b → c → a is a circle; d imports `crate::m::Item`, which
    // m/mod.rs re-exports from m/e.rs, so d → e, not d → m/mod.rs.
    let dir = tempfile::tempdir().unwrap();
    let src = dir.path().join("src");
    std::fs::create_dir_all(src.join("m")).unwrap();
    let write = |p: &str, text: &str| std::fs::write(src.join(p), text).unwrap();
    write(
        "lib.rs",
        "pub mod a;\npub mod b;\npub mod c;\npub mod d;\npub mod m;\n",
    );
    write("a.rs", "use super::b::B;\npub struct A;\n");
    write("b.rs", "pub struct B(crate::c::C);\n");
    write(
        "c.rs",
        "use crate::a::{A as Alias};\npub struct C;\n#[cfg(test)]\nmod tests {\n    use crate::d::D;\n}\n",
    );
    write(
        "d.rs",
        "use crate::m::Item;\npub struct D; // crate::a::A in a comment\n",
    );
    write("m/mod.rs", "mod e;\npub use e::Item;\n");
    write(
        "m/e.rs",
        "pub struct Item;\nconst S: &str = \"crate::d::D\";\n",
    );
    let tree = Tree { src: src.clone() };
    let graph = import_graph(&tree);
    let found = circles(&graph);
    assert_eq!(found.len(), 1, "{found:?}");
    let names: Vec<String> = found[0]
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, ["a.rs", "b.rs", "c.rs"]);
    let d_imports: Vec<&PathBuf> = graph[&src.join("d.rs")].keys().collect();
    assert_eq!(d_imports, [&src.join("m").join("e.rs")]);
    assert!(graph[&src.join("m").join("e.rs")].is_empty());
    assert!(
        !graph[&src.join("c.rs")].contains_key(&src.join("d.rs")),
        "tests don't count"
    );
}

#[test]
fn a_long_file_says_why_it_is_long() {
    let mut files = Vec::new();
    for dir in ["src", "tests", "benches"] {
        rust_files(&root().join(dir), &mut files);
    }
    let unexplained: Vec<String> = files
        .iter()
        .filter_map(|f| {
            let text = std::fs::read_to_string(f).unwrap();
            let lines = text.lines().count();
            let opening: String = text
                .lines()
                .map_while(|l| l.strip_prefix("//!"))
                .map(str::trim)
                .collect::<Vec<_>>()
                .join(" ");
            (lines > MAX_LINES && !opening.contains(LONG_BECAUSE)).then(|| {
                format!(
                    "{} ({lines} lines)",
                    f.strip_prefix(root()).unwrap().display()
                )
            })
        })
        .collect();
    assert!(
        unexplained.is_empty(),
        "files over {MAX_LINES} lines whose opening comment does not say why (\"… is {LONG_BECAUSE} …\"):\n  {}",
        unexplained.join("\n  ")
    );
}

#[test]
fn the_architecture_page_lists_the_folders_in_the_order_of_the_layers() {
    let page = std::fs::read_to_string(root().join("docs/architecture.md")).unwrap();
    // Its layout's entries: lines "- `src/<folder>/`: what it holds".
    let listed: Vec<&str> = page
        .lines()
        .filter_map(|l| l.strip_prefix("- `src/"))
        .filter_map(|l| l.split_once("`:").map(|(folder, _)| folder))
        .collect();
    let layers: Vec<&str> = LAYERS
        .iter()
        .map(|(dir, _)| dir.strip_prefix("src/").unwrap())
        .collect();
    assert_eq!(
        listed, layers,
        "docs/architecture.md's layout lists src/'s folders bottom up, as tests/layering.rs's LAYERS ranks them"
    );
}
