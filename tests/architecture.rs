//! ARCHITECTURE.md's code map and invariants, checked on the source: every module of `src/`
//! is in the map and imports only what its entry allows, no module cycle, no function over 80
//! lines, one type per name, only the CLI prints, the core touches no file, no comment cites
//! the shared design text.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Every `.rs` file under `dir`, sorted.
fn rust_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).unwrap_or_else(|e| panic!("{}: {e}", d.display())) {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|x| x == "rs") {
                out.push(path);
            }
        }
    }
    out.sort();
    out
}

/// The code of a Rust source with comments, string and char literals blanked (newlines
/// kept, so line numbers hold).
fn code_of(text: &str) -> String {
    let c: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len());
    let blank = |out: &mut String, ch: char| out.push(if ch == '\n' { '\n' } else { ' ' });
    let mut i = 0;
    while i < c.len() {
        let rest = |k: usize| c.get(i + k).copied();
        if c[i] == '/' && rest(1) == Some('/') {
            while i < c.len() && c[i] != '\n' {
                i += 1;
            }
        } else if c[i] == '/' && rest(1) == Some('*') {
            let mut depth = 0;
            loop {
                if i + 1 < c.len() && c[i] == '/' && c[i + 1] == '*' {
                    depth += 1;
                    i += 2;
                } else if i + 1 < c.len() && c[i] == '*' && c[i + 1] == '/' {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else if i >= c.len() {
                    break;
                } else {
                    blank(&mut out, c[i]);
                    i += 1;
                }
            }
        } else if c[i] == 'r'
            && (rest(1) == Some('#') || rest(1) == Some('"'))
            && !ident_char(c.get(i.wrapping_sub(1)))
        {
            let mut j = i + 1;
            let mut hashes = 0;
            while c.get(j) == Some(&'#') {
                hashes += 1;
                j += 1;
            }
            if c.get(j) != Some(&'"') {
                out.push(c[i]);
                i += 1;
                continue;
            }
            j += 1;
            loop {
                if j >= c.len() {
                    break;
                }
                if c[j] == '"' && (0..hashes).all(|h| c.get(j + 1 + h) == Some(&'#')) {
                    j += 1 + hashes;
                    break;
                }
                blank(&mut out, c[j]);
                j += 1;
            }
            out.push_str("\"\"");
            i = j;
        } else if c[i] == '"' {
            i += 1;
            while i < c.len() && c[i] != '"' {
                if c[i] == '\\' {
                    i += 1;
                }
                if i < c.len() {
                    blank(&mut out, c[i]);
                }
                i += 1;
            }
            i += 1;
            out.push_str("\"\"");
        } else if c[i] == '\''
            && (rest(2) == Some('\'') || (rest(1) == Some('\\') && c[i + 2..].contains(&'\'')))
        {
            // A char literal ('x', '\n', '\u{..}'), not a lifetime.
            let mut j = i + 1;
            if c[j] == '\\' {
                j += 2;
                while c[j] != '\'' {
                    j += 1;
                }
            } else {
                j += 1;
            }
            out.push_str("' '");
            i = j + 1;
        } else {
            out.push(c[i]);
            i += 1;
        }
    }
    out
}

fn ident_char(c: Option<&char>) -> bool {
    c.is_some_and(|c| c.is_alphanumeric() || *c == '_')
}

/// The module a file of `src/` belongs to: its folder, or its stem for a top-level file.
fn module_of(file: &Path) -> String {
    let rel = file.strip_prefix("src").unwrap();
    let first = rel.components().next().unwrap().as_os_str().to_string_lossy().to_string();
    first.strip_suffix(".rs").map(str::to_string).unwrap_or(first)
}

/// The code of every file of `src/`, by path.
fn sources() -> Vec<(PathBuf, String)> {
    rust_files(Path::new("src"))
        .into_iter()
        .map(|p| (p.clone(), code_of(&std::fs::read_to_string(&p).unwrap())))
        .collect()
}

/// The identifiers that follow `crate::` in `code`.
fn crate_paths(code: &str) -> BTreeSet<String> {
    code.match_indices("crate::")
        .filter(|(i, _)| !ident_char(code[..*i].chars().last().as_ref()))
        .map(|(i, m)| code[i + m.len()..].chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect())
        .collect()
}

/// Each module's imports of other modules of the crate, from its files' code.
fn import_graph() -> BTreeMap<String, BTreeSet<String>> {
    let mut graph: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for (path, code) in sources() {
        let m = module_of(&path);
        if m == "lib" || m == "main" {
            continue;
        }
        let entry = graph.entry(m.clone()).or_default();
        entry.extend(crate_paths(&code).into_iter().filter(|x| *x != m));
    }
    graph
}

/// ARCHITECTURE.md's code map: each `### \`src/…\`` entry and its "May import:" list.
fn code_map() -> BTreeMap<String, BTreeSet<String>> {
    let text = std::fs::read_to_string("ARCHITECTURE.md").expect("ARCHITECTURE.md at the root");
    let mut map = BTreeMap::new();
    let mut current: Option<String> = None;
    for line in text.lines() {
        if let Some(rest) = line.strip_prefix("### `src/") {
            let name = rest.trim_end_matches('`').trim_end_matches('/').trim_end_matches(".rs");
            current = Some(name.to_string());
        } else if let Some(list) = line.strip_prefix("May import:") {
            let name = current.take().unwrap_or_else(|| panic!("ARCHITECTURE.md: {line:?} under no entry"));
            let list = list.trim().trim_end_matches('.');
            let allowed = if list == "nothing" {
                BTreeSet::new()
            } else {
                list.split(',').map(|s| s.trim().to_string()).collect()
            };
            assert!(map.insert(name.clone(), allowed).is_none(), "ARCHITECTURE.md: {name} twice");
        }
    }
    map
}

#[test]
fn the_code_map_names_every_module_of_src_and_nothing_else() {
    let map = code_map();
    let modules: BTreeSet<String> = rust_files(Path::new("src"))
        .iter()
        .map(|p| module_of(p))
        .filter(|m| m != "lib" && m != "main")
        .collect();
    let missing: Vec<_> = modules.iter().filter(|m| !map.contains_key(*m)).collect();
    let stale: Vec<_> = map.keys().filter(|m| !modules.contains(*m)).collect();
    assert!(
        missing.is_empty(),
        "ARCHITECTURE.md's code map lacks an entry (with May import:) for {missing:?}"
    );
    assert!(stale.is_empty(), "ARCHITECTURE.md's code map names modules src/ does not have: {stale:?}");
}

#[test]
fn every_module_imports_only_what_its_code_map_entry_allows() {
    let map = code_map();
    let mut wrong = Vec::new();
    for (m, imports) in import_graph() {
        let allowed = map.get(&m).cloned().unwrap_or_default();
        for i in imports.difference(&allowed) {
            wrong.push(format!("{m} imports {i}"));
        }
    }
    assert!(wrong.is_empty(), "imports outside ARCHITECTURE.md's code map: {wrong:?}");
}

#[test]
fn the_module_graph_has_no_cycle() {
    let graph = import_graph();
    /// Depth-first search; Some(cycle) when one is found from `at`.
    fn visit(
        at: &str,
        graph: &BTreeMap<String, BTreeSet<String>>,
        state: &mut BTreeMap<String, u8>,
        path: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        state.insert(at.to_string(), 1);
        path.push(at.to_string());
        for next in graph.get(at).into_iter().flatten() {
            match state.get(next.as_str()) {
                Some(1) => {
                    let from = path.iter().position(|p| p == next).unwrap();
                    let mut cycle = path[from..].to_vec();
                    cycle.push(next.clone());
                    return Some(cycle);
                }
                Some(_) => {}
                None => {
                    if let Some(c) = visit(next, graph, state, path) {
                        return Some(c);
                    }
                }
            }
        }
        path.pop();
        state.insert(at.to_string(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for m in graph.keys() {
        if !state.contains_key(m.as_str()) {
            if let Some(cycle) = visit(m, &graph, &mut state, &mut Vec::new()) {
                panic!("a module cycle: {}", cycle.join(" → "));
            }
        }
    }
}

/// Each function of `code` (a file's blanked code): its name, first line and length in lines.
fn functions(code: &str) -> Vec<(String, usize, usize)> {
    let lines: Vec<&str> = code.lines().collect();
    let mut found = Vec::new();
    for (n, line) in lines.iter().enumerate() {
        let words: Vec<&str> = line.split(|c: char| !(c.is_alphanumeric() || c == '_')).collect();
        let Some(k) = words.iter().position(|w| *w == "fn") else { continue };
        let Some(name) = words[k + 1..].iter().find(|w| !w.is_empty()) else { continue };
        // `fn(` is a function pointer type, not an item.
        let after = line[line.find("fn").unwrap() + 2..].trim_start();
        if !after.starts_with(*name) {
            continue;
        }
        let (mut depth, mut opened) = (0i32, false);
        'scan: for (m, l) in lines.iter().enumerate().skip(n) {
            for ch in l.chars() {
                match ch {
                    '{' => {
                        depth += 1;
                        opened = true;
                    }
                    '}' => depth -= 1,
                    ';' if !opened => break 'scan,
                    _ => {}
                }
                if opened && depth == 0 {
                    found.push((name.to_string(), n + 1, m - n + 1));
                    break 'scan;
                }
            }
        }
    }
    found
}

#[test]
fn no_function_is_longer_than_80_lines() {
    let long: Vec<String> = sources()
        .iter()
        .flat_map(|(p, code)| {
            functions(code)
                .into_iter()
                .filter(|(_, _, len)| *len > 80)
                .map(move |(name, line, len)| format!("{}:{line} fn {name}: {len} lines", p.display()))
        })
        .collect();
    assert!(long.is_empty(), "functions over 80 lines: {long:?}");
}

#[test]
fn the_function_scan_sees_a_long_function() {
    let body = "    let x = 1;\n".repeat(85);
    let code = code_of(&format!("pub fn long(a: u8) -> u8 {{\n{body}    a\n}}\nfn short() {{}}\n"));
    let fns = functions(&code);
    assert_eq!(
        fns.iter().map(|(n, _, l)| (n.as_str(), *l)).collect::<Vec<_>>(),
        [("long", 88), ("short", 1)]
    );
}

#[test]
fn no_type_name_is_defined_twice() {
    let mut seen: BTreeMap<String, Vec<String>> = BTreeMap::new();
    for (path, code) in sources() {
        for (n, line) in code.lines().enumerate() {
            let t = line.trim_start();
            let t = t.strip_prefix("pub ").or_else(|| t.strip_prefix("pub(crate) ")).map_or(t, |x| x);
            let item_type = line.starts_with("type ") || line.trim_start().starts_with("pub");
            for kw in ["struct ", "enum ", "trait ", "union ", "type "] {
                if let Some(rest) = t.strip_prefix(kw) {
                    if kw == "type " && !item_type {
                        continue; // an associated type
                    }
                    let name: String =
                        rest.chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
                    if !name.is_empty() {
                        seen.entry(name).or_default().push(format!("{}:{}", path.display(), n + 1));
                    }
                }
            }
        }
    }
    let twice: Vec<_> = seen.iter().filter(|(_, at)| at.len() > 1).collect();
    assert!(twice.is_empty(), "type names defined more than once in src/: {twice:?}");
}

#[test]
fn only_the_cli_prints() {
    let printing = ["println!", "eprintln!", "print!", "eprint!", "dbg!", "stdout()", "stderr()"];
    let mut found = Vec::new();
    for (path, code) in sources() {
        if path.starts_with("src/cli") || path == Path::new("src/main.rs") {
            continue;
        }
        for (n, line) in code.lines().enumerate() {
            for p in printing.iter().filter(|p| {
                line.match_indices(**p).any(|(i, _)| !ident_char(line[..i].chars().last().as_ref()))
            }) {
                found.push(format!("{}:{}: {p}", path.display(), n + 1));
            }
        }
    }
    assert!(found.is_empty(), "printing outside src/cli and src/main.rs: {found:?}");
}

#[test]
fn the_core_touches_no_file() {
    let core = [
        "sim",
        "laws",
        "control",
        "physics",
        "vision",
        "safety",
        "calibration",
        "moving_target",
        "disturbance",
        "effect",
        "equilibria",
        "imaging",
        "kinematic",
        "robot",
    ];
    let io = ["std::fs", "fs::", "File::", "OpenOptions"];
    let mut found = Vec::new();
    for (path, code) in sources() {
        // The robot's URDF reader is the one loader below the CLI's edge.
        if !core.contains(&module_of(&path).as_str()) || path == Path::new("src/robot/urdf.rs") {
            continue;
        }
        for (n, line) in code.lines().enumerate() {
            for w in io.iter().filter(|w| line.contains(**w)) {
                found.push(format!("{}:{}: {w}", path.display(), n + 1));
            }
        }
    }
    assert!(found.is_empty(), "file access in the simulation core: {found:?}");
}

#[test]
fn no_comment_cites_the_shared_design_text() {
    // Built at run time, so that this file does not match itself.
    let needles = [format!("{}IGN §", "DES"), format!("{}IGN.md", "DES")];
    let mut found = Vec::new();
    for dir in ["src", "tests", "examples", "benches", "python/src"] {
        for path in rust_files(Path::new(dir)) {
            let text = std::fs::read_to_string(&path).unwrap();
            for (n, line) in text.lines().enumerate() {
                if needles.iter().any(|s| line.contains(s.as_str())) {
                    found.push(format!("{}:{}", path.display(), n + 1));
                }
            }
        }
    }
    assert!(
        found.is_empty(),
        "comments citing the design text (point at ARCHITECTURE.md or docs/): {found:?}"
    );
}

#[test]
fn the_code_scan_skips_comments_strings_and_chars() {
    let code = code_of(
        "let a = \"crate::x\"; // crate::y\nlet b = 'c'; /* crate::z */ crate::w::f(r#\"crate::v\"#);",
    );
    assert_eq!(crate_paths(&code), BTreeSet::from(["w".to_string()]));
    assert_eq!(code.lines().count(), 2);
}
