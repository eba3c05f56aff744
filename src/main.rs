//! The `sheepdog` command line (src/commands).

fn main() -> std::process::ExitCode {
    sheepdog::commands::main_with(std::env::args_os())
}
