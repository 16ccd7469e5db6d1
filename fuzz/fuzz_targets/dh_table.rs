//! Fuzz target: `linkwork fk FILE --q 0.1 0.2 0.3 0.4 0.5 0.6 --json` on any input file (see cli.rs for
//! what is checked).
#![no_main]

#[path = "cli.rs"]
mod cli;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    cli::check(data, "json", &["fk", "{}", "--q", "0.1", "0.2", "0.3", "0.4", "0.5", "0.6", "--json"]);
});
