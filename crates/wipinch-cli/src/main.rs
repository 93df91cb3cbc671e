//! `wipinch`: plan, simulate and check single-arm fabric pinching by wiping deformation.
//!
//! This binary only parses arguments, validates them into library configurations and prints;
//! all logic lives in the library crates.

mod args;
mod cli;
mod cmd;
mod progress;

use std::io::Write;
use std::process::ExitCode;

use clap::Parser;

/// An error caused by the user's input (flags, files): exit code 2. Anything else that fails is a
/// failed run: exit code 1.
#[derive(Debug)]
pub(crate) struct BadInput(pub(crate) String);

impl std::fmt::Display for BadInput {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for BadInput {}

/// Shorthand for returning a [`BadInput`] error.
pub(crate) fn bad_input(msg: impl Into<String>) -> anyhow::Error {
    anyhow::Error::new(BadInput(msg.into()))
}

/// An error message longer than this many characters is cut (a parser may quote a whole
/// megabyte-long line of the input back); what it names comes first.
const MAX_ERROR_CHARS: usize = 1000;

/// `message` on one line, at most [`MAX_ERROR_CHARS`] characters of it, with every character a
/// terminal would act on (ESC, NUL, a bidirectional override, echoed from a flag or a file)
/// written as its escape (`\u{1b}`).
fn shortened(message: &str) -> String {
    let one_line: String = message
        .chars()
        .flat_map(|c| match c {
            '\n' | '\r' => " ".chars().collect::<Vec<_>>(),
            c if wipinch_mech::unprintable(c.encode_utf8(&mut [0; 4])).is_some() => {
                c.escape_unicode().collect()
            }
            c => vec![c],
        })
        .collect();
    let total = one_line.chars().count();
    if total <= MAX_ERROR_CHARS {
        return one_line;
    }
    let head: String = one_line.chars().take(MAX_ERROR_CHARS).collect();
    format!("{head}… ({} more characters)", total - MAX_ERROR_CHARS)
}

fn main() -> ExitCode {
    let cli = match cli::Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) {
                let _ = e.print();
                return ExitCode::SUCCESS;
            }
            // One line: clap's first line names the flag, the value and what is allowed.
            let text = e.render().to_string();
            let mut lines = text.lines();
            let mut first = lines.next().unwrap_or("error: invalid arguments").to_string();
            // "the following required arguments were not provided:" names them below.
            if first.ends_with(':') {
                for l in lines.take_while(|l| !l.trim().is_empty()) {
                    first.push(' ');
                    first.push_str(l.trim());
                }
            }
            // A closed stderr is no reason to panic.
            let _ = writeln!(std::io::stderr(), "{}", shortened(&first));
            return ExitCode::from(2);
        }
    };
    let result = cmd::run(cli);
    cmd::output::release_all();
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            if err.chain().any(|c| {
                c.downcast_ref::<std::io::Error>()
                    .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
            }) {
                return ExitCode::SUCCESS;
            }
            let code =
                if err.chain().any(|c| c.downcast_ref::<BadInput>().is_some()) { 2 } else { 1 };
            let _ = writeln!(std::io::stderr(), "error: {}", shortened(&format!("{err:#}")));
            ExitCode::from(code)
        }
    }
}
