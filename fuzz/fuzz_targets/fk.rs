//! Fuzz target: `linkwork fk puma560 --input FILE --frame tool --jacobian world --json` on any input file (see cli.rs for
//! what is checked).
#![no_main]

#[path = "cli.rs"]
mod cli;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    cli::check(data, "json", &["fk", "puma560", "--input", "{}", "--frame", "tool", "--jacobian", "world", "--json"]);
});
