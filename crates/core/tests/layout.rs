//! The shape of the crate, checked from its sources: the files of
//! `src/` import one another without a cycle, and no module of `sample/`
//! imports the scene layer. An import is a `use` or a path (`crate::…`,
//! `super::…`, a child module's name) naming an item of another file,
//! outside unit-test modules; re-exports are followed to the file that
//! defines the item. A module and its own ancestors are one unit (a
//! folder's `mod.rs` declares its files, hosts what they share and calls
//! their entry points), so imports between them do not count: the rule is
//! that siblings and cousins form layers, as `sample/mod.rs` describes.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// A module path from the crate root: `["sample", "sat", "plan"]`.
type Module = Vec<String>;

struct Crate {
    /// Each module's source, comments and strings blanked.
    code: BTreeMap<Module, String>,
    /// Each module's file, relative to `src/`.
    file: BTreeMap<Module, String>,
}

fn read(dir: &Path, base: &Path, into: &mut Crate) {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for path in entries {
        if path.is_dir() {
            read(&path, base, into);
        } else if path.extension().is_some_and(|e| e == "rs") {
            let rel = path.strip_prefix(base).unwrap();
            let mut module: Module = rel
                .with_extension("")
                .components()
                .map(|c| c.as_os_str().to_string_lossy().into_owned())
                .collect();
            if module.last().is_some_and(|m| m == "mod" || m == "lib") {
                module.pop();
            }
            let text = std::fs::read_to_string(&path).unwrap();
            // Unit tests may use anything; they are not the layering.
            let text = text.split("#[cfg(test)]\nmod ").next().unwrap();
            into.code.insert(module.clone(), blank(text));
            into.file
                .insert(module, rel.to_string_lossy().replace('\\', "/"));
        }
    }
}

/// `text` with comments, string and char literals turned to spaces.
fn blank(text: &str) -> String {
    let b = text.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i..].starts_with(b"//") {
            while i < b.len() && b[i] != b'\n' {
                out.push(b' ');
                i += 1;
            }
        } else if b[i] == b'"' {
            out.push(b' ');
            i += 1;
            while i < b.len() && b[i] != b'"' {
                if b[i] == b'\\' {
                    out.push(b' ');
                    i += 1;
                }
                out.push(if b[i] == b'\n' { b'\n' } else { b' ' });
                i += 1;
            }
            out.push(b' ');
            i += 1;
        } else if b[i] == b'\'' && i + 2 < b.len() && (b[i + 2] == b'\'' || b[i + 1] == b'\\') {
            // A char literal ('x' or '\n'); lifetimes are left alone.
            let end = b[i + 1..]
                .iter()
                .position(|&c| c == b'\'')
                .map_or(i + 1, |p| i + 2 + p);
            out.extend(std::iter::repeat_n(b' ', end - i));
            i = end;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    String::from_utf8(out).unwrap()
}

fn is_ident(c: char) -> bool {
    c.is_ascii_alphanumeric() || c == '_'
}

/// The `use` trees of `code` expanded to paths, each with whether it is a
/// re-export (`pub use`, `pub(crate) use`, …).
fn use_paths(code: &str) -> Vec<(Vec<String>, bool)> {
    let mut out = Vec::new();
    let mut rest = code;
    while let Some(at) = rest.find("use ") {
        let before = &rest[..at];
        let word_start = before.chars().next_back().is_none_or(|c| !is_ident(c));
        let line = before.rsplit('\n').next().unwrap_or("").trim();
        let reexport = line.starts_with("pub");
        let is_use = word_start && (line.is_empty() || line.starts_with("pub"));
        let tail = &rest[at + 4..];
        let Some(end) = tail.find(';') else { break };
        if is_use {
            expand(&tail[..end], &mut Vec::new(), &mut |p| {
                out.push((p, reexport))
            });
        }
        rest = &tail[end..];
    }
    out
}

/// Calls `each` with every path of the use tree `tree` under `prefix`.
fn expand(tree: &str, prefix: &mut Vec<String>, each: &mut dyn FnMut(Vec<String>)) {
    let tree = tree.trim();
    if let Some(open) = tree.find('{') {
        let head: Vec<String> = segments(&tree[..open]);
        let inner = &tree[open + 1..tree.rfind('}').unwrap()];
        let n = prefix.len();
        prefix.extend(head);
        let mut depth = 0;
        let mut start = 0;
        for (i, c) in inner.char_indices() {
            match c {
                '{' => depth += 1,
                '}' => depth -= 1,
                ',' if depth == 0 => {
                    expand(&inner[start..i], prefix, each);
                    start = i + 1;
                }
                _ => {}
            }
        }
        expand(&inner[start..], prefix, each);
        prefix.truncate(n);
    } else if !tree.is_empty() {
        let tree = tree.split(" as ").next().unwrap();
        let mut p = prefix.clone();
        p.extend(segments(tree));
        each(p);
    }
}

fn segments(path: &str) -> Vec<String> {
    path.split("::")
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(str::to_owned)
        .collect()
}

/// The paths written in code outside `use` statements that start with
/// `crate`, `super`, `self` or one of `children`.
fn code_paths(code: &str, children: &BTreeSet<String>) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    for stmt in code.split(';') {
        let t = stmt.trim_start();
        let t = t
            .trim_start_matches("pub(crate) ")
            .trim_start_matches("pub ");
        if t.starts_with("use ") || t.starts_with("mod ") {
            continue;
        }
        let chars: Vec<char> = stmt.chars().collect();
        let mut i = 0;
        while i < chars.len() {
            if is_ident(chars[i]) && (i == 0 || !is_ident(chars[i - 1]) && chars[i - 1] != ':') {
                let mut j = i;
                let mut path = Vec::new();
                loop {
                    let s = j;
                    while j < chars.len() && is_ident(chars[j]) {
                        j += 1;
                    }
                    path.push(chars[s..j].iter().collect::<String>());
                    if chars.get(j) == Some(&':') && chars.get(j + 1) == Some(&':') {
                        j += 2;
                        if chars.get(j).is_some_and(|&c| is_ident(c)) {
                            continue;
                        }
                    }
                    break;
                }
                let first = path[0].as_str();
                if path.len() > 1
                    && (matches!(first, "crate" | "super" | "self") || children.contains(first))
                {
                    out.push(path);
                }
                i = j.max(i + 1);
            } else {
                i += 1;
            }
        }
    }
    out
}

impl Crate {
    fn load() -> Self {
        let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
        let mut c = Crate {
            code: BTreeMap::new(),
            file: BTreeMap::new(),
        };
        read(&src, &src, &mut c);
        c
    }

    fn children(&self, m: &Module) -> BTreeSet<String> {
        self.code
            .keys()
            .filter(|k| k.len() == m.len() + 1 && k.starts_with(m))
            .map(|k| k.last().unwrap().clone())
            .collect()
    }

    /// `path` written in module `m`, made absolute; `None` for other crates.
    fn absolute(&self, m: &Module, path: &[String]) -> Option<Module> {
        let mut base: Module = match path[0].as_str() {
            "crate" => Vec::new(),
            "self" => m.clone(),
            "super" => m.clone(),
            first if self.children(m).contains(first) => m.clone(),
            _ => return None,
        };
        let mut rest = &path[usize::from(path[0] == "crate" || path[0] == "self")..];
        while rest.first().is_some_and(|s| s == "super") {
            base.pop();
            rest = &rest[1..];
        }
        base.extend(rest.iter().cloned());
        Some(base)
    }

    /// The module whose file defines what `path` names, following
    /// re-exports.
    fn resolve(&self, path: &Module, depth: usize) -> Module {
        let mut m: Module = Vec::new();
        for (k, seg) in path.iter().enumerate() {
            let mut next = m.clone();
            next.push(seg.clone());
            if self.code.contains_key(&next) {
                m = next;
                continue;
            }
            // An item of `m`: re-exported from elsewhere?
            if depth < 8 {
                for (p, re) in use_paths(&self.code[&m]) {
                    if re
                        && p.last() == Some(seg)
                        && let Some(target) = self.absolute(&m, &p)
                    {
                        let mut full = target;
                        full.extend(path[k + 1..].iter().cloned());
                        return self.resolve(&full, depth + 1);
                    }
                }
            }
            break;
        }
        m
    }

    /// Every file's imports of other files, by module.
    fn imports(&self) -> BTreeMap<Module, BTreeSet<Module>> {
        let mut graph = BTreeMap::new();
        for (m, code) in &self.code {
            let children = self.children(m);
            let mut to = BTreeSet::new();
            let uses = use_paths(code)
                .into_iter()
                .filter_map(|(p, re)| self.absolute(m, &p).map(|a| (a, re)));
            let paths = code_paths(code, &children)
                .into_iter()
                .filter_map(|p| self.absolute(m, &p).map(|a| (a, false)));
            for (abs, re) in uses.chain(paths) {
                let target = self.resolve(&abs, 0);
                // A module's re-export of its own descendants declares them.
                let declares = re && target.starts_with(m);
                let kin = target.starts_with(m) || m.starts_with(&target);
                if !kin && !declares {
                    to.insert(target);
                }
            }
            graph.insert(m.clone(), to);
        }
        graph
    }
}

/// A cycle of `graph`, if it has one.
fn cycle(graph: &BTreeMap<Module, BTreeSet<Module>>) -> Option<Vec<Module>> {
    fn visit(
        m: &Module,
        graph: &BTreeMap<Module, BTreeSet<Module>>,
        state: &mut BTreeMap<Module, u8>,
        stack: &mut Vec<Module>,
    ) -> Option<Vec<Module>> {
        match state.get(m) {
            Some(2) => return None,
            Some(1) => {
                let at = stack.iter().position(|s| s == m).unwrap();
                let mut c = stack[at..].to_vec();
                c.push(m.clone());
                return Some(c);
            }
            _ => {}
        }
        state.insert(m.clone(), 1);
        stack.push(m.clone());
        for n in graph.get(m).into_iter().flatten() {
            if let Some(c) = visit(n, graph, state, stack) {
                return Some(c);
            }
        }
        stack.pop();
        state.insert(m.clone(), 2);
        None
    }
    let mut state = BTreeMap::new();
    graph
        .keys()
        .find_map(|m| visit(m, graph, &mut state, &mut Vec::new()))
}

#[test]
fn the_files_of_the_crate_import_one_another_without_a_cycle() {
    let c = Crate::load();
    let graph = c.imports();
    if let Some(cy) = cycle(&graph) {
        let names: Vec<&str> = cy.iter().map(|m| c.file[m].as_str()).collect();
        panic!("import cycle: {}", names.join(" → "));
    }
}

#[test]
fn no_module_of_sample_imports_the_scene_layer() {
    let c = Crate::load();
    for (m, to) in c.imports() {
        if m.first().is_some_and(|s| s == "sample") {
            for t in to {
                assert!(
                    t.first().is_none_or(|s| s != "scene"),
                    "{} imports {}",
                    c.file[&m],
                    c.file[&t]
                );
            }
        }
    }
}

/// The checker itself: a planted cycle and a planted scene import are
/// found.
#[test]
fn the_checker_finds_what_it_looks_for() {
    let mut c = Crate::load();
    let sat = vec!["sample".to_owned(), "sat".to_owned(), "plan".to_owned()];
    let weigh: Module = ["sample", "sat", "avx2", "weigh"]
        .map(str::to_owned)
        .to_vec();
    // plan.rs calling the AVX2 weighing (re-exported by avx2/), which
    // imports plan.rs: a cycle of cousins.
    let extra = "\nfn planted() { super::avx2::weigh_at8(); crate::scene::Scene::default(); }\n";
    c.code.get_mut(&sat).unwrap().push_str(extra);
    let graph = c.imports();
    assert!(graph[&sat].contains(&weigh), "{:?}", graph[&sat]);
    assert!(
        cycle(&graph).is_some(),
        "plan → avx2/weigh → plan not found"
    );
    assert!(
        graph[&sat]
            .iter()
            .any(|t| t.first().is_some_and(|s| s == "scene"))
    );
}
