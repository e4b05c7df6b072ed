//! Imports flow one way: every file of src/ is read as Rust (syn), each path into the crate
//! (`use crate::…`, `super::…`, `nhfork::…`, and paths in bodies and macros) is resolved to
//! its top-level module and to the file that defines it, and checked against the layer table
//! of lib.rs's "How the crate is laid out": no arrow to a higher layer or within one layer,
//! and no circle of files.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

use proc_macro2::{TokenStream, TokenTree};
use syn::visit::Visit;

/// The sources, by path from the crate's root (`src/lib.rs`, …).
type Sources = BTreeMap<String, String>;

/// One module of the tree: a file, or an inline `mod` in one.
struct Module {
    path: Vec<String>,
    file: String,
    children: BTreeMap<String, usize>,
    items: BTreeSet<String>,
    /// Alias → (path as written, public: a re-export).
    uses: BTreeMap<String, (Vec<String>, bool)>,
    /// Where the files of its `mod` items are.
    dir: String,
    binary: bool,
}

/// One path into the crate, where it is written.
struct Reference {
    module: usize,
    line: usize,
    absolute: Vec<String>,
    /// A `pub use`: it exposes the target and is no dependency of the file.
    reexport: bool,
    /// A `use` item (the uses in bodies give the file's dependencies).
    by_use: bool,
}

struct Tree {
    modules: Vec<Module>,
    references: Vec<Reference>,
}

/// The layer table: each top-level module's layer.
struct Order {
    layers: BTreeMap<String, usize>,
}

fn read_sources() -> Sources {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut sources = Sources::new();
    let mut dirs = vec![root.join("src")];
    while let Some(dir) = dirs.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                dirs.push(path);
            } else if path.extension().is_some_and(|e| e == "rs") {
                let key = path.strip_prefix(root).unwrap().display().to_string();
                sources.insert(key, std::fs::read_to_string(&path).unwrap());
            }
        }
    }
    sources
}

/// The rows `| layer | [`module`] | … | may import |` under "## How the crate is laid out".
fn order_of(lib_rs: &str) -> Result<Order, String> {
    let section: Vec<&str> = lib_rs
        .lines()
        .filter_map(|l| l.strip_prefix("//!").map(str::trim))
        .skip_while(|l| *l != "## How the crate is laid out")
        .skip(1)
        .take_while(|l| !l.starts_with("## "))
        .collect();
    let mut order = Order {
        layers: BTreeMap::new(),
    };
    for line in &section {
        if let Some(row) = line.strip_prefix('|') {
            let cells: Vec<&str> = row.split('|').map(str::trim).collect();
            let Ok(layer) = cells[0].parse::<usize>() else {
                continue;
            };
            let module = between_backquotes(cells[1]).ok_or(format!("no module in: {line}"))?;
            check_may_import(layer, cells[cells.len() - 2], line)?;
            order.layers.insert(module.to_string(), layer);
        }
    }
    if order.layers.is_empty() {
        return Err("lib.rs has no layer table under \"## How the crate is laid out\"".into());
    }
    Ok(order)
}

fn between_backquotes(cell: &str) -> Option<&str> {
    cell.split('`').nth(1)
}

/// The "may import" cell says what the layer number means, so the two cannot disagree.
fn check_may_import(layer: usize, cell: &str, line: &str) -> Result<(), String> {
    let expected = match layer {
        1 => "nothing of the crate".to_string(),
        2 => "layer 1".to_string(),
        n => format!("layers 1–{}", n - 1),
    };
    if cell == expected {
        Ok(())
    } else {
        Err(format!("layer {layer} should say \"{expected}\": {line}"))
    }
}

fn parse(sources: &Sources, file: &str) -> syn::File {
    let text = sources
        .get(file)
        .unwrap_or_else(|| panic!("no file {file}"));
    syn::parse_file(text).unwrap_or_else(|e| panic!("{file}: {e}"))
}

/// The `#[path = "…"]` of a `mod` item, if any.
fn path_attribute(item: &syn::ItemMod) -> Option<String> {
    item.attrs.iter().find_map(|a| match &a.meta {
        syn::Meta::NameValue(nv) if nv.path.is_ident("path") => match &nv.value {
            syn::Expr::Lit(syn::ExprLit {
                lit: syn::Lit::Str(s),
                ..
            }) => Some(s.value()),
            _ => None,
        },
        _ => None,
    })
}

impl Tree {
    /// The module tree from `src/lib.rs` down its `mod` items, and `src/main.rs` beside it.
    fn load(sources: &Sources) -> Tree {
        let mut tree = Tree {
            modules: Vec::new(),
            references: Vec::new(),
        };
        let mut pending = Vec::new();
        for (file, binary) in [("src/lib.rs", false), ("src/main.rs", true)] {
            if sources.contains_key(file) {
                let module = tree.add(Vec::new(), file, "src", binary);
                tree.scan(
                    sources,
                    module,
                    parse(sources, file).items,
                    "src",
                    &mut pending,
                );
            }
        }
        tree.adopt_unreached(sources, &mut pending);
        for (module, items) in pending {
            tree.collect(module, &items);
        }
        tree
    }

    fn add(&mut self, path: Vec<String>, file: &str, dir: &str, binary: bool) -> usize {
        self.modules.push(Module {
            path,
            file: file.to_string(),
            children: BTreeMap::new(),
            items: BTreeSet::new(),
            uses: BTreeMap::new(),
            dir: dir.to_string(),
            binary,
        });
        self.modules.len() - 1
    }

    /// Files that no `mod` item reaches, such as those a macro declares (the plugin's
    /// flavours): each becomes a child of a module named after its folder, under the module
    /// whose folder holds that one (e.g. `joints::flavour::set`).
    fn adopt_unreached(&mut self, sources: &Sources, pending: &mut Vec<(usize, Vec<syn::Item>)>) {
        let mut files: Vec<&String> = sources.keys().filter(|f| *f != "src/main.rs").collect();
        files.sort_by_key(|f| (f.matches('/').count(), f.to_string()));
        for file in files {
            if self.modules.iter().any(|m| &m.file == file) {
                continue;
            }
            let (dir, name) = file.rsplit_once('/').unwrap();
            let Some(parent) = self.module_of_dir(dir) else {
                continue;
            };
            if name == "mod.rs" {
                let (_, folder) = dir.rsplit_once('/').unwrap();
                let child = self.child(parent, folder, file, dir);
                self.scan(sources, child, parse(sources, file).items, dir, pending);
            } else {
                let stem = name.trim_end_matches(".rs");
                let inner = format!("{dir}/{stem}");
                let child = self.child(parent, stem, file, &inner);
                self.scan(sources, child, parse(sources, file).items, &inner, pending);
            }
        }
    }

    /// The module whose `mod` items load from `dir`, made (as a folder's module, in its
    /// parent's file) where none does.
    fn module_of_dir(&mut self, dir: &str) -> Option<usize> {
        if let Some(m) = self.modules.iter().position(|m| m.dir == dir && !m.binary) {
            return Some(m);
        }
        let (up, folder) = dir.rsplit_once('/')?;
        let parent = self.module_of_dir(up)?;
        let file = self.modules[parent].file.clone();
        Some(self.child(parent, folder, &file, dir))
    }

    fn child(&mut self, parent: usize, name: &str, file: &str, dir: &str) -> usize {
        let mut path = self.modules[parent].path.clone();
        path.push(name.to_string());
        let child = self.add(path, file, dir, false);
        self.modules[parent]
            .children
            .insert(name.to_string(), child);
        child
    }

    /// Records a module's names and children (the files its `mod` items load, from `dir`);
    /// its paths are collected once the whole tree is known.
    fn scan(
        &mut self,
        sources: &Sources,
        module: usize,
        items: Vec<syn::Item>,
        dir: &str,
        pending: &mut Vec<(usize, Vec<syn::Item>)>,
    ) {
        for item in &items {
            match item {
                syn::Item::Mod(m) => self.scan_mod(sources, module, m, dir, pending),
                syn::Item::Use(u) => {
                    let public = !matches!(u.vis, syn::Visibility::Inherited);
                    for (alias, path) in use_leaves(&u.tree) {
                        self.modules[module].uses.insert(alias, (path, public));
                    }
                }
                _ => {
                    if let Some(name) = item_name(item) {
                        self.modules[module].items.insert(name);
                    }
                }
            }
        }
        pending.push((module, items));
    }

    fn scan_mod(
        &mut self,
        sources: &Sources,
        parent: usize,
        m: &syn::ItemMod,
        dir: &str,
        pending: &mut Vec<(usize, Vec<syn::Item>)>,
    ) {
        let name = m.ident.to_string();
        let mut path = self.modules[parent].path.clone();
        path.push(name.clone());
        let attribute = path_attribute(m);
        let child = if let Some((_, items)) = &m.content {
            let file = self.modules[parent].file.clone();
            let inner = format!("{dir}/{}", attribute.unwrap_or(name.clone()));
            let child = self.add(path, &file, &inner, false);
            self.scan(sources, child, items.clone(), &inner, pending);
            child
        } else {
            let flat = format!("{dir}/{name}.rs");
            let file = match attribute {
                Some(p) => format!("{dir}/{p}"),
                None if sources.contains_key(&flat) => flat,
                None => format!("{dir}/{name}/mod.rs"),
            };
            let inner = match file.strip_suffix("/mod.rs") {
                Some(d) => d.to_string(),
                None => file.trim_end_matches(".rs").to_string(),
            };
            let child = self.add(path, &file, &inner, false);
            self.scan(sources, child, parse(sources, &file).items, &inner, pending);
            child
        };
        self.modules[parent].children.insert(name, child);
    }

    /// Every path of a module's items into the crate, with its line.
    fn collect(&mut self, module: usize, items: &[syn::Item]) {
        let mut paths = PathCollector::default();
        for item in items {
            match item {
                syn::Item::Mod(_) => {}
                syn::Item::Use(u) => {
                    let reexport = !matches!(u.vis, syn::Visibility::Inherited);
                    for (line, path) in use_paths(&u.tree) {
                        self.note(module, line, &path, reexport, true);
                    }
                }
                _ => paths.visit_item(item),
            }
        }
        for (line, path) in paths.found {
            self.note(module, line, &path, false, false);
        }
        for (line, path) in paths.inner_uses {
            self.note(module, line, &path, false, true);
        }
    }

    fn note(&mut self, module: usize, line: usize, path: &[String], reexport: bool, by_use: bool) {
        if let Some(absolute) = self.absolute(module, path, 0) {
            self.references.push(Reference {
                module,
                line,
                absolute,
                reexport,
                by_use,
            });
        }
    }
}

/// A `use` tree's leaves: (the name it brings in, the path as written).
fn use_leaves(tree: &syn::UseTree) -> Vec<(String, Vec<String>)> {
    let mut leaves = Vec::new();
    walk_use(tree, &mut Vec::new(), &mut |prefix, leaf| {
        let (alias, last) = match leaf {
            syn::UseTree::Name(n) => (n.ident.to_string(), n.ident.to_string()),
            syn::UseTree::Rename(r) => (r.rename.to_string(), r.ident.to_string()),
            _ => return,
        };
        let mut path = prefix.to_vec();
        if last != "self" {
            path.push(last);
        }
        let alias = if alias == "self" {
            prefix.last().cloned().unwrap_or_default()
        } else {
            alias
        };
        leaves.push((alias, path));
    });
    leaves
}

/// A `use` tree's leaves as paths (globs end at their module), with the line of each.
fn use_paths(tree: &syn::UseTree) -> Vec<(usize, Vec<String>)> {
    let mut paths = Vec::new();
    walk_use(tree, &mut Vec::new(), &mut |prefix, leaf| {
        let (ident, line) = match leaf {
            syn::UseTree::Name(n) => (Some(n.ident.to_string()), n.ident.span().start().line),
            syn::UseTree::Rename(r) => (Some(r.ident.to_string()), r.ident.span().start().line),
            syn::UseTree::Glob(g) => (None, g.star_token.spans[0].start().line),
            _ => return,
        };
        let mut path = prefix.to_vec();
        path.extend(ident.filter(|i| i != "self"));
        paths.push((line, path));
    });
    paths
}

fn walk_use(
    tree: &syn::UseTree,
    prefix: &mut Vec<String>,
    leaf: &mut dyn FnMut(&[String], &syn::UseTree),
) {
    match tree {
        syn::UseTree::Path(p) => {
            prefix.push(p.ident.to_string());
            walk_use(&p.tree, prefix, leaf);
            prefix.pop();
        }
        syn::UseTree::Group(g) => g.items.iter().for_each(|t| walk_use(t, prefix, leaf)),
        other => leaf(prefix, other),
    }
}

fn item_name(item: &syn::Item) -> Option<String> {
    let ident = match item {
        syn::Item::Const(i) => &i.ident,
        syn::Item::Enum(i) => &i.ident,
        syn::Item::Fn(i) => &i.sig.ident,
        syn::Item::Macro(i) => i.ident.as_ref()?,
        syn::Item::Static(i) => &i.ident,
        syn::Item::Struct(i) => &i.ident,
        syn::Item::Trait(i) => &i.ident,
        syn::Item::Type(i) => &i.ident,
        syn::Item::Union(i) => &i.ident,
        _ => return None,
    };
    Some(ident.to_string())
}

/// Paths in items and bodies, and `a::b` chains in macros' tokens (a lone identifier in a
/// macro is left out: most are locals, and the `use` that brings a name in is checked).
#[derive(Default)]
struct PathCollector {
    found: Vec<(usize, Vec<String>)>,
    /// The `use` items inside bodies.
    inner_uses: Vec<(usize, Vec<String>)>,
}

impl<'ast> Visit<'ast> for PathCollector {
    fn visit_path(&mut self, path: &'ast syn::Path) {
        let segments: Vec<String> = path.segments.iter().map(|s| s.ident.to_string()).collect();
        // A lone `crate` is a visibility (`pub(crate)`), not a reference to the crate's root.
        if segments == ["crate"] {
            return;
        }
        if let Some(first) = path.segments.first() {
            self.found.push((first.ident.span().start().line, segments));
        }
        syn::visit::visit_path(self, path);
    }

    fn visit_item_use(&mut self, item: &'ast syn::ItemUse) {
        self.inner_uses.extend(use_paths(&item.tree));
    }

    fn visit_macro(&mut self, mac: &'ast syn::Macro) {
        self.visit_path(&mac.path);
        self.chains(mac.tokens.clone());
    }
}

impl PathCollector {
    /// `a::b…` chains of identifiers (at least two).
    fn chains(&mut self, tokens: TokenStream) {
        let tokens: Vec<TokenTree> = tokens.into_iter().collect();
        let mut i = 0;
        while i < tokens.len() {
            if let TokenTree::Group(g) = &tokens[i] {
                self.chains(g.stream());
            }
            let TokenTree::Ident(first) = &tokens[i] else {
                i += 1;
                continue;
            };
            let mut chain = vec![first.to_string()];
            let mut next = i + 1;
            while let (
                Some(TokenTree::Punct(a)),
                Some(TokenTree::Punct(b)),
                Some(TokenTree::Ident(id)),
            ) = (tokens.get(next), tokens.get(next + 1), tokens.get(next + 2))
            {
                if a.as_char() != ':' || b.as_char() != ':' {
                    break;
                }
                chain.push(id.to_string());
                next += 3;
            }
            // A lone `crate`, `super` or `self` in a macro is a visibility (`pub(crate)`) or
            // the head of a use group (`super::{…}`) that may expand inside a module the macro
            // makes, where it means another module: only chains of two or more are resolved.
            if chain.len() > 1 {
                self.found.push((first.span().start().line, chain));
            }
            i = next;
        }
    }
}

impl Tree {
    /// A path written in `module`, from the crate's root; None outside the crate (std, other
    /// crates, locals).
    fn absolute(&self, module: usize, path: &[String], depth: usize) -> Option<Vec<String>> {
        let m = &self.modules[module];
        let first = path.first()?.as_str();
        if m.binary {
            return (first == "nhfork").then(|| path[1..].to_vec());
        }
        let mut base = m.path.clone();
        let rest = match first {
            "crate" => {
                base.clear();
                &path[1..]
            }
            "self" => &path[1..],
            "super" => {
                let supers = path.iter().take_while(|s| *s == "super").count();
                base.truncate(base.len().checked_sub(supers)?);
                &path[supers..]
            }
            _ if m.children.contains_key(first) || m.items.contains(first) => path,
            _ => {
                let (target, _) = m.uses.get(first).filter(|_| depth < 16)?;
                let mut full = self.absolute(module, target, depth + 1)?;
                full.extend_from_slice(&path[1..]);
                return Some(full);
            }
        };
        base.extend_from_slice(rest);
        Some(base)
    }

    fn root(&self) -> usize {
        self.modules
            .iter()
            .position(|m| !m.binary && m.path.is_empty())
            .unwrap()
    }

    /// The module that defines an absolute path's item, following re-exports; with whether
    /// the path ends at a module itself. None for a re-export of another crate.
    fn defining(&self, absolute: &[String], depth: usize) -> Option<(usize, bool)> {
        let mut module = self.root();
        for (i, segment) in absolute.iter().enumerate() {
            let m = &self.modules[module];
            if let Some(&child) = m.children.get(segment) {
                module = child;
            } else if let Some((target, _)) = m.uses.get(segment).filter(|_| depth < 16) {
                let mut full = self.absolute(module, target, depth + 1)?;
                full.extend_from_slice(&absolute[i + 1..]);
                return self.defining(&full, depth + 1);
            } else {
                return Some((module, false));
            }
        }
        Some((module, true))
    }
}

/// The arrows against the order: the top-level module a file is in, against the one it reads.
fn layer_problems(tree: &Tree, order: &Order) -> Vec<String> {
    let mut problems = Vec::new();
    for r in &tree.references {
        let m = &tree.modules[r.module];
        let (Some(from), Some(to)) = (m.path.first(), r.absolute.first()) else {
            continue;
        };
        if m.binary || from == to {
            continue;
        }
        let layer = |name: &String| order.layers.get(name).copied();
        let (Some(a), Some(b)) = (layer(from), layer(to)) else {
            problems.push(format!(
                "{}:{}: {from} or {to} is not in the layer table",
                m.file, r.line
            ));
            continue;
        };
        if a > b {
            continue;
        }
        let how = if a == b {
            "its own layer"
        } else {
            "a higher layer"
        };
        problems.push(format!(
            "{}:{}: {from} (layer {a}) imports {to} (layer {b}), {how}: {}",
            m.file,
            r.line,
            r.absolute.join("::")
        ));
    }
    problems
}

/// Every module the crate declares has a row, and every row a module.
fn table_problems(tree: &Tree, order: &Order) -> Vec<String> {
    let declared: BTreeSet<&String> = tree.modules[tree.root()].children.keys().collect();
    let listed: BTreeSet<&String> = order.layers.keys().collect();
    let mut problems: Vec<String> = declared
        .difference(&listed)
        .map(|m| format!("module {m} has no row in lib.rs's layer table"))
        .collect();
    problems.extend(
        listed
            .difference(&declared)
            .map(|m| format!("lib.rs's layer table lists {m}, which lib.rs does not declare")),
    );
    problems
}

/// File → (file it depends on → first line that does). A file's reads of the modules it sits
/// in (`super::…`) are left out: a child is a part of its parent's module, which declares it
/// and what it shares.
fn file_graph(tree: &Tree) -> BTreeMap<String, BTreeMap<String, usize>> {
    let mut graph: BTreeMap<String, BTreeMap<String, usize>> = BTreeMap::new();
    for r in tree.references.iter().filter(|r| !r.reexport) {
        let Some((target, whole_module)) = tree.defining(&r.absolute, 0) else {
            continue;
        };
        let (from, to) = (&tree.modules[r.module].file, &tree.modules[target].file);
        let (a, b) = (&tree.modules[r.module].path, &tree.modules[target].path);
        let inside = a.starts_with(b);
        // `use a::b;` of a module: the paths through `b` in the file say what it reads.
        if from == to || inside || (r.by_use && whole_module) {
            continue;
        }
        let line = graph.entry(from.clone()).or_default().entry(to.clone());
        let first = line.or_insert(r.line);
        *first = (*first).min(r.line);
    }
    graph
}

/// The circles of the file graph: each strongly connected set of files, with its arrows.
fn circle_problems(tree: &Tree) -> Vec<String> {
    let graph = file_graph(tree);
    let reach = |start: &String| {
        let mut seen = BTreeSet::new();
        let mut stack = vec![start.clone()];
        while let Some(f) = stack.pop() {
            for next in graph.get(&f).into_iter().flat_map(|g| g.keys()) {
                if seen.insert(next.clone()) {
                    stack.push(next.clone());
                }
            }
        }
        seen
    };
    let reached: BTreeMap<&String, BTreeSet<String>> =
        graph.keys().map(|f| (f, reach(f))).collect();
    let mut reported = BTreeSet::new();
    let mut problems = Vec::new();
    for (file, from_file) in &reached {
        if !from_file.contains(*file) || reported.contains(*file) {
            continue;
        }
        let circle: BTreeSet<&String> = from_file
            .iter()
            .filter(|g| reached.get(g).is_some_and(|r| r.contains(*file)))
            .collect();
        let arrows: Vec<String> = circle
            .iter()
            .flat_map(|a| {
                graph[*a]
                    .iter()
                    .filter(|(b, _)| circle.contains(b))
                    .map(move |(b, l)| format!("{a}:{l} → {b}"))
            })
            .collect();
        problems.push(format!("a circle of files: {}", arrows.join(", ")));
        reported.extend(circle.into_iter().cloned());
    }
    problems
}

fn problems(sources: &Sources) -> Vec<String> {
    let order = match order_of(&sources["src/lib.rs"]) {
        Ok(order) => order,
        Err(e) => return vec![e],
    };
    let tree = Tree::load(sources);
    let mut problems = table_problems(&tree, &order);
    let loaded: BTreeSet<&String> = tree.modules.iter().map(|m| &m.file).collect();
    let unread = sources.keys().filter(|f| !loaded.contains(f));
    problems.extend(unread.map(|f| format!("{f} is in no module of the crate")));
    problems.extend(layer_problems(&tree, &order));
    problems.extend(circle_problems(&tree));
    problems
}

#[test]
fn the_imports_of_src_follow_the_layer_order_without_circles() {
    let problems = problems(&read_sources());
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn the_plugin_imports_only_itself() {
    let tree = Tree::load(&read_sources());
    let outside: Vec<String> = tree
        .references
        .iter()
        .filter(|r| {
            tree.modules[r.module]
                .path
                .first()
                .is_some_and(|m| m == "joints")
        })
        .filter(|r| r.absolute.first().is_none_or(|m| m != "joints"))
        .map(|r| {
            format!(
                "{}:{}: {}",
                tree.modules[r.module].file,
                r.line,
                r.absolute.join("::")
            )
        })
        .collect();
    let plugin = tree.references.iter().filter(|r| {
        tree.modules[r.module]
            .path
            .first()
            .is_some_and(|m| m == "joints")
    });
    // Measured: 1209 paths in the plugin's files; half of that shows they are all read.
    assert!(plugin.count() > 600, "the plugin's own paths are found");
    assert!(
        outside.is_empty(),
        "the plugin imports from the crate:\n{}",
        outside.join("\n")
    );
}

/// A crate of two layers, `low` under `high`, with `files` beside its lib.rs.
fn toy(files: &[(&str, &str)]) -> Sources {
    let lib = "//! ## How the crate is laid out\n\
               //!\n\
               //! | layer | module | what | may import |\n\
               //! |---|---|---|---|\n\
               //! | 1 | [`low`] | below | nothing of the crate |\n\
               //! | 2 | [`high`] | above | layer 1 |\n\
               pub mod high;\npub mod low;\n";
    let mut sources = Sources::from([("src/lib.rs".to_string(), lib.to_string())]);
    for (file, text) in files {
        sources.insert(format!("src/{file}"), text.to_string());
    }
    sources
}

#[test]
fn an_arrow_up_the_order_is_named_with_its_file_and_line() {
    let up_by_use = toy(&[
        ("high.rs", "pub struct H;"),
        ("low.rs", "\nuse crate::high::H;"),
    ]);
    let found = problems(&up_by_use);
    assert_eq!(found.len(), 1, "{found:?}");
    assert!(
        found[0].starts_with("src/low.rs:2: low (layer 1) imports high (layer 2)"),
        "{found:?}"
    );
    let in_a_body = toy(&[
        ("high.rs", "pub fn h() {}"),
        ("low/mod.rs", "mod deep;"),
        ("low/deep.rs", "fn f() { super::super::high::h() }"),
    ]);
    let found = problems(&in_a_body);
    assert_eq!(found.len(), 1, "{found:?}");
    assert!(
        found[0].starts_with("src/low/deep.rs:1: low (layer 1) imports high"),
        "{found:?}"
    );
    let down = toy(&[
        ("high.rs", "use crate::low::L;"),
        ("low.rs", "pub struct L;"),
    ]);
    assert_eq!(problems(&down), Vec::<String>::new());
}

#[test]
fn a_circle_of_files_is_named_also_through_a_re_export() {
    let circle = toy(&[
        ("high.rs", ""),
        ("low/mod.rs", "mod a;\nmod b;\npub use b::B;"),
        ("low/a.rs", "pub struct A;\nfn f(_: super::B) {}"),
        (
            "low/b.rs",
            "pub struct B;\nmacro_rules! m { () => { super::a::A } }",
        ),
    ]);
    assert_eq!(
        problems(&circle),
        ["a circle of files: src/low/a.rs:2 → src/low/b.rs, src/low/b.rs:2 → src/low/a.rs"]
    );
}

#[test]
fn the_table_must_name_every_module_and_its_imports_must_match_its_layer() {
    let mut unlisted = toy(&[("high.rs", ""), ("low.rs", ""), ("extra.rs", "")]);
    unlisted
        .get_mut("src/lib.rs")
        .unwrap()
        .push_str("pub mod extra;\n");
    assert_eq!(
        problems(&unlisted),
        ["module extra has no row in lib.rs's layer table"]
    );
    let mut wrong = toy(&[("high.rs", ""), ("low.rs", "")]);
    let lib = wrong["src/lib.rs"].replace("| layer 1 |", "| layers 1–2 |");
    wrong.insert("src/lib.rs".into(), lib);
    assert_eq!(problems(&wrong).len(), 1);
    assert!(problems(&wrong)[0].starts_with("layer 2 should say \"layer 1\""));
}
