//! Fuzz target: `linkwork ik ur5 --frame tool0 --input FILE --json` on any input file (see cli.rs for
//! what is checked).
#![no_main]

#[path = "cli.rs"]
mod cli;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    cli::check(data, "json", &["ik", "ur5", "--frame", "tool", "--input", "{}", "--json"]);
});
