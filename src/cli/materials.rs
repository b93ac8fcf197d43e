//! `breakup materials`.
use std::process::ExitCode;

pub fn main() -> ExitCode {
    match crate::material::MaterialLibrary::builtin() {
        Ok(lib) => {
            print!("{}", crate::material::format_library(&lib));
            ExitCode::SUCCESS
        }
        Err(e) => {
            super::print_error(&e);
            ExitCode::FAILURE
        }
    }
}
