//! The `breakup` binary: everything is in the library's `cli` module.
fn main() -> std::process::ExitCode {
    breakup::cli::run(std::env::args_os())
}
