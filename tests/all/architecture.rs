//! The repository explains itself: `docs/architecture.md` stays true to the code (every module
//! its module map names exists under `src/`, declared by its parent, with its file, and every
//! top-level module `src/lib.rs` declares is named in the map), and no file points at a
//! directory outside the repository that a clone does not have.
use std::fs;
use std::path::Path;

/// One row of the module map: the top-level module and its named submodules.
#[derive(Debug, PartialEq)]
struct Row {
    module: String,
    submodules: Vec<String>,
}

/// The names in backticks of one table cell.
fn backticked(cell: &str) -> Vec<String> {
    cell.split('`')
        .skip(1)
        .step_by(2)
        .map(str::to_string)
        .collect()
}

/// The rows of the table under the `## Module map` heading (up to the next heading).
fn module_map(doc: &str) -> Vec<Row> {
    let mut rows = Vec::new();
    let mut inside = false;
    for line in doc.lines() {
        if line.starts_with("## ") {
            inside = line.trim() == "## Module map";
            continue;
        }
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        if !inside || cells.len() < 4 || !cells[1].starts_with('`') {
            continue;
        }
        let names = backticked(cells[1]);
        if let [module] = names.as_slice() {
            rows.push(Row {
                module: module.clone(),
                submodules: backticked(cells[2]),
            });
        }
    }
    rows
}

/// The modules a Rust source file declares (`mod x;`, `pub mod x;`, `pub(crate) mod x;`).
fn declared_modules(source: &str) -> Vec<String> {
    source
        .lines()
        .filter_map(|l| {
            let l = l.trim();
            let rest = l
                .strip_prefix("pub mod ")
                .or_else(|| l.strip_prefix("pub(crate) mod "))
                .or_else(|| l.strip_prefix("pub(super) mod "))
                .or_else(|| l.strip_prefix("mod "))?;
            rest.strip_suffix(';').map(|n| n.trim().to_string())
        })
        .collect()
}

/// The file of module `name` under `dir` (`name.rs` or `name/mod.rs`), if any.
fn module_file(dir: &Path, name: &str) -> Option<std::path::PathBuf> {
    [
        dir.join(format!("{name}.rs")),
        dir.join(name).join("mod.rs"),
    ]
    .into_iter()
    .find(|p| p.is_file())
}

/// Every disagreement between the map and the sources under `src`.
fn problems(doc: &str, src: &Path) -> Vec<String> {
    let rows = module_map(doc);
    let mut out = Vec::new();
    if rows.is_empty() {
        out.push("no module map (a `## Module map` table) found".to_string());
    }
    let lib = fs::read_to_string(src.join("lib.rs")).unwrap_or_default();
    let top = declared_modules(&lib);
    for row in &rows {
        let m = &row.module;
        let Some(file) = module_file(src, m) else {
            out.push(format!("module `{m}` has no src/{m}.rs nor src/{m}/mod.rs"));
            continue;
        };
        if !top.contains(m) {
            out.push(format!("module `{m}` is not declared in src/lib.rs"));
        }
        let declared = declared_modules(&fs::read_to_string(&file).unwrap_or_default());
        for s in &row.submodules {
            if !declared.contains(s) {
                out.push(format!(
                    "submodule `{m}::{s}` is not declared in {}",
                    file.display()
                ));
            } else if module_file(&src.join(m), s).is_none() {
                out.push(format!("submodule `{m}::{s}` has no file under src/{m}/"));
            }
        }
    }
    for m in top {
        if !rows.iter().any(|r| r.module == m) {
            out.push(format!(
                "src/lib.rs declares `{m}`, which the module map does not name"
            ));
        }
    }
    out
}

#[test]
fn the_module_map_names_exactly_the_modules_of_src() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let doc = fs::read_to_string(root.join("docs/architecture.md")).expect("docs/architecture.md");
    let found = problems(&doc, &root.join("src"));
    assert!(
        found.is_empty(),
        "docs/architecture.md's module map disagrees with src/:\n  {}",
        found.join("\n  ")
    );
}

#[test]
fn a_wrong_module_map_is_caught() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let doc = "## Module map\n| module | main submodules | owns | knows nothing of |\n\
               | --- | --- | --- | --- |\n| `sph` | `kernel`, `no_such_sub` | x | y |\n\
               | `no_such_module` | — | x | y |\n## Next\n| `units` | — | x | y |\n";
    assert_eq!(
        module_map(doc),
        vec![
            Row {
                module: "sph".into(),
                submodules: vec!["kernel".into(), "no_such_sub".into()]
            },
            Row {
                module: "no_such_module".into(),
                submodules: vec![]
            },
        ]
    );
    let found = problems(doc, &root.join("src"));
    let has = |s: &str| found.iter().any(|p| p.contains(s));
    assert!(has("`sph::no_such_sub`"), "{found:?}");
    assert!(!has("`sph::kernel`"), "{found:?}");
    assert!(has("`no_such_module`"), "{found:?}");
    // `units` sits under another heading, so the map misses it, as it misses `sim`.
    assert!(
        has("declares `units`") && has("declares `sim`"),
        "{found:?}"
    );
}

/// Files under `dir` (skipping build and run outputs and anything over 4 MB), recursively.
fn repository_files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    let Ok(entries) = fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let path = e.path();
        let name = e.file_name();
        if path.is_dir() {
            if !matches!(name.to_str(), Some(".git" | "target" | "runs" | "sweeps")) {
                repository_files(&path, out);
            }
        } else if e.metadata().is_ok_and(|m| m.len() < 4 << 20) {
            out.push(path);
        }
    }
}

#[test]
fn no_file_points_outside_the_repository() {
    // The design notes and references this project grew from sit beside it, not in it: a
    // file cites the original publication or repository instead of that directory.
    let outside = concat!("..", "/shared").as_bytes();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    repository_files(root, &mut files);
    assert!(
        files.iter().any(|f| f.ends_with("src/lib.rs")),
        "walked {root:?}"
    );
    let hits: Vec<String> = files
        .iter()
        .filter(|f| fs::read(f).is_ok_and(|b| b.windows(outside.len()).any(|w| w == outside)))
        .map(|f| f.strip_prefix(root).unwrap_or(f).display().to_string())
        .collect();
    assert!(
        hits.is_empty(),
        "files that point outside the repository: {hits:?}"
    );
}
