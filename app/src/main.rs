//! `ubershade`: the material editor and its command line (DESIGN.md §4).
//! Every failure ends as one line naming the file and the cause, and a
//! non-zero exit code.

use std::process::ExitCode;

use clap::Parser;
use ubershade::{cli, commands};

fn main() -> ExitCode {
    // Every warning and error reaches the terminal in one format,
    // `ubershade: warning: …` (as `commands::print_warnings` writes the
    // load warnings), whichever path logs it; another crate's line says
    // which crate it is from.
    env_logger::Builder::from_env(
        env_logger::Env::default().default_filter_or("warn,wgpu_hal::gles::egl=off"),
    )
    .format(|out, record| {
        use std::io::Write as _;
        let level = match record.level() {
            log::Level::Error => "error",
            log::Level::Warn => "warning",
            log::Level::Info => "info",
            log::Level::Debug => "debug",
            log::Level::Trace => "trace",
        };
        if record.target().starts_with("ubershade") {
            writeln!(out, "ubershade: {level}: {}", record.args())
        } else {
            writeln!(
                out,
                "ubershade: {level}: {}: {}",
                record.target(),
                record.args()
            )
        }
    })
    .init();
    // Last line of defence: a bug must still end as one line, not a backtrace.
    std::panic::set_hook(Box::new(|info| {
        let location = info
            .location()
            .map(|l| format!(" at {}:{}", l.file(), l.line()))
            .unwrap_or_default();
        let message = info
            .payload()
            .downcast_ref::<&str>()
            .map(|s| (*s).to_owned())
            .or_else(|| info.payload().downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown cause".into());
        eprintln!(
            "ubershade: internal error{location}: {}",
            message.lines().next().unwrap_or("")
        );
    }));
    let args = cli::Cli::parse();
    match commands::run(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            let chain: Vec<String> = error.chain().map(|e| e.to_string()).collect();
            eprintln!("ubershade: error: {}", chain.join(": ").replace('\n', " "));
            ExitCode::FAILURE
        }
    }
}
