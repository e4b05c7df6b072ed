//! The mutations of a file's text, and the strategy that draws them.

use std::ops::Range;

use proptest::prelude::*;
use proptest::sample::{Index, select};

/// One change to a file's text. Each picks its line, number or byte with an [`Index`], so that
/// it applies to any text (and does nothing where the text has no such thing).
#[derive(Clone, Debug)]
pub enum Mutation {
    /// A line deleted.
    DeleteLine(Index),
    /// The value of a `key = value` line replaced by one of another type.
    ChangeType(Index, &'static str),
    /// The keys of two `key = value` lines exchanged, each keeping its value.
    SwapKeys(Index, Index),
    /// Two lines exchanged: a key can move to another table.
    SwapLines(Index, Index),
    /// A `[table]` or `[[array]]` header and its lines, repeated after themselves.
    DuplicateTable(Index, usize),
    /// A line repeated after itself.
    DuplicateLine(Index),
    /// A number of the text replaced: huge, tiny, negative, non-finite or out of range.
    Number(Index, String),
    /// A number of the text negated (or its sign removed).
    Negate(Index),
    /// Bytes written over the text.
    Overwrite(Index, Vec<u8>),
    /// Bytes inserted into the text.
    Insert(Index, Vec<u8>),
    /// A run of bytes deleted.
    DeleteBytes(Index, usize),
    /// The value of a `key = value` line replaced by a huge one.
    Huge(Index, Huge),
}

/// A huge value, of the given size.
#[derive(Clone, Copy, Debug)]
pub enum Huge {
    /// A string of this many characters.
    Text(usize),
    /// An array of this many numbers.
    Array(usize),
    /// Arrays nested this deep.
    Nested(usize),
}

/// Values of every TOML type, to put where another is expected.
const OTHER_TYPES: &[&str] = &[
    "\"text\"",
    "\"\"",
    "'literal'",
    "\"\"\"two\nlines\"\"\"",
    "\"\\u00e9\\t\"",
    "\"chaplygin\"",
    "\"sleigh\"",
    "\"bodies\"",
    "\"fork\"",
    "true",
    "false",
    "0",
    "1",
    "-3",
    "1.5",
    "[]",
    "[1.0]",
    "[1.0, 2.0, 3.0]",
    "[\"chaplygin\"]",
    "[\"chaplygin\", \"chaplygin\"]",
    "[[0.0, 0.0], [1.0]]",
    "[\"a\", 1]",
    "{}",
    "{ x = 1.0 }",
    "{ stiffness = 1.0, rest_length = 1.0 }",
    "1979-05-27T07:32:00Z",
    "1979-05-27",
    "07:32:00",
];

/// Numbers at the edges: huge, tiny, negative, non-finite, out of the integers' range, and
/// forms TOML refuses.
const EDGE_NUMBERS: &[&str] = &[
    "1e308",
    "1.7976931348623157e308",
    "1e309",
    "-1e308",
    "1e-320",
    "5e-324",
    "-0.0",
    "0",
    "0.0",
    "-1",
    "-1.0",
    "nan",
    "+nan",
    "-nan",
    "inf",
    "+inf",
    "-inf",
    "9223372036854775807",
    "-9223372036854775808",
    "9223372036854775808",
    "1e999999",
    "1_000_000",
    "0x7fffffffffffffff",
    "0b1",
    "0o7",
    "NaN",
    "1.",
    ".5",
];

fn number() -> impl Strategy<Value = String> {
    prop_oneof![
        select(EDGE_NUMBERS).prop_map(str::to_string),
        any::<f64>().prop_map(|x| format!("{x:?}")),
        any::<f64>().prop_map(|x| format!("{x:e}")),
        any::<i64>().prop_map(|x| x.to_string()),
        (0.0..1e3f64).prop_map(|x| format!("{x:?}")),
    ]
}

/// Any byte, or a printable ASCII one, or one of TOML's own characters more often than chance
/// would give them.
fn byte() -> impl Strategy<Value = u8> {
    prop_oneof![
        1 => any::<u8>(),
        2 => 0x20..0x7fu8,
        2 => select(b"[]{}=\"'\\\n\r\t #,.-+_0123456789einf".as_slice()),
    ]
}

fn huge() -> impl Strategy<Value = Huge> {
    prop_oneof![
        (1..200_000usize).prop_map(Huge::Text),
        (1..20_000usize).prop_map(Huge::Array),
        (1..2_000usize).prop_map(Huge::Nested),
    ]
}

/// Every kind of mutation, equally often but the huge values, which take the most time, half
/// as often.
pub fn mutations() -> impl Strategy<Value = Mutation> {
    let bytes = || prop::collection::vec(byte(), 1..8);
    prop_oneof![
        2 => any::<Index>().prop_map(Mutation::DeleteLine),
        2 => (any::<Index>(), select(OTHER_TYPES)).prop_map(|(i, v)| Mutation::ChangeType(i, v)),
        2 => (any::<Index>(), any::<Index>()).prop_map(|(a, b)| Mutation::SwapKeys(a, b)),
        2 => (any::<Index>(), any::<Index>()).prop_map(|(a, b)| Mutation::SwapLines(a, b)),
        2 => (any::<Index>(), 1..4usize).prop_map(|(i, n)| Mutation::DuplicateTable(i, n)),
        2 => any::<Index>().prop_map(Mutation::DuplicateLine),
        2 => (any::<Index>(), number()).prop_map(|(i, v)| Mutation::Number(i, v)),
        2 => any::<Index>().prop_map(Mutation::Negate),
        2 => (any::<Index>(), bytes()).prop_map(|(i, b)| Mutation::Overwrite(i, b)),
        2 => (any::<Index>(), bytes()).prop_map(|(i, b)| Mutation::Insert(i, b)),
        2 => (any::<Index>(), 1..64usize).prop_map(|(i, n)| Mutation::DeleteBytes(i, n)),
        1 => (any::<Index>(), huge()).prop_map(|(i, h)| Mutation::Huge(i, h)),
    ]
}

/// `text` with `changes` made one after the other.
pub fn apply(text: &[u8], changes: &[Mutation]) -> Vec<u8> {
    changes.iter().fold(text.to_vec(), |t, m| apply_one(&t, m))
}

fn apply_one(text: &[u8], m: &Mutation) -> Vec<u8> {
    let mut lines: Vec<Vec<u8>> = text.split(|&b| b == b'\n').map(<[u8]>::to_vec).collect();
    let keys = key_lines(&lines);
    let pick = |list: &[usize], i: &Index| (!list.is_empty()).then(|| list[i.index(list.len())]);
    match m {
        Mutation::DeleteLine(i) => {
            lines.remove(i.index(lines.len()));
        }
        Mutation::ChangeType(i, v) => set_value(&mut lines, pick(&keys, i), v.as_bytes()),
        Mutation::SwapKeys(a, b) => {
            if let (Some(a), Some(b)) = (pick(&keys, a), pick(&keys, b)) {
                swap_keys(&mut lines, a, b);
            }
        }
        Mutation::SwapLines(a, b) => {
            let n = lines.len();
            lines.swap(a.index(n), b.index(n));
        }
        Mutation::DuplicateTable(i, times) => duplicate_table(&mut lines, i, *times),
        Mutation::DuplicateLine(i) => {
            let k = i.index(lines.len());
            lines.insert(k, lines[k].clone());
        }
        Mutation::Huge(i, h) => set_value(&mut lines, pick(&keys, i), &huge_value(*h)),
        _ => return edit_bytes(text, m),
    }
    lines.join(&b'\n')
}

/// The mutations that work on the bytes rather than the lines.
fn edit_bytes(text: &[u8], m: &Mutation) -> Vec<u8> {
    let mut out = text.to_vec();
    let numbers = numbers(text);
    match m {
        Mutation::Number(i, v) if !numbers.is_empty() => {
            out.splice(numbers[i.index(numbers.len())].clone(), v.bytes());
        }
        Mutation::Negate(i) if !numbers.is_empty() => {
            let r = numbers[i.index(numbers.len())].clone();
            match text[r.start] {
                b'-' => out[r.start] = b'+',
                b'+' => drop(out.remove(r.start)),
                _ => out.insert(r.start, b'-'),
            }
        }
        Mutation::Overwrite(i, bytes) => {
            let at = i.index(text.len() + 1);
            let end = (at + bytes.len()).min(text.len());
            out.splice(at..end, bytes.iter().copied());
        }
        Mutation::Insert(i, bytes) => {
            let at = i.index(text.len() + 1);
            out.splice(at..at, bytes.iter().copied());
        }
        Mutation::DeleteBytes(i, n) => {
            let at = i.index(text.len() + 1);
            out.drain(at..(at + n).min(text.len()));
        }
        _ => {}
    }
    out
}

/// The lines that hold `key = value`.
fn key_lines(lines: &[Vec<u8>]) -> Vec<usize> {
    (0..lines.len())
        .filter(|&k| {
            let l = lines[k].trim_ascii_start();
            !l.starts_with(b"[") && !l.starts_with(b"#") && l.contains(&b'=')
        })
        .collect()
}

fn equals(line: &[u8]) -> usize {
    line.iter().position(|&b| b == b'=').unwrap_or(line.len())
}

/// Line `k`'s value (and comment) replaced by `value`.
fn set_value(lines: &mut [Vec<u8>], k: Option<usize>, value: &[u8]) {
    if let Some(k) = k {
        let key_end = equals(&lines[k]);
        lines[k].truncate(key_end);
        lines[k].extend_from_slice(b"= ");
        lines[k].extend_from_slice(value);
    }
}

fn swap_keys(lines: &mut [Vec<u8>], a: usize, b: usize) {
    let (ka, kb) = (equals(&lines[a]), equals(&lines[b]));
    let key_a = lines[a][..ka].to_vec();
    let key_b = lines[b][..kb].to_vec();
    lines[a].splice(..ka, key_b);
    lines[b].splice(..kb, key_a);
}

/// The section of a header (up to the next header) repeated `times` times after itself.
fn duplicate_table(lines: &mut Vec<Vec<u8>>, i: &Index, times: usize) {
    let is_header = |l: &Vec<u8>| l.trim_ascii_start().starts_with(b"[");
    let headers: Vec<usize> = (0..lines.len()).filter(|&k| is_header(&lines[k])).collect();
    if headers.is_empty() {
        return;
    }
    let start = headers[i.index(headers.len())];
    let end = (start + 1..lines.len())
        .find(|&k| is_header(&lines[k]))
        .unwrap_or(lines.len());
    let section = lines[start..end].to_vec();
    for _ in 0..times {
        lines.splice(end..end, section.iter().cloned());
    }
}

fn huge_value(h: Huge) -> Vec<u8> {
    match h {
        Huge::Text(n) => format!("\"{}\"", "x".repeat(n)).into_bytes(),
        Huge::Array(n) => {
            let items: Vec<String> = (0..n).map(|k| format!("{k}.5")).collect();
            format!("[{}]", items.join(", ")).into_bytes()
        }
        Huge::Nested(n) => format!("{}1.0{}", "[".repeat(n), "]".repeat(n)).into_bytes(),
    }
}

/// The byte ranges of the numbers in `text` (a digit, or a sign before one, that does not
/// continue a word such as `f64`, with the letters, dots and signs that follow it).
fn numbers(text: &[u8]) -> Vec<Range<usize>> {
    let in_word = |b: u8| b.is_ascii_alphanumeric() || b"_.".contains(&b);
    let mut out = Vec::new();
    let mut k = 0;
    while k < text.len() {
        let sign = b"+-".contains(&text[k]) && text.get(k + 1).is_some_and(u8::is_ascii_digit);
        let starts = text[k].is_ascii_digit() || sign;
        let after_word = k > 0 && (in_word(text[k - 1]) || text[k - 1] == b'-');
        if starts && !after_word {
            let rest = &text[k + 1..];
            let len = rest
                .iter()
                .take_while(|&&b| in_word(b) || b"+-".contains(&b))
                .count();
            out.push(k..k + 1 + len);
            k += 1 + len;
        } else {
            k += 1;
        }
    }
    out
}
