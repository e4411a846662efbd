//! Every integration test in one binary: one link instead of fifteen, which
//! is most of the time `cargo test` spends after the release build.
//!
//! The tests' reference values may use the C library's elementary functions
//! (`clippy.toml` keeps them out of steplab itself): they are compared within
//! tolerances, never bit for bit.
#![allow(clippy::disallowed_methods)]

mod common;
mod support;

mod adaptive;
mod adversarial;
mod advise;
mod cli;
mod cowell;
mod critical_line;
mod decision;
mod declared;
mod dispersion;
mod double_double;
mod failure;
mod families;
mod figures;
mod files;
mod formats;
mod interior;
mod large_omega;
mod layout;
mod limits;
mod linalg;
mod nystrom;
mod paths_and_families;
mod pendulum;
mod png;
mod properties;
mod random;
mod readme;
mod report;
mod scenes;
mod spec;
mod studies;
mod time_series;
mod trees;
