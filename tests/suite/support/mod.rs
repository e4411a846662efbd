//! Running the `steplab` binary from the command-line tests.
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::{Command, Output};

/// Runs `steplab` with `args`.
pub fn steplab(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_steplab"))
        .args(args)
        .output()
        .expect("run steplab")
}

/// Bad input: exit 2, exactly one line on stderr that says `error`, nothing on stdout.
pub fn assert_bad_input(args: &[&str], mentions: &str) {
    let o = steplab(args);
    let err = String::from_utf8(o.stderr.clone()).unwrap();
    assert_eq!(
        o.status.code(),
        Some(2),
        "{args:?}: exit code; stderr: {err}"
    );
    assert_eq!(
        err.trim_end().lines().count(),
        1,
        "{args:?}: one line, got {err:?}"
    );
    assert!(err.contains("error"), "{args:?}: {err}");
    assert!(
        err.contains(mentions),
        "{args:?}: should mention {mentions:?}: {err}"
    );
    assert!(
        !err.contains("panicked") && !err.contains("RUST_BACKTRACE"),
        "{args:?}: {err}"
    );
    assert!(o.stdout.is_empty(), "{args:?}: nothing on stdout");
}

/// Runs `steplab` with `args` on `threads` threads with the SIMD kernels
/// `simd` ("on" or "off"), asserts success and returns standard output.
pub fn steplab_stdout_with(args: &[&str], threads: &str, simd: &str) -> Vec<u8> {
    let o = Command::new(env!("CARGO_BIN_EXE_steplab"))
        .args(args)
        .env("RAYON_NUM_THREADS", threads)
        .env("STEPLAB_SIMD", simd)
        .output()
        .expect("run steplab");
    assert_eq!(
        o.status.code(),
        Some(0),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    o.stdout
}

/// A file with `text` in a temporary folder of this test binary, process and thread.
pub fn temp_file(name: &str, text: &str) -> PathBuf {
    // One folder per test thread: files of one test sit together (a spec and
    // the method files it names), and tests running at once cannot collide.
    let thread = format!("{:?}", std::thread::current().id());
    let dir = std::env::temp_dir().join(format!(
        "steplab-{}-{}-{}",
        env!("CARGO_CRATE_NAME"),
        std::process::id(),
        thread.trim_start_matches("ThreadId(").trim_end_matches(')')
    ));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}
