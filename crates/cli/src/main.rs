//! The `linkwork` binary: see the `linkwork_cli` crate docs and docs/cli.md.

use std::io::Write;

fn main() {
    // A panic is a bug in linkwork, never the user's fault: say so on one line, no backtrace.
    std::panic::set_hook(Box::new(|info| {
        let message = info.to_string().replace('\n', " ");
        let _ =
            writeln!(std::io::stderr(), "linkwork: internal error (please report it): {message}");
    }));
    let stdout = std::io::stdout();
    let stderr = std::io::stderr();
    // Batch outputs are written in many small pieces: buffer them (stdout alone flushes at each
    // line).
    let mut out = std::io::BufWriter::with_capacity(1 << 16, stdout.lock());
    let mut code = linkwork_cli::run(std::env::args_os(), &mut out, &mut stderr.lock());
    if let Err(e) = out.flush()
        && e.kind() != std::io::ErrorKind::BrokenPipe
        && code == linkwork_cli::EXIT_OK
    {
        let _ = writeln!(std::io::stderr(), "linkwork: error: cannot write the output: {e}");
        code = linkwork_cli::EXIT_FAILURE;
    }
    std::process::exit(code);
}
