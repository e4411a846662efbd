//! Every console example in README.md is run and its output compared: the
//! README cannot drift from what steplab prints. In an expected output, a
//! line `...` stands for any number of lines left out and `[..]` for the rest
//! of a line (wall times).
//!
//! Written here rather than with trycmd: its dev-dependencies change the
//! features of crates faer shares, so `cargo test --release` would rebuild
//! faer instead of reusing the release build (measured: 50 crates rebuilt).

use std::process::Command;

/// `(line number, command, expected output lines)` of every `$ ` line in a console block.
fn examples(readme: &str) -> Vec<(usize, String, Vec<String>)> {
    let mut out: Vec<(usize, String, Vec<String>)> = Vec::new();
    let mut in_console = false;
    for (i, line) in readme.lines().enumerate() {
        if line.starts_with("```") {
            in_console = !in_console && line.trim() == "```console";
            continue;
        }
        if !in_console {
            continue;
        }
        if let Some(cmd) = line.strip_prefix("$ ") {
            out.push((i + 1, cmd.to_string(), Vec::new()));
        } else if let Some(last) = out.last_mut() {
            last.2.push(line.to_string());
        }
    }
    out
}

/// `actual` matches `pattern` where `[..]` may stand for any text.
fn line_matches(pattern: &str, actual: &str) -> bool {
    match pattern.split_once("[..]") {
        None => pattern == actual,
        Some((head, tail)) => {
            actual.starts_with(head)
                && (0..=actual.len() - head.len()).any(|k| {
                    actual.is_char_boundary(head.len() + k)
                        && line_matches(tail, &actual[head.len() + k..])
                })
        }
    }
}

/// `actual` matches `expected`, where a `...` line stands for any run of lines.
fn lines_match(expected: &[String], actual: &[&str]) -> bool {
    match expected.split_first() {
        None => actual.is_empty(),
        Some((e, rest)) if e == "..." => {
            (0..=actual.len()).any(|k| lines_match(rest, &actual[k..]))
        }
        Some((e, rest)) => {
            !actual.is_empty() && line_matches(e, actual[0]) && lines_match(rest, &actual[1..])
        }
    }
}

#[test]
fn readme_examples_are_real_output() {
    let readme =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    let cases = examples(&readme);
    assert!(cases.len() >= 10, "found {} examples", cases.len());
    let mut failures = Vec::new();
    for (line, cmd, mut expected) in cases {
        while expected.last().is_some_and(|l| l.is_empty()) {
            expected.pop();
        }
        let words: Vec<&str> = cmd.split_whitespace().collect();
        assert_eq!(
            words[0], "steplab",
            "README.md:{line}: only steplab commands are run"
        );
        let o = Command::new(env!("CARGO_BIN_EXE_steplab"))
            .args(&words[1..])
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .unwrap();
        let stdout = String::from_utf8(o.stdout).unwrap();
        let actual: Vec<&str> = stdout.trim_end_matches('\n').lines().collect();
        if !o.status.success() || !lines_match(&expected, &actual) {
            failures.push(format!(
                "README.md:{line}: $ {cmd}\n--- expected\n{}\n--- actual (exit {:?})\n{stdout}",
                expected.join("\n"),
                o.status.code()
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn the_matcher_fails_where_it_should() {
    let e = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    assert!(lines_match(&e(&["a", "...", "d"]), &["a", "b", "c", "d"]));
    assert!(!lines_match(&e(&["a", "...", "d"]), &["a", "b", "c"]));
    assert!(!lines_match(&e(&["a", "b"]), &["a", "b", "c"]));
    assert!(line_matches("t  [..]", "t  0.002 s"));
    assert!(!line_matches("t  1[..]", "t  0.002 s"));
}
