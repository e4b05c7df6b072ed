//! Functions fit on a screen: no fn or method under src/ is longer than 80 lines, counted from
//! the signature's first line to the closing brace (attributes and doc comments excluded).

use std::path::{Path, PathBuf};

use syn::spanned::Spanned;
use syn::visit::Visit;

/// The most lines a function may take: one screen.
const MAX_LINES: usize = 80;

/// One function found too long: where, which, how long.
#[derive(Debug, PartialEq)]
struct LongFunction {
    file: String,
    name: String,
    lines: usize,
}

/// Walks one file's syntax tree, nested functions and methods included.
struct LengthVisitor<'a> {
    file: &'a str,
    long: Vec<LongFunction>,
}

impl LengthVisitor<'_> {
    /// Records the function if it runs from `first` to `block`'s closing brace over the limit.
    fn check(
        &mut self,
        name: String,
        vis: &syn::Visibility,
        sig: &syn::Signature,
        block: &syn::Block,
    ) {
        let first = match vis {
            syn::Visibility::Inherited => sig.span().start().line,
            _ => vis.span().start().line.min(sig.span().start().line),
        };
        let last = block.brace_token.span.close().end().line;
        let lines = last - first + 1;
        if lines > MAX_LINES && !is_data_table(block) {
            let file = self.file.to_string();
            self.long.push(LongFunction { file, name, lines });
        }
    }
}

impl<'ast> Visit<'ast> for LengthVisitor<'_> {
    fn visit_item_fn(&mut self, f: &'ast syn::ItemFn) {
        self.check(f.sig.ident.to_string(), &f.vis, &f.sig, &f.block);
        syn::visit::visit_item_fn(self, f);
    }

    fn visit_impl_item_fn(&mut self, f: &'ast syn::ImplItemFn) {
        self.check(f.sig.ident.to_string(), &f.vis, &f.sig, &f.block);
        syn::visit::visit_impl_item_fn(self, f);
    }

    fn visit_trait_item_fn(&mut self, f: &'ast syn::TraitItemFn) {
        if let Some(block) = &f.default {
            let vis = syn::Visibility::Inherited;
            self.check(f.sig.ident.to_string(), &vis, &f.sig, block);
        }
        syn::visit::visit_trait_item_fn(self, f);
    }
}

/// A body that is one literal array (a table of data) is exempt: its length is its data's.
fn is_data_table(block: &syn::Block) -> bool {
    match block.stmts.as_slice() {
        [syn::Stmt::Expr(e, None)] => is_literal_array(e),
        _ => false,
    }
}

fn is_literal_array(e: &syn::Expr) -> bool {
    match e {
        syn::Expr::Array(_) => true,
        syn::Expr::Reference(r) => is_literal_array(&r.expr),
        _ => false,
    }
}

/// Every .rs file under `dir`, in a stable order.
fn rust_files(dir: &Path) -> Vec<PathBuf> {
    let mut files = Vec::new();
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for path in entries {
        if path.is_dir() {
            files.extend(rust_files(&path));
        } else if path.extension().is_some_and(|x| x == "rs") {
            files.push(path);
        }
    }
    files
}

/// The functions of one source text over the limit.
fn long_functions(file: &str, source: &str) -> Vec<LongFunction> {
    let tree = syn::parse_file(source).unwrap_or_else(|e| panic!("{file}: {e}"));
    let mut visitor = LengthVisitor {
        file,
        long: Vec::new(),
    };
    visitor.visit_file(&tree);
    visitor.long
}

#[test]
fn no_function_in_src_is_longer_than_a_screen() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let files = rust_files(&src);
    assert!(files.len() > 50, "found only {} files", files.len());
    let long: Vec<String> = files
        .iter()
        .flat_map(|path| {
            let name = path.strip_prefix(&src).unwrap().display().to_string();
            long_functions(&name, &std::fs::read_to_string(path).unwrap())
        })
        .map(|f| format!("src/{}: {} is {} lines", f.file, f.name, f.lines))
        .collect();
    assert!(
        long.is_empty(),
        "over {MAX_LINES} lines:\n{}",
        long.join("\n")
    );
}

/// The counter itself: a function of 81 lines is caught, one of 80 is not, whatever its
/// attributes and doc comments; nested fns and methods are counted; a literal table is exempt.
#[test]
fn the_count_runs_from_the_signature_to_the_closing_brace() {
    let body = |n: usize| "    let _ = 1;\n".repeat(n);
    let at = |lines: usize| {
        format!(
            "/// doc\n/// doc\n#[inline]\npub fn f() {{\n{}}}\n",
            body(lines - 2)
        )
    };
    assert_eq!(long_functions("a.rs", &at(80)), vec![]);
    let found = long_functions("a.rs", &at(81));
    let expected = LongFunction {
        file: "a.rs".into(),
        name: "f".into(),
        lines: 81,
    };
    assert_eq!(found, vec![expected]);
    let method = format!(
        "impl S {{\n    fn outer() {{\n        fn inner() {{\n{}}}\n    }}\n}}\n",
        body(80)
    );
    let names: Vec<String> = long_functions("b.rs", &method)
        .into_iter()
        .map(|f| f.name)
        .collect();
    assert_eq!(names, ["outer", "inner"]);
    let table = format!(
        "fn t() -> &'static [u8] {{\n    &[\n{}    ]\n}}\n",
        "        1,\n".repeat(90)
    );
    assert_eq!(long_functions("c.rs", &table), vec![]);
}
