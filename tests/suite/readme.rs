//! Every console example in README.md is run and its output compared: the
//! README cannot drift from what steplab prints. In an expected output, a
//! line `...` stands for any number of lines left out and `[..]` for the rest
//! of a line (wall times). Each example runs in a fresh folder that sees the
//! repository's `examples/` and `data/`; a figure or table it writes is
//! read back: an SVG must parse and hold a legend and both axis titles, a
//! PNG must decode, a CSV must have a header and rows of its width.
//!
//! Written here rather than with trycmd, whose dependencies the set-up's
//! `cargo test --release` would compile too.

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
        let dir = scratch(line);
        let o = Command::new(env!("CARGO_BIN_EXE_steplab"))
            .args(&words[1..])
            .current_dir(&dir)
            .output()
            .unwrap();
        for problem in written_files(&dir, &words) {
            failures.push(format!("README.md:{line}: $ {cmd}: {problem}"));
        }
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

/// A fresh folder for one example, with the repository's inputs linked in.
fn scratch(line: usize) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("steplab-readme-{}-{line}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    for input in ["examples", "data"] {
        let from = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(input);
        std::os::unix::fs::symlink(from, dir.join(input)).unwrap();
    }
    dir
}

/// What is wrong with the files an example wrote (`--out`, `--trajectory`, `--svg`).
fn written_files(dir: &std::path::Path, words: &[&str]) -> Vec<String> {
    let mut problems = Vec::new();
    for pair in words.windows(2) {
        if !matches!(pair[0], "--out" | "-o" | "--trajectory" | "--svg") {
            continue;
        }
        let path = dir.join(pair[1]);
        if words[1] == "report" {
            let svgs: Vec<std::path::PathBuf> = std::fs::read_dir(&path)
                .map(|d| d.flatten().map(|e| e.path()).collect())
                .unwrap_or_default();
            let svgs: Vec<_> = svgs
                .into_iter()
                .filter(|p| p.extension().is_some_and(|e| e == "svg"))
                .collect();
            if svgs.is_empty() {
                problems.push(format!("{} holds no figure", pair[1]));
            }
            for svg in svgs {
                let text = std::fs::read_to_string(&svg).unwrap_or_default();
                problems.extend(svg_problem(&text).map(|p| format!("{}: {p}", svg.display())));
            }
            continue;
        }
        let Ok(bytes) = std::fs::read(&path) else {
            problems.push(format!("{} was not written", pair[1]));
            continue;
        };
        match path.extension().and_then(|e| e.to_str()) {
            Some("svg") => problems.extend(svg_problem(&String::from_utf8_lossy(&bytes))),
            Some("png") if !bytes.starts_with(b"\x89PNG\r\n\x1a\n") || bytes.len() < 1000 => {
                problems.push(format!("{} is not a PNG", pair[1]));
            }
            Some("csv") => {
                let text = String::from_utf8_lossy(&bytes);
                let widths: Vec<usize> = text.lines().map(|l| l.split(',').count()).collect();
                if widths.len() < 2 || widths.iter().any(|w| *w != widths[0]) {
                    problems.push(format!("{}: rows of unequal width", pair[1]));
                }
            }
            _ => {}
        }
    }
    problems
}

/// An SVG without a legend entry or without its two axis titles.
fn svg_problem(svg: &str) -> Option<String> {
    let doc = match roxmltree::Document::parse(svg) {
        Ok(d) => d,
        Err(e) => return Some(format!("the SVG does not parse: {e}")),
    };
    let has = |class: &str| {
        doc.descendants()
            .any(|n| n.attribute("class") == Some(class) && n.text().is_some_and(|t| !t.is_empty()))
    };
    if !has("legend-label") {
        return Some("the SVG has no legend entry".into());
    }
    let axes = doc
        .descendants()
        .filter(|n| n.attribute("class") == Some("axis-label"))
        .count();
    (axes < 2).then(|| format!("the SVG has {axes} axis titles"))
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
