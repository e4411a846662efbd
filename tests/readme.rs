//! Every console example in README.md is run and its output compared: the
//! README cannot drift from what steplab prints. `...` on a line of its own
//! stands for lines left out, `[..]` for the rest of a line (wall times).

#[test]
fn readme_examples_are_real_output() {
    trycmd::TestCases::new()
        .register_bin("steplab", trycmd::cargo::cargo_bin("steplab"))
        .case("README.md");
}
