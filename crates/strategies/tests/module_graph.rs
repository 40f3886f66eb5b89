//! The crate's files import each other without cycles: the module graph built from every `use
//! crate::...`, `use super::...` and inline `crate::...` path of `src/` is acyclic, so each file can be
//! read knowing only the files below it.
//!
//! Paths through a facade's re-exports (`crate::Match`, `crate::blocker::Policy`) count as imports of
//! the file that defines the item, as the compiler resolves them; `mod` declarations are structure,
//! not imports.

use std::collections::BTreeMap;
use std::path::Path;

/// A module path from the crate root (`[]` is `lib.rs`, `["blocker", "policy"]` is
/// `blocker/policy.rs`).
type ModulePath = Vec<String>;

/// One source file: its module and its text.
struct SourceFile {
    module: ModulePath,
    text: String,
}

/// The module of a file below `src/`: `lib.rs` is the root, `a/mod.rs` is `a`, `a/b.rs` is `a::b`.
fn module_of(relative: &Path) -> ModulePath {
    let mut parts: Vec<String> = relative
        .iter()
        .map(|p| p.to_string_lossy().into_owned())
        .collect();
    let file = parts.pop().expect("a file name");
    let stem = file.trim_end_matches(".rs");
    if stem != "mod" && stem != "lib" {
        parts.push(stem.to_owned());
    }
    parts
}

fn read_sources(dir: &Path, root: &Path, out: &mut Vec<SourceFile>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .expect("src/ is readable")
        .map(|e| e.expect("a directory entry").path())
        .collect();
    entries.sort();
    for path in entries {
        if path.is_dir() {
            read_sources(&path, root, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(SourceFile {
                module: module_of(path.strip_prefix(root).expect("below src/")),
                text: std::fs::read_to_string(&path).expect("a UTF-8 source file"),
            });
        }
    }
}

/// The text without comment lines (doc links name paths that are not imports) and without the
/// trailing comment of code lines.
fn code_only(text: &str) -> String {
    text.lines()
        .filter(|line| !line.trim_start().starts_with("//"))
        .map(|line| match line.find(" // ") {
            Some(at) => &line[..at],
            None => line,
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// Expands a `use` tree (`a::{b, c::{d, e}}`, `a as b`, `a::*`) into its paths' segments.
fn expand_use_tree(tree: &str) -> Vec<Vec<String>> {
    let tree = tree.split_whitespace().collect::<Vec<_>>().join(" ");
    let mut paths = Vec::new();
    expand_into(&tree, &mut Vec::new(), &mut paths);
    paths
}

fn expand_into(tree: &str, prefix: &mut Vec<String>, out: &mut Vec<Vec<String>>) {
    let tree = tree.trim().trim_matches(',').trim();
    if tree.is_empty() {
        return;
    }
    if let Some(open) = tree.find('{') {
        let head: Vec<String> = tree[..open]
            .split("::")
            .map(str::trim)
            .filter(|s| !s.is_empty())
            .map(str::to_owned)
            .collect();
        let inner = &tree[open + 1..tree.rfind('}').expect("a closed use group")];
        let depth = prefix.len();
        prefix.extend(head);
        for branch in split_top_level(inner) {
            expand_into(branch, prefix, out);
        }
        prefix.truncate(depth);
    } else {
        let path = tree.split(" as ").next().unwrap_or(tree);
        let mut full = prefix.clone();
        full.extend(
            path.split("::")
                .map(str::trim)
                .filter(|s| !s.is_empty() && *s != "*" && *s != "self")
                .map(str::to_owned),
        );
        out.push(full);
    }
}

/// The comma-separated branches of a use group, commas inside nested braces kept.
fn split_top_level(inner: &str) -> Vec<&str> {
    let (mut depth, mut start, mut parts) = (0usize, 0usize, Vec::new());
    for (i, c) in inner.char_indices() {
        match c {
            '{' => depth += 1,
            '}' => depth -= 1,
            ',' if depth == 0 => {
                parts.push(&inner[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    parts.push(&inner[start..]);
    parts
}

/// Every path a file names from the crate root: its `use crate::` / `use super::` trees and its
/// inline `crate::a::b` paths.
fn named_paths(file: &SourceFile) -> Vec<Vec<String>> {
    let code = code_only(&file.text);
    let mut paths = Vec::new();
    let mut rest = code.as_str();
    while let Some(at) = rest.find("use ") {
        let preceded_by_word = at > 0
            && rest[..at]
                .chars()
                .next_back()
                .is_some_and(|c| c.is_alphanumeric() || c == '_');
        let after = &rest[at + 4..];
        let end = after.find(';').unwrap_or(after.len());
        let tree = after[..end].trim();
        if !preceded_by_word {
            // An indented `use super::` sits in an inline module (`mod tests`): `super` is the file.
            let indented = rest[..at].ends_with(' ');
            if let Some(tail) = tree.strip_prefix("crate::") {
                paths.extend(expand_use_tree(tail));
            } else if let Some(tail) = tree.strip_prefix("super::") {
                let base: Vec<String> = if indented {
                    file.module.clone()
                } else {
                    file.module[..file.module.len().saturating_sub(1)].to_vec()
                };
                for path in expand_use_tree(tail) {
                    paths.push(base.iter().cloned().chain(path).collect());
                }
            }
        }
        rest = &after[end.min(after.len())..];
    }
    let mut rest = code.as_str();
    while let Some(at) = rest.find("crate::") {
        let preceded_by_use = rest[..at].trim_end().ends_with("use")
            || rest[..at].trim_end().ends_with('{')
            || rest[..at].trim_end().ends_with(',');
        let after = &rest[at + "crate::".len()..];
        let len = after
            .find(|c: char| !(c.is_alphanumeric() || c == '_' || c == ':'))
            .unwrap_or(after.len());
        if !preceded_by_use {
            paths.push(
                after[..len]
                    .split("::")
                    .filter(|s| !s.is_empty())
                    .map(str::to_owned)
                    .collect(),
            );
        }
        rest = &after[len..];
    }
    paths
}

/// The module graph: for each module, the modules whose items it names.
struct ModuleGraph {
    edges: BTreeMap<ModulePath, Vec<ModulePath>>,
}

impl ModuleGraph {
    fn build(files: &[SourceFile]) -> Self {
        let modules: Vec<ModulePath> = files.iter().map(|f| f.module.clone()).collect();
        // Facades: the names a module re-exports with `pub use`, and the path each comes from.
        let mut reexports: BTreeMap<ModulePath, BTreeMap<String, Vec<String>>> = BTreeMap::new();
        for file in files {
            let code = code_only(&file.text);
            for statement in code.split(';') {
                let statement = statement.trim();
                let Some(tree) = statement.strip_prefix("pub use ") else {
                    continue;
                };
                let (base, tail): (Vec<String>, &str) =
                    if let Some(tail) = tree.strip_prefix("crate::") {
                        (Vec::new(), tail)
                    } else {
                        (file.module.clone(), tree)
                    };
                for path in expand_use_tree(tail) {
                    if let Some(name) = path.last() {
                        let full = base.iter().cloned().chain(path.iter().cloned()).collect();
                        reexports
                            .entry(file.module.clone())
                            .or_default()
                            .insert(name.clone(), full);
                    }
                }
            }
        }
        let mut edges: BTreeMap<ModulePath, Vec<ModulePath>> = BTreeMap::new();
        for file in files {
            let mut targets: Vec<ModulePath> = named_paths(file)
                .iter()
                .map(|p| resolve(p, &modules, &reexports, 0))
                .filter(|target| *target != file.module && !target.is_empty())
                .collect();
            targets.sort();
            targets.dedup();
            edges.insert(file.module.clone(), targets);
        }
        Self { edges }
    }

    /// A cycle of modules, if there is one (depth-first search, white / grey / black).
    fn cycle(&self) -> Option<Vec<ModulePath>> {
        let mut state: BTreeMap<&ModulePath, u8> = BTreeMap::new();
        let mut stack: Vec<ModulePath> = Vec::new();
        for start in self.edges.keys() {
            if let Some(cycle) = self.visit(start, &mut state, &mut stack) {
                return Some(cycle);
            }
        }
        None
    }

    fn visit<'a>(
        &'a self,
        node: &'a ModulePath,
        state: &mut BTreeMap<&'a ModulePath, u8>,
        stack: &mut Vec<ModulePath>,
    ) -> Option<Vec<ModulePath>> {
        match state.get(node).copied().unwrap_or(0) {
            1 => {
                let from = stack.iter().position(|m| m == node).expect("on the stack");
                let mut cycle = stack[from..].to_vec();
                cycle.push(node.clone());
                return Some(cycle);
            }
            2 => return None,
            _ => {}
        }
        state.insert(node, 1);
        stack.push(node.clone());
        for next in self.edges.get(node).into_iter().flatten() {
            if let Some(cycle) = self.visit(next, state, stack) {
                return Some(cycle);
            }
        }
        stack.pop();
        state.insert(node, 2);
        None
    }

    fn has_edge(&self, from: &[&str], to: &[&str]) -> bool {
        let key: ModulePath = from.iter().map(|s| s.to_string()).collect();
        let target: ModulePath = to.iter().map(|s| s.to_string()).collect();
        self.edges.get(&key).is_some_and(|t| t.contains(&target))
    }
}

/// The module that defines the item a root path names: the deepest module file on the path, through
/// the re-exports of facades.
fn resolve(
    path: &[String],
    modules: &[ModulePath],
    reexports: &BTreeMap<ModulePath, BTreeMap<String, Vec<String>>>,
    depth: usize,
) -> ModulePath {
    let mut current: ModulePath = Vec::new();
    for segment in path {
        let mut deeper = current.clone();
        deeper.push(segment.clone());
        if modules.contains(&deeper) {
            current = deeper;
            continue;
        }
        if depth < 8
            && let Some(source) = reexports.get(&current).and_then(|r| r.get(segment))
        {
            return resolve(source, modules, reexports, depth + 1);
        }
        break;
    }
    current
}

fn crate_graph() -> ModuleGraph {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    read_sources(&src, &src, &mut files);
    ModuleGraph::build(&files)
}

fn show(cycle: &[ModulePath]) -> String {
    cycle
        .iter()
        .map(|m| format!("crate::{}", m.join("::")))
        .collect::<Vec<_>>()
        .join(" -> ")
}

#[test]
fn the_crates_files_import_each_other_without_cycles() {
    let graph = crate_graph();
    // The graph is read, not empty: known imports are edges, through facades too.
    assert!(graph.has_edge(&["game"], &["attacker"]));
    assert!(graph.has_edge(&["env"], &["game"]));
    assert!(graph.has_edge(&["blocker", "brains"], &["blocker", "policy"]));
    assert!(graph.has_edge(&["reward"], &["blocker", "blocking_point"]));
    assert!(graph.has_edge(&["blocker", "heading"], &["blocker", "blocking_point"]));
    if let Some(cycle) = graph.cycle() {
        panic!("import cycle: {}", show(&cycle));
    }
}

#[test]
fn a_cycle_through_a_facade_is_found() {
    let file = |module: &[&str], text: &str| SourceFile {
        module: module.iter().map(|s| s.to_string()).collect(),
        text: text.to_owned(),
    };
    let files = [
        file(&[], "pub mod a;\npub mod b;\npub use b::Thing;\n"),
        file(
            &["a"],
            "use crate::Thing;\n/// [`crate::b`]\npub struct A;\n",
        ),
        file(
            &["b"],
            "pub struct Thing;\nfn f() { let _ = crate::a::A; }\n#[cfg(test)]\nmod tests {\n    use super::*;\n}\n",
        ),
    ];
    let graph = ModuleGraph::build(&files);
    assert!(graph.has_edge(&["a"], &["b"]));
    assert!(graph.has_edge(&["b"], &["a"]));
    let cycle = graph.cycle().expect("a <-> b is a cycle");
    assert_eq!(cycle.first(), cycle.last());
    assert_eq!(cycle.len(), 3, "{}", show(&cycle));

    // Without b's inline path, and with a doc link only, there is none.
    let acyclic = [
        file(&[], "pub mod a;\npub mod b;\npub use b::Thing;\n"),
        file(&["a"], "use crate::Thing;\npub struct A;\n"),
        file(&["b"], "/// Not [`crate::a::A`].\npub struct Thing;\n"),
    ];
    assert!(ModuleGraph::build(&acyclic).cycle().is_none());
}

#[test]
fn use_trees_expand_to_every_path() {
    let paths = expand_use_tree("a::{b, c::{d, e as f}, g::*}");
    let flat: Vec<String> = paths.iter().map(|p| p.join("::")).collect();
    assert_eq!(flat, ["a::b", "a::c::d", "a::c::e", "a::g"]);
}
