//! The shape of the source tree: the file-level module graph of the library and of the
//! binary has no cycle, no source file is over 700 lines, and the binary builds no JSON by
//! hand (its `--json` reports are the library's `serde` types).
//!
//! The graph is read from the source text: every path that starts with `crate::`,
//! `super::`, `self::` or a child module's name, in `use` items and in expressions, is
//! resolved to the longest prefix that is a module file. A folder's `mod.rs` counts as a
//! file like any other, so a child that imports an item defined (or re-exported) in its
//! parent's `mod.rs` while that `mod.rs` imports the child is a cycle too. Comments and
//! string literals are skipped; `#[cfg(test)] mod tests` blocks are not part of the graph.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The most lines a source file may have (tests inside it count).
const MAX_LINES: usize = 700;

type Module = Vec<String>;

/// The `.rs` files under `root`, keyed by module path (`mod.rs`, `lib.rs`, `main.rs` are
/// their folder's module), skipping the folders in `skip`.
fn module_files(root: &Path, skip: &[&str]) -> BTreeMap<Module, PathBuf> {
    let mut out = BTreeMap::new();
    let mut stack = vec![root.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                let name = path.file_name().unwrap().to_string_lossy().to_string();
                if !skip.contains(&name.as_str()) {
                    stack.push(path);
                }
            } else if path.extension().is_some_and(|e| e == "rs") {
                let rel = path.strip_prefix(root).unwrap().with_extension("");
                let mut m: Module = rel
                    .components()
                    .map(|c| c.as_os_str().to_string_lossy().to_string())
                    .collect();
                if matches!(m.last().map(String::as_str), Some("mod" | "lib" | "main")) {
                    m.pop();
                }
                out.insert(m, path);
            }
        }
    }
    out
}

/// `src` without comments, with every string and char literal emptied.
fn strip(src: &str) -> String {
    let b = src.as_bytes();
    let mut out = String::with_capacity(src.len());
    let mut i = 0;
    while i < b.len() {
        match b[i] {
            b'/' if b.get(i + 1) == Some(&b'/') => {
                while i < b.len() && b[i] != b'\n' {
                    i += 1;
                }
            }
            b'/' if b.get(i + 1) == Some(&b'*') => {
                let mut depth = 0;
                while i < b.len() {
                    if b[i] == b'/' && b.get(i + 1) == Some(&b'*') {
                        depth += 1;
                        i += 2;
                    } else if b[i] == b'*' && b.get(i + 1) == Some(&b'/') {
                        depth -= 1;
                        i += 2;
                        if depth == 0 {
                            break;
                        }
                    } else {
                        i += 1;
                    }
                }
            }
            b'r' if matches!(b.get(i + 1), Some(b'"' | b'#'))
                && (i == 0 || !(b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_')) =>
            {
                let mut j = i + 1;
                let mut hashes = 0;
                while b.get(j) == Some(&b'#') {
                    hashes += 1;
                    j += 1;
                }
                if b.get(j) != Some(&b'"') {
                    out.push('r');
                    i += 1;
                    continue;
                }
                j += 1;
                let close: Vec<u8> = std::iter::once(b'"')
                    .chain(std::iter::repeat_n(b'#', hashes))
                    .collect();
                while j < b.len() && !b[j..].starts_with(&close) {
                    j += 1;
                }
                out.push_str("\"\"");
                i = j + close.len();
            }
            b'"' => {
                i += 1;
                while i < b.len() && b[i] != b'"' {
                    i += if b[i] == b'\\' { 2 } else { 1 };
                }
                i += 1;
                out.push_str("\"\"");
            }
            b'\'' if b.get(i + 2) == Some(&b'\'') || b.get(i + 1) == Some(&b'\\') => {
                // A char literal ('x' or '\n', '\u{..}'); a lifetime has no closing quote.
                let mut j = i + 1;
                if b[j] == b'\\' {
                    j += 1;
                }
                while j < b.len() && b[j] != b'\'' {
                    j += 1;
                }
                out.push_str("' '");
                i = j + 1;
            }
            _ => {
                let ch = src[i..].chars().next().unwrap();
                out.push(ch);
                i += ch.len_utf8();
            }
        }
    }
    out
}

/// The text before a file's `#[cfg(test)] mod tests`, if any.
fn without_tests(src: &str) -> &str {
    let mut from = 0;
    while let Some(at) = src[from..].find("#[cfg(test)]") {
        let at = from + at;
        let rest = src[at + "#[cfg(test)]".len()..].trim_start();
        if rest.starts_with("mod tests") {
            return &src[..at];
        }
        from = at + 1;
    }
    src
}

/// Every path of a `use` tree (`a::{b, c::{d, e}}` → `a::b`, `a::c::d`, `a::c::e`).
fn expand_use(tree: &str) -> Vec<String> {
    let tree = tree.trim();
    let Some(open) = tree.find('{') else {
        let path = tree.split(" as ").next().unwrap().trim();
        return vec![path.to_string()];
    };
    let close = tree.rfind('}').unwrap_or(tree.len());
    let prefix = &tree[..open];
    let mut items = Vec::new();
    let (mut depth, mut start) = (0, open + 1);
    for (k, c) in tree[open + 1..close].char_indices() {
        let at = open + 1 + k;
        match c {
            '{' => depth += 1,
            '}' => depth -= 1,
            ',' if depth == 0 => {
                items.push(&tree[start..at]);
                start = at + 1;
            }
            _ => {}
        }
    }
    items.push(&tree[start..close]);
    let mut out = Vec::new();
    for item in items.into_iter().filter(|i| !i.trim().is_empty()) {
        for sub in expand_use(item) {
            if sub == "self" {
                out.push(prefix.trim_end_matches(':').to_string());
            } else {
                out.push(format!("{prefix}{sub}"));
            }
        }
    }
    out
}

/// The module file a path used in module `m` lands in, if it is one of `files`.
fn resolve(m: &Module, path: &str, files: &BTreeMap<Module, PathBuf>) -> Option<Module> {
    let segs: Vec<&str> = path
        .split("::")
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .collect();
    let (mut base, rest): (Module, &[&str]) = match segs.first() {
        Some(&"crate") => (Vec::new(), &segs[1..]),
        Some(&"self") => (m.clone(), &segs[1..]),
        Some(&"super") => {
            let mut base = m.clone();
            let mut k = 0;
            while segs.get(k) == Some(&"super") {
                base.pop();
                k += 1;
            }
            (base, &segs[k..])
        }
        Some(first) => {
            let mut child = m.clone();
            child.push(first.to_string());
            if !files.contains_key(&child) {
                return None;
            }
            (m.clone(), &segs[..])
        }
        None => return None,
    };
    base.extend(rest.iter().map(|s| s.to_string()));
    (0..=base.len())
        .rev()
        .map(|k| base[..k].to_vec())
        .find(|prefix| files.contains_key(prefix))
}

fn is_ident(c: u8) -> bool {
    c.is_ascii_alphanumeric() || c == b'_'
}

/// The module graph of the files under `root`: each file's imports of other files.
fn module_graph(root: &Path, skip: &[&str]) -> BTreeMap<Module, BTreeSet<Module>> {
    let files = module_files(root, skip);
    let mut graph = BTreeMap::new();
    for (m, path) in &files {
        let text = strip(&std::fs::read_to_string(path).unwrap());
        let text = without_tests(&text);
        let mut deps = BTreeSet::new();
        let b = text.as_bytes();
        // `use` items.
        let mut from = 0;
        while let Some(at) = text[from..].find("use ") {
            let at = from + at;
            from = at + 4;
            if at > 0 && is_ident(b[at - 1]) {
                continue;
            }
            let Some(end) = text[at..].find(';') else {
                break;
            };
            for p in expand_use(&text[at + 4..at + end]) {
                deps.extend(resolve(m, &p, &files));
            }
        }
        // Paths in expressions and types.
        for start_word in ["crate::", "super::"] {
            let mut from = 0;
            while let Some(at) = text[from..].find(start_word) {
                let at = from + at;
                from = at + start_word.len();
                if at > 0 && (is_ident(b[at - 1]) || b[at - 1] == b':') {
                    continue;
                }
                let mut end = at;
                while end < b.len() && (is_ident(b[end]) || b[end] == b':') {
                    end += 1;
                }
                if b.get(end) == Some(&b'{') {
                    continue; // a use group, read above
                }
                deps.extend(resolve(m, text[at..end].trim_end_matches(':'), &files));
            }
        }
        // Paths through a child module (`dxf::load(…)` in `io.rs`).
        let children = files
            .keys()
            .filter(|k| k.len() == m.len() + 1 && k.starts_with(m))
            .map(|k| k[m.len()].clone());
        for child in children {
            let word = format!("{child}::");
            let mut from = 0;
            while let Some(at) = text[from..].find(&word) {
                let at = from + at;
                from = at + word.len();
                if at > 0 && (is_ident(b[at - 1]) || b[at - 1] == b':') {
                    continue;
                }
                let mut end = at;
                while end < b.len() && (is_ident(b[end]) || b[end] == b':') {
                    end += 1;
                }
                deps.extend(resolve(m, text[at..end].trim_end_matches(':'), &files));
            }
        }
        deps.remove(m);
        graph.insert(m.clone(), deps);
    }
    graph
}

/// The strongly connected components of more than one file (Tarjan).
fn cycles(graph: &BTreeMap<Module, BTreeSet<Module>>) -> Vec<Vec<String>> {
    struct State<'g> {
        graph: &'g BTreeMap<Module, BTreeSet<Module>>,
        index: BTreeMap<&'g Module, usize>,
        low: BTreeMap<&'g Module, usize>,
        stack: Vec<&'g Module>,
        on_stack: BTreeSet<&'g Module>,
        out: Vec<Vec<String>>,
    }
    fn visit<'g>(s: &mut State<'g>, v: &'g Module) {
        let n = s.index.len();
        s.index.insert(v, n);
        s.low.insert(v, n);
        s.stack.push(v);
        s.on_stack.insert(v);
        for w in &s.graph[v] {
            if !s.index.contains_key(w) {
                visit(s, w);
                let lw = s.low[w];
                let lv = s.low.get_mut(v).unwrap();
                *lv = (*lv).min(lw);
            } else if s.on_stack.contains(w) {
                let iw = s.index[w];
                let lv = s.low.get_mut(v).unwrap();
                *lv = (*lv).min(iw);
            }
        }
        if s.low[v] == s.index[v] {
            let mut comp = Vec::new();
            loop {
                let w = s.stack.pop().unwrap();
                s.on_stack.remove(w);
                comp.push(if w.is_empty() {
                    "<root>".to_string()
                } else {
                    w.join("/")
                });
                if w == v {
                    break;
                }
            }
            if comp.len() > 1 {
                comp.sort();
                s.out.push(comp);
            }
        }
    }
    let mut s = State {
        graph,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        on_stack: BTreeSet::new(),
        out: Vec::new(),
    };
    for v in graph.keys() {
        if !s.index.contains_key(v) {
            visit(&mut s, v);
        }
    }
    s.out
}

fn src() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

#[test]
fn the_library_module_graph_has_no_cycle() {
    let graph = module_graph(&src(), &["bin"]);
    assert!(graph.len() > 50, "read only {} files", graph.len());
    let found = cycles(&graph);
    assert!(found.is_empty(), "file cycles in the library: {found:#?}");
}

/// The library's layers, from the ground up (`docs/development.md`): a file may import
/// files of its own layer or below, never above. The first matching prefix decides.
const LAYERS: &[(&str, usize)] = &[
    ("math", 0),
    ("tol", 0),
    ("angle", 0),
    ("hash", 0),
    ("fsutil", 0),
    ("temporary", 0),
    ("geometry", 1),
    ("io", 2),
    ("mechanics", 3),
    ("action", 4),
    ("plan", 5),
    ("strategy", 6),
    ("verify/fences", 10),
    ("verify", 7),
    ("planners", 8),
    ("evidence", 9),
    ("fences", 9),
    ("grasp", 9),
    ("analysis", 11),
    ("render", 11),
    ("job", 12),
    ("catalog", 13),
    ("batch", 14),
    ("report", 15),
    ("error", 16),
    ("fuzzing", 16),
    ("testing", 17),
    ("", 18),
];

fn layer(m: &Module) -> usize {
    let path = m.join("/");
    LAYERS
        .iter()
        .find(|(prefix, _)| {
            path == *prefix || path.starts_with(&format!("{prefix}/")) || prefix.is_empty()
        })
        .map(|&(_, l)| l)
        .expect("the empty prefix matches every module")
}

#[test]
fn library_imports_point_down_the_layers() {
    let graph = module_graph(&src(), &["bin"]);
    let mut up = Vec::new();
    for (m, deps) in &graph {
        for d in deps {
            if layer(d) > layer(m) {
                up.push(format!("{} -> {}", m.join("/"), d.join("/")));
            }
        }
    }
    assert!(
        up.is_empty(),
        "imports from a lower layer to a higher one: {up:#?}"
    );
    // Every top-level module has a layer of its own (a new one must be placed).
    for m in graph.keys().filter(|m| m.len() == 1) {
        assert!(
            LAYERS.iter().any(|(p, _)| *p == m[0]),
            "module {} has no layer in LAYERS",
            m[0]
        );
    }
}

#[test]
fn the_binary_module_graph_has_no_cycle() {
    let graph = module_graph(&src().join("bin/pushplan"), &[]);
    assert!(graph.len() > 5, "read only {} files", graph.len());
    let found = cycles(&graph);
    assert!(found.is_empty(), "file cycles in the binary: {found:#?}");
}

#[test]
fn the_cycle_finder_finds_a_parent_child_cycle() {
    // A child importing its parent's item while the parent re-exports the child.
    let dir = tempfile::tempdir().unwrap();
    let root = dir.path();
    std::fs::create_dir_all(root.join("a")).unwrap();
    std::fs::write(root.join("lib.rs"), "pub mod a;\n").unwrap();
    std::fs::write(
        root.join("a/mod.rs"),
        "mod b;\npub use b::B;\n/// \"use crate::x;\" in a comment\npub struct A;\n",
    )
    .unwrap();
    std::fs::write(
        root.join("a/b.rs"),
        "use super::A;\nlet s = \"crate::c\";\npub struct B(A);\n",
    )
    .unwrap();
    let graph = module_graph(root, &[]);
    assert_eq!(
        cycles(&graph),
        vec![vec!["a".to_string(), "a/b".to_string()]]
    );
    // Importing the sibling's item from its own file breaks it.
    std::fs::write(root.join("a/mod.rs"), "mod b;\nmod c;\npub use b::B;\n").unwrap();
    std::fs::write(root.join("a/c.rs"), "pub struct A;\n").unwrap();
    std::fs::write(root.join("a/b.rs"), "use super::c::A;\npub struct B(A);\n").unwrap();
    let graph = module_graph(root, &[]);
    assert!(cycles(&graph).is_empty());
    assert!(graph[&vec!["a".to_string(), "b".to_string()]]
        .contains(&vec!["a".to_string(), "c".to_string()]));
}

#[test]
fn no_source_file_is_over_700_lines() {
    let mut long: Vec<(String, usize)> = module_files(&src(), &[])
        .values()
        .map(|p| {
            let n = std::fs::read_to_string(p).unwrap().lines().count();
            (p.strip_prefix(src()).unwrap().display().to_string(), n)
        })
        .filter(|&(_, n)| n > MAX_LINES)
        .collect();
    long.sort();
    assert!(long.is_empty(), "files over {MAX_LINES} lines: {long:?}");
}

#[test]
fn the_binary_builds_no_json_by_hand() {
    let hits: Vec<String> = module_files(&src().join("bin/pushplan"), &[])
        .values()
        .filter(|p| strip(&std::fs::read_to_string(p).unwrap()).contains("json!"))
        .map(|p| p.display().to_string())
        .collect();
    assert!(hits.is_empty(), "`json!` in {hits:?}");
}
