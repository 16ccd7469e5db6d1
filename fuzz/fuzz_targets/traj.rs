//! Fuzz target: `linkwork traj FILE --dt 0.01 --json` on any input file (see cli.rs for
//! what is checked).
#![no_main]

#[path = "cli.rs"]
mod cli;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    cli::check(data, "json", &["traj", "{}", "--dt", "0.01", "--json"]);
});
