//! Every command output shown in README.md and docs/*.md is the tool's: each `console` block is
//! run and compared, so a change in output fails the suite until the docs follow (issue 35).
//!
//! The format: a fenced block with the info string `console` (or `console slow`, run only by
//! the ignored [`slow_docs_examples_match_the_tool`], a stage of `.ci/run` of its own). In it a
//! line `$ wipinch ARGS` is a command (ARGS split like a shell's words: plain words, '…' or "…"
//! quotes; no pipes, redirections or variables); the lines up to the next `$ ` are its expected
//! stdout followed by its stderr. An expected line that is exactly `…` matches any number of
//! lines; `[..]` in a line matches any text within that line. A block's commands run in order in
//! one fresh directory holding a link `crates` to the repository's `crates/`.
//!
//! `WIPINCH_BLESS=1 cargo test -p wipinch-cli --test it docs` rewrites the files with the tool's
//! output where it differs (lines that still match keep their wildcards); read the diff.
//! docs/studies/ holds dated records of measurements and is not checked.

use std::path::{Path, PathBuf};

/// The wildcard line: any number of lines.
const ANY_LINES: &str = "…";
/// The wildcard inside a line: any text.
const ANY_TEXT: &str = "[..]";

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").canonicalize().unwrap()
}

/// README.md and every docs/*.md (not docs/studies/).
fn doc_files() -> Vec<PathBuf> {
    let root = repo();
    let mut files = vec![root.join("README.md")];
    let mut docs: Vec<PathBuf> = std::fs::read_dir(root.join("docs"))
        .map(|d| d.filter_map(|e| Some(e.ok()?.path())).collect())
        .unwrap_or_default();
    docs.retain(|p| p.extension().is_some_and(|e| e == "md"));
    docs.sort();
    files.extend(docs);
    files
}

/// One `$ wipinch …` line and the expected output under it.
#[derive(Debug)]
struct Example {
    args: Vec<String>,
    /// 0-based line of the command in its file.
    line: usize,
    /// The expected lines (0-based lines `line + 1 ..` of the file).
    expected: Vec<String>,
}

#[derive(Debug)]
struct Block {
    slow: bool,
    examples: Vec<Example>,
}

/// The `console` blocks of a Markdown text.
fn blocks(text: &str) -> Vec<Block> {
    let mut out = Vec::new();
    let mut current: Option<Block> = None;
    for (n, line) in text.lines().enumerate() {
        match current.as_mut() {
            None => {
                let info = line.trim_end().strip_prefix("```").map(str::trim);
                if let Some(info @ ("console" | "console slow")) = info {
                    current = Some(Block { slow: info.ends_with("slow"), examples: Vec::new() });
                }
            }
            Some(_) if line.trim_end() == "```" => out.extend(current.take()),
            Some(block) => {
                if let Some(cmd) = line.strip_prefix("$ ") {
                    let words = shell_words(cmd)
                        .unwrap_or_else(|why| panic!("line {}: {why}: {cmd}", n + 1));
                    assert_eq!(
                        words.first().map(String::as_str),
                        Some("wipinch"),
                        "line {}",
                        n + 1
                    );
                    block.examples.push(Example {
                        args: words[1..].to_vec(),
                        line: n,
                        expected: Vec::new(),
                    });
                } else if let Some(ex) = block.examples.last_mut() {
                    ex.expected.push(line.to_string());
                } else {
                    panic!("line {}: a console block must start with a `$ wipinch` line", n + 1);
                }
            }
        }
    }
    assert!(current.is_none(), "a console block is not closed");
    out
}

/// Splits a command line into words: blanks separate, '…' and "…" quote.
fn shell_words(s: &str) -> Result<Vec<String>, String> {
    let mut words = Vec::new();
    let mut word: Option<String> = None;
    let mut chars = s.chars();
    while let Some(c) = chars.next() {
        match c {
            ' ' | '\t' => words.extend(word.take()),
            '\'' | '"' => {
                let w = word.get_or_insert_with(String::new);
                loop {
                    match chars.next() {
                        Some(q) if q == c => break,
                        Some(ch) => w.push(ch),
                        None => return Err(format!("unclosed {c}")),
                    }
                }
            }
            '|' | '>' | '<' | '$' | '`' | ';' | '&' => {
                return Err(format!("`{c}` is not supported (no shell runs the examples)"));
            }
            ch => word.get_or_insert_with(String::new).push(ch),
        }
    }
    words.extend(word);
    Ok(words)
}

/// Whether `line` matches the expected line `pattern` (`[..]` = any text).
fn line_matches(pattern: &str, line: &str) -> bool {
    let mut parts = pattern.split(ANY_TEXT);
    let first = parts.next().unwrap_or("");
    let Some(mut rest) = line.strip_prefix(first) else { return false };
    let parts: Vec<&str> = parts.collect();
    let Some((last, middle)) = parts.split_last() else { return rest.is_empty() };
    for part in middle {
        match rest.find(part) {
            Some(at) => rest = &rest[at + part.len()..],
            None => return false,
        }
    }
    rest.len() >= last.len() && rest.ends_with(last)
}

/// Whether `lines` match `expected` (`…` = any number of lines), trailing blank lines aside.
fn lines_match(expected: &[String], lines: &[&str]) -> bool {
    match expected.split_first() {
        None => lines.is_empty(),
        Some((e, rest)) if e == ANY_LINES => {
            (0..=lines.len()).any(|skip| lines_match(rest, &lines[skip..]))
        }
        Some((e, rest)) => {
            lines.first().is_some_and(|l| line_matches(e, l)) && lines_match(rest, &lines[1..])
        }
    }
}

fn trim_blank_tail<T: AsRef<str>>(mut v: &[T]) -> &[T] {
    while v.last().is_some_and(|l| l.as_ref().trim().is_empty()) {
        v = &v[..v.len() - 1];
    }
    v
}

/// Runs one block in a fresh directory; returns the output of each example.
fn run_block(block: &Block) -> Vec<String> {
    let dir = tempfile::tempdir().unwrap();
    std::os::unix::fs::symlink(repo().join("crates"), dir.path().join("crates")).unwrap();
    block
        .examples
        .iter()
        .map(|ex| {
            let out = std::process::Command::new(env!("CARGO_BIN_EXE_wipinch"))
                .args(&ex.args)
                .current_dir(dir.path())
                .env_remove("WIPINCH_BLESS")
                .output()
                .unwrap();
            let mut text = String::from_utf8_lossy(&out.stdout).into_owned();
            text.push_str(&String::from_utf8_lossy(&out.stderr));
            text
        })
        .collect()
}

/// The expected lines blessed with `actual`: an elided example (`…`) keeps its elisions with as
/// many lines before the first and after the last as it had, and each line between two
/// elisions becomes the output's next line that starts with the same two words (a line no
/// output line does is dropped); every line of the output that an expected line with a wildcard
/// matches keeps that line (wall times stay `[..]`).
fn blessed(expected: &[String], actual: &[&str]) -> Vec<String> {
    let expected = trim_blank_tail(expected);
    let keep = |a: &str| {
        expected
            .iter()
            .find(|e| e.contains(ANY_TEXT) && line_matches(e, a))
            .map_or_else(|| a.to_string(), |e| e.clone())
    };
    fn words(l: &str) -> Vec<&str> {
        l.split_whitespace().take(2).collect()
    }
    let first = expected.iter().position(|e| e == ANY_LINES);
    let last = expected.iter().rposition(|e| e == ANY_LINES);
    match (first, last) {
        (Some(head), Some(l)) if head + (expected.len() - l - 1) <= actual.len() => {
            let tail = expected.len() - l - 1;
            let end = actual.len() - tail;
            let mut out: Vec<String> = actual[..head].iter().map(|a| keep(a)).collect();
            out.push(ANY_LINES.to_string());
            let mut at = head;
            for e in expected.get(head + 1..l).unwrap_or_default() {
                if e == ANY_LINES {
                    if out.last().is_none_or(|o| o != ANY_LINES) {
                        out.push(ANY_LINES.to_string());
                    }
                    continue;
                }
                let found = (at..end).find(|&j| {
                    !words(e).is_empty() && words(actual[j]) == words(e)
                        || e.contains(ANY_TEXT) && line_matches(e, actual[j])
                });
                if let Some(j) = found {
                    out.push(keep(actual[j]));
                    at = j + 1;
                }
            }
            if out.last().is_none_or(|o| o != ANY_LINES) {
                out.push(ANY_LINES.to_string());
            }
            out.extend(actual[end..].iter().map(|a| keep(a)));
            out
        }
        _ => actual.iter().map(|a| keep(a)).collect(),
    }
}

/// Checks (or, with `WIPINCH_BLESS=1`, rewrites) every example of the kind `slow`.
fn check_docs(slow: bool) {
    let bless = std::env::var_os("WIPINCH_BLESS").is_some();
    let mut failures = Vec::new();
    let mut checked = 0;
    for path in doc_files() {
        let text = std::fs::read_to_string(&path).unwrap();
        let blocks: Vec<Block> = blocks(&text).into_iter().filter(|b| b.slow == slow).collect();
        // Blocks run on the machine's cores; each is one fresh directory.
        let outputs: Vec<Vec<String>> = std::thread::scope(|s| {
            let handles: Vec<_> = blocks.iter().map(|b| s.spawn(|| run_block(b))).collect();
            handles.into_iter().map(|h| h.join().unwrap()).collect()
        });
        let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
        // Replacements from the bottom up keep the earlier line numbers valid.
        let mut edits = Vec::new();
        for (block, outs) in blocks.iter().zip(&outputs) {
            for (ex, out) in block.examples.iter().zip(outs) {
                checked += 1;
                let actual: Vec<&str> = out.lines().collect();
                let actual = trim_blank_tail(&actual);
                let expected = trim_blank_tail(&ex.expected);
                if lines_match(expected, actual) {
                    continue;
                }
                let shown = path.strip_prefix(repo()).unwrap_or(&path).display().to_string();
                failures.push(format!(
                    "{shown}:{}: `wipinch {}`\n--- expected\n{}\n--- actual\n{}",
                    ex.line + 1,
                    ex.args.join(" "),
                    expected.join("\n"),
                    actual.join("\n")
                ));
                let mut new = blessed(expected, actual);
                // Keep the blank lines that separated this example from the next.
                new.extend(ex.expected[expected.len()..].iter().cloned());
                edits.push((ex.line + 1, ex.expected.len(), new));
            }
        }
        if bless && !edits.is_empty() {
            for (start, len, new) in edits.into_iter().rev() {
                lines.splice(start..start + len, new);
            }
            let mut new_text = lines.join("\n");
            new_text.push('\n');
            std::fs::write(&path, new_text).unwrap();
        }
    }
    assert!(slow || checked > 0, "no console examples found in README.md and docs/");
    if !failures.is_empty() && !bless {
        panic!(
            "{} of {checked} documented outputs differ from the tool's \
             (WIPINCH_BLESS=1 rewrites them):\n\n{}",
            failures.len(),
            failures.join("\n\n")
        );
    }
}

#[test]
fn docs_examples_match_the_tool() {
    check_docs(false);
}

#[test]
#[ignore = "slow examples (sweeps, experiments, many-trial plans): .ci/run's slow stage"]
fn slow_docs_examples_match_the_tool() {
    check_docs(true);
}

#[test]
fn the_example_matcher_takes_its_wildcards_and_nothing_else() {
    let e = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    assert!(line_matches("took [..] ms", "took 12 ms"));
    assert!(line_matches("[..]", ""));
    assert!(line_matches("a[..]b[..]c", "a1b2b3c"));
    assert!(!line_matches("took [..] ms", "took 12 s"));
    assert!(!line_matches("ab[..]ba", "aba"));
    assert!(!line_matches("exact", "exactly"));
    assert!(lines_match(&e(&["a", "…", "d"]), &["a", "b", "c", "d"]));
    assert!(lines_match(&e(&["a", "…"]), &["a"]));
    assert!(!lines_match(&e(&["a", "…", "d"]), &["a", "b"]));
    assert!(!lines_match(&e(&["a", "b"]), &["a", "b", "c"]));
    assert_eq!(shell_words(r#"a 'b c' "d e"f"#).unwrap(), ["a", "b c", "d ef"]);
    assert!(shell_words("a | b").is_err());
    let text = "x\n```console\n$ wipinch analyze\nok\n\n$ wipinch fabrics --json\n{}\n```\n\
                ```console slow\n$ wipinch sweep\n```\n";
    let b = blocks(text);
    assert_eq!(b.len(), 2);
    assert_eq!((b[0].slow, b[0].examples.len(), b[1].slow), (false, 2, true));
    assert_eq!(b[0].examples[0].expected, ["ok", ""]);
    assert_eq!(b[0].examples[1].args, ["fabrics", "--json"]);
    assert_eq!(blessed(&e(&["t [..] s", "old"]), &["t 1 s", "new"]), ["t [..] s", "new"]);
    assert_eq!(
        blessed(&e(&["a", "…", "t [..] s"]), &["b", "x", "y", "t 2 s"]),
        ["b", "…", "t [..] s"]
    );
    assert_eq!(blessed(&e(&["t [..] s"]), &["new", "t 3 s"]), ["new", "t [..] s"]);
    // A line between elisions follows the output line that starts with its two words; one no
    // line starts like is dropped, with its elision.
    assert_eq!(
        blessed(
            &e(&["a", "…", "  k  x 1", "…", "gone 1", "…", "z"]),
            &["a", "b", "  k  x 2", "c", "z"]
        ),
        ["a", "…", "  k  x 2", "…", "z"]
    );
}
